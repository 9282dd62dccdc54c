#pragma once
// `compare` and `figures` under MPI (docs/distributed.md): every rank walks the same plan and
// makes each of its renders (reference, runs, uniform curve) together with the others, one
// shared render through the tile exchange at a time; the root measures and writes. Between
// the renders the ranks meet in short agreements (report/method_comparison.h's
// ComparisonPeers): the root's decisions (is the reference cached?) and failures reach every
// rank, and an interrupt on any rank stops every rank.

#include <adaptrace/report/method_comparison.h>

#include <atomic>
#include <memory>

namespace adaptrace::distributed {

// The peers of a comparison on `threads` threads here (0 = all) whose renders stop when
// `interrupted` turns true, or null for one process. Every rank makes it at the same point,
// after AgreeToStart.
std::unique_ptr<ComparisonPeers> MakeComparisonPeers(const std::atomic<bool>* interrupted,
                                                     int threads);

}  // namespace adaptrace::distributed

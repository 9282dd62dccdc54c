#pragma once
// One program run as several processes under an MPI launcher (mpirun, srun): docs/distributed.md.
// Without a launcher (or in a build without MPI) there is one process, MPI is never started,
// and everything here answers as for one process.
//
// Only the root (rank 0) speaks: the other ranks' stdout and stderr go to /dev/null (unless
// ADAPTRACE_RANK_OUTPUT=1), and a failure before a render starts is agreed on by all ranks
// (AgreeToStart / FailBeforeStart) so that the root reports it once, whichever rank saw it,
// and every rank exits non-zero.

#include <adaptrace/render/renderer.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>

namespace adaptrace::distributed {

// Starts MPI for the life of the program when a launcher started this process (and
// ADAPTRACE_MPI is not 0); finalises it at the end. Make one, first thing in main().
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

int Rank();       // 0 for one process
int Processes();  // 1 without a launcher
inline bool IsRoot() { return Rank() == 0; }
// Whether this build can run across processes.
bool Supported();

// Thrown on the ranks that were ready to render when another rank failed before the start
// (the root reports that failure); main() exits non-zero without a message.
class PeerFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Commands that do not share their work (everything but render): the ranks other than the
// root have nothing to do and no agreement to take part in.
void NothingToShare();

// Just before a render: returns when every rank is ready. When some rank failed before this
// point (FailBeforeStart), the root throws InputError with the first failing rank's message
// and the others throw PeerFailed.
void AgreeToStart();

// After an error before AgreeToStart (main()'s handler): takes part in the agreement so that
// the root knows of it. Returns whether this rank should print `message` (the root's own
// failure, or one process alone). Does nothing once the render started.
bool FailBeforeStart(const std::string& message);

// A TileExchange over all the ranks for one render on `threads` threads here (0 = all), or
// null for one process. Its cancel() turns true when `interrupted` does (on the root: then
// on every rank).
std::unique_ptr<TileExchange> MakeTileExchange(const std::atomic<bool>* interrupted, int threads);

// What the root received from the workers during a render: tile messages, their bytes, and
// the time its communication thread spent receiving and unpacking them (the gather rate is
// bytes / seconds). Zeros for one process and on the other ranks.
struct GatherStats {
  uint64_t messages = 0;
  uint64_t bytes = 0;
  double seconds = 0;
};
GatherStats Gathered(const TileExchange* exchange);

}  // namespace adaptrace::distributed

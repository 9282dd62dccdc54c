#pragma once
// Happens-before edges ThreadSanitizer cannot see by itself. oneTBB's scheduler lives in
// libtbb, which is not instrumented: a parallel_for's caller waiting for the workers (and
// the workers picking up tasks the caller published) synchronise through atomics TSan never
// sees, so it would report every write of a tile and the caller's later read as a race.
// These calls state those edges; they compile to nothing unless built with
// -fsanitize=thread (tools/test.sh --tsan). See tools/tsan.supp for what is suppressed.

#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#endif

namespace adaptrace {

// Everything this thread did before is visible to a later TsanAcquire(`sync`).
inline void TsanRelease([[maybe_unused]] const void* sync) {
#if defined(__SANITIZE_THREAD__)
  __tsan_release(const_cast<void*>(sync));
#endif
}

// Sees everything done before every earlier TsanRelease(`sync`).
inline void TsanAcquire([[maybe_unused]] const void* sync) {
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(const_cast<void*>(sync));
#endif
}

}  // namespace adaptrace

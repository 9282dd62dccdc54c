#pragma once
// What the MPI files of distributed/ share: the session's state, checked MPI calls, the
// message tags of the tile exchange.

// The C API only: the deprecated C++ bindings need a library we do not link.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <string>

namespace adaptrace::distributed::mpi {

// One liveness rule for the tile exchange and the comparisons: a rank says it is alive this
// often while others may wait for it, and a rank silent for kLostAfter is lost (the job
// ends with an error).
inline constexpr auto kAliveEvery = std::chrono::milliseconds(500);
inline constexpr auto kLostAfter = std::chrono::seconds(10);

// The ranks' world: 0 and 1 until MPI runs (Session).
struct World {
  bool running = false;  // MPI_Init_thread was called (a launcher started us)
  int rank = 0;
  int size = 1;
  int stderr_fd = 2;  // the original stderr, for fatal errors on ranks whose stderr is quiet
};
World& TheWorld();

// Writes "adaptrace: error: rank R: message" to the original stderr and aborts every rank
// (MPI_Abort): a lost rank or a failed MPI call cannot be recovered from.
[[noreturn]] void Fatal(const std::string& message);

// Fatal unless `code` is MPI_SUCCESS (the world's errors return: MPI_ERRORS_RETURN).
void Check(int code, const char* call);

// The tile exchange's messages (mpi_tile_exchange.cpp).
enum Tag : int {
  kRequest = 1,    // worker -> root: {pass, tiles wanted}; 0 wanted: it leaves the pass
  kAssign = 2,     // root -> worker: tile indices; a -1 ends the pass for that worker
  kResult = 3,     // worker -> root: one tile (ResultHeader, then its pixels)
  kHeartbeat = 4,  // worker -> root: still alive (no payload)
  kCancel = 5,     // root -> worker: stop, the render was interrupted
  kFailure = 6,    // a rank's error before the start (AgreeToStart), to the root
};

// The messages of a shared comparison (mpi_comparison.cpp), on its own communicator.
enum ComparisonTag : int {
  kAlive = 1,  // between agreements: root -> every worker, every worker -> root (no payload)
};

}  // namespace adaptrace::distributed::mpi

// session.h over MPI.
#include <adaptrace/distributed/mpi_common.h>
#include <adaptrace/distributed/session.h>
#include <adaptrace/util/errors.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace adaptrace::distributed {

namespace mpi {

World& TheWorld() {
  static World world;
  return world;
}

void Fatal(const std::string& message) {
  const std::string line = fmt::format("adaptrace: error: rank {}: {}\n", TheWorld().rank, message);
  [[maybe_unused]] const ssize_t ignored = write(TheWorld().stderr_fd, line.data(), line.size());
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::_Exit(1);
}

void Check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  Fatal(fmt::format("{} failed: {}", call, std::string(text, length)));
}

}  // namespace mpi

namespace {

// Whether a launcher started this process: the variables Open MPI's mpirun, PMIx (srun
// --mpi=pmix) and PMI (MPICH, srun --mpi=pmi2) set. Without one, MPI stays off, so the
// program behaves as it always did (no singleton MPI start-up).
bool Launched() {
  const char* off = std::getenv("ADAPTRACE_MPI");
  if (off && std::strcmp(off, "0") == 0) return false;
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

// Until AgreeToStart: a failure must be agreed on (FailBeforeStart).
bool g_agreement_pending = false;

// The agreement's one collective: the lowest rank that failed, or the world's size.
int FirstFailure(bool failed) {
  mpi::World& world = mpi::TheWorld();
  int mine = failed ? world.rank : world.size, first = world.size;
  mpi::Check(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
  return first;
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  if (!Launched()) return;
  mpi::World& world = mpi::TheWorld();
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
    fmt::print(stderr, "adaptrace: error: MPI_Init_thread failed\n");
    std::exit(1);
  }
  world.running = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  mpi::Check(MPI_Comm_rank(MPI_COMM_WORLD, &world.rank), "MPI_Comm_rank");
  mpi::Check(MPI_Comm_size(MPI_COMM_WORLD, &world.size), "MPI_Comm_size");
  if (provided < MPI_THREAD_SERIALIZED)
    mpi::Fatal("this MPI does not offer MPI_THREAD_SERIALIZED (one thread at a time)");
  g_agreement_pending = world.size > 1;
  const char* keep = std::getenv("ADAPTRACE_RANK_OUTPUT");
  if (world.rank != 0 && !(keep && std::strcmp(keep, "1") == 0)) {
    world.stderr_fd = dup(STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
      close(null);
    }
  }
}

Session::~Session() {
  if (mpi::TheWorld().running) MPI_Finalize();
}

int Rank() { return mpi::TheWorld().rank; }
int Processes() { return mpi::TheWorld().size; }
bool Supported() { return true; }

void NothingToShare() { g_agreement_pending = false; }

void AgreeToStart() {
  if (!g_agreement_pending) return;
  g_agreement_pending = false;
  const int first = FirstFailure(false);
  if (first == Processes()) return;
  if (!IsRoot()) throw PeerFailed("another rank failed before the render");
  // The root was ready: the failing rank sends its message (FailBeforeStart).
  MPI_Status status;
  int length = 0;
  mpi::Check(MPI_Probe(first, mpi::kFailure, MPI_COMM_WORLD, &status), "MPI_Probe");
  mpi::Check(MPI_Get_count(&status, MPI_CHAR, &length), "MPI_Get_count");
  std::string message(static_cast<size_t>(length), '\0');
  mpi::Check(MPI_Recv(message.data(), length, MPI_CHAR, first, mpi::kFailure, MPI_COMM_WORLD,
                      MPI_STATUS_IGNORE),
             "MPI_Recv");
  throw InputError(message);
}

bool FailBeforeStart(const std::string& message) {
  if (!g_agreement_pending) return IsRoot();
  g_agreement_pending = false;
  const int first = FirstFailure(true);
  // The root prints its own failure; it waits in AgreeToStart for the first one's otherwise.
  if (first == Rank() && !IsRoot()) {
    const int length = static_cast<int>(std::min<size_t>(message.size(), INT_MAX));
    mpi::Check(MPI_Send(message.data(), length, MPI_CHAR, 0, mpi::kFailure, MPI_COMM_WORLD),
               "MPI_Send");
  }
  return IsRoot();
}

}  // namespace adaptrace::distributed

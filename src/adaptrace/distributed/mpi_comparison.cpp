// ComparisonPeers over MPI (shared_comparison.h). Each render of the plan is a shared render
// through the tile exchange. Around it, and for each of the root's decisions, the ranks
// agree in one small non-blocking all-reduce (the maximum of a status and a value) on a
// communicator of their own, waited for with naps: a rank waiting while the root measures or
// writes files takes no core. Every rank says it is alive every 0.5 s to the other side (the
// root to every worker, a worker to the root) outside the renders, and a rank that waits in
// an agreement and hears nothing from a rank it waits for for 10 s ends the job, as the tile
// exchange does within a render.
#include <adaptrace/distributed/mpi_common.h>
#include <adaptrace/distributed/session.h>
#include <adaptrace/distributed/shared_comparison.h>
#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace adaptrace::distributed {

namespace {

using Clock = std::chrono::steady_clock;
using mpi::Check;

using mpi::kAliveEvery;
using mpi::kLostAfter;

// What a rank brings to an agreement; the largest wins.
enum Status : int {
  kGo = 0,
  kStop = 1,    // interrupted, or the root's image of the render is partial
  kFailed = 2,  // the root failed (it reports it; the others exit non-zero)
};

class MpiComparisonPeers final : public ComparisonPeers {
 public:
  MpiComparisonPeers(const std::atomic<bool>* interrupted, int threads)
      : interrupted_(interrupted), threads_(threads), world_(mpi::TheWorld()) {
    Check(MPI_Comm_dup(MPI_COMM_WORLD, &comm_), "MPI_Comm_dup");
    StartAlive();
  }
  ~MpiComparisonPeers() override { StopAlive(); }

  bool root() const override { return world_.rank == 0; }
  int processes() const override { return world_.size; }

  RenderResult Render(const Scene& scene, const RenderOptions& options,
                      const std::string& what) override {
    StopAlive();
    if (Agree(Interrupted() ? kStop : kGo, 0).status != kGo) Cancelled(what);
    in_render_ = true;
    std::unique_ptr<TileExchange> exchange = MakeTileExchange(interrupted_, threads_);
    RenderOptions shared = options;
    shared.exchange = exchange.get();
    shared.cancel = exchange->cancel();
    RenderResult result = adaptrace::Render(scene, shared);
    exchange.reset();
    in_render_ = false;
    // A worker's result holds its own tiles only: the root says whether the image is whole.
    const bool stop = Interrupted() || (root() && result.cancelled);
    const Outcome outcome = Agree(stop ? kStop : kGo, 0);
    StartAlive();
    if (outcome.status != kGo) Cancelled(what);
    return result;
  }

  int RootDecides(const std::function<int()>& decide) override {
    int value = 0;
    std::exception_ptr failure;
    if (root()) {  // the workers hear that the root is alive meanwhile
      try {
        value = decide();
      } catch (...) {
        failure = std::current_exception();
      }
    }
    StopAlive();
    const Outcome outcome = Agree(failure ? kFailed : kGo, value);
    if (failure) {
      failure_agreed_ = true;
      std::rethrow_exception(failure);
    }
    StartAlive();
    return outcome.value;
  }

  void Abandon(const std::string& message) override {
    if (failure_agreed_ || finished_) return;
    // The others are in the middle of the render, or are the ones to tell: no agreement.
    if (!root() || in_render_) mpi::Fatal(message);
    StopAlive();
    failure_agreed_ = true;
    Agree(kFailed, 0);  // the workers wait for it at their next step
  }

  void Finish() override {
    if (finished_) return;
    StopAlive();
    Agree(kGo, 0);
    finished_ = true;
  }

 private:
  struct Outcome {
    int status = kGo;
    int value = 0;
  };

  bool Interrupted() const { return interrupted_ && interrupted_->load(); }

  [[noreturn]] static void Cancelled(const std::string& what) {
    throw ComparisonCancelled(fmt::format("the {} render was interrupted", what));
  }

  // The maximum of every rank's status and value. On a worker, throws PeerFailed when the
  // root failed. Ends the job when a rank it waits for is silent for kLostAfter.
  Outcome Agree(int status, int value) {
    int mine[2] = {status, value}, all[2] = {kGo, 0};
    MPI_Request request;
    Check(MPI_Iallreduce(mine, all, 2, MPI_INT, MPI_MAX, comm_, &request), "MPI_Iallreduce");
    const Clock::time_point start = Clock::now();
    std::vector<Clock::time_point> heard(static_cast<size_t>(world_.size), start);
    Clock::time_point said = start;
    auto nap = std::chrono::microseconds(100);
    for (;;) {
      int done = 0;
      Check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      if (done) break;
      const Clock::time_point now = Clock::now();
      for (;;) {
        int flag = 0;
        MPI_Status probed;
        Check(MPI_Iprobe(MPI_ANY_SOURCE, mpi::kAlive, comm_, &flag, &probed), "MPI_Iprobe");
        if (!flag) break;
        Check(MPI_Recv(nullptr, 0, MPI_BYTE, probed.MPI_SOURCE, mpi::kAlive, comm_,
                       MPI_STATUS_IGNORE),
              "MPI_Recv");
        heard[static_cast<size_t>(probed.MPI_SOURCE)] = now;
      }
      if (now - said > kAliveEvery) {
        SayAlive();
        said = now;
      }
      for (int r = 0; r < world_.size; ++r) {
        if (r == world_.rank || (!root() && r != 0)) continue;
        if (now - heard[static_cast<size_t>(r)] > kLostAfter)
          mpi::Fatal(
              fmt::format("{} sent nothing for {} s between the renders of a comparison: lost",
                          r == 0 ? std::string("the root (rank 0)") : fmt::format("rank {}", r),
                          std::chrono::duration_cast<std::chrono::seconds>(kLostAfter).count()));
      }
      std::this_thread::sleep_for(nap);
      nap = std::min(nap * 2, std::chrono::microseconds(2000));
    }
    if (!root() && all[0] == kFailed) {
      failure_agreed_ = true;
      throw PeerFailed("the root failed during the comparison");
    }
    return {all[0], all[1]};
  }

  void SayAlive() {
    if (root()) {
      for (int w = 1; w < world_.size; ++w)
        Check(MPI_Send(nullptr, 0, MPI_BYTE, w, mpi::kAlive, comm_), "MPI_Send");
    } else {
      Check(MPI_Send(nullptr, 0, MPI_BYTE, 0, mpi::kAlive, comm_), "MPI_Send");
    }
  }

  // Between the agreements and renders, a thread says this rank is alive (the only MPI
  // calls then: MPI_THREAD_SERIALIZED).
  void StartAlive() {
    stop_alive_ = false;
    alive_ = std::thread([this] {
      std::unique_lock lock(alive_mutex_);
      while (!stop_alive_) {
        SayAlive();
        wake_alive_.wait_for(lock, kAliveEvery, [&] { return stop_alive_; });
      }
    });
  }
  void StopAlive() {
    if (!alive_.joinable()) return;
    {
      std::lock_guard lock(alive_mutex_);
      stop_alive_ = true;
    }
    wake_alive_.notify_all();
    alive_.join();
  }

  const std::atomic<bool>* interrupted_;
  const int threads_;
  const mpi::World& world_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  bool in_render_ = false;
  bool failure_agreed_ = false;
  bool finished_ = false;
  std::thread alive_;
  std::mutex alive_mutex_;
  std::condition_variable wake_alive_;
  bool stop_alive_ = false;
};

}  // namespace

std::unique_ptr<ComparisonPeers> MakeComparisonPeers(const std::atomic<bool>* interrupted,
                                                     int threads) {
  if (mpi::TheWorld().size <= 1) return nullptr;
  return std::make_unique<MpiComparisonPeers>(interrupted, threads);
}

}  // namespace adaptrace::distributed

// The TileExchange over MPI (renderer.h, docs/distributed.md). The root (rank 0) hands tile
// indices out on request from one counter that its own render threads draw from too; the
// other ranks (workers) ask for a few tiles ahead of their threads and send every tile back
// as soon as it is rendered. Each process has one communication thread that makes all its
// MPI calls while a pass runs (MPI_THREAD_SERIALIZED): it polls, and sleeps briefly when
// there is nothing to do, so that it takes no core from the render.
#include <adaptrace/distributed/mpi_common.h>
#include <adaptrace/distributed/session.h>
#include <adaptrace/distributed/tile_payload.h>
#include <adaptrace/render/pixel_estimator.h>
#include <adaptrace/render/tile_loop.h>
#include <adaptrace/util/progress.h>
#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <type_traits>

namespace adaptrace::distributed {

namespace {

using Clock = std::chrono::steady_clock;
using mpi::Check;

// A worker says it is alive every kAliveEvery while a pass runs (mpi_common.h).
using mpi::kAliveEvery;
using mpi::kLostAfter;
// How long the root waits, after an interrupt, for the tiles the workers were rendering.
// Short: mpirun kills the ranks 1 s after it passes on a SIGINT as SIGTERM.
constexpr auto kCancelGrace = std::chrono::milliseconds(500);

// The communication thread's nap when nothing happened: from 100 us, doubling while nothing
// happens, up to 2 ms (the workers queue tiles ahead, so a late answer costs no time). A
// worker's render threads wake its communication thread early when they have a tile to
// send or their queue runs low.
class Idle {
 public:
  void Progressed() { nap_ = kShortest; }
  std::chrono::microseconds Next() {
    const auto nap = nap_;
    nap_ = std::min(nap_ * 2, kLongest);
    return nap;
  }

 private:
  static constexpr std::chrono::microseconds kShortest{100}, kLongest{2000};
  std::chrono::microseconds nap_ = kShortest;
};

// One pixel's `auto` state as it travels (ShareAutoPixels).
struct PixelState {
  uint64_t index;
  AutoPixel state;
};
static_assert(std::is_trivially_copyable_v<PixelState>, "sent as bytes");

class MpiTileExchange final : public TileExchange {
 public:
  MpiTileExchange(const std::atomic<bool>* interrupted, int threads)
      : interrupted_(interrupted), threads_(threads), world_(mpi::TheWorld()) {
    MPI_Type_contiguous(static_cast<int>(sizeof(PixelState)), MPI_BYTE, &pixel_state_type_);
    MPI_Type_commit(&pixel_state_type_);
  }
  ~MpiTileExchange() override {
    if (thread_.joinable()) thread_.join();
    MPI_Type_free(&pixel_state_type_);
  }

  void BeginPass(const std::vector<Tile>& tiles, Film* film, ProgressReporter& progress) override {
    tiles_ = &tiles;
    film_ = film;
    progress_ = &progress;
    ++pass_;
    mine_.clear();
    lanes_done_ = false;
    if (world_.rank == 0) {
      next_.store(0);
      have_.assign(tiles.size(), 0);
      remote_counts_ = {};
      remote_pixels_ = 0;
      workers_.assign(static_cast<size_t>(world_.size), Worker{});
      thread_ = std::thread([this] { ServeTiles(); });
    } else {
      ready_.clear();
      outbox_.clear();
      exhausted_ = leaving_ = false;
      thread_ = std::thread([this] { FetchTiles(); });
    }
  }

  int NextTile() override {
    if (world_.rank == 0) {
      if (Interrupted()) return -1;
      const int i = next_.fetch_add(1);
      return i < static_cast<int>(tiles_->size()) ? i : -1;
    }
    // After a cancel the queued tiles still come out: they render black at once and go
    // back, so that the root is not left waiting for them.
    std::unique_lock lock(mutex_);
    wake_lanes_.wait(lock, [&] { return !ready_.empty() || exhausted_ || leaving_; });
    if (ready_.empty()) return -1;
    const int i = ready_.front();
    ready_.pop_front();
    if (ready_.size() <= static_cast<size_t>(threads_)) Poke();
    return i;
  }

  void TileDone(int index, const Film* film, const RenderCounts& counts,
                size_t pixels_done) override {
    std::vector<char> message;
    if (world_.rank != 0)  // packed outside the lock
      message =
          PackTile(pass_, index, (*tiles_)[static_cast<size_t>(index)], film, counts, pixels_done);
    std::lock_guard lock(mutex_);
    mine_.push_back(index);
    ++tiles_rendered_;
    if (world_.rank == 0) {
      have_[static_cast<size_t>(index)] = 1;
      return;
    }
    outbox_.push_back(std::move(message));
    Poke();
  }

  void EndPass(RenderCounts& counts, size_t& pixels_done) override {
    {
      std::lock_guard lock(mutex_);
      lanes_done_ = true;
      Poke();
    }
    thread_.join();
    if (world_.rank != 0) return;
    counts += remote_counts_;
    pixels_done += remote_pixels_;
    // After an interrupt: the tiles nobody rendered are black with zero counts, as in one
    // process (with the pixels as states, auto_passes.cpp does that itself).
    if (film_)
      for (size_t i = 0; i < tiles_->size(); ++i)
        if (!have_[i]) FillBlack((*tiles_)[i], *film_);
  }

  // The root stops when it is interrupted itself (and then tells the workers); a worker when
  // it is, or when the root says so.
  const GatherStats& gather() const { return gather_; }

  const std::atomic<bool>* cancel() const override {
    return world_.rank == 0 && interrupted_ ? interrupted_ : &cancel_;
  }

  SharedPixels ShareAutoPixels(std::vector<AutoPixel>& pixels,
                               const std::vector<uint8_t>& active) override;
  bool ShareFromRoot(std::vector<uint8_t>& bytes) override;
  void Finish(RenderResult& result) override;

 private:
  struct Worker {
    bool done = false;    // told -1, or left
    int outstanding = 0;  // tiles assigned, not back yet
    Clock::time_point last_heard = Clock::now();
  };

  void ServeTiles();  // the root's communication thread
  void FetchTiles();  // a worker's
  void Serve(const MPI_Status& status);
  bool Interrupted() const { return interrupted_ && interrupted_->load(); }
  void Cancel();  // the root: stop, and tell the workers

  static void FillBlack(const Tile& t, Film& film) {
    for (int y = t.y0; y < t.y1; ++y)
      for (int x = t.x0; x < t.x1; ++x) film.Set(x, y, Rgb(0.0f), PixelCounts{});
  }

  const std::atomic<bool>* interrupted_;
  const int threads_;  // this process's render threads
  const mpi::World& world_;
  MPI_Datatype pixel_state_type_;
  std::atomic<bool> cancel_{false};
  std::thread thread_;
  std::mutex mutex_;
  int pass_ = 0;
  const std::vector<Tile>* tiles_ = nullptr;
  Film* film_ = nullptr;
  ProgressReporter* progress_ = nullptr;
  std::vector<int> mine_;  // the tiles this process rendered in this pass
  uint64_t tiles_rendered_ = 0;
  bool lanes_done_ = false;

  // The root's side.
  std::atomic<int> next_{0};
  std::vector<uint8_t> have_;  // tiles whose pixels the root's film holds
  std::vector<Worker> workers_;
  RenderCounts remote_counts_;
  size_t remote_pixels_ = 0;
  GatherStats gather_;

  // A worker's side.
  void Poke() {  // with mutex_ held
    poked_ = true;
    wake_comm_.notify_one();
  }
  std::condition_variable wake_lanes_, wake_comm_;
  bool poked_ = false;
  std::deque<int> ready_;   // assigned, not started
  bool exhausted_ = false;  // the root said -1
  bool leaving_ = false;    // cancelled: no more requests
  std::deque<std::vector<char>> outbox_;
};

void MpiTileExchange::Cancel() {
  if (cancel_.exchange(true)) return;
  for (int w = 1; w < world_.size; ++w)
    if (!workers_[static_cast<size_t>(w)].done || workers_[static_cast<size_t>(w)].outstanding)
      Check(MPI_Send(nullptr, 0, MPI_BYTE, w, mpi::kCancel, MPI_COMM_WORLD), "MPI_Send");
}

void MpiTileExchange::Serve(const MPI_Status& status) {
  const int w = status.MPI_SOURCE;
  Worker& worker = workers_[static_cast<size_t>(w)];
  worker.last_heard = Clock::now();
  if (status.MPI_TAG == mpi::kRequest) {
    int request[2];
    Check(MPI_Recv(request, 2, MPI_INT, w, mpi::kRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    if (request[0] != pass_) mpi::Fatal(fmt::format("rank {} asked for pass {}", w, request[0]));
    if (request[1] == 0) {  // it leaves (interrupted)
      worker.done = true;
      return;
    }
    std::vector<int> assigned;
    const int count = static_cast<int>(tiles_->size());
    while (static_cast<int>(assigned.size()) < request[1] && !cancel_.load()) {
      const int i = next_.fetch_add(1);
      if (i >= count) break;
      assigned.push_back(i);
    }
    worker.outstanding += static_cast<int>(assigned.size());
    if (static_cast<int>(assigned.size()) < request[1]) {
      assigned.push_back(-1);
      worker.done = true;
    }
    Check(MPI_Send(assigned.data(), static_cast<int>(assigned.size()), MPI_INT, w, mpi::kAssign,
                   MPI_COMM_WORLD),
          "MPI_Send");
  } else if (status.MPI_TAG == mpi::kResult) {
    const Clock::time_point start = Clock::now();
    int bytes = 0;
    Check(MPI_Get_count(&status, MPI_BYTE, &bytes), "MPI_Get_count");
    std::vector<char> message(static_cast<size_t>(bytes));
    Check(MPI_Recv(message.data(), bytes, MPI_BYTE, w, mpi::kResult, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE),
          "MPI_Recv");
    ResultHeader header;
    try {
      header = UnpackTile(message, *tiles_, film_);
    } catch (const std::exception& e) {
      mpi::Fatal(fmt::format("from rank {}: {}", w, e.what()));
    }
    if (header.pass != pass_)
      mpi::Fatal(fmt::format("rank {} sent a tile of pass {}", w, header.pass));
    remote_counts_ += header.counts;
    remote_pixels_ += header.pixels_done;
    progress_->Add(header.pixels_done, header.counts.rays.total());
    {
      std::lock_guard lock(mutex_);
      have_[static_cast<size_t>(header.tile)] = 1;
    }
    --worker.outstanding;
    gather_.messages += 1;
    gather_.bytes += static_cast<uint64_t>(bytes);
    gather_.seconds += std::chrono::duration<double>(Clock::now() - start).count();
  } else if (status.MPI_TAG == mpi::kHeartbeat) {
    Check(MPI_Recv(nullptr, 0, MPI_BYTE, w, mpi::kHeartbeat, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
  } else {
    mpi::Fatal(fmt::format("unexpected message (tag {}) from rank {}", status.MPI_TAG, w));
  }
}

void MpiTileExchange::ServeTiles() {
  Clock::time_point cancelled_at{};
  Idle idle;
  for (;;) {
    if (Interrupted() && !cancel_.load()) Cancel();
    if (cancel_.load() && cancelled_at == Clock::time_point{}) cancelled_at = Clock::now();
    bool progressed = false;
    for (;;) {
      int flag = 0;
      MPI_Status status;
      Check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
      if (!flag) break;
      Serve(status);
      progressed = true;
    }
    bool finished = true;
    const Clock::time_point now = Clock::now();
    for (int w = 1; w < world_.size; ++w) {
      const Worker& worker = workers_[static_cast<size_t>(w)];
      if (worker.done && worker.outstanding == 0) continue;
      finished = false;
      if (now - worker.last_heard > kLostAfter)
        mpi::Fatal(
            fmt::format("rank {} sent nothing for {} s while rendering tiles: lost", w,
                        std::chrono::duration_cast<std::chrono::seconds>(kLostAfter).count()));
    }
    if (finished) return;
    // Interrupted: the partial image is written with the tiles that came back in time.
    if (cancel_.load() && now - cancelled_at > kCancelGrace) return;
    if (progressed)
      idle.Progressed();
    else
      std::this_thread::sleep_for(idle.Next());
  }
}

void MpiTileExchange::FetchTiles() {
  const int threads = threads_;
  bool outstanding = false;  // a request not answered yet
  Clock::time_point asked_at{}, last_sent = Clock::now();
  std::vector<std::pair<MPI_Request, std::vector<char>>> sending;
  Idle idle;
  for (;;) {
    bool progressed = false;
    if (Interrupted()) cancel_.store(true);
    for (;;) {
      int flag = 0;
      MPI_Status status;
      Check(MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
      if (!flag) break;
      progressed = true;
      if (status.MPI_TAG == mpi::kCancel) {
        Check(MPI_Recv(nullptr, 0, MPI_BYTE, 0, mpi::kCancel, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "MPI_Recv");
        cancel_.store(true);
        continue;
      }
      if (status.MPI_TAG != mpi::kAssign)
        mpi::Fatal(fmt::format("unexpected message (tag {}) from the root", status.MPI_TAG));
      int count = 0;
      Check(MPI_Get_count(&status, MPI_INT, &count), "MPI_Get_count");
      std::vector<int> assigned(static_cast<size_t>(count));
      Check(MPI_Recv(assigned.data(), count, MPI_INT, 0, mpi::kAssign, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE),
            "MPI_Recv");
      outstanding = false;
      std::lock_guard lock(mutex_);
      for (int i : assigned) {
        if (i < 0)
          exhausted_ = true;
        else
          ready_.push_back(i);
      }
      wake_lanes_.notify_all();
    }
    std::vector<std::vector<char>> to_send;
    bool lanes_done = false;
    {
      std::lock_guard lock(mutex_);
      while (!outbox_.empty()) {
        to_send.push_back(std::move(outbox_.front()));
        outbox_.pop_front();
      }
      lanes_done = lanes_done_;
      // Ask ahead: a tile for every thread queued behind the ones they render.
      const size_t queued = ready_.size();
      if (!outstanding && !exhausted_ && !leaving_ && !cancel_.load() &&
          queued <= static_cast<size_t>(threads)) {
        const int request[2] = {pass_, 2 * threads - static_cast<int>(queued)};
        Check(MPI_Send(request, 2, MPI_INT, 0, mpi::kRequest, MPI_COMM_WORLD), "MPI_Send");
        outstanding = true;
        asked_at = last_sent = Clock::now();
        progressed = true;
      }
      if (cancel_.load() && !outstanding && !leaving_) {
        leaving_ = true;
        wake_lanes_.notify_all();
      }
    }
    for (std::vector<char>& message : to_send) {
      MPI_Request request;
      Check(MPI_Isend(message.data(), static_cast<int>(message.size()), MPI_BYTE, 0, mpi::kResult,
                      MPI_COMM_WORLD, &request),
            "MPI_Isend");
      sending.emplace_back(request, std::move(message));
      last_sent = Clock::now();
      progressed = true;
    }
    for (size_t i = 0; i < sending.size();) {
      int done = 0;
      Check(MPI_Test(&sending[i].first, &done, MPI_STATUS_IGNORE), "MPI_Test");
      if (done) {
        sending.erase(sending.begin() + static_cast<std::ptrdiff_t>(i));
        progressed = true;
      } else {
        ++i;
      }
    }
    if (lanes_done && sending.empty() && !outstanding) {
      if (!exhausted_) {  // left early: the root must not wait for a request
        const int request[2] = {pass_, 0};
        Check(MPI_Send(request, 2, MPI_INT, 0, mpi::kRequest, MPI_COMM_WORLD), "MPI_Send");
      }
      return;
    }
    const Clock::time_point now = Clock::now();
    if (outstanding && now - asked_at > kLostAfter)
      mpi::Fatal(fmt::format("the root (rank 0) did not answer for {} s: lost",
                             std::chrono::duration_cast<std::chrono::seconds>(kLostAfter).count()));
    if (now - last_sent > kAliveEvery) {
      Check(MPI_Send(nullptr, 0, MPI_BYTE, 0, mpi::kHeartbeat, MPI_COMM_WORLD), "MPI_Send");
      last_sent = now;
    }
    if (progressed) {
      idle.Progressed();
    } else {
      std::unique_lock lock(mutex_);
      wake_comm_.wait_for(lock, idle.Next(), [&] { return poked_; });
      poked_ = false;
    }
  }
}

TileExchange::SharedPixels MpiTileExchange::ShareAutoPixels(std::vector<AutoPixel>& pixels,
                                                            const std::vector<uint8_t>& active) {
  SharedPixels shared;
  int cancelled = cancel_.load() || Interrupted() ? 1 : 0, any_cancelled = 0;
  Check(MPI_Allreduce(&cancelled, &any_cancelled, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD),
        "MPI_Allreduce");
  shared.cancelled = any_cancelled != 0;
  if (shared.cancelled) cancel_.store(true);

  int width = 0;  // the tiles cover the image
  for (const Tile& tile : *tiles_) width = std::max(width, tile.x1);
  std::vector<PixelState> mine;
  for (int t : mine_) {
    const Tile& tile = (*tiles_)[static_cast<size_t>(t)];
    for (int y = tile.y0; y < tile.y1; ++y)
      for (int x = tile.x0; x < tile.x1; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (active[i]) mine.push_back({i, pixels[i]});
      }
  }
  const int size = world_.size;
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<size_t>(size)), offsets(static_cast<size_t>(size));
  Check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Allgather");
  int total = 0;
  for (int r = 0; r < size; ++r) {
    offsets[static_cast<size_t>(r)] = total;
    total += counts[static_cast<size_t>(r)];
  }
  std::vector<PixelState> all(static_cast<size_t>(total));
  Check(MPI_Allgatherv(mine.data(), count, pixel_state_type_, all.data(), counts.data(),
                       offsets.data(), pixel_state_type_, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  for (int r = 0; r < size; ++r) {
    if (r == world_.rank) continue;
    for (int k = 0; k < counts[static_cast<size_t>(r)]; ++k) {
      const PixelState& p = all[static_cast<size_t>(offsets[static_cast<size_t>(r)] + k)];
      pixels[p.index] = p.state;
      shared.from_others.push_back(p.index);
    }
  }
  return shared;
}

bool MpiTileExchange::ShareFromRoot(std::vector<uint8_t>& bytes) {
  int cancelled = cancel_.load() || Interrupted() ? 1 : 0, any_cancelled = 0;
  Check(MPI_Allreduce(&cancelled, &any_cancelled, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD),
        "MPI_Allreduce");
  if (any_cancelled) {
    cancel_.store(true);
    return true;
  }
  uint64_t size = bytes.size();
  Check(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  bytes.resize(size);
  Check(MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return false;
}

void MpiTileExchange::Finish(RenderResult& result) {
  EffectSeconds sum;
  Check(MPI_Reduce(result.effect_seconds.total.data(), sum.total.data(), kEffectCount, MPI_DOUBLE,
                   MPI_SUM, 0, MPI_COMM_WORLD),
        "MPI_Reduce");
  Check(MPI_Reduce(result.effect_seconds.self.data(), sum.self.data(), kEffectCount, MPI_DOUBLE,
                   MPI_SUM, 0, MPI_COMM_WORLD),
        "MPI_Reduce");
  int threads = result.threads, all_threads = 0;
  Check(MPI_Reduce(&threads, &all_threads, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD), "MPI_Reduce");
  uint64_t tiles = tiles_rendered_;
  std::vector<uint64_t> per_process(static_cast<size_t>(world_.size));
  Check(MPI_Gather(&tiles, 1, MPI_UINT64_T, per_process.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD),
        "MPI_Gather");
  if (world_.rank != 0) return;
  result.effect_seconds = sum;
  result.threads = all_threads;
  result.tiles_per_process = std::move(per_process);
}

}  // namespace

GatherStats Gathered(const TileExchange* exchange) {
  const auto* mpi = dynamic_cast<const MpiTileExchange*>(exchange);
  return mpi ? mpi->gather() : GatherStats{};
}

std::unique_ptr<TileExchange> MakeTileExchange(const std::atomic<bool>* interrupted, int threads) {
  if (mpi::TheWorld().size <= 1) return nullptr;
  return std::make_unique<MpiTileExchange>(interrupted, GrantedThreads(threads));
}

}  // namespace adaptrace::distributed

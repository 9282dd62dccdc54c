// session.h in a build without MPI: always one process.
#include <adaptrace/distributed/session.h>
#include <adaptrace/distributed/shared_comparison.h>

namespace adaptrace::distributed {

Session::Session(int&, char**&) {}
Session::~Session() = default;
int Rank() { return 0; }
int Processes() { return 1; }
bool Supported() { return false; }
void NothingToShare() {}
void AgreeToStart() {}
bool FailBeforeStart(const std::string&) { return true; }
GatherStats Gathered(const TileExchange*) { return {}; }
std::unique_ptr<TileExchange> MakeTileExchange(const std::atomic<bool>*, int) { return nullptr; }
std::unique_ptr<ComparisonPeers> MakeComparisonPeers(const std::atomic<bool>*, int) {
  return nullptr;
}

}  // namespace adaptrace::distributed

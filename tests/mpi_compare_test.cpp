// `mpirun -np K adaptrace compare/figures ...` (docs/distributed.md): every rank shares every
// render of the plan and the root writes the same report as one process: the same images
// (byte for byte) and the same numbers but for the times, with 2 and 3 ranks, with the
// reference rendered or taken from the cache. Bad input is reported once; SIGINT and a
// killed rank end the job without a hang and without a report. Skipped without mpirun or
// MPI in the build.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "mpi_support.h"

namespace adaptrace {
namespace {

using namespace std::chrono_literals;
using testing::ReadText;

// The report's JSON without what may differ between runs: times (and what is computed
// from them), threads and processes, and where the reference came from.
nlohmann::json WithoutTimes(nlohmann::json json) {
  static const std::set<std::string> kVarying = {
      "time_s",    "effect_time_s",      "mrays_per_s",
      "speedup",   "equal_error_time_s", "equal_error_speedup",
      "threads",   "processes",          "cached",
      "cache_file"};
  if (json.is_object()) {
    for (auto it = json.begin(); it != json.end();)
      if (kVarying.count(it.key()))
        it = json.erase(it);
      else {
        *it = WithoutTimes(*it);
        ++it;
      }
  } else if (json.is_array()) {
    for (auto& item : json) item = WithoutTimes(item);
  }
  return json;
}

std::string Bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The images of a report folder (PNG and EXR), by name.
std::set<std::string> Images(const std::filesystem::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".png" || ext == ".exr") names.insert(entry.path().filename().string());
  }
  return names;
}

// Every image of `dir` is the same bytes as in `expected`, and results.json has the same
// numbers but for the times.
void ExpectSameReport(const std::filesystem::path& dir, const std::filesystem::path& expected,
                      const std::string& tag) {
  const std::set<std::string> images = Images(expected);
  ASSERT_GE(images.size(), 3u) << expected;
  EXPECT_EQ(Images(dir), images) << tag;
  for (const std::string& name : images)
    EXPECT_TRUE(Bytes(dir / name) == Bytes(expected / name)) << tag << ": " << name;
  const auto json = nlohmann::json::parse(ReadText(dir / "results.json"));
  const auto want = nlohmann::json::parse(ReadText(expected / "results.json"));
  EXPECT_EQ(WithoutTimes(json), WithoutTimes(want)) << tag;
}

struct Case {
  const char* name;
  const char* arguments;  // after `compare`
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class MpiCompare : public ::testing::TestWithParam<Case> {};

TEST_P(MpiCompare, SameReportAsOneProcess) {
  MPI_TEST_PRECONDITIONS();
  const Case c = GetParam();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const std::string common = fmt::format("compare {} --seed 5 -q", c.arguments);
  const testing::CliRun one = testing::RunCli(
      fmt::format("{} --threads 2 --no-cache --out '{}'", common, (folder / "one").string()),
      folder);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(nlohmann::json::parse(ReadText(folder / "one" / "results.json"))["processes"], 1);
  // 2 ranks render the reference into the cache, 3 ranks find it there.
  const std::filesystem::path cache = folder / "cache";
  for (int ranks : {2, 3}) {
    const std::string tag = fmt::format("np{}", ranks);
    const testing::CliRun run =
        testing::RunMpi(ranks,
                        fmt::format("{} --threads 1 --cache '{}' --out '{}'", common,
                                    cache.string(), (folder / tag).string()),
                        folder);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    ExpectSameReport(folder / tag, folder / "one", tag);
    const auto json = nlohmann::json::parse(ReadText(folder / tag / "results.json"));
    EXPECT_EQ(json["reference"]["cached"], ranks == 3) << tag;
    EXPECT_EQ(json["processes"], ranks) << tag;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, MpiCompare,
    ::testing::Values(
        // The pixel auto passes (their states travel between the ranks) and the curve.
        Case{"aa_with_auto",
             "builtin:fig3 --effect aa --methods none,uniform,tum,auto --max 8 "
             "--reference-rays 16 --width 40 --height 30"},
        // A hard case: the featureless twin's reference, in-feature errors.
        Case{"motion_hard_case",
             "builtin:fast --effect motion --methods none,uniform,adaptive --max 8 "
             "--reference-rays 16 --width 40 --height 30"},
        // A combination: no curve, the combined heatmap.
        Case{"combination",
             "builtin:fig12 --effect aa+shadows --max 8 --reference-rays 8 --width 32 "
             "--height 24"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(MpiFigures, OneFigureIsTheSameAsOneProcess) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const std::string common =
      "figures --only fig5 --width 32 --height 24 --reference-rays 16 --curve-max 8 --no-cache "
      "--seed 2 -q";
  const testing::CliRun one = testing::RunCli(
      fmt::format("{} --threads 2 --out '{}'", common, (folder / "one").string()), folder);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto want = nlohmann::json::parse(ReadText(folder / "one" / "figures.json"));
  for (int ranks : {2, 3}) {
    const std::string tag = fmt::format("np{}", ranks);
    const testing::CliRun run = testing::RunMpi(
        ranks, fmt::format("{} --threads 1 --out '{}'", common, (folder / tag).string()), folder);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    ExpectSameReport(folder / tag / "fig5", folder / "one" / "fig5", tag);
    const auto json = nlohmann::json::parse(ReadText(folder / tag / "figures.json"));
    EXPECT_EQ(WithoutTimes(json), WithoutTimes(want)) << tag;
    EXPECT_TRUE(std::filesystem::exists(folder / tag / "index.html")) << tag;
  }
}

// Every rank sees the first two; only the root checks the output folder.
TEST(MpiCompareFaults, BadInputIsReportedOnceAndEveryRankFails) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  testing::WriteText(folder / "a-file", "not a folder\n");
  const std::string out = (folder / "out").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"compare builtin:fig3 --effect fancy --out '" + out + "'", "--effect"},
      {"figures --only fig99 --out '" + out + "'", "--only"},
      {"compare builtin:fig3 --effect aa --width 8 --height 8 --out '" +
           (folder / "a-file" / "report").string() + "'",
       "--out"},
      {"figures --out '" + (folder / "a-file" / "gallery").string() + "' --only fig3", "a-file"},
  };
  for (const auto& [arguments, needle] : cases)
    for (int ranks : {2, 3}) {
      const testing::CliRun run = testing::RunMpi(ranks, arguments, folder);
      EXPECT_NE(run.exit_code, 0) << arguments << "\n" << run.err;
      EXPECT_NE(run.exit_code, 124) << "timed out: " << arguments << "\n" << run.err;
      EXPECT_EQ(testing::Occurrences(run.err, "adaptrace: error: "), 1u) << arguments << "\n"
                                                                         << run.err;
      EXPECT_NE(run.err.find(needle), std::string::npos) << arguments << "\n" << run.err;
    }
  EXPECT_FALSE(std::filesystem::exists(folder / "out"));
}

// The root's own failure in the middle of the plan (here: reading the cached reference)
// reaches every rank: reported once, every rank exits non-zero, no report.
TEST(MpiCompareFaults, TheRootsFailureMidwayIsReportedOnce) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const std::filesystem::path cache = folder / "cache";
  const std::string common = fmt::format(
      "compare builtin:fig3 --effect aa --methods uniform --max 4 --reference-rays 4 --width 16 "
      "--height 12 -q --cache '{}'",
      cache.string());
  const testing::CliRun first =
      testing::RunCli(common + " --out '" + (folder / "first").string() + "'", folder);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  int corrupted = 0;
  for (const auto& entry : std::filesystem::directory_iterator(cache)) {
    testing::WriteText(entry.path(), "not an EXR file\n");
    ++corrupted;
  }
  ASSERT_EQ(corrupted, 1);
  for (int ranks : {2, 3}) {
    const std::filesystem::path out = folder / fmt::format("np{}", ranks);
    const testing::CliRun run =
        testing::RunMpi(ranks, common + " --out '" + out.string() + "'", folder);
    EXPECT_NE(run.exit_code, 0) << run.err;
    EXPECT_NE(run.exit_code, 124) << "timed out:\n" << run.err;
    EXPECT_EQ(testing::Occurrences(run.err, "adaptrace: error: "), 1u) << run.err;
    EXPECT_NE(run.err.find("reference-"), std::string::npos) << run.err;
    EXPECT_FALSE(std::filesystem::exists(out / "index.html"));
  }
}

// A comparison far longer than the tests wait: a 320x240 reference at 1024 rays.
std::vector<std::string> LongComparison(int ranks, const std::filesystem::path& out) {
  std::vector<std::string> args = testing::MpirunArguments(ranks);
  for (const char* a : {"compare", "builtin:fig3", "--effect", "aa", "--methods", "uniform",
                        "--no-cache", "--threads", "1", "--out"})
    args.push_back(a);
  args.push_back(out.string());
  return args;
}

pid_t WaitForRank(pid_t mpirun, int rank) {
  for (int i = 0; i < 400; ++i) {
    const pid_t pid = testing::RankPid(mpirun, rank);
    if (pid > 0) return pid;
    std::this_thread::sleep_for(50ms);
  }
  return -1;
}

TEST(MpiCompareFaults, SigintEndsTheJobWithoutAReport) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const pid_t mpirun = testing::Spawn(LongComparison(2, folder / "report"), folder / "mpirun.log");
  ASSERT_GT(mpirun, 0);
  ASSERT_GT(WaitForRank(mpirun, 1), 0) << testing::ReadText(folder / "mpirun.log");
  std::this_thread::sleep_for(3s);  // into the reference
  ASSERT_EQ(kill(mpirun, SIGINT), 0);
  double seconds = 0;
  const int code = testing::WaitForExit(mpirun, 60s, &seconds);
  const std::string log = testing::ReadText(folder / "mpirun.log");
  ASSERT_NE(code, -1) << "the job did not end within 60 s of SIGINT:\n" << log;
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(log.find("adaptrace: interrupted: the reference render was interrupted; no report"),
            std::string::npos)
      << log;
  EXPECT_FALSE(std::filesystem::exists(folder / "report" / "index.html"));
  RecordProperty("seconds_to_end_after_sigint", std::to_string(seconds));
}

TEST(MpiCompareFaults, AKilledRankEndsTheJob) {
  MPI_TEST_PRECONDITIONS();
  const auto folder = testing::FreshTestFolder(ADAPTRACE_TEST_OUTPUT);
  const pid_t mpirun = testing::Spawn(LongComparison(3, folder / "report"), folder / "mpirun.log");
  ASSERT_GT(mpirun, 0);
  const pid_t victim = WaitForRank(mpirun, 2);
  ASSERT_GT(victim, 0) << testing::ReadText(folder / "mpirun.log");
  std::this_thread::sleep_for(2s);
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  double seconds = 0;
  const int code = testing::WaitForExit(mpirun, 60s, &seconds);
  const std::string log = testing::ReadText(folder / "mpirun.log");
  ASSERT_NE(code, -1) << "the job did not end within 60 s of the kill:\n" << log;
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(log.find("rank 2"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(folder / "report" / "index.html"));
}

}  // namespace
}  // namespace adaptrace

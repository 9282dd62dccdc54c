// The layering rules of src/adaptrace/ (docs/architecture.md), checked on the source tree:
//   render/    the physics of one ray: includes nothing from packets/
//   adaptive/  the refinement rules: no Embree, no render/, no accel/
//   Embree     seen only by accel/accelerator.cpp (and bench/ray_recorder.cpp, which wraps
//              Embree's query functions for the benchmarks' ray log)
//   SIMD       intrinsics only in packets/simd_lanes.h
//   MPI        <mpi.h> only in distributed/, which builds on render/ and report/ and is
//              included by nothing in the library (the CLI and the tests use it)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// The repository's root: ADAPTRACE_TEST_DATA is <root>/tests/data.
fs::path SourceRoot() { return fs::path(ADAPTRACE_TEST_DATA).parent_path().parent_path(); }

struct Include {
  std::string file;  // relative to the root
  int line;
  std::string target;  // what is between the <> or ""
};

struct Line {
  std::string file;  // relative to the root
  int number;
  std::string text;
};

// Every line of every C++ file under root/folder.
std::vector<Line> LinesUnder(const std::string& folder) {
  const fs::path root = SourceRoot();
  std::vector<Line> lines;
  for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
    const std::string extension = entry.path().extension().string();
    if (!entry.is_regular_file() || (extension != ".h" && extension != ".cpp")) continue;
    std::ifstream in(entry.path());
    const std::string file = fs::relative(entry.path(), root).generic_string();
    std::string text;
    for (int number = 1; std::getline(in, text); ++number) lines.push_back({file, number, text});
  }
  return lines;
}

// Every #include of every C++ file under root/folder.
std::vector<Include> IncludesUnder(const std::string& folder) {
  std::vector<Include> includes;
  const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  for (const Line& line : LinesUnder(folder)) {
    std::smatch match;
    if (std::regex_search(line.text, match, include))
      includes.push_back({line.file, line.number, match[1]});
  }
  return includes;
}

// The folders of C++ code in the repository.
const char* const kCodeFolders[] = {"src", "app", "bench", "tests", "fuzz"};

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// "file:line includes <target>" for each include under `folder` whose target starts with one
// of `forbidden`.
std::vector<std::string> Violations(const std::string& folder,
                                    const std::vector<std::string>& forbidden) {
  std::vector<std::string> found;
  for (const Include& i : IncludesUnder(folder))
    for (const std::string& prefix : forbidden)
      if (StartsWith(i.target, prefix))
        found.push_back(i.file + ":" + std::to_string(i.line) + " includes <" + i.target + ">");
  return found;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& line : lines) s += line + "\n";
  return s;
}

TEST(Architecture, SourceTreeIsFound) {
  // The rules below pass vacuously on a missing tree: make sure it is there.
  ASSERT_TRUE(fs::exists(SourceRoot() / "src/adaptrace/render/integrator.h")) << SourceRoot();
  EXPECT_FALSE(IncludesUnder("src/adaptrace/render").empty());
  EXPECT_FALSE(IncludesUnder("src/adaptrace/adaptive").empty());
}

TEST(Architecture, RenderDoesNotIncludePackets) {
  const auto found = Violations("src/adaptrace/render", {"adaptrace/packets/"});
  EXPECT_TRUE(found.empty()) << Joined(found);
}

TEST(Architecture, AdaptiveKnowsNoPhysicsAndNoEmbree) {
  const auto found =
      Violations("src/adaptrace/adaptive", {"embree", "adaptrace/render/", "adaptrace/accel/"});
  EXPECT_TRUE(found.empty()) << Joined(found);
}

TEST(Architecture, OnlyTheAcceleratorSeesEmbree) {
  std::vector<std::string> found;
  for (const std::string folder : kCodeFolders) {
    if (!fs::exists(SourceRoot() / folder)) continue;
    for (const Include& i : IncludesUnder(folder)) {
      if (!StartsWith(i.target, "embree3/")) continue;
      if (i.file == "src/adaptrace/accel/accelerator.cpp" || i.file == "bench/ray_recorder.cpp")
        continue;
      found.push_back(i.file + ":" + std::to_string(i.line) + " includes <" + i.target + ">");
    }
  }
  EXPECT_TRUE(found.empty()) << Joined(found);
}

// SIMD intrinsics (their headers, the _mm* functions, the __m128/__m256/__m512 types) only
// in packets/simd_lanes.h, whose lane types the packet code uses; <x86intrin.h> only for the
// time-stamp counter of util/effect_timer.h.
TEST(Architecture, SimdIntrinsicsOnlyInSimdLanes) {
  const std::string lanes = "src/adaptrace/packets/simd_lanes.h";
  const std::regex intrinsic(R"(\b(_mm\d*_\w+|__m(128|256|512)\w*)|<\w*mmintrin\.h>)");
  const std::regex x86intrin(R"(<x86intrin\.h>)");
  std::vector<std::string> found;
  int in_lanes = 0;
  for (const std::string folder : kCodeFolders) {
    if (!fs::exists(SourceRoot() / folder)) continue;
    for (const Line& line : LinesUnder(folder)) {
      if (line.file == "tests/architecture_test.cpp") continue;  // the patterns above
      const bool simd = std::regex_search(line.text, intrinsic);
      if (line.file == lanes) {
        in_lanes += simd ? 1 : 0;
        continue;
      }
      if (simd || (std::regex_search(line.text, x86intrin) &&
                   line.file != "src/adaptrace/util/effect_timer.h"))
        found.push_back(line.file + ":" + std::to_string(line.number) + ": " + line.text);
    }
  }
  EXPECT_GT(in_lanes, 0) << "the pattern finds no intrinsics in " << lanes;
  EXPECT_TRUE(found.empty()) << Joined(found);
}

TEST(Architecture, OnlyDistributedSeesMpi) {
  std::vector<std::string> found;
  int in_distributed = 0;
  for (const std::string folder : kCodeFolders) {
    if (!fs::exists(SourceRoot() / folder)) continue;
    for (const Include& i : IncludesUnder(folder)) {
      if (i.target != "mpi.h") continue;
      if (StartsWith(i.file, "src/adaptrace/distributed/")) {
        ++in_distributed;
        continue;
      }
      found.push_back(i.file + ":" + std::to_string(i.line) + " includes <mpi.h>");
    }
  }
  EXPECT_GT(in_distributed, 0) << "no <mpi.h> found in src/adaptrace/distributed/";
  EXPECT_TRUE(found.empty()) << Joined(found);
}

TEST(Architecture, DistributedIncludesOnlyWhatItMay) {
  // distributed/ may build on everything below it (render/, report/ and what they use);
  // the library's other folders must not depend on it.
  const auto found_packets = Violations("src/adaptrace/distributed", {"adaptrace/packets/"});
  EXPECT_TRUE(found_packets.empty()) << Joined(found_packets);
  std::vector<std::string> found;
  for (const std::string folder :
       {"util", "samplers", "scene", "accel", "render", "packets", "adaptive", "report"}) {
    const auto v = Violations("src/adaptrace/" + folder, {"adaptrace/distributed/"});
    found.insert(found.end(), v.begin(), v.end());
  }
  EXPECT_TRUE(found.empty()) << Joined(found);
}

}  // namespace

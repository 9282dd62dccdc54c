// The layering rules of src/adaptrace/ (docs/architecture.md), checked on the source tree:
//   render/    the physics of one ray: includes nothing from packets/
//   adaptive/  the refinement rules: no Embree, no render/, no accel/
//   Embree     seen only by accel/accelerator.cpp (and bench/ray_recorder.cpp, which wraps
//              Embree's query functions for the benchmarks' ray log)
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

// Every #include of every C++ file under root/folder.
std::vector<Include> IncludesUnder(const std::string& folder) {
  const fs::path root = SourceRoot();
  std::vector<Include> includes;
  const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
    const std::string extension = entry.path().extension().string();
    if (!entry.is_regular_file() || (extension != ".h" && extension != ".cpp")) continue;
    std::ifstream in(entry.path());
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
      std::smatch match;
      if (std::regex_search(text, match, include))
        includes.push_back({fs::relative(entry.path(), root).generic_string(), line, match[1]});
    }
  }
  return includes;
}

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
  for (const std::string folder : {"src", "app", "bench", "tests", "fuzz"}) {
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

}  // namespace

// libFuzzer target: the scene file parser, ParseSceneText (scene_file.h), on arbitrary text.
// Mesh "file" references resolve in a private folder that holds only tetrahedron.obj.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_report.h"

namespace {

const std::filesystem::path& SceneFolder() {
  static const adaptrace::fuzz::ScratchFolder folder("adaptrace-fuzz-scene");
  static const bool prepared = (adaptrace::fuzz::PrepareSceneFolder(folder.path()), true);
  (void)prepared;
  return folder.path();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  return adaptrace::fuzz::RunReportingExceptions([&](std::string* rejection) {
    return adaptrace::fuzz::FuzzScene(text, SceneFolder(), rejection);
  });
}

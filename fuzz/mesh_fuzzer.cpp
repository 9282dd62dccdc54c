// libFuzzer target: the mesh loader, LoadMeshFile (mesh_loader.h), on arbitrary bytes written
// to a file named fuzz<ADAPTRACE_FUZZ_EXTENSION> in a private, otherwise empty folder (so OBJ
// "mtllib" and glTF buffer references to neighbouring files find nothing). One executable per
// format (fuzz_mesh_obj, _ply, _gltf, _glb): each keeps a corpus of its own format.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_report.h"

#ifndef ADAPTRACE_FUZZ_EXTENSION
#error "define ADAPTRACE_FUZZ_EXTENSION, e.g. \".obj\""
#endif

namespace {

const std::filesystem::path& MeshFile() {
  static const adaptrace::fuzz::ScratchFolder folder("adaptrace-fuzz-mesh");
  static const std::filesystem::path file = folder.path() / ("fuzz" ADAPTRACE_FUZZ_EXTENSION);
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  return adaptrace::fuzz::RunReportingExceptions([&](std::string* rejection) {
    return adaptrace::fuzz::FuzzMesh(bytes, MeshFile(), rejection);
  });
}

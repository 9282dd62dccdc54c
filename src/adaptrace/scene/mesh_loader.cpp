// Loading a mesh file through assimp: the input guards first (mesh_guards.h), then assimp's
// importer for the file's format alone, then the flattening into triangles (mesh_flatten.h).

#include <adaptrace/scene/mesh_file_error.h>
#include <adaptrace/scene/mesh_flatten.h>
#include <adaptrace/scene/mesh_guards.h>
#include <adaptrace/scene/mesh_loader.h>
#include <adaptrace/util/memory_budget.h>
#include <adaptrace/util/progress.h>
#include <assimp/BaseImporter.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/Logger.hpp>
#include <assimp/ProgressHandler.hpp>
#include <cstring>
#include <functional>
#include <mutex>
#include <new>
#include <set>
#include <string>
#include <vector>

namespace adaptrace {

namespace {

// assimp repairs some broken files silently: the glTF 2 importer drops faces whose indices are
// out of range and reports that only as a log warning. This logger prints nothing (assimp is
// quiet by default and stays so) and hands the first such warning to the thread importing.
class DroppedDataLogger final : public Assimp::Logger {
 public:
  // Routes this thread's warnings about dropped data into *sink until the returned guard dies.
  class Capture {
   public:
    explicit Capture(std::string* sink) { sink_ = sink; }
    ~Capture() { sink_ = nullptr; }
    Capture(const Capture&) = delete;
    Capture& operator=(const Capture&) = delete;
  };

  static void InstallOnce() {
    static std::once_flag once;
    // Leave a logger someone else set up alone; we then just lose the extra check.
    std::call_once(once, [] {
      if (Assimp::DefaultLogger::isNullLogger()) Assimp::DefaultLogger::set(new DroppedDataLogger);
    });
  }

  bool attachStream(Assimp::LogStream*, unsigned int) override { return false; }
  bool detachStream(Assimp::LogStream*, unsigned int) override { return false; }

 private:
  DroppedDataLogger() : Assimp::Logger(Assimp::Logger::NORMAL) {}
  void OnDebug(const char*) override {}
  void OnVerboseDebug(const char*) override {}
  void OnInfo(const char*) override {}
  void OnError(const char*) override {}  // failures reach us through GetErrorString()
  void OnWarn(const char* message) override {
    if (sink_ == nullptr || !sink_->empty()) return;
    for (const char* sign : {"were dropped", "out-of-range", "out of range"}) {
      if (std::strstr(message, sign) != nullptr) {
        *sink_ = message;
        return;
      }
    }
  }

  static inline thread_local std::string* sink_ = nullptr;
};

// assimp falls back to every importer it has when the one for the extension declines a
// file, so a broken .glb could reach, say, the OBJ or the MD5 importer. Only the importers of
// the file's own format stay (for glTF only the 2.0 one: 1.0 is refused in CheckGltfFile).
void KeepOnlyImportersFor(Assimp::Importer& importer, const std::filesystem::path& path) {
  const std::string format = LowerCaseMeshExtension(path).substr(1);
  std::vector<Assimp::BaseImporter*> others;
  for (size_t i = 0; i < importer.GetImporterCount(); ++i) {
    Assimp::BaseImporter* candidate = importer.GetImporter(i);
    std::set<std::string> extensions;
    candidate->GetExtensionList(extensions);
    const bool gltf1 = std::strcmp(candidate->GetInfo()->mName, "glTF Importer") == 0;
    if (extensions.count(format) == 0 || gltf1) others.push_back(candidate);
  }
  for (Assimp::BaseImporter* other : others) {
    importer.UnregisterLoader(other);
    delete other;  // unregistering hands it back
  }
}

// assimp's Triangulate asserts (aborting the program, in Debian's build) that a mesh whose
// primitive types include polygons has some, which importers do not ensure for broken files
// (a PLY face with no corners is typed a polygon) and validation does not check. Faces with no
// corners are refused and the types are recomputed from the faces.
void CheckFacesAndRepairPrimitiveTypes(const std::filesystem::path& path, const aiScene& scene) {
  for (unsigned int i = 0; i < scene.mNumMeshes; ++i) {
    aiMesh* mesh = scene.mMeshes[i];  // owned by the importer, not const
    if (mesh == nullptr) continue;
    unsigned int types = 0;
    for (unsigned int f = 0; f < mesh->mNumFaces; ++f) {
      const unsigned int corners = mesh->mFaces[f].mNumIndices;
      if (corners == 0) {
        FailMeshFile(path, fmt::format("face {} of {} has no vertices", f, AssimpMeshLabel(*mesh)));
      }
      types |= corners == 1   ? aiPrimitiveType_POINT
               : corners == 2 ? aiPrimitiveType_LINE
               : corners == 3 ? aiPrimitiveType_TRIANGLE
                              : aiPrimitiveType_POLYGON;
    }
    mesh->mPrimitiveTypes = types;
  }
}

// assimp's progress (the OBJ reader reports how far into the file it is) on the status line
// that a long load shows (util/progress.h).
class StatusProgress final : public Assimp::ProgressHandler {
 public:
  explicit StatusProgress(std::string what) : what_(std::move(what)) { ShowStatus(what_); }
  bool Update(float fraction) override {
    if (fraction >= 0 && fraction <= 1) {
      const int percent = static_cast<int>(100 * fraction);
      if (percent != shown_) ShowStatus(fmt::format("{} {}%", what_, percent));
      shown_ = percent;
    }
    return true;  // go on
  }

 private:
  std::string what_;
  int shown_ = -1;
};

// "mesh big.obj (74.4 MB)"
std::string MeshStatus(const std::filesystem::path& path) {
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (error) return fmt::format("mesh {}", path.filename().string());
  return fmt::format("mesh {} ({})", path.filename().string(), FormatBytes(double(size)));
}

// assimp's message with the file's path, which the error names already, taken out
// ("... representation for /a/b.stl." becomes "... representation for the file.").
std::string WithoutPath(std::string message, const std::filesystem::path& path) {
  const std::string name = path.string();
  for (size_t at; !name.empty() && (at = message.find(name)) != std::string::npos;) {
    message.replace(at, name.size(), "the file");
  }
  return message;
}

}  // namespace

void WithMeshFileErrors(const std::filesystem::path& path, const std::function<void()>& read) {
  try {
    read();
  } catch (const MeshFileError&) {
    throw;
  } catch (const InputError& error) {  // the memory budget's refusal
    throw AsMeshFileError(path, error);
  } catch (const std::bad_alloc&) {
    FailMeshFile(path, "mesh is too large to load (out of memory)");
  } catch (const std::exception& e) {
    FailMeshFile(path, fmt::format("assimp cannot read it: {}", WithoutPath(e.what(), path)));
  }
}

const aiScene& ReadMeshScene(const std::filesystem::path& path, Assimp::Importer& importer,
                             bool whole_scene) {
  CheckMeshFile(path);
  DroppedDataLogger::InstallOnce();
  KeepOnlyImportersFor(importer, path);
  const std::string status = MeshStatus(path);
  importer.SetProgressHandler(new StatusProgress(status));  // the importer deletes it
  // For triangles alone everything but positions and normals only costs memory.
  unsigned int removed = aiComponent_TANGENTS_AND_BITANGENTS | aiComponent_COLORS |
                         aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS;
  if (!whole_scene) {
    removed |= aiComponent_TEXCOORDS | aiComponent_TEXTURES | aiComponent_LIGHTS |
               aiComponent_CAMERAS | aiComponent_MATERIALS;
  }
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, static_cast<int>(removed));

  std::string dropped_data_warning;
  CheckMeshFormat(path);
  const DroppedDataLogger::Capture capture(&dropped_data_warning);
  // Validation runs first, before any other step touches the data. Points and lines survive
  // Triangulate and are skipped by the flattening; vertices only they use are never copied.
  // The other steps run once the faces are checked (CheckFacesAndRepairPrimitiveTypes).
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (scene != nullptr) {
    CheckFacesAndRepairPrimitiveTypes(path, *scene);
    scene = importer.ApplyPostProcessing(aiProcess_RemoveComponent | aiProcess_Triangulate);
  }
  if (scene == nullptr) {
    const std::string reason = WithoutPath(importer.GetErrorString(), path);
    // How validation words a file without faces (e.g. only "v" lines) or without meshes.
    if (reason.find("contains no faces") != std::string::npos ||
        reason.find("mNumMeshes is 0") != std::string::npos) {
      FailMeshFile(path, fmt::format("contains no triangles ({})", reason));
    }
    FailMeshFile(path, fmt::format("assimp cannot read it: {}", reason));
  }
  if (!dropped_data_warning.empty()) {
    FailMeshFile(path, fmt::format("malformed mesh: {}", dropped_data_warning));
  }
  ShowStatus(status + ": triangles");
  return *scene;
}

TriangleMesh LoadMeshFile(const std::filesystem::path& path, const Transform& transform,
                          int material) {
  TriangleMesh result;
  Assimp::Importer importer;
  WithMeshFileErrors(path, [&] {
    result = FlattenAssimpScene(path, ReadMeshScene(path, importer, false), transform);
  });
  result.source = path.string();
  result.material = material;
  return result;
}

}  // namespace adaptrace

#pragma once
// Triangle meshes from the files users have: OBJ, PLY, glTF 2.0 (.gltf / .glb), STL and
// Collada (.dae), through assimp. The whole node hierarchy is flattened into one mesh in
// scene space.
// The parts: mesh_guards.h (checks before assimp reads a file), mesh_loader.cpp (assimp's
// import), mesh_flatten.h (assimp's scene into adaptrace's triangles).

#include <adaptrace/scene/mesh_file_error.h>
#include <adaptrace/scene/scene_description.h>

#include <filesystem>
#include <functional>

struct aiScene;
namespace Assimp {
class Importer;
}

namespace adaptrace {

// Loads every triangle of the file, applies each node's own transform and then
// `transform`, and returns positions, triangles and (if the file has them) unit normals.
// Throws MeshFileError (an InputError located in the file, mesh_file_error.h) for a missing,
// unreadable, corrupt or empty mesh, for non-finite coordinates, or for one that does not fit
// in memory. `material` is copied into the result.
TriangleMesh LoadMeshFile(const std::filesystem::path& path, const Transform& transform,
                          int material);

// The parts LoadMeshFile is made of, for readers of whole scenes (gltf_scene.h):
// The file read by `importer` through every input guard; with `whole_scene` its materials,
// textures, texture coordinates, cameras and lights are kept. Throws MeshFileError.
const aiScene& ReadMeshScene(const std::filesystem::path& path, Assimp::Importer& importer,
                             bool whole_scene);
// Runs `read`, turning assimp's exceptions, the memory budget's refusal and running out of
// memory into MeshFileErrors naming `path`.
void WithMeshFileErrors(const std::filesystem::path& path, const std::function<void()>& read);

}  // namespace adaptrace

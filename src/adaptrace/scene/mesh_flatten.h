#pragma once
// Turning what assimp read into adaptrace's triangles: the node hierarchy flattened into one
// mesh in scene space, vertices merged, normals transformed (or repaired where broken).

#include <adaptrace/scene/scene_description.h>

#include <filesystem>
#include <string>

struct aiMesh;
struct aiScene;

namespace adaptrace {

// Every triangle of `scene`, each node's own transform applied and then `transform`:
// positions, triangles and (when every mesh with triangles has them) unit normals. Points and
// lines are skipped. Throws InputError naming `path` for a file without triangles, a face
// referring to a missing vertex, non-finite coordinates, or a mesh beyond the memory budget.
// The result's source and material are left for the caller.
TriangleMesh FlattenAssimpScene(const std::filesystem::path& path, const aiScene& scene,
                                const Transform& transform);

// For a whole scene (gltf_scene.h): only the meshes of assimp material `material` (all when
// -1), with texture coordinates (set 0, v turned back to run down the image as glTF's) when
// every such mesh has them. `allow_empty` returns an empty mesh instead of failing.
struct FlattenOptions {
  int material = -1;
  bool with_uvs = false;
  bool allow_empty = false;
};
TriangleMesh FlattenAssimpScene(const std::filesystem::path& path, const aiScene& scene,
                                const Transform& transform, const FlattenOptions& options);

// "mesh \"NAME\"" or "a mesh", for messages.
std::string AssimpMeshLabel(const aiMesh& mesh);

}  // namespace adaptrace

#include <adaptrace/scene/mesh_file_error.h>
#include <adaptrace/scene/mesh_flatten.h>
#include <adaptrace/util/memory_budget.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

namespace adaptrace {

namespace {

// Row-major 3x4 affine map in double, so chaining node and user transforms loses nothing.
struct Affine {
  std::array<std::array<double, 4>, 3> m{};

  static Affine FromAssimp(const aiMatrix4x4& a) {
    Affine result;
    const ai_real* rows[3] = {a[0], a[1], a[2]};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) result.m[r][c] = rows[r][c];
    }
    return result;
  }

  // The same map as transform.ApplyToPoint, sampled on the basis vectors (it is affine).
  static Affine FromTransform(const Transform& transform) {
    Transform linear_part = transform;
    linear_part.translate = Vec3(0.0f);
    Affine result;
    for (int c = 0; c < 3; ++c) {
      const Vec3 column = linear_part.ApplyToPoint(Vec3(c == 0, c == 1, c == 2));
      for (int r = 0; r < 3; ++r) result.m[r][c] = column[r];
    }
    for (int r = 0; r < 3; ++r) result.m[r][3] = transform.translate[r];
    return result;
  }

  Affine operator*(const Affine& b) const {
    Affine result;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        double sum = c == 3 ? m[r][3] : 0.0;
        for (int k = 0; k < 3; ++k) sum += m[r][k] * b.m[k][c];
        result.m[r][c] = sum;
      }
    }
    return result;
  }

  double Determinant() const {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }

  // Cofactor matrix = det * inverse transpose: the normal transform without dividing by det,
  // so it survives a flattening (singular) scale. Its sign is fixed by the caller.
  Affine NormalMatrix() const {
    Affine result;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
        result.m[r][c] = m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1];
      }
    }
    return result;
  }

  std::array<double, 3> Linear(const aiVector3D& v) const {
    std::array<double, 3> out;
    for (int r = 0; r < 3; ++r) out[r] = m[r][0] * v.x + m[r][1] * v.y + m[r][2] * v.z;
    return out;
  }
};

// One mesh of the file reduced to the vertices its triangles use, exact duplicates merged.
// assimp's JoinIdenticalVertices does the same with epsilon searches and took 75% of the load
// time of a 2M-triangle file; OBJ files reach us with a vertex per triangle corner.
struct IndexedMesh {
  std::vector<uint32_t> sources;                   // assimp vertex index per unique vertex
  std::vector<std::array<uint32_t, 3>> triangles;  // indices into `sources`
};

// The bits a vertex is compared on; -0 and +0 count as the same.
struct VertexKey {
  std::array<uint32_t, 8> bits{};
  VertexKey(const aiMesh& mesh, uint32_t v, bool with_normals, bool with_uvs) {
    const aiVector3D& p = mesh.mVertices[v];
    const aiVector3D n = with_normals ? mesh.mNormals[v] : aiVector3D(0, 0, 0);
    const aiVector3D t = with_uvs ? mesh.mTextureCoords[0][v] : aiVector3D(0, 0, 0);
    const float values[8] = {p.x + 0.0f, p.y + 0.0f, p.z + 0.0f, n.x + 0.0f,
                             n.y + 0.0f, n.z + 0.0f, t.x + 0.0f, t.y + 0.0f};
    std::memcpy(bits.data(), values, sizeof(values));
  }
  bool operator==(const VertexKey&) const = default;
  uint64_t Hash() const {
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (uint32_t b : bits) h = (h ^ b) * 0xFF51AFD7ED558CCDull;
    return h ^ (h >> 32);
  }
};

bool HasUvs(const aiMesh& mesh) { return mesh.HasTextureCoords(0); }

IndexedMesh IndexTriangles(const std::filesystem::path& path, const aiMesh& mesh) {
  const bool with_normals = mesh.HasNormals();
  const bool with_uvs = HasUvs(mesh);
  constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  IndexedMesh result;
  result.triangles.reserve(mesh.mNumFaces);
  std::vector<uint32_t> unique_of(mesh.mNumVertices, kNone);  // assimp vertex -> unique vertex
  // Open addressing over unique vertex numbers; at most half full.
  size_t capacity = 16;
  while (capacity < 2 * static_cast<size_t>(mesh.mNumVertices)) capacity *= 2;
  std::vector<uint32_t> table(capacity, kNone);

  const auto unique_vertex = [&](uint32_t v) {
    if (unique_of[v] != kNone) return unique_of[v];
    const VertexKey key(mesh, v, with_normals, with_uvs);
    for (size_t slot = key.Hash() & (capacity - 1);; slot = (slot + 1) & (capacity - 1)) {
      const uint32_t candidate = table[slot];
      if (candidate == kNone) {
        table[slot] = unique_of[v] = static_cast<uint32_t>(result.sources.size());
        result.sources.push_back(v);
        return unique_of[v];
      }
      if (VertexKey(mesh, result.sources[candidate], with_normals, with_uvs) == key) {
        return unique_of[v] = candidate;
      }
    }
  };

  for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines
    for (unsigned int k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= mesh.mNumVertices) {
        FailMeshFile(
            path, fmt::format("face {} of {} refers to vertex {}, but it has only {} vertices", f,
                              AssimpMeshLabel(mesh), face.mIndices[k], mesh.mNumVertices));
      }
    }
    result.triangles.push_back({unique_vertex(face.mIndices[0]), unique_vertex(face.mIndices[1]),
                                unique_vertex(face.mIndices[2])});
  }
  return result;
}

struct MeshInstance {
  unsigned int mesh;  // index into aiScene::mMeshes
  Affine to_scene;    // node hierarchy, then the user transform
};

// Depth-first over the node tree (iteratively: files can nest deeply), in file order.
std::vector<MeshInstance> CollectMeshInstances(const aiScene& scene, const Affine& user) {
  std::vector<MeshInstance> instances;
  if (scene.mRootNode == nullptr) return instances;
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> pending{
      {scene.mRootNode, scene.mRootNode->mTransformation}};
  while (!pending.empty()) {
    const auto [node, to_file] = pending.back();
    pending.pop_back();
    for (unsigned int i = 0; i < node->mNumMeshes; ++i) {
      const unsigned int index = node->mMeshes[i];
      if (index < scene.mNumMeshes && scene.mMeshes[index] != nullptr) {
        instances.push_back({index, user * Affine::FromAssimp(to_file)});
      }
    }
    for (unsigned int i = node->mNumChildren; i-- > 0;) {
      const aiNode* child = node->mChildren[i];
      if (child != nullptr) pending.emplace_back(child, to_file * child->mTransformation);
    }
  }
  return instances;
}

// Appends one placed mesh. Positions and triangles always; normals when `with_normals`.
void AppendInstance(const std::filesystem::path& path, const aiMesh& mesh,
                    const IndexedMesh& indexed, const Affine& to_scene, bool with_normals,
                    bool with_uvs, TriangleMesh& out) {
  // A mirroring transform reverses the winding; swapping two corners keeps the winding-derived
  // (geometric) normal on the same side as the shading normals.
  const bool mirrors = to_scene.Determinant() < 0;
  Affine normal_matrix = to_scene.NormalMatrix();
  if (mirrors) {
    for (auto& row : normal_matrix.m) {
      for (double& value : row) value = -value;
    }
  }

  const size_t base = out.positions.size();
  for (uint32_t v : indexed.sources) {
    const aiVector3D& p = mesh.mVertices[v];
    const std::array<double, 3> q = to_scene.Linear(p);
    const Vec3 position(static_cast<float>(q[0] + to_scene.m[0][3]),
                        static_cast<float>(q[1] + to_scene.m[1][3]),
                        static_cast<float>(q[2] + to_scene.m[2][3]));
    if (!IsFinite(position)) {
      const bool file_value_finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
      FailMeshFile(path, fmt::format("vertex {} of {} has a non-finite coordinate ({}, {}, {}){}",
                                     v, AssimpMeshLabel(mesh), p.x, p.y, p.z,
                                     file_value_finite ? " after the transform" : ""));
    }
    out.positions.push_back(position);
  }

  if (with_uvs) {
    for (uint32_t v : indexed.sources) {
      const aiVector3D& t = mesh.mTextureCoords[0][v];
      // assimp turned glTF's v upwards (OpenGL's convention); turned back here.
      out.uvs.push_back({t.x, 1 - t.y});
      if (!std::isfinite(t.x) || !std::isfinite(t.y)) {
        FailMeshFile(path, fmt::format("texture coordinate {} of {} is not finite ({}, {})", v,
                                       AssimpMeshLabel(mesh), t.x, t.y));
      }
    }
  }

  std::vector<uint32_t> bad_normals;  // zero, non-finite or collapsed by the transform
  if (with_normals) {
    for (uint32_t v : indexed.sources) {
      const std::array<double, 3> n = normal_matrix.Linear(mesh.mNormals[v]);
      const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (length > 0 && std::isfinite(length)) {
        out.normals.emplace_back(static_cast<float>(n[0] / length),
                                 static_cast<float>(n[1] / length),
                                 static_cast<float>(n[2] / length));
      } else {
        bad_normals.push_back(static_cast<uint32_t>(out.normals.size()));
        out.normals.emplace_back(0.0f, 0.0f, 0.0f);
      }
    }
  }

  const size_t first_triangle = out.triangles.size();
  for (const auto& [a, b, c] : indexed.triangles) {
    const auto pa = static_cast<uint32_t>(base + a);
    const auto pb = static_cast<uint32_t>(base + b);
    const auto pc = static_cast<uint32_t>(base + c);
    out.triangles.push_back(mirrors ? std::array<uint32_t, 3>{pa, pc, pb}
                                    : std::array<uint32_t, 3>{pa, pb, pc});
  }

  // Broken normals fall back to the area-weighted normal of the triangles around the vertex.
  if (!bad_normals.empty()) {
    std::vector<bool> is_bad(indexed.sources.size(), false);
    for (uint32_t v : bad_normals) is_bad[v - base] = true;
    for (size_t t = first_triangle; t < out.triangles.size(); ++t) {
      const auto& [a, b, c] = out.triangles[t];
      const Vec3 area_normal =
          Cross(out.positions[b] - out.positions[a], out.positions[c] - out.positions[a]);
      for (uint32_t corner : {a, b, c}) {
        if (is_bad[corner - base]) out.normals[corner] += area_normal;
      }
    }
    for (uint32_t v : bad_normals) {
      // In double: the sum of huge triangles' area normals can be so long that 1 / length
      // is a subnormal float, and a float division came out 0.7% short of unit length.
      const Vec3& sum = out.normals[v];
      const double x = sum.x, y = sum.y, z = sum.z;
      const double length = std::sqrt(x * x + y * y + z * z);
      // Only zero-area triangles touch this vertex, so any unit vector will do.
      out.normals[v] = length > 0 && std::isfinite(length)
                           ? Vec3(static_cast<float>(x / length), static_cast<float>(y / length),
                                  static_cast<float>(z / length))
                           : Vec3(0.0f, 0.0f, 1.0f);
    }
  }
}

}  // namespace

std::string AssimpMeshLabel(const aiMesh& mesh) {
  return mesh.mName.length > 0 ? fmt::format("mesh \"{}\"", mesh.mName.C_Str()) : "a mesh";
}

TriangleMesh FlattenAssimpScene(const std::filesystem::path& path, const aiScene& scene,
                                const Transform& transform) {
  return FlattenAssimpScene(path, scene, transform, FlattenOptions{});
}

TriangleMesh FlattenAssimpScene(const std::filesystem::path& path, const aiScene& scene,
                                const Transform& transform, const FlattenOptions& options) {
  TriangleMesh result;
  std::vector<MeshInstance> instances =
      CollectMeshInstances(scene, Affine::FromTransform(transform));
  if (options.material >= 0) {
    std::erase_if(instances, [&](const MeshInstance& instance) {
      return static_cast<int>(scene.mMeshes[instance.mesh]->mMaterialIndex) != options.material;
    });
  }
  // Each mesh is indexed once, however many nodes place it.
  std::vector<IndexedMesh> indexed(scene.mNumMeshes);
  std::vector<bool> is_indexed(scene.mNumMeshes, false);
  size_t vertex_count = 0, triangle_count = 0;
  // Normals are all or nothing; a mesh without them is shaded flat by the renderer.
  bool with_normals = true;
  bool with_uvs = options.with_uvs;
  for (const MeshInstance& instance : instances) {
    const aiMesh& mesh = *scene.mMeshes[instance.mesh];
    if (!is_indexed[instance.mesh]) {
      indexed[instance.mesh] = IndexTriangles(path, mesh);
      is_indexed[instance.mesh] = true;
    }
    vertex_count += indexed[instance.mesh].sources.size();
    triangle_count += indexed[instance.mesh].triangles.size();
    if (!indexed[instance.mesh].triangles.empty()) {
      with_normals = with_normals && mesh.HasNormals();
      with_uvs = with_uvs && HasUvs(mesh);
    }
  }
  if (triangle_count == 0 && options.allow_empty) return result;
  if (triangle_count == 0) {
    bool any_faces = false;
    for (unsigned int i = 0; i < scene.mNumMeshes; ++i) {
      any_faces = any_faces || scene.mMeshes[i]->mNumFaces > 0;
    }
    FailMeshFile(
        path, any_faces ? "contains no triangles (only points or lines)" : "contains no triangles");
  }
  if (vertex_count > std::numeric_limits<uint32_t>::max()) {
    FailMeshFile(
        path, fmt::format("has {} vertices, more than 32-bit indices can address", vertex_count));
  }
  // Our copy, Embree's and the BVH are still to come: refuse now if they cannot fit.
  MemoryEstimate estimate;
  estimate.Add(fmt::format("{} triangles and their BVH", triangle_count),
               MeshBytes(vertex_count, triangle_count));
  CheckMemory(estimate, path.string());
  result.positions.reserve(vertex_count);
  if (with_normals) result.normals.reserve(vertex_count);
  if (with_uvs) result.uvs.reserve(vertex_count);
  result.triangles.reserve(triangle_count);
  for (const MeshInstance& instance : instances) {
    AppendInstance(path, *scene.mMeshes[instance.mesh], indexed[instance.mesh], instance.to_scene,
                   with_normals, with_uvs, result);
  }
  return result;
}

}  // namespace adaptrace

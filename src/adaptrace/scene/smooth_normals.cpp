#include <adaptrace/scene/smooth_normals.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace adaptrace {

namespace {

struct Vec3d {
  double x = 0, y = 0, z = 0;
};

Vec3d ToDouble(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3d Minus(const Vec3d& a, const Vec3d& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double Dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3d Cross(const Vec3d& a, const Vec3d& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double Length(const Vec3d& v) { return std::sqrt(Dot(v, v)); }

// Unit normal of v, or nothing for a zero or non-finite vector.
bool Normalized(const Vec3d& v, Vec3d& unit) {
  const double length = Length(v);
  if (!(length > 0) || !std::isfinite(length)) return false;
  unit = {v.x / length, v.y / length, v.z / length};
  return true;
}

// A number per distinct position value (-0 and +0 the same), in order of first use.
std::vector<uint32_t> PositionIds(const std::vector<Vec3>& positions) {
  struct Key {
    std::array<uint32_t, 3> bits;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    size_t operator()(const Key& key) const {
      uint64_t h = 0x9E3779B97F4A7C15ull;
      for (uint32_t b : key.bits) h = (h ^ b) * 0xFF51AFD7ED558CCDull;
      return static_cast<size_t>(h ^ (h >> 32));
    }
  };
  std::unordered_map<Key, uint32_t, Hash> ids;
  ids.reserve(positions.size());
  std::vector<uint32_t> result(positions.size());
  for (size_t v = 0; v < positions.size(); ++v) {
    const float values[3] = {positions[v].x + 0.0f, positions[v].y + 0.0f, positions[v].z + 0.0f};
    Key key;
    std::memcpy(key.bits.data(), values, sizeof(values));
    result[v] = ids.emplace(key, static_cast<uint32_t>(ids.size())).first->second;
  }
  return result;
}

// Union-find over the corners (3 per triangle), path halving.
class CornerSets {
 public:
  explicit CornerSets(size_t corners) : parent_(corners) {
    for (size_t c = 0; c < corners; ++c) parent_[c] = static_cast<uint32_t>(c);
  }
  uint32_t Find(uint32_t c) {
    while (parent_[c] != c) c = parent_[c] = parent_[parent_[c]];
    return c;
  }
  void Join(uint32_t a, uint32_t b) {
    a = Find(a), b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);  // the first corner stays the root
  }

 private:
  std::vector<uint32_t> parent_;
};

}  // namespace

void ComputeSmoothNormals(TriangleMesh& mesh, float crease_angle_degrees) {
  const size_t triangle_count = mesh.triangles.size();
  if (3 * triangle_count > std::numeric_limits<uint32_t>::max()) {
    throw std::length_error("too many triangles to compute smooth normals");
  }
  const std::vector<uint32_t> position_id = PositionIds(mesh.positions);

  // Unit normal per triangle; `has_normal[t]` false for a triangle of no area.
  std::vector<Vec3d> normal(triangle_count);
  std::vector<bool> has_normal(triangle_count);
  for (size_t t = 0; t < triangle_count; ++t) {
    const auto& [a, b, c] = mesh.triangles[t];
    const Vec3d pa = ToDouble(mesh.positions[a]);
    has_normal[t] = Normalized(
        Cross(Minus(ToDouble(mesh.positions[b]), pa), Minus(ToDouble(mesh.positions[c]), pa)),
        normal[t]);
  }

  // Every edge of every triangle, as the pair of position numbers (smaller first); sorting
  // brings the triangles that share an edge together.
  struct Edge {
    uint64_t key;
    uint32_t triangle;
    uint8_t from, to;  // the corners of `triangle` at the edge's ends
    bool operator<(const Edge& o) const {
      return key != o.key ? key < o.key : triangle < o.triangle;
    }
  };
  std::vector<Edge> edges;
  edges.reserve(3 * triangle_count);
  for (size_t t = 0; t < triangle_count; ++t) {
    if (!has_normal[t]) continue;
    for (uint8_t k = 0; k < 3; ++k) {
      const uint8_t next = (k + 1) % 3;
      uint64_t p = position_id[mesh.triangles[t][k]], q = position_id[mesh.triangles[t][next]];
      if (p == q) continue;
      const bool swap = p > q;
      if (swap) std::swap(p, q);
      edges.push_back({p << 32 | q, static_cast<uint32_t>(t), swap ? next : k, swap ? k : next});
    }
  }
  std::sort(edges.begin(), edges.end());

  // Triangles across an edge within the crease angle smooth their corners at both ends.
  const double cos_crease =
      std::cos(std::clamp(double(crease_angle_degrees), 0.0, 180.0) * std::numbers::pi / 180);
  constexpr double kParallel = 1e-12;  // so that a crease of 0 still joins coplanar triangles
  CornerSets sets(3 * triangle_count);
  for (size_t first = 0; first < edges.size();) {
    size_t end = first + 1;
    while (end < edges.size() && edges[end].key == edges[first].key) ++end;
    // Usually two triangles; an edge of more (non-manifold) joins each pair within the angle.
    for (size_t i = first; i < end; ++i) {
      for (size_t j = i + 1; j < end; ++j) {
        const Edge& e = edges[i];
        const Edge& f = edges[j];
        if (Dot(normal[e.triangle], normal[f.triangle]) < cos_crease - kParallel) continue;
        sets.Join(3 * e.triangle + e.from, 3 * f.triangle + f.from);
        sets.Join(3 * e.triangle + e.to, 3 * f.triangle + f.to);
      }
    }
    first = end;
  }

  // One vertex per set of corners, numbered in order of first use; its normal sums the
  // corners' triangle normals, each weighted by the corner's angle.
  constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> vertex_of_root(3 * triangle_count, kNone);
  std::vector<Vec3> positions;
  std::vector<Vec3d> sums;
  std::vector<std::array<uint32_t, 3>> triangles(triangle_count);
  for (size_t t = 0; t < triangle_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t root = sets.Find(static_cast<uint32_t>(3 * t + k));
      if (vertex_of_root[root] == kNone) {
        vertex_of_root[root] = static_cast<uint32_t>(positions.size());
        positions.push_back(mesh.positions[mesh.triangles[t][k]]);
        sums.push_back({});
      }
      const uint32_t vertex = vertex_of_root[root];
      triangles[t][k] = vertex;
      if (!has_normal[t]) continue;
      const Vec3d p = ToDouble(mesh.positions[mesh.triangles[t][k]]);
      const Vec3d to_next = Minus(ToDouble(mesh.positions[mesh.triangles[t][(k + 1) % 3]]), p);
      const Vec3d to_prev = Minus(ToDouble(mesh.positions[mesh.triangles[t][(k + 2) % 3]]), p);
      const double angle = std::atan2(Length(Cross(to_next, to_prev)), Dot(to_next, to_prev));
      sums[vertex].x += angle * normal[t].x;
      sums[vertex].y += angle * normal[t].y;
      sums[vertex].z += angle * normal[t].z;
    }
  }

  std::vector<Vec3> normals(positions.size());
  for (size_t v = 0; v < positions.size(); ++v) {
    Vec3d unit;
    normals[v] = Normalized(sums[v], unit)
                     ? Vec3(static_cast<float>(unit.x), static_cast<float>(unit.y),
                            static_cast<float>(unit.z))
                     : Vec3(0.0f, 0.0f, 1.0f);
  }
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
  mesh.triangles = std::move(triangles);
}

}  // namespace adaptrace

#include <adaptrace/accel/accelerator.h>
#include <adaptrace/accel/box_tree.h>
#include <adaptrace/accel/light_volume.h>
#include <adaptrace/packets/simd_lanes.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

namespace adaptrace {

namespace {

// What an Embree geometry stands for, so a hit can be turned into a SurfaceHit.
enum class GeometryKind { kSpheres, kQuads, kMesh, kTriangleLights };

struct GeometryRecord {
  GeometryKind kind = GeometryKind::kSpheres;
  std::vector<int> sphere_index;       // kSpheres: primID -> SceneDescription::spheres index
  std::vector<Vec3> quad_normal;       // kQuads: primID -> unit normal
  std::vector<Vec3> quad_corner;       // kQuads: primID -> corner (of a static quad)
  std::vector<float> quad_scale;       // kQuads: primID -> largest of |edge_u| + |edge_v| per axis
  bool moving = false;                 // two time steps: hits are not put back on the surface
  std::vector<int> quad_material;      // kQuads: primID -> material (-1 for a light)
  std::vector<int> quad_light;         // kQuads: primID -> light index or -1
  std::vector<float> quad_uv_density;  // kQuads: primID -> 1 / sqrt(area) (uv spans [0, 1])
  std::vector<bool> sphere_textured;   // kSpheres: primID -> whether its material is
  int mesh_index = -1;                 // kMesh
  // kQuads, kMesh: the vertex buffer of each time step (float3), for volume queries.
  std::array<const float*, 2> vertices{};
  int first_light = 0;  // kTriangleLights: light index of primID 0
};

void ThrowOnDeviceError(void* user, RTCError code, const char* message) {
  auto* last_error = static_cast<std::string*>(user);
  if (code != RTC_ERROR_NONE) *last_error = message ? message : "unknown Embree error";
}

// Fewer active shadow rays than this go to Embree one by one.
constexpr int kMinOcclusionPacket = 2;

// origin + t * direction carries rounding errors of the size of |origin| and t, whatever
// the surface's own size (a camera 1e4 away gives a unit sphere's points errors of 1e-3).
// Static surfaces put the point back on themselves in double precision, so only the
// point's own rounding remains; see SurfaceHit::scale.
Vec3 OntoPlane(const Vec3& p, const Vec3& on_plane, const Vec3& unit_normal) {
  const double distance = (double(p.x) - on_plane.x) * unit_normal.x +
                          (double(p.y) - on_plane.y) * unit_normal.y +
                          (double(p.z) - on_plane.z) * unit_normal.z;
  return Vec3(static_cast<float>(p.x - distance * unit_normal.x),
              static_cast<float>(p.y - distance * unit_normal.y),
              static_cast<float>(p.z - distance * unit_normal.z));
}

Vec3 OntoSphere(const Vec3& p, const Vec3& centre, float radius) {
  const double dx = double(p.x) - centre.x, dy = double(p.y) - centre.y,
               dz = double(p.z) - centre.z;
  const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(length > 0)) return p;
  const double s = radius / length;
  return Vec3(static_cast<float>(centre.x + dx * s), static_cast<float>(centre.y + dy * s),
              static_cast<float>(centre.z + dz * s));
}

Vec3 AbsVec(const Vec3& v) { return Vec3(std::abs(v.x), std::abs(v.y), std::abs(v.z)); }

void FillRay(const Ray& r, RTCRay* out) {
  out->org_x = r.origin.x, out->org_y = r.origin.y, out->org_z = r.origin.z;
  out->dir_x = r.direction.x, out->dir_y = r.direction.y, out->dir_z = r.direction.z;
  out->tnear = r.tmin, out->tfar = r.tmax, out->time = r.time;
  out->mask = 0xffffffffu, out->id = 0, out->flags = 0;
}

}  // namespace

struct Accelerator::Impl {
  const SceneDescription& scene;
  RTCDevice device = nullptr;
  RTCScene rtc_scene = nullptr;
  std::string last_error;
  std::vector<GeometryRecord> records;  // indexed by Embree geomID
  float shutter_open, shutter_length;

  explicit Impl(const SceneDescription& s)
      : scene(s),
        shutter_open(s.camera.shutter_open),
        shutter_length(s.camera.shutter_close - s.camera.shutter_open) {}

  ~Impl() {
    if (rtc_scene) rtcReleaseScene(rtc_scene);
    if (device) rtcReleaseDevice(device);
  }

  void CheckError(const char* what) {
    if (!last_error.empty())
      throw std::runtime_error(std::string("Embree: ") + what + ": " + last_error);
  }

  bool Textured(int material) const {
    return material >= 0 && material < static_cast<int>(scene.materials.size()) &&
           scene.materials[material].textures.Any();
  }

  // Objects that move get two time steps (shutter open and close); Embree interpolates.
  static bool Moves(const Vec3& velocity) { return !(velocity == Vec3(0.0f)); }
  Vec3 OffsetAtStep(const Vec3& velocity, int step) const {
    return velocity * (shutter_open + shutter_length * static_cast<float>(step));
  }

  unsigned Attach(RTCGeometry geometry, GeometryRecord record) {
    rtcCommitGeometry(geometry);
    const unsigned id = rtcAttachGeometry(rtc_scene, geometry);
    rtcReleaseGeometry(geometry);
    CheckError("building geometry");
    if (records.size() <= id) records.resize(id + 1);
    records[id] = std::move(record);
    return id;
  }

  void AddSpheres(bool moving) {
    GeometryRecord record;
    record.kind = GeometryKind::kSpheres;
    record.moving = moving;
    for (size_t i = 0; i < scene.spheres.size(); ++i)
      if (Moves(scene.spheres[i].velocity) == moving) {
        record.sphere_index.push_back(static_cast<int>(i));
        record.sphere_textured.push_back(Textured(scene.spheres[i].material));
      }
    if (record.sphere_index.empty()) return;
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    const int steps = moving ? 2 : 1;
    rtcSetGeometryTimeStepCount(geometry, steps);
    for (int step = 0; step < steps; ++step) {
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, step,
                                                            RTC_FORMAT_FLOAT4, 4 * sizeof(float),
                                                            record.sphere_index.size()));
      for (size_t k = 0; k < record.sphere_index.size(); ++k) {
        const Sphere& s = scene.spheres[record.sphere_index[k]];
        const Vec3 c = s.center + (moving ? OffsetAtStep(s.velocity, step) : Vec3(0.0f));
        v[4 * k + 0] = c.x, v[4 * k + 1] = c.y, v[4 * k + 2] = c.z, v[4 * k + 3] = s.radius;
      }
    }
    Attach(geometry, std::move(record));
  }

  struct QuadSource {
    Vec3 corner, edge_u, edge_v, velocity;
    int material, light;
  };

  void AddQuads(bool moving) {
    std::vector<QuadSource> quads;
    for (const Quad& q : scene.quads)
      if (Moves(q.velocity) == moving)
        quads.push_back({q.corner, q.edge_u, q.edge_v, q.velocity, q.material, -1});
    if (!moving)  // quad lights are visible, static emitters
      for (size_t i = 0; i < scene.quad_lights.size(); ++i) {
        const QuadLight& l = scene.quad_lights[i];
        quads.push_back({l.corner, l.edge_u, l.edge_v, Vec3(0.0f), -1, static_cast<int>(i)});
      }
    if (quads.empty()) return;
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_QUAD);
    const int steps = moving ? 2 : 1;
    rtcSetGeometryTimeStepCount(geometry, steps);
    GeometryRecord record;
    for (int step = 0; step < steps; ++step) {
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, step,
                                                            RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                            4 * quads.size()));
      record.vertices[step] = v;
      for (size_t k = 0; k < quads.size(); ++k) {
        const QuadSource& q = quads[k];
        const Vec3 base = q.corner + (moving ? OffsetAtStep(q.velocity, step) : Vec3(0.0f));
        const Vec3 corners[4] = {base, base + q.edge_u, base + q.edge_u + q.edge_v,
                                 base + q.edge_v};
        for (int c = 0; c < 4; ++c) {
          v[3 * (4 * k + c) + 0] = corners[c].x;
          v[3 * (4 * k + c) + 1] = corners[c].y;
          v[3 * (4 * k + c) + 2] = corners[c].z;
        }
      }
    }
    auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(unsigned), quads.size()));
    record.kind = GeometryKind::kQuads;
    record.moving = moving;
    for (size_t k = 0; k < quads.size(); ++k) {
      for (unsigned c = 0; c < 4; ++c) index[4 * k + c] = static_cast<unsigned>(4 * k + c);
      record.quad_normal.push_back(Normalize(Cross(quads[k].edge_u, quads[k].edge_v)));
      record.quad_corner.push_back(quads[k].corner);
      record.quad_scale.push_back(MaxComponent(AbsVec(quads[k].edge_u) + AbsVec(quads[k].edge_v)));
      record.quad_material.push_back(quads[k].material);
      record.quad_light.push_back(quads[k].light);
      record.quad_uv_density.push_back(1 /
                                       std::sqrt(Length(Cross(quads[k].edge_u, quads[k].edge_v))));
    }
    Attach(geometry, std::move(record));
  }

  void AddMesh(int mesh_index) {
    const TriangleMesh& mesh = scene.meshes[mesh_index];
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    const bool moving = Moves(mesh.velocity);
    const int steps = moving ? 2 : 1;
    rtcSetGeometryTimeStepCount(geometry, steps);
    GeometryRecord record;
    for (int step = 0; step < steps; ++step) {
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, step,
                                                            RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                            mesh.positions.size()));
      record.vertices[step] = v;
      const Vec3 offset = moving ? OffsetAtStep(mesh.velocity, step) : Vec3(0.0f);
      for (size_t k = 0; k < mesh.positions.size(); ++k) {
        const Vec3 p = mesh.positions[k] + offset;
        v[3 * k + 0] = p.x, v[3 * k + 1] = p.y, v[3 * k + 2] = p.z;
      }
    }
    auto* index = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    for (size_t k = 0; k < mesh.triangles.size(); ++k)
      for (int c = 0; c < 3; ++c) index[3 * k + c] = mesh.triangles[k][c];
    record.kind = GeometryKind::kMesh;
    record.mesh_index = mesh_index;
    record.moving = moving;
    Attach(geometry, std::move(record));
  }

  // Volume queries (MayBlock): every primitive (spheres, quads and their lights, meshes,
  // triangle lights) in a BoxTree of its bounds over the whole shutter, built at the first
  // query: renders that never ask do not pay for it.
  struct VolumeItem {
    uint32_t geom, prim;
  };
  BoxTree volume_tree;
  std::vector<VolumeItem> volume_items;
  std::once_flag volume_tree_built;

  // Sphere k's centre at shutter fraction `time`.
  Vec3 SphereCentre(const Sphere& s, float time) const {
    return s.center + s.velocity * (shutter_open + shutter_length * time);
  }

  // Vertex `index` of a quad or mesh geometry at shutter fraction `time`.
  static Vec3 VertexAt(const GeometryRecord& record, unsigned index, float time) {
    const float* v0 = record.vertices[0] + 3 * index;
    const Vec3 a(v0[0], v0[1], v0[2]);
    if (!record.moving) return a;
    const float* v1 = record.vertices[1] + 3 * index;
    return a + (Vec3(v1[0], v1[1], v1[2]) - a) * time;
  }

  // The polygon of item (geom, prim) at `time` into v (its vertex count), or 0 for a sphere.
  int PolygonAt(const GeometryRecord& record, unsigned prim, float time, Vec3* v) const {
    switch (record.kind) {
      case GeometryKind::kQuads:
        for (unsigned c = 0; c < 4; ++c) v[c] = VertexAt(record, 4 * prim + c, time);
        return 4;
      case GeometryKind::kMesh: {
        const auto& tri = scene.meshes[record.mesh_index].triangles[prim];
        for (int c = 0; c < 3; ++c) v[c] = VertexAt(record, tri[c], time);
        return 3;
      }
      case GeometryKind::kTriangleLights:
        for (int c = 0; c < 3; ++c) v[c] = scene.triangle_lights[prim].vertices[c];
        return 3;
      case GeometryKind::kSpheres:
        break;
    }
    return 0;
  }

  // The light index of a primitive that is a light, else -1.
  static int LightOf(const GeometryRecord& record, unsigned prim) {
    if (record.kind == GeometryKind::kQuads) return record.quad_light[prim];
    if (record.kind == GeometryKind::kTriangleLights)
      return record.first_light + static_cast<int>(prim);
    return -1;
  }

  void BuildVolumeTree() {
    std::vector<Box> boxes;
    for (size_t g = 0; g < records.size(); ++g) {
      const GeometryRecord& record = records[g];
      size_t count = 0;
      switch (record.kind) {
        case GeometryKind::kSpheres:
          count = record.sphere_index.size();
          break;
        case GeometryKind::kQuads:
          count = record.quad_normal.size();
          break;
        case GeometryKind::kMesh:
          count = scene.meshes[record.mesh_index].triangles.size();
          break;
        case GeometryKind::kTriangleLights:
          count = scene.triangle_lights.size();
          break;
      }
      for (size_t k = 0; k < count; ++k) {
        const unsigned prim = static_cast<unsigned>(k);
        Box box{Vec3(std::numeric_limits<float>::infinity()),
                Vec3(-std::numeric_limits<float>::infinity())};
        // The bounds at both ends of the shutter hold every time between (linear motion);
        // a little more for the rounding of the positions in between.
        for (const float time : {0.0f, 1.0f}) {
          if (record.kind == GeometryKind::kSpheres) {
            const Sphere& s = scene.spheres[record.sphere_index[k]];
            const Vec3 c = SphereCentre(s, time);
            const float r = s.radius * 1.0001f + 1e-6f * MaxAbsComponent(c);
            box.lo = Min(box.lo, c - Vec3(r)), box.hi = Max(box.hi, c + Vec3(r));
            continue;
          }
          Vec3 v[4];
          const int n = PolygonAt(record, prim, time, v);
          for (int i = 0; i < n; ++i) box.lo = Min(box.lo, v[i]), box.hi = Max(box.hi, v[i]);
        }
        if (record.moving) {
          const float pad = 1e-6f * std::max(MaxAbsComponent(box.lo), MaxAbsComponent(box.hi));
          box.lo = box.lo - Vec3(pad), box.hi = box.hi + Vec3(pad);
        }
        boxes.push_back(box);
        volume_items.push_back({static_cast<uint32_t>(g), prim});
      }
    }
    volume_tree.Build(boxes);
  }

  // More primitives than this near the pyramid: give up and call it blocked (sampling is
  // then the safe answer, and the query's cost stays bounded in big scenes).
  static constexpr int kMaxTestedPrimitives = 48;

  // Triangle lights: static, visible emitters like the quad lights; their hits' light index
  // follows the quad lights' (SurfaceHit::light).
  void AddTriangleLights() {
    const auto& lights = scene.triangle_lights;
    if (lights.empty()) return;
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          3 * lights.size()));
    auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), lights.size()));
    for (size_t k = 0; k < lights.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        const Vec3& p = lights[k].vertices[c];
        v[9 * k + 3 * c + 0] = p.x, v[9 * k + 3 * c + 1] = p.y, v[9 * k + 3 * c + 2] = p.z;
        index[3 * k + c] = static_cast<unsigned>(3 * k + c);
      }
    GeometryRecord record;
    record.kind = GeometryKind::kTriangleLights;
    record.first_light = static_cast<int>(scene.quad_lights.size());
    Attach(geometry, std::move(record));
  }

  // Embree gives geomID, primID, u, v and Ng; turn them into what shading needs. Always
  // inlined: in IntersectPacket's loop the hit then goes from registers into the lane arrays,
  // and the lanes' decoding overlaps (called, it made glossy renders 7-9% slower).
  [[gnu::always_inline]] SurfaceHit FillHit(const Ray& ray, float t, unsigned geom_id,
                                            unsigned prim_id, float u, float v,
                                            const Vec3& embree_ng) const {
    const GeometryRecord& record = records[geom_id];
    Vec3 point = ray.origin + ray.direction * t;
    Vec3 geometric_normal, shading_normal;
    int material = 0, light = -1;
    float scale = 0;
    float tex_u = 0, tex_v = 0, uv_density = 0;
    switch (record.kind) {
      case GeometryKind::kSpheres: {
        const Sphere& s = scene.spheres[record.sphere_index[prim_id]];
        geometric_normal = Normalize(embree_ng);
        shading_normal = geometric_normal;
        material = s.material;
        if (!record.moving) point = OntoSphere(point, s.center, s.radius);
        scale = s.radius;
        if (record.sphere_textured[prim_id]) {  // longitude and latitude, +y up
          tex_u = 0.5f + std::atan2(geometric_normal.z, -geometric_normal.x) / (2 * kPi);
          tex_v = std::acos(std::clamp(geometric_normal.y, -1.0f, 1.0f)) / kPi;
          uv_density = 1 / (kPi * std::sqrt(2.0f) * s.radius);
        }
        break;
      }
      case GeometryKind::kQuads:
        geometric_normal = record.quad_normal[prim_id];
        shading_normal = geometric_normal;
        material = record.quad_material[prim_id];
        light = record.quad_light[prim_id];
        if (!record.moving) point = OntoPlane(point, record.quad_corner[prim_id], geometric_normal);
        scale = record.quad_scale[prim_id];
        tex_u = u, tex_v = 1 - v;  // Embree's bilinear (u, v); the image upright on the quad
        uv_density = record.quad_uv_density[prim_id];
        break;
      case GeometryKind::kMesh: {
        const TriangleMesh& mesh = scene.meshes[record.mesh_index];
        const auto& tri = mesh.triangles[prim_id];
        const Vec3 p0 = mesh.positions[tri[0]];
        const Vec3 e1 = mesh.positions[tri[1]] - p0, e2 = mesh.positions[tri[2]] - p0;
        geometric_normal = Normalize(Cross(e1, e2));
        if (!record.moving) point = OntoPlane(point, p0, geometric_normal);
        scale = MaxComponent(Max(AbsVec(e1), AbsVec(e2)));
        shading_normal = geometric_normal;
        if (!mesh.normals.empty()) {
          const Vec3 interpolated = mesh.normals[tri[0]] * (1 - u - v) + mesh.normals[tri[1]] * u +
                                    mesh.normals[tri[2]] * v;
          const float length = Length(interpolated);
          if (length > 1e-8f) shading_normal = interpolated / length;
        }
        material = mesh.material;
        if (!mesh.uvs.empty()) {
          const auto& t0 = mesh.uvs[tri[0]];
          const auto& t1 = mesh.uvs[tri[1]];
          const auto& t2 = mesh.uvs[tri[2]];
          tex_u = t0[0] * (1 - u - v) + t1[0] * u + t2[0] * v;
          tex_v = t0[1] * (1 - u - v) + t1[1] * u + t2[1] * v;
          const float uv_area =
              std::abs((t1[0] - t0[0]) * (t2[1] - t0[1]) - (t2[0] - t0[0]) * (t1[1] - t0[1]));
          const float area = Length(Cross(e1, e2));
          uv_density = area > 0 ? std::sqrt(uv_area / area) : 0;
        }
        break;
      }
      case GeometryKind::kTriangleLights: {
        const auto& tri = scene.triangle_lights[prim_id].vertices;
        const Vec3 e1 = tri[1] - tri[0], e2 = tri[2] - tri[0];
        geometric_normal = Normalize(Cross(e1, e2));
        shading_normal = geometric_normal;
        point = OntoPlane(point, tri[0], geometric_normal);
        scale = MaxComponent(Max(AbsVec(e1), AbsVec(e2)));
        material = -1;
        light = record.first_light + static_cast<int>(prim_id);
        break;
      }
    }
    // Moving surfaces keep origin + t * direction and its errors.
    if (record.moving)
      scale = std::max(scale, MaxAbsComponent(ray.origin) + t * MaxAbsComponent(ray.direction));
    scale = std::max(scale, MaxAbsComponent(point));
    return {t,     point, geometric_normal, shading_normal, material, light, scale,
            tex_u, tex_v, uv_density};
  }

  // The hit in three stores where built for AVX (its first eight floats, the next four, the
  // scale): shading reads it as whole vectors (docs/benchmarks.md, "Stores and loads").
  static void StoreHit(const SurfaceHit& h, SurfaceHit* out) {
#if defined(ADAPTRACE_SIMD_8)
    static_assert(offsetof(SurfaceHit, shading_normal) == 28 && offsetof(SurfaceHit, light) == 44 &&
                  offsetof(SurfaceHit, scale) == 48);
    auto* floats = reinterpret_cast<float*>(out);
    simd::Store(floats,
                simd::LanesOf(h.t, h.point.x, h.point.y, h.point.z, h.geometric_normal.x,
                              h.geometric_normal.y, h.geometric_normal.z, h.shading_normal.x));
    simd::Store(floats + 8,
                simd::LanesOf(h.shading_normal.y, h.shading_normal.z,
                              std::bit_cast<float>(h.material), std::bit_cast<float>(h.light)));
    out->scale = h.scale;
    out->u = h.u, out->v = h.v, out->uv_density = h.uv_density;
#else
    *out = h;
#endif
  }
};

Accelerator::Accelerator(const SceneDescription& scene) : impl_(std::make_unique<Impl>(scene)) {
  Impl& m = *impl_;
  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(m.device, ThrowOnDeviceError, &m.last_error);
  m.rtc_scene = rtcNewScene(m.device);
  rtcSetSceneBuildQuality(m.rtc_scene, RTC_BUILD_QUALITY_HIGH);
  // Watertight intersection: without it a ray exactly on the shared diagonal of a quad's
  // two triangles (or a mesh edge) can slip through and leave a hole.
  rtcSetSceneFlags(m.rtc_scene, RTC_SCENE_FLAG_ROBUST);
  m.CheckError("creating the scene");
  for (bool moving : {false, true}) {
    m.AddSpheres(moving);
    m.AddQuads(moving);
  }
  for (size_t i = 0; i < scene.meshes.size(); ++i) m.AddMesh(static_cast<int>(i));
  m.AddTriangleLights();
  rtcCommitScene(m.rtc_scene);
  m.CheckError("building the BVH");
}

Accelerator::~Accelerator() = default;

namespace {
// One closest-hit query, as Embree answers it (geomID invalid when nothing was hit).
RTCRayHit TraceClosest(RTCScene scene, const Ray& ray) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit;
  FillRay(ray, &rayhit.ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &context, &rayhit);
  return rayhit;
}
}  // namespace

bool Accelerator::Intersect(const Ray& ray, SurfaceHit* hit) const {
  const RTCRayHit rayhit = TraceClosest(impl_->rtc_scene, ray);
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  Impl::StoreHit(
      impl_->FillHit(ray, rayhit.ray.tfar, rayhit.hit.geomID, rayhit.hit.primID, rayhit.hit.u,
                     rayhit.hit.v, Vec3(rayhit.hit.Ng_x, rayhit.hit.Ng_y, rayhit.hit.Ng_z)),
      hit);
  return true;
}

bool Accelerator::IntersectRaw(const Ray& ray) const {
  return TraceClosest(impl_->rtc_scene, ray).hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

bool Accelerator::Occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  FillRay(ray, &r);
  rtcOccluded1(impl_->rtc_scene, &context, &r);
  return r.tfar < 0;  // Embree sets tfar to -inf on a hit
}

bool Accelerator::MayBlock(const LightPyramid& pyramid, float time, int light) const {
  Impl& m = *impl_;
  std::call_once(m.volume_tree_built, [&] { m.BuildVolumeTree(); });
  const PyramidTester tester(pyramid);
  int tested = 0;
  return m.volume_tree.Any(
      [&](const Vec3& lo, const Vec3& hi) { return tester.BoxMayTouch(lo, hi); },
      [&](uint32_t item) {
        const Impl::VolumeItem& at = m.volume_items[item];
        const GeometryRecord& record = m.records[at.geom];
        if (Impl::LightOf(record, at.prim) == light) return false;  // the light itself
        if (++tested > Impl::kMaxTestedPrimitives) return true;
        if (record.kind == GeometryKind::kSpheres) {
          const Sphere& s = m.scene.spheres[record.sphere_index[at.prim]];
          return tester.SphereMayTouch(m.SphereCentre(s, time), s.radius);
        }
        Vec3 v[4];
        const int count = m.PolygonAt(record, at.prim, time, v);
        return tester.PolygonMayTouch(v, count);
      });
}

bool Accelerator::BlocksAll(const LightPyramid& pyramid, float time, int light) const {
  const Impl& m = *impl_;
  Ray ray;
  ray.origin = pyramid.apex;
  ray.direction = pyramid.corners[0] - pyramid.apex;
  ray.tmax = 1;
  ray.time = time;
  const RTCRayHit hit = TraceClosest(m.rtc_scene, ray);
  if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  const GeometryRecord& record = m.records[hit.hit.geomID];
  const unsigned prim = hit.hit.primID;
  Vec3 v[4];
  switch (record.kind) {
    case GeometryKind::kSpheres: {
      const Sphere& s = m.scene.spheres[record.sphere_index[prim]];
      return SphereBlocksAll(pyramid, m.SphereCentre(s, time), s.radius);
    }
    case GeometryKind::kQuads:
      if (record.quad_light[prim] == light) return false;
      for (unsigned c = 0; c < 4; ++c) v[c] = Impl::VertexAt(record, 4 * prim + c, time);
      return PolygonBlocksAll(pyramid, v, 4);
    case GeometryKind::kMesh: {
      const auto& tri = m.scene.meshes[record.mesh_index].triangles[prim];
      for (int c = 0; c < 3; ++c) v[c] = Impl::VertexAt(record, tri[c], time);
      return PolygonBlocksAll(pyramid, v, 3);
    }
    case GeometryKind::kTriangleLights: {
      if (record.first_light + static_cast<int>(prim) == light) return false;
      const auto& tri = m.scene.triangle_lights[prim].vertices;
      for (int c = 0; c < 3; ++c) v[c] = tri[c];
      return PolygonBlocksAll(pyramid, v, 3);
    }
  }
  return false;
}

namespace {
// The lanes' mask, id and flags, and `valid`, as Embree reads them.
void FillPacketConstants(const bool* active, int* valid, RTCRay8* packet) {
  simd::StoreValidLanes(active, valid);
  simd::FillEightInts(-1, packet->mask);
  simd::StoreLaneNumbers(packet->id);
  simd::FillEightInts(0, packet->flags);
}

// Rays [0, count) into the packet's lanes (the others repeat ray 0 and are not valid). Each
// field is put together in registers and stored at once (StoreEightLanes): Embree reads them
// as vectors.
void FillPacketRays(const Ray* rays, int count, int* valid, RTCRay8* packet) {
  static_assert(Accelerator::kPacketSize == 8);
  int lane[8];
  bool active[8];
  for (int i = 0; i < 8; ++i) lane[i] = i < count ? i : 0, active[i] = i < count;
  const auto store = [&](const auto& value_of, float* out) {
    simd::StoreEightLanes(lane, value_of, out);
  };
  store([rays](int i) { return rays[i].origin.x; }, packet->org_x);
  store([rays](int i) { return rays[i].origin.y; }, packet->org_y);
  store([rays](int i) { return rays[i].origin.z; }, packet->org_z);
  store([rays](int i) { return rays[i].direction.x; }, packet->dir_x);
  store([rays](int i) { return rays[i].direction.y; }, packet->dir_y);
  store([rays](int i) { return rays[i].direction.z; }, packet->dir_z);
  store([rays](int i) { return rays[i].tmin; }, packet->tnear);
  store([rays](int i) { return rays[i].tmax; }, packet->tfar);
  store([rays](int i) { return rays[i].time; }, packet->time);
  FillPacketConstants(active, valid, packet);
}

void FillPacket(const Ray* rays, int count, int* valid, RTCRayHit8* packet) {
  FillPacketRays(rays, count, valid, &packet->ray);
  for (int i = 0; i < Accelerator::kPacketSize; ++i) {
    packet->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet->hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
}

// Occlusion of the rays of an Embree packet whose `valid` lanes are -1.
void TraceOccluded8(RTCScene scene, const int* valid, RTCRay8* packet, bool* occluded) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded8(valid, scene, &context, packet);
  for (int i = 0; i < Accelerator::kPacketSize; ++i)
    occluded[i] = valid[i] && packet->tfar[i] < 0;  // -inf on a hit
}
}  // namespace

void Accelerator::OccludedPacket(const RayPacket& rays, const bool* active, bool* occluded) const {
  int active_count = 0;
  for (int i = 0; i < kPacketSize; ++i) active_count += active[i];
  // A lone ray is cheaper as a single-ray query than as a packet (and is recorded as one).
  if (active_count < kMinOcclusionPacket) {
    for (int i = 0; i < kPacketSize; ++i) occluded[i] = active[i] && Occluded(rays.ray(i));
    return;
  }
  alignas(32) int valid[kPacketSize];
  alignas(32) RTCRay8 packet;
  // Whole vectors, as Embree reads them.
  using simd::CopyEightLanes;
  CopyEightLanes(rays.origin_x, packet.org_x);
  CopyEightLanes(rays.origin_y, packet.org_y);
  CopyEightLanes(rays.origin_z, packet.org_z);
  CopyEightLanes(rays.direction_x, packet.dir_x);
  CopyEightLanes(rays.direction_y, packet.dir_y);
  CopyEightLanes(rays.direction_z, packet.dir_z);
  CopyEightLanes(rays.tmin, packet.tnear);
  CopyEightLanes(rays.tmax, packet.tfar);
  CopyEightLanes(rays.time, packet.time);
  FillPacketConstants(active, valid, &packet);
  TraceOccluded8(impl_->rtc_scene, valid, &packet, occluded);
}

void Accelerator::IntersectPacket(const Ray* rays, int count, HitPacket* hits) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(32) int valid[kPacketSize];
  alignas(32) RTCRayHit8 packet;
  FillPacket(rays, count, valid, &packet);
  rtcIntersect8(valid, impl_->rtc_scene, &context, &packet);
  // Every lane is written, the ones without a hit with a stand-in: shading reads whole vectors.
  static constexpr SurfaceHit kNoHit{0, {0, 0, 0}, {0, 0, 1}, {0, 0, 1}, 0, -1, 1};
  for (int i = 0; i < kPacketSize; ++i) {
    const bool found = i < count && packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    hits->found[i] = found;
    hits->Set(
        i, found ? impl_->FillHit(rays[i], packet.ray.tfar[i], packet.hit.geomID[i],
                                  packet.hit.primID[i], packet.hit.u[i], packet.hit.v[i],
                                  Vec3(packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i]))
                 : kNoHit);
  }
  simd::CopyEightLanes(packet.ray.dir_x, hits->direction.x);
  simd::CopyEightLanes(packet.ray.dir_y, hits->direction.y);
  simd::CopyEightLanes(packet.ray.dir_z, hits->direction.z);
  simd::CopyEightLanes(packet.ray.time, hits->time);
}

int Accelerator::IntersectPacketRaw(const Ray* rays, int count) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(32) int valid[kPacketSize];
  alignas(32) RTCRayHit8 packet;
  FillPacket(rays, count, valid, &packet);
  rtcIntersect8(valid, impl_->rtc_scene, &context, &packet);
  int hit_count = 0;
  for (int i = 0; i < count; ++i) hit_count += packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
  return hit_count;
}

size_t Accelerator::RayLog::size() const {
  size_t n = closest.size() + occlusion.size();
  for (const auto& packet : packets) n += packet.size();
  for (const auto& packet : occlusion_packets) n += packet.size();
  return n;
}

size_t Accelerator::Replay(const RayLog& log, size_t begin, size_t end, bool single_rays) const {
  const auto part = [&](size_t n) { return std::pair{n * begin / 1000, n * end / 1000}; };
  size_t hits = 0;
  const auto [p0, p1] = part(log.packets.size());
  for (size_t i = p0; i < p1; ++i) {
    if (!single_rays) {
      hits += IntersectPacketRaw(log.packets[i].data(), static_cast<int>(log.packets[i].size()));
      continue;
    }
    for (const Ray& ray : log.packets[i]) hits += IntersectRaw(ray);
  }
  const auto [c0, c1] = part(log.closest.size());
  for (size_t i = c0; i < c1; ++i) hits += IntersectRaw(log.closest[i]);
  const auto [o0, o1] = part(log.occlusion.size());
  for (size_t i = o0; i < o1; ++i) hits += OccludedRaw(log.occlusion[i]);
  const auto [s0, s1] = part(log.occlusion_packets.size());
  for (size_t i = s0; i < s1; ++i) {
    const std::vector<Ray>& packet = log.occlusion_packets[i];
    if (single_rays) {
      for (const Ray& ray : packet) hits += OccludedRaw(ray);
      continue;
    }
    alignas(32) int valid[kPacketSize];
    alignas(32) RTCRay8 rays;
    FillPacketRays(packet.data(), static_cast<int>(packet.size()), valid, &rays);
    bool occluded[kPacketSize];
    TraceOccluded8(impl_->rtc_scene, valid, &rays, occluded);
    hits += static_cast<size_t>(std::count(occluded, occluded + kPacketSize, true));
  }
  return hits;
}

}  // namespace adaptrace

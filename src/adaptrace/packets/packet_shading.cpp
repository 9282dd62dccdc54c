// Packet shading: Integrator's packet forms (ShadePacket, TracePacket, the packets of mirror
// bounces, glossy continuations and lobe samples), each lane bit for bit and count for count
// what Integrator::Shade gives it alone.
#include <adaptrace/packets/shading_packet.h>
#include <adaptrace/packets/simd_lanes.h>
#include <adaptrace/render/glossy_light_sampling.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/reflection_rays.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/render/sampling.h>
#include <adaptrace/render/surface_setup.h>

#include <algorithm>
#include <cassert>

namespace adaptrace {

bool AllFinite(const Rgb* colours, int count) {
  static_assert(sizeof(Rgb) == 3 * sizeof(float));
  return simd::AllFinite(reinterpret_cast<const float*>(colours), 3 * count);
}

namespace {
// SetUpSurface for lanes [first, first + width of V) of a packet (V: lanes, or float for one).
template <class V>
void SurfaceLanes(const HitPacket& hits, int first, ShadingPacket& sp, Vec3Lanes& face_normal) {
  const auto load = [first](const float* lanes) {
    if constexpr (std::is_same_v<V, float>)
      return lanes[first];
    else
      return simd::Load<V>(lanes + first);
  };
  const auto store = [first](float* lanes, V v) {
    if constexpr (std::is_same_v<V, float>)
      lanes[first] = v;
    else
      simd::Store(lanes + first, v);
  };
  const auto vec3 = [&](const Vec3Lanes& in, V* out) {
    out[0] = load(in.x), out[1] = load(in.y), out[2] = load(in.z);
  };
  V direction[3], geometric[3], shading[3], point[3];
  vec3(hits.direction, direction), vec3(hits.geometric_normal, geometric);
  vec3(hits.shading_normal, shading), vec3(hits.point, point);
  const SurfaceFrame<V> s = SetUpSurface(direction, geometric, shading, point, load(hits.scale));
  const auto put = [&](Vec3Lanes& out, const V* v) {
    store(out.x, v[0]), store(out.y, v[1]), store(out.z, v[2]);
  };
  put(sp.point, point);
  put(sp.normal, s.normal);
  put(sp.origin, s.origin);
  put(sp.wo, s.wo);
  put(face_normal, s.face);
  store(sp.time, load(hits.time));
}
}  // namespace

bool Integrator::BeginSurfaces(const Ray* rays, const HitPacket& hits, int count, Rgb* colours,
                               ShadingPacket& sp, Vec3Lanes& face_normal, bool* surface,
                               TexturedLanes& textured) const {
  constexpr int kLanes = ShadingPacket::kLanes;
  bool any_surface = false, any_textured = false;
  for (int i = 0; i < kLanes; ++i) {
    surface[i] = false, sp.material[i] = nullptr;
    if (i >= count) continue;
    if (!hits.found[i]) {
      colours[i] = Background(rays[i]);
      continue;
    }
    if (hits.light[i] >= 0) {
      colours[i] = SeenLight(rays[i], hits[i]);
      continue;
    }
    surface[i] = any_surface = true;
    const Material& m = scene_.material(hits.material[i]);
    sp.material[i] = &m;
    colours[i] = PathsOf(m).emitted;
    any_textured = any_textured || PathsOf(m).textured;
  }
  if (!any_surface) return false;
#if defined(ADAPTRACE_SIMD_8)
  SurfaceLanes<simd::Float8>(hits, 0, sp, face_normal);
#elif defined(ADAPTRACE_SIMD_4)
  SurfaceLanes<simd::Float4>(hits, 0, sp, face_normal);
  SurfaceLanes<simd::Float4>(hits, 4, sp, face_normal);
#else
  for (int i = 0; i < kLanes; ++i) SurfaceLanes<float>(hits, i, sp, face_normal);
#endif
  if (any_textured) [[unlikely]] {  // as BeginSurface, once the lanes' frames are known
    if (!textured) textured.emplace();
    for (int i = 0; i < count; ++i) {
      if (!surface[i] || !PathsOf(*sp.material[i]).textured) continue;
      LookUpTextures(rays[i], hits[i], sp.wo[i], face_normal[i], &(*textured)[i]);
      sp.material[i] = &(*textured)[i];
      colours[i] = PathsOf((*textured)[i]).emitted;
    }
  }
  return true;
}

void Integrator::ShadePacket(const Ray* rays, const HitPacket& hits, int count,
                             const RandomStream* paths, PixelCounts* const* counts, Rgb* colours,
                             const PathState& state) const {
  constexpr int kLanes = Accelerator::kPacketSize;
  assert(count <= kLanes);
  ShadingPacket sp;
  Vec3Lanes face_normal;
  bool surface[kLanes];
  TexturedLanes textured;  // lanes' own materials, made only when a lane is textured
  if (BeginSurfaces(rays, hits, count, colours, sp, face_normal, surface, textured)) {
    Rgb direct[kLanes];
    direct_.EstimatePacket(sp, surface, count, paths, counts, direct);
    // Mirror bounces and glossy continuations go on as packets of their own (up to a
    // depth); every other bounce lane by lane.
    const bool gather = state.depth < kPacketContinuationDepth;
    const bool gather_glossy = gather && state.glossy_branched;
    int continuing[kLanes], continuing_count = 0;
    int mirrored[kLanes], mirrored_count = 0;
    for (int i = 0; i < count; ++i) {
      if (!surface[i]) continue;
      colours[i] += direct[i];
      const Material& m = *sp.material[i];
      const MaterialPaths goes = PathsOf(m);
      if (!goes.transmits && !goes.reflects) continue;  // AddIndirect would add nothing
      if (gather_glossy && GlossyContinues(m, state)) {
        continuing[continuing_count++] = i;
        continue;
      }
      if (gather && MirrorReflects(m, state)) {
        mirrored[mirrored_count++] = i;
        continue;
      }
      AddIndirect(rays[i], hits[i], sp[i], face_normal[i], state, paths[i], *counts[i], colours[i]);
    }
    if (continuing_count > 0)
      TraceGlossyContinuations(rays, sp, face_normal, continuing, continuing_count, paths, counts,
                               state, colours);
    if (mirrored_count > 0)
      TraceMirrorBounces(rays, sp, face_normal, mirrored, mirrored_count, paths, counts, state,
                         colours);
  }
  if (AllFinite(colours, count)) [[likely]]
    return;
  for (int i = 0; i < count; ++i) colours[i] = Finite(colours[i], *counts[i]);
}

void Integrator::TracePacket(const Ray* rays, int count, const RandomStream* paths,
                             PixelCounts* const* counts, Rgb* colours,
                             const PathState& state) const {
  if (count == 1) {  // a lone ray is cheaper as a single-ray query
    colours[0] = Li(rays[0], state, paths[0], *counts[0]);
    return;
  }
  TraceAsPacket(rays, count, paths, counts, colours, state);
}

void Integrator::TraceAsPacket(const Ray* rays, int count, const RandomStream* paths,
                               PixelCounts* const* counts, Rgb* colours,
                               const PathState& state) const {
  HitPacket hits;
  scene_.accelerator().IntersectPacket(rays, count, &hits);
  ShadePacket(rays, hits, count, paths, counts, colours, state);
}

void Integrator::TraceMirrorBounces(const Ray* rays, const ShadingPacket& sp,
                                    const Vec3Lanes& face_normal, const int* lanes, int count,
                                    const RandomStream* paths, PixelCounts* const* counts,
                                    const PathState& state, Rgb* colours) const {
  constexpr int kLanes = Accelerator::kPacketSize;
  Ray next_rays[kLanes];
  RandomStream next_paths[kLanes];
  PixelCounts* next_counts[kLanes] = {};  // (GCC cannot see that count lanes are set)
  for (int j = 0; j < count; ++j) {
    const int i = lanes[j];
    MirrorRay(sp[i], face_normal[i], rays[i].time, *counts[i], &next_rays[j]);
    next_paths[j] = Branch(paths[i], streams::kBounce);
    next_counts[j] = counts[i];
  }
  Rgb seen[kLanes];
  TraceAsPacket(next_rays, count, next_paths, next_counts, seen,
                {state.depth + 1, state.glossy_branched});
  for (int j = 0; j < count; ++j) colours[lanes[j]] += sp[lanes[j]].material->reflective * seen[j];
}

template <class Points, class FaceNormals>
void Integrator::TraceGlossyContinuations(const Ray* rays, const Points& sp,
                                          const FaceNormals& face_normal, const int* lanes,
                                          int count, const RandomStream* paths,
                                          PixelCounts* const* counts, const PathState& state,
                                          Rgb* colours) const {
  constexpr int kLanes = Accelerator::kPacketSize;
  // Lane by lane as Glossy's continuation: lobe sample 0, path stream kGlossyPath.
  Vec3 axes[kLanes], directions[kLanes];
  float exponents[kLanes] = {};
  Vec2 u[kLanes];
  for (int j = 0; j < count; ++j) {
    const ShadingPoint point = sp[lanes[j]];
    axes[j] = MirrorDirection(point);
    exponents[j] = GlossyExponent(point.material->roughness);
    u[j] = paths[lanes[j]].Child(streams::kGlossy).Uniform2D(0);
  }
  SamplePhongLobes(axes, exponents, u, count, directions);
  Ray next_rays[kLanes];
  RandomStream next_paths[kLanes];
  PixelCounts* next_counts[kLanes];
  for (int j = 0; j < count; ++j) {
    const int i = lanes[j];
    GlossyRay(sp[i], face_normal[i], directions[j], rays[i].time, &next_rays[j]);
    next_paths[j] = paths[i].Child(streams::kGlossyPath);
    next_counts[j] = counts[i];
    ++counts[i]->rays.reflection;
  }
  Rgb seen[kLanes];
  TracePacket(next_rays, count, next_paths, next_counts, seen, {state.depth + 1, true});
  for (int j = 0; j < count; ++j) colours[lanes[j]] += sp[lanes[j]].material->reflective * seen[j];
}

Rgb Integrator::TraceGlossyContinuation(const Ray& ray, const ShadingPoint& sp,
                                        const Vec3& face_normal, const PathState& state,
                                        const RandomStream& random, PixelCounts& counts) const {
  PixelCounts* const lane_counts = &counts;
  const int lane = 0;
  Rgb continued(0.0f);  // + kr * seen >= 0: the same bits as kr * seen alone
  TraceGlossyContinuations(&ray, &sp, &face_normal, &lane, 1, &random, &lane_counts, state,
                           &continued);
  return continued;
}

void Integrator::TraceLobeSamples(const GlossyLobe& glossy, const ShadingPoint& sp,
                                  const Vec3& face_normal, float time, const PathState& state,
                                  const RandomStream& random, int begin, int end,
                                  PixelCounts& counts, Rgb* colours, const GlossyLights* lights,
                                  SurfaceKey* keys) const {
  constexpr int kLanes = Accelerator::kPacketSize;
  const int n = end - begin;
  assert(n <= kMaxSortedLobeSamples);
  Vec2 u[kMaxSortedLobeSamples];
  Vec3 directions[kMaxSortedLobeSamples];
  int order[kMaxSortedLobeSamples];
  for (int k = 0; k < n; ++k) u[k] = glossy.lobe.Uniform2D(static_cast<uint64_t>(begin + k));
  SamplePhongLobes(glossy.mirror, glossy.exponent, u, n, directions);
  SortLobeSamples(u, n, order);
  PixelCounts* shared[kLanes];
  std::fill(shared, shared + kLanes, &counts);
  for (int p = 0; p < n; p += kLanes) {
    const int m = std::min(kLanes, n - p);
    Ray rays[kLanes];
    RandomStream paths[kLanes];
    for (int j = 0; j < m; ++j) {
      const int k = order[p + j];
      GlossyRay(sp, face_normal, directions[k], time, &rays[j]);
      paths[j] = random.Child(streams::kGlossyPath + static_cast<uint64_t>(begin + k));
    }
    Rgb seen[kLanes];
    if (!lights && !keys) {
      TracePacket(rays, m, paths, shared, seen, {state.depth + 1, true});
    } else {  // the hits are needed: which rays met a light, what each ray hit
      HitPacket hits;
      scene_.accelerator().IntersectPacket(rays, m, &hits);
      ShadePacket(rays, hits, m, paths, shared, seen, {state.depth + 1, true});
      if (lights) {
        for (int j = 0; j < m; ++j)
          if (hits.found[j] && hits.light[j] >= 0) seen[j] *= lights->LobeWeight(rays[j].direction);
        if (lights->has_environment())  // escaped rays see the environment
          for (int j = 0; j < m; ++j)
            if (!hits.found[j]) seen[j] *= lights->EnvironmentLobeWeight(rays[j].direction);
      }
      if (keys)
        for (int j = 0; j < m; ++j)
          keys[order[p + j]] = hits.found[j] ? SurfaceKey{true, hits.material[j], hits.light[j],
                                                          hits.geometric_normal[j], hits.t[j]}
                                             : SurfaceKey{};
    }
    for (int j = 0; j < m; ++j) colours[order[p + j]] = seen[j];
  }
  counts.rays.reflection += static_cast<uint32_t>(n);
}

}  // namespace adaptrace

#include <adaptrace/adaptive/adaptive.h>
#include <adaptrace/packets/simd_lanes.h>
#include <adaptrace/render/dielectric.h>
#include <adaptrace/render/integrator.h>
#include <adaptrace/render/materials.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/render/sampling.h>
#include <adaptrace/util/effect_timer.h>

#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>

namespace adaptrace {

Vec3 OffsetRayOrigin(const SurfaceHit& hit, const Vec3& face_normal, const Vec3& direction) {
  // hit.scale already covers the point's own coordinates (Accelerator fills it so).
  const float distance = kRayOffsetPerScale * hit.scale + 1e-30f;
  const Vec3 offset = face_normal * distance;
  return Dot(direction, face_normal) >= 0 ? hit.point + offset : hit.point - offset;
}

bool AllFinite(const Rgb* colours, int count) {
  static_assert(sizeof(Rgb) == 3 * sizeof(float));
  return simd::AllFinite(reinterpret_cast<const float*>(colours), 3 * count);
}

namespace {
// A glossy ray below the surface mirrored back above it: keeps the lobe's full energy (the
// white furnace integrates to kr) without rejecting samples.
Vec3 AboveSurface(const Vec3& direction, const Vec3& face_normal) {
  const float below = Dot(direction, face_normal);
  return below < 0 ? direction - face_normal * (2 * below) : direction;
}
Vec3 MirrorDirection(const ShadingPoint& sp) { return Normalize(Reflect(-sp.wo, sp.normal)); }
// The perfect mirror's ray from sp, at the time of the ray that found sp (reflected about the
// face normal where the shading normal would send it below the surface), counted. The rays
// below are written into *out field by field: a Ray made on the stack and then copied was
// read back with wide loads across its scalar stores, which stall on store forwarding.
void MirrorRay(const ShadingPoint& sp, const Vec3& face_normal, float time, PixelCounts& counts,
               Ray* out) {
  Vec3 direction = MirrorDirection(sp);
  if (Dot(direction, face_normal) <= 0) direction = Reflect(-sp.wo, face_normal);
  out->origin = sp.origin;  // on the face normal's side, as the reflected ray
  out->direction = direction;
  out->tmin = 0, out->tmax = std::numeric_limits<float>::infinity();
  out->time = time;
  ++counts.rays.reflection;
  // A rough surface with glossy reflection off is a mirror; it still counts as glossy.
  if (sp.material->roughness > 0) counts.effect(Effect::kGlossy).AddPoint(1, false);
}
// The glossy ray from sp along lobe direction `lobe`, at the time of the ray that found sp.
void GlossyRay(const ShadingPoint& sp, const Vec3& face_normal, const Vec3& lobe, float time,
               Ray* out) {
  out->origin = sp.origin;  // on the face normal's side, as the reflected ray
  out->direction = AboveSurface(lobe, face_normal);
  out->tmin = 0, out->tmax = std::numeric_limits<float>::infinity();
  out->time = time;
}
}  // namespace

Integrator::Integrator(const Scene& scene, const RenderSettings& settings)
    : scene_(scene),
      settings_(settings),
      direct_(scene, settings.shadows),
      draws_from_paths_(settings.shadows.method != Method::kOff ||
                        settings.glossy.method != Method::kOff),
      max_depth_(scene.description().max_depth) {
  for (const Material& m : scene.description().materials) {
    const bool transmits = MaxComponent(m.transmissive) > 0;
    material_paths_.push_back({transmits, !transmits && IsMirror(m),
                               m.roughness > 0 && settings.glossy.method != Method::kOff,
                               m.emission + m.diffuse * scene.description().ambient});
  }
}

Rgb Integrator::Li(const Ray& ray, const PathState& state, const RandomStream& random,
                   PixelCounts& counts) const {
  SurfaceHit hit;
  const bool found = scene_.accelerator().Intersect(ray, &hit);
  return Shade(ray, found ? &hit : nullptr, state, random, counts);
}

Rgb Integrator::Shade(const Ray& ray, const SurfaceHit* hit, const PathState& state,
                      const RandomStream& random, PixelCounts& counts) const {
  return Finite(ShadeSurface(ray, hit, state, random, counts), counts);
}

Rgb Integrator::Finite(const Rgb& radiance, PixelCounts& counts) {
  if (IsFinite(radiance)) [[likely]]
    return radiance;
  // Never let a NaN or infinity reach the image: count it (stats) and stop it here.
  assert(!"non-finite radiance");
  ++counts.nonfinite;
  return Rgb(0.0f);
}

Rgb Integrator::SeenLight(const Ray& ray, const SurfaceHit& hit) const {
  const float facing = Dot(hit.geometric_normal, Normalize(-ray.direction));
  return facing > 0 ? scene_.description().quad_lights[hit.light].radiance : Rgb(0.0f);
}

bool Integrator::BeginSurface(const Ray& ray, const SurfaceHit* hit, Rgb* radiance,
                              ShadingPoint* sp, Vec3* face_normal) const {
  if (!hit) {
    *radiance = scene_.description().background;
    return false;
  }
  if (hit->light >= 0) {  // looking at an area light
    *radiance = SeenLight(ray, *hit);
    return false;
  }
  // Everything in locals, stored once at the end: through the output pointers (which
  // might alias the hit) the compiler reloaded values it had just stored, and stalled.
  const Vec3 wo = Normalize(-ray.direction);
  const Vec3 geometric_normal = hit->geometric_normal;
  const float facing = Dot(geometric_normal, wo);
  // Surfaces are two-sided: shade with the normals turned towards the viewer.
  const Vec3 face = facing >= 0 ? geometric_normal : -geometric_normal;
  Vec3 n = hit->shading_normal;
  if (Dot(n, face) < 0) n = -n;
  const Material& m = scene_.material(hit->material);
  const Vec3 origin = OffsetRayOrigin(*hit, face, face);
  const Vec3 point = hit->point;

  sp->point = point;
  sp->normal = n;
  sp->origin = origin;
  sp->wo = wo;
  sp->material = &m;
  sp->time = ray.time;
  *face_normal = face;
  *radiance = PathsOf(m).emitted;
  return true;
}

namespace {
#if defined(ADAPTRACE_SIMD_4)
// BeginSurface's arithmetic for lanes [first, first + width of V) of a packet, with the same
// operations in the same order: the same bits.
template <class V>
void SurfaceLanes(const HitPacket& hits, int first, ShadingPacket& sp, Vec3Lanes& face_normal) {
  using namespace simd;
  const auto load = [first](const float* lanes) { return Load<V>(lanes + first); };
  const auto dot = [](V ax, V ay, V az, V bx, V by, V bz) {
    return Add(Add(Mul(ax, bx), Mul(ay, by)), Mul(az, bz));
  };
  const V sign = Splat<V>(-0.0f), zero = Splat<V>(0.0f);
  // wo = Normalize(-direction)
  const V dx = Xor(load(hits.direction.x), sign), dy = Xor(load(hits.direction.y), sign),
          dz = Xor(load(hits.direction.z), sign);
  const V inverse_length = Div(Splat<V>(1.0f), Sqrt(dot(dx, dy, dz, dx, dy, dz)));
  const V wx = Mul(dx, inverse_length), wy = Mul(dy, inverse_length), wz = Mul(dz, inverse_length);
  // The face normal turned towards the viewer, and the shading normal to its side.
  const V gx = load(hits.geometric_normal.x), gy = load(hits.geometric_normal.y),
          gz = load(hits.geometric_normal.z);
  const V front = GreaterOrEqual(dot(gx, gy, gz, wx, wy, wz), zero);
  const V fx = Select(front, gx, Xor(gx, sign)), fy = Select(front, gy, Xor(gy, sign)),
          fz = Select(front, gz, Xor(gz, sign));
  V nx = load(hits.shading_normal.x), ny = load(hits.shading_normal.y),
    nz = load(hits.shading_normal.z);
  const V flip = Less(dot(nx, ny, nz, fx, fy, fz), zero);
  nx = Select(flip, Xor(nx, sign), nx), ny = Select(flip, Xor(ny, sign), ny);
  nz = Select(flip, Xor(nz, sign), nz);
  // OffsetRayOrigin(hit, face, face)
  const V distance = Add(Mul(Splat<V>(kRayOffsetPerScale), load(hits.scale)), Splat<V>(1e-30f));
  const V ox = Mul(fx, distance), oy = Mul(fy, distance), oz = Mul(fz, distance);
  const V outward = GreaterOrEqual(dot(fx, fy, fz, fx, fy, fz), zero);
  const V px = load(hits.point.x), py = load(hits.point.y), pz = load(hits.point.z);

  const auto store = [first](Vec3Lanes& out, V x, V y, V z) {
    Store(out.x + first, x), Store(out.y + first, y), Store(out.z + first, z);
  };
  store(sp.point, px, py, pz);
  store(sp.normal, nx, ny, nz);
  store(sp.origin, Select(outward, Add(px, ox), Sub(px, ox)),
        Select(outward, Add(py, oy), Sub(py, oy)), Select(outward, Add(pz, oz), Sub(pz, oz)));
  store(sp.wo, wx, wy, wz);
  store(face_normal, fx, fy, fz);
  Store(sp.time + first, load(hits.time));
}
#endif
}  // namespace

bool Integrator::BeginSurfaces(const Ray* rays, const HitPacket& hits, int count, Rgb* colours,
                               ShadingPacket& sp, Vec3Lanes& face_normal, bool* surface) const {
  constexpr int kLanes = ShadingPacket::kLanes;
  bool any_surface = false;
  for (int i = 0; i < kLanes; ++i) {
    surface[i] = false, sp.material[i] = nullptr;
    if (i >= count) continue;
    if (!hits.found[i]) {
      colours[i] = scene_.description().background;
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
  }
  if (!any_surface) return false;
#if defined(ADAPTRACE_SIMD_8)
  SurfaceLanes<simd::Float8>(hits, 0, sp, face_normal);
#elif defined(ADAPTRACE_SIMD_4)
  SurfaceLanes<simd::Float4>(hits, 0, sp, face_normal);
  SurfaceLanes<simd::Float4>(hits, 4, sp, face_normal);
#else
  for (int i = 0; i < kLanes; ++i) {
    Ray ray;
    ray.direction = hits.direction[i], ray.time = hits.time[i];
    const SurfaceHit hit = hits[i];
    ShadingPoint point;
    Vec3 face;
    Rgb unused;
    BeginSurface(ray, &hit, &unused, &point, &face);
    sp.point.Set(i, point.point), sp.normal.Set(i, point.normal);
    sp.origin.Set(i, point.origin), sp.wo.Set(i, point.wo);
    sp.time[i] = point.time;
    face_normal.Set(i, face);
  }
#endif
  return true;
}

Rgb Integrator::ShadeSurface(const Ray& ray, const SurfaceHit* hit, const PathState& state,
                             const RandomStream& random, PixelCounts& counts) const {
  Rgb radiance;
  ShadingPoint sp;
  Vec3 face_normal;
  if (!BeginSurface(ray, hit, &radiance, &sp, &face_normal)) return radiance;
  radiance += direct_.Estimate(sp, random, counts);
  AddIndirect(ray, *hit, sp, face_normal, state, random, counts, radiance);
  return radiance;
}

void Integrator::ShadePacket(const Ray* rays, const HitPacket& hits, int count,
                             const RandomStream* paths, PixelCounts* const* counts, Rgb* colours,
                             const PathState& state) const {
  constexpr int kLanes = Accelerator::kPacketSize;
  assert(count <= kLanes);
  ShadingPacket sp;
  Vec3Lanes face_normal;
  bool surface[kLanes];
  if (BeginSurfaces(rays, hits, count, colours, sp, face_normal, surface)) {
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
      const MaterialPaths& goes = PathsOf(m);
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

bool Integrator::Reflects(const Material& m, const PathState& state) const {
  return state.depth < max_depth_ && PathsOf(m).reflects;
}

bool Integrator::ReflectsGlossy(const Material& m) const { return PathsOf(m).glossy; }

bool Integrator::MirrorReflects(const Material& m, const PathState& state) const {
  return Reflects(m, state) && !ReflectsGlossy(m);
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

bool Integrator::GlossyContinues(const Material& m, const PathState& state) const {
  return state.glossy_branched && Reflects(m, state) && ReflectsGlossy(m);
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

void Integrator::AddIndirect(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& sp,
                             const Vec3& face_normal, const PathState& state,
                             const RandomStream& random, PixelCounts& counts, Rgb& radiance) const {
  if (state.depth >= max_depth_) return;
  const Material& m = *sp.material;
  if (PathsOf(m).transmits) {
    radiance += Dielectric(ray, hit, sp, state, random, counts);
  } else if (Reflects(m, state)) {
    radiance += Reflection(ray, sp, face_normal, state, random, counts);
  }
}

Rgb Integrator::Reflection(const Ray& ray, const ShadingPoint& sp, const Vec3& face_normal,
                           const PathState& state, const RandomStream& random,
                           PixelCounts& counts) const {
  const Material& m = *sp.material;
  if (ReflectsGlossy(m)) return Glossy(ray, sp, face_normal, state, random, counts);
  // Perfect mirror (also a rough material when glossy reflection is off): a lane of
  // TraceMirrorBounces, through the packet query so the ray gets the bits it gets there.
  Ray reflected;
  MirrorRay(sp, face_normal, ray.time, counts, &reflected);
  HitPacket hits;
  scene_.accelerator().IntersectPacket(&reflected, 1, &hits);
  const SurfaceHit hit = hits[0];
  const PathState next{state.depth + 1, state.glossy_branched};
  return m.reflective * Shade(reflected, hits.found[0] ? &hit : nullptr, next,
                              Branch(random, streams::kBounce), counts);
}

Rgb Integrator::Glossy(const Ray& ray, const ShadingPoint& sp, const Vec3& face_normal,
                       const PathState& state, const RandomStream& random,
                       PixelCounts& counts) const {
  if (state.glossy_branched) {  // deeper: one ray, no branching, as a packet's lane would
    PixelCounts* const lane_counts = &counts;
    const int lane = 0;
    Rgb continued(0.0f);  // + kr * seen >= 0: the same bits as kr * seen alone
    TraceGlossyContinuations(&ray, &sp, &face_normal, &lane, 1, &random, &lane_counts, state,
                             &continued);
    return continued;
  }
  const Material& m = *sp.material;
  const Vec3 mirror = MirrorDirection(sp);
  const float exponent = GlossyExponent(m.roughness);
  const RandomStream lobe = random.Child(streams::kGlossy);
  // Glossy ray k goes along lobe sample k and continues on path stream kGlossyPath + k.
  // Rays [begin, end) (at most kMaxSortedLobeSamples) into colours[0, end - begin): a point's lobe
  // samples leave one origin, so they are traced and shaded as packets, each of samples that
  // lie close together in the lobe (SortLobeSamples).
  const auto trace = [&](int begin, int end, Rgb* colours) {
    constexpr int kLanes = Accelerator::kPacketSize;
    const int n = end - begin;
    assert(n <= kMaxSortedLobeSamples);
    Vec2 u[kMaxSortedLobeSamples];
    Vec3 directions[kMaxSortedLobeSamples];
    int order[kMaxSortedLobeSamples];
    for (int k = 0; k < n; ++k) u[k] = lobe.Uniform2D(static_cast<uint64_t>(begin + k));
    SamplePhongLobes(mirror, exponent, u, n, directions);
    SortLobeSamples(u, n, order);
    PixelCounts* shared[kLanes];
    std::fill(shared, shared + kLanes, &counts);
    for (int p = 0; p < n; p += kLanes) {
      const int m = std::min(kLanes, n - p);
      Ray rays[kLanes];
      RandomStream paths[kLanes];
      for (int j = 0; j < m; ++j) {
        const int k = order[p + j];
        GlossyRay(sp, face_normal, directions[k], ray.time, &rays[j]);
        paths[j] = random.Child(streams::kGlossyPath + static_cast<uint64_t>(begin + k));
      }
      Rgb seen[kLanes];
      TracePacket(rays, m, paths, shared, seen, {state.depth + 1, true});
      for (int j = 0; j < m; ++j) colours[order[p + j]] = seen[j];
    }
    counts.rays.reflection += static_cast<uint32_t>(n);
  };

  const EffectTimer timer(EffectTimer::Bit(Effect::kGlossy));
  const EffectSettings& glossy = settings_.glossy;
  Rgb sum(0.0f);
  int drawn = 0;
  const auto draw = [&](int begin, int end) {
    for (int k0 = begin; k0 < end; k0 += kMaxSortedLobeSamples) {
      const int k1 = std::min(end, k0 + kMaxSortedLobeSamples);
      Rgb colours[kMaxSortedLobeSamples];
      trace(k0, k1, colours);
      for (int k = k0; k < k1; ++k) sum += colours[k - k0];
    }
    drawn = end;
  };
  bool refined = false;
  if (glossy.method == Method::kAdaptive && glossy.rays > 4) {
    // The paper's adaptive glossiness: 4 test rays; if any differs from their mean by more
    // than eps, doubling (8, 16, ...) until the mean moves by less than eps.
    std::array<Rgb, 4> test;
    trace(0, 4, test.data());
    for (int k = 0; k < 4; ++k) sum += test[k];
    drawn = 4;
    refined = AnyDiffersFromMean(test, glossy.eps);
    if (refined)
      RefineByDoubling(4, glossy.rays, glossy.eps, draw,
                       [&] { return sum / static_cast<float>(drawn); });
  } else {
    draw(0, glossy.rays);
  }
  counts.effect(Effect::kGlossy).AddPoint(static_cast<uint32_t>(drawn), refined);
  return m.reflective * sum / static_cast<float>(drawn);
}

Rgb Integrator::Dielectric(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& sp,
                           const PathState& state, const RandomStream& random,
                           PixelCounts& counts) const {
  const Material& m = *sp.material;
  const Vec3 d = Normalize(ray.direction);
  // Entering when the ray meets the outward geometric normal head-on.
  const bool entering = Dot(d, hit.geometric_normal) < 0;
  const Vec3 facing = entering ? hit.geometric_normal : -hit.geometric_normal;
  const float eta = entering ? 1.0f / m.ior : m.ior;
  const float fresnel = FresnelDielectric(-Dot(d, facing), eta);
  const PathState next{state.depth + 1, state.glossy_branched};
  Rgb radiance(0.0f);

  Ray reflected;
  reflected.direction = Reflect(d, facing);
  reflected.origin = OffsetRayOrigin(hit, facing, reflected.direction);
  reflected.time = ray.time;
  ++counts.rays.reflection;
  radiance +=
      Rgb(fresnel) * Li(reflected, next, Branch(random, streams::kReflectionBranch), counts);

  if (const auto refracted = Refract(d, facing, eta); refracted && fresnel < 1) {
    Ray transmitted;
    transmitted.direction = *refracted;
    transmitted.origin = OffsetRayOrigin(hit, facing, transmitted.direction);
    transmitted.time = ray.time;
    ++counts.rays.refraction;
    radiance += m.transmissive * (1 - fresnel) *
                Li(transmitted, next, Branch(random, streams::kRefractionBranch), counts);
  }
  return radiance;
}

}  // namespace adaptrace

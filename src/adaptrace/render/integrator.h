#pragma once
// Whitted-style recursive ray tracing with Cook's distributed effects at each shading
// point: emission, ambient, direct light (direct_lighting.h), mirror or glossy reflection
// and dielectric refraction, up to a maximum depth.
//
// Branching: soft-shadow rays are shot at every shading point. Glossy reflection branches
// into N rays at the first glossy surface of a path only; deeper glossy bounces follow one
// lobe sample each, so cost stays N x (shadow rays) rather than growing as N^depth.

#include <adaptrace/accel/accelerator.h>
#include <adaptrace/accel/ray.h>
#include <adaptrace/adaptive/surface_gate.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/ray_counts.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/scene/render_settings.h>
#include <adaptrace/util/random.h>

#include <array>
#include <functional>
#include <optional>
#include <vector>

namespace adaptrace {

struct ShadingPacket;  // packets/shading_packet.h
class GlossyLights;    // render/glossy_light_sampling.h

// Where on its path a ray is.
struct PathState {
  int depth = 0;                 // 0 = camera ray
  bool glossy_branched = false;  // a glossy surface earlier on this path already branched
};

// The packet forms (ShadePacket, TracePacket, ...) are declared here and defined with the
// SIMD executor in packets/packet_shading.cpp: render/ calls them and includes nothing of
// packets/ (docs/architecture.md).
class Integrator {
 public:
  Integrator(const Scene& scene, const RenderSettings& settings);

  // Radiance arriving along `ray`.
  Rgb Li(const Ray& ray, const PathState& state, const RandomStream& random,
         PixelCounts& counts) const;

  // The same, when the closest hit of the ray is already known (`hit` null = it escaped),
  // e.g. because camera rays were traced as a packet.
  Rgb Shade(const Ray& ray, const SurfaceHit* hit, const PathState& state,
            const RandomStream& random, PixelCounts& counts) const;

  // Shade() for up to Accelerator::kPacketSize rays at once, their hits as IntersectPacket
  // gave them: colours[i] for ray i, its path stream paths[i], its counts *counts[i] (lanes
  // may share one). The same bits and counts as Shade lane by lane (with hits[i] where
  // hits.found[i]); direct light is estimated for the packet together
  // (DirectLighting::EstimatePacket).
  // `state` is where on their paths the rays are (the same for all lanes; camera rays by
  // default).
  void ShadePacket(const Ray* rays, const HitPacket& hits, int count, const RandomStream* paths,
                   PixelCounts* const* counts, Rgb* colours, const PathState& state = {}) const;

  // Traces `count` <= Accelerator::kPacketSize rays as one packet and shades them
  // (ShadePacket); a lone ray as a single-ray query, as Li.
  void TracePacket(const Ray* rays, int count, const RandomStream* paths,
                   PixelCounts* const* counts, Rgb* colours, const PathState& state = {}) const;
  // TracePacket with Embree's packet query even for a lone ray: a ray then gets the same hit
  // bits whether it is traced alone or among others.
  void TraceAsPacket(const Ray* rays, int count, const RandomStream* paths,
                     PixelCounts* const* counts, Rgb* colours, const PathState& state) const;

  const RenderSettings& settings() const { return settings_; }

  // Whether shading draws random numbers from the path streams it is given: only sampled
  // soft shadows and glossy lobes do. When it does not, callers may pass any stream (deriving
  // a stream per camera sample costs a hash each); a test checks that the image is the same.
  bool DrawsFromPaths() const { return draws_from_paths_; }
  // A path's stream for branch `tag` of `random`: derived when shading draws, else `random`
  // itself (for camera samples, bounces and refraction branches alike).
  RandomStream Branch(const RandomStream& random, uint64_t tag) const {
    return draws_from_paths_ ? random.Child(tag) : random;
  }

 private:
  Rgb ShadeSurface(const Ray& ray, const SurfaceHit* hit, const PathState& state,
                   const RandomStream& random, PixelCounts& counts) const;
  // What a ray sees before direct light: false with the final radiance when it escaped or
  // met a light; true with emission + ambient and the shading point for a surface.
  // A textured material's hit gets its own material in *textured (made then), which sp
  // points at.
  bool BeginSurface(const Ray& ray, const SurfaceHit* hit, Rgb* radiance, ShadingPoint* sp,
                    Vec3* face_normal, std::optional<Material>* textured) const;
  // The radiance of the area light `hit` is: from its front only.
  Rgb SeenLight(const Ray& ray, const SurfaceHit& hit) const;
  // What a ray that escapes sees: the environment light, else the background colour.
  Rgb Background(const Ray& ray) const {
    const EnvironmentSampler* environment = direct_.environment();
    return environment ? environment->Radiance(Normalize(ray.direction))
                       : scene_.description().background;
  }
  // Adds reflection or refraction leaving the surface, once direct light is done.
  void AddIndirect(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& sp,
                   const Vec3& face_normal, const PathState& state, const RandomStream& random,
                   PixelCounts& counts, Rgb& radiance) const;
  // The radiance, or black (counted) where it is not finite.
  static Rgb Finite(const Rgb& radiance, PixelCounts& counts);
  Rgb Reflection(const Ray& ray, const ShadingPoint& sp, const Vec3& face_normal,
                 const PathState& state, const RandomStream& random, PixelCounts& counts) const;
  // Where AddIndirect goes at a surface of material `m` met at `state`: Reflects, into
  // Reflection (opaque, reflective, within max_depth); there ReflectsGlossy, into Glossy (rough,
  // glossy reflection on), else one perfect mirror ray: MirrorReflects.
  bool Reflects(const Material& m, const PathState& state) const;
  bool ReflectsGlossy(const Material& m) const;
  bool MirrorReflects(const Material& m, const PathState& state) const;
  Rgb Glossy(const Ray& ray, const ShadingPoint& sp, const Vec3& face_normal,
             const PathState& state, const RandomStream& random, PixelCounts& counts) const;
  // Whether a surface of material `m` met at `state` reflects one glossy ray, the path's
  // continuation, rather than branching or stopping: the path already branched at a glossy
  // point (and the surface is glossy, opaque and within max_depth).
  bool GlossyContinues(const Material& m, const PathState& state) const;
  Rgb Dielectric(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& sp,
                 const PathState& state, const RandomStream& random, PixelCounts& counts) const;

  // The packet forms of the above (packets/packet_shading.cpp).
  // BeginSurface for a packet's lanes [0, count): surface[i] says which are surfaces; their
  // shading points and face normals are worked out together, as vectors. Returns whether any
  // lane is a surface.
  // Lanes on textured materials get theirs in (*textured)[i], made when the first is met.
  using TexturedLanes = std::optional<std::array<Material, RayPacket::kSize>>;
  bool BeginSurfaces(const Ray* rays, const HitPacket& hits, int count, Rgb* colours,
                     ShadingPacket& sp, Vec3Lanes& face_normal, bool* surface,
                     TexturedLanes& textured) const;
  // The mirror rays of a packet's lanes lanes[0, count) (MirrorReflects), traced as a packet
  // of their own; each lane's colour gains kr times what its ray sees. Reflection's lone ray
  // goes through the packet query too, so a pixel gets the same bits whether or not its
  // neighbours' rays shared its packets.
  void TraceMirrorBounces(const Ray* rays, const ShadingPacket& sp, const Vec3Lanes& face_normal,
                          const int* lanes, int count, const RandomStream* paths,
                          PixelCounts* const* counts, const PathState& state, Rgb* colours) const;
  // The continuations of a packet's lanes lanes[0, count) (GlossyContinues), traced as a
  // packet of their own; each lane's colour gains kr times what its ray sees. The points and
  // face normals are a packet's (ShadingPacket, Vec3Lanes) or arrays (ShadingPoint, Vec3).
  template <class Points, class FaceNormals>
  void TraceGlossyContinuations(const Ray* rays, const Points& sp, const FaceNormals& face_normal,
                                const int* lanes, int count, const RandomStream* paths,
                                PixelCounts* const* counts, const PathState& state,
                                Rgb* colours) const;
  // A point's glossy lobe: its axis, Phong exponent and the stream of its samples.
  struct GlossyLobe {
    Vec3 mirror;
    float exponent;
    RandomStream lobe;
  };
  // Glossy's rays along lobe samples [begin, end) (at most kMaxSortedLobeSamples), what they
  // see into colours[0, end - begin): ray k continues on path stream kGlossyPath + k. A
  // point's lobe samples leave one origin, so they are traced and shaded as packets, each of
  // samples that lie close together in the lobe (SortLobeSamples).
  // With `lights` (MIS), the emission a ray finds on a light is weighted by
  // lights->LobeWeight. With `keys`, what each ray hit into keys[0, end - begin) (--glossy
  // auto's gate).
  void TraceLobeSamples(const GlossyLobe& glossy, const ShadingPoint& sp, const Vec3& face_normal,
                        float time, const PathState& state, const RandomStream& random, int begin,
                        int end, PixelCounts& counts, Rgb* colours,
                        const GlossyLights* lights = nullptr, SurfaceKey* keys = nullptr) const;
  // Glossy deeper on a path that already branched: the one continuation ray, traced as a
  // lane of TraceGlossyContinuations would be; kr times what it sees.
  Rgb TraceGlossyContinuation(const Ray& ray, const ShadingPoint& sp, const Vec3& face_normal,
                              const PathState& state, const RandomStream& random,
                              PixelCounts& counts) const;

  // Packets of glossy continuations stop at this depth and go on lane by lane: each level
  // of a packet's recursion holds a few kilobytes of stack, and max_depth may be 1000.
  static constexpr int kPacketContinuationDepth = 8;

  // Where a path can go on from a surface of each material, worked out once (Reflects and
  // AddIndirect test it for every lane). Indexed as SceneDescription::materials.
  struct MaterialPaths {
    bool transmits = false;  // dielectric: Dielectric
    bool reflects = false;   // opaque with a mirror (or glossy) reflection: Reflection
    bool glossy = false;     // ReflectsGlossy: rough, with glossy reflection on
    Rgb emitted;             // emission + diffuse * ambient: what BeginSurface starts from
    bool textured = false;   // its colours are looked up at each hit (render/textures.h)
  };
  MaterialPaths PathsFor(const Material& m) const;
  // A scene material's paths, worked out once; a textured hit's own material's, now.
  MaterialPaths PathsOf(const Material& m) const {
    const std::vector<Material>& materials = scene_.description().materials;
    if (std::less_equal<const Material*>()(materials.data(), &m) &&
        std::less<const Material*>()(&m, materials.data() + materials.size())) [[likely]]
      return material_paths_[&m - materials.data()];
    return PathsFor(m);
  }
  // Where a textured material's hit looks its textures up and what it sees there.
  void LookUpTextures(const Ray& ray, const SurfaceHit& hit, const Vec3& wo,
                      const Vec3& face_normal, Material* textured) const;

  const Scene& scene_;
  RenderSettings settings_;
  DirectLighting direct_;
  AutoSettings glossy_auto_;  // --glossy auto's stopping (render/nested_auto.h)
  bool draws_from_paths_;
  int max_depth_;
  std::vector<MaterialPaths> material_paths_;
  float texture_spread_ = 0;  // a camera pixel's angle (radians): texture footprints
};

// Whether every channel of colours[0, count) is finite: ShadePacket's check before it goes
// lane by lane (Integrator::Finite).
bool AllFinite(const Rgb* colours, int count);

// Where a ray leaving a surface should start so it does not hit the surface it leaves:
// pushed off along the face normal, to the side the ray goes, by kRayOffsetPerScale times
// the hit's scale (its coordinates, the sphere's radius, the triangle's size): enough to
// clear the rounding of the point and of Embree's test of the leaving ray, and small enough
// to keep contact shadows far from the origin (tests/acne_test.cpp).
Vec3 OffsetRayOrigin(const SurfaceHit& hit, const Vec3& face_normal, const Vec3& direction);

}  // namespace adaptrace

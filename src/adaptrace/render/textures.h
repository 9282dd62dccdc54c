#pragma once
// Filtered texture lookups and the materials textured hits see.
//
// A lookup covers a square footprint of side `width` in texture coordinates around (u, v):
// images are mip-mapped (trilinear between the two levels whose texel size brackets the
// footprint), the checker is box-filtered over it in closed form. The footprint of a hit is
// a ray cone's (Akenine-Moller et al. 2019, simplified): one pixel's spread angle times the
// distance the ray travelled, widened by 1 / cos at oblique incidence, in texture units
// through the surface's uv density (SurfaceHit::uv_density).

#include <adaptrace/accel/ray.h>
#include <adaptrace/scene/scene_description.h>

namespace adaptrace {

// The texture's filtered colour over a footprint of side `width` around (u, v), after its
// UV transform and wrap mode.
Rgb LookupTexture(const Texture& texture, float u, float v, float width);

// The unfiltered colour at (u, v): the finest level's bilinear value, the checker's square.
Rgb PointSampleTexture(const Texture& texture, float u, float v);

// The footprint side in texture coordinates of a hit found by a ray along `direction`
// (any length; the hit at parameter t), whose point faces `wo` with face normal `face`
// (unit), for a camera of `spread` radians per pixel.
float TextureFootprint(float spread, float t, const Vec3& direction, const Vec3& wo,
                       const Vec3& face, float uv_density);

// The material the hit sees: `base` with its textured colours looked up at (u, v) over
// footprint `width` (glTF's parameters mapped after their lookup). Every field but the name
// is written to *out.
void TexturedMaterial(const std::vector<Texture>& textures, const Material& base, float u, float v,
                      float width, Material* out);

}  // namespace adaptrace

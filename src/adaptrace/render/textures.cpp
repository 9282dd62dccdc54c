#include <adaptrace/render/textures.h>
#include <adaptrace/scene/gltf_materials.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

namespace {

// (u, v) through glTF's KHR_texture_transform: scale, rotate, offset.
void ApplyUvTransform(const UvTransform& t, float& u, float& v, float& width) {
  if (t.IsIdentity()) return;
  const float su = u * t.scale[0], sv = v * t.scale[1];
  const float c = std::cos(t.rotation), s = std::sin(t.rotation);
  u = c * su + s * sv + t.offset[0];
  v = -s * su + c * sv + t.offset[1];
  width *= std::max(std::abs(t.scale[0]), std::abs(t.scale[1]));
}

int Wrap(int i, int n, Texture::Wrap mode) {
  switch (mode) {
    case Texture::Wrap::kClamp:
      return std::clamp(i, 0, n - 1);
    case Texture::Wrap::kMirror: {
      const int period = 2 * n;
      int m = i % period;
      if (m < 0) m += period;
      return m < n ? m : period - 1 - m;
    }
    case Texture::Wrap::kRepeat:
    default: {
      const int m = i % n;
      return m < 0 ? m + n : m;
    }
  }
}

// Bilinear between the four texels around (u, v) of one level; texel centres at half units.
Rgb Bilinear(const MipLevel& level, const std::array<Texture::Wrap, 2>& wrap, float u, float v) {
  const float x = u * static_cast<float>(level.width) - 0.5f;
  const float y = v * static_cast<float>(level.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  // Far out (or NaN) coordinates: any texel will do rather than overflowing the ints.
  if (!(std::abs(fx) < 1e8f && std::abs(fy) < 1e8f)) return level.texels[0];
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const float ax = x - fx, ay = y - fy;
  const int xs[2] = {Wrap(x0, level.width, wrap[0]), Wrap(x0 + 1, level.width, wrap[0])};
  const int ys[2] = {Wrap(y0, level.height, wrap[1]), Wrap(y0 + 1, level.height, wrap[1])};
  const auto at = [&](int i, int j) {
    return level.texels[static_cast<size_t>(ys[j]) * level.width + xs[i]];
  };
  return (at(0, 0) * (1 - ax) + at(1, 0) * ax) * (1 - ay) +
         (at(0, 1) * (1 - ax) + at(1, 1) * ax) * ay;
}

// The fraction of [x - w/2, x + w/2] where floor(x) is odd, in closed form: the integral of
// the odd cells' indicator up to x is floor(x / 2) + max(0, x - 2 floor(x / 2) - 1).
float OddFraction(float x, float w) {
  if (!(w > 1e-6f)) return static_cast<float>(static_cast<long long>(std::floor(x)) & 1);
  if (w >= 1e6f) return 0.5f;
  const auto integral = [](double t) {
    const double half = std::floor(t / 2);
    return half + std::max(0.0, t - 2 * half - 1);
  };
  return static_cast<float>((integral(double(x) + w / 2) - integral(double(x) - w / 2)) / w);
}

Rgb Checker(const Texture& t, float u, float v, float width) {
  const float s = t.checker_scale;
  const float a = OddFraction(u * s, width * s), b = OddFraction(v * s, width * s);
  // Odd squares are where exactly one of the two coordinates lies in an odd cell; the box is
  // a product, so the fractions multiply.
  const float odd = a * (1 - b) + b * (1 - a);
  return t.checker_colours[0] * (1 - odd) + t.checker_colours[1] * odd;
}

}  // namespace

Rgb LookupTexture(const Texture& texture, float u, float v, float width) {
  ApplyUvTransform(texture.transform, u, v, width);
  if (texture.kind == Texture::Kind::kChecker) return Checker(texture, u, v, width);
  const MipLevel& finest = texture.levels.front();
  // Level l's texels are 2^l of level 0's: the level whose texel matches the footprint.
  const float texels = width * static_cast<float>(std::max(finest.width, finest.height));
  const float lod = texels > 1 ? std::log2(texels) : 0.0f;
  const int last = static_cast<int>(texture.levels.size()) - 1;
  if (!(lod < static_cast<float>(last))) return Bilinear(texture.levels[last], texture.wrap, u, v);
  const int level = static_cast<int>(lod);
  const float blend = lod - static_cast<float>(level);
  const Rgb fine = Bilinear(texture.levels[level], texture.wrap, u, v);
  if (blend == 0) return fine;
  return fine * (1 - blend) + Bilinear(texture.levels[level + 1], texture.wrap, u, v) * blend;
}

Rgb PointSampleTexture(const Texture& texture, float u, float v) {
  return LookupTexture(texture, u, v, 0);
}

float TextureFootprint(float spread, float t, const Vec3& direction, const Vec3& wo,
                       const Vec3& face, float uv_density) {
  // Oblique surfaces stretch the footprint along one axis; the square covers the longer one
  // (blur rather than aliasing), up to 16 times.
  const float facing = std::max(std::abs(Dot(wo, face)), 1.0f / 16);
  return spread * t * Length(direction) / facing * uv_density;
}

void TexturedMaterial(const std::vector<Texture>& textures, const Material& base, float u, float v,
                      float width, Material* out) {
  const auto look = [&](int index) { return LookupTexture(textures[index], u, v, width); };
  const MaterialTextures& tex = base.textures;
  out->diffuse = base.diffuse;
  out->specular = base.specular;
  out->shininess = base.shininess;
  out->reflective = base.reflective;
  out->emission = base.emission;
  out->roughness = base.roughness;
  out->transmissive = base.transmissive;
  out->ior = base.ior;
  out->textures = base.textures;
  out->metallic_roughness = base.metallic_roughness;
  if (base.metallic_roughness.used) {
    MetallicRoughness p = base.metallic_roughness;
    if (tex.diffuse >= 0) p.base_colour = p.base_colour * look(tex.diffuse);
    if (tex.metallic_roughness >= 0) {
      const Rgb mr = look(tex.metallic_roughness);
      p.roughness *= mr.y;
      p.metallic *= mr.z;
    }
    if (tex.emission >= 0) p.emissive = p.emissive * look(tex.emission);
    ApplyMetallicRoughness(p, *out);
    return;
  }
  if (tex.diffuse >= 0) out->diffuse = base.diffuse * look(tex.diffuse);
  if (tex.specular >= 0) out->specular = base.specular * look(tex.specular);
  if (tex.reflective >= 0) out->reflective = base.reflective * look(tex.reflective);
  if (tex.emission >= 0) out->emission = base.emission * look(tex.emission);
}

}  // namespace adaptrace

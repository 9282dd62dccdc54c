#include <adaptrace/render/materials.h>

namespace adaptrace {

Rgb BlinnPhongSpecular(const Material& m, const Vec3& n, const Vec3& wo, const Vec3& wi) {
  const Vec3 half_vector = wo + wi;
  const float length = Length(half_vector);
  if (length <= 0) return Rgb(0.0f);
  const float cos_h = Dot(n, half_vector / length);
  if (cos_h <= 0) return Rgb(0.0f);
  // (s + 8) / (8 pi): the usual normalisation of the Blinn-Phong lobe.
  const float normalisation = (m.shininess + 8.0f) / (8.0f * kPi);
  return m.specular * (normalisation * std::pow(cos_h, m.shininess));
}

}  // namespace adaptrace

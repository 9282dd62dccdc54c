#include <adaptrace/render/dielectric.h>

#include <cmath>

namespace adaptrace {

float FresnelDielectric(float cos_incident, float eta) {
  const float cos_i = std::min(1.0f, std::abs(cos_incident));
  const float sin2_t = eta * eta * std::max(0.0f, 1.0f - cos_i * cos_i);
  if (sin2_t >= 1.0f) return 1.0f;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  // r_s and r_p with n_i / n_t = eta (divided through by n_t).
  const float r_s = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const float r_p = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (r_s * r_s + r_p * r_p);
}

std::optional<Vec3> Refract(const Vec3& d, const Vec3& n, float eta) {
  const float cos_i = -Dot(d, n);
  const float sin2_t = eta * eta * std::max(0.0f, 1.0f - cos_i * cos_i);
  if (sin2_t >= 1.0f) return std::nullopt;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  return Normalize(d * eta + n * (eta * cos_i - cos_t));
}

}  // namespace adaptrace

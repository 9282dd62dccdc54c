#include <adaptrace/sampling.h>

#include <cmath>

namespace adaptrace {

Vec2 StratifiedSample(int j, int n, Vec2 u) {
  const int cols = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(n)))));
  const int rows = (n + cols - 1) / cols;
  const int cx = j % cols, cy = (j / cols) % rows;
  return {(static_cast<float>(cx) + u.x) / static_cast<float>(cols),
          (static_cast<float>(cy) + u.y) / static_cast<float>(rows)};
}

float GlossyExponent(float roughness) {
  const float r = std::max(roughness, 1e-3f);
  return std::max(0.0f, 2.0f / (r * r) - 2.0f);
}

Vec3 SamplePhongLobe(const Vec3& axis, float exponent, Vec2 u) {
  // Inverting the cdf of cos^n over the sphere: cos(alpha) = u^(1 / (n + 1)).
  const float cos_alpha = std::pow(u.x, 1.0f / (exponent + 1.0f));
  const float sin_alpha = std::sqrt(std::max(0.0f, 1.0f - cos_alpha * cos_alpha));
  const float phi = 2.0f * kPi * u.y;
  const Frame frame = Frame::FromNormal(axis);
  return frame.ToWorld({sin_alpha * std::cos(phi), sin_alpha * std::sin(phi), cos_alpha});
}

}  // namespace adaptrace

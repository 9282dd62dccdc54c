#include <adaptrace/render/environment_light.h>
#include <adaptrace/render/sampling.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

namespace {
constexpr double kPiD = 3.14159265358979323846;

// Index i with cdf[i] <= u < cdf[i + 1] in a non-decreasing cdf of n + 1 entries from 0,
// skipping empty bins.
int Find(const double* cdf, int n, double u) {
  const int i = static_cast<int>(std::upper_bound(cdf, cdf + n + 1, u) - cdf) - 1;
  return std::clamp(i, 0, n - 1);
}
}  // namespace

EnvironmentSampler::EnvironmentSampler(const EnvironmentLight& light) : colour_(light.colour) {
  const float radians = light.rotation_degrees * kPi / 180.0f;
  cos_rotation_ = std::cos(radians), sin_rotation_ = std::sin(radians);
  if (!light.has_map()) {
    total_ = Luminance(colour_);
    mean_luminance_ = Luminance(colour_);
    return;
  }
  width_ = light.map_width, height_ = light.map_height;
  pixels_.resize(light.map_pixels.size());
  for (size_t i = 0; i < pixels_.size(); ++i) pixels_[i] = light.map_pixels[i] * light.intensity;
  weight_.resize(pixels_.size());
  row_cdf_.assign(height_ + 1, 0.0);
  column_cdf_.assign(static_cast<size_t>(height_) * (width_ + 1), 0.0);
  double luminance_sum = 0;
  for (int y = 0; y < height_; ++y) {
    const float sin_theta = std::sin(static_cast<float>(kPiD * (y + 0.5) / height_));
    double* row = &column_cdf_[static_cast<size_t>(y) * (width_ + 1)];
    for (int x = 0; x < width_; ++x) {
      const size_t i = static_cast<size_t>(y) * width_ + x;
      const float luminance = std::max(0.0f, Luminance(pixels_[i]));
      weight_[i] = luminance * sin_theta;
      row[x + 1] = row[x] + weight_[i];
      luminance_sum += double(luminance) * sin_theta;
    }
    const double row_total = row[width_];
    row_cdf_[y + 1] = row_cdf_[y] + row_total;
    if (row_total > 0)
      for (int x = 1; x <= width_; ++x) row[x] /= row_total;
  }
  total_ = row_cdf_[height_];
  if (total_ > 0)
    for (double& c : row_cdf_) c /= total_;
  mean_weight_ = static_cast<float>(total_ / (double(width_) * height_));
  // The sphere's mean: sum of L sin(theta) dtheta dphi over 4 pi.
  mean_luminance_ =
      static_cast<float>(luminance_sum * (kPiD / height_) * (2 * kPiD / width_) / (4 * kPiD));
}

Vec3 EnvironmentSampler::ToLocal(const Vec3& d) const {  // turned by -rotation about y
  return {cos_rotation_ * d.x - sin_rotation_ * d.z, d.y,
          sin_rotation_ * d.x + cos_rotation_ * d.z};
}

Vec3 EnvironmentSampler::ToWorld(const Vec3& d) const {
  return {cos_rotation_ * d.x + sin_rotation_ * d.z, d.y,
          -sin_rotation_ * d.x + cos_rotation_ * d.z};
}

int EnvironmentSampler::PixelIndex(const Vec3& local, float* sin_theta) const {
  const float y = std::clamp(local.y, -1.0f, 1.0f);
  const float theta = std::acos(y);
  *sin_theta = std::sqrt(std::max(0.0f, 1 - y * y));
  const float u = 0.5f + std::atan2(local.x, -local.z) / (2 * kPi);
  const float v = theta / kPi;
  const int x = std::clamp(static_cast<int>(u * width_), 0, width_ - 1);
  const int row = std::clamp(static_cast<int>(v * height_), 0, height_ - 1);
  return row * width_ + x;
}

Rgb EnvironmentSampler::Radiance(const Vec3& d) const {
  if (!has_map()) return colour_;
  float sin_theta;
  return pixels_[PixelIndex(ToLocal(d), &sin_theta)];
}

EnvironmentSampler::Sample EnvironmentSampler::Draw(Vec2 u, const Vec3& normal) const {
  if (empty()) return {};
  if (!has_map()) {
    const Vec3 d = SamplePhongLobe(normal, 1.0f, u);  // density cos / pi
    return {d, Pdf(d, normal)};
  }
  const int y = Find(row_cdf_.data(), height_, u.y);
  const double row_p = row_cdf_[y + 1] - row_cdf_[y];
  const double* row = &column_cdf_[static_cast<size_t>(y) * (width_ + 1)];
  const int x = Find(row, width_, u.x);
  const double column_p = row[x + 1] - row[x];
  // Continuous position within the pixel (the remainders of u).
  const double fy = row_p > 0 ? std::clamp((u.y - row_cdf_[y]) / row_p, 0.0, 1.0) : 0.5;
  const double fx = column_p > 0 ? std::clamp((u.x - row[x]) / column_p, 0.0, 1.0) : 0.5;
  const double theta = kPiD * (y + std::min(fy, 0.999999)) / height_;
  const double phi = 2 * kPiD * ((x + std::min(fx, 0.999999)) / width_ - 0.5);
  const double sin_theta = std::sin(theta);
  const Vec3 local(static_cast<float>(sin_theta * std::sin(phi)),
                   static_cast<float>(std::cos(theta)),
                   static_cast<float>(-sin_theta * std::cos(phi)));
  const Vec3 d = ToWorld(local);
  // The density where the direction lands (its own pixel, as Radiance looks it up).
  return {d, Pdf(d, normal)};
}

float EnvironmentSampler::Pdf(const Vec3& d, const Vec3& normal) const {
  if (empty()) return 0;
  if (!has_map()) return std::max(0.0f, Dot(d, normal)) / kPi;
  float sin_theta;
  const int i = PixelIndex(ToLocal(d), &sin_theta);
  if (!(sin_theta > 0)) return 0;
  return static_cast<float>(weight_[i] / mean_weight_ / (2 * kPiD * kPiD * sin_theta));
}

}  // namespace adaptrace

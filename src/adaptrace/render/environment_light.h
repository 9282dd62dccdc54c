#pragma once
// The environment light as shading sees it (SceneDescription::environment): its radiance
// along a direction, and directions drawn in proportion to it.
//
//   constant colour  directions cosine-weighted about the shading normal (pdf cos / pi), so
//                    an unoccluded diffuse point gets exactly kd L from every sample
//   map              a 2D piecewise-constant distribution over the map's pixels, each
//                    weighted by its luminance times sin(theta) of its row (the solid angle
//                    a pixel covers); pdf(direction) = pdf(u, v) / (2 pi^2 sin(theta))
//
// Map coordinates: u = 0.5 + atan2(x, -z) / (2 pi), v = acos(y) / pi of the direction turned
// by -rotation about +y; pixel (floor(u w), floor(v h)), nearest, so the radiance is constant
// over a pixel exactly as the distribution is.

#include <adaptrace/scene/scene_description.h>
#include <adaptrace/util/random.h>
#include <adaptrace/util/vecmath.h>

#include <vector>

namespace adaptrace {

class EnvironmentSampler {
 public:
  explicit EnvironmentSampler(const EnvironmentLight& light);

  // Radiance arriving from unit direction d (pointing away from the receiver).
  Rgb Radiance(const Vec3& d) const;
  bool has_map() const { return width_ > 0; }
  // Whether there is any light to sample.
  bool empty() const { return !(total_ > 0); }

  struct Sample {
    Vec3 direction;  // unit
    float pdf = 0;   // solid angle; 0: no sample
  };
  // A direction for u in [0, 1)^2 (normal: the shading normal, for the constant colour).
  Sample Draw(Vec2 u, const Vec3& normal) const;
  // Draw's density along unit d.
  float Pdf(const Vec3& d, const Vec3& normal) const;
  // Mean radiance luminance over the sphere (for weighing it against other lights).
  float MeanLuminance() const { return mean_luminance_; }

 private:
  Vec3 ToLocal(const Vec3& d) const;
  Vec3 ToWorld(const Vec3& d) const;
  int PixelIndex(const Vec3& local, float* sin_theta) const;

  Rgb colour_;
  int width_ = 0, height_ = 0;
  std::vector<Rgb> pixels_;         // times intensity
  std::vector<float> weight_;       // per pixel: luminance x sin(theta of its row)
  std::vector<double> row_cdf_;     // height + 1: rows' weight below row y, over the total
  std::vector<double> column_cdf_;  // height x (width + 1): within each row, normalised
  double total_ = 0;                // sum of the weights (constant colour: its luminance)
  float mean_weight_ = 0;           // total / (width height): pdf(u, v) = weight / mean
  float mean_luminance_ = 0;
  float cos_rotation_ = 1, sin_rotation_ = 0;
};

}  // namespace adaptrace

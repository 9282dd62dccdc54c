#pragma once
// Perspective camera: a pinhole, or a thin lens when the aperture is non-zero, open over a
// shutter interval. Callers pass a CameraSample, so depth of field and motion blur only
// change what they put in it.

#include <adaptrace/accel/ray.h>
#include <adaptrace/scene/scene_description.h>
#include <adaptrace/util/random.h>

namespace adaptrace {

struct CameraSample {
  Vec2 film;              // continuous raster position: (0,0) top-left corner, (w,h) bottom-right
  Vec2 lens{0.5f, 0.5f};  // point on the lens in [0,1)^2; the centre for a pinhole
  float time = 0;         // fraction of the shutter interval in [0, 1]
};

class Camera {
 public:
  Camera(const CameraDescription& description, int width, int height);

  // A unit-direction ray through `sample`.
  Ray GenerateRay(const CameraSample& sample) const {
    Ray ray;
    GenerateRay(sample, ray);
    return ray;
  }
  // The same, written in place (camera rays are made in batches). Inline for the pinhole.
  void GenerateRay(const CameraSample& sample, Ray& ray) const {
    if (aperture_radius_ > 0) return ThinLensRays(&sample, 1, &ray);
    const float ndc_x = 2.0f * sample.film.x / static_cast<float>(width_) - 1.0f;
    const float ndc_y = 1.0f - 2.0f * sample.film.y / static_cast<float>(height_);
    const Vec3 direction = forward_ + right_ * (ndc_x * half_width_) + up_ * (ndc_y * half_height_);
    ray.tmin = 0;
    ray.tmax = std::numeric_limits<float>::infinity();
    ray.time = sample.time;
    ray.origin = eye_;
    ray.direction = Normalize(direction);
  }
  // The rays through `count` samples (a pixel's), rays[i] through samples[i]: the same bits
  // as GenerateRay one by one.
  void GenerateRays(const CameraSample* samples, int count, Ray* rays) const {
    if (aperture_radius_ > 0) return ThinLensRays(samples, count, rays);
    for (int i = 0; i < count; ++i) GenerateRay(samples[i], rays[i]);
  }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  // Rays through the lens samples that meet the pinhole rays of the film samples in focus,
  // four at a time in SIMD lanes; GenerateRay is one lane of it. Defined with the lane forms
  // (packets/camera_lanes.cpp).
  void ThinLensRays(const CameraSample* samples, int count, Ray* rays) const;

  Vec3 eye_;
  Vec3 right_, up_, forward_;       // orthonormal camera frame
  float half_width_, half_height_;  // of the image plane at distance 1
  float aperture_radius_, focus_distance_;
  int width_, height_;
};

// Concentric (Shirley-Chiu) map from the unit square to the unit disc: keeps strata compact.
// One lane of ThinLensRays' map (packets/camera_lanes.cpp).
Vec2 SampleUnitDisc(Vec2 u);

}  // namespace adaptrace

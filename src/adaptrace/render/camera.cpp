#include <adaptrace/render/camera.h>

#include <algorithm>
#include <limits>

namespace adaptrace {

Camera::Camera(const CameraDescription& d, int width, int height)
    : eye_(d.eye), width_(width), height_(height) {
  forward_ = Normalize(d.target - d.eye);
  right_ = Normalize(Cross(forward_, d.up));
  up_ = Cross(right_, forward_);
  half_height_ = std::tan(0.5f * d.vertical_fov_degrees * kPi / 180.0f);
  half_width_ = half_height_ * static_cast<float>(width) / static_cast<float>(height);
  aperture_radius_ = d.aperture_radius;
  focus_distance_ = d.focus_distance > 0 ? d.focus_distance : Length(d.target - d.eye);
}

}  // namespace adaptrace

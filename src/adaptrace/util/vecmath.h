#pragma once
// Small 3-vector used for points, directions and linear RGB colours alike.

#include <algorithm>
#include <cmath>

namespace adaptrace {

struct Vec3 {
  float x = 0, y = 0, z = 0;

  constexpr Vec3() = default;
  constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
  constexpr explicit Vec3(float s) : x(s), y(s), z(s) {}

  constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec3 operator-() const { return {-x, -y, -z}; }
  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x, y += o.y, z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x, y -= o.y, z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(float s) {
    x *= s, y *= s, z *= s;
    return *this;
  }
  constexpr Vec3& operator*=(const Vec3& o) {
    x *= o.x, y *= o.y, z *= o.z;
    return *this;
  }
  constexpr Vec3& operator/=(float s) { return *this *= 1.0f / s; }
  constexpr bool operator==(const Vec3&) const = default;
};

using Rgb = Vec3;  // linear RGB radiance or reflectance

constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
constexpr Vec3 operator*(Vec3 a, const Vec3& b) { return a *= b; }
constexpr Vec3 operator*(Vec3 a, float s) { return a *= s; }
constexpr Vec3 operator*(float s, Vec3 a) { return a *= s; }
constexpr Vec3 operator/(Vec3 a, float s) { return a /= s; }

constexpr float Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float Length(const Vec3& v) { return std::sqrt(Dot(v, v)); }
inline Vec3 Normalize(const Vec3& v) { return v / Length(v); }
constexpr Vec3 Lerp(float t, const Vec3& a, const Vec3& b) { return a * (1 - t) + b * t; }
constexpr float MaxComponent(const Vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }
constexpr float MaxAbsComponent(const Vec3& v) {
  return std::max(std::abs(v.x), std::max(std::abs(v.y), std::abs(v.z)));
}
constexpr Vec3 Min(const Vec3& a, const Vec3& b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
constexpr Vec3 Max(const Vec3& a, const Vec3& b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline bool IsFinite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
constexpr float Luminance(const Rgb& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// Mirror direction of d about the normal n (both pointing any way; n unit length).
constexpr Vec3 Reflect(const Vec3& d, const Vec3& n) { return d - 2 * Dot(d, n) * n; }

// An orthonormal basis around a unit vector (Duff et al. 2017, branchless).
struct Frame {
  Vec3 s, t, n;
  static Frame FromNormal(const Vec3& n) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    return {Vec3(1 + sign * n.x * n.x * a, sign * b, -sign * n.x),
            Vec3(b, sign + n.y * n.y * a, -n.y), n};
  }
  Vec3 ToWorld(const Vec3& local) const { return s * local.x + t * local.y + n * local.z; }
};

constexpr float kPi = 3.14159265358979323846f;

}  // namespace adaptrace

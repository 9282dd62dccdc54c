#pragma once
// Refraction at a smooth dielectric boundary: Snell's law and the exact Fresnel equations
// for unpolarised light.

#include <adaptrace/util/vecmath.h>

#include <optional>

namespace adaptrace {

// Fraction of light reflected at an interface, for the cosine of the incident angle
// (> 0) and eta = n_incident / n_transmitted. 1 under total internal reflection.
float FresnelDielectric(float cos_incident, float eta);

// Direction refracted from incident direction d (unit, towards the surface) through a
// surface with unit normal n facing the incident side; nothing on total internal reflection.
std::optional<Vec3> Refract(const Vec3& d, const Vec3& n, float eta);

}  // namespace adaptrace

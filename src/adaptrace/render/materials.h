#pragma once
// Evaluating the paper's material: Lambert diffuse plus energy-normalised Blinn-Phong.

#include <adaptrace/scene/scene_description.h>

namespace adaptrace {

// Blinn-Phong lobe value f_s(wo, wi) (without the cosine), normalised so a white ks
// reflects at most all incident energy. wo and wi point away from the surface.
Rgb BlinnPhongSpecular(const Material& m, const Vec3& n, const Vec3& wo, const Vec3& wi);

inline bool HasSpecularLobe(const Material& m) { return MaxComponent(m.specular) > 0; }
inline bool IsMirror(const Material& m) { return MaxComponent(m.reflective) > 0; }

}  // namespace adaptrace

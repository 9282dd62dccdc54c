#pragma once
// The named sample dimensions: which random stream each effect draws from. Every stream is
// derived from the pixel's stream, so extra adaptive samples continue the first ones
// deterministically and no two effects share numbers.
//
//   pixel stream ── kFilm      2D per camera sample j   (antialiasing)
//               ├─ kTime      1D per camera sample j   (motion blur)
//               ├─ kLens      2D per camera sample j   (depth of field)
//               └─ kPath + j  the path of camera sample j, then per bounce:
//                    ├─ kShadow + light   2D per shadow sample k (soft shadows)
//                    ├─ kGlossy           2D per glossy sample k
//                    ├─ kGlossyLight      2D per light sample k of a glossy point (MIS)
//                    ├─ kGlossyPath + k   the path that glossy ray k continues
//                    └─ kBounce           the path continuing a mirror/refraction bounce

#include <adaptrace/util/random.h>

namespace adaptrace::streams {

inline constexpr uint64_t kFilm = 1;
inline constexpr uint64_t kTime = 2;
inline constexpr uint64_t kLens = 3;
inline constexpr uint64_t kBounce = 4;
inline constexpr uint64_t kGlossy = 5;
inline constexpr uint64_t kReflectionBranch = 6;
inline constexpr uint64_t kRefractionBranch = 7;
inline constexpr uint64_t kGlossyLight = 8;
inline constexpr uint64_t kPath = uint64_t{1} << 32;
inline constexpr uint64_t kShadow = uint64_t{2} << 32;
inline constexpr uint64_t kGlossyPath = uint64_t{3} << 32;

}  // namespace adaptrace::streams

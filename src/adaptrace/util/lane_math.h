#pragma once
// float as a one-lane type: the operations packets/simd_lanes.h gives its lane types, under
// the same names, so a formula is written once as a template over F (float, or lanes) and
// gives the same bits either way. Comparisons of floats give bool where lanes give masks.

#include <cmath>

namespace adaptrace {

inline float Max(float a, float b) { return a > b ? a : b; }  // as a lane's max
inline float Min(float a, float b) { return a < b ? a : b; }  // as a lane's min
inline float Sqrt(float a) { return std::sqrt(a); }
// mask ? a : b
inline float Select(bool mask, float a, float b) { return mask ? a : b; }

// Of masks.
inline bool And(bool a, bool b) { return a & b; }
inline bool Or(bool a, bool b) { return a | b; }

// a . b for vectors given as three components.
template <class F>
inline F Dot3(F ax, F ay, F az, F bx, F by, F bz) {
  return ax * bx + ay * by + az * bz;
}

}  // namespace adaptrace

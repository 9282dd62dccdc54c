#pragma once
// The paper's adaptive methods, each a test plus a refinement rule over a domain
// (domain.h), knowing no physics and no ray tracer:
//
//   method           domain   test                                refinement
//   FUM              pixel    centre vs mean of 4 random          full N        pixel_methods.h
//   TUM              pixel    centre vs mean of 4 random          doubling      pixel_methods.h
//   SQM              pixel,   each quadrant vs the four's mean    quadrant      sqm.h
//                    light                                        recursion
//   FPM              light    4 corners: all lit / all blocked    full N        penumbra_methods.h
//   TPM              light    4 corners: all lit / all blocked    doubling      penumbra_methods.h
//   adaptive glossy  lobe     any of 4 samples vs their mean      doubling      adaptive_glossy.h
//   adaptive motion  shutter  any two of 5 shutter times          full N        adaptive_motion.h
//
// The shared tests and rules are in refinement.h. This header includes them all.

#include <adaptrace/adaptive/adaptive_glossy.h>
#include <adaptrace/adaptive/adaptive_motion.h>
#include <adaptrace/adaptive/domain.h>
#include <adaptrace/adaptive/penumbra_methods.h>
#include <adaptrace/adaptive/pixel_methods.h>
#include <adaptrace/adaptive/refinement.h>
#include <adaptrace/adaptive/sqm.h>

#pragma once
// --target-scope image for the nested `auto` effects (shadows, glossy) when no pixel effect
// is `auto`: their points stop on a per-point target, so bringing the image's relMSE to
// --target-error takes passes that render pixels again at a tighter one:
//   pilot    one pixel in each 4 x 4 block (fewer blocks on small images) at the forced
//            minimum: their estimates give the threshold t at which the image meets the
//            target when every pixel samples to t, and lands at about 0.6 t where the
//            minimum does not meet it already (RerenderThreshold, adaptive/error_budget.h)
//   image    every pixel with t as its target
//   then     where the image's own estimates still miss the target, the fewest pixels that
//            bring it there are rendered again at a new threshold, at most twice
// A pixel rendered again starts its samples from the beginning of its sequences, so its
// result does not depend on the passes before: the same bits for any threads, tiles and
// processes. The rays of every pass count in the totals and in the film's per-pixel counts
// (the heatmaps show every ray spent); the error estimate is that of the pass that made
// the pixel's colour.

#include <adaptrace/render/renderer.h>

namespace adaptrace {

// Render() for settings where UsesNestedAuto holds, no pixel effect is auto, and the
// target's scope is the image.
RenderResult RenderNestedAutoPasses(const Scene& scene, const RenderOptions& options);

}  // namespace adaptrace

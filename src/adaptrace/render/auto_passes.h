#pragma once
// The `auto` pixel methods over the whole image, in passes (as Cycles' adaptive sampling):
//   pass 0   every pixel draws the forced minimum (PixelEstimator::AutoStep)
//   then     after each pass every pixel's estimate is scored again at the convergence
//            the whole image shows (ConvergenceRatio, adaptive/error_estimate.h), and a
//            pixel below its maximum asks for more when its estimate is above the target
//            (--target-scope pixel), or when its estimate over its count is above the
//            threshold that brings the image's estimate to the target with the fewest
//            samples (image: adaptive/error_budget.h), or when a gate is open below the
//            gated floor (its samples hit different surfaces, its first sample another
//            surface than a neighbour's, or a moving object's swept footprint covers it);
//            the asks are dilated to the 8 neighbours, and those pixels double their own
//            count in the next pass (one that stopped earlier too), until none asks
// Decisions use only the previous pass's per-pixel results, and a pixel's samples are a
// deterministic continuation, so the image is the same bits for any threads and tiles.
// The film holds the best image so far after every pass (and on cancel).

#include <adaptrace/render/renderer.h>

namespace adaptrace {

// Render() for settings where UsesPixelAuto holds.
RenderResult RenderAutoPasses(const Scene& scene, const RenderOptions& options);

}  // namespace adaptrace

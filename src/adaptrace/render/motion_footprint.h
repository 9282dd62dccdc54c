#pragma once
// The motion gate of the `auto` method: which pixels may see a moving object at some time
// of the shutter. Each moving object's bounds, swept from shutter open to close, project to
// a rectangle of the film (through any point of the lens when there is one); the pixels in
// it, and one more around, are gated. Conservative: a pixel outside cannot see the object
// at any time, however small or fast the object, so only gated pixels need time samples
// beyond the statistics' minimum.

#include <adaptrace/scene/scene_description.h>

#include <cstdint>
#include <vector>

namespace adaptrace {

// Row-major, 1 where a moving object's swept bounds may be seen; all 0 without motion.
std::vector<uint8_t> MovingObjectFootprint(const SceneDescription& scene, int width, int height);

}  // namespace adaptrace

#pragma once
// Textures in JSON scene files (docs/scene-format.md, "Textures"): wherever a material takes a
// colour it also takes {"texture": FILE} or {"checker": {...}}, optionally with a "factor".

#include <adaptrace/scene/scene_file_reader.h>

namespace adaptrace::scene_file {

// A colour, or a texture object: the texture is appended to the scene and its index stored
// in *texture; the returned colour is the factor it multiplies (1 unless given).
Rgb ReadColourOrTexture(const LocatedValue& value, std::string_view what, SceneReader& reader,
                        int* texture);

}  // namespace adaptrace::scene_file

#pragma once
// What a render did, as data: the stats JSON file and the one-line summary both come
// from here. JSON keys are an interface (scripts read them): add, never rename.

#include <adaptrace/render/renderer.h>
#include <adaptrace/util/output_file.h>  // WriteFileAtomically, for the stats file

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace adaptrace {

nlohmann::json RenderStatsJson(const SceneDescription& scene, const RenderOptions& options,
                               const RenderResult& result);

// "640x480 in 0.41 s on 2 threads: 307200 camera + 520311 shadow = 827511 rays, 2.1 Mrays/s",
// then a line per effect that is on.
std::string RenderSummary(const RenderOptions& options, const RenderResult& result);

}  // namespace adaptrace

// adaptrace scene list | adaptrace scene export SCENE [-o FILE]

#include <adaptrace/report/stats.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/scene/scene_source.h>
#include <adaptrace/util/progress.h>
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "commands.h"
#include "interrupts.h"
#include "render_outputs.h"

namespace adaptrace::cli {

namespace {

// SCENE is builtin:NAME, a bare built-in name (as `scene list` shows them, without the
// prefix) when no file of that name exists, or a scene file.
SceneDescription LoadExported(const std::string& scene) {
  std::error_code error;
  if (scene.rfind(kBuiltinPrefix, 0) != 0 && !std::filesystem::exists(scene, error))
    for (const BuiltinSceneInfo& info : ListBuiltinScenes())
      if (info.name == scene) return MakeBuiltinScene(scene);
  return LoadSceneSource(scene);
}

void RunExport(const std::string& scene, const std::string& output) {
  SceneDescription description;
  std::string text;
  {
    const LoadingGuard loading;  // and while the text is made: no file is written yet
    {
      const StatusLine status("adaptrace: loading " + scene, true);
      description = LoadExported(scene);
    }
    text = SceneToJson(description);
  }
  // Meshes from files are written inline (scene-format.md): say so, with their size.
  for (const TriangleMesh& mesh : description.meshes)
    if (std::filesystem::exists(mesh.source))
      fmt::print(stderr,
                 "adaptrace: note: the mesh of {} is written inline ({} triangles, {} vertices), "
                 "with its transform applied; the export does not refer to the file\n",
                 mesh.source, mesh.triangles.size(), mesh.positions.size());
  if (output.empty()) {
    fmt::print("{}", text);
  } else {
    WriteFileAtomically(output, text);
    cli::ReportWritten(output);  // as render's "wrote" lines
  }
}

}  // namespace

Command AddSceneCommand(CLI::App& app) {
  CLI::App* scene = app.add_subcommand(
      "scene", "List built-in scenes, or export a scene as an editable file with every key");
  scene->require_subcommand(1);
  CLI::App* list = scene->add_subcommand("list", "List the built-in scenes");
  CLI::App* export_command = scene->add_subcommand(
      "export", "Write a built-in scene or a scene file as a scene file with every key");
  auto name = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  export_command
      ->add_option("scene", *name,
                   "A built-in scene (NAME or builtin:NAME, see `adaptrace scene list`) or a "
                   "scene file")
      ->required();
  export_command->add_option("-o,--output", *output, "File to write (default: standard output)");
  export_command->footer(
      "Meshes loaded from files are written inline, transformed (a note on stderr says so).\n"
      "Examples:\n"
      "  adaptrace scene export default -o my-scene.json\n"
      "  adaptrace scene export scene-with-mesh.json -o everything-inline.json\n"
      "  adaptrace render my-scene.json");
  return {scene, [=] {
            if (list->parsed()) {
              for (const BuiltinSceneInfo& info : ListBuiltinScenes())
                fmt::print("builtin:{:<12} {}\n", info.name, info.summary);
              return;
            }
            RunExport(*name, *output);
          }};
}

}  // namespace adaptrace::cli

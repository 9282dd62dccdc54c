// adaptrace scene list | adaptrace scene export NAME [-o FILE]

#include <adaptrace/report/stats.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/scene_file.h>
#include <fmt/format.h>

#include <memory>

#include "commands.h"

namespace adaptrace::cli {

Command AddSceneCommand(CLI::App& app) {
  CLI::App* scene =
      app.add_subcommand("scene", "List built-in scenes or export one as an editable file");
  scene->require_subcommand(1);
  CLI::App* list = scene->add_subcommand("list", "List the built-in scenes");
  CLI::App* export_command =
      scene->add_subcommand("export", "Write a built-in scene as a scene file you can edit");
  auto name = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  export_command->add_option("name", *name, "Built-in scene name (see `adaptrace scene list`)")
      ->required();
  export_command->add_option("-o,--output", *output, "File to write (default: standard output)");
  export_command->footer(
      "Examples:\n"
      "  adaptrace scene export default -o my-scene.json\n"
      "  adaptrace render my-scene.json");
  return {scene, [=] {
            if (list->parsed()) {
              for (const BuiltinSceneInfo& info : ListBuiltinScenes())
                fmt::print("builtin:{:<12} {}\n", info.name, info.summary);
              return;
            }
            const std::string text = SceneToJson(MakeBuiltinScene(*name));
            if (output->empty()) {
              fmt::print("{}", text);
            } else {
              WriteFileAtomically(*output, text);
              fmt::print(stderr, "adaptrace: wrote {}\n", *output);
            }
          }};
}

}  // namespace adaptrace::cli

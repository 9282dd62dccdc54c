// adaptrace: adaptive distributed ray tracing. See `adaptrace --help`.

#include <adaptrace/util/errors.h>
#include <fmt/format.h>

#include "commands.h"
#include "interrupts.h"

int main(int argc, char** argv) {
  CLI::App app{"adaptrace: a CPU renderer for adaptive distributed ray tracing"};
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  adaptrace render                      render the built-in default scene to render.png\n"
      "  adaptrace render scene.json -o a.png  render a scene file\n"
      "  adaptrace scene export default -o my.json\n"
      "Run `adaptrace COMMAND --help` for the options of each command.");
  const std::vector<adaptrace::cli::Command> commands = {
      adaptrace::cli::AddRenderCommand(app),  adaptrace::cli::AddSceneCommand(app),
      adaptrace::cli::AddDiffCommand(app),    adaptrace::cli::AddCompareCommand(app),
      adaptrace::cli::AddFiguresCommand(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const adaptrace::cli::Command& command : commands)
      if (command.app->parsed()) command.run();
  } catch (const adaptrace::cli::Interrupted& e) {
    fmt::print(stderr, "{}\n", e.what());
    return adaptrace::cli::kInterruptedExitCode;
  } catch (const adaptrace::InputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "adaptrace: error: {}\n", e.what());
    return 1;
  }
  return 0;
}

// adaptrace: adaptive distributed ray tracing. See `adaptrace --help`.

#include <adaptrace/distributed/session.h>
#include <fmt/format.h>

#include <string>
#include <string_view>

#include "commands.h"
#include "interrupts.h"

namespace {

// Every error the CLI prints starts with "adaptrace: error: ". A located one
// ("scene.json:3:7: error: ...") keeps its location right after it.
std::string ErrorLine(const std::string& message) {
  constexpr std::string_view kPrefix = "adaptrace: error: ", kMarker = ": error: ";
  if (message.rfind(kPrefix, 0) == 0) return message;
  const size_t marker = message.find(kMarker);
  if (marker != std::string::npos)
    return std::string(kPrefix) + message.substr(0, marker) + ": " +
           message.substr(marker + kMarker.size());
  return std::string(kPrefix) + message;
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun or srun: MPI for the whole run (docs/distributed.md); nothing otherwise.
  const adaptrace::distributed::Session session(argc, argv);
  CLI::App app{"adaptrace: a CPU renderer for adaptive distributed ray tracing"};
  // Before the subcommands are added: they copy it.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return ErrorLine(e.what()) + "\nRun with --help for more information.\n";
  });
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
    const int code = app.exit(e);  // under MPI only the root's output is seen
    if (code != 0) adaptrace::distributed::FailBeforeStart(e.what());
    return code;
  }
  // `render`, `compare` and `figures` share their work between processes; the root runs
  // the other commands alone.
  bool shared = false;
  for (const char* name : {"render", "compare", "figures"})
    shared = shared || app.get_subcommand(name)->parsed();
  if (!shared) {
    adaptrace::distributed::NothingToShare();
    if (!adaptrace::distributed::IsRoot()) return 0;
  }
  try {
    for (const adaptrace::cli::Command& command : commands)
      if (command.app->parsed()) command.run();
  } catch (const adaptrace::cli::Interrupted& e) {
    if (adaptrace::distributed::FailBeforeStart(e.what())) fmt::print(stderr, "{}\n", e.what());
    return adaptrace::cli::kInterruptedExitCode;
  } catch (const std::exception& e) {  // InputError and anything unexpected alike
    // Under MPI the root reports an error before the render once, whichever rank had it.
    if (adaptrace::distributed::FailBeforeStart(e.what()))
      fmt::print(stderr, "{}\n", ErrorLine(e.what()));
    return 1;
  }
  return 0;
}

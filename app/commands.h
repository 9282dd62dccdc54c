#pragma once
// The subcommands of the adaptrace CLI. Each registers its options on the app and returns
// the action to run when it was chosen; actions throw InputError on bad input.

#include <CLI/CLI.hpp>
#include <functional>

namespace adaptrace::cli {

struct Command {
  CLI::App* app;
  std::function<void()> run;
};

Command AddRenderCommand(CLI::App& app);
Command AddSceneCommand(CLI::App& app);
Command AddDiffCommand(CLI::App& app);
Command AddCompareCommand(CLI::App& app);
Command AddFiguresCommand(CLI::App& app);

}  // namespace adaptrace::cli

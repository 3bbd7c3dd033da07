// Each subcommand of the volcast CLI registers itself on the app; main() runs the chosen one.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace volcast::cli {

// Runs after parsing when the subcommand was chosen; returns the exit code.
using CommandAction = std::function<int()>;

void addRenderCommand(CLI::App& app, CommandAction& action);

}  // namespace volcast::cli

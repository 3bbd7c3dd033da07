// Each subcommand of the volcast CLI registers itself (a static CommandRegistration in its own
// cmd_*.cpp file), so adding a command never touches main.cpp.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace volcast::cli {

// Set by a subcommand's parse callback; run after parsing; returns the exit code.
using CommandAction = std::function<int()>;
using AddCommand = void (*)(CLI::App& app, CommandAction& action);

struct CommandRegistration {
  CommandRegistration(int order, AddCommand add);
};

// Registered commands, sorted by order (help lists them in that order).
std::vector<AddCommand> registeredCommands();

}  // namespace volcast::cli

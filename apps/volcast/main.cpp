// volcast: the command line. One catch at the edge turns errors into messages and exit codes
// (0 ok, 1 usage, 2 bad input, 3 runtime or GPU failure).
#include <cstdio>
#include <exception>

#include "arg_parsing.h"
#include "commands.h"
#include "volcast/error.h"

int main(int argc, char** argv) {
  CLI::App app{"volcast: a streaming direct volume renderer (CPU and CUDA)", "volcast"};
  app.require_subcommand(1);
  volcast::cli::CommandAction action;
  for (volcast::cli::AddCommand add : volcast::cli::registeredCommands())
    add(app, action);
  volcast::cli::guardNumericOptions(app);
  app.failure_message(volcast::cli::failureMessage);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 1;
  }
  try {
    return action ? action() : 1;
  } catch (const volcast::Error& e) {
    std::fprintf(stderr, "volcast: error: %s\n", e.what());
    return volcast::exitCodeFor(e.kind());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "volcast: error: out of host memory\n");
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "volcast: error: %s\n", e.what());
    return 3;
  }
}

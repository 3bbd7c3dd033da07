// Small helpers the tests share: where the real datasets live, where outputs go, how to run a
// command (the built CLI) and read what it printed.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace volcast::testing {

inline std::string sharedDataDir() {
  return VOLCAST_SHARED_DATA;
}

// Path of a dataset under ../shared/data; skips the test with a clear message when the folder
// is absent (a checkout without shared/), fails when the folder is there but the file is not.
#define VOLCAST_REQUIRE_DATASET(var, relative)                                               \
  std::string var = volcast::testing::sharedDataDir() + "/" + (relative);                    \
  if (!std::filesystem::exists(volcast::testing::sharedDataDir())) {                         \
    GTEST_SKIP() << "../shared/data is absent; skipping the real-data test on " << relative; \
  }                                                                                          \
  ASSERT_TRUE(std::filesystem::exists(var)) << "dataset missing: " << var

inline std::string testOutputPath(const std::string& name) {
  std::filesystem::create_directories(VOLCAST_TEST_OUTPUT_DIR);
  return std::string(VOLCAST_TEST_OUTPUT_DIR) + "/" + name;
}

struct CommandResult {
  int exitCode = -1;   // 128 + the signal when a signal ended it
  std::string output;  // stdout and stderr together
};

// Runs a shell command line, collecting its stdout (the line redirects stderr as it likes).
inline CommandResult runShell(const std::string& commandLine) {
  CommandResult r;
  FILE* p = popen(commandLine.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0)
    r.output.append(buf, n);
  const int status = pclose(p);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// Runs a shell command line, collecting its stdout and stderr.
inline CommandResult runCommand(const std::string& commandLine) {
  return runShell(commandLine + " 2>&1");
}

#ifdef VOLCAST_CLI_PATH
// Runs the built `volcast` with the given arguments.
inline CommandResult runCli(const std::string& args) {
  return runCommand(std::string(VOLCAST_CLI_PATH) + " " + args);
}
#endif

}  // namespace volcast::testing

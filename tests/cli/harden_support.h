// What the hardening tests (issue 18) share: the built CLI run as a child process with its exit
// code or signal, stdout, stderr, peak memory and time, optionally under a memory limit and a
// time limit, or started in the background for tests that interfere with it while it runs; a
// seeded random source whose seed every test prints (VOLCAST_TEST_SEED replays one).
// VOLCAST_CLI=/path/to/volcast runs another binary (e.g. an older build, to see the tests fail
// before the fixes).
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "sanitizer_build.h"
#include "unit/io_test_util.h"

namespace volcast::harden {

namespace fs = std::filesystem;
using iotest::TempDir;

struct Run {
  int code = -1;   // exit status, or -1 when a signal ended it
  int signal = 0;  // the signal that ended it, else 0
  std::string out, err;
  long maxRssKb = 0;  // peak resident memory of the child
  double seconds = 0;
  bool timedOut = false;
};

using testing::kSanitized;

// A peak-memory budget for the child: kb, or three times that under ASan.
constexpr long memoryBudgetKb(long kb) {
  return kSanitized ? 3 * kb : kb;
}

struct RunLimits {
  uint64_t addressSpaceBytes = 0;  // RLIMIT_AS of the child (0: none; ignored under ASan)
  uint64_t fileSizeBytes = 0;      // RLIMIT_FSIZE, with SIGXFSZ ignored (writes fail: EFBIG)
  double timeoutSeconds = 120;     // then SIGKILL (timedOut)
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// In a forked child: replaces it with the CLI at cli run on args (exit 127 when that fails).
[[noreturn]] inline void execCli(const char* cli, const std::vector<std::string>& args) {
  std::vector<char*> argv{const_cast<char*>(cli)};
  for (const auto& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(cli, argv.data());
  std::_Exit(127);
}

// A child running the CLI with stdout and stderr going to files in dir.
class Child {
 public:
  Child(const std::vector<std::string>& args, const TempDir& dir, const RunLimits& limits = {})
      : outPath_(dir.file(".child-out-" + std::to_string(++counter()))),
        errPath_(outPath_ + ".err"),
        limits_(limits),
        start_(std::chrono::steady_clock::now()) {
    std::fflush(nullptr);  // nothing buffered is written twice by the child
    pid_ = ::fork();
    if (pid_ == 0) exec(args);
  }
  pid_t pid() const { return pid_; }
  bool running() {
    if (done_) return false;
    int status = 0;
    struct rusage ru {};
    const pid_t r = ::wait4(pid_, &status, WNOHANG, &ru);
    if (r == pid_) finish(status, ru);
    return !done_;
  }
  Run wait() {
    const auto deadline = start_ + std::chrono::duration<double>(limits_.timeoutSeconds);
    while (running()) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        run_.timedOut = true;
        int status = 0;
        struct rusage ru {};
        ::wait4(pid_, &status, 0, &ru);
        finish(status, ru);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return run_;
  }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  [[noreturn]] void exec(const std::vector<std::string>& args) {
    if (limits_.addressSpaceBytes && !kSanitized) {
      const rlimit r{limits_.addressSpaceBytes, limits_.addressSpaceBytes};
      ::setrlimit(RLIMIT_AS, &r);
    }
    if (limits_.fileSizeBytes) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit r{limits_.fileSizeBytes, limits_.fileSizeBytes};
      ::setrlimit(RLIMIT_FSIZE, &r);
    }
    std::FILE* o = std::freopen(outPath_.c_str(), "w", stdout);
    std::FILE* e = std::freopen(errPath_.c_str(), "w", stderr);
    (void)o, (void)e;
    const char* cli = std::getenv("VOLCAST_CLI") ? std::getenv("VOLCAST_CLI") : VOLCAST_CLI_PATH;
    execCli(cli, args);
  }
  void finish(int status, const struct rusage& ru) {
    done_ = true;
    run_.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run_.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    run_.maxRssKb = ru.ru_maxrss;
    run_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    run_.out = slurp(outPath_);
    run_.err = slurp(errPath_);
  }
  std::string outPath_, errPath_;
  RunLimits limits_;
  std::chrono::steady_clock::time_point start_;
  pid_t pid_ = -1;
  bool done_ = false;
  Run run_;
};

inline Run volcast(const std::vector<std::string>& args, const TempDir& dir,
                   const RunLimits& limits = {}) {
  return Child(args, dir, limits).wait();
}

inline std::string describe(const Run& r) {
  return "exit " + std::to_string(r.code) +
         (r.signal ? " signal " + std::to_string(r.signal) : "") +
         (r.timedOut ? " (timed out)" : "") + "\nstdout: " + r.out + "\nstderr: " + r.err;
}

// A random source seeded per test run; the seed is printed so a failure can be replayed with
// VOLCAST_TEST_SEED=N.
inline std::mt19937_64 seededRng() {
  const char* env = std::getenv("VOLCAST_TEST_SEED");
  const uint64_t seed = env ? std::strtoull(env, nullptr, 10) : std::random_device{}();
  std::printf("[ seed     ] VOLCAST_TEST_SEED=%llu\n", (unsigned long long)seed);
  std::fflush(stdout);
  ::testing::Test::RecordProperty("seed", std::to_string(seed));
  return std::mt19937_64(seed);
}

inline std::string randomBytes(std::mt19937_64& rng, std::size_t n) {
  std::string s(n, '\0');
  for (char& c : s)
    c = char(rng() & 0xff);
  return s;
}

// Files in dir whose name contains part (temporary outputs left behind).
inline std::vector<std::string> filesContaining(const TempDir& dir, const std::string& part) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    if (e.path().filename().string().find(part) != std::string::npos)
      out.push_back(e.path().filename().string());
  return out;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace volcast::harden

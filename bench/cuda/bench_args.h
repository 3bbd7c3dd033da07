// The CUDA benchmarks' command-line reader: the command as it was run (it goes into the JSON), and
// one flag at a time with its value; a flag missing its value ends the program with a message.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "volcast/error.h"

namespace volcast::bench {

class BenchArgs {
 public:
  BenchArgs(int argc, char** argv) : argc_(argc), argv_(argv) {}

  std::string commandLine() const {
    std::string s;
    for (int i = 0; i < argc_; ++i)
      s += std::string(i ? " " : "") + argv_[i];
    return s;
  }

  // Moves to the next flag; false when there is none.
  bool next() {
    if (++i_ >= argc_) return false;
    flag_ = argv_[i_];
    return true;
  }
  const std::string& flag() const { return flag_; }

  const char* value() {
    if (i_ + 1 >= argc_) {
      std::fprintf(stderr, "%s needs a value\n", flag_.c_str());
      std::exit(1);
    }
    return argv_[++i_];
  }

 private:
  int argc_;
  char** argv_;
  int i_ = 0;
  std::string flag_;
};

// One row of a benchmark's flag table: a flag with a value (set(args, value)) or a switch
// (set(args)).
template <class Args>
struct Flag {
  using WithValue = void (*)(Args&, const char* value);
  using Switch = void (*)(Args&);
  Flag(const char* n, WithValue f) : name(n), withValue(f) {}
  Flag(const char* n, Switch f) : name(n), toggle(f) {}
  const char* name;
  WithValue withValue = nullptr;
  Switch toggle = nullptr;
};

// Applies in.flag() from the table (reading its value when it takes one); false when the table
// has no such flag.
template <class Args>
bool applyFlag(const std::vector<Flag<Args>>& flags, Args& a, BenchArgs& in) {
  for (const Flag<Args>& f : flags) {
    if (in.flag() != f.name) continue;
    if (f.toggle) {
      f.toggle(a);
    } else {
      f.withValue(a, in.value());
    }
    return true;
  }
  return false;
}

// A benchmark's flags: setFlag(args, in) for each (in.flag(), in.value()) returns false for a
// flag it does not know, which prints `usage` and ends the program. The command line goes into
// args.command.
template <class Args, class SetFlag>
Args parseFlags(int argc, char** argv, const char* usage, SetFlag&& setFlag) {
  Args a;
  BenchArgs in(argc, argv);
  a.command = in.commandLine();
  while (in.next()) {
    if (!setFlag(a, in)) {
      std::fputs(usage, stderr);
      std::exit(1);
    }
  }
  return a;
}

// The same for a table of flags.
template <class Args>
Args parseFlags(int argc, char** argv, const char* usage, const std::vector<Flag<Args>>& flags) {
  return parseFlags<Args>(argc, argv, usage,
                          [&](Args& a, BenchArgs& in) { return applyFlag(flags, a, in); });
}

// A benchmark's main: run() with the CLI's exit codes (a volcast::Error's kind, 3 for anything
// else) and the message after the program's name.
template <class Run>
int benchMain(const char* name, Run&& run) {
  try {
    return run();
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return exitCodeFor(e.kind());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 3;
  }
}

}  // namespace volcast::bench

// The CUDA benchmarks' command-line reader: the command as it was run (it goes into the JSON), and
// one flag at a time with its value; a flag missing its value ends the program with a message.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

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

}  // namespace volcast::bench

// animate's timeline flags (--frames, --fps, --turntable, --orbit-key, --time, --time-range,
// --tf-key, --script) and the AnimationSpec they give, the script's fields overridden by flags.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "volcast/animation.h"

namespace volcast::cli {

struct AnimationFlags {
  int64_t frames = 0, time = 0;
  double fps = 24, turntable = 0;
  std::string timeRange, script;
  std::vector<std::string> orbitKeys, tfKeys;
  // Which were given (the rest take the script's values or the defaults).
  CLI::Option *framesOpt = nullptr, *fpsOpt = nullptr, *turntableOpt = nullptr, *timeOpt = nullptr;
};

void addAnimationFlags(CLI::App& cmd, AnimationFlags& flags);
// The script (when given) with the flags over it; Usage errors name the flag.
AnimationSpec animationSpecFrom(const AnimationFlags& flags);

}  // namespace volcast::cli

#include "animation_flags.h"

#include <cmath>

#include "arg_parsing.h"
#include "volcast/error.h"

namespace volcast::cli {

namespace {

// F=AZ,EL[,DIST]
OrbitKey parseOrbitKey(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    throw Error(ErrorKind::Usage, "--orbit-key: expected FRAME=AZ,EL[,DIST], found '" + text + "'");
  }
  const auto f = parseNumberList("--orbit-key", text.substr(0, eq), 1, 1);
  const auto v = parseNumberList("--orbit-key", text.substr(eq + 1), 2, 3);
  return {f[0], v[0], v[1], v.size() > 2 ? v[2] : 1.0};
}

// F=SPEC[@LO,HI]: a preset or TF file, with an optional window.
TfKey parseTfKey(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq + 1 >= text.size()) {
    throw Error(ErrorKind::Usage,
                "--tf-key: expected FRAME=PRESET|FILE.json[@LO,HI], found '" + text + "'");
  }
  TfKey key;
  key.frame = parseNumberList("--tf-key", text.substr(0, eq), 1, 1)[0];
  std::string spec = text.substr(eq + 1);
  const std::size_t at = spec.rfind('@');
  if (at != std::string::npos) {
    const auto w = parseNumberList("--tf-key", spec.substr(at + 1), 2, 2);
    if (!(w[1] > w[0]))
      throw Error(ErrorKind::Usage, "--tf-key: expected a window LO,HI with HI > LO");
    spec = spec.substr(0, at);
    key.tf = TransferFunction::fromSpec(spec);
    key.tf.window = std::pair<float, float>{float(w[0]), float(w[1])};
  } else {
    key.tf = TransferFunction::fromSpec(spec);
  }
  return key;
}

// A:B, first and last step (B < A plays backwards).
std::pair<int64_t, int64_t> parseTimeRange(const std::string& text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    throw Error(ErrorKind::Usage, "--time-range: expected FIRST:LAST, found '" + text + "'");
  }
  const auto a = parseIntegerList("--time-range", text.substr(0, colon), 1);
  const auto b = parseIntegerList("--time-range", text.substr(colon + 1), 1);
  checkStepIndex(double(a[0]), ErrorKind::Usage, "--time-range");
  checkStepIndex(double(b[0]), ErrorKind::Usage, "--time-range");
  return {a[0], b[0]};
}

}  // namespace

void addAnimationFlags(CLI::App& cmd, AnimationFlags& f) {
  f.framesOpt = cmd.add_option("--frames", f.frames,
                               "Frames (default: one per step of the time range, else 60)");
  f.fpsOpt = cmd.add_option("--fps", f.fps, "Frames per second (default 24)");
  f.turntableOpt = cmd.add_option(
      "--turntable", f.turntable,
      "Turn the camera by DEG of azimuth over the movie, from --camera (360: a loop)");
  cmd.add_option("--orbit-key", f.orbitKeys,
                 "A camera keyframe FRAME=AZ,EL[,DIST] (repeat; linear in between)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  f.timeOpt = cmd.add_option("--time", f.time, "A series: one step for every frame");
  cmd.add_option("--time-range", f.timeRange,
                 "A series: steps FIRST:LAST over the movie (default: all of them)");
  cmd.add_option("--tf-key", f.tfKeys,
                 "A TF keyframe FRAME=PRESET|FILE.json[@LO,HI] (repeat; blended in between)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd.add_option("--script", f.script,
                 "A JSON movie script (frames, fps, time, camera, tf keys); flags override it");
}

AnimationSpec animationSpecFrom(const AnimationFlags& f) {
  AnimationSpec flags;
  if (f.framesOpt->count()) {
    checkFrameCount(double(f.frames), ErrorKind::Usage, "--frames");
    flags.frames = f.frames;
  }
  if (f.fpsOpt->count()) {
    checkFps(f.fps, ErrorKind::Usage, "--fps");
    flags.fps = f.fps;
  }
  if (f.turntableOpt->count()) {
    if (!(std::abs(f.turntable) <= 1e6)) {
      throw Error(ErrorKind::Usage, "--turntable: expected degrees within 1e6");
    }
    flags.turntableDegrees = f.turntable;
  }
  for (const auto& k : f.orbitKeys)
    flags.orbit.push_back(parseOrbitKey(k));
  checkOrbitKeys(flags.orbit, ErrorKind::Usage, "--orbit-key");
  if (flags.turntableDegrees && !flags.orbit.empty()) {
    throw Error(ErrorKind::Usage, "--turntable and --orbit-key: one camera path, not both");
  }
  if (f.timeOpt->count()) {
    checkStepIndex(double(f.time), ErrorKind::Usage, "--time");
    flags.time = f.time;
  }
  if (!f.timeRange.empty()) flags.timeRange = parseTimeRange(f.timeRange);
  if (flags.time && flags.timeRange) {
    throw Error(ErrorKind::Usage, "--time and --time-range: one step or a range, not both");
  }
  for (const auto& k : f.tfKeys)
    flags.tfKeys.push_back(parseTfKey(k));
  checkTfKeys(flags.tfKeys, ErrorKind::Usage, "--tf-key");
  if (f.script.empty()) return flags;
  return mergeAnimationSpecs(loadAnimationScript(f.script), flags);
}

}  // namespace volcast::cli

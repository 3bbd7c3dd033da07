// The value checks of a movie's timeline, shared by the flags and the JSON script.
#include <cmath>
#include <cstdio>
#include <string>

#include "volcast/animation.h"

namespace volcast {

namespace {

[[noreturn]] void refuse(ErrorKind kind, const std::string& where, const std::string& expected,
                         double found) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", found);
  throw Error(kind, where + ": expected " + expected + ", found " + buf);
}

}  // namespace

void checkFinite(double v, ErrorKind kind, const std::string& where) {
  if (!std::isfinite(v)) refuse(kind, where, "a finite number", v);
}

void checkFrameCount(double n, ErrorKind kind, const std::string& where) {
  if (!(n >= 1 && n <= double(AnimationSpec::kMaxFrames)) || n != std::floor(n)) {
    refuse(kind, where, "a whole number of frames, 1 to 1000000", n);
  }
}

void checkFps(double fps, ErrorKind kind, const std::string& where) {
  if (!(fps >= 1e-3 && fps <= AnimationSpec::kMaxFps)) {
    refuse(kind, where, "frames per second, 0.001 to 1000", fps);
  }
}

void checkStepIndex(double step, ErrorKind kind, const std::string& where) {
  if (!(step >= 0 && step < 1e9) || step != std::floor(step)) {
    refuse(kind, where, "a time step, a whole number >= 0", step);
  }
}

void checkOrbitKeys(const std::vector<OrbitKey>& keys, ErrorKind kind, const std::string& where) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const OrbitKey& k = keys[i];
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!(k.frame >= 0 && k.frame <= double(AnimationSpec::kMaxFrames))) {
      refuse(kind, at + ".frame", "0 to 1000000", k.frame);
    }
    if (i > 0 && !(k.frame > keys[i - 1].frame)) {
      refuse(kind, at + ".frame", "frames strictly increasing (sorted, no duplicates)", k.frame);
    }
    // Angles beyond a million degrees are a mistake, and lose float precision.
    if (!(std::fabs(k.azimuth) <= 1e6))
      refuse(kind, at + ".azimuth", "degrees within 1e6", k.azimuth);
    if (!(std::fabs(k.elevation) <= 1e6)) {
      refuse(kind, at + ".elevation", "degrees within 1e6", k.elevation);
    }
    if (!(k.distance > 0 && k.distance <= 1e6)) {
      refuse(kind, at + ".distance", "a positive distance (1 frames the volume)", k.distance);
    }
  }
}

void checkTfKeys(const std::vector<TfKey>& keys, ErrorKind kind, const std::string& where) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    const double f = keys[i].frame;
    if (!(f >= 0 && f <= double(AnimationSpec::kMaxFrames)))
      refuse(kind, at + ".frame", "0 to 1000000", f);
    if (i > 0 && !(f > keys[i - 1].frame)) {
      refuse(kind, at + ".frame", "frames strictly increasing (sorted, no duplicates)", f);
    }
  }
}

AnimationSpec mergeAnimationSpecs(const AnimationSpec& base, const AnimationSpec& over) {
  AnimationSpec m = base;
  if (over.frames) m.frames = over.frames;
  if (over.fps) m.fps = over.fps;
  if (over.time || over.timeRange) {
    m.time = over.time;
    m.timeRange = over.timeRange;
  }
  if (over.turntableDegrees || !over.orbit.empty()) {
    m.turntableDegrees = over.turntableDegrees;
    m.orbit = over.orbit;
  }
  if (!over.tfKeys.empty()) m.tfKeys = over.tfKeys;
  return m;
}

}  // namespace volcast

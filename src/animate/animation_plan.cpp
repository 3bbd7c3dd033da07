// Evaluating a movie's timeline frame by frame (volcast/animation.h).
#include <algorithm>
#include <cmath>

#include "volcast/animation.h"

namespace volcast {

namespace {

// The keys around frame f and the position between them (0 at the first, 1 at the second).
template <class Key>
std::pair<std::size_t, double> bracket(const std::vector<Key>& keys, double f) {
  if (f <= keys.front().frame) return {0, 0.0};
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (f < keys[i].frame) {
      return {i - 1, (f - keys[i - 1].frame) / (keys[i].frame - keys[i - 1].frame)};
    }
  }
  return {keys.size() - 1, 0.0};
}

void checkStep(int64_t step, int64_t steps, const std::string& what) {
  if (step < 0 || step >= steps) {
    throw Error(ErrorKind::Usage, what + ": expected time steps 0 to " + std::to_string(steps - 1) +
                                      ", found " + std::to_string(step));
  }
}

}  // namespace

AnimationPlan::AnimationPlan(const AnimationSpec& spec, int64_t steps, const OrbitKey& camera,
                             TransferFunction tf)
    : spec_(spec), base_(camera), tf_(std::move(tf)) {
  if (spec.turntableDegrees && !spec.orbit.empty()) {
    throw Error(ErrorKind::Usage, "camera: a turntable or orbit keys, not both");
  }
  if (spec.time && spec.timeRange) {
    throw Error(ErrorKind::Usage, "time: one step or a range, not both");
  }
  if (steps < 1) throw Error(ErrorKind::Usage, "animation: a series of at least one step");
  if (spec.time) {
    checkStep(*spec.time, steps, "time");
    first_ = last_ = *spec.time;
  } else if (spec.timeRange) {
    checkStep(spec.timeRange->first, steps, "time range");
    checkStep(spec.timeRange->second, steps, "time range");
    first_ = spec.timeRange->first;
    last_ = spec.timeRange->second;
  } else {
    first_ = 0;
    last_ = steps - 1;  // a series plays through; one volume stays
  }
  const int64_t span = std::abs(last_ - first_) + 1;
  frames_ = spec.frames.value_or(span > 1 ? span : 60);
  fps_ = spec.fps.value_or(24.0);
  // The flags and the script check these as they read them; library callers get the same.
  checkFrameCount(double(frames_), ErrorKind::Usage, "frames");
  checkFps(fps_, ErrorKind::Usage, "fps");
  if (spec.turntableDegrees) checkFinite(*spec.turntableDegrees, ErrorKind::Usage, "turntable");
  checkOrbitKeys(spec.orbit, ErrorKind::Usage, "orbit keys");
  checkTfKeys(spec.tfKeys, ErrorKind::Usage, "tf keys");
  if (!tf_.window) throw Error(ErrorKind::Usage, "animation: the base TF needs its window");
}

int64_t AnimationPlan::step(int64_t frame) const noexcept {
  const int64_t span = std::abs(last_ - first_) + 1;
  // Each step gets an equal share of the frames (one frame per step when they are equal).
  const int64_t k = std::min(span - 1, frame * span / frames_);
  return last_ >= first_ ? first_ + k : first_ - k;
}

OrbitKey AnimationPlan::camera(int64_t frame) const noexcept {
  OrbitKey c = base_;
  c.frame = double(frame);
  if (spec_.turntableDegrees) {
    c.azimuth = base_.azimuth + *spec_.turntableDegrees * double(frame) / double(frames_);
  } else if (!spec_.orbit.empty()) {
    const auto [i, u] = bracket(spec_.orbit, double(frame));
    const OrbitKey& a = spec_.orbit[i];
    const OrbitKey& b = spec_.orbit[std::min(i + 1, spec_.orbit.size() - 1)];
    c.azimuth = a.azimuth + (b.azimuth - a.azimuth) * u;
    c.elevation = a.elevation + (b.elevation - a.elevation) * u;
    c.distance = a.distance + (b.distance - a.distance) * u;
  }
  return c;
}

TransferFunction AnimationPlan::tf(int64_t frame) const {
  if (spec_.tfKeys.empty()) return tf_;
  const auto [i, u] = bracket(spec_.tfKeys, double(frame));
  const TfKey& a = spec_.tfKeys[i];
  const TfKey& b = spec_.tfKeys[std::min(i + 1, spec_.tfKeys.size() - 1)];
  return blendTransferFunctions(a.tf, b.tf, u, *tf_.window);
}

}  // namespace volcast

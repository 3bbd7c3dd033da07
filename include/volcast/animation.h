// A movie's timeline: for every frame the camera's orbit, the series step and the transfer
// function — a turntable or keyframed orbit, a time range, TF keyframes — from flags or a small
// JSON script, evaluated frame by frame (volcast animate).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "volcast/error.h"
#include "volcast/transfer_function.h"

namespace volcast {

// The orbit camera at a keyframe (Camera::orbit's arguments); linear in between.
struct OrbitKey {
  double frame = 0;
  double azimuth = 30, elevation = 20, distance = 1;
};

// A TF at a keyframe; without a window it takes the movie's (the base TF's). Between two keys
// the TFs are blended linearly (colour, opacity and window).
struct TfKey {
  double frame = 0;
  TransferFunction tf;
};

// What a movie asks for; unset fields take the defaults AnimationPlan documents.
struct AnimationSpec {
  std::optional<int64_t> frames;
  std::optional<double> fps;
  std::optional<int64_t> time;                           // one step for every frame
  std::optional<std::pair<int64_t, int64_t>> timeRange;  // first, last step (inclusive)
  std::optional<double> turntableDegrees;                // azimuth swept over the movie
  std::vector<OrbitKey> orbit;                           // keyframed orbit
  std::vector<TfKey> tfKeys;

  static constexpr int64_t kMaxFrames = 1000000;
  static constexpr double kMaxFps = 1000;
};

// Checks of the values either source gives, throwing Error(kind) "where: expected ..., found
// ..." (flags: Usage naming the flag; a script: BadInput naming its file and field).
void checkFrameCount(double frames, ErrorKind kind, const std::string& where);
void checkFps(double fps, ErrorKind kind, const std::string& where);
void checkStepIndex(double step, ErrorKind kind, const std::string& where);
void checkFinite(double value, ErrorKind kind, const std::string& where);
// Orbit keys: finite angles, a positive distance, frames >= 0 and strictly increasing.
void checkOrbitKeys(const std::vector<OrbitKey>& keys, ErrorKind kind, const std::string& where);
void checkTfKeys(const std::vector<TfKey>& keys, ErrorKind kind, const std::string& where);

// Fields set in `over` (flags) replace those of `base` (a script); choosing a camera path or a
// time replaces the other kind of the same choice.
AnimationSpec mergeAnimationSpecs(const AnimationSpec& base, const AnimationSpec& over);

// The JSON script (at most 1 MiB, nesting bounded like every JSON input, unknown keys refused):
//   {"frames": 120, "fps": 30,
//    "time": 3  |  "time": [0, 99],
//    "camera": {"turntable": 360}  |  {"keys": [[0, 30, 20], [119, 120, 40, 1.2]]},
//    "tf": [{"frame": 0, "tf": "cool-warm", "window": [0, 200]},
//           {"frame": 119, "tf": {"points": [[0, 0, 0, 0, 0], [1, 1, 1, 1, 0.5]]}}]}
// Camera keys are [frame, azimuth, elevation, distance = 1]; "tf" is a preset, a TF file or an
// inline TF. Errors are BadInput "source: field: expected ..., found ...".
AnimationSpec parseAnimationScript(const std::string& text, const std::string& source);
AnimationSpec loadAnimationScript(const std::string& path);

// Linear blend of two TFs at t in [0, 1]: both evaluated at the union of their control points
// (exact for piecewise-linear functions), windows blended; a TF without a window uses fallback.
TransferFunction blendTransferFunctions(const TransferFunction& a, const TransferFunction& b,
                                        double t, std::pair<float, float> fallbackWindow);

// One frame of the movie.
struct FrameView {
  int64_t step = 0;
  OrbitKey camera;  // frame is the frame's index
  TransferFunction tf;
};

// The spec over a series of `steps` steps, from the base camera (--camera) and TF (its window
// resolved for the series). Defaults: every step in order when the series has more than one
// and neither time nor a range is given; frames = the steps of the time range, else 60; 24 fps.
// A turntable puts frame i at azimuth + degrees * i / frames (a 360 degree turn loops without a
// repeated frame); a range of n steps over N frames gives frame i the step first + i * n / N.
class AnimationPlan {
 public:
  AnimationPlan(const AnimationSpec& spec, int64_t steps, const OrbitKey& camera,
                TransferFunction tf);
  int64_t frames() const noexcept { return frames_; }
  double fps() const noexcept { return fps_; }
  int64_t step(int64_t frame) const noexcept;
  OrbitKey camera(int64_t frame) const noexcept;
  TransferFunction tf(int64_t frame) const;
  FrameView frame(int64_t i) const { return {step(i), camera(i), tf(i)}; }

 private:
  AnimationSpec spec_;
  int64_t frames_ = 1, first_ = 0, last_ = 0;
  double fps_ = 24;
  OrbitKey base_;
  TransferFunction tf_;
};

}  // namespace volcast

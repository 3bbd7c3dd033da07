// Built-in transfer functions. Positions are relative to the window, which defaults to the
// volume's value range, so each preset works on 8-bit, 16-bit and float data alike.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "model/tf_presets.h"

#include "volcast/error.h"
#include "volcast/transfer_function.h"

namespace volcast {

namespace {
// Moreland's cool-warm diverging map, sampled at 9 points, with an opacity ramp.
std::vector<ControlPoint> coolWarm() {
  const float rgb[9][3] = {
      {0.230f, 0.299f, 0.754f}, {0.353f, 0.472f, 0.893f}, {0.486f, 0.631f, 0.976f},
      {0.619f, 0.744f, 0.999f}, {0.865f, 0.865f, 0.865f}, {0.958f, 0.738f, 0.627f},
      {0.968f, 0.557f, 0.444f}, {0.902f, 0.339f, 0.267f}, {0.706f, 0.016f, 0.150f}};
  std::vector<ControlPoint> pts;
  for (int i = 0; i < 9; ++i) {
    const float x = float(i) / 8.0f;
    pts.push_back({x, rgb[i][0], rgb[i][1], rgb[i][2], i == 0 ? 0.0f : 0.02f + 0.25f * x * x});
  }
  return pts;
}

// Points per preset, in the order presetNames lists them.
const std::vector<std::pair<std::string, std::vector<ControlPoint>>>& presets() {
  static const std::vector<std::pair<std::string, std::vector<ControlPoint>>> kPresets = {
      {"grayscale", {{0.0f, 0, 0, 0, 0}, {0.1f, 0.1f, 0.1f, 0.1f, 0.0f}, {1.0f, 1, 1, 1, 0.35f}}},
      {"ct-bone",
       {{0.0f, 0, 0, 0, 0},
        {0.40f, 0.85f, 0.75f, 0.60f, 0.0f},
        {0.55f, 0.95f, 0.90f, 0.80f, 0.45f},
        {1.0f, 1.0f, 1.0f, 0.95f, 0.9f}}},
      {"ct-soft-bone",
       {{0.0f, 0, 0, 0, 0},
        {0.12f, 0.75f, 0.35f, 0.25f, 0.0f},
        {0.22f, 0.85f, 0.45f, 0.35f, 0.04f},
        {0.32f, 0.90f, 0.60f, 0.50f, 0.02f},
        {0.50f, 0.95f, 0.90f, 0.80f, 0.5f},
        {1.0f, 1.0f, 1.0f, 0.95f, 0.9f}}},
      {"mri",
       {{0.0f, 0, 0, 0, 0},
        {0.12f, 0.30f, 0.20f, 0.20f, 0.0f},
        {0.35f, 0.80f, 0.60f, 0.50f, 0.06f},
        {0.70f, 0.95f, 0.90f, 0.80f, 0.25f},
        {1.0f, 1.0f, 1.0f, 1.0f, 0.5f}}},
      {"cool-warm", coolWarm()},
      // For the built-in Shepp-Logan demo (window positions: skull 1.0, brain 0.2, inner
      // ellipsoids 0.3 and 0.4, ventricles 0): a see-through skull, a faint blue brain with dark
      // ventricles, and opaque orange inner ellipsoids, so the inside shows.
      {"phantom",
       {{0.0f, 0, 0, 0, 0},
        {0.14f, 0.25f, 0.40f, 0.90f, 0.0f},
        {0.20f, 0.25f, 0.40f, 0.90f, 0.0025f},
        {0.26f, 0.25f, 0.40f, 0.90f, 0.0f},
        {0.285f, 1.00f, 0.50f, 0.15f, 0.0f},
        {0.30f, 1.00f, 0.50f, 0.15f, 0.3f},
        {0.40f, 1.00f, 0.85f, 0.30f, 0.3f},
        {0.415f, 1.00f, 0.85f, 0.30f, 0.0f},
        {0.85f, 0.95f, 0.95f, 0.90f, 0.0f},
        {1.0f, 0.95f, 0.95f, 0.90f, 0.02f}}},
  };
  return kPresets;
}
}  // namespace

std::string presetNameList() {
  std::string names;
  for (const std::string& n : TransferFunction::presetNames())
    names += (names.empty() ? "" : ", ") + n;
  return names;
}

std::vector<std::string> TransferFunction::presetNames() {
  std::vector<std::string> names;
  for (const auto& p : presets())
    names.push_back(p.first);
  return names;
}

TransferFunction TransferFunction::preset(const std::string& name) {
  for (const auto& [presetName, points] : presets()) {
    if (presetName == name) return TransferFunction(points, std::nullopt, name);
  }
  throw Error(ErrorKind::Usage, "transfer-function preset: expected one of " + presetNameList() +
                                    ", found '" + name + "'");
}

}  // namespace volcast

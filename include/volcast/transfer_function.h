// Piecewise-linear RGBA transfer function over a value window, with JSON load/save and presets.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "volcast/volume.h"

namespace volcast {

struct ControlPoint {
  float x = 0;  // position in the value window, 0 = window low, 1 = window high
  float r = 0, g = 0, b = 0;
  float a = 0;  // opacity per one-voxel step (corrected for the actual step when rendering)
};

class TransferFunction {
 public:
  TransferFunction() = default;
  // Validates: at least one point, x strictly increasing within [0,1], rgba within [0,1], finite.
  TransferFunction(std::vector<ControlPoint> points,
                   std::optional<std::pair<float, float>> window = std::nullopt,
                   std::string name = "custom");

  const std::vector<ControlPoint>& points() const noexcept { return points_; }
  const std::string& name() const noexcept { return name_; }

  // The window in stored-value units; without one, the volume's value range is used.
  std::optional<std::pair<float, float>> window;
  std::pair<float, float> resolveWindow(const Volume& v) const;

  // RGBA (not premultiplied, uncorrected) at window position x in [0,1].
  ControlPoint evaluate(float x) const;

  // JSON: {"name": ..., "window": [lo, hi] (optional), "points": [[x, r, g, b, a], ...]}
  static TransferFunction fromJson(const std::string& text, const std::string& source = "<json>");
  static TransferFunction load(const std::string& path);
  std::string toJson() const;
  void save(const std::string& path) const;

  static std::vector<std::string> presetNames();
  static TransferFunction preset(const std::string& name);  // throws Usage on an unknown name
  // A preset name or a path to a JSON file.
  static TransferFunction fromSpec(const std::string& presetOrPath);

 private:
  std::vector<ControlPoint> points_;
  std::string name_ = "custom";
};

}  // namespace volcast

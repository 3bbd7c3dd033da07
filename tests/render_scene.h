// A scene to render: a named volume with its camera, TF and options (the GPU tests' and the
// bricked CPU renderer's tests).
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "volcast/camera.h"
#include "volcast/render_options.h"
#include "volcast/transfer_function.h"
#include "volcast/volume.h"

namespace volcast::testing {

struct RenderScene {
  std::string name;
  std::shared_ptr<Volume> volume;
  Camera camera;
  TransferFunction tf;
  RenderOptions options;
};

inline RenderScene makeScene(std::string name, std::shared_ptr<Volume> volume, const Camera& camera,
                             const TransferFunction& tf, int width, int height) {
  RenderScene s{std::move(name), std::move(volume), camera, tf, {}};
  s.options.width = width;
  s.options.height = height;
  return s;
}

// 13 views from the centre of a phantom of side n (v), turning 30 degrees a frame through a full
// circle and looking up by rise: each sees a wedge, so a brick cache must evict and reload.
inline std::vector<RenderScene> lookAroundFromCentre(const std::shared_ptr<Volume>& v,
                                                     const TransferFunction& tf,
                                                     const std::string& name, int width, int height,
                                                     float rise) {
  const float c = float(v->dims().x - 1) * 0.5f;
  std::vector<RenderScene> frames;
  for (int i = 0; i <= 12; ++i) {
    const float a = float(i) * 30.0f * 3.14159265f / 180.0f;
    const Camera look = Camera::lookAt(
        {c, c, c}, {c + 10 * std::cos(a), c + 10 * std::sin(a), c + rise}, {0, 0, 1}, 35.0f);
    frames.push_back(makeScene(name + std::to_string(i), v, look, tf, width, height));
  }
  return frames;
}

}  // namespace volcast::testing

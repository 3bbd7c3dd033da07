// A scene to render: a named volume with its camera, TF and options (the GPU tests' and the
// bricked CPU renderer's tests).
#pragma once

#include <memory>
#include <string>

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

}  // namespace volcast::testing

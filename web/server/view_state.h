// What one client is looking at (camera, image size, render settings, clip box, TF) and the
// partial updates its messages carry.
#pragma once

#include <array>
#include <memory>
#include <optional>

#include "volcast/camera.h"
#include "volcast/render_options.h"
#include "volcast/transfer_function.h"
#include "volcast/volume.h"

namespace volcast::web {

struct ViewState {
  // Orbit camera (as Camera::orbit) plus a pan of the target in the view plane, in units of the
  // volume's bounding radius.
  float azimuth = 30, elevation = 20, distance = 1;
  std::array<float, 2> pan{0, 0};
  Projection projection = Projection::Perspective;
  float fov = 30;
  int width = 512, height = 512;
  RenderMode mode = RenderMode::Dvr;
  float step = 0.5f;         // voxels
  std::optional<float> iso;  // stored units; none = the middle of the TF window
  bool shading = true;
  std::array<float, 3> clipMin{0, 0, 0}, clipMax{1, 1, 1};
  std::shared_ptr<const TransferFunction> tf;
  int64_t time = 0;  // the step of a served series
};

// Each field present in a client message; absent ones keep their value.
struct StateUpdate {
  std::optional<float> azimuth, elevation, distance;
  std::optional<std::array<float, 2>> pan;
  std::optional<Projection> projection;
  std::optional<float> fov;
  std::optional<std::array<int, 2>> size;
  std::optional<RenderMode> mode;
  std::optional<float> step;
  std::optional<float> iso;
  std::optional<bool> shading;
  std::optional<std::array<float, 3>> clipMin, clipMax;
  std::shared_ptr<const TransferFunction> tf;
  std::optional<int64_t> time;
};

// Applies an update; the result is checked as a whole (a clip min above the max that an earlier
// message set is refused too). Throws Error(Usage) and leaves the state unchanged on refusal.
void applyUpdate(ViewState& state, const StateUpdate& update);

// The camera and options this state renders with. A coarse frame (while the view moves) divides
// the image size by scale and multiplies the step by stepFactor.
Camera makeCamera(const Volume& volume, const ViewState& state);
RenderOptions makeOptions(const Volume& volume, const ViewState& state, int scale = 1,
                          float stepFactor = 1.0f);

}  // namespace volcast::web

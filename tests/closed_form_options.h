// How the constant-density box's closed form (1 - exp(-sigma L)) is rendered by the CPU and the
// GPU tests: 9 x 9 pixels, unshaded, no early termination, over a transparent background.
#pragma once

#include "volcast/render_options.h"

namespace volcast::testing {

inline RenderOptions closedFormOptions(float stepVoxels) {
  RenderOptions o;
  o.width = o.height = 9;
  o.shading = false;
  o.stepVoxels = stepVoxels;
  o.terminationAlpha = 1.0f;
  o.background = {0, 0, 0, 0};
  return o;
}

}  // namespace volcast::testing

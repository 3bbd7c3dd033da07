// The render modes the tests sweep, one table for the CPU, bricked, distributed and GPU tests.
#pragma once

#include <span>

#include "volcast/render_options.h"

namespace volcast::testing {

struct ModeCase {
  const char* name;  // for scene names and traces
  RenderMode mode;
  bool shading;
};

inline constexpr ModeCase kModes[] = {{"dvr-shaded", RenderMode::Dvr, true},
                                      {"dvr-unshaded", RenderMode::Dvr, false},
                                      {"mip", RenderMode::Mip, false},
                                      {"iso-shaded", RenderMode::Iso, true},
                                      {"iso-unshaded", RenderMode::Iso, false}};

// Every mode once, DVR both ways: the first four (the CPU tests leave out unshaded iso).
inline constexpr std::span<const ModeCase> kFourModes{kModes, 4};

}  // namespace volcast::testing

// The internal side of volcast/gpu_memory.h: renderers that report their residency implement
// this, so that residencyOf() and lastBrickedFrame() need no CUDA headers.
#pragma once

#include "volcast/gpu_memory.h"

namespace volcast {

class ResidencyAware {
 public:
  virtual ~ResidencyAware() = default;
  virtual const ResidencyReport* residency() const noexcept = 0;
  virtual const BrickedFrameReport* lastBrickedFrame() const noexcept = 0;
};

}  // namespace volcast

// The pixels whose rays can meet the volume's box: a rectangle around the box's eight corners
// as the camera projects them (model/screen_projection.h), widened by a pixel. Every pixel outside
// it misses the box (its ray gets the empty interval of core::intersect), so the fast path writes
// the background there without setting up or marching its rays. Conservative: where the projection
// is not safe (a corner behind the projection's near plane, a non-finite value) it is the whole
// image.
#pragma once

#include "core/frame.h"
#include "core/worklist.h"

namespace volcast::cpu {

core::PixelRect boxFootprint(const core::FrameParams& f);

// Whether the rectangles share a pixel.
inline bool overlaps(const core::PixelRect& a, const core::PixelRect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

}  // namespace volcast::cpu

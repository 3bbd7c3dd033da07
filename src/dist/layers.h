// What each rank renders for a frame (its "layer": premultiplied RGBA over a transparent
// background), how layers combine front to back, and the finished image (docs/distributed.md).
// The compositing here is the serial reference of what IceT does across ranks. MPI-free.
#pragma once

#include <utility>
#include <vector>

#include "volcast/image.h"
#include "volcast/render_options.h"
#include "volcast/transfer_function.h"

namespace volcast::dist {

struct LayerFrame {
  TransferFunction tf;
  RenderOptions options;
};

// The frame of one part: the part set, a transparent background, the TF with the whole
// volume's window. MIP renders its maximum through an identity ramp instead: red is the
// maximum's window position, alpha 1 where the ray took a sample (layers combine by maximum).
LayerFrame layerFrame(const TransferFunction& tf, const RenderOptions& options,
                      const VolumePart& part, std::pair<float, float> window);

// DVR and isosurfaces: front = front over back (premultiplied). MIP: the larger maximum.
void compositeBehind(Image& front, const Image& back, RenderMode mode);

// The layers combined in `order` (front first): the serial reference of the IceT composite.
Image compositeInOrder(const std::vector<Image>& layers, const std::vector<int>& order,
                       RenderMode mode);

// The image a single process renders, from the combined layers: MIP's maximum classified
// through the frame's TF, then everything over the background (as core::finishRay does).
Image finishComposite(const Image& combined, const TransferFunction& tf,
                      const RenderOptions& options);

}  // namespace volcast::dist

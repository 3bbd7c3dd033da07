// Turns the public types into the plain-data frame description both backends render from.
#pragma once

#include <vector>

#include "core/frame.h"
#include "volcast/camera.h"
#include "volcast/render_options.h"
#include "volcast/transfer_function.h"
#include "volcast/volume.h"

namespace volcast {

core::FrameParams makeFrameParams(const Volume& volume, const Camera& camera,
                                  const TransferFunction& tf, const RenderOptions& options);

// The TF baked for this frame's mode: premultiplied, opacity corrected for the step (DVR),
// uncorrected (MIP), opaque surface colour (iso). Entry i sits at window position i / (n - 1).
std::vector<core::Vec4> bakeTransferTable(const TransferFunction& tf, const RenderOptions& options);

core::CameraFrame makeCameraFrame(const Camera& camera, int width, int height);

// The image's tiles and regions as the frame parameters will have them (before making them).
core::TileGeometry makeTileGeometry(const RenderOptions& options);
// Data-parallel rendering (RenderOptions::part, src/model/volume_part.cpp): the ghost layers a
// part needs on each split face for this frame's reads, and the frame's share of the whole
// volume's lattice. Throws Usage naming the field when the part does not fit the volume, lacks
// ghost layers, or the TF has no explicit window.
int partGhostLayers(const RenderOptions& options);
core::LatticePart makeLatticePart(const Volume& volume, const TransferFunction& tf,
                                  const RenderOptions& options);

}  // namespace volcast

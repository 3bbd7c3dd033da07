// The peers' workload (issue 11: cuda-samples volumeRender; issue 12: VTK's fixed-point ray
// caster): the TF and the camera both comparisons use, next to gaussianField() (procedural.h).
#pragma once

#include "volcast/camera.h"
#include "volcast/transfer_function.h"
#include "volcast/volume.h"

namespace volcast::testing {

// cuda-samples volumeRender's transfer function: 9 RGBA entries, entry i at (i + 0.5) / 9 of the
// value range 0..255, linear between them, alpha x 0.05 per (one-voxel) sample.
TransferFunction peerTransferFunction();

// The peer's view: eye on the -z axis at twice the box width from the box centre, looking at it
// with +y up, 53.13 degrees of vertical field of view.
Camera peerCamera(const Volume& volume);

}  // namespace volcast::testing

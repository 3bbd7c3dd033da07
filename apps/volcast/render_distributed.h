// `mpirun -np N volcast render ...`: the render command on every rank of an MPI job, each
// rank rendering its part of the volume, IceT compositing, rank 0 writing the image
// (docs/distributed.md).
#pragma once

#include <string>
#include <vector>

#include "volcast/render_options.h"
#include "volcast/renderer.h"
#include "volcast/transfer_function.h"
#include "volume_source.h"

namespace volcast::cli {

struct DistributedJob {
  VolumeSourceArgs source;
  std::string output;
  int bits = 8;
  bool stats = false;
  TransferFunction tf;
  RenderOptions options;
  double iso = 0;              // NaN: the middle of the TF window
  std::vector<double> camera;  // AZ, EL[, DIST]
  bool ortho = false;
  float fov = 30;
  Backend backend = Backend::Auto;
};

// Collective. Errors reach the caller on rank 0 only (every rank has the same one); the other
// ranks return its exit code quietly, so the job prints one message.
int renderDistributed(const DistributedJob& job);

}  // namespace volcast::cli

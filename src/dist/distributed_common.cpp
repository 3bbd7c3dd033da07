// The parts of distributed.h that need no MPI: built with or without it.
#include <cstdlib>

#include "model/frame_setup.h"
#include "volcast/distributed.h"

namespace volcast {

bool launchedUnderMpi() noexcept {
  // Open MPI's mpirun, PMIx launchers (Open MPI 5, Slurm), MPICH's Hydra and PMI-1 (srun).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

int ghostLayersFor(const RenderOptions& options) {
  return partGhostLayers(options);
}

Volume DistributedVolume::wholeGeometry() const {
  Volume v = Volume::wrap(whole, type, nullptr, nullptr);
  v.spacing = spacing;
  v.origin = origin;
  v.direction = direction;
  v.source = source;
  return v;
}

std::pair<float, float> DistributedVolume::defaultWindow() const {
  float lo = float(range.min), hi = float(range.max);
  if (!(hi > lo)) hi = lo + 1.0f;  // as TransferFunction::resolveWindow does
  return {lo, hi};
}

}  // namespace volcast

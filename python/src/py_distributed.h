// The Python side of data-parallel rendering (volcast/distributed.h): the process's one MPI
// session and a rank's share of a volume.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>

#include "volcast/distributed.h"
#include "volcast/volume.h"

namespace volcast::python {

namespace py = pybind11;

struct PyDistributedVolume {
  std::shared_ptr<MpiSession> session;  // the parts' ranks
  std::shared_ptr<const DistributedVolume> volume;
  Volume geometry;  // the whole volume's dims and placement, no voxels (cameras, defaults)
};

// The volume a camera frames: a Volume's, or a DistributedVolume's whole geometry. TypeError
// for anything else.
const Volume& framedVolume(const py::object& volume);

}  // namespace volcast::python

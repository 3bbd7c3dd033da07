// The MPI side of volcast::MpiSession, for the files of src/dist that talk MPI.
#pragma once

#include <mpi.h>

#include "volcast/distributed.h"

namespace volcast {

struct MpiSession::Impl {
  MPI_Comm comm = MPI_COMM_NULL;  // a duplicate of MPI_COMM_WORLD: volcast's messages apart
  bool initialisedHere = false;
  int rank = 0, size = 1, localRank = 0, localSize = 1;
};

namespace dist {
inline MPI_Comm commOf(const MpiSession& s) {
  return s.impl().comm;
}
}  // namespace dist

}  // namespace volcast

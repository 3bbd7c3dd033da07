// volcast::MpiCommunicator from an MPI_Comm, for C++ code that talks MPI itself: a session on a
// group of the ranks, e.g. MpiSession session(volcast::communicatorOf(halves)). Needs <mpi.h>,
// which volcast/distributed.h does not.
#pragma once

#include <mpi.h>

#include "volcast/distributed.h"

namespace volcast {

inline MpiCommunicator communicatorOf(MPI_Comm comm) {
  return MpiCommunicator{int(MPI_Comm_c2f(comm))};
}

}  // namespace volcast

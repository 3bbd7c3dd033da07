// MPI_Init / MPI_Finalize around a session, and which launcher started the process.
#include "dist/mpi_session_impl.h"
#include "volcast/error.h"

namespace volcast {

bool distributedBuilt() noexcept {
  return true;
}

MpiSession::MpiSession() : impl_(std::make_unique<Impl>()) {
  int ready = 0;
  MPI_Initialized(&ready);
  if (!ready) {
    int provided = 0;
    // Threads render (OpenMP, TBB); only the thread that made the session calls MPI.
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
      throw Error(ErrorKind::Runtime, "MPI: MPI_Init_thread failed");
    }
    impl_->initialisedHere = true;
  }
  MPI_Comm_dup(MPI_COMM_WORLD, &impl_->comm);
  // Errors come back as codes (and become volcast::Error), rather than aborting the job.
  MPI_Comm_set_errhandler(impl_->comm, MPI_ERRORS_RETURN);
  MPI_Comm_rank(impl_->comm, &impl_->rank);
  MPI_Comm_size(impl_->comm, &impl_->size);
  MPI_Comm local;
  MPI_Comm_split_type(impl_->comm, MPI_COMM_TYPE_SHARED, impl_->rank, MPI_INFO_NULL, &local);
  MPI_Comm_rank(local, &impl_->localRank);
  MPI_Comm_size(local, &impl_->localSize);
  MPI_Comm_free(&local);
}

MpiSession::~MpiSession() {
  // Whoever initialised MPI may have finalised it already (mpi4py does at interpreter exit):
  // then no MPI call is allowed, not even freeing the communicator.
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  if (impl_->comm != MPI_COMM_NULL) MPI_Comm_free(&impl_->comm);
  if (impl_->initialisedHere) MPI_Finalize();
}

int MpiSession::rank() const noexcept {
  return impl_->rank;
}
int MpiSession::size() const noexcept {
  return impl_->size;
}
int MpiSession::localRank() const noexcept {
  return impl_->localRank;
}
int MpiSession::localSize() const noexcept {
  return impl_->localSize;
}

}  // namespace volcast

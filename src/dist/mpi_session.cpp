// MPI_Init / MPI_Finalize around a session, and which launcher started the process.
#include "dist/mpi_session_impl.h"
#include "volcast/distributed_mpi.h"
#include "volcast/error.h"

namespace volcast {

bool distributedBuilt() noexcept {
  return true;
}

namespace {

// The session's own duplicate of `from`, and where this rank sits in it and on its host.
void join(MpiSession::Impl& s, MPI_Comm from) {
  if (MPI_Comm_dup(from, &s.comm) != MPI_SUCCESS) {
    throw Error(ErrorKind::Runtime, "MPI: MPI_Comm_dup of the session's communicator failed");
  }
  // Errors come back as codes (and become volcast::Error), rather than aborting the job.
  MPI_Comm_set_errhandler(s.comm, MPI_ERRORS_RETURN);
  MPI_Comm_rank(s.comm, &s.rank);
  MPI_Comm_size(s.comm, &s.size);
  MPI_Comm local;
  MPI_Comm_split_type(s.comm, MPI_COMM_TYPE_SHARED, s.rank, MPI_INFO_NULL, &local);
  MPI_Comm_rank(local, &s.localRank);
  MPI_Comm_size(local, &s.localSize);
  MPI_Comm_free(&local);
}

}  // namespace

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
  join(*impl_, MPI_COMM_WORLD);
}

MpiSession::MpiSession(MpiCommunicator comm) : impl_(std::make_unique<Impl>()) {
  int ready = 0, finalized = 0;
  MPI_Initialized(&ready);
  MPI_Finalized(&finalized);
  if (!ready || finalized) {
    throw Error(ErrorKind::Usage,
                std::string("MpiSession(communicator): MPI is ") +
                    (finalized ? "finalised" : "not initialised") +
                    "; the communicator's owner (mpi4py, the application) must have it running");
  }
  const MPI_Comm from = MPI_Comm_f2c(comm.fortranHandle);
  if (from == MPI_COMM_NULL) {
    throw Error(ErrorKind::Usage,
                "MpiSession(communicator): the communicator is MPI_COMM_NULL "
                "(this rank is in none of the split's groups)");
  }
  int inter = 0;
  MPI_Comm_test_inter(from, &inter);
  if (inter) {
    throw Error(ErrorKind::Usage,
                "MpiSession(communicator): an intercommunicator; volcast needs "
                "one group of ranks (an intracommunicator)");
  }
  join(*impl_, from);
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

#include "dist/collective.h"

#include <new>
#include <string>
#include <vector>

#include "volcast/error.h"

namespace volcast::dist {

namespace {

struct Failure {
  int kind = int(ErrorKind::Runtime);
  std::string message;
};

Failure describe(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const Error& err) {
    return {int(err.kind()), err.what()};
  } catch (const std::bad_alloc&) {
    return {int(ErrorKind::Runtime), "out of host memory"};
  } catch (const std::exception& err) {
    return {int(ErrorKind::Runtime), err.what()};
  } catch (...) {
    return {int(ErrorKind::Runtime), "unknown failure"};
  }
}

}  // namespace

void checkMpi(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw Error(ErrorKind::Runtime,
              std::string("MPI: ") + call + ": " + std::string(text, size_t(length)));
}

void agree(MPI_Comm comm, const std::exception_ptr& failure) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const int mine = failure ? rank : size;
  int first = size;
  checkMpi(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce");
  if (first == size) return;
  Failure f;
  if (rank == first) f = describe(failure);
  int header[2] = {f.kind, int(f.message.size())};
  checkMpi(MPI_Bcast(header, 2, MPI_INT, first, comm), "MPI_Bcast");
  f.message.resize(size_t(header[1]));
  checkMpi(MPI_Bcast(f.message.data(), header[1], MPI_CHAR, first, comm), "MPI_Bcast");
  const std::string who =
      size > 1 ? "rank " + std::to_string(first) + " of " + std::to_string(size) + ": " : "";
  throw Error(ErrorKind(header[0]), who + f.message);
}

}  // namespace volcast::dist

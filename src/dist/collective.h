// Failures that end a collective step on every rank: each rank runs its part, then all agree on
// whether any failed; if one did, every rank throws the same Error (the first failing rank's
// kind and message), so no rank is left waiting in a later collective call.
#pragma once

#include <exception>
#include <type_traits>
#include <utility>

#include "dist/mpi_session_impl.h"

namespace volcast::dist {

// Collective: throws on every rank when `failure` is set on any.
void agree(MPI_Comm comm, const std::exception_ptr& failure);

template <class F>
auto collectively(MPI_Comm comm, F&& f) -> decltype(f()) {
  std::exception_ptr failure;
  if constexpr (std::is_void_v<decltype(f())>) {
    try {
      f();
    } catch (...) {
      failure = std::current_exception();
    }
    agree(comm, failure);
  } else {
    decltype(f()) result{};
    try {
      result = f();
    } catch (...) {
      failure = std::current_exception();
    }
    agree(comm, failure);
    return result;
  }
}

// Throws Runtime naming the call when an MPI call returns an error.
void checkMpi(int code, const char* call);

}  // namespace volcast::dist

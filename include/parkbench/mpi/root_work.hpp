#pragma once
// Work that rank 0 does alone (writing the run folder, reading a checkpoint, the single-process
// phases before training), with its outcome shared: the others wait (without spinning) and get
// rank 0's result, or the same CollectiveError when rank 0's work failed. So a bad input that
// only rank 0 sees still ends every rank with rank 0's message, and no rank hangs.
#include <exception>
#include <string>
#include <utility>

#include "parkbench/mpi/communicator.hpp"

namespace parkbench::mpi {

namespace detail {
//! Rank 0's error message (empty: none) to every rank, then every rank throws it.
inline void share_root_error(const Communicator& comm, const std::string& error) {
  const std::string message = broadcast_string(comm, error);
  if (!message.empty()) throw CollectiveError("rank 0: " + message);
}
}  // namespace detail

//! Runs `work()` on rank 0 only; with one rank it simply runs it.
template <class Work>
void on_root(const Communicator& comm, Work&& work) {
  if (comm.size() == 1) {
    work();
    return;
  }
  std::string error;
  if (comm.is_root()) {
    try {
      work();
    } catch (const std::exception& e) {
      error = e.what();
      if (error.rfind("[parkbench] ", 0) == 0) error.erase(0, 12);
    }
  }
  detail::share_root_error(comm, error);
}

//! The string `work()` returns on rank 0 (e.g. a checkpoint's bytes), on every rank.
template <class Work>
std::string from_root(const Communicator& comm, Work&& work) {
  std::string result;
  on_root(comm, [&] { result = work(); });
  return comm.size() == 1 ? result : broadcast_string(comm, result);
}

}  // namespace parkbench::mpi

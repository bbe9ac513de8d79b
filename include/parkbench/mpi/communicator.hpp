#pragma once
// The ranks of a data-parallel job as the trainer and the tools see them (docs/cluster.md). The
// trainer and the CLIs take a Communicator; a build without MPI, or a run without mpirun, gets
// SingleProcess, so code that distributes work needs no #ifdef. Only collectives that move bytes
// in rank order: floating-point sums are done by the caller, in a fixed order, so a job of N ranks
// can give exactly the bits of one process.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "parkbench/core/error.hpp"

namespace parkbench::mpi {

class Communicator {
public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool is_root() const { return rank() == 0; }

  //! Every rank's `bytes` bytes at `data`, concatenated in rank order, into `out` on every rank;
  //! `sizes` gets each rank's byte count. Collective: every rank calls it at the same point.
  virtual void allgather(const void* data, std::size_t bytes, std::vector<std::uint8_t>& out,
                         std::vector<std::size_t>& sizes) const = 0;
  //! Rank 0's `data` on every rank (resized there). Waits without spinning a core, so ranks
  //! that wait for rank 0's single-process phases (scenes, demonstrations) leave their core free.
  virtual void broadcast(std::vector<std::uint8_t>& data) const = 0;
  //! Ends every rank of the job now, with `code` (after an error on this rank alone: the others
  //! may wait in a collective that this one never reaches).
  [[noreturn]] virtual void abort(int code) const = 0;
};

//! One process: rank 0 of 1; every collective is a copy.
class SingleProcess final : public Communicator {
public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void allgather(const void* data, std::size_t bytes, std::vector<std::uint8_t>& out,
                 std::vector<std::size_t>& sizes) const override;
  void broadcast(std::vector<std::uint8_t>&) const override {}
  [[noreturn]] void abort(int code) const override;
};

//! An error that every rank throws at the same point, found by a collective check
//! (rank_checks.hpp) or from data every rank shares: the job can then end normally, each rank
//! with its message, instead of by abort().
class CollectiveError : public Error {
public:
  explicit CollectiveError(const std::string& message) : Error(message) {}
};

//! `count` values of each rank, concatenated in rank order (trivially copyable T only).
template <class T>
std::vector<T> allgather_values(const Communicator& comm, const T* data, std::size_t count,
                                std::vector<std::size_t>* counts = nullptr) {
  static_assert(std::is_trivially_copyable_v<T>, "allgather_values moves raw bytes");
  std::vector<std::uint8_t> bytes;
  std::vector<std::size_t> sizes;
  comm.allgather(data, count * sizeof(T), bytes, sizes);
  std::vector<T> out(bytes.size() / sizeof(T));
  if (!bytes.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
  if (counts) {
    counts->clear();
    for (std::size_t s : sizes) counts->push_back(s / sizeof(T));
  }
  return out;
}

template <class T>
std::vector<T> allgather_values(const Communicator& comm, const std::vector<T>& local,
                                std::vector<std::size_t>* counts = nullptr) {
  return allgather_values(comm, local.data(), local.size(), counts);
}

//! One value per rank, in rank order.
template <class T>
std::vector<T> allgather_value(const Communicator& comm, const T& value) {
  return allgather_values(comm, &value, 1);
}

//! True on every rank when any rank passes true (stop requests, errors seen by one rank).
inline bool any_rank(const Communicator& comm, bool flag) {
  for (std::uint8_t f : allgather_value<std::uint8_t>(comm, flag ? 1 : 0))
    if (f) return true;
  return false;
}

//! Rank 0's string on every rank.
inline std::string broadcast_string(const Communicator& comm, const std::string& text) {
  std::vector<std::uint8_t> bytes(text.begin(), text.end());
  comm.broadcast(bytes);
  return std::string(bytes.begin(), bytes.end());
}

//! Every rank's string, in rank order (one string per rank): with core/byte_stream.hpp, the
//! results of each rank's share of a job.
inline std::vector<std::string> allgather_strings(const Communicator& comm,
                                                  const std::string& mine) {
  std::vector<std::uint8_t> bytes;
  std::vector<std::size_t> sizes;
  comm.allgather(mine.data(), mine.size(), bytes, sizes);
  std::vector<std::string> out;
  std::size_t at = 0;
  for (std::size_t s : sizes) {
    out.emplace_back(reinterpret_cast<const char*>(bytes.data()) + at, s);
    at += s;
  }
  return out;
}

}  // namespace parkbench::mpi

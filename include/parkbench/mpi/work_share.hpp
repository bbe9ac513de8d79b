#pragma once
// Which part of a list of work items (envs, PPO shards, evaluation cases) a rank takes: one
// contiguous block per rank, in rank order, so that concatenating the ranks' results in rank
// order gives the single-process order.
#include "parkbench/mpi/communicator.hpp"

namespace parkbench::mpi {

//! Items [begin, begin + count) of a list.
struct Block {
  int begin{0};
  int count{0};
  int end() const { return begin + count; }
  bool contains(int i) const { return i >= begin && i < end(); }
};

//! Rank `rank`'s block of `total` items split over `ranks` ranks (sizes differ by at most one;
//! a rank may get none when total < ranks).
Block block_of(int total, int rank, int ranks);
inline Block my_block(int total, const Communicator& comm) {
  return block_of(total, comm.rank(), comm.size());
}

}  // namespace parkbench::mpi

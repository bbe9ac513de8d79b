// Work blocks and the single-process communicator: what every distributed loop relies on.
#include <catch2/catch.hpp>

#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/mpi/root_work.hpp"
#include "parkbench/mpi/work_share.hpp"

using namespace parkbench;

TEST_CASE("block_of splits a list into contiguous blocks in rank order", "[mpi]") {
  for (int total : {0, 1, 2, 3, 4, 5, 7, 16, 33})
    for (int ranks : {1, 2, 3, 4, 8}) {
      int next = 0;
      for (int r = 0; r < ranks; ++r) {
        const mpi::Block b = mpi::block_of(total, r, ranks);
        CHECK(b.begin == next);
        CHECK(b.count >= total / ranks);
        CHECK(b.count <= total / ranks + 1);
        next = b.end();
      }
      CHECK(next == total);
    }
  // The PPO shard split: s * count / shards, as Ppo::update cuts a minibatch.
  CHECK(mpi::block_of(4, 0, 2).begin == 0);
  CHECK(mpi::block_of(4, 1, 2).begin == 2);
}

TEST_CASE("SingleProcess collectives are copies and its checks always pass", "[mpi]") {
  const mpi::SingleProcess single;
  CHECK(single.rank() == 0);
  CHECK(single.size() == 1);
  const std::vector<int> values{3, 1, 2};
  std::vector<std::size_t> counts;
  CHECK(mpi::allgather_values(single, values, &counts) == values);
  CHECK(counts == std::vector<std::size_t>{3});
  CHECK_FALSE(mpi::any_rank(single, false));
  CHECK(mpi::any_rank(single, true));
  CHECK(mpi::broadcast_string(single, "abc") == "abc");
  CHECK(mpi::from_root(single, [] { return std::string("x"); }) == "x");
  CHECK_NOTHROW(mpi::require_same_on_all_ranks(single, 42, "anything"));
  CHECK_THROWS_WITH(mpi::on_root(single, [] { throw Error("boom"); }), "[parkbench] boom");
  CHECK(mpi::executable_checksum() != 0);
  CHECK(fnv1a("a", 1) != fnv1a("b", 1));
}

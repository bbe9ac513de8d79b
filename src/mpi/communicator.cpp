#include "parkbench/mpi/communicator.hpp"

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "launched_world.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/mpi/work_share.hpp"

namespace parkbench::mpi {

void SingleProcess::allgather(const void* data, std::size_t bytes, std::vector<std::uint8_t>& out,
                              std::vector<std::size_t>& sizes) const {
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.assign(p, p + bytes);
  sizes.assign(1, bytes);
}

void SingleProcess::abort(int code) const { std::exit(code); }

bool launched_by_mpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

namespace {
const Communicator* g_started = nullptr;
}  // namespace

const Communicator* started_job() { return g_started; }

const Communicator& job() {
  static const SingleProcess single;
  const Communicator* world = detail::launched_world();
  g_started = world ? world : &single;
  return *g_started;
}

Block block_of(int total, int rank, int ranks) {
  // Same boundaries as Ppo's shards: s * total / n, so ranks differ by at most one item.
  const auto lo = static_cast<long long>(rank) * total / ranks;
  const auto hi = static_cast<long long>(rank + 1) * total / ranks;
  return {static_cast<int>(lo), static_cast<int>(hi - lo)};
}

std::uint64_t executable_checksum() {
  std::ifstream in("/proc/self/exe", std::ios::binary);
  if (!in) return 0;
  std::uint64_t hash = kFnvOffsetBasis;
  std::vector<char> chunk(1 << 16);
  while (in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0)
    hash = fnv1a(chunk.data(), static_cast<std::size_t>(in.gcount()), hash);
  return hash;
}

void require_same_on_all_ranks(const Communicator& comm, std::uint64_t checksum,
                               const std::string& what) {
  if (comm.size() == 1) return;
  const std::vector<std::uint64_t> all = allgather_value(comm, checksum);
  std::string differ;
  for (std::size_t r = 1; r < all.size(); ++r)
    if (all[r] != all[0]) differ += (differ.empty() ? "" : ", ") + std::to_string(r);
  if (!differ.empty())
    throw CollectiveError("ranks differ in " + what + ": rank(s) " + differ +
                          " differ from rank 0 (" + std::to_string(all.size()) +
                          " ranks); start every rank with the same binary, config and options");
}

void require_same_run(const Communicator& comm, const std::string& config_text) {
  require_same_on_all_ranks(comm, executable_checksum(), "the executable");
  require_same_on_all_ranks(comm, fnv1a(config_text.data(), config_text.size()),
                            "the effective config (config file and command-line options)");
}

}  // namespace parkbench::mpi

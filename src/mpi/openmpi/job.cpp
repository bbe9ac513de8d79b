// The MPI side of job() in a build with MPI (PARKBENCH_MPI=ON): the MPI world when started by
// mpirun.
#include "parkbench/mpi/job.hpp"

#include <mpi.h>

#include <chrono>
#include <climits>
#include <cstdlib>
#include <thread>

#include "../launched_world.hpp"

namespace parkbench::mpi {
namespace {

//! Waits for a non-blocking operation, sleeping between tests: a rank that waits for rank 0's
//! long single-process phases then leaves its core to others instead of spinning in MPI.
void wait_sleeping(MPI_Request& request) {
  int done = 0;
  MPI_Test(&request, &done, MPI_STATUS_IGNORE);
  while (!done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
  }
}

class MpiWorld final : public Communicator {
public:
  MpiWorld() {
    int provided = 0;
    // Only the main thread calls MPI; the thread pools never do.
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    // A failed call ends the job (no error codes to forget to check).
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiWorld() override {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void allgather(const void* data, std::size_t bytes, std::vector<std::uint8_t>& out,
                 std::vector<std::size_t>& sizes) const override {
    std::uint64_t mine = bytes;
    std::vector<std::uint64_t> all(static_cast<std::size_t>(size_));
    MPI_Allgather(&mine, 1, MPI_UINT64_T, all.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD);
    std::vector<int> counts(all.size()), displacements(all.size());
    std::uint64_t total = 0;
    for (std::size_t r = 0; r < all.size(); ++r) {
      counts[r] = static_cast<int>(all[r]);
      displacements[r] = static_cast<int>(total);
      total += all[r];
    }
    // Every rank sees the same sizes, so every rank throws here together.
    if (total > static_cast<std::uint64_t>(INT_MAX))
      throw CollectiveError("MPI allgather of " + std::to_string(total) +
                            " bytes exceeds 2 GiB (fewer envs or n_steps per update)");
    sizes.assign(all.begin(), all.end());
    out.resize(total);
    MPI_Allgatherv(data, static_cast<int>(bytes), MPI_BYTE, out.data(), counts.data(),
                   displacements.data(), MPI_BYTE, MPI_COMM_WORLD);
  }

  void broadcast(std::vector<std::uint8_t>& data) const override {
    std::uint64_t bytes = data.size();
    MPI_Request request;
    MPI_Ibcast(&bytes, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &request);
    wait_sleeping(request);
    if (bytes > static_cast<std::uint64_t>(INT_MAX))
      throw CollectiveError("MPI broadcast of " + std::to_string(bytes) + " bytes exceeds 2 GiB");
    data.resize(bytes);
    MPI_Ibcast(data.data(), static_cast<int>(bytes), MPI_BYTE, 0, MPI_COMM_WORLD, &request);
    wait_sleeping(request);
  }

  [[noreturn]] void abort(int code) const override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);  // MPI_Abort does not return; this only tells the compiler so
  }

private:
  int rank_{0}, size_{1};
};

}  // namespace

bool built_with_mpi() { return true; }

const Communicator* detail::launched_world() {
  if (!launched_by_mpirun()) return nullptr;
  static const MpiWorld world;
  return &world;
}

}  // namespace parkbench::mpi

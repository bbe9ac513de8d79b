// job() of a build without MPI (PARKBENCH_MPI=OFF or MPI not found).
#include "parkbench/mpi/job.hpp"

#include <cstdlib>

namespace parkbench::mpi {

bool built_with_mpi() { return false; }

namespace {
const Communicator* g_started = nullptr;
}  // namespace

const Communicator* started_job() { return g_started; }

const Communicator& job() {
  static const SingleProcess single;
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!size) size = std::getenv("PMI_SIZE");
  if (size && std::atoi(size) > 1)
    throw Error("started by mpirun with " + std::string(size) +
                " ranks, but this build has no MPI (configure with -DPARKBENCH_MPI=ON and "
                "libopenmpi-dev installed); each rank would train alone");
  g_started = &single;
  return single;
}

}  // namespace parkbench::mpi

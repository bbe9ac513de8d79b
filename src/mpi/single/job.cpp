// The MPI side of job() in a build without MPI (PARKBENCH_MPI=OFF or MPI not found).
#include "parkbench/mpi/job.hpp"

#include <cstdlib>
#include <string>

#include "../launched_world.hpp"
#include "parkbench/core/error.hpp"

namespace parkbench::mpi {

bool built_with_mpi() { return false; }

const Communicator* detail::launched_world() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!size) size = std::getenv("PMI_SIZE");
  if (size && std::atoi(size) > 1)
    throw Error("started by mpirun with " + std::string(size) +
                " ranks, but this build has no MPI (configure with -DPARKBENCH_MPI=ON and "
                "libopenmpi-dev installed); each rank would train alone");
  return nullptr;
}

}  // namespace parkbench::mpi

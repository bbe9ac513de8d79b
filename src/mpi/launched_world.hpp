#pragma once
// What job() (communicator.cpp) asks of the build's MPI flavour: openmpi/job.cpp with
// PARKBENCH_MPI, single/job.cpp without.
#include "parkbench/mpi/communicator.hpp"

namespace parkbench::mpi::detail {

//! The MPI world when mpirun started this process, else nullptr. A build without MPI throws
//! parkbench::Error when mpirun started more than one rank: each would train alone.
const Communicator* launched_world();

}  // namespace parkbench::mpi::detail

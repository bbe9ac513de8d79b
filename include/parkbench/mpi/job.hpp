#pragma once
// The job this process belongs to. Under mpirun, in a build with PARKBENCH_MPI, that is the MPI
// world (MPI is initialised on the first call and finalised at exit); otherwise a SingleProcess.
// A run without mpirun never initialises MPI, so every tool works as in a build without it.
#include "parkbench/mpi/communicator.hpp"

namespace parkbench::mpi {

//! Whether this build has MPI (CMake option PARKBENCH_MPI).
bool built_with_mpi();
//! Whether the process was started by mpirun/srun (OpenMPI's, PMI's or PMIx' rank variables).
bool launched_by_mpirun();
//! The job's communicator (valid until exit). Throws parkbench::Error when started by mpirun
//! with more than one rank in a build without MPI: the ranks would each train alone.
const Communicator& job();
//! The job if job() has been called, else nullptr (error paths that must not start MPI).
const Communicator* started_job();

}  // namespace parkbench::mpi

#pragma once
// What the MPI tests share: running a command with mpirun allowed as root, under a timeout.
#include <string>

#include "test_support.hpp"

namespace parkbench::test {

//! Runs `command` with OpenMPI's run-as-root switches set (CI runs as root) under a timeout of
//! `timeout_s`: exit code 124 means the command hung.
inline CommandRun run_mpi_command(const std::string& command, int timeout_s) {
  return run_command("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout " +
                     std::to_string(timeout_s) + " " + command);
}

}  // namespace parkbench::test

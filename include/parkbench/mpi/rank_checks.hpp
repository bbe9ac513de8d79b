#pragma once
// Collective checks that every rank runs the same thing: the same executable, the same effective
// config, the same parameters. A mismatch throws the same CollectiveError on every rank at the same
// point, before anything is written, so the job ends with one clear error and no hang.
#include <cstdint>
#include <string>

#include "parkbench/core/hash.hpp"  // fnv1a: the checksums compared across ranks
#include "parkbench/mpi/communicator.hpp"

namespace parkbench::mpi {

//! FNV-1a of this process's executable file (/proc/self/exe); 0 where it cannot be read.
std::uint64_t executable_checksum();

//! Throws CollectiveError on every rank unless every rank passed the same `checksum`. `what` names
//! the thing compared ("the executable", "the effective config", "the parameters at update 3").
void require_same_on_all_ranks(const Communicator& comm, std::uint64_t checksum,
                               const std::string& what);
//! The executable and the text of the effective config (with every command-line override).
void require_same_run(const Communicator& comm, const std::string& config_text);

}  // namespace parkbench::mpi

#pragma once
// Module mpi in one include: ranks of a data-parallel job.
#include "parkbench/mpi/communicator.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/mpi/root_work.hpp"
#include "parkbench/mpi/work_share.hpp"

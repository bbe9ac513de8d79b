#pragma once
// evaluate() over the ranks of an MPI job (docs/cluster.md): each rank plans its block of the
// scenarios and every rank gets the whole report. A case depends on its scenario alone (its
// perturbation and planner seeds come from the scenario's name), so the report is the
// single-process one except for the measured times.
#include <string>
#include <vector>

#include "parkbench/eval/evaluation.hpp"
#include "parkbench/mpi/communicator.hpp"

namespace parkbench::eval {

//! Collective. `on_case` sees this rank's cases (done and total of this rank). A planner that
//! throws on one rank makes every rank throw mpi::CollectiveError with its message.
EvalReport evaluate_on_ranks(const mpi::Communicator& comm, const std::vector<Scenario>& scenarios,
                             const PlannerFactory& factory, const EvalOptions& options,
                             const CaseCallback& on_case = {});

//! Case results as bytes for another rank (exact: doubles as their bits), and back.
std::string pack_cases(const std::vector<CaseResult>& cases);
std::vector<CaseResult> unpack_cases(const std::string& bytes);

}  // namespace parkbench::eval

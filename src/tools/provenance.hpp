#pragma once
// How a report was made, recorded in every parkbench_eval --json report (folder, suite and
// sweep): the planner's resolved settings, the policy with its SHA-256, the run's budget,
// threads, seed, vehicle and perturbation, the parkbench version and commit, the machine and
// the date. The keys are listed in docs/report_schema.md.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "parkbench/eval/evaluation.hpp"

namespace parkbench::cli {

//! What parkbench_eval knows of one run beyond its EvalOptions.
struct RunFacts {
  std::string planner;            //!< registry name
  nlohmann::json config;          //!< the planner config as given (--config, --preset, --set)
  std::string preset;             //!< --preset or the config's "preset" ("" when none)
  std::uint64_t seed{1};          //!< --seed: the first seed
  long repeat{1};                 //!< --repeat
  std::vector<std::string> argv;  //!< the command line, argv[0] first
};

//! Every field of the planner's config after defaults and preset are applied, as its config
//! struct writes it (the given config unchanged for a planner registered outside the library).
nlohmann::json resolved_settings(const std::string& planner, const nlohmann::json& config);

//! The "provenance" object of a report (docs/report_schema.md).
nlohmann::json provenance(const RunFacts& facts, const eval::EvalOptions& options);

//! Adds "schema", "schema_version" and "provenance" to a report document.
void stamp(nlohmann::json& report, const RunFacts& facts, const eval::EvalOptions& options);

}  // namespace parkbench::cli

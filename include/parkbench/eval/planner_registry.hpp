#pragma once
// Planners by name, so that tools and evaluations pick one from a string plus a JSON config.
// Built-in planners sit in one table in src/eval/planner_registry.cpp (add a row there for a new
// one); code outside the library can also register_planner() its own at start-up.
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "parkbench/planners/planner.hpp"

namespace parkbench {

//! Builds a planner from its JSON config (an empty object or null means the defaults).
//! Throws parkbench::Error on a bad config, naming the key.
using PlannerMaker = std::function<std::unique_ptr<Planner>(const nlohmann::json& config)>;

struct PlannerEntry {
  std::string name;         //!< e.g. "hybrid_astar"
  std::string description;  //!< one line for --help
  PlannerMaker make;
  //! The names its config's "preset" key takes (--preset), none for a planner without presets.
  std::vector<std::string> presets{};
};

//! Adds a planner, or replaces the one of the same name. Thread-safe.
void register_planner(PlannerEntry entry);
//! Throws parkbench::Error naming the unknown planner and the known ones.
std::unique_ptr<Planner> make_planner(const std::string& name, const nlohmann::json& config);
bool has_planner(const std::string& name);
//! Every registered planner, sorted by name.
std::vector<PlannerEntry> planner_entries();

}  // namespace parkbench

#include "parkbench/eval/planner_registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <utility>

#include "parkbench/core/error.hpp"
#include "parkbench/io/field_json.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/learned/rl_search.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/ompl_planner.hpp"
#include "parkbench/planners/primitive_search.hpp"

namespace parkbench {
namespace {

//! A planner made from its config struct alone: the JSON config holds the struct's keys (null:
//! the defaults).
template <class PlannerType, class Config>
std::unique_ptr<Planner> from_config(const nlohmann::json& config) {
  Config c;
  if (!config.is_null()) parkbench::io::read_into(config, c);
  return std::make_unique<PlannerType>(c);
}

//! The built-in planners: one row each.
std::vector<PlannerEntry> builtin_planners() {
  return {
      {"hybrid_astar", "Hybrid A* (PythonRobotics port; paper section 2.1, appendix E)",
       from_config<HybridAStar, HybridAStarConfig>, HybridAStarConfig::preset_names()},
      {"primitive_astar",
       "A* over the env's 8 primitives (the demonstration expert); config: its keys + \"env\"",
       [](const nlohmann::json& config) -> std::unique_ptr<Planner> {
         PrimitiveSearchConfig c;
         EnvConfig env;
         if (!config.is_null()) {
           nlohmann::json rest = config;
           if (rest.is_object() && rest.contains("env")) {
             io::read_json(rest.at("env"), env, "env");
             rest.erase("env");
           }
           parkbench::io::read_into(rest, c);
         }
         return std::make_unique<PrimitiveAStar>(c, env);
       }},
      {"rl", "learned PPO policy (paper section 3); config {\"policy\": FILE.pbck}",
       from_config<RlPlanner, RlPlannerConfig>, RlPlannerConfig::preset_names()},
      {"rl_search",
       "policy-guided search: best-first over the policy's chunks, goal shots, then Hybrid A*; "
       "config {\"policy\": FILE.pbck}",
       from_config<RlSearch, RlSearchConfig>, RlSearchConfig::preset_names()},
  };
}

//! ompl_rrtconnect, ompl_rrtstar, ompl_bitstar: registered in every build, so that asking for one
//! in a build without OMPL gets an error naming the CMake option rather than "unknown planner".
void add_ompl_planners(std::vector<PlannerEntry>& entries) {
  for (const OmplAlgorithm algorithm :
       {OmplAlgorithm::RrtConnect, OmplAlgorithm::RrtStar, OmplAlgorithm::BitStar}) {
    const std::string name = std::string("ompl_") + to_string(algorithm);
    const char* what = algorithm == OmplAlgorithm::RrtConnect
                           ? "first solution, then OMPL's simplifier in the remaining budget"
                           : (algorithm == OmplAlgorithm::RrtStar ? "anytime, whole budget"
                                                                  : "no pruning, whole budget");
    entries.push_back(
        {name,
         "OMPL " + std::string(to_string(algorithm)) + " on a Reeds-Shepp space (" + what +
             (ompl_available() ? ")" : "; not in this build: -DPARKBENCH_WITH_OMPL=ON)"),
         [algorithm](const nlohmann::json& config) -> std::unique_ptr<Planner> {
           OmplPlannerConfig c;
           c.algorithm = algorithm;
           if (!config.is_null()) {
             if (config.is_object() && config.contains("algorithm"))
               throw Error("config key 'algorithm' (OmplPlannerConfig): set by the planner's name");
             parkbench::io::read_into(config, c);
           }
           return make_ompl_planner(c);
         }});
  }
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, PlannerEntry> entries;
  Registry() {
    std::vector<PlannerEntry> all = builtin_planners();
    add_ompl_planners(all);
    for (PlannerEntry& e : all) entries[e.name] = std::move(e);
  }
};

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace

void register_planner(PlannerEntry entry) {
  if (entry.name.empty() || !entry.make) throw Error("register_planner: empty name or no maker");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.entries[entry.name] = std::move(entry);
}

bool has_planner(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.entries.count(name) > 0;
}

std::vector<PlannerEntry> planner_entries() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<PlannerEntry> out;
  for (const auto& [name, entry] : r.entries) out.push_back(entry);
  return out;
}

std::unique_ptr<Planner> make_planner(const std::string& name, const nlohmann::json& config) {
  PlannerMaker make;
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.entries.find(name);
    if (it == r.entries.end()) {
      std::string known;
      for (const auto& [n, e] : r.entries) known += (known.empty() ? "" : ", ") + n;
      throw Error("unknown planner '" + name + "' (known: " + known + ")");
    }
    make = it->second.make;
  }
  return make(config);
}

}  // namespace parkbench

#include "parkbench/planners/planner_registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <utility>

#include <nlohmann/json.hpp>

#include "parkbench/error.hpp"
#include "parkbench/io/config_json.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/primitive_search.hpp"
#include "parkbench/planners/rl_planner.hpp"

namespace parkbench {
namespace {

//! The built-in planners: one row each.
std::vector<PlannerEntry> builtin_planners() {
  return {
      {"hybrid_astar", "Hybrid A* (PythonRobotics port; paper section 2.1, appendix E)",
       [](const nlohmann::json& config) -> std::unique_ptr<Planner> {
         HybridAStarConfig c;
         if (!config.is_null()) from_json(config, c);
         return std::make_unique<HybridAStar>(c);
       }},
      {"primitive_astar",
       "A* over the env's 8 primitives (the demonstration expert); config: its keys + \"env\"",
       [](const nlohmann::json& config) -> std::unique_ptr<Planner> {
         PrimitiveSearchConfig c;
         EnvConfig env;
         if (!config.is_null()) {
           nlohmann::json rest = config;
           if (rest.is_object() && rest.contains("env")) {
             try {
               from_json(rest.at("env"), env);
             } catch (const Error& e) {
               throw Error("config key 'env': " + std::string(e.what()).substr(12));
             }
             rest.erase("env");
           }
           from_json(rest, c);
         }
         return std::make_unique<PrimitiveAStar>(c, env);
       }},
      {"rl", "learned PPO policy (paper section 3); config {\"policy\": FILE.pbck}",
       [](const nlohmann::json& config) -> std::unique_ptr<Planner> {
         RlPlannerConfig c;
         if (!config.is_null()) from_json(config, c);
         return std::make_unique<RlPlanner>(c);
       }},
  };
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, PlannerEntry> entries;
  Registry() {
    for (PlannerEntry& e : builtin_planners()) entries[e.name] = std::move(e);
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

#include "provenance.hpp"

#include "parkbench/core/error.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/field_json.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/learned/rl_search.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/ompl_planner.hpp"
#include "parkbench/planners/primitive_search.hpp"

namespace parkbench::cli {

using nlohmann::json;

namespace {

//! `config` read into the struct `Config` and written back: every field, defaults included.
template <class Config>
json through(const json& config, Config c = {}) {
  if (!config.is_null()) parkbench::io::read_into(config, c);
  json j;
  j = nlohmann::json(c);
  return j;
}

}  // namespace

json resolved_settings(const std::string& planner, const json& config) {
  if (planner == "hybrid_astar") return through<HybridAStarConfig>(config);
  if (planner == "rl") return through<RlPlannerConfig>(config);
  if (planner == "rl_search") return through<RlSearchConfig>(config);
  if (planner == "primitive_astar") {
    json rest = config.is_object() ? config : json::object();
    EnvConfig env;
    if (rest.contains("env")) {
      io::read_json(rest.at("env"), env, "env");
      rest.erase("env");
    }
    json j = through<PrimitiveSearchConfig>(rest);
    j["env"] = nlohmann::json(env);
    return j;
  }
  for (const OmplAlgorithm a :
       {OmplAlgorithm::RrtConnect, OmplAlgorithm::RrtStar, OmplAlgorithm::BitStar})
    if (planner == std::string("ompl_") + to_string(a)) {
      OmplPlannerConfig c;
      c.algorithm = a;
      return through<OmplPlannerConfig>(config, c);
    }
  return config;
}

json provenance(const RunFacts& facts, const eval::EvalOptions& options) {
  json policy = nullptr;
  if (const auto p = facts.config.find("policy"); p != facts.config.end() && p->is_string()) {
    const std::string file = p->get<std::string>();
    policy = {{"file", file}, {"sha256", eval::sha256_hex(io::read_file(file))}};
  }
  const score::Perturbation& q = options.perturbation;
  json vehicle;
  vehicle = nlohmann::json(options.criteria.vehicle);
  return {
      {"parkbench",
       {{"version", eval::parkbench_version()}, {"commit", eval::parkbench_git_commit()}}},
      {"machine", {{"cpu_model", eval::cpu_model()}, {"cores", eval::cpu_cores()}}},
      {"date_utc", eval::utc_now()},
      {"command_line", facts.argv},
      {"planner",
       {{"name", facts.planner},
        {"preset", facts.preset.empty() ? json(nullptr) : json(facts.preset)},
        {"policy", policy},
        {"settings", resolved_settings(facts.planner, facts.config)}}},
      {"run",
       {{"time_budget_s", options.plan.time_budget_s},
        {"threads", options.threads},
        {"seed", facts.seed},
        {"repeat", facts.repeat},
        {"judge_vehicle", vehicle},
        {"perturbation",
         {{"active", q.active()},
          {"start_position_m", q.start_position_m},
          {"start_heading_deg", q.start_heading_deg},
          {"point_noise_sigma_m", q.point_noise_sigma_m},
          {"keep_fraction", q.keep_fraction}}}}},
  };
}

void stamp(json& report, const RunFacts& facts, const eval::EvalOptions& options) {
  report["schema"] = "parkbench.report";
  report["schema_version"] = eval::kReportSchemaVersion;
  report["provenance"] = provenance(facts, options);
}

}  // namespace parkbench::cli

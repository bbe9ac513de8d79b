// JSON form of the planner configs (conventions in config/config_json.hpp).
#include <string>

#include "parkbench/config/config_json.hpp"

namespace parkbench {

using nlohmann::json;

void to_json(json& j, const HybridAStarConfig& c) {
  j = json {{"xy_resolution_m", c.xy_resolution_m},
            {"yaw_resolution_deg", rad_to_deg(c.yaw_resolution_rad)},
            {"motion_resolution_m", c.motion_resolution_m},
            {"n_steer", c.n_steer},
            {"path_step_m", c.path_step_m},
            {"switch_back_cost", c.switch_back_cost},
            {"back_cost", c.back_cost},
            {"steer_change_cost", c.steer_change_cost},
            {"steer_cost", c.steer_cost},
            {"heuristic_cost", c.heuristic_cost},
            {"back_cost_on_motions", c.back_cost_on_motions},
            {"heuristic", to_string(c.heuristic)},
            {"search_from_goal", c.search_from_goal},
            {"shot_spacing_m", c.shot_spacing_m},
            {"max_shot_candidates", c.max_shot_candidates},
            {"obstacle_radius_m", c.obstacle_radius_m},
            {"heuristic_robot_radius_m", c.heuristic_robot_radius_m},
            {"grid_margin_cells", c.grid_margin_cells},
            {"max_expansions", c.max_expansions},
            {"vehicle", c.vehicle},
            {"collision", c.collision}};
}

void from_json(const json& j, HybridAStarConfig& c) {
  detail::ConfigReader r(j, "HybridAStarConfig");
  // A preset replaces the whole struct first; the other keys then override single fields.
  std::string preset;
  r.read("preset", preset);
  if (!preset.empty()) {
    try {
      c = HybridAStarConfig::preset(preset);
    } catch (const Error& e) {
      throw Error("config key 'preset' (HybridAStarConfig): " + std::string(e.what()).substr(12));
    }
  }
  r.read("xy_resolution_m", c.xy_resolution_m);
  r.read_deg("yaw_resolution_deg", c.yaw_resolution_rad);
  r.read("motion_resolution_m", c.motion_resolution_m);
  r.read("n_steer", c.n_steer);
  r.read("path_step_m", c.path_step_m);
  r.read("switch_back_cost", c.switch_back_cost);
  r.read("back_cost", c.back_cost);
  r.read("steer_change_cost", c.steer_change_cost);
  r.read("steer_cost", c.steer_cost);
  r.read("heuristic_cost", c.heuristic_cost);
  r.read("back_cost_on_motions", c.back_cost_on_motions);
  std::string heuristic = to_string(c.heuristic);
  r.read("heuristic", heuristic);
  try {
    c.heuristic = hybrid_heuristic_from_string(heuristic);
  } catch (const Error& e) {
    throw Error("config key 'heuristic' (HybridAStarConfig): " + std::string(e.what()).substr(12));
  }
  r.read("search_from_goal", c.search_from_goal);
  r.read("shot_spacing_m", c.shot_spacing_m);
  r.read("max_shot_candidates", c.max_shot_candidates);
  r.read("obstacle_radius_m", c.obstacle_radius_m);
  r.read("heuristic_robot_radius_m", c.heuristic_robot_radius_m);
  r.read("grid_margin_cells", c.grid_margin_cells);
  r.read("max_expansions", c.max_expansions);
  r.read_object("vehicle", c.vehicle);
  r.read_object("collision", c.collision);
  r.finish();
  c.validate();
}

void to_json(json& j, const OmplPlannerConfig& c) {
  j = json {{"algorithm", to_string(c.algorithm)},
            {"range_m", c.range_m},
            {"simplify", c.simplify},
            {"motion_check_step_m", c.motion_check_step_m},
            {"bounds_margin_m", c.bounds_margin_m},
            {"position_tol_m", c.position_tol_m},
            {"heading_tol_deg", rad_to_deg(c.heading_tol_rad)},
            {"vehicle", c.vehicle},
            {"collision", c.collision}};
}

void from_json(const json& j, OmplPlannerConfig& c) {
  detail::ConfigReader r(j, "OmplPlannerConfig");
  std::string algorithm = to_string(c.algorithm);
  r.read("algorithm", algorithm);
  try {
    c.algorithm = ompl_algorithm_from_string(algorithm);
  } catch (const Error& e) {
    throw Error("config key 'algorithm' (OmplPlannerConfig): " + std::string(e.what()).substr(12));
  }
  r.read("range_m", c.range_m);
  r.read("simplify", c.simplify);
  r.read("motion_check_step_m", c.motion_check_step_m);
  r.read("bounds_margin_m", c.bounds_margin_m);
  r.read("position_tol_m", c.position_tol_m);
  r.read_deg("heading_tol_deg", c.heading_tol_rad);
  r.read_object("vehicle", c.vehicle);
  r.read_object("collision", c.collision);
  r.finish();
  c.validate();
}

void to_json(json& j, const PrimitiveSearchConfig& c) {
  j = json {{"xy_resolution_m", c.xy_resolution_m},
            {"yaw_resolution_deg", c.yaw_resolution_deg},
            {"move_repeat", c.move_repeat},
            {"step_cost", c.step_cost},
            {"reverse_factor", c.reverse_factor},
            {"switch_cost", c.switch_cost},
            {"heuristic_weight", c.heuristic_weight},
            {"heuristic_clearance_m", c.heuristic_clearance_m},
            {"heuristic_resolution_m", c.heuristic_resolution_m},
            {"max_expansions", c.max_expansions}};
}

void from_json(const json& j, PrimitiveSearchConfig& c) {
  detail::ConfigReader r(j, "PrimitiveSearchConfig");
  r.read("xy_resolution_m", c.xy_resolution_m);
  r.read("yaw_resolution_deg", c.yaw_resolution_deg);
  r.read("move_repeat", c.move_repeat);
  r.read("step_cost", c.step_cost);
  r.read("reverse_factor", c.reverse_factor);
  r.read("switch_cost", c.switch_cost);
  r.read("heuristic_weight", c.heuristic_weight);
  r.read("heuristic_clearance_m", c.heuristic_clearance_m);
  r.read("heuristic_resolution_m", c.heuristic_resolution_m);
  r.read("max_expansions", c.max_expansions);
  r.finish();
  c.validate();
}

}  // namespace parkbench

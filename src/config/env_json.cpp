// JSON form of the environment configs (conventions in config/config_json.hpp). The validate()
// functions called here belong to src/env.
#include "parkbench/config/config_json.hpp"

namespace parkbench {

using nlohmann::json;

void to_json(json& j, const RewardConfig& c) {
  j = json {{"goal", c.goal},
            {"collision", c.collision},
            {"out_of_bounds", c.out_of_bounds},
            {"direction_change", c.direction_change},
            {"idle", c.idle},
            {"time", c.time},
            {"charge_remaining_time", c.charge_remaining_time}};
}

void from_json(const json& j, RewardConfig& c) {
  detail::ConfigReader r(j, "RewardConfig");
  r.read("goal", c.goal);
  r.read("collision", c.collision);
  r.read("out_of_bounds", c.out_of_bounds);
  r.read("direction_change", c.direction_change);
  r.read("idle", c.idle);
  r.read("time", c.time);
  r.read("charge_remaining_time", c.charge_remaining_time);
  r.finish();
  c.validate();
}

void to_json(json& j, const ObservationConfig& c) {
  j = json {{"max_points", c.max_points},
            {"sensing_range_m", c.sensing_range_m},
            {"point_selection", c.selection == PointSelection::Sectors ? "sectors" : "nearest"}};
}

void from_json(const json& j, ObservationConfig& c) {
  detail::ConfigReader r(j, "ObservationConfig");
  r.read("max_points", c.max_points);
  r.read("sensing_range_m", c.sensing_range_m);
  std::string selection = c.selection == PointSelection::Sectors ? "sectors" : "nearest";
  r.read("point_selection", selection);
  if (selection == "sectors")
    c.selection = PointSelection::Sectors;
  else if (selection == "nearest")
    c.selection = PointSelection::Nearest;
  else
    throw Error("config key 'point_selection' (ObservationConfig): \"" + selection +
                "\" is not one of nearest, sectors");
  r.finish();
  c.validate();
}

void to_json(json& j, const EnvConfig& c) {
  j = json {{"vehicle", c.vehicle},
            {"actions", c.actions},
            {"reward", c.reward},
            {"observation", c.observation},
            {"collision", c.collision},
            {"goal_position_tol_m", c.goal_position_tol_m},
            {"goal_heading_tol_deg", rad_to_deg(c.goal_heading_tol_rad)},
            {"max_episode_steps", c.max_episode_steps},
            {"bounds_margin_m", c.bounds_margin_m}};
}

void from_json(const json& j, EnvConfig& c) {
  detail::ConfigReader r(j, "EnvConfig");
  r.read_object("vehicle", c.vehicle);
  r.read_object("actions", c.actions);
  r.read_object("reward", c.reward);
  r.read_object("observation", c.observation);
  r.read_object("collision", c.collision);
  r.read("goal_position_tol_m", c.goal_position_tol_m);
  r.read_deg("goal_heading_tol_deg", c.goal_heading_tol_rad);
  r.read("max_episode_steps", c.max_episode_steps);
  r.read("bounds_margin_m", c.bounds_margin_m);
  r.finish();
  c.validate();
}

}  // namespace parkbench

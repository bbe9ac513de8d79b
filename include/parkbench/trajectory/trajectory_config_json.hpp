#pragma once
// JSON form of the trajectory module's configs (conventions: parkbench/config/config_json.hpp):
// the keys of each struct's field table; a key left out keeps its default, an unknown key or a
// bad value throws parkbench::Error naming the key path ("tracker/kind"), and reading runs the
// struct's validate(). A TrackingOptions object:
//   {"smoother": {"margin_m": 0.05}, "limits": {"max_speed_mps": 1.5},
//    "trajectory": {"dt_s": 0.1}, "tracker": {"kind": "pure_pursuit"}}
#include <nlohmann/json.hpp>

#include "parkbench/trajectory/motion_limits.hpp"
#include "parkbench/trajectory/smoother.hpp"
#include "parkbench/trajectory/tracked_evaluation.hpp"
#include "parkbench/trajectory/tracker.hpp"
#include "parkbench/trajectory/trajectory.hpp"

namespace parkbench::trajectory {

void to_json(nlohmann::json& j, const SmootherConfig& value);
void from_json(const nlohmann::json& j, SmootherConfig& value);
void to_json(nlohmann::json& j, const MotionLimits& value);
void from_json(const nlohmann::json& j, MotionLimits& value);
void to_json(nlohmann::json& j, const TrajectoryConfig& value);
void from_json(const nlohmann::json& j, TrajectoryConfig& value);
void to_json(nlohmann::json& j, const TrackerConfig& value);
void from_json(const nlohmann::json& j, TrackerConfig& value);
void to_json(nlohmann::json& j, const TrackingOptions& value);
void from_json(const nlohmann::json& j, TrackingOptions& value);

}  // namespace parkbench::trajectory

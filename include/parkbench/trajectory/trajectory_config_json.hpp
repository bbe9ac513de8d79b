#pragma once
// JSON form of the trajectory module's configs (conventions: parkbench/io/json_file.hpp):
// the keys of each struct's field table; a key left out keeps its default, an unknown key or a
// bad value throws parkbench::Error naming the key path ("tracker/kind"), and reading runs the
// struct's validate(). A TrackingOptions object:
//   {"smoother": {"margin_m": 0.05}, "limits": {"max_speed_mps": 1.5},
//    "trajectory": {"dt_s": 0.1}, "tracker": {"kind": "pure_pursuit"}}
#include "parkbench/io/field_json.hpp"  // every struct below has a field table: generic JSON
#include "parkbench/trajectory/motion_limits.hpp"
#include "parkbench/trajectory/smoother.hpp"
#include "parkbench/trajectory/tracked_evaluation.hpp"
#include "parkbench/trajectory/tracker.hpp"
#include "parkbench/trajectory/trajectory.hpp"

#pragma once
// A parking scenario: start, target and obstacle contours, in one world frame.
#include <cstddef>
#include <string>
#include <vector>

#include "parkbench/core/pose.hpp"

namespace parkbench {

//! One obstacle contour as it appears in ParkBench: an open polyline (often only 2 nodes).
struct Polyline {
  std::vector<Point2> nodes;  //!< world frame [m]
};

//! A scenario in the world frame. Obstacles come in two forms: the polylines exactly as given,
//! and points interpolated along them (what the RL observation sees).
struct Scenario {
  std::string name;                     //!< e.g. the file stem "1712150592870565232"
  std::string source_path;              //!< file it was loaded from, empty if built in code
  Pose start{};                         //!< logged start pose of the rear axle
  Pose target{};                        //!< target parking pose of the rear axle
  std::vector<Polyline> obstacles;      //!< contours, far outliers removed
  std::vector<Point2> obstacle_points;  //!< interpolated, minus points inside the target footprint
  std::size_t dropped_outliers{0};      //!< obstacle nodes dropped as far outliers
};

//! Every obstacle point and polyline node is finite, each checked on its own (a bounding box of
//! them would not show a NaN: min and max pass over it).
inline bool obstacles_finite(const Scenario& s) {
  for (const Point2& p : s.obstacle_points)
    if (!is_finite(p)) return false;
  for (const Polyline& line : s.obstacles)
    for (const Point2& p : line.nodes)
      if (!is_finite(p)) return false;
  return true;
}

}  // namespace parkbench

#pragma once
// World: a scenario prepared for simulation (collision checker, point index, bounds), shared
// read-only by every env that uses it.
#include <memory>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/pose.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/env/bounds.hpp"
#include "parkbench/env/env_config.hpp"

namespace parkbench {

//! A scenario prepared for simulation: collision checker, point index and bounds, built once and
//! shared (read-only) by every env that uses it.
class World {
public:
  World(Scenario scenario, const EnvConfig& config);
  const Scenario& scenario() const { return scenario_; }
  const CollisionChecker& checker() const { return checker_; }
  const Bounds& bounds() const { return bounds_; }
  //! Writes the indices of the obstacle points within `range` of `p`, nearest first, at most
  //! `max_count` of them, into `out` (resized; no allocation once its capacity suffices).
  void nearest_points(const Point2& p, double range, int max_count, std::vector<int>& out) const;
  //! Writes, for each of `sectors` equal angular sectors around `center` (sector 0 starts at
  //! `heading_rad`, counter-clockwise), the index of the point nearest to `center` among those
  //! within `range` of `p`, in sector order, skipping empty sectors. Ties: the smaller index.
  void sector_points(const Point2& p, const Point2& center, double heading_rad, double range,
                     int sectors, std::vector<int>& out) const;

private:
  Scenario scenario_;
  CollisionChecker checker_;
  Bounds bounds_;
  struct PointGrid;
  std::shared_ptr<const PointGrid> grid_;
};

using WorldSet = std::vector<std::shared_ptr<const World>>;
WorldSet make_worlds(const std::vector<Scenario>& scenarios, const EnvConfig& config);

}  // namespace parkbench

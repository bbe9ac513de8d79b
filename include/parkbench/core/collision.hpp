#pragma once
// Footprint-vs-obstacle collision checks behind a uniform-grid index. Header-only: the
// implementation is detail/collision_impl.hpp; the Boost.Geometry reference answer is
// core/collision_brute_force.hpp, so that checking collisions does not parse Boost.Geometry.
#include <cstddef>
#include <memory>
#include <vector>

#include "parkbench/core/collision_config.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/core/scenario.hpp"

namespace parkbench {

//! Does the 8-vertex footprint at a pose touch any obstacle? Exact polygon-vs-segment tests on
//! the scenario's polylines plus point-in-polygon on its obstacle points; only obstacles in grid
//! cells near the pose are examined. Immutable after construction, so safe to share across threads.
class CollisionChecker {
public:
  CollisionChecker(const Scenario& scenario, const VehicleParams& vehicle,
                   const CollisionConfig& config = {});
  CollisionChecker(const std::vector<Polyline>& polylines, const std::vector<Point2>& points,
                   const VehicleParams& vehicle, const CollisionConfig& config = {});
  ~CollisionChecker();
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;

  //! Hot path: no allocation, never throws. A non-finite pose counts as a collision.
  bool collides(const Pose& pose) const noexcept;
  //! Reference answer: tests every segment and point with Boost.Geometry, no index. Defined in
  //! core/collision_brute_force.hpp: include that to call it.
  inline bool collides_brute_force(const Pose& pose) const;

  const Footprint& footprint() const;
  std::size_t num_segments() const;
  std::size_t num_points() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace parkbench

#include "parkbench/core/detail/collision_impl.hpp"

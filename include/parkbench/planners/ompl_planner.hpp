#pragma once
// OMPL's sampling planners (RRT-Connect, RRT*, BIT*) on our scenes, as baselines judged exactly
// like every other planner: a Reeds-Shepp state space at the vehicle's minimum turning radius,
// our collision checker, our goal test (0.2 m on the footprint centre, 3 deg) as a sampleable
// goal region, and a returned path made of exactly the poses that were collision-checked.
// OMPL is an optional dependency (CMake option PARKBENCH_WITH_OMPL, Debian's libompl-dev 1.5):
// this header never includes it, and without it make_ompl_planner() throws.
#include <memory>
#include <string>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/field_table.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/planners/planner.hpp"

namespace parkbench {

enum class OmplAlgorithm {
  RrtConnect,  //!< og::RRTConnect: stops at the first solution, then OMPL's path simplifier
  RrtStar,     //!< og::RRTstar: anytime, uses the whole budget
  BitStar,     //!< og::BITstar without pruning (pruning crashes OMPL 1.5.2 on these scenes)
};
inline constexpr config::Choice<OmplAlgorithm> kOmplAlgorithmNames[] = {
    {"rrtconnect", OmplAlgorithm::RrtConnect},
    {"rrtstar", OmplAlgorithm::RrtStar},
    {"bitstar", OmplAlgorithm::BitStar}};
//! Its name in kOmplAlgorithmNames.
const char* to_string(OmplAlgorithm algorithm);
//! Throws parkbench::Error naming the value and the known ones.
OmplAlgorithm ompl_algorithm_from_string(const std::string& name);

struct OmplPlannerConfig {
  OmplAlgorithm algorithm{OmplAlgorithm::RrtConnect};  //!< which OMPL planner
  //! RRT-Connect / RRT*: longest tree extension, in Reeds-Shepp length; 0 keeps OMPL's default
  //! (20 % of the state space's extent) [m].
  double range_m{0.0};
  //! RRT-Connect: run OMPL's PathSimplifier on the first solution in the remaining budget.
  bool simplify{true};
  //! Motion checks: poses along each Reeds-Shepp curve at most this far apart, by arc length.
  //! OMPL 1.5's own count goes by chord and heading, which checks a three-point turn between
  //! nearby poses only every metre or more [m].
  double motion_check_step_m{0.1};
  //! The sampled (x, y) box: start and target grown by this much on every side [m].
  double bounds_margin_m{10.0};
  double position_tol_m{0.2};               //!< goal test: footprint centre distance [m]
  double heading_tol_rad{deg_to_rad(3.0)};  //!< goal test: heading error [rad]
  VehicleParams vehicle{};                  //!< footprint and turning radius
  CollisionConfig collision{};              //!< collision checker settings

  //! Throws parkbench::Error naming the first bad field and its value.
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.choice("algorithm", self.algorithm, kOmplAlgorithmNames);
    v.field("range_m", self.range_m);
    v.field("simplify", self.simplify);
    v.field("motion_check_step_m", self.motion_check_step_m);
    v.field("bounds_margin_m", self.bounds_margin_m);
    v.field("position_tol_m", self.position_tol_m);
    v.angle("heading_tol_rad", self.heading_tol_rad);
    v.object("vehicle", self.vehicle);
    v.object("collision", self.collision);
  }

  void validate() const;
};

//! True when this build links OMPL.
bool ompl_available();

//! The planner "ompl_<algorithm>". Seeded per plan() call from PlanOptions::seed and the
//! scenario's name, so a case's samples do not depend on which thread plans it (the anytime
//! planners and the simplifier still stop on the wall clock). Throws parkbench::Error on a bad
//! config, and, in a build without OMPL, an error naming the CMake option PARKBENCH_WITH_OMPL.
std::unique_ptr<Planner> make_ompl_planner(const OmplPlannerConfig& config);

}  // namespace parkbench

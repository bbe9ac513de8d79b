#pragma once
// The goal shot (not in the paper): Hybrid A*'s analytic expansion, for the learned planner.
// From the car's state, a Reeds-Shepp path to the target is driven with the env's own
// primitives (steer at standstill to full lock or straight, then hold the steering) and
// simulated by the env's rules; the first candidate that reaches the goal without a crash wins.
// Executed this way the path is a plain sequence of primitive steps, so it is judged exactly
// like the policy's own steps.
#include <optional>
#include <string>
#include <vector>

#include "parkbench/core/actions.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/planners/hybrid_astar.hpp"

namespace parkbench {

struct GoalShotConfig {
  double radius_m{12.0};  //!< tried only within this geometric-centre distance of the target [m]
  //! Reeds-Shepp candidates simulated per try, fewest direction changes first, then shortest.
  int candidates{8};
  //! Turning radii tried: full lock, then each a standstill steering step less (1: full lock
  //! only; a wider arc fits where full lock hits the slot's corner).
  int steer_levels{1};
  //! Candidates adding more direction changes are not tried (the policy may do better).
  int max_pivots{1};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("radius_m", self.radius_m);
    v.field("candidates", self.candidates);
    v.field("steer_levels", self.steer_levels);
    v.field("max_pivots", self.max_pivots);
  }
  void validate() const;  //!< throws parkbench::Error naming the field
};

//! The primitives a shot drives with, found in an action set by what they do.
struct ShotPrimitives {
  int forward{-1};             //!< moves forward, keeps the steering
  int reverse{-1};             //!< moves backward, keeps the steering
  int steer_left{-1};          //!< standstill, steering up
  int steer_right{-1};         //!< standstill, steering down
  double step_m{0.0};          //!< distance of one forward or reverse step [m]
  double steer_step_rad{0.0};  //!< steering change of one standstill step [rad]
};

//! The four primitives of a shot; std::nullopt when the set lacks one (then no shot is possible).
std::optional<ShotPrimitives> find_shot_primitives(const ActionSet& actions);
//! The same for a planner that needs them: throws parkbench::Error naming `owner` (the config
//! whose goal shot is on) when the set lacks one.
ShotPrimitives require_shot_primitives(const ActionSet& actions, const std::string& owner);

//! The primitive steps that drive `path` (arcs at steering +-`arc_steer_rad`) from steering
//! `steer_rad`: before each segment the steering goes to +arc_steer_rad (L), -arc_steer_rad (R)
//! or straight (S) at standstill, then round(|length| / step) steps hold it (at least one).
//! Clears `out` first.
void shot_actions(const rs::Path& path, double arc_steer_rad, double steer_rad,
                  const ShotPrimitives& primitives, const VehicleParams& vehicle,
                  std::vector<int>& out);

//! Direction changes a path adds when driven after motion sign `last_direction` (0: none yet).
int shot_pivots(const rs::Path& path, int last_direction);

//! Tries a shot from `env`'s current state to its target. True when a candidate reaches the
//! goal without a collision or leaving the bounds; `out` then holds its primitive steps up to
//! the one that reaches the goal. False (and `out` unspecified) when the car is farther than
//! config.radius_m or no candidate succeeds. Leaves the env alone.
bool goal_shot(const ParkingEnv& env, const ShotPrimitives& primitives,
               const GoalShotConfig& config, std::vector<int>& out);
//! The same from state `from`, simulated in `env` (e.g. an env of the same scene with a larger
//! collision margin, so that the shot keeps its distance from obstacles it may not see exactly).
bool goal_shot(const ParkingEnv& env, const LookaheadState& from, const ShotPrimitives& primitives,
               const GoalShotConfig& config, std::vector<int>& out);

//! Hybrid A*'s analytic expansion itself, for a planner that may end its path on exact curves:
//! the Reeds-Shepp paths from state `from` to `target` at the car's tightest turn that add at
//! most `max_pivots` direction changes (shot_pivots), cheapest first by Hybrid A*'s path cost
//! under `costs`, the first whose poses (costs.path_step_m apart) are all free in `checker`.
//! std::nullopt when none is.
std::optional<rs::Path> exact_goal_shot(const LookaheadState& from, const Pose& target,
                                        const VehicleParams& vehicle, int max_pivots,
                                        const HybridAStarConfig& costs,
                                        const CollisionChecker& checker);
//! Appends the exact shot's poses to `path`, which ends where the shot starts: the curves at the
//! car's tightest turn, costs.path_step_m apart (the spacing exact_goal_shot checked).
void append_exact_shot(std::vector<PathPoint>& path, const rs::Path& curves,
                       const VehicleParams& vehicle, const HybridAStarConfig& costs);
//! Ends `path` on `target` exactly: the exact shot (exact_goal_shot) from the latest of its
//! poses within `back_m` of its end that has one replaces the rest. For a path that reaches the
//! goal tolerance off the target, where a tracker's centimetres fall outside. False, `path`
//! unchanged, where no pose within back_m has a shot or the path ends on the target already.
bool finish_on_target(std::vector<PathPoint>& path, const Pose& target, double back_m,
                      const VehicleParams& vehicle, int max_pivots, const HybridAStarConfig& costs,
                      const CollisionChecker& checker);

}  // namespace parkbench

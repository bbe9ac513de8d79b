#pragma once
// Robustness protocol: the planner sees a perturbed copy of a scenario (a shifted start pose,
// noisy or thinned obstacle points, as an imperfect perception would deliver them), and its
// path is judged in the true scene from that same start.
#include <cstdint>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/core/vehicle.hpp"

namespace parkbench::score {

struct Perturbation {
  double start_position_m{0.0};     //!< start x and y each shifted uniformly in +-this [m]
  double start_heading_deg{0.0};    //!< start heading shifted uniformly in +-this [deg]
  double point_noise_sigma_m{0.0};  //!< Gaussian noise on x and y of every perceived point [m]
  double keep_fraction{1.0};        //!< each perceived point kept with this probability
  std::uint64_t seed{0};            //!< with the case index, fixes every draw
  bool shifts_start() const { return start_position_m > 0.0 || start_heading_deg > 0.0; }
  bool changes_points() const { return point_noise_sigma_m > 0.0 || keep_fraction < 1.0; }
  bool active() const { return shifts_start() || changes_points(); }
  void validate() const;
};

struct PerturbedCase {
  Scenario truth;          //!< the real scene with the (shifted) start: what success is judged in
  Scenario perceived;      //!< what the planner is given
  int start_draws{0};      //!< start poses drawn until one was collision-free (0: start unchanged)
  bool start_kept{false};  //!< no collision-free shifted start found: the logged one is used
};

//! Draws case `case_index`'s perturbation. The shifted start is redrawn (up to 100 times) until
//! the footprint is clear in the true scene. Perceived points: each kept with keep_fraction,
//! then moved by N(0, sigma^2) per axis; points that land inside the target footprint are
//! dropped, as the loader drops them. With changed points the perceived scene has no polylines:
//! a sensor delivers points, not contours.
PerturbedCase perturb(const Scenario& scenario, const Perturbation& perturbation,
                      std::uint64_t case_index, const VehicleParams& vehicle = {},
                      const CollisionConfig& collision = {});
//! The same with the true scene's checker already built (its footprint is the vehicle's).
PerturbedCase perturb(const Scenario& scenario, const Perturbation& perturbation,
                      std::uint64_t case_index, const CollisionChecker& truth);

}  // namespace parkbench::score

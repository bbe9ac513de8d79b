#include "parkbench/classic_control/cartpole.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "episode_steps.hpp"
#include "parkbench/core/detail/require.hpp"

namespace parkbench::classic_control {

void CartPoleConfig::validate() const {
  detail::require(max_episode_steps > 0, "CartPoleConfig", "max_episode_steps", max_episode_steps,
                  "must be > 0");
}

CartPole::CartPole(const CartPoleConfig& config) : config_(config) { config_.validate(); }

ObservationSpace CartPole::observation_space() const {
  ObservationSpace space;
  space.ego_dim = 4;
  space.max_points = 0;
  space.low = -std::numeric_limits<float>::max();  // Gymnasium's Box bound of the velocities
  space.high = std::numeric_limits<float>::max();
  return space;
}

// The equations of gymnasium's CartPoleEnv.step, term for term and in its order of operations,
// so that the doubles agree (Florian 2007, "Correct equations for the dynamics of the cart-pole
// system", with Gymnasium's sign conventions).
CartPole::State CartPole::dynamics(const State& s, int action) {
  constexpr double total_mass = kMassPole + kMassCart;
  constexpr double polemass_length = kMassPole * kHalfLength;
  const double x = s[0], x_dot = s[1], theta = s[2], theta_dot = s[3];
  const double force = action == 1 ? kForceMag : -kForceMag;
  const double costheta = std::cos(theta);
  const double sintheta = std::sin(theta);
  const double temp = (force + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass;
  const double thetaacc =
      (kGravity * sintheta - costheta * temp) /
      (kHalfLength * (4.0 / 3.0 - kMassPole * (costheta * costheta) / total_mass));
  const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
  // kinematics_integrator = "euler": positions advance with the old velocities.
  return {x + kTau * x_dot, x_dot + kTau * xacc, theta + kTau * theta_dot,
          theta_dot + kTau * thetaacc};
}

void CartPole::observe(Observation& observation) const {
  observation.ego.resize(4);
  for (std::size_t i = 0; i < 4; ++i) observation.ego[i] = static_cast<float>(state_[i]);
  observation.points.clear();
  observation.mask.clear();
}

void CartPole::set_state(const State& state) {
  state_ = state;
  steps_ = 0;
}

void CartPole::reset(std::optional<std::uint64_t> seed, const ResetOptions& /*options*/,
                     StepResult& out) {
  if (seed) rng_.reseed(*seed);
  for (double& v : state_) v = rng_.uniform(-0.05, 0.05);
  steps_ = 0;
  observe(out.observation);
  start_episode(out);
}

void CartPole::step(const int* action, StepResult& out) {
  const int a = std::clamp(action[0], 0, 1);
  state_ = dynamics(state_, a);
  ++steps_;
  const double x = state_[0], theta = state_[2];
  const bool fell =
      x < -kXThreshold || x > kXThreshold || theta < -kThetaThreshold || theta > kThetaThreshold;
  // +1 every step, the terminating one included. The pole fell or the cart left the track: a
  // failure, reported as leaving the bounds.
  finish_step(out, fell, 1.0, steps_, config_.max_episode_steps, Outcome::OutOfBounds);
  observe(out.observation);
}

}  // namespace parkbench::classic_control

#include "parkbench/classic_control/acrobot.hpp"

#include <algorithm>
#include <cmath>

#include "episode_steps.hpp"
#include "parkbench/core/detail/require.hpp"

namespace parkbench::classic_control {

void AcrobotConfig::validate() const {
  detail::require(max_episode_steps > 0, "AcrobotConfig", "max_episode_steps", max_episode_steps,
                  "must be > 0");
}

Acrobot::Acrobot(const AcrobotConfig& config) : config_(config) { config_.validate(); }

ObservationSpace Acrobot::observation_space() const {
  ObservationSpace space;
  space.ego_dim = 6;
  space.max_points = 0;
  space.low = static_cast<float>(-kMaxVel2);  // the widest of the Box's bounds
  space.high = static_cast<float>(kMaxVel2);
  return space;
}

namespace {
//! Gymnasium's wrap(): shifts x by whole periods into [m, M].
double wrap(double x, double m, double M) {
  const double diff = M - m;
  while (x > M) x = x - diff;
  while (x < m) x = x + diff;
  return x;
}
}  // namespace

// gymnasium AcrobotEnv._dsdt with book_or_nips = "book", in its order of operations.
Acrobot::State Acrobot::derivatives(const State& s, double a) {
  constexpr double m1 = kLinkMass1, m2 = kLinkMass2, l1 = kLinkLength1;
  constexpr double lc1 = kLinkCom1, lc2 = kLinkCom2, I1 = kLinkMoi, I2 = kLinkMoi, g = kGravity;
  const double theta1 = s[0], theta2 = s[1], dtheta1 = s[2], dtheta2 = s[3];
  const double d1 =
      m1 * (lc1 * lc1) + m2 * ((l1 * l1) + (lc2 * lc2) + 2 * l1 * lc2 * std::cos(theta2)) + I1 + I2;
  const double d2 = m2 * ((lc2 * lc2) + l1 * lc2 * std::cos(theta2)) + I2;
  const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - kPi / 2.0);
  const double phi1 = -m2 * l1 * lc2 * (dtheta2 * dtheta2) * std::sin(theta2) -
                      2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * std::sin(theta2) +
                      (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - kPi / 2) + phi2;
  // The book's (and the Java implementation's) equation; the NIPS paper's lacks the
  // m2 l1 lc2 dtheta1^2 sin(theta2) term.
  const double ddtheta2 =
      (a + d2 / d1 * phi1 - m2 * l1 * lc2 * (dtheta1 * dtheta1) * std::sin(theta2) - phi2) /
      (m2 * (lc2 * lc2) + I2 - (d2 * d2) / d1);
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  return {dtheta1, dtheta2, ddtheta1, ddtheta2};
}

// Gymnasium's rk4(derivs, s, [0, dt]): one classical Runge-Kutta step (the torque is constant
// over it).
Acrobot::State Acrobot::dynamics(const State& s, int action) {
  constexpr double kTorque[3] = {-1.0, 0.0, 1.0};
  const double torque = kTorque[std::clamp(action, 0, 2)];
  auto add = [](const State& y, double h, const State& k) {
    return State{y[0] + h * k[0], y[1] + h * k[1], y[2] + h * k[2], y[3] + h * k[3]};
  };
  constexpr double dt = kDt, dt2 = kDt / 2.0;
  const State k1 = derivatives(s, torque);
  const State k2 = derivatives(add(s, dt2, k1), torque);
  const State k3 = derivatives(add(s, dt2, k2), torque);
  const State k4 = derivatives(add(s, dt, k3), torque);
  State ns;
  for (std::size_t i = 0; i < 4; ++i)
    ns[i] = s[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  ns[0] = wrap(ns[0], -kPi, kPi);
  ns[1] = wrap(ns[1], -kPi, kPi);
  ns[2] = std::min(std::max(ns[2], -kMaxVel1), kMaxVel1);
  ns[3] = std::min(std::max(ns[3], -kMaxVel2), kMaxVel2);
  return ns;
}

bool Acrobot::terminal(const State& s) { return -std::cos(s[0]) - std::cos(s[1] + s[0]) > 1.0; }

void Acrobot::observe(Observation& observation) const {
  const State& s = state_;
  observation.ego.resize(6);
  observation.ego[0] = static_cast<float>(std::cos(s[0]));
  observation.ego[1] = static_cast<float>(std::sin(s[0]));
  observation.ego[2] = static_cast<float>(std::cos(s[1]));
  observation.ego[3] = static_cast<float>(std::sin(s[1]));
  observation.ego[4] = static_cast<float>(s[2]);
  observation.ego[5] = static_cast<float>(s[3]);
  observation.points.clear();
  observation.mask.clear();
}

void Acrobot::set_state(const State& state) {
  state_ = state;
  steps_ = 0;
}

void Acrobot::reset(std::optional<std::uint64_t> seed, const ResetOptions& /*options*/,
                    StepResult& out) {
  if (seed) rng_.reseed(*seed);
  // Gymnasium draws in double and stores the state as float32.
  for (double& v : state_) v = static_cast<double>(static_cast<float>(rng_.uniform(-0.1, 0.1)));
  steps_ = 0;
  observe(out.observation);
  start_episode(out);
}

void Acrobot::step(const int* action, StepResult& out) {
  state_ = dynamics(state_, action[0]);
  ++steps_;
  const bool swung_up = terminal(state_);
  finish_step(out, swung_up, swung_up ? 0.0 : -1.0, steps_, config_.max_episode_steps,
              Outcome::Goal);
  observe(out.observation);
}

}  // namespace parkbench::classic_control

#pragma once
// Gymnasium's CartPole-v1 (gymnasium/envs/classic_control/cartpole.py, after Barto, Sutton and
// Anderson 1983) as a parkbench Environment: the same dynamics (explicit Euler, tau = 0.02 s),
// observation (x, x_dot, theta, theta_dot as float32), reward (+1 every step, the terminating
// one included), termination (|x| > 2.4 m or |theta| > 12 deg) and truncation (500 steps, the
// TimeLimit that gymnasium.make adds). Its role is a yardstick for our PPO against published
// Stable-Baselines3 results (docs/ppo_check.md), not parking.
//
// Only the start-state draw differs from Gymnasium: uniform in (-0.05, 0.05)^4 as there, but from
// parkbench's Rng, so the same seed does not give Gymnasium's numbers.
#include <array>
#include <cstdint>

#include "parkbench/core/rng.hpp"
#include "parkbench/env/environment.hpp"

namespace parkbench::classic_control {

struct CartPoleConfig {
  int max_episode_steps{500};  //!< truncation [steps] (CartPole-v1: 500)
  //! Throws parkbench::Error naming the field and value.
  void validate() const;
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("max_episode_steps", self.max_episode_steps);
  }
};

class CartPole final : public Environment {
public:
  static constexpr double kGravity = 9.8;     //!< [m/s^2]
  static constexpr double kMassCart = 1.0;    //!< [kg]
  static constexpr double kMassPole = 0.1;    //!< [kg]
  static constexpr double kHalfLength = 0.5;  //!< half the pole's length [m]
  static constexpr double kForceMag = 10.0;   //!< [N]
  static constexpr double kTau = 0.02;        //!< time step [s]
  static constexpr double kXThreshold = 2.4;  //!< [m]
  //! 12 degrees, written as Gymnasium does (12 * 2 * pi / 360) so the double is the same.
  static constexpr double kThetaThreshold = 12 * 2 * 3.141592653589793 / 360;  //!< [rad]

  //! State (x [m], x_dot [m/s], theta [rad], theta_dot [rad/s]), double as Gymnasium keeps it.
  using State = std::array<double, 4>;

  explicit CartPole(const CartPoleConfig& config = {});

  //! ego_dim 4, no points (max_points 0); the observation is unbounded in x_dot, theta_dot.
  ObservationSpace observation_space() const override;
  ActionSpace action_space() const override { return {1, 2}; }  //!< 0: push left, 1: right
  void reset(std::optional<std::uint64_t> seed, const ResetOptions& options,
             StepResult& out) override;
  void step(const int* action, StepResult& out) override;
  using Environment::reset;
  using Environment::step;

  const State& state() const { return state_; }
  //! Sets the state and restarts the episode's step count (for tests and reference runs).
  void set_state(const State& state);
  //! One Euler step of the equations of motion with `action` (0 or 1); pure.
  static State dynamics(const State& state, int action);

private:
  void observe(Observation& observation) const;

  CartPoleConfig config_;
  Rng rng_;
  State state_{};
  int steps_{0};
};

}  // namespace parkbench::classic_control

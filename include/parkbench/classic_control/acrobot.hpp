#pragma once
// Gymnasium's Acrobot-v1 (gymnasium/envs/classic_control/acrobot.py, after Sutton 1996 and
// Sutton and Barto's book) as a parkbench Environment: the book's equations of motion (the
// default book_or_nips = "book"), one fourth-order Runge-Kutta step of dt = 0.2 s per action,
// the angles wrapped to [-pi, pi] and the velocities clipped to 4 pi and 9 pi rad/s afterwards;
// observation (cos t1, sin t1, cos t2, sin t2, t1_dot, t2_dot) as float32; reward -1 per step
// and 0 on the step that reaches the goal (-cos t1 - cos(t1 + t2) > 1, termination);
// truncation at 500 steps. No torque noise (Gymnasium's default 0).
//
// As Gymnasium, the start state is drawn uniformly in (-0.1, 0.1)^4 and rounded to float32;
// the draw comes from parkbench's Rng, so a seed does not give Gymnasium's numbers.
#include <array>
#include <cstdint>

#include "parkbench/core/rng.hpp"
#include "parkbench/env/environment.hpp"

namespace parkbench::classic_control {

struct AcrobotConfig {
  int max_episode_steps{500};  //!< truncation [steps] (Acrobot-v1: 500)
  //! Throws parkbench::Error naming the field and value.
  void validate() const;
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("max_episode_steps", self.max_episode_steps);
  }
};

class Acrobot final : public Environment {
public:
  static constexpr double kPi = 3.141592653589793;
  static constexpr double kDt = 0.2;           //!< time per action [s]
  static constexpr double kLinkLength1 = 1.0;  //!< [m]
  static constexpr double kLinkMass1 = 1.0;    //!< [kg]
  static constexpr double kLinkMass2 = 1.0;    //!< [kg]
  static constexpr double kLinkCom1 = 0.5;     //!< centre of mass of link 1 [m]
  static constexpr double kLinkCom2 = 0.5;     //!< centre of mass of link 2 [m]
  static constexpr double kLinkMoi = 1.0;      //!< moment of inertia of both links [kg m^2]
  static constexpr double kGravity = 9.8;      //!< [m/s^2]
  static constexpr double kMaxVel1 = 4 * kPi;  //!< [rad/s]
  static constexpr double kMaxVel2 = 9 * kPi;  //!< [rad/s]

  //! State (theta1, theta2 [rad], theta1_dot, theta2_dot [rad/s]); theta1 = 0 hangs down,
  //! theta2 is relative to link 1.
  using State = std::array<double, 4>;

  explicit Acrobot(const AcrobotConfig& config = {});

  ObservationSpace observation_space() const override;          //!< ego_dim 6, no points
  ActionSpace action_space() const override { return {1, 3}; }  //!< torque -1, 0, +1 [N m]
  void reset(std::optional<std::uint64_t> seed, const ResetOptions& options,
             StepResult& out) override;
  void step(const int* action, StepResult& out) override;
  using Environment::reset;
  using Environment::step;

  const State& state() const { return state_; }
  //! Sets the state and restarts the episode's step count (for tests and reference runs).
  void set_state(const State& state);
  //! The state after one action (rk4 over dt, wrap, clip); pure.
  static State dynamics(const State& state, int action);
  //! d(state)/dt under `torque` (the book's equations).
  static State derivatives(const State& state, double torque);
  //! The goal test: the free end is more than one link length above the pivot.
  static bool terminal(const State& state);

private:
  void observe(Observation& observation) const;

  AcrobotConfig config_;
  Rng rng_;
  State state_{};
  int steps_{0};
};

}  // namespace parkbench::classic_control

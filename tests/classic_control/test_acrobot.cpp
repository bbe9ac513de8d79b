// Acrobot-v1 against Gymnasium's published equations (the book's dynamics, one rk4 step of
// 0.2 s, wrapping and velocity bounds): trajectories computed with Gymnasium's step()
// transcribed in Python (float64, tests/classic_control/reference_trajectories.py), the goal test,
// reward, truncation, spaces and seeding.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/classic_control/acrobot.hpp"
#include "parkbench/core/error.hpp"

using namespace parkbench;
using namespace parkbench::classic_control;

namespace {
void check_state(const Acrobot::State& s, const Acrobot::State& expected, double margin) {
  for (std::size_t i = 0; i < 4; ++i) {
    INFO("component " << i);
    CHECK(s[i] == Approx(expected[i]).margin(margin));
  }
}
}  // namespace

TEST_CASE("Acrobot: derivatives at rest by hand", "[classic][acrobot]") {
  // Hanging straight down at rest: both phi terms are m g cos(-pi/2) ~ 0, so with no torque
  // nothing accelerates; a torque tau gives ddtheta2 = tau / (m2 lc2^2 + I2 - d2^2 / d1) with
  // d1 = 0.25 + (1 + 0.25 + 1) + 2 = 4.5 and d2 = (0.25 + 0.5) + 1 = 1.75:
  // 1 / (1.25 - 1.75^2 / 4.5) = 1 / 0.56944.. = 1.7560976; ddtheta1 = -d2 ddtheta2 / d1.
  const Acrobot::State rest = Acrobot::derivatives({0.0, 0.0, 0.0, 0.0}, 0.0);
  for (double v : rest) CHECK(std::abs(v) < 1e-14);
  const Acrobot::State pushed = Acrobot::derivatives({0.0, 0.0, 0.0, 0.0}, 1.0);
  CHECK(pushed[0] == 0.0);
  CHECK(pushed[1] == 0.0);
  CHECK(pushed[3] == Approx(1.0 / (1.25 - 1.75 * 1.75 / 4.5)).epsilon(1e-12));
  CHECK(pushed[2] == Approx(-1.75 * pushed[3] / 4.5).epsilon(1e-12));
}

TEST_CASE("Acrobot: 40-step reference trajectory", "[classic][acrobot]") {
  // Start (0.05, -0.03, 0.02, 0.01), action at step t (1-based) = t % 3.
  Acrobot::State s{0.05, -0.03, 0.02, 0.01};
  for (int t = 1; t <= 40; ++t) {
    s = Acrobot::dynamics(s, t % 3);
    if (t == 1)
      check_state(
          s,
          {0.04722774383341854, -0.02025946833616004, -0.046780434736391846, 0.08517331950487741},
          1e-14);
    if (t == 20)
      check_state(
          s,
          {0.03924048266010377, -0.010950812956412696, -0.007637767140526941, 0.013484709617747004},
          1e-12);
  }
  check_state(
      s, {-0.02832020830396241, 0.029143680591083687, 0.11773951735058179, -0.37614283310133767},
      1e-12);
}

TEST_CASE("Acrobot: swinging up ends at the goal with reward 0", "[classic][acrobot]") {
  // Bang-bang on the elbow's velocity (+1 if theta2_dot >= 0, else -1) from rest reaches the
  // goal height at step 73 (reference_trajectories.py).
  Acrobot env;
  env.reset(0);
  env.set_state({0.0, 0.0, 0.0, 0.0});
  StepResult r;
  int t = 0;
  double total = 0.0;
  do {
    ++t;
    const int action = env.state()[3] >= 0.0 ? 2 : 0;
    env.step(&action, r);
    total += r.reward;
    if (!r.terminated) CHECK(r.reward == -1.0);
  } while (!r.terminated && !r.truncated);
  CHECK(t == 73);
  CHECK(r.terminated);
  CHECK(r.reward == 0.0);
  CHECK(total == -72.0);
  CHECK(r.info.outcome == Outcome::Goal);
  check_state(env.state(),
              {-1.8188137670543634, -1.345566712512808, -1.5034264341790928, 3.9342329437236354},
              1e-9);
  const Acrobot::State& s = env.state();
  CHECK(-std::cos(s[0]) - std::cos(s[0] + s[1]) > 1.0);
  REQUIRE(r.observation.ego.size() == 6);
  CHECK(r.observation.ego[0] == static_cast<float>(std::cos(s[0])));
  CHECK(r.observation.ego[1] == static_cast<float>(std::sin(s[0])));
  CHECK(r.observation.ego[2] == static_cast<float>(std::cos(s[1])));
  CHECK(r.observation.ego[3] == static_cast<float>(std::sin(s[1])));
  CHECK(r.observation.ego[4] == static_cast<float>(s[2]));
  CHECK(r.observation.ego[5] == static_cast<float>(s[3]));
}

TEST_CASE("Acrobot: goal test, wrapping and velocity bounds", "[classic][acrobot]") {
  CHECK(Acrobot::terminal({Acrobot::kPi, 0.0, 0.0, 0.0}));            // straight up: height 2 > 1
  CHECK_FALSE(Acrobot::terminal({0.0, 0.0, 0.0, 0.0}));               // straight down: height -2
  CHECK_FALSE(Acrobot::terminal({Acrobot::kPi / 2, 0.0, 0.0, 0.0}));  // horizontal: 0
  // Huge velocities are clipped to 4 pi and 9 pi after the step; angles stay in [-pi, pi].
  const Acrobot::State s = Acrobot::dynamics({3.0, -3.0, 100.0, -100.0}, 1);
  // (reference_trajectories.py: 0.1646368.., -2.4466729.., -4 pi, 9 pi).
  CHECK(s[2] == -Acrobot::kMaxVel1);
  CHECK(s[3] == Acrobot::kMaxVel2);
  CHECK(s[0] == Approx(0.16463685464903932).margin(1e-12));
  CHECK(s[1] == Approx(-2.4466729748290916).margin(1e-12));
  CHECK(std::abs(s[0]) <= Acrobot::kPi);
  CHECK(std::abs(s[1]) <= Acrobot::kPi);
}

TEST_CASE("Acrobot: truncation, spaces and seeded resets", "[classic][acrobot]") {
  CHECK(AcrobotConfig{}.max_episode_steps == 500);
  Acrobot env;  // hanging still with no torque never reaches the goal: truncated at 500
  StepResult r = env.reset(3);
  for (float v : r.observation.ego) CHECK(std::isfinite(v));
  env.set_state({0.0, 0.0, 0.0, 0.0});
  int t = 0;
  const int none = 1;
  do {
    ++t;
    env.step(&none, r);
  } while (!r.terminated && !r.truncated);
  CHECK(t == 500);
  CHECK(r.truncated);
  CHECK(r.info.outcome == Outcome::Truncated);
  CHECK(env.action_space().choices == 3);
  CHECK(env.observation_space().ego_dim == 6);
  CHECK(env.observation_space().max_points == 0);
  env.reset(9);
  const Acrobot::State a = env.state();
  for (double v : a) {
    CHECK(std::abs(v) < 0.1);
    CHECK(v == static_cast<double>(static_cast<float>(v)));  // stored as float32, as Gymnasium
  }
  env.reset(9);
  CHECK(env.state() == a);
  AcrobotConfig bad;
  bad.max_episode_steps = -2;
  REQUIRE_THROWS_WITH(Acrobot(bad), Catch::Contains("AcrobotConfig.max_episode_steps = -2"));
}

// CartPole-v1 against Gymnasium's published equations: one step worked out by hand, a 30-step
// trajectory and its termination step computed with Gymnasium's step() transcribed in Python
// (float64, tests/classic_control/reference_trajectories.py), reward, truncation, spaces and
// seeding.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/classic_control/cartpole.hpp"
#include "parkbench/core/error.hpp"

using namespace parkbench;
using namespace parkbench::classic_control;

TEST_CASE("CartPole: one step by hand", "[classic][cartpole]") {
  // From rest with the push to the right (F = +10 N):
  //   temp = F / (m_c + m_p) = 10 / 1.1
  //   theta_acc = (g sin 0 - cos 0 * temp) / (l (4/3 - m_p cos^2 0 / 1.1)) = -temp / (0.5
  //   * 1.2424..)
  //             = -14.6341463...
  //   x_acc = temp - m_p l theta_acc cos 0 / 1.1 = 9.7560975...
  // Euler with tau = 0.02: x and theta keep their old (zero) velocities' values.
  const CartPole::State s = CartPole::dynamics({0.0, 0.0, 0.0, 0.0}, 1);
  CHECK(s[0] == 0.0);
  CHECK(s[1] == Approx(0.02 * 9.7560975609756).epsilon(1e-12));
  CHECK(s[2] == 0.0);
  CHECK(s[3] == Approx(-0.02 * 14.634146341463415).epsilon(1e-12));
  // Python's float64 result of the same expression (reference_trajectories.py).
  CHECK(s[1] == Approx(0.1951219512195122).margin(1e-15));
  CHECK(s[3] == Approx(-0.2926829268292683).margin(1e-15));
  // Pushing left mirrors it.
  const CartPole::State m = CartPole::dynamics({0.0, 0.0, 0.0, 0.0}, 0);
  CHECK(m[1] == -s[1]);
  CHECK(m[3] == -s[3]);
}

TEST_CASE("CartPole: 30-step reference trajectory", "[classic][cartpole]") {
  // Start (0.01, -0.02, 0.03, -0.04), action at step t (1-based) = (t / 3) % 2.
  CartPole::State s{0.01, -0.02, 0.03, -0.04};
  for (int t = 1; t <= 30; ++t) {
    s = CartPole::dynamics(s, (t / 3) % 2);
    if (t == 10) {
      CHECK(s[0] == Approx(-0.02182010588686243).margin(1e-13));
      CHECK(s[1] == Approx(-0.026523007103679386).margin(1e-13));
      CHECK(s[2] == Approx(0.07411595669586275).margin(1e-13));
      CHECK(s[3] == Approx(0.1041816750686555).margin(1e-13));
    }
    if (t == 20) {
      CHECK(s[0] == Approx(-0.03989406534413659).margin(1e-13));
      CHECK(s[1] == Approx(-0.42981794268177287).margin(1e-13));
      CHECK(s[2] == Approx(0.13616959675381315).margin(1e-13));
      CHECK(s[3] == Approx(0.9851065424123469).margin(1e-13));
    }
  }
  CHECK(s[0] == Approx(-0.06952790849728208).margin(1e-12));
  CHECK(s[1] == Approx(-0.06716142008143797).margin(1e-12));
  CHECK(s[2] == Approx(0.2957604582065701).margin(1e-12));
  CHECK(s[3] == Approx(1.042584829145024).margin(1e-12));
}

TEST_CASE("CartPole: reward, termination, observation", "[classic][cartpole]") {
  CartPole env;
  env.reset(0);
  env.set_state({0.01, -0.02, 0.03, -0.04});
  StepResult r;
  int t = 0;
  do {
    ++t;
    const int action = (t / 3) % 2;
    env.step(&action, r);
    CHECK(r.reward == 1.0);  // the terminating step included
  } while (!r.terminated && t < 100);
  // The pole passes 12 degrees at step 26 (reference_trajectories.py).
  CHECK(t == 26);
  CHECK(r.terminated);
  CHECK_FALSE(r.truncated);
  CHECK(r.info.outcome == Outcome::OutOfBounds);
  CHECK(r.info.steps == 26);
  CHECK(env.state()[2] == Approx(0.21707906837182192).margin(1e-13));
  CHECK(env.state()[2] > CartPole::kThetaThreshold);
  REQUIRE(r.observation.ego.size() == 4);
  for (std::size_t i = 0; i < 4; ++i)
    CHECK(r.observation.ego[i] == static_cast<float>(env.state()[i]));
  CHECK(r.observation.points.empty());
  CHECK(r.observation.mask.empty());
  // The cart leaving the track also terminates.
  env.set_state({2.399, 1.0, 0.0, 0.0});
  const int right = 1;
  env.step(&right, r);
  CHECK(r.terminated);
  CHECK(CartPole::kThetaThreshold == 12 * 2 * M_PI / 360);
}

TEST_CASE("CartPole: truncation at max_episode_steps", "[classic][cartpole]") {
  CHECK(CartPoleConfig{}.max_episode_steps == 500);
  CartPoleConfig config;
  config.max_episode_steps = 4;
  CartPole env(config);
  env.reset(1);
  env.set_state({0.0, 0.0, 0.0, 0.0});
  StepResult r;
  for (int t = 1; t <= 4; ++t) {
    const int action = t % 2;
    env.step(&action, r);
    CHECK(r.truncated == (t == 4));
    CHECK_FALSE(r.terminated);
  }
  CHECK(r.info.outcome == Outcome::Truncated);
  config.max_episode_steps = 0;
  REQUIRE_THROWS_WITH(CartPole(config), Catch::Contains("CartPoleConfig.max_episode_steps = 0"));
}

TEST_CASE("CartPole: spaces and seeded resets", "[classic][cartpole]") {
  CartPole env;
  CHECK(env.action_space().heads == 1);
  CHECK(env.action_space().choices == 2);
  CHECK(env.observation_space().ego_dim == 4);
  CHECK(env.observation_space().max_points == 0);
  const StepResult a = env.reset(42);
  const StepResult b = env.reset(42);
  CHECK(a.observation.ego == b.observation.ego);
  for (float v : a.observation.ego) CHECK(std::abs(v) < 0.05f);
  const StepResult c = env.reset();  // the stream continues
  CHECK(c.observation.ego != a.observation.ego);
  // Out-of-range actions are clamped (Environment's contract).
  env.set_state({0.0, 0.0, 0.0, 0.0});
  StepResult r;
  const int big = 7;
  env.step(&big, r);
  CHECK(env.state()[1] == CartPole::dynamics({0.0, 0.0, 0.0, 0.0}, 1)[1]);
}

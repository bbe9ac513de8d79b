// GAE(lambda) against hand-computed values and against the Monte-Carlo brute force.
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "parkbench/core/rng.hpp"
#include "parkbench/rl/gae.hpp"

using parkbench::rl::compute_gae;
using parkbench::rl::GaeInput;

namespace {
struct Run {
  std::vector<float> adv, ret;
};
Run run(int n_steps, int n_envs, const std::vector<float>& rewards,
        const std::vector<float>& values, const std::vector<std::uint8_t>& dones,
        const std::vector<float>& last, double gamma, double lambda) {
  Run r;
  r.adv.assign(rewards.size(), 0.0f);
  r.ret.assign(rewards.size(), 0.0f);
  GaeInput in;
  in.n_steps = n_steps;
  in.n_envs = n_envs;
  in.rewards = rewards.data();
  in.values = values.data();
  in.dones = dones.data();
  in.last_values = last.data();
  compute_gae(in, gamma, lambda, r.adv.data(), r.ret.data());
  return r;
}
}  // namespace

TEST_CASE("GAE on a three-step rollout without episode ends", "[gae]") {
  // gamma = 0.9, lambda = 0.8, so gamma * lambda = 0.72.
  // delta_2 = 3 + 0.9 * 2.0 (last value) - 1.5 = 3.3                A_2 = 3.3
  // delta_1 = 2 + 0.9 * 1.5 - 1.0          = 2.35   A_1 = 2.35 + 0.72 * 3.3   = 4.726
  // delta_0 = 1 + 0.9 * 1.0 - 0.5          = 1.4    A_0 = 1.4  + 0.72 * 4.726 = 4.80272
  // returns = A + V = 5.30272, 5.726, 4.8
  const Run r = run(3, 1, {1, 2, 3}, {0.5f, 1.0f, 1.5f}, {0, 0, 0}, {2.0f}, 0.9, 0.8);
  CHECK(r.adv[2] == Approx(3.3));
  CHECK(r.adv[1] == Approx(4.726));
  CHECK(r.adv[0] == Approx(4.80272));
  CHECK(r.ret[0] == Approx(5.30272));
  CHECK(r.ret[1] == Approx(5.726));
  CHECK(r.ret[2] == Approx(4.8));
}

TEST_CASE("GAE stops at episode ends and bootstraps only running episodes", "[gae]") {
  // The episode ends after step 1: no value of step 2 leaks into step 1.
  // delta_1 = 2 - 1.0 = 1.0, A_1 = 1.0;  A_0 = 1.4 + 0.72 * 1.0 = 2.12.
  // Step 2 also ends an episode: the last value 2.0 is ignored, A_2 = 3 - 1.5 = 1.5.
  const Run r = run(3, 1, {1, 2, 3}, {0.5f, 1.0f, 1.5f}, {0, 1, 1}, {2.0f}, 0.9, 0.8);
  CHECK(r.adv[2] == Approx(1.5));
  CHECK(r.adv[1] == Approx(1.0));
  CHECK(r.adv[0] == Approx(2.12));
}

TEST_CASE("GAE keeps vector envs apart (time-major layout)", "[gae]") {
  // Env 0 is the first case above; env 1 has zero values and gamma * lambda applies alone:
  // rewards 1, 1 with last value 0: A_1 = 1, A_0 = 1 + 0.72 * 1 = 1.72.
  const Run r = run(2, 2, {1, 1, 2, 1}, {0.5f, 0, 1.0f, 0}, {0, 0, 1, 0}, {7.0f, 0.0f}, 0.9, 0.8);
  // env 0: delta_1 = 2 - 1.0 = 1.0 (done), A_0 = 1 + 0.9 * 1.0 - 0.5 + 0.72 * 1.0 = 2.12
  CHECK(r.adv[0] == Approx(2.12));
  CHECK(r.adv[2] == Approx(1.0));
  CHECK(r.adv[1] == Approx(1.72));
  CHECK(r.adv[3] == Approx(1.0));
}

TEST_CASE("GAE with lambda = 1 equals the Monte-Carlo return minus the value", "[gae]") {
  const std::uint64_t seed = 4242;
  INFO("seed " << seed);
  parkbench::Rng rng(seed);
  const int n = 40;
  const double gamma = 0.97;
  std::vector<float> rewards(n), values(n);
  std::vector<std::uint8_t> dones(n);
  for (int t = 0; t < n; ++t) {
    rewards[t] = static_cast<float>(rng.uniform(-1, 1));
    values[t] = static_cast<float>(rng.uniform(-1, 1));
    dones[t] = rng.uniform() < 0.15 ? 1 : 0;
  }
  const std::vector<float> last{0.7f};
  const Run r = run(n, 1, rewards, values, dones, last, gamma, 1.0);
  for (int t = 0; t < n; ++t) {
    // Brute force: discounted sum until the episode ends, else bootstrap with the last value.
    double g = 0.0, discount = 1.0;
    int k = t;
    for (; k < n; ++k) {
      g += discount * rewards[k];
      discount *= gamma;
      if (dones[k]) break;
    }
    if (k == n) g += discount * last[0];
    CHECK(r.ret[t] == Approx(g).epsilon(1e-5));
    CHECK(r.adv[t] == Approx(g - values[t]).epsilon(1e-5).margin(1e-5));
  }
}

// The PPO loss terms against hand computations, and its gradients by finite differences.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "parkbench/core/rng.hpp"
#include "parkbench/rl/ppo_loss.hpp"

using namespace parkbench::rl;

namespace {
// Two samples, one head, two choices.
//  sample 0: logits (0, 0) -> p = (0.5, 0.5); action 0; old log-prob ln 0.4
//            ratio = 0.5 / 0.4 = 1.25 > 1 + 0.2: clipped;  A = +1
//            min(1.25 * 1, 1.2 * 1) = 1.2
//  sample 1: logits (ln 3, 0) -> p = (0.75, 0.25); action 1; old log-prob ln 0.25
//            ratio = 1;  A = -2:  min(-2, -2) = -2
struct Tiny {
  std::vector<double> logits{0.0, 0.0, std::log(3.0), 0.0};
  std::vector<double> values{1.0, 0.0};
  std::vector<int> actions{0, 1};
  std::vector<double> old_log_probs{std::log(0.4), std::log(0.25)};
  std::vector<double> old_values{0.9, 0.5};
  std::vector<double> advantages{1.0, -2.0};
  std::vector<double> returns{1.5, -1.0};
  PpoBatch<double> batch() const {
    PpoBatch<double> b;
    b.size = 2;
    b.heads = 1;
    b.choices = 2;
    b.logits = logits.data();
    b.values = values.data();
    b.actions = actions.data();
    b.old_log_probs = old_log_probs.data();
    b.old_values = old_values.data();
    b.advantages = advantages.data();
    b.returns = returns.data();
    return b;
  }
};
PpoLossParams tiny_params() {
  PpoLossParams p;
  p.clip_range = 0.2;
  p.ent_coef = 0.01;
  p.vf_coef = 0.5;
  return p;
}
}  // namespace

TEST_CASE("PPO loss terms on a tiny batch", "[ppo_loss]") {
  const Tiny t;
  const PpoLossTerms terms = ppo_loss(t.batch(), tiny_params(), nullptr, nullptr);
  // policy loss = -(1.2 + (-2)) / 2 = 0.4
  CHECK(terms.policy_loss == Approx(0.4));
  // value loss = ((1.0 - 1.5)^2 + (0.0 - (-1.0))^2) / 2 = (0.25 + 1) / 2 = 0.625
  CHECK(terms.value_loss == Approx(0.625));
  // entropies: ln 2 = 0.693147;  -(0.75 ln 0.75 + 0.25 ln 0.25) = 0.562335
  // entropy loss = -(0.693147 + 0.562335) / 2 = -0.627741
  CHECK(terms.entropy_loss == Approx(-0.627741).epsilon(1e-5));
  // approx KL = mean((r - 1) - ln r) = ((0.25 - ln 1.25) + 0) / 2 = (0.25 - 0.223144) / 2
  CHECK(terms.approx_kl == Approx(0.013428).epsilon(1e-4));
  // one sample of two has |r - 1| = 0.25 > 0.2
  CHECK(terms.clip_fraction == Approx(0.5));
  // total = 0.4 + 0.01 * (-0.627741) + 0.5 * 0.625 = 0.706223
  CHECK(terms.loss == Approx(0.706223).epsilon(1e-5));
}

TEST_CASE("PPO value clipping around the old value", "[ppo_loss]") {
  const Tiny t;
  PpoLossParams p = tiny_params();
  p.clip_range_vf = 0.2;
  std::vector<double> grad_values(2);
  const PpoLossTerms terms = ppo_loss(t.batch(), p, nullptr, grad_values.data());
  // sample 0: V - V_old = 0.1 within 0.2: V_pred = 1.0, error 1.0 - 1.5 = -0.5
  // sample 1: V - V_old = -0.5, clipped to -0.2: V_pred = 0.3, error 0.3 - (-1.0) = 1.3
  // value loss = (0.25 + 1.69) / 2 = 0.97
  CHECK(terms.value_loss == Approx(0.97));
  // d/dV of vf_coef * mean(err^2) = 0.5 * 2 * err / 2 = err / 2 = -0.25; clipped sample: 0
  CHECK(grad_values[0] == Approx(-0.25));
  CHECK(grad_values[1] == 0.0);
}

TEST_CASE("PPO advantage normalisation uses the unbiased std", "[ppo_loss]") {
  // mean 2, unbiased std sqrt(((1)^2 + 0 + 1^2) / 2) = 1
  const std::vector<double> in{1.0, 2.0, 3.0};
  std::vector<double> out(3);
  normalize_advantages(in.data(), 3, out.data());
  CHECK(out[0] == Approx(-1.0));
  CHECK(out[1] == Approx(0.0).margin(1e-12));
  CHECK(out[2] == Approx(1.0));
  // A single sample is left alone (SB3 skips normalisation for len 1).
  const double one = 5.0;
  double one_out = 0.0;
  normalize_advantages(&one, 1, &one_out);
  CHECK(one_out == 5.0);
}

TEST_CASE("MultiDiscrete log-prob and entropy are sums over heads", "[ppo_loss]") {
  // head 0: logits (0, 0) -> p 0.5 each; head 1: (ln 3, 0) -> 0.75 / 0.25
  const std::vector<double> logits{0.0, 0.0, std::log(3.0), 0.0};
  const std::vector<int> actions{1, 0};
  double log_prob = 0.0, entropy = 0.0;
  multi_categorical_log_prob_entropy(logits.data(), actions.data(), 2, 2, log_prob, entropy);
  CHECK(log_prob == Approx(std::log(0.5) + std::log(0.75)));
  CHECK(entropy == Approx(0.693147 + 0.562335).epsilon(1e-5));
}

TEST_CASE("PPO loss gradients match finite differences", "[ppo_loss][gradient]") {
  const std::uint64_t seed = GENERATE(1u, 2u, 3u);
  INFO("seed " << seed);
  parkbench::Rng rng(seed);
  const int n = 6, heads = 2, choices = 3, row = heads * choices;
  std::vector<double> logits(n * row), values(n), old_lp(n), old_values(n), adv(n), ret(n);
  std::vector<int> actions(n * heads);
  for (auto& z : logits) z = rng.uniform(-2, 2);
  for (int b = 0; b < n; ++b) {
    for (int k = 0; k < heads; ++k) actions[b * heads + k] = static_cast<int>(rng.below(choices));
    double lp = 0.0, ent = 0.0;
    multi_categorical_log_prob_entropy(&logits[b * row], &actions[b * heads], heads, choices, lp,
                                       ent);
    old_lp[b] = lp + rng.uniform(-0.4, 0.4);  // ratios both inside and outside the clip range
    values[b] = rng.uniform(-1, 1);
    old_values[b] = values[b] + rng.uniform(-0.3, 0.3);
    adv[b] = rng.uniform(-2, 2);
    ret[b] = rng.uniform(-1, 1);
  }
  PpoLossParams params;
  params.clip_range = 0.2;
  params.ent_coef = 0.05;  // larger than the default so that the entropy gradient matters
  params.vf_coef = 0.5;
  if (seed == 3) params.clip_range_vf = 0.1;
  auto make = [&] {
    PpoBatch<double> b;
    b.size = n;
    b.heads = heads;
    b.choices = choices;
    b.logits = logits.data();
    b.values = values.data();
    b.actions = actions.data();
    b.old_log_probs = old_lp.data();
    b.old_values = old_values.data();
    b.advantages = adv.data();
    b.returns = ret.data();
    return b;
  };
  std::vector<double> g_logits(n * row), g_values(n);
  ppo_loss(make(), params, g_logits.data(), g_values.data());
  const double h = 1e-6;
  auto fd = [&](double& x) {
    const double saved = x;
    x = saved + h;
    const double up = ppo_loss(make(), params, nullptr, nullptr).loss;
    x = saved - h;
    const double down = ppo_loss(make(), params, nullptr, nullptr).loss;
    x = saved;
    return (up - down) / (2 * h);
  };
  for (std::size_t i = 0; i < logits.size(); ++i) {
    INFO("logit " << i);
    CHECK(g_logits[i] == Approx(fd(logits[i])).margin(1e-7));
  }
  for (int b = 0; b < n; ++b) {
    INFO("value " << b);
    CHECK(g_values[b] == Approx(fd(values[b])).margin(1e-7));
  }
}

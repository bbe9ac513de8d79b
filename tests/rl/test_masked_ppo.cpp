// Masked PPO (sb3-contrib's MaskablePPO): the masked categorical against hand values, the PPO and
// behaviour-cloning losses and their gradients under masks by finite differences, fully masked
// heads (finite, zero), masked sampling, and the rollout buffer's masks.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gradcheck.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/rl/behaviour_cloning.hpp"
#include "parkbench/rl/masked_categorical.hpp"
#include "parkbench/rl/ppo_loss.hpp"
#include "parkbench/rl/rollout_buffer.hpp"

using namespace parkbench;
using namespace parkbench::rl;

namespace {

//! Random logits, masks with one fully masked head per sample in three, actions among the
//! allowed choices (0 where none is).
struct MaskedBatch {
  int size, heads, choices;
  std::vector<double> logits, values, old_log_probs, old_values, advantages, returns;
  std::vector<int> actions;
  std::vector<std::uint8_t> masks;
  MaskedBatch(int n, int h, int c, std::uint64_t seed) : size(n), heads(h), choices(c) {
    Rng rng(seed);
    for (int b = 0; b < n; ++b) {
      for (int k = 0; k < h; ++k) {
        const bool none = (b + k) % 3 == 0 && k == h - 1;
        int first = -1;
        std::vector<int> allowed_choices;
        for (int j = 0; j < c; ++j) {
          logits.push_back(rng.normal());
          const bool on = !none && rng.uniform() < 0.6;
          masks.push_back(on ? 1 : 0);
          if (on) allowed_choices.push_back(j);
          if (on && first < 0) first = j;
        }
        actions.push_back(
            allowed_choices.empty() ? 0 : allowed_choices[rng.below(allowed_choices.size())]);
      }
      values.push_back(rng.normal());
      old_log_probs.push_back(-1.0 + 0.3 * rng.normal());
      old_values.push_back(rng.normal());
      advantages.push_back(rng.normal());
      returns.push_back(rng.normal());
    }
  }
  PpoBatch<double> batch() const {
    PpoBatch<double> b;
    b.size = size;
    b.heads = heads;
    b.choices = choices;
    b.logits = logits.data();
    b.values = values.data();
    b.actions = actions.data();
    b.old_log_probs = old_log_probs.data();
    b.old_values = old_values.data();
    b.advantages = advantages.data();
    b.returns = returns.data();
    b.masks = masks.data();
    return b;
  }
};

}  // namespace

TEST_CASE("Masked categorical: hand values", "[masked_ppo]") {
  const double z[3] = {1.0, 2.0, 3.0};
  const std::uint8_t mask[3] = {1, 0, 1};
  const double lse = std::log(std::exp(1.0) + std::exp(3.0));
  CHECK(masked_log_sum_exp(z, mask, 3) == Approx(lse));
  double log_prob = 0.0, entropy = 0.0;
  masked_head_log_prob_entropy(z, mask, 3, 0, log_prob, entropy);
  const double p0 = std::exp(1.0 - lse), p2 = std::exp(3.0 - lse);
  CHECK(log_prob == Approx(std::log(p0)));
  CHECK(entropy == Approx(-(p0 * std::log(p0) + p2 * std::log(p2))));
  // The masked choice's gradient is 0, whatever its logit.
  double g[3];
  masked_head_gradient(z, mask, 3, 0, 1.0, 1.0, g);
  CHECK(g[1] == 0.0);
  CHECK(g[0] == Approx((1.0 - p0) + (-p0 * (std::log(p0) + entropy))));
  CHECK(greedy_masked_head(z, mask, 3) == 2);
  // No mask: the plain categorical.
  masked_head_log_prob_entropy(z, static_cast<const std::uint8_t*>(nullptr), 3, 1, log_prob,
                               entropy);
  CHECK(log_prob == Approx(2.0 - std::log(std::exp(1.0) + std::exp(2.0) + std::exp(3.0))));
}

TEST_CASE("Masked categorical: a fully masked head is finite and zero", "[masked_ppo][stuck]") {
  const double z[4] = {0.5, -1.0, 40.0, 2.0};
  const std::uint8_t none[4] = {0, 0, 0, 0};
  double log_prob = 1.0, entropy = 1.0;
  masked_head_log_prob_entropy(z, none, 4, 2, log_prob, entropy);
  CHECK(log_prob == 0.0);
  CHECK(entropy == 0.0);
  double g[4] = {9, 9, 9, 9};
  masked_head_gradient(z, none, 4, 2, 1.0, 1.0, g);
  for (double v : g) CHECK(v == 0.0);
  double lp = 1.0;
  CHECK(sample_masked_head(z, none, 4, 0.5, lp) == -1);
  CHECK(lp == 0.0);
  CHECK(greedy_masked_head(z, none, 4) == -1);
  // An action outside its mask counts as no head either (never NaN or -inf).
  const std::uint8_t one[4] = {1, 0, 0, 0};
  masked_head_log_prob_entropy(z, one, 4, 2, log_prob, entropy);
  CHECK(log_prob == 0.0);
  CHECK(std::isfinite(entropy));
}

TEST_CASE("Masked sampling: never a masked choice, frequencies of the masked softmax",
          "[masked_ppo]") {
  const float z[5] = {0.3f, 1.5f, -0.2f, 0.9f, 2.0f};
  const std::uint8_t mask[5] = {1, 1, 0, 1, 0};
  Rng rng(21);
  std::vector<int> counts(5, 0);
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    double lp = 0.0;
    const int j = sample_masked_head(z, mask, 5, rng.uniform(), lp);
    REQUIRE(j >= 0);
    REQUIRE(mask[j] == 1);
    CHECK(lp == Approx(z[j] - masked_log_sum_exp(z, mask, 5)).epsilon(1e-6));
    ++counts[static_cast<std::size_t>(j)];
  }
  const double lse = masked_log_sum_exp(z, mask, 5);
  for (int j = 0; j < 5; ++j) {
    const double p = mask[j] ? std::exp(z[j] - lse) : 0.0;
    // 5 standard errors of a binomial share.
    CHECK(std::abs(counts[static_cast<std::size_t>(j)] / static_cast<double>(n) - p) <=
          5.0 * std::sqrt(p * (1 - p) / n) + 1e-12);
  }
}

TEST_CASE("Masked PPO loss: gradients match finite differences", "[masked_ppo][gradcheck]") {
  for (const bool clip_vf : {false, true}) {
    MaskedBatch m(7, 3, 5, clip_vf ? 2 : 1);
    PpoLossParams params;
    params.clip_range = 0.2;
    params.ent_coef = 0.05;
    params.vf_coef = 0.5;
    if (clip_vf) params.clip_range_vf = 0.3;
    const int row = m.heads * m.choices;
    std::vector<double> gl(static_cast<std::size_t>(m.size * row)),
        gv(static_cast<std::size_t>(m.size));
    const PpoLossTerms terms = ppo_loss(m.batch(), params, gl.data(), gv.data());
    REQUIRE(std::isfinite(terms.loss));
    REQUIRE(std::isfinite(terms.approx_kl));
    Eigen::Map<Eigen::VectorXd> x(m.logits.data(), static_cast<Eigen::Index>(m.logits.size()));
    const Eigen::VectorXd analytic =
        Eigen::Map<Eigen::VectorXd>(gl.data(), static_cast<Eigen::Index>(gl.size()));
    const auto loss = [&] { return ppo_loss(m.batch(), params).loss; };
    const test::GradCheckResult r = test::grad_check(x, analytic, loss);
    INFO(r.describe("masked PPO dloss/dlogits"));
    CHECK(r.max_error <= 1.0);
    // A masked logit has no effect on the loss, and gets gradient 0.
    for (std::size_t i = 0; i < m.masks.size(); ++i)
      if (m.masks[i] == 0) CHECK(gl[i] == 0.0);
    Eigen::Map<Eigen::VectorXd> v(m.values.data(), m.size);
    const Eigen::VectorXd analytic_v = Eigen::Map<Eigen::VectorXd>(gv.data(), m.size);
    const test::GradCheckResult rv = test::grad_check(v, analytic_v, loss);
    INFO(rv.describe("masked PPO dloss/dvalues"));
    CHECK(rv.max_error <= 1.0);
  }
}

TEST_CASE("Masked PPO loss: entropy and KL are the masked distribution's", "[masked_ppo]") {
  MaskedBatch m(5, 2, 4, 9);
  const PpoLossTerms terms = ppo_loss(m.batch(), PpoLossParams{});
  double entropy = 0.0, kl = 0.0;
  for (int b = 0; b < m.size; ++b) {
    double log_prob = 0.0;
    for (int k = 0; k < m.heads; ++k) {
      const int at = (b * m.heads + k) * m.choices;
      const int a = m.actions[static_cast<std::size_t>(b * m.heads + k)];
      // By hand: the softmax over the allowed entries only.
      double sum = 0.0;
      bool any = false;
      for (int j = 0; j < m.choices; ++j)
        if (m.masks[static_cast<std::size_t>(at + j)]) {
          sum += std::exp(m.logits[static_cast<std::size_t>(at + j)]);
          any = true;
        }
      if (!any) continue;
      for (int j = 0; j < m.choices; ++j)
        if (m.masks[static_cast<std::size_t>(at + j)]) {
          const double p = std::exp(m.logits[static_cast<std::size_t>(at + j)]) / sum;
          entropy -= p * std::log(p);
        }
      log_prob += std::log(std::exp(m.logits[static_cast<std::size_t>(at + a)]) / sum);
    }
    const double log_ratio = log_prob - m.old_log_probs[static_cast<std::size_t>(b)];
    kl += std::exp(log_ratio) - 1.0 - log_ratio;
  }
  CHECK(terms.entropy_loss == Approx(-entropy / m.size));
  CHECK(terms.approx_kl == Approx(kl / m.size));
  // All-ones masks give the unmasked loss.
  std::fill(m.masks.begin(), m.masks.end(), std::uint8_t{1});
  PpoBatch<double> plain = m.batch();
  plain.masks = nullptr;
  const PpoLossTerms a = ppo_loss(m.batch(), PpoLossParams{});
  const PpoLossTerms b = ppo_loss(plain, PpoLossParams{});
  CHECK(a.loss == Approx(b.loss).epsilon(1e-12));
  CHECK(a.entropy_loss == Approx(b.entropy_loss).epsilon(1e-12));
}

TEST_CASE("Masked PPO loss: a batch of fully masked samples is finite and pushes nothing",
          "[masked_ppo][stuck]") {
  MaskedBatch m(4, 2, 3, 4);
  std::fill(m.masks.begin(), m.masks.end(), std::uint8_t{0});
  std::vector<double> gl(m.logits.size(), 7.0), gv(4);
  const PpoLossTerms terms = ppo_loss(m.batch(), PpoLossParams{}, gl.data(), gv.data());
  CHECK(std::isfinite(terms.loss));
  CHECK(terms.entropy_loss == 0.0);
  for (double g : gl) CHECK(g == 0.0);
}

TEST_CASE("Masked behaviour cloning: hand value and gradients", "[masked_ppo][bc][gradcheck]") {
  MaskedBatch m(6, 3, 4, 13);
  std::vector<double> gl(m.logits.size()), gv(static_cast<std::size_t>(m.size));
  const BcLossTerms terms =
      bc_loss(m.size, m.heads, m.choices, m.logits.data(), m.values.data(), m.actions.data(),
              m.returns.data(), 0.5, gl.data(), gv.data(), m.masks.data());
  double by_hand = 0.0;
  for (int b = 0; b < m.size; ++b)
    for (int k = 0; k < m.heads; ++k) {
      const auto at = static_cast<std::size_t>((b * m.heads + k) * m.choices);
      const std::uint8_t* mask = m.masks.data() + at;
      if (std::count(mask, mask + m.choices, std::uint8_t{1}) == 0) continue;
      const double lse = masked_log_sum_exp(m.logits.data() + at, mask, m.choices);
      by_hand -= m.logits[at + static_cast<std::size_t>(
                                   m.actions[static_cast<std::size_t>(b * m.heads + k)])] -
                 lse;
    }
  CHECK(terms.action_loss == Approx(by_hand / m.size));
  Eigen::Map<Eigen::VectorXd> x(m.logits.data(), static_cast<Eigen::Index>(m.logits.size()));
  const Eigen::VectorXd analytic =
      Eigen::Map<Eigen::VectorXd>(gl.data(), static_cast<Eigen::Index>(gl.size()));
  const auto loss = [&] {
    return bc_loss(m.size, m.heads, m.choices, m.logits.data(), m.values.data(), m.actions.data(),
                   m.returns.data(), 0.5, static_cast<double*>(nullptr),
                   static_cast<double*>(nullptr), m.masks.data())
        .loss;
  };
  const test::GradCheckResult r = test::grad_check(x, analytic, loss);
  INFO(r.describe("masked BC dloss/dlogits"));
  CHECK(r.max_error <= 1.0);
  for (std::size_t i = 0; i < m.masks.size(); ++i)
    if (m.masks[i] == 0) CHECK(gl[i] == 0.0);
}

TEST_CASE("RolloutBuffer: masks travel with their transitions", "[masked_ppo][rollout_buffer]") {
  NetworkConfig c;
  c.ego_dim = 2;
  c.max_points = 1;
  c.point_dim = 2;
  c.action_heads = 2;
  c.action_choices = 3;
  RolloutBuffer buffer(c, 2, 2, true);
  REQUIRE(buffer.masked());
  Observation o;
  o.ego = {0.0f, 0.0f};
  o.points = {0.0f, 0.0f};
  o.mask = {1.0f};
  for (int t = 0; t < 2; ++t) {
    for (int e = 0; e < 2; ++e) {
      buffer.set_observation(e, o);
      const int actions[2] = {t, e};
      std::uint8_t masks[6];
      for (int j = 0; j < 6; ++j)
        masks[j] = static_cast<std::uint8_t>(((t * 2 + e) >> (j % 2)) & 1);
      buffer.set_transition(e, actions, 0.0f, 0.0f, 1.0f, false, masks);
    }
    buffer.advance();
  }
  const float last[2] = {0.0f, 0.0f};
  buffer.compute_returns_and_advantages(last, 0.99, 0.95);
  Minibatch mb;
  buffer.gather({3, 0, 2, 1}, 0, 4, mb);
  REQUIRE(mb.masks.size() == 24);
  for (int k = 0; k < 4; ++k) {
    const int i = std::vector<int>{3, 0, 2, 1}[static_cast<std::size_t>(k)];
    for (int j = 0; j < 6; ++j)
      CHECK(mb.masks[static_cast<std::size_t>(k * 6 + j)] == ((i >> (j % 2)) & 1));
  }
  std::vector<std::uint8_t> bytes;
  buffer.pack(bytes);
  RolloutBuffer copy(c, 2, 2, true);
  copy.unpack(bytes.data(), bytes.size());
  CHECK(copy.masks() == buffer.masks());
  RolloutBuffer unmasked(c, 2, 2);
  CHECK(unmasked.masks().empty());
  CHECK_THROWS(unmasked.unpack(bytes.data(), bytes.size()));
}

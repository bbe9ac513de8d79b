// Behaviour cloning: the loss against hand-computed values and finite differences, and a run
// that learns a small labelled set.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "gradcheck.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/rl/behaviour_cloning.hpp"

using namespace parkbench;
using namespace parkbench::rl;

TEST_CASE("BC loss on a hand-computed sample", "[behaviour_cloning]") {
  // One sample, one head of 2 choices: logits (0, ln 3) give p = (1/4, 3/4).
  const double logits[] = {0.0, std::log(3.0)};
  const double value[] = {1.0};
  const double ret[] = {0.5};
  const int action[] = {1};
  double g_logits[2], g_value[1];
  const BcLossTerms t = bc_loss(1, 1, 2, logits, value, action, ret, 0.5, g_logits, g_value);
  CHECK(t.action_loss == Approx(-std::log(0.75)));
  CHECK(t.value_loss == Approx(0.25));
  CHECK(t.loss == Approx(-std::log(0.75) + 0.5 * 0.25));
  CHECK(t.head_accuracy == 1.0);
  CHECK(t.chunk_accuracy == 1.0);
  CHECK(g_logits[0] == Approx(0.25));  // p - onehot
  CHECK(g_logits[1] == Approx(-0.25));
  CHECK(g_value[0] == Approx(0.5 * 2.0 * 0.5));
  const int other[] = {0};
  const BcLossTerms wrong = bc_loss(1, 1, 2, logits, value, other, ret, 0.5);
  CHECK(wrong.action_loss == Approx(-std::log(0.25)));
  CHECK(wrong.head_accuracy == 0.0);
}

TEST_CASE("BC loss gradients match finite differences", "[behaviour_cloning][gradient]") {
  const int size = 3, heads = 4, choices = 8;
  Rng rng(7);
  Eigen::VectorXd logits(size * heads * choices), values(size);
  for (Eigen::Index i = 0; i < logits.size(); ++i) logits(i) = rng.normal() * 2.0;
  for (Eigen::Index i = 0; i < values.size(); ++i) values(i) = rng.normal();
  std::vector<int> actions(size * heads);
  for (int& a : actions) a = static_cast<int>(rng.below(choices));
  const std::vector<double> returns = {0.3, -1.0, 2.5};
  Eigen::VectorXd g_logits(logits.size()), g_values(values.size());
  bc_loss(size, heads, choices, logits.data(), values.data(), actions.data(), returns.data(), 0.5,
          g_logits.data(), g_values.data());
  auto loss = [&] {
    return bc_loss(size, heads, choices, logits.data(), values.data(), actions.data(),
                   returns.data(), 0.5)
        .loss;
  };
  const test::GradCheckResult lr = test::grad_check(logits, g_logits, loss);
  INFO(lr.describe("logits"));
  CHECK(lr.max_error <= 1.0);
  const test::GradCheckResult vr = test::grad_check(values, g_values, loss);
  INFO(vr.describe("values"));
  CHECK(vr.max_error <= 1.0);
}

namespace {
// A labelled set the network can learn: the label of each head is a function of ego[0].
DemoSamples toy_samples(const NetworkConfig& net, int count) {
  DemoSamples s;
  s.heads = net.action_heads;
  Rng rng(3);
  for (int i = 0; i < count; ++i) {
    Observation o;
    o.ego.assign(static_cast<std::size_t>(net.ego_dim), 0.0f);
    o.points.assign(static_cast<std::size_t>(net.point_dim * net.max_points), 0.0f);
    o.mask.assign(static_cast<std::size_t>(net.max_points), 0.0f);
    const int label = i % 4;
    o.ego[0] = static_cast<float>(label) / 3.0f - 0.5f;
    o.ego[1] = static_cast<float>(rng.uniform(-0.1, 0.1));
    o.mask[0] = 1.0f;
    o.points[0] = 0.3f;
    s.observations.push_back(o);
    for (int k = 0; k < s.heads; ++k) s.actions.push_back((label + k) % net.action_choices);
    s.returns.push_back(static_cast<float>(label) * 0.5f);
    s.demo_index.push_back(i);
  }
  return s;
}
}  // namespace

TEST_CASE("behaviour cloning learns a learnable labelling, deterministically",
          "[behaviour_cloning]") {
  NetworkConfig net;
  net.max_points = 4;
  PolicyNetwork network(net, 1);
  const DemoSamples samples = toy_samples(net, 64);
  BehaviourCloningConfig c;
  c.epochs = 150;
  c.batch_size = 16;
  c.learning_rate = 3e-3;
  int calls = 0;
  const auto history = behaviour_clone(network, samples, c, [&](const BcEpochStats&) { ++calls; });
  REQUIRE(history.size() == 150);
  CHECK(calls == 150);
  CHECK(history.back().terms.loss < 0.2 * history.front().terms.loss);
  CHECK(history.back().terms.chunk_accuracy == 1.0);

  PolicyNetwork again(net, 1);
  behaviour_clone(again, samples, c);
  CHECK(again.parameters() == network.parameters());
}

TEST_CASE("behaviour cloning rejects samples that do not fit the network", "[behaviour_cloning]") {
  NetworkConfig net;
  net.max_points = 4;
  PolicyNetwork network(net, 1);
  CHECK_THROWS_WITH(behaviour_clone(network, DemoSamples{}, {}),
                    Catch::Contains("no demonstration"));
  DemoSamples s = toy_samples(net, 8);
  s.heads = 1;
  CHECK_THROWS_WITH(behaviour_clone(network, s, {}), Catch::Contains("action heads"));
  s = toy_samples(net, 8);
  s.actions[3] = 8;
  CHECK_THROWS_WITH(behaviour_clone(network, s, {}), Catch::Contains("action 8"));
  s = toy_samples(net, 8);
  s.observations[2].mask.resize(3);
  CHECK_THROWS_AS(behaviour_clone(network, s, {}), Error);
  BehaviourCloningConfig bad;
  bad.learning_rate = -1.0;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("learning_rate"));
}

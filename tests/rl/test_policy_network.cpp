// The whole actor-critic network: gradient checks wrt parameters and inputs (double), the
// single-observation path against the batched one, allocation-free act(), init determinism,
// parameter count and config validation.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <vector>

#include "allocation_counter.hpp"
#include "gradcheck.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/rl/policy_network.hpp"

#if PARKBENCH_COUNT_ALLOCATIONS
// Counts malloc calls (Eigen and operator new both end up here) so that the test can prove the
// hot path does not allocate. Not under ASan (gcc's or clang's: allocation_counter.hpp detects
// both), which owns malloc itself: overriding it there kills the binary during ASan's start-up.
#define PARKBENCH_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t size);
namespace {
bool g_counting = false;
long g_mallocs = 0;
}  // namespace
extern "C" void* malloc(std::size_t size) noexcept {
  if (g_counting) ++g_mallocs;
  return __libc_malloc(size);
}
#endif

using namespace parkbench;
using namespace parkbench::rl;
using parkbench::test::grad_check;
using parkbench::test::random_matrix;

namespace {
constexpr std::uint64_t kNetworkSeed = 4242;

NetworkConfig small_network_config() {
  NetworkConfig c;
  c.ego_dim = 3;
  c.max_points = 5;
  c.embed_dim = 4;
  c.num_heads = 2;
  c.point_hidden = 6;
  c.ego_hidden = 5;
  c.trunk_hidden = 7;
  c.trunk_layers = 2;
  c.action_heads = 2;
  c.action_choices = 3;
  return c;
}

//! A random observation with `valid` real points (the first ones, as the env orders them by
//! distance), the rest zero-padded.
Observation make_observation(Rng& rng, const NetworkConfig& c, int valid) {
  Observation o;
  for (int i = 0; i < c.ego_dim; ++i) o.ego.push_back(static_cast<float>(rng.uniform(-1, 1)));
  for (int n = 0; n < c.max_points; ++n) {
    for (int k = 0; k < c.point_dim; ++k)
      o.points.push_back(n < valid ? static_cast<float>(rng.uniform(-1, 1)) : 0.0f);
    o.mask.push_back(n < valid ? 1.0f : 0.0f);
  }
  return o;
}

std::vector<Observation> make_observations(Rng& rng, const NetworkConfig& c) {
  return {make_observation(rng, c, c.max_points), make_observation(rng, c, 0),
          make_observation(rng, c, c.max_points / 2), make_observation(rng, c, 1)};
}

void check_network_gradients(const NetworkConfig& config) {
  INFO("seed " << kNetworkSeed);
  Rng rng(kNetworkSeed);
  BasicPolicyNetwork<double> net(config, kNetworkSeed);
  // Larger-than-SB3 head weights so that every path carries a sizeable gradient.
  net.parameters() += random_matrix(rng, net.num_parameters(), 1, 0.2);
  BasicObservationBatch<double> batch;
  const auto observations = make_observations(rng, config);
  batch.pack(config, observations);
  // A padded point is moved off zero: it must still have no influence.
  batch.points(0, config.max_points * 2 + config.max_points - 1) = 0.7;
  const int b = batch.size();
  const Eigen::MatrixXd rl = random_matrix(rng, config.logits_size(), b);
  const Eigen::VectorXd rv = random_matrix(rng, b, 1);
  BasicForwardCache<double> cache;
  BasicNetworkOutput<double> out;
  auto loss = [&] {
    net.forward(batch, cache, out);
    return (rl.array() * out.logits.array()).sum() + rv.dot(out.values);
  };
  loss();
  net.zero_grad();
  BasicInputGradients<double> input_grads;
  net.backward(cache, rl, rv, &input_grads);
  const Eigen::VectorXd dparams = net.gradients();
  auto wrt_params = grad_check(net.parameters(), dparams, loss);
  INFO(wrt_params.describe("params"));
  CHECK(wrt_params.max_error <= 1.0);
  auto wrt_ego = grad_check(
      Eigen::Map<Eigen::VectorXd>(batch.ego.data(), batch.ego.size()),
      Eigen::Map<const Eigen::VectorXd>(input_grads.ego.data(), input_grads.ego.size()), loss);
  INFO(wrt_ego.describe("ego input"));
  CHECK(wrt_ego.max_error <= 1.0);
  auto wrt_points = grad_check(
      Eigen::Map<Eigen::VectorXd>(batch.points.data(), batch.points.size()),
      Eigen::Map<const Eigen::VectorXd>(input_grads.points.data(), input_grads.points.size()),
      loss);
  INFO(wrt_points.describe("points input"));
  CHECK(wrt_points.max_error <= 1.0);
  // Padded points (sample 1 has none valid) get exactly zero gradient.
  CHECK(input_grads.points.middleCols(config.max_points, config.max_points).isZero(0.0));
  CHECK(input_grads.points.col(config.max_points * 3 - 1).isZero(0.0));
}
}  // namespace

TEST_CASE("network gradients match finite differences (default layout)", "[nn][gradcheck]") {
  check_network_gradients(small_network_config());
}

TEST_CASE("network gradients match finite differences (variants)", "[nn][gradcheck]") {
  NetworkConfig c = small_network_config();
  c.layer_norm = true;
  c.shared_trunk = true;
  c.encoder_activation = Activation::Tanh;
  SECTION("layer norm, shared trunk, tanh encoders") { check_network_gradients(c); }
  c.trunk_layers = 0;
  c.action_heads = 1;
  SECTION("no trunk layers") { check_network_gradients(c); }
  c = small_network_config();
  c.trunk_activation = Activation::ReLU;
  c.num_heads = 1;
  SECTION("relu trunk, one head") { check_network_gradients(c); }
}

TEST_CASE("act() matches the batched forward", "[nn]") {
  INFO("seed " << kNetworkSeed);
  for (const bool layer_norm : {false, true}) {
    NetworkConfig c;  // the default network: 64 points
    c.layer_norm = layer_norm;
    PolicyNetwork net(c, kNetworkSeed);
    net.parameters() *= 3.0f;  // make the actor head (gain 0.01) matter
    Rng rng(kNetworkSeed);
    const auto observations = make_observations(rng, c);
    ObservationBatch batch;
    batch.pack(c, observations);
    ForwardCache cache;
    NetworkOutput out;
    net.forward(batch, cache, out);
    REQUIRE(out.logits.rows() == c.logits_size());
    ActWorkspace ws;
    SingleOutput single;
    for (int i = 0; i < batch.size(); ++i) {
      net.act(observations[static_cast<std::size_t>(i)], ws, single);
      const float scale = 1.0f + out.logits.col(i).cwiseAbs().maxCoeff();
      CHECK((single.logits - out.logits.col(i)).cwiseAbs().maxCoeff() < 1e-5f * scale);
      CHECK(single.value == Approx(out.values(i)).epsilon(1e-5).margin(1e-5));
      CHECK(single.valid_points == static_cast<int>(batch.mask.col(i).sum()));
      for (int h = 0; h < c.num_heads; ++h)
        CHECK((single.attention.col(h) - cache.attention.weights.col(i * c.num_heads + h))
                  .cwiseAbs()
                  .maxCoeff() < 1e-5f);
      CHECK((single.attention_mean - single.attention.rowwise().mean()).isZero(0.0f));
      CHECK(single.attention_mean.sum() ==
            Approx(single.valid_points > 0 ? 1.0 : 0.0).margin(1e-5));
    }
  }
}

TEST_CASE("act() does not allocate after the first call", "[nn]") {
#if PARKBENCH_COUNT_MALLOC
  for (const bool layer_norm : {false, true}) {
    NetworkConfig c;
    c.layer_norm = layer_norm;
    PolicyNetwork net(c, kNetworkSeed);
    Rng rng(kNetworkSeed);
    const auto observations = make_observations(rng, c);
    ActWorkspace ws;
    SingleOutput out;
    net.act(observations[2], ws, out);
    g_mallocs = 0;
    g_counting = true;
    for (const auto& o : observations) net.act(o, ws, out);
    g_counting = false;
    CHECK(g_mallocs == 0);
  }
#else
  WARN("malloc counting is disabled under AddressSanitizer");
#endif
}

TEST_CASE("the default network has the documented size", "[nn]") {
  PolicyNetwork net(NetworkConfig{}, 0);
  // docs/network.md: encoders 1152 + 1280, attention 4224, trunks 2 x 8320, heads 2080 + 65.
  CHECK(net.num_parameters() == 25441);
  CHECK(net.gradients().size() == net.num_parameters());
  CHECK(net.parameter_blocks().front().name == "point_encoder.0.weight");
  CHECK(net.parameter_blocks().back().name == "critic_head.bias");
  // The SB3 gains: the actor head starts near-uniform, hidden biases at zero.
  const auto& blocks = net.parameter_blocks();
  for (const auto& block : blocks)
    if (block.name == "actor_head.weight")
      CHECK(net.parameters().segment(block.offset, block.size()).cwiseAbs().maxCoeff() < 0.011f);
}

TEST_CASE("initialisation is deterministic in the seed", "[nn]") {
  const NetworkConfig c;
  PolicyNetwork a(c, 7), b(c, 7), other(c, 8);
  CHECK(a.parameters() == b.parameters());
  CHECK(a.parameters() != other.parameters());
  other.init(7);
  CHECK(other.parameters() == a.parameters());
  CHECK(a.gradients().isZero(0.0f));
}

TEST_CASE("zero_grad clears and backward accumulates", "[nn]") {
  const NetworkConfig c = small_network_config();
  PolicyNetwork net(c, 1);
  Rng rng(1);
  ObservationBatch batch;
  batch.pack(c, make_observations(rng, c));
  ForwardCache cache;
  NetworkOutput out;
  net.forward(batch, cache, out);
  const Mat<float> dl = Mat<float>::Ones(c.logits_size(), batch.size());
  const Vec<float> dv = Vec<float>::Ones(batch.size());
  net.backward(cache, dl, dv);
  const Vec<float> once = net.gradients();
  net.backward(cache, dl, dv);
  CHECK((net.gradients() - 2.0f * once).cwiseAbs().maxCoeff() < 1e-5f);
  net.zero_grad();
  CHECK(net.gradients().isZero(0.0f));
}

TEST_CASE("NetworkConfig::validate names the field", "[nn]") {
  NetworkConfig c;
  c.num_heads = 3;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("NetworkConfig.num_heads = 3") &&
                                        Catch::Contains("embed_dim = 32"));
  c = NetworkConfig{};
  c.max_points = -1;  // 0 is the MLP form (test_mlp_policy.cpp)
  REQUIRE_THROWS_WITH(PolicyNetwork(c), Catch::Contains("NetworkConfig.max_points = -1"));
  c = NetworkConfig{};
  c.trunk_activation = static_cast<Activation>(9);
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("trunk_activation = 9"));
}

TEST_CASE("packing checks observation sizes", "[nn]") {
  const NetworkConfig c = small_network_config();
  Rng rng(3);
  auto observations = make_observations(rng, c);
  observations[2].mask.pop_back();
  ObservationBatch batch;
  REQUIRE_THROWS_WITH(batch.pack(c, observations), Catch::Contains("observation 2") &&
                                                       Catch::Contains("mask has 4 values") &&
                                                       Catch::Contains("expects 5"));
  observations[2].mask.push_back(0.0f);
  batch.pack(c, observations);
  CHECK(batch.size() == 4);
  CHECK(batch.points(1, 2) == observations[0].points[5]);  // point 2 of sample 0, y
  CHECK(batch.mask(1, 2) == 1.0f);                         // sample 2 has 2 valid points
  CHECK(batch.mask(2, 2) == 0.0f);
}

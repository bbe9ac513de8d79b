// The network's MlpPolicy form (max_points = 0, for envs without obstacle points such as the
// classic-control tasks): SB3's parameter count, gradients by finite differences, act() against
// forward(), and that the cross-attention form is untouched by it.
#include <catch2/catch.hpp>

#include "gradcheck.hpp"
#include "parkbench/rl/policy_network.hpp"

using namespace parkbench;
using namespace parkbench::rl;
using parkbench::test::grad_check;
using parkbench::test::random_matrix;

namespace {
constexpr std::uint64_t kMlpSeed = 77;

NetworkConfig mlp_config(int ego_dim, int choices) {
  NetworkConfig c;
  c.ego_dim = ego_dim;
  c.max_points = 0;
  c.action_heads = 1;
  c.action_choices = choices;
  return c;
}

Observation ego_observation(Rng& rng, int dim) {
  Observation o;
  for (int i = 0; i < dim; ++i) o.ego.push_back(static_cast<float>(rng.uniform(-2, 2)));
  return o;
}
}  // namespace

TEST_CASE("max_points = 0 builds SB3's MlpPolicy", "[nn][mlp]") {
  // SB3 PPO MlpPolicy on CartPole-v1: pi = vf = [64, 64] tanh, action_net 64 -> 2,
  // value_net 64 -> 1: (4*64+64 + 64*64+64) * 2 + 64*2+2 + 64+1 = 9155 parameters.
  const PolicyNetwork cartpole(mlp_config(4, 2), kMlpSeed);
  CHECK(cartpole.num_parameters() == 9155);
  // Acrobot-v1: 6 inputs, 3 actions.
  const PolicyNetwork acrobot(mlp_config(6, 3), kMlpSeed);
  CHECK(acrobot.num_parameters() == (6 * 64 + 64 + 64 * 64 + 64) * 2 + 64 * 3 + 3 + 64 + 1);
  for (const ParameterBlock& block : cartpole.parameter_blocks()) {
    INFO(block.name);
    CHECK(block.name.find("encoder") == std::string::npos);
    CHECK(block.name.find("attention") == std::string::npos);
  }
}

TEST_CASE("MLP form: gradients match finite differences", "[nn][mlp][gradcheck]") {
  NetworkConfig c = mlp_config(5, 3);
  c.trunk_hidden = 6;
  c.action_heads = 2;
  SECTION("separate trunks") {}
  SECTION("layer norm, shared trunk") {
    c.layer_norm = true;
    c.shared_trunk = true;
  }
  SECTION("no trunk layers") { c.trunk_layers = 0; }
  Rng rng(kMlpSeed);
  BasicPolicyNetwork<double> net(c, kMlpSeed);
  net.parameters() += random_matrix(rng, net.num_parameters(), 1, 0.2);
  std::vector<Observation> observations;
  for (int i = 0; i < 4; ++i) observations.push_back(ego_observation(rng, c.ego_dim));
  BasicObservationBatch<double> batch;
  batch.pack(c, observations);
  const Eigen::MatrixXd rl = random_matrix(rng, c.logits_size(), batch.size());
  const Eigen::VectorXd rv = random_matrix(rng, batch.size(), 1);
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
}

TEST_CASE("MLP form: act() matches the batched forward", "[nn][mlp]") {
  for (const bool layer_norm : {false, true}) {
    NetworkConfig c = mlp_config(6, 3);
    c.layer_norm = layer_norm;
    PolicyNetwork net(c, kMlpSeed);
    net.parameters() *= 3.0f;
    Rng rng(kMlpSeed);
    std::vector<Observation> observations;
    for (int i = 0; i < 5; ++i) observations.push_back(ego_observation(rng, c.ego_dim));
    ObservationBatch batch;
    batch.pack(c, observations);
    ForwardCache cache;
    NetworkOutput out;
    net.forward(batch, cache, out);
    ActWorkspace ws;
    SingleOutput single;
    for (int i = 0; i < batch.size(); ++i) {
      net.act(observations[static_cast<std::size_t>(i)], ws, single);
      const float scale = 1.0f + out.logits.col(i).cwiseAbs().maxCoeff();
      CHECK((single.logits - out.logits.col(i)).cwiseAbs().maxCoeff() < 1e-5f * scale);
      CHECK(single.value == Approx(out.values(i)).epsilon(1e-5).margin(1e-5));
      CHECK(single.valid_points == 0);
    }
  }
}

TEST_CASE("the cross-attention form keeps its parameter layout", "[nn][mlp]") {
  // The default (parking) network: its blocks and count are what the committed checkpoints
  // hold; the MLP form must not have changed them.
  const PolicyNetwork net(NetworkConfig{}, kMlpSeed);
  REQUIRE(!net.parameter_blocks().empty());
  CHECK(net.parameter_blocks().front().name.rfind("point_encoder.0", 0) == 0);
  const PolicyNetwork again(NetworkConfig{}, kMlpSeed);
  CHECK(net.parameters() == again.parameters());
}

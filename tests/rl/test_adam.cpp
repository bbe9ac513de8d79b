// Adam against hand-computed updates, gradient clipping, and the optimiser-state blob.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/error.hpp"
#include "parkbench/rl/adam.hpp"

using namespace parkbench;
using namespace parkbench::rl;

TEST_CASE("Adam's first step moves each parameter by about lr against the gradient", "[adam]") {
  AdamConfig config;
  config.learning_rate = 0.1;
  Adam adam(config, 3);
  Eigen::VectorXf p(3), g(3);
  p << 1.0f, -2.0f, 0.5f;
  g << 0.5f, -4.0f, 0.0f;
  adam.step(p, g);
  // t = 1: m_hat = g, v_hat = g^2, so dp = -lr g / (|g| + eps).
  CHECK(p(0) == Approx(1.0 - 0.1 * 0.5 / (0.5 + 1e-5)).epsilon(1e-6));
  CHECK(p(1) == Approx(-2.0 + 0.1 * 4.0 / (4.0 + 1e-5)).epsilon(1e-6));
  CHECK(p(2) == 0.5f);  // zero gradient, zero moment: no move
  CHECK(adam.steps() == 1);
}

TEST_CASE("Adam matches a reference implementation over several steps", "[adam]") {
  // Reference: torch.optim.Adam's update written out in double.
  AdamConfig config;
  config.learning_rate = 0.01;
  config.beta1 = 0.8;
  config.beta2 = 0.99;
  config.eps = 1e-5;
  Adam adam(config, 2);
  Eigen::VectorXf p(2);
  p << 0.3f, -0.7f;
  double rp[2] = {0.3, -0.7}, m[2] = {0, 0}, v[2] = {0, 0};
  const double grads[4][2] = {{1.0, -0.5}, {-2.0, 0.25}, {0.5, 0.0}, {3.0, -1.0}};
  for (int t = 1; t <= 4; ++t) {
    Eigen::VectorXf g(2);
    g << static_cast<float>(grads[t - 1][0]), static_cast<float>(grads[t - 1][1]);
    adam.step(p, g);
    for (int i = 0; i < 2; ++i) {
      m[i] = 0.8 * m[i] + 0.2 * grads[t - 1][i];
      v[i] = 0.99 * v[i] + 0.01 * grads[t - 1][i] * grads[t - 1][i];
      const double bc1 = 1.0 - std::pow(0.8, t), bc2 = 1.0 - std::pow(0.99, t);
      rp[i] -= 0.01 / bc1 * m[i] / (std::sqrt(v[i]) / std::sqrt(bc2) + 1e-5);
      CHECK(p(i) == Approx(rp[i]).epsilon(1e-6));
    }
  }
  // A concrete value, computed by hand: step 2 of parameter 0.
  //   m = 0.8*0.2 - 0.4 = -0.24, v = 0.99*0.01 + 0.04 = 0.0499, bc1 = 0.36, bc2 = 0.0199
  //   dp = 0.01/0.36 * 0.24 / (sqrt(0.0499/0.0199) + 1e-5) = 0.0277778 * 0.24 / 1.5835307
  Adam two(config, 1);
  Eigen::VectorXf q = Eigen::VectorXf::Zero(1), g1(1), g2(1);
  g1 << 1.0f;
  g2 << -2.0f;
  two.step(q, g1);
  const float after_first = q(0);
  two.step(q, g2);
  CHECK(q(0) - after_first == Approx(0.00421000).epsilon(1e-4));
}

TEST_CASE("AdamConfig::validate names the field", "[adam]") {
  AdamConfig config;
  config.beta2 = 1.0;
  REQUIRE_THROWS_WITH(config.validate(), Catch::Contains("AdamConfig.beta2 = 1"));
  config = AdamConfig{};
  config.eps = 0.0;
  REQUIRE_THROWS_WITH(Adam(config, 4), Catch::Contains("AdamConfig.eps = 0"));
  CHECK(AdamConfig{}.eps == 1e-5);  // SB3's PPO choice
}

TEST_CASE("clip_grad_norm scales to max_norm and returns the pre-clip norm", "[adam]") {
  Eigen::VectorXf g(2);
  g << 3.0f, 4.0f;
  CHECK(clip_grad_norm(g, 1.0f) == Approx(5.0f));
  CHECK(g.norm() == Approx(1.0f).epsilon(1e-5));
  CHECK(g(0) == Approx(0.6f).epsilon(1e-5));
  g << 0.3f, 0.4f;
  CHECK(clip_grad_norm(g, 1.0f) == Approx(0.5f));
  CHECK(g(0) == 0.3f);  // below the limit: untouched
  g << 3.0f, 4.0f;
  clip_grad_norm(g, 0.0f);  // disabled
  CHECK(g(1) == 4.0f);
}

TEST_CASE("Adam state round-trips exactly and rejects corrupt blobs", "[adam]") {
  AdamConfig config;
  config.learning_rate = 1e-3;
  Adam adam(config, 5);
  Eigen::VectorXf p = Eigen::VectorXf::LinSpaced(5, -1.0f, 1.0f), g(5);
  g << 0.1f, -0.2f, 0.3f, 0.0f, 5.0f;
  adam.step(p, g);
  adam.step(p, g);
  const std::string blob = adam.serialize();

  Adam restored(AdamConfig{}, 5);
  restored.deserialize(blob);
  CHECK(restored.steps() == 2);
  CHECK(restored.config().learning_rate == 1e-3);
  CHECK(restored.first_moment() == adam.first_moment());
  CHECK(restored.second_moment() == adam.second_moment());
  Eigen::VectorXf p2 = p;
  adam.step(p, g);
  restored.step(p2, g);
  CHECK(p == p2);  // bit-identical continuation

  Adam wrong_size(AdamConfig{}, 4);
  REQUIRE_THROWS_WITH(wrong_size.deserialize(blob, "ckpt.bin"),
                      Catch::Contains("ckpt.bin") && Catch::Contains("has 5 parameters"));
  REQUIRE_THROWS_WITH(restored.deserialize(blob.substr(0, blob.size() - 3), "ckpt.bin"),
                      Catch::Contains("truncated"));
  REQUIRE_THROWS_WITH(restored.deserialize(blob.substr(0, 10)), Catch::Contains("truncated"));
  std::string flipped = blob;
  flipped[flipped.size() - 7] ^= 0x10;
  REQUIRE_THROWS_WITH(restored.deserialize(flipped), Catch::Contains("checksum"));
  std::string bad_magic = blob;
  bad_magic[0] = 'X';
  REQUIRE_THROWS_WITH(restored.deserialize(bad_magic), Catch::Contains("bad magic"));
  REQUIRE_THROWS_WITH(restored.deserialize(blob + "x"), Catch::Contains("trailing bytes"));
  CHECK(restored.steps() == 3);  // failed loads left the state alone
}

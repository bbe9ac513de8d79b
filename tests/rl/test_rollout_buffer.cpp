// RolloutBuffer: storage layout, GAE over the stored data, shuffling and gathering.
#include <algorithm>
#include <catch2/catch.hpp>
#include <numeric>
#include <vector>

#include "parkbench/rl/gae.hpp"
#include "parkbench/rl/rollout_buffer.hpp"

using namespace parkbench;
using namespace parkbench::rl;

namespace {
NetworkConfig tiny_config() {
  NetworkConfig c;
  c.ego_dim = 3;
  c.max_points = 2;
  c.point_dim = 2;
  c.action_heads = 2;
  return c;
}
Observation obs_with(float v, const NetworkConfig& c) {
  Observation o;
  o.ego.assign(static_cast<std::size_t>(c.ego_dim), v);
  o.points.assign(static_cast<std::size_t>(c.max_points * c.point_dim), v + 0.5f);
  o.mask.assign(static_cast<std::size_t>(c.max_points), 1.0f);
  return o;
}
}  // namespace

TEST_CASE("RolloutBuffer stores time-major and gathers minibatches", "[rollout_buffer]") {
  const NetworkConfig c = tiny_config();
  RolloutBuffer buffer(c, 3, 2);
  CHECK(buffer.capacity() == 6);
  for (int t = 0; t < 3; ++t) {
    for (int e = 0; e < 2; ++e) {
      const float id = static_cast<float>(t * 2 + e);  // the flat index i = t * n_envs + e
      buffer.set_observation(e, obs_with(id, c));
      const int actions[2] = {t, e};
      buffer.set_transition(e, actions, -id, id * 0.1f, 1.0f, t == 1 && e == 0);
    }
    buffer.advance();
  }
  REQUIRE(buffer.full());
  const float last[2] = {0.5f, -0.5f};
  buffer.compute_returns_and_advantages(last, 0.99, 0.95);

  // The buffer's GAE equals compute_gae on the same arrays.
  std::vector<float> adv(6), ret(6);
  GaeInput in;
  in.n_steps = 3;
  in.n_envs = 2;
  in.rewards = buffer.rewards().data();
  in.values = buffer.values().data();
  in.dones = buffer.dones().data();
  in.last_values = last;
  compute_gae(in, 0.99, 0.95, adv.data(), ret.data());
  CHECK(adv == buffer.advantages());
  CHECK(ret == buffer.returns());

  const std::vector<int> indices{5, 0, 3};
  Minibatch mb;
  buffer.gather(indices, 1, 2, mb);  // transitions 0 and 3
  REQUIRE(mb.size() == 2);
  CHECK(mb.observations.ego(0, 0) == 0.0f);
  CHECK(mb.observations.ego(2, 1) == 3.0f);
  CHECK(mb.observations.points(1, 2) == 3.5f);  // sample 1's first point, y
  CHECK(mb.old_log_probs[1] == -3.0f);
  CHECK(mb.old_values[1] == Approx(0.3f));
  CHECK(mb.actions == std::vector<int>{0, 0, 1, 1});  // (t, e) = (0, 0) and (1, 1)
  CHECK(mb.advantages[1] == buffer.advantages()[3]);
  CHECK(mb.returns[0] == buffer.returns()[0]);
}

TEST_CASE("RolloutBuffer shuffles into a deterministic permutation", "[rollout_buffer]") {
  const NetworkConfig c = tiny_config();
  RolloutBuffer buffer(c, 8, 4);
  for (int t = 0; t < 8; ++t) buffer.advance();
  std::vector<int> a, b;
  Rng r1(99), r2(99);
  buffer.shuffled_indices(r1, a);
  buffer.shuffled_indices(r2, b);
  CHECK(a == b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> expected(32);
  std::iota(expected.begin(), expected.end(), 0);
  CHECK(sorted == expected);
  CHECK(a != expected);  // 1 / 32! chance of a false failure
}

TEST_CASE("RolloutBuffer rejects empty shapes", "[rollout_buffer]") {
  REQUIRE_THROWS_WITH(RolloutBuffer(tiny_config(), 0, 2), Catch::Contains("n_steps = 0"));
  REQUIRE_THROWS_WITH(RolloutBuffer(tiny_config(), 4, 0), Catch::Contains("n_envs = 0"));
}

TEST_CASE("RolloutBuffer: ranks' parts pack, unpack and assemble into the whole rollout",
          "[rollout_buffer][mpi]") {
  const NetworkConfig c = tiny_config();
  // The whole rollout (4 envs) and two parts of it (envs 0-1 and 2-3), filled alike.
  RolloutBuffer whole(c, 3, 4), low(c, 3, 2), high(c, 3, 2);
  for (int t = 0; t < 3; ++t) {
    for (int e = 0; e < 4; ++e) {
      const float id = static_cast<float>(t * 4 + e);
      const int actions[2] = {t, e};
      RolloutBuffer& part = e < 2 ? low : high;
      for (auto [buffer, env] : {std::pair{&whole, e}, std::pair{&part, e % 2}}) {
        buffer->set_observation(env, obs_with(id, c));
        buffer->set_transition(env, actions, -id, id * 0.1f, 1.0f + id, e == 3 && t == 1);
      }
    }
    whole.advance();
    low.advance();
    high.advance();
  }
  whole.add_reward(1, 2, 0.25f);
  high.add_reward(1, 0, 0.25f);  // global env 2
  const float last[4] = {0.5f, -0.5f, 1.0f, 0.0f};
  whole.compute_returns_and_advantages(last, 0.99, 0.95);
  low.compute_returns_and_advantages(last, 0.99, 0.95);  // GAE runs along each env alone
  high.compute_returns_and_advantages(last + 2, 0.99, 0.95);

  std::vector<std::uint8_t> bytes;
  high.pack(bytes);
  RolloutBuffer sent(c, 3, 2);
  sent.unpack(bytes.data(), bytes.size());
  RolloutBuffer assembled(c, 3, 4);
  assembled.copy_envs_from(low, 0);
  assembled.copy_envs_from(sent, 2);
  REQUIRE(assembled.full());
  CHECK(assembled.rewards() == whole.rewards());
  CHECK(assembled.advantages() == whole.advantages());
  CHECK(assembled.returns() == whole.returns());
  CHECK(assembled.actions() == whole.actions());
  CHECK(assembled.dones() == whole.dones());
  CHECK(assembled.log_probs() == whole.log_probs());
  CHECK(assembled.observations().points == whole.observations().points);
  CHECK(assembled.observations().ego == whole.observations().ego);

  CHECK_THROWS_WITH(sent.unpack(bytes.data(), bytes.size() - 1),
                    Catch::Contains("bytes for a buffer of"));
  CHECK_THROWS_WITH(assembled.copy_envs_from(low, 3), Catch::Contains("does not fit at env 3"));
}

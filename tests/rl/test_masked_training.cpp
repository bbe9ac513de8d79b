// Masked PPO training: the masks reach the rollout, an episode of a masked policy never collides
// (an unmasked one does), the run is the same for any thread count, and a policy that gets stuck
// trains on with finite losses.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/trainer.hpp"
#include "rl_test_network.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::rl;

namespace {
TrainConfig masked_train_config(int threads) {
  TrainConfig c;
  c.seed = 3;
  c.num_envs = 3;
  c.num_threads = threads;
  c.ppo.n_steps = 16;
  c.ppo.batch_size = 16;
  c.ppo.n_epochs = 2;
  c.network = test::small_network();
  c.total_env_steps = 3 * 16 * 4 * 2;  // two updates
  c.checkpoint_every = 0;
  return c;
}

std::vector<Scenario> masked_training_scenes() {
  std::vector<Scenario> scenes;
  for (const auto& file : test::json_files(test::bundled_dir()))
    scenes.push_back(load_scenario(file));
  REQUIRE(!scenes.empty());
  return scenes;
}
}  // namespace

TEST_CASE("Masked training: an untrained masked policy never collides, an unmasked one does",
          "[masked_ppo][trainer]") {
  const std::vector<Scenario> scenes = masked_training_scenes();
  TrainConfig masked = masked_train_config(1);
  REQUIRE(masked.env.action_mask == ActionMaskKind::Exact);
  TrainConfig plain = masked;
  plain.env.action_mask = ActionMaskKind::Off;
  Trainer a(masked, make_worlds(scenes, masked.env));
  Trainer b(plain, make_worlds(scenes, plain.env));
  // Sampled actions of a random network wander into the walls unless masked.
  const EvalResult with_mask = a.evaluate(30, 17, false);
  const EvalResult without = b.evaluate(30, 17, false);
  CHECK(with_mask.collision_rate == 0.0);
  CHECK(with_mask.out_of_bounds_rate == 0.0);
  CHECK(without.collision_rate + without.out_of_bounds_rate > 0.0);
  CHECK(a.evaluate(5, 17, true).collision_rate == 0.0);
}

TEST_CASE("Masked training: the same run for any thread count",
          "[masked_ppo][trainer][determinism]") {
  const std::vector<Scenario> scenes = masked_training_scenes();
  TrainConfig one = masked_train_config(1), two = masked_train_config(2);
  Trainer a(one, make_worlds(scenes, one.env));
  Trainer b(two, make_worlds(scenes, two.env));
  const TrainProgress pa = a.train();
  const TrainProgress pb = b.train();
  CHECK(pa.update >= 2);
  CHECK(pa.update == pb.update);
  CHECK(pa.episodes == pb.episodes);
  CHECK(pa.ppo.policy_loss == pb.ppo.policy_loss);
  CHECK(pa.ppo.entropy_loss == pb.ppo.entropy_loss);
  CHECK(pa.ppo.approx_kl == pb.ppo.approx_kl);
  CHECK(a.network().parameters() == b.network().parameters());
  CHECK(std::isfinite(pa.ppo.loss));
  // The masked entropy is below the unmasked maximum of 4 heads x ln 8.
  CHECK(-pa.ppo.entropy_loss < 4.0 * std::log(8.0));
}

TEST_CASE("Masked training: a car that gets stuck trains on with finite losses",
          "[masked_ppo][trainer][stuck]") {
  // Forward-only primitives (the pre-steer ones drive too): a car facing a wall has no way on.
  TrainConfig c = masked_train_config(1);
  for (std::size_t j = 0; j < kNumPrimitives; ++j)
    c.env.actions.primitives[j] = {j % 3 == 0 ? -8.0 : (j % 3 == 1 ? 0.0 : 8.0), 0.8, "forward"};
  const std::vector<Scenario> scenes = masked_training_scenes();
  Trainer trainer(c, make_worlds(scenes, c.env));
  const EvalResult before = trainer.evaluate(20, 5, false);
  CHECK(before.collision_rate == 0.0);
  CHECK(before.stuck_rate > 0.0);
  const TrainProgress p = trainer.train();
  CHECK(std::isfinite(p.ppo.loss));
  CHECK(std::isfinite(p.ppo.policy_loss));
  CHECK(std::isfinite(p.ppo.entropy_loss));
  CHECK(trainer.network().parameters().allFinite());
}

TEST_CASE("Masked training: old checkpoints mean unmasked, new ones keep their mask",
          "[masked_ppo][checkpoint]") {
  // The fixture policy was written before the fields existed.
  const Checkpoint old = load_checkpoint(test::generated_scenes_policy());
  CHECK(old.env.action_mask == ActionMaskKind::Off);
  CHECK_FALSE(old.env.observation.action_mask_features);
  CHECK(old.network_config.ego_dim == 6);
  // Resuming it under a new config's default mask is refused, naming the field.
  EnvConfig masked_env = old.env;
  masked_env.action_mask = EnvConfig{}.action_mask;
  CHECK_THROWS_WITH(check_compatible(old, masked_env, old.chunking, old.network_config, "resume"),
                    Catch::Contains("env.action_mask = 0 in the checkpoint, 1 in the config"));
  EnvConfig old_env = old.env;
  CHECK_NOTHROW(check_compatible(old, old_env, old.chunking, old.network_config, "resume"));

  // A run with the look-ahead mask and the mask features: the network sees 6 + 8 ego features,
  // and the checkpoint brings both back.
  TrainConfig c = masked_train_config(1);
  c.env.action_mask = ActionMaskKind::Lookahead;
  c.env.observation.action_mask_features = true;
  Trainer trainer(c, make_worlds(masked_training_scenes(), c.env));
  CHECK(trainer.network_config().ego_dim == 14);
  const Checkpoint saved = deserialize_checkpoint(serialize_checkpoint(trainer.checkpoint()), "t");
  CHECK(saved.env.action_mask == ActionMaskKind::Lookahead);
  CHECK(saved.env.observation.action_mask_features);
  CHECK(saved.network_config.ego_dim == 14);
  CHECK(trainer.evaluate(10, 3, false).collision_rate == 0.0);
}

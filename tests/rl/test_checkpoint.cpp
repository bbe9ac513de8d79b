// Checkpoints: round trip, clear errors on corrupt / truncated / mismatched files, and a resumed
// run that is bit-identical to an uninterrupted one with the same checkpoint schedule.
#include <catch2/catch.hpp>
#include <filesystem>

#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/callbacks.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/trainer.hpp"
#include "rl_test_network.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::rl;
namespace fs = std::filesystem;

namespace {
TrainConfig small_train_config() {
  TrainConfig c;
  c.seed = 11;
  c.num_envs = 3;
  c.num_threads = 2;
  c.ppo.n_steps = 16;
  c.ppo.batch_size = 16;
  c.ppo.n_epochs = 2;
  c.network = test::small_network();
  c.checkpoint_every = 2;
  c.total_env_steps = 1'000'000;
  c.curriculum.window_episodes = 8;
  c.curriculum.min_episodes_per_stage = 8;
  c.curriculum.success_threshold = 0.05;  // promotions happen, so the curriculum state matters
  return c;
}
WorldSet worlds(const TrainConfig& c) {
  const auto files = test::json_files(test::bundled_dir());
  REQUIRE(!files.empty());
  return make_worlds({load_scenario(files.front())}, c.env);
}
//! Keeps the checkpoint of the last boundary in memory.
struct Capture : TrainCallback {
  Checkpoint last;
  void on_checkpoint(Trainer& t) override { last = t.checkpoint("{}"); }
};
}  // namespace

TEST_CASE("A resumed run is bit-identical to an uninterrupted one", "[checkpoint][resume]") {
  const TrainConfig config = small_train_config();
  Trainer uninterrupted(config, worlds(config));
  const TrainProgress a = uninterrupted.train(StopAfterUpdates(6));

  const fs::path dir = test::fresh_dir("parkbench_test_resume");
  {
    Trainer first(config, worlds(config));
    first.train(StopAfterUpdates(4), SaveCheckpoints(dir, "{}"));
  }
  const fs::path latest = latest_checkpoint(dir);
  CHECK(latest.filename() == "update_00000004.pbck");
  Trainer resumed(config, worlds(config));
  resumed.restore(load_checkpoint(latest), latest.string());
  CHECK(resumed.updates() == 4);
  const TrainProgress b = resumed.train(StopAfterUpdates(2));

  CHECK(b.update == a.update);
  CHECK(b.env_steps == a.env_steps);
  CHECK(b.episodes == a.episodes);
  CHECK(b.stage == a.stage);
  CHECK(b.success_rate == a.success_rate);
  CHECK(b.ppo.policy_loss == a.ppo.policy_loss);
  const bool same_weights = resumed.network().parameters() == uninterrupted.network().parameters();
  CHECK(same_weights);
  fs::remove_all(dir);
}

TEST_CASE("Training is bit-identical for any thread count", "[checkpoint][threads]") {
  // The PPO minibatch is split into a fixed number of shards (kPpoShards) whatever the thread
  // count, and the shard gradients are summed in order; the envs own their state per index.
  TrainConfig config = small_train_config();
  config.ppo.batch_size = 23;  // uneven shards, and a short last minibatch (48 = 23 + 23 + 2)
  config.num_threads = 1;
  Trainer one(config, worlds(config));
  const TrainProgress a = one.train(StopAfterUpdates(3));
  config.num_threads = 3;
  Trainer three(config, worlds(config));
  const TrainProgress b = three.train(StopAfterUpdates(3));
  CHECK(b.env_steps == a.env_steps);
  CHECK(b.ppo.policy_loss == a.ppo.policy_loss);
  CHECK(b.ppo.value_loss == a.ppo.value_loss);
  const bool same_weights = one.network().parameters() == three.network().parameters();
  CHECK(same_weights);
  CHECK(one.network().parameters().allFinite());
}

TEST_CASE("Checkpoint round trip keeps every field", "[checkpoint]") {
  const TrainConfig config = small_train_config();
  Trainer trainer(config, worlds(config));
  Capture capture;
  trainer.train(StopAfterUpdates(2), capture);
  const Checkpoint& c = capture.last;
  const Checkpoint d = deserialize_checkpoint(serialize_checkpoint(c), "memory");
  CHECK(d.network == c.network);
  CHECK(d.optimizer == c.optimizer);
  CHECK(d.network_config == trainer.network_config());
  CHECK(d.trainer.updates == 2);
  CHECK(d.trainer.env_steps == c.trainer.env_steps);
  for (int i = 0; i < 4; ++i) CHECK(d.trainer.rng[i] == c.trainer.rng[i]);
  CHECK(d.curriculum.stage == c.curriculum.stage);
  CHECK(d.curriculum.window == c.curriculum.window);
  CHECK(d.env.vehicle.wheelbase == config.env.vehicle.wheelbase);
  CHECK(d.env.goal_heading_tol_rad == config.env.goal_heading_tol_rad);  // %.17g round-trips
  CHECK(d.chunking.horizon == 4);
  CHECK(d.config_json == "{}");
  CHECK_FALSE(d.is_policy());
  const Checkpoint p = deserialize_checkpoint(serialize_checkpoint(trainer.export_policy()), "p");
  CHECK(p.is_policy());
  CHECK(p.network == c.network);
}

TEST_CASE("Corrupt, truncated and mismatched checkpoints give clear errors", "[checkpoint]") {
  const TrainConfig config = small_train_config();
  Trainer trainer(config, worlds(config));
  const std::string bytes = serialize_checkpoint(trainer.checkpoint());

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5A;
  REQUIRE_THROWS_WITH(deserialize_checkpoint(flipped, "ck.pbck"),
                      Catch::Contains("ck.pbck") && Catch::Contains("checksum"));
  REQUIRE_THROWS_WITH(deserialize_checkpoint(bytes.substr(0, bytes.size() - 100), "ck.pbck"),
                      Catch::Contains("truncated"));
  REQUIRE_THROWS_WITH(deserialize_checkpoint(bytes.substr(0, 6), "ck.pbck"),
                      Catch::Contains("truncated"));
  std::string magic = bytes;
  magic[0] = 'X';
  REQUIRE_THROWS_WITH(deserialize_checkpoint(magic, "ck.pbck"), Catch::Contains("bad magic"));
  std::string version = bytes;
  version[8] = 9;
  REQUIRE_THROWS_WITH(deserialize_checkpoint(version, "ck.pbck"),
                      Catch::Contains("version 9 is not supported"));

  TrainConfig other = config;
  other.network.embed_dim = 8;
  Trainer mismatched(other, worlds(other));
  REQUIRE_THROWS_WITH(mismatched.restore(deserialize_checkpoint(bytes, "ck.pbck"), "ck.pbck"),
                      Catch::Contains("ck.pbck: network.embed_dim = 16 in the checkpoint, 8"));
  TrainConfig wheel = config;
  wheel.env.vehicle.wheelbase = 2.8;
  Trainer other_car(wheel, worlds(wheel));
  REQUIRE_THROWS_WITH(other_car.restore(deserialize_checkpoint(bytes, "ck.pbck"), "ck.pbck"),
                      Catch::Contains("env.vehicle.wheelbase = 3 in the checkpoint, 2.8"));
  // Reward weights may change on resume (reshaping); they are reported, not refused.
  TrainConfig reshaped = config;
  reshaped.env.reward.direction_change = -0.05;
  Trainer reshaped_trainer(reshaped, worlds(reshaped));
  const std::vector<std::string> changes =
      reshaped_trainer.restore(deserialize_checkpoint(bytes, "ck.pbck"), "ck.pbck");
  REQUIRE(changes.size() == 1);
  CHECK_THAT(changes[0], Catch::Contains("env.reward.direction_change"));
  CHECK(reshaped_trainer.updates() == trainer.updates());
  REQUIRE_THROWS_WITH(
      trainer.restore(deserialize_checkpoint(serialize_checkpoint(trainer.export_policy()), "p"),
                      "p"),
      Catch::Contains("exported policy"));

  const fs::path dir = test::fresh_dir("parkbench_test_ckpt_errors");
  REQUIRE_THROWS_WITH(latest_checkpoint(dir), Catch::Contains("no checkpoint"));
  REQUIRE_THROWS_WITH(load_checkpoint(dir / "missing.pbck"), Catch::Contains("missing.pbck"));
  fs::remove_all(dir);
}

TEST_CASE("A resume starts from the newest checkpoint on a boundary", "[checkpoint][resume]") {
  const fs::path dir = test::fresh_dir("parkbench_test_ckpt_resume_point");
  REQUIRE_THROWS_WITH(resume_checkpoint(dir, 3), Catch::Contains("no checkpoint"));
  fs::create_directories(dir / "checkpoints");
  auto touch = [&](std::int64_t updates) { std::ofstream(checkpoint_path(dir, updates)) << "x"; };
  touch(5);  // a stop between boundaries, nothing earlier kept
  std::ofstream(dir / "checkpoints" / "update_notanumber.pbck") << "x";
  std::ofstream(dir / "checkpoints" / "update_00000009.pbck.tmp.1") << "x";
  ResumePoint p = resume_checkpoint(dir, 3);
  CHECK(p.file == checkpoint_path(dir, 5));
  CHECK(p.updates == 5);
  CHECK_FALSE(p.exact);
  CHECK(p.newer.empty());
  touch(3);
  touch(6);
  touch(8);  // the stop: 7 and 8 run again from 6
  p = resume_checkpoint(dir, 3);
  CHECK(p.file == checkpoint_path(dir, 6));
  CHECK(p.updates == 6);
  CHECK(p.exact);
  CHECK(p.newer == checkpoint_path(dir, 8));
  touch(9);  // on a boundary and the newest
  p = resume_checkpoint(dir, 3);
  CHECK(p.file == checkpoint_path(dir, 9));
  CHECK(p.exact);
  CHECK(p.newer.empty());
  p = resume_checkpoint(dir, 0);  // no periodic checkpoints: the newest, not exact
  CHECK(p.file == checkpoint_path(dir, 9));
  CHECK_FALSE(p.exact);
  fs::remove_all(dir);
}

TEST_CASE("A checkpoint from before point selection and charge_remaining_time loads as before",
          "[checkpoint]") {
  // Written by the first training run (PBCKPT v1 without env.observation.selection).
  const fs::path old = test::repo_dir() / "tests/data/checkpoint_v1_nearest.pbck";
  if (!fs::exists(old)) {
    WARN(old << " not found; skipped");
    return;
  }
  const Checkpoint c = load_checkpoint(old);
  CHECK(c.env.observation.selection == PointSelection::Nearest);
  CHECK_FALSE(c.env.reward.charge_remaining_time);
  CHECK(c.trainer.updates == 4876);
  const fs::path dir = test::fresh_dir("parkbench_ckpt_legacy");
  save_checkpoint(dir / "again.pbck", c);
  CHECK(load_checkpoint(dir / "again.pbck").env.observation.selection == PointSelection::Nearest);
  Checkpoint sectors = c;
  sectors.env.observation.selection = PointSelection::Sectors;
  sectors.env.reward.charge_remaining_time = true;
  save_checkpoint(dir / "sectors.pbck", sectors);
  const Checkpoint back = load_checkpoint(dir / "sectors.pbck");
  CHECK(back.env.observation.selection == PointSelection::Sectors);
  CHECK(back.env.reward.charge_remaining_time);
}

TEST_CASE("A checkpoint whose checksum holds but whose values are invalid is refused",
          "[checkpoint]") {
  // A hand-made or foreign file passes the checksum with any values: validated like a
  // config file, the error names the file and the field.
  const TrainConfig config = small_train_config();
  Trainer trainer(config, worlds(config));
  Checkpoint bad = trainer.checkpoint();
  bad.env.vehicle.wheelbase = -1.0;
  REQUIRE_THROWS_WITH(deserialize_checkpoint(serialize_checkpoint(bad), "bad.pbck"),
                      Catch::Contains("bad.pbck") && Catch::Contains("wheelbase"));
  bad = trainer.checkpoint();
  bad.chunking.horizon = 0;
  REQUIRE_THROWS_WITH(deserialize_checkpoint(serialize_checkpoint(bad), "bad.pbck"),
                      Catch::Contains("bad.pbck") && Catch::Contains("horizon"));
}

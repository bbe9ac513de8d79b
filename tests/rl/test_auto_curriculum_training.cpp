// The trainer with the automatic curriculum and validation: a resumed run is bit-identical to
// an uninterrupted one (the per-group state and the best validation travel in the checkpoint),
// results do not depend on the thread count, best.pbck follows the validation, checkpoints of
// runs without these features keep their five sections, and training configs that reach into
// the validation or test seed ranges are rejected.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "parkbench/generator/scene_generator.hpp"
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
TrainConfig auto_config() {
  TrainConfig c;
  c.seed = 5;
  c.num_envs = 3;
  c.num_threads = 2;
  c.ppo.n_steps = 16;
  c.ppo.batch_size = 16;
  c.ppo.n_epochs = 2;
  c.network = test::small_network();
  c.checkpoint_every = 2;
  c.total_env_steps = 1'000'000;
  c.auto_curriculum.enabled = true;
  c.auto_curriculum.window_episodes = 4;
  c.auto_curriculum.min_episodes = 4;
  // Loose goal tolerances, so that early stages succeed often and groups move within the few
  // updates of a test (promoted where spawns are near, demoted where they are far).
  c.env.goal_position_tol_m = 2.0;
  c.env.goal_heading_tol_rad = deg_to_rad(60.0);
  c.validation.every_updates = 2;
  c.validation.max_episode_steps = 60;
  return c;
}

std::vector<Scenario> bundled() {
  std::vector<Scenario> scenes;
  for (const auto& file : test::json_files(test::bundled_dir()))
    scenes.push_back(load_scenario(file));
  REQUIRE(scenes.size() == 5);
  return scenes;
}

//! Worlds 0-2: family a (levels 0, 1), worlds 3-4: family b.
SceneGroups groups() {
  SceneGroups g;
  g.groups = {{"a/easy", "a", 0}, {"a/hard", "a", 1}, {"b/easy", "b", 0}};
  g.scenario_group = {0, 0, 1, 2, 2};
  return g;
}

std::unique_ptr<Trainer> make_trainer(const TrainConfig& c) {
  const std::vector<Scenario> scenes = bundled();
  auto t = std::make_unique<Trainer>(c, make_worlds(scenes, c.env), groups());
  t->set_validation_scenes(make_worlds({scenes[1], scenes[4]}, c.env));
  return t;
}

//! Every progress the trainer reports, for comparison.
struct Record : TrainCallback {
  std::vector<TrainProgress> all;
  bool on_update(Trainer&, const TrainProgress& p) override {
    all.push_back(p);
    return false;
  }
};

void check_same(const TrainProgress& a, const TrainProgress& b) {
  CHECK(a.update == b.update);
  CHECK(a.env_steps == b.env_steps);
  CHECK(a.episodes == b.episodes);
  CHECK(a.ppo.policy_loss == b.ppo.policy_loss);
  REQUIRE(a.groups.size() == b.groups.size());
  for (std::size_t g = 0; g < a.groups.size(); ++g) {
    CHECK(a.groups[g].stage == b.groups[g].stage);
    CHECK(a.groups[g].success_rate == b.groups[g].success_rate);
    CHECK(a.groups[g].share == b.groups[g].share);
  }
  CHECK(a.validation.update == b.validation.update);
  CHECK(a.validation.success_rate == b.validation.success_rate);
  CHECK(a.validation.best_update == b.validation.best_update);
}
}  // namespace

TEST_CASE("Auto curriculum: a resumed run is bit-identical to an uninterrupted one",
          "[auto_curriculum][checkpoint][resume]") {
  const TrainConfig config = auto_config();
  auto uninterrupted = make_trainer(config);
  Record all;
  uninterrupted->train(StopAfterUpdates(10), all);
  REQUIRE(all.all.size() == 10);
  // The groups moved, so the state in the checkpoint matters.
  int moves = 0;
  for (std::size_t k = 1; k < all.all.size(); ++k)
    for (std::size_t g = 0; g < 3; ++g)
      moves += all.all[k].groups[g].stage != all.all[k - 1].groups[g].stage;
  CHECK(moves > 0);
  CHECK(all.all.back().validation.update == 10);

  const fs::path dir = test::fresh_dir("parkbench_test_auto_resume");
  {
    auto first = make_trainer(config);
    first->train(StopAfterUpdates(6), SaveCheckpoints(dir, "{}"));
  }
  const fs::path latest = latest_checkpoint(dir);
  const Checkpoint saved = load_checkpoint(latest);
  CHECK(saved.extra_sections.count("auto_curriculum") == 1);
  CHECK(saved.extra_sections.count("validation") == 1);
  auto resumed = make_trainer(config);
  resumed->restore(saved, latest.string());
  REQUIRE(resumed->updates() == 6);
  Record rest;
  resumed->train(StopAfterUpdates(4), rest);
  REQUIRE(rest.all.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) check_same(rest.all[k], all.all[6 + k]);
  CHECK(resumed->network().parameters() == uninterrupted->network().parameters());
  CHECK(resumed->auto_curriculum()->serialize_state() ==
        uninterrupted->auto_curriculum()->serialize_state());
  fs::remove_all(dir);
}

TEST_CASE("Auto curriculum: training does not depend on the thread count",
          "[auto_curriculum][threads]") {
  TrainConfig one = auto_config();
  one.num_threads = 1;
  TrainConfig three = auto_config();
  three.num_threads = 3;
  auto a = make_trainer(one);
  auto b = make_trainer(three);
  Record ra, rb;
  a->train(StopAfterUpdates(6), ra);
  b->train(StopAfterUpdates(6), rb);
  for (std::size_t k = 0; k < 6; ++k) check_same(ra.all[k], rb.all[k]);
  CHECK(a->network().parameters() == b->network().parameters());
}

TEST_CASE("Validation: best.pbck is the best validated policy, progress.csv has the columns",
          "[validation]") {
  const TrainConfig config = auto_config();
  const fs::path dir = test::fresh_dir("parkbench_test_validation");
  auto t = make_trainer(config);
  Record r;
  t->train(StopAfterUpdates(6), ProgressCsv(dir / "progress.csv", *t), SaveCheckpoints(dir, "{}"),
           r);
  int validations = 0;
  for (const TrainProgress& p : r.all) {
    CHECK(p.validation.ran == (p.update % 2 == 0));
    validations += p.validation.ran;
    if (p.validation.ran) {
      CHECK(p.validation.group_success.size() == 1);
      CHECK(p.validation.best_success >= p.validation.success_rate);
    }
  }
  CHECK(validations == 3);
  // The first validation is always a new best: best.pbck exists and is an exported policy of
  // the best update.
  REQUIRE(fs::exists(dir / "best.pbck"));
  const Checkpoint best = load_checkpoint(dir / "best.pbck");
  CHECK(best.is_policy());
  CHECK(best.trainer.updates == r.all.back().validation.best_update);
  // validate_policy() is deterministic and does not disturb training.
  CHECK(t->validate_policy() == t->validate_policy());

  std::ifstream csv(dir / "progress.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  CHECK(header.find(",a/easy:stage,a/easy:success,a/easy:share,a/hard:stage") != std::string::npos);
  CHECK(header.find(",val_update,val_success,val_best,val_best_update,val:validation") !=
        std::string::npos);
  auto columns = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  CHECK(columns(header) == columns(row));
  fs::remove_all(dir);

  // Without validation scenes the trainer refuses to start.
  Trainer bare(config, make_worlds(bundled(), config.env), groups());
  CHECK_THROWS_WITH(bare.train(StopAfterUpdates(1)), Catch::Contains("set_validation_scenes"));
}

TEST_CASE("Runs without the new features write the five sections as before", "[checkpoint]") {
  TrainConfig c = auto_config();
  c.auto_curriculum.enabled = false;
  c.validation.every_updates = 0;
  Trainer t(c, make_worlds(bundled(), c.env));
  t.train(StopAfterUpdates(1));
  const Checkpoint ck = t.checkpoint("{}");
  CHECK(ck.extra_sections.empty());
  const std::string bytes = serialize_checkpoint(ck);
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 12, sizeof count);
  CHECK(count == 5);
  CHECK(deserialize_checkpoint(bytes, "x").extra_sections.empty());
  // Extra sections round-trip.
  Checkpoint with = ck;
  with.extra_sections["auto_curriculum"] = "a 1 1 0 0 0 -\n";
  const Checkpoint back = deserialize_checkpoint(serialize_checkpoint(with), "x");
  CHECK(back.extra_sections == with.extra_sections);
  CHECK(back.network == with.network);
}

TEST_CASE("Training scenes must come from the training seed range", "[config][seeds]") {
  TrainConfig c;
  c.scenes.generated.push_back({"rear_in", "", 0, 10});
  c.scenes.generated.push_back({"parallel", "hard", parkbench::kValidationSeedBegin - 1, 10});
  CHECK_NOTHROW(c.validate());
  c.scenes.generated.push_back({"angled", "", parkbench::kValidationSeedBegin, 10});
  CHECK_THROWS_WITH(c.validate(),
                    Catch::Contains("TrainConfig.scenes.generated[2].seed = 1000000") &&
                        Catch::Contains("training seed range"));
  c.scenes.generated.back().seed = parkbench::kTestSeedBegin + 5;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("training seed range"));
  c.scenes.generated.back() = {"garage", "", 3, 10};
  CHECK_THROWS_WITH(
      c.validate(),
      Catch::Contains("family = garage: is not one of rear_in, head_in, parallel, angled"));
  c.scenes.generated.back() = {"rear_in", "", 0, 10};
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("repeats generated[0]"));
  c.scenes.generated.pop_back();

  // Validation: the validation range only, generated sets only.
  c.validation.every_updates = 10;
  c.validation.scenes.generated.push_back({"rear_in", "", 7, 10});
  CHECK_THROWS_WITH(c.validate(),
                    Catch::Contains("TrainConfig.validation.scenes.generated[0].seed = 7") &&
                        Catch::Contains("validation seed range"));
  c.validation.scenes.generated[0].seed = parkbench::kTestSeedBegin;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("validation seed range"));
  c.validation.scenes.generated[0].seed = parkbench::kValidationSeedBegin;
  CHECK_NOTHROW(c.validate());
  c.validation.scenes.folders.push_back("../shared/parkbench/rear_in");
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("generated validation sets only"));
}

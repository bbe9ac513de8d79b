// The training recipe's configs: configs/generalist.json, the smoke fixture and the experiments'
// variants of it (overrides of the recipe) train on training seeds only, validate on validation
// seeds only, and never read a scene folder (ParkBench stays out).
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "parkbench/core/seed_ranges.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/rl/train_config.hpp"
#include "test_support.hpp"

using namespace parkbench;
namespace fs = std::filesystem;

namespace {
// The shipped recipe, the test fixture, and the experiments' variants (overrides of the recipe).
// "v2" is the run of experiments/generalist/: the first recipe (1200 scenes, no action mask, 10
// epochs of minibatches of 256), the base of its recorded variants.
fs::path recipe_config(const std::string& name) {
  if (name == "generalist") return test::repo_dir() / "configs/generalist.json";
  if (name == "v2") return test::repo_dir() / "experiments/generalist/config.json";
  if (name == "generalist_smoke") return test::repo_dir() / "tests/data/generalist_smoke.json";
  return test::repo_dir() / "experiments" / name / "config.json";
}
}  // namespace

TEST_CASE("configs/generalist.json: all four families, training seeds only, no ParkBench",
          "[pipeline][config]") {
  for (const char* name : {"generalist", "v2", "generalist_v1", "generalist_smoke",
                           "generalist_dagger", "generalist_dagger_bc1", "generalist_dagger_starts",
                           "generalist_seed1", "real_lots_demos", "generalist_real_lots"}) {
    INFO(name);
    const rl::TrainConfig c = io::load_config<rl::TrainConfig>(recipe_config(name));  // validates
    CHECK(c.scenes.folders.empty());  // ParkBench (or any folder) stays out
    CHECK(c.expert.enabled);
    CHECK(c.auto_curriculum.enabled);
    CHECK(c.validation.enabled());
    for (const rl::GeneratedScenes& g : c.scenes.generated)
      CHECK(g.seed < parkbench::kValidationSeedBegin);
    for (const rl::GeneratedScenes& g : c.validation.scenes.generated) {
      CHECK(g.seed >= parkbench::kValidationSeedBegin);
      CHECK(g.seed < parkbench::kTestSeedBegin);
    }
  }
  const rl::TrainConfig g = io::load_config<rl::TrainConfig>(recipe_config("generalist"));
  std::set<std::string> families;
  std::set<std::string> dead_ends;
  for (const rl::GeneratedScenes& s : g.scenes.generated) {
    families.insert(s.family);
    if (s.level == "dead_end") dead_ends.insert(s.family);
  }
  CHECK(families == std::set<std::string>{"angled", "head_in", "parallel", "rear_in"});
  CHECK(dead_ends == families);  // every family also learns the aisle's dead end
  // The recipe is the run that made it: experiments/generalist_real_lots/.
  CHECK(nlohmann::json(g) ==
        nlohmann::json(io::load_config<rl::TrainConfig>(recipe_config("generalist_real_lots"))));
  CHECK(g.env.action_mask == ActionMaskKind::Exact);
  // The DAgger candidate is v2 plus its rounds, nothing else: their effect is measured alone.
  nlohmann::json v2 = io::load_config<rl::TrainConfig>(recipe_config("v2")),
                 with_rounds = io::load_config<rl::TrainConfig>(recipe_config("generalist_dagger"));
  CHECK(with_rounds["dagger"]["every_updates"].get<int>() > 0);
  with_rounds.erase("dagger");
  CHECK(with_rounds == v2);
}

TEST_CASE("The generalist ablation configs are v2 with one change each", "[pipeline][config]") {
  const nlohmann::json v2 = io::load_config<rl::TrainConfig>(recipe_config("v2"));
  // The sections and keys (two levels deep) in which a config's effective JSON differs from v2's.
  const auto changed = [&](const char* name) {
    const nlohmann::json c = io::load_config<rl::TrainConfig>(recipe_config(name));  // validates
    std::set<std::string> paths;
    for (const nlohmann::json& op : nlohmann::json::diff(v2, c)) {
      const std::string path = op["path"].get<std::string>();
      const std::size_t first_end = path.find('/', 1);
      paths.insert(path.substr(
          0, first_end == std::string::npos ? first_end : path.find('/', first_end + 1)));
    }
    return paths;
  };
  // The recipe now: v2 with 4 epochs of minibatches of 512 (experiments/sample_efficiency), the
  // action mask and the car parks in training and validation (experiments/generalist_real_lots).
  CHECK(changed("generalist") == std::set<std::string>{"/ppo/batch_size", "/ppo/n_epochs",
                                                       "/env/action_mask", "/scenes/generated",
                                                       "/validation/scenes"});
  CHECK(changed("generalist_seed1") == std::set<std::string>{"/seed"});
  // One primitive per decision instead of v2's chunks of 4; the demonstrations replay either way.
  CHECK(changed("generalist_no_chunking") == std::set<std::string>{"/chunking/horizon"});
  CHECK(
      io::load_config<rl::TrainConfig>(recipe_config("generalist_no_chunking")).chunking.horizon ==
      1);
  // The paper's global 8 stages with v2's gate (0.8 over 100 episodes, at least 100 in a stage)
  // and a per-stage cap, instead of per-group stages.
  CHECK(changed("generalist_fixed_curriculum") ==
        std::set<std::string>{"/auto_curriculum", "/curriculum/max_stage_env_steps",
                              "/curriculum/min_episodes_per_stage", "/curriculum/window_episodes"});
  // No expert: no demonstrations, no cloning, so the paper's rollout stages.
  CHECK(changed("generalist_no_demos") ==
        std::set<std::string>{"/curriculum/stages", "/expert", "/ppo/bc_coef"});
  // The recovery-start run is the cloning-weight run (v2 + rounds, bc_coef 1.0) plus the share.
  nlohmann::json starts =
      io::load_config<rl::TrainConfig>(recipe_config("generalist_dagger_starts"));
  CHECK(starts["dagger"]["start_fraction"].get<double>() > 0.0);
  starts["dagger"].erase("start_fraction");
  CHECK(starts ==
        nlohmann::json(io::load_config<rl::TrainConfig>(recipe_config("generalist_dagger_bc1"))));
  const rl::TrainConfig no_demos =
      io::load_config<rl::TrainConfig>(recipe_config("generalist_no_demos"));
  CHECK_FALSE(no_demos.expert.enabled);
  CHECK(no_demos.auto_curriculum.enabled);
  for (const CurriculumStage& stage : no_demos.curriculum.stages)
    CHECK(stage.mode != StartMode::Demonstration);
}

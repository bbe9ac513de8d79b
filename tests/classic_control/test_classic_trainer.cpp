// PPO on the classic-control tasks: the CI proof that our PPO reaches the RL Zoo's CartPole-v1
// result (>= 475 within 100 k steps, one fixed seed; named "PPO learns ..." so that the ASan run
// of .ci/run leaves it out as it does the parking learning test), determinism, the committed
// configs equal the built-in Zoo values, and bad configs (the command line, parkbench_ppo_check, is
// tests/tools/test_training_cli.cpp's).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/classic_control/classic_config_json.hpp"
#include "parkbench/classic_control/classic_trainer.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::classic_control;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
fs::path configs_dir() { return test::bundled_dir().parent_path() / "configs"; }

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path file = fs::temp_directory_path() / ("parkbench_test_classic_" + name + ".json");
  std::ofstream(file) << text;
  return file;
}

}  // namespace

TEST_CASE("PPO learns CartPole-v1 within 100k steps (RL Zoo hyper-parameters)",
          "[classic][learning]") {
  ClassicTrainConfig config = ClassicTrainConfig::zoo("cartpole");
  config.seed = 1;
  config.eval_every_steps = 0;  // only the final evaluation
  ClassicTrainer trainer(config);
  const ClassicEval eval = trainer.train();
  INFO("eval " << eval.mean_return << " +- " << eval.std_return);
  CHECK(trainer.env_steps() == 100'096);  // 391 rollouts of 8 x 32, as SB3's learn()
  CHECK(eval.episodes == 20);
  CHECK(eval.mean_return >= 475.0);
}

TEST_CASE("classic training is deterministic in the seed and the thread count", "[classic]") {
  for (const std::string env : {"cartpole", "acrobot"}) {
    INFO(env);
    ClassicTrainConfig config = ClassicTrainConfig::zoo(env);
    config.total_env_steps = 2 * config.num_envs * config.ppo.n_steps;
    config.ppo.n_epochs = 2;
    config.eval_every_steps = 0;
    config.eval_episodes = 2;
    config.seed = 5;
    ClassicTrainer a(config);
    const ClassicEval ea = a.train();
    config.num_threads = 2;
    ClassicTrainer b(config);
    const ClassicEval eb = b.train();
    CHECK(a.network().parameters() == b.network().parameters());
    CHECK(ea.mean_return == eb.mean_return);
    CHECK(a.observation_stats().mean() == b.observation_stats().mean());
    config.seed = 6;
    ClassicTrainer c(config);
    c.train();
    CHECK(a.network().parameters() != c.network().parameters());
    // Acrobot normalises observations (VecNormalize): the statistics moved off their start.
    if (env == "acrobot") CHECK(a.observation_stats().count() > 1000.0);
    if (env == "cartpole") CHECK(a.observation_stats().count() == 1e-4);
  }
}

TEST_CASE("the committed configs hold the RL Zoo's values", "[classic][config]") {
  for (const std::string env : {"cartpole", "acrobot"}) {
    INFO(env);
    const fs::path file = configs_dir() / (env + ".json");
    REQUIRE(fs::exists(file));
    const json committed = load_classic_config(file, env);
    const json builtin = ClassicTrainConfig::zoo(env);
    CHECK(committed.dump() == builtin.dump());
  }
  const ClassicTrainConfig cartpole = ClassicTrainConfig::zoo("cartpole");
  CHECK(cartpole.ppo.learning_rate_schedule == rl::Schedule::Linear);
  CHECK(cartpole.ppo.learning_rate == 1e-3);
  CHECK(cartpole.ppo.clip_range_schedule == rl::Schedule::Linear);
  CHECK_FALSE(cartpole.normalize_observations);
  const ClassicTrainConfig acrobot = ClassicTrainConfig::zoo("acrobot");
  CHECK(acrobot.normalize_observations);
  CHECK(acrobot.normalize_rewards);
  CHECK(acrobot.ppo.batch_size == 64);  // SB3's default, the Zoo sets none
  CHECK(acrobot.ppo.learning_rate_schedule == rl::Schedule::Constant);
}

TEST_CASE("bad classic configs name the key", "[classic][config]") {
  auto fails = [](const std::string& env, const std::string& text, const std::string& expected) {
    INFO(text);
    const fs::path file = write_config("bad", text);
    REQUIRE_THROWS_WITH(load_classic_config(file, env),
                        Catch::Contains(expected) && Catch::Contains(file.string()));
    fs::remove(file);
  };
  fails("cartpole", R"({"acrobot": {"max_episode_steps": 200}})", "'classic/acrobot'");
  fails("acrobot", R"({"cartpole": {}})", "belongs to env 'cartpole'");
  fails("cartpole", R"({"env": "acrobot"})", "does not match --env cartpole");
  fails("cartpole", R"({"num_env": 8})", "num_env");
  fails("cartpole", R"({"cartpole": {"max_steps": 10}})", "cartpole/max_steps");
  fails("cartpole", R"({"ppo": {"learning_rate": "lin_-1e-3"}})", "ppo/learning_rate");
  fails("cartpole", R"({"ppo": {"clip_range": "lin_nan"}})", "ppo/clip_range");
  fails("cartpole", R"({"ppo": {"learning_rate": -0.001}})", "learning_rate = -0.001");
  fails("cartpole", R"({"total_env_steps": -5})", "total_env_steps");
  fails("acrobot", R"({"clip_observations": 0})", "clip_observations = 0");
  REQUIRE_THROWS_WITH(ClassicTrainConfig::zoo("pendulum"),
                      Catch::Contains("unknown env 'pendulum'"));
}

// PPO on the classic-control tasks: the CI proof that our PPO reaches the RL Zoo's CartPole-v1
// result (>= 475 within 100 k steps, one fixed seed; named "PPO learns ..." so that the ASan run
// of .ci/run leaves it out as it does the parking learning test), determinism, the committed
// configs equal the built-in Zoo values, and bad configs and CLI input.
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

using Run = test::CommandRun;
Run run_train(const std::string& arguments) {
  return test::run_command((test::bin_dir() / "parkbench_train").string() + " " + arguments);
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

TEST_CASE("parkbench_train --env: outputs and bad input", "[classic][cli]") {
  if (!fs::exists(test::bin_dir() / "parkbench_train")) {
    WARN("parkbench_train not built; skipping");
    return;
  }
  const fs::path out = fs::temp_directory_path() / "parkbench_test_classic_run";
  fs::remove_all(out);
  const fs::path small =
      write_config("small", R"({"env": "cartpole", "total_env_steps": 512, "eval_every_steps": 256,
                   "eval_episodes": 3, "ppo": {"n_steps": 32, "batch_size": 128}})");
  const Run ok = run_train("--env cartpole --config " + small.string() + " --out " + out.string() +
                           " --seed 3");
  INFO(ok.output);
  REQUIRE(ok.code == 0);
  const json summary = json::parse(io::read_file(out / "summary.json"));
  for (const char* key :
       {"env", "seed", "steps", "eval_episodes", "eval_mean_return", "eval_std_return", "wall_s"})
    CHECK(summary.contains(key));
  CHECK(summary.at("env") == "cartpole");
  CHECK(summary.at("seed") == 3);
  CHECK(summary.at("steps") == 512);
  CHECK(summary.at("eval_episodes") == 3);
  const std::string progress = io::read_file(out / "progress.csv");
  CHECK(progress.rfind("update,env_steps,", 0) == 0);
  CHECK(std::count(progress.begin(), progress.end(), '\n') == 3);  // header + 2 updates
  CHECK(fs::exists(out / "config.json"));

  Run bad = run_train("--env pendulum --out " + out.string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Catch::Contains("--env: pendulum not in {cartpole,acrobot}"));
  const fs::path other = write_config("other", R"({"acrobot": {}})");
  bad = run_train("--env cartpole --config " + other.string() + " --out " + out.string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Catch::Contains("classic/acrobot"));
  const fs::path neg = write_config("neg", R"({"ppo": {"clip_range": "lin_-0.2"}})");
  bad = run_train("--env acrobot --config " + neg.string() + " --out " + out.string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Catch::Contains("ppo/clip_range"));
  bad = run_train("--env cartpole --out " + out.string() + " --seed -4");
  CHECK(bad.code == 1);
  bad = run_train("--env cartpole --scenarios scenarios --out " + out.string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Catch::Contains("--scenarios does not apply"));
  for (const fs::path& f : {small, other, neg}) fs::remove(f);
  fs::remove_all(out);
}

// The training tools' command lines: parkbench_ppo_check (PPO on CartPole / Acrobot) writes its
// run folder and refuses bad input with an error naming the flag, and parkbench_train's moved
// flags (--env, --bc-epochs, --bc-lr) fail naming what replaced them. Each bad command line
// exits 1 before any work.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
namespace test = parkbench::test;
using nlohmann::json;

namespace {

test::CommandRun run_tool(const std::string& tool, const std::string& arguments) {
  return test::run_command("'" + (test::bin_dir() / tool).string() + "' " + arguments);
}

bool built(const std::string& tool) {
  if (fs::exists(test::bin_dir() / tool)) return true;
  test::report_skip(tool + " not built (PARKBENCH_BUILD_TOOLS=OFF)");
  return false;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

}  // namespace

TEST_CASE("parkbench_ppo_check: the run folder's files", "[tools][ppo_check]") {
  if (!built("parkbench_ppo_check")) return;
  const test::TempDir dir("ppo_check");
  const fs::path small = dir.write("small.json", R"({"env": "cartpole", "total_env_steps": 512,
                   "eval_every_steps": 256, "eval_episodes": 3,
                   "ppo": {"n_steps": 32, "batch_size": 128}})");
  const fs::path out = dir.path / "run";
  const auto ok = run_tool("parkbench_ppo_check", "--env cartpole --config " + quoted(small) +
                                                      " --out " + quoted(out) + " --seed 3");
  INFO(ok.output);
  REQUIRE(ok.code == 0);
  const json summary = json::parse(parkbench::io::read_file(out / "summary.json"));
  for (const char* key :
       {"env", "seed", "steps", "eval_episodes", "eval_mean_return", "eval_std_return", "wall_s"})
    CHECK(summary.contains(key));
  CHECK(summary.at("env") == "cartpole");
  CHECK(summary.at("seed") == 3);
  CHECK(summary.at("steps") == 512);
  CHECK(summary.at("eval_episodes") == 3);
  const std::string progress = parkbench::io::read_file(out / "progress.csv");
  CHECK(progress.rfind("update,env_steps,", 0) == 0);
  CHECK(std::count(progress.begin(), progress.end(), '\n') == 3);  // header + 2 updates
  const json config = json::parse(parkbench::io::read_file(out / "config.json"));
  CHECK(config.at("seed") == 3);
  CHECK(config.at("total_env_steps") == 512);

  // The same folder again: it holds a run, and nothing in it changes.
  const std::string before = parkbench::io::read_file(out / "summary.json");
  const auto again = run_tool("parkbench_ppo_check", "--env cartpole --out " + quoted(out));
  CHECK(again.code == 1);
  CHECK_THAT(again.output, Catch::Contains("--out '" + out.string() + "' holds a run"));
  CHECK(parkbench::io::read_file(out / "summary.json") == before);

  // --print-config: the effective config, no folder made.
  const fs::path unused = dir.path / "unused";
  const auto printed = run_tool("parkbench_ppo_check",
                                "--env acrobot --seed 7 --total-steps 999 "
                                "--print-config");
  INFO(printed.output);
  REQUIRE(printed.code == 0);
  const json effective = json::parse(printed.output);
  CHECK(effective.at("seed") == 7);
  CHECK(effective.at("total_env_steps") == 999);
  CHECK(!fs::exists(unused));
}

TEST_CASE("parkbench_ppo_check: bad input exits 1 naming the flag", "[tools][ppo_check]") {
  if (!built("parkbench_ppo_check")) return;
  const test::TempDir dir("ppo_check_bad");
  const std::string out = " --out " + quoted(dir.path / "run");
  const fs::path other = dir.write("other.json", R"({"acrobot": {}})");
  const fs::path negative = dir.write("neg.json", R"({"ppo": {"clip_range": "lin_-0.2"}})");
  const struct {
    std::string arguments, message;
  } cases[] = {
      {out, "--env is required"},
      {"--env pendulum" + out, "--env: pendulum not in {cartpole,acrobot}"},
      {"--env cartpole", "--env cartpole needs --out RUN_DIR"},
      {"--env cartpole --seed -4" + out, "--seed: '-4' is not a non-negative integer"},
      {"--env cartpole --total-steps 0" + out, "--total-steps"},
      {"--env cartpole --total-steps 1.5" + out, "--total-steps: '1.5' is not an integer"},
      {"--env cartpole --threads 0" + out, "--threads: Value 0 not in range 1 to 256"},
      {"--env cartpole --config " + quoted(dir.path / "missing.json") + out,
       "--config: File does not exist"},
      {"--env cartpole --config " + quoted(other) + out, "classic/acrobot"},
      {"--env acrobot --config " + quoted(negative) + out, "ppo/clip_range"},
      {"--env cartpole --config " + quoted(other) + " --out " + quoted(other),
       "would overwrite the input"},
      // The parking options are parkbench_train's.
      {"--env cartpole --scenarios scenarios" + out, "--scenarios"},
      {"--env cartpole --set seed=1" + out, "--set"},
      {"--env cartpole --resume" + out, "--resume"},
  };
  for (const auto& c : cases) {
    const auto r = run_tool("parkbench_ppo_check", c.arguments);
    INFO(c.arguments << "\n" << r.output);
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Catch::StartsWith("error: ") || Catch::Contains("\nerror: "));
    CHECK_THAT(r.output, Catch::Contains(c.message));
  }
  CHECK(!fs::exists(dir.path / "run"));  // no bad command line made the run folder
}

TEST_CASE("parkbench_train: moved flags name their replacement", "[tools][train]") {
  if (!built("parkbench_train")) return;
  const test::TempDir dir("train_moved");
  const std::string out = " --out " + quoted(dir.path / "run");
  const std::string scenes = " --scenarios " + quoted(test::bundled_dir());
  const struct {
    std::string arguments, message;
  } cases[] = {
      {"--env cartpole" + out, "parkbench_ppo_check --env cartpole --out RUN_DIR"},
      {scenes + out + " --bc-epochs 30", "--set expert/bc_epochs=30"},
      {scenes + out + " --bc-lr 1e-3", "--set expert/bc_learning_rate=1e-3"},
  };
  for (const auto& c : cases) {
    const auto r = run_tool("parkbench_train", c.arguments);
    INFO(c.arguments << "\n" << r.output);
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Catch::Contains(c.message));
  }
  // Neither --scenarios nor a 'scenes' section: nothing to train on.
  const auto none = run_tool("parkbench_train", out);
  CHECK(none.code == 1);
  CHECK_THAT(none.output, Catch::Contains("no scenes to train on: give --scenarios DIR"));
  CHECK(!fs::exists(dir.path / "run"));
}

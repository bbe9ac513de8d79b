// The command lines of every tool in src/tools/ (parsed by CLI11 through cli_common): --help
// exits 0 and shows the usage and each option's text; bad input (an unknown flag, a missing or
// malformed value, a value out of range, a missing required option) exits 1 with "error: " and
// a message naming the flag and the value, before any work. Skipped when a tool is not built.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {
using Run = parkbench::test::CommandRun;
Run run_tool(const std::string& tool, const std::string& arguments) {
  return parkbench::test::run_command("'" + (parkbench::test::bin_dir() / tool).string() + "' " +
                                      arguments);
}
bool built(const std::string& tool) { return fs::exists(parkbench::test::bin_dir() / tool); }
const std::string kScene = (parkbench::test::bundled_dir() / "perpendicular_slot.json").string();
}  // namespace

TEST_CASE("every tool: --help exits 0 with its usage and option texts", "[cli]") {
  const struct {
    std::string tool, usage, option_text;
  } cases[] = {
      {"parkbench_eval", "usage: parkbench_eval --planner NAME", "cases planned in parallel"},
      {"parkbench_train", "usage: parkbench_train --config FILE", "behaviour-clone the network"},
      {"parkbench_ppo_check", "usage: parkbench_ppo_check --env", "CartPole-v1 or Acrobot-v1"},
      {"parkbench_generate", "usage: parkbench_generate --family", "training [0, 1000000)"},
      {"parkbench_render", "usage: parkbench_render SCENARIO.json", "the SVG to write"},
      {"parkbench_demos", "usage: parkbench_demos [--scenarios DIR]", "DAgger-style aggregation"},
      {"parkbench_curve", "usage: parkbench_curve PROGRESS.csv", "a dashed horizontal line at Y"},
      {"parkbench_table", "usage: parkbench_table REPORT.json", "append the paper's Table 1 rows"},
      {"parkbench_attention", "usage: parkbench_attention --policy FILE", "ring the K heaviest"},
  };
  for (const auto& c : cases) {
    if (!built(c.tool)) {
      WARN(c.tool << " not built; skipping");
      continue;
    }
    INFO(c.tool);
    for (const char* flag : {"--help", "-h"}) {
      const Run r = run_tool(c.tool, flag);
      INFO(r.output);
      CHECK(r.code == 0);
      CHECK(r.output.rfind(c.usage, 0) == 0);  // the usage first, as before CLI11
      CHECK(r.output.find(c.option_text) != std::string::npos);
    }
  }
}

TEST_CASE("every tool: bad flags exit 1 with an error naming the flag and the value", "[cli]") {
  const parkbench::test::TempDir dir("cli_parsing");
  const std::string out = " -o '" + (dir.path / "out").string() + "'";
  const struct {
    std::string tool, arguments, message;
  } cases[] = {
      // Shared by all: an unknown flag, a missing value, a value for a flag.
      {"parkbench_eval", "--no-such-flag", "not expected: --no-such-flag"},
      {"parkbench_train", "--no-such-flag 3", "were not expected: 3 --no-such-flag"},
      {"parkbench_generate", "--family", "--family"},
      {"parkbench_render", kScene + out + " --title", "--title"},
      {"parkbench_demos", "--no-such-flag" + out, "--no-such-flag"},
      {"parkbench_curve", "a.csv --x", "--x"},
      {"parkbench_table", "--paper=maybe r.json", "--paper"},
      {"parkbench_attention", "--policy", "--policy"},
      // Numbers: not an integer, not finite, out of range; seeds are non-negative.
      {"parkbench_eval", "--threads 2.5", "--threads: '2.5' is not an integer"},
      {"parkbench_eval", "--threads 0x10", "--threads: '0x10' is not an integer"},
      {"parkbench_eval", "--threads 257", "--threads: Value 257 not in range 1 to 256"},
      {"parkbench_eval", "--time-budget nan", "--time-budget: 'nan' is not a finite number"},
      {"parkbench_eval", "--time-budget 0", "--time-budget: '0' must be > 0"},
      {"parkbench_eval", "--seed -1", "--seed: '-1' is not a non-negative integer"},
      {"parkbench_eval", "--spawns 0", "--spawns: Value 0 not in range 1 to 100000"},
      {"parkbench_eval", "--perturb-start 0.3,x", "--perturb-start: expected M,DEG"},
      {"parkbench_eval", "--planner nope", "--planner: nope not in {"},
      {"parkbench_eval", "--config /nonexistent/c.json", "--config: File does not exist"},
      {"parkbench_ppo_check", "--env cartpole --seed -4" + out,
       "--seed: '-4' is not a non-negative"},
      {"parkbench_ppo_check", "--env pendulum" + out, "--env: pendulum not in {cartpole,acrobot}"},
      {"parkbench_train", "--bc-lr 1e999" + out, "--bc-lr: the cloning's learning rate is"},
      {"parkbench_train", "--init " + kScene + " --resume" + out, "--resume excludes --init"},
      {"parkbench_train", "--export /nonexistent.pbck" + out, "--export: File does not exist"},
      {"parkbench_generate", "--family diagonal --n 1 --seed 0" + out, "--family: diagonal not in"},
      {"parkbench_generate", "--family rear_in --n 0 --seed 0" + out, "--n: Value 0 not in range"},
      {"parkbench_generate", "--family rear_in --n 1 --seed 3000000" + out, "3000000"},
      {"parkbench_generate", "--family rear_in --n 1" + out, "option --seed is required"},
      {"parkbench_render", kScene + out + " --top-k -1", "--top-k: Value -1 not in range"},
      {"parkbench_render", kScene + out + " --footprints-every -1", "'-1' must be >= 0"},
      {"parkbench_render", kScene, "--out is required"},
      {"parkbench_render", kScene + " " + kScene + out, "not expected: " + kScene},
      {"parkbench_demos", "--recovery 0" + out, "--recovery: '0' must be > 0"},
      {"parkbench_demos", "--threads 0" + out, "--threads: Value 0 not in range 1 to 256"},
      {"parkbench_demos", "", "--out is required"},
      {"parkbench_curve", out, "PROGRESS.csv[=LABEL] is required"},
      {"parkbench_curve", "a.csv --x days" + out, "--x: days not in {steps,updates}"},
      {"parkbench_curve", "a.csv --y-min x" + out, "--y-min: 'x' is not a finite number"},
      {"parkbench_curve", "a.csv --reference abc=x" + out,
       "--reference: 'abc=x': expected Y=LABEL"},
      {"parkbench_table", "", "REPORT.json is required"},
      {"parkbench_attention", kScene + out, "--policy is required"},
      {"parkbench_attention", kScene + out + " --policy " + kScene + " --decision -2",
       "--decision: '-2' must be >= -1"},
  };
  for (const auto& c : cases) {
    if (!built(c.tool)) {
      WARN(c.tool << " not built; skipping");
      continue;
    }
    INFO(c.tool << " " << c.arguments);
    const Run r = run_tool(c.tool, c.arguments);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find("error: ") != std::string::npos);
    CHECK(r.output.find(c.message) != std::string::npos);
  }
}

TEST_CASE("integers are read as decimal, an option given twice takes the last value", "[cli]") {
  if (!built("parkbench_generate")) {
    WARN("parkbench_generate not built; skipping");
    return;
  }
  // CLI11 alone would read "010" as octal (8 scenes); the hand-written parser read 10, as now.
  const parkbench::test::TempDir dir("cli_parsing");
  const Run r = run_tool("parkbench_generate",
                         "--family rear_in --n 3 --n 010 --seed 7 --no-check "
                         "--out '" +
                             (dir.path / "scenes").string() + "'");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(r.output.find("wrote 10 scenes") != std::string::npos);
  CHECK(parkbench::test::json_files(dir.path / "scenes").size() == 10);
}

TEST_CASE("every tool's --set is repeatable: each occurrence applies, in order", "[cli]") {
  if (!built("parkbench_eval")) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  // A second --set once replaced the first, silently (the "last value" rule of other options).
  const parkbench::test::TempDir dir("cli_set_twice");
  const fs::path json = dir.path / "eval.json";
  const Run r = run_tool("parkbench_eval",
                         "--planner hybrid_astar --set n_steer=3 --set search_from_goal=false "
                         "--set n_steer=5 --quiet --scenarios '" +
                             parkbench::test::bundled_dir().string() + "' --only '" +
                             fs::path(kScene).stem().string() + "' --json '" + json.string() + "'");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const nlohmann::json settings =
      nlohmann::json::parse(parkbench::io::read_file(json))["provenance"]["planner"]["settings"];
  CHECK(settings["search_from_goal"] == false);
  CHECK(settings["n_steer"] == 5);
  if (!built("parkbench_train")) return;
  const Run train = run_tool("parkbench_train", "--set seed=3 --set num_envs=2 --print-config");
  INFO(train.output);
  REQUIRE(train.code == 0);
  CHECK(train.output.find("\"seed\": 3,") != std::string::npos);
  CHECK(train.output.find("\"num_envs\": 2,") != std::string::npos);
}

// parkbench_eval on degenerate input, as a new user would try it: start == target with
// the goal-shot presets, a scenario of 100,000 nested arrays, and --planner rl without --policy
// from an installed, then moved, executable (and from a lone copy that has no policy near it).
// Skipped when the tool has not been built.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;
namespace fs = std::filesystem;

namespace {
using Run = test::CommandRun;
//! Runs `command` in `dir` (CTest runs these tests in parallel processes, often with the same dir).
Run run_in(const fs::path& dir, const std::string& command) {
  return test::run_command("cd '" + dir.string() + "' && " + command);
}
}  // namespace

namespace {
//! A folder in `dir` with one bundled scene whose start is its target.
fs::path at_target_scenes(const test::TempDir& dir) {
  fs::create_directories(dir.path / "scenes");
  Scenario s = load_scenario(test::bundled_dir() / "perpendicular_slot.json");
  s.start = s.target;
  save_scenario(s, dir.path / "scenes" / "at_target.json");
  return dir.path / "scenes";
}

//! parkbench_eval ARGUMENTS on `scenes` exits 0 with no failed case.
void parks_every_case(const std::string& arguments, const fs::path& scenes) {
  const Run r =
      run_in(parkbench::test::repo_dir(), "'" + parkbench::test::eval_tool().string() + "' " +
                                              arguments + " --scenarios '" + scenes.string() + "'");
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK(r.output.find("failed cases (0)") != std::string::npos);
}
}  // namespace

TEST_CASE("parkbench_eval: start == target with every rl preset", "[cli][rl_planner]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  // Regression: shielded_shot and retry died with SIGSEGV here (the goal shot's empty word).
  const parkbench::test::TempDir dir("cli_reliability");
  const fs::path scenes = at_target_scenes(dir);
  for (const char* preset : {"greedy", "shielded", "shielded_shot", "retry"}) {
    INFO("preset " << preset);
    parks_every_case(std::string("--planner rl --preset ") + preset, scenes);
  }
}

TEST_CASE("parkbench_eval: start == target with rl_search, either goal shot", "[cli][rl_search]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  // The exact shot's word is empty there: the path is the start alone, already on the goal.
  const parkbench::test::TempDir dir("cli_reliability");
  const fs::path scenes = at_target_scenes(dir);
  for (const char* exact : {"true", "false"}) {
    INFO("exact_shot " << exact);
    parks_every_case("--planner rl_search --policy '" + test::generated_scenes_policy().string() +
                         "' --set exact_shot=" + exact,
                     scenes);
  }
}

TEST_CASE("parkbench_eval: 100,000 nested arrays are a clear error for every planner", "[cli]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("cli_reliability");
  fs::create_directories(dir.path / "scenes");
  std::ofstream(dir.path / "scenes" / "deep.json")
      << std::string(100000, '[') << std::string(100000, ']');
  for (const char* planner : {"hybrid_astar", "rl"}) {
    INFO("planner " << planner);
    const Run r = run_in(parkbench::test::repo_dir(),
                         "'" + parkbench::test::eval_tool().string() + "' --planner " + planner +
                             " --scenarios '" + (dir.path / "scenes").string() + "'");
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find("deep.json: JSON nests arrays/objects deeper than 64") !=
          std::string::npos);
  }
}

TEST_CASE("parkbench_eval finds the shipped policy when installed and moved, names where it looked",
          "[cli][install]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("cli_reliability");
  // cmake --install, then move the whole prefix: the lookup must not depend on the prefix the
  // build was configured with, nor on the working directory (here: one without models/).
  const fs::path prefix = dir.path / "prefix", moved = dir.path / "moved";
  const Run install = run_in(dir.path, "'" PARKBENCH_TEST_CMAKE
                                       "' --install '" PARKBENCH_TEST_BUILD_DIR "' --prefix '" +
                                           prefix.string() + "'");
  INFO(install.output);
  REQUIRE(install.code == 0);
  REQUIRE(fs::is_regular_file(prefix / "share/parkbench/models/generalist/policy.pbck"));
  fs::rename(prefix, moved);
  fs::create_directories(dir.path / "work");
  const Run found =
      run_in(dir.path / "work", "'" + (moved / "bin/parkbench_eval").string() +
                                    "' --planner rl --scenarios '" + test::bundled_dir().string() +
                                    "' --only perpendicular_slot");
  INFO(found.output);
  CHECK(found.code == 0);
  CHECK(found.output.find((moved / "share/parkbench/models/generalist/policy.pbck").string()) !=
        std::string::npos);

  // A lone copy of the executable with no policy anywhere near: exit 1, every place named.
  fs::create_directories(dir.path / "lone/bin");
  fs::copy_file(parkbench::test::eval_tool(), dir.path / "lone/bin/parkbench_eval");
  const Run lost = run_in(dir.path / "work", "'" + (dir.path / "lone/bin/parkbench_eval").string() +
                                                 "' --planner rl --scenarios '" +
                                                 test::bundled_dir().string() + "'");
  INFO(lost.output);
  CHECK(lost.code == 1);
  CHECK(lost.output.find("no --policy given") != std::string::npos);
  CHECK(lost.output.find("\n  models/generalist/policy.pbck") != std::string::npos);
  CHECK(lost.output.find(
            (dir.path / "lone/share/parkbench/models/generalist/policy.pbck").string()) !=
        std::string::npos);
  CHECK(lost.output.find("share/parkbench/models/generalist/policy.pbck\n") != std::string::npos);
}

TEST_CASE("parkbench_eval: bad flags exit 1 with an error naming the flag", "[cli]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("cli_reliability");
  std::ofstream(dir.path / "not_json.json") << "{\"xy_resolution_m\": ";
  const std::string scenes = " --scenarios '" + test::bundled_dir().string() + "'";
  const struct {
    std::string flags, message;
  } cases[] = {
      {"--no-such-flag 1", "--no-such-flag"},
      {"--threads x", "--threads"},
      {"--threads 0", "threads"},
      {"--time-budget -1", "--time-budget: '-1' must be > 0"},
      {"--planner nope", "nope"},
      {"--preset nope", "nope"},
      {"--set xy_resolution_m", "is not KEY=VALUE"},
      {"--set xy_resolution_m=-1", "xy_resolution_m"},
      {"--set " + std::string(200, '[') + "=1", "unknown key"},
      {"--set a=" + std::string(100, '['), "deeper than 64"},
      {"--config /nonexistent/c.json", "/nonexistent/c.json"},
      {"--config '" + (dir.path / "not_json.json").string() + "'", "malformed JSON"},
      {"--planner rl --policy /nonexistent/p.pbck", "/nonexistent/p.pbck"},
      {"--planner rl --policy '" + (dir.path / "not_json.json").string() + "'", "not_json.json"},
      {"--only no_such_scene", "no_such_scene"},
      {"--repeat 0", "--repeat"},
      {"--perturb-start 0.3", "--perturb-start"},
      {"--spawn-stage 9", "spawn"},
      {"--vehicle bus", "unknown vehicle preset 'bus'"},
      {"--planner rl --vehicle tpcap", "its policy was trained with"},
      {"--set vehicle=3 --vehicle tpcap", "'vehicle' is not an object"},
  };
  for (const auto& c : cases) {
    INFO("flags: " << c.flags);
    const Run r = run_in(parkbench::test::repo_dir(), "'" + parkbench::test::eval_tool().string() +
                                                          "'" + scenes + " " + c.flags);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find("error: ") != std::string::npos);
    CHECK(r.output.find(c.message) != std::string::npos);
  }
}

TEST_CASE("parkbench_eval --vehicle tpcap: the planner and the judge drive the TPCAP car",
          "[cli]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  // Walls 0.985 m either side of the start: the TPCAP car (1.942 m wide) fits between them and
  // drives out forwards, the ParkBench car (2.0 m) starts in collision. So the case parks with
  // --vehicle tpcap and cannot with the default car.
  const parkbench::test::TempDir dir("cli_reliability");
  fs::create_directories(dir.path / "scenes");
  Scenario s;
  s.name = "narrow_start";
  s.start = {0.0, 0.0, 0.0};
  s.target = {10.0, 0.0, 0.0};
  s.obstacles.push_back(Polyline{{{-2.0, 0.985}, {5.0, 0.985}}});
  s.obstacles.push_back(Polyline{{{-2.0, -0.985}, {5.0, -0.985}}});
  s.obstacles.push_back(
      Polyline{{{-6.0, -6.0}, {20.0, -6.0}, {20.0, 6.0}, {-6.0, 6.0}, {-6.0, -6.0}}});
  save_scenario(s, dir.path / "scenes" / "narrow_start.json");
  const fs::path json_file = dir.path / "report.json";
  auto successes = [&](const std::string& vehicle) {
    const Run r =
        run_in(parkbench::test::repo_dir(),
               "'" + parkbench::test::eval_tool().string() +
                   "' --planner hybrid_astar --time-budget 5" + vehicle + " --json '" +
                   json_file.string() + "' --scenarios '" + (dir.path / "scenes").string() + "'");
    INFO(r.output);
    REQUIRE(r.code == 0);
    return nlohmann::json::parse(io::read_file(json_file)).at("successes").get<int>();
  };
  CHECK(successes(" --vehicle tpcap") == 1);
  CHECK(successes("") == 0);
  CHECK(successes(" --vehicle parkbench") == 0);
}

// parkbench_eval --track on a bundled scene: the Tracked column, the tracking table, the JSON's
// "track" and the speed and curvature plots beside the path picture. Skipped when the tool is
// not built.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

TEST_CASE("parkbench_eval --track drives the planned successes", "[trajectory][cli]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("track_cli");
  const std::string tool = "'" + parkbench::test::eval_tool().string() + "'";
  const std::string scenes = "'" + parkbench::test::bundled_dir().string() + "'";
  const auto r = parkbench::test::run_command(
      tool + " --planner hybrid_astar --scenarios " + scenes +
      " --only perpendicular_slot,angled_slot --track --json '" + (dir.path / "r.json").string() +
      "' --svg-dir '" + (dir.path / "svg").string() + "'");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(r.output.find("| Pivots | Tracked |") != std::string::npos);
  CHECK(r.output.find("2/2 (100.0 %)") != std::string::npos);
  CHECK(r.output.find("tracked (the planned successes driven in closed loop)") !=
        std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(parkbench::io::read_file(dir.path / "r.json"));
  REQUIRE(j.contains("track"));
  CHECK(j["track"]["planned"] == 2);
  CHECK(j["track"]["tracked"] == 2);
  CHECK(j["track"]["max_lateral_error_m"].get<double>() <= 0.10);
  CHECK(j["track"]["cases"].size() == 2);
  CHECK(j["successes"] == 2);  // the planning report itself is unchanged
  for (const char* file : {"perpendicular_slot.svg", "perpendicular_slot_speed.svg",
                           "perpendicular_slot_curvature.svg", "angled_slot_speed.svg"})
    CHECK(fs::exists(dir.path / "svg" / file));

  // --track-config: the settings from a file; a bad key fails before any plan, naming it.
  const auto config = dir.write("track.json", R"({"tracker": {"kind": "pure_pursuit"},
                                                   "smoother": {"margin_m": 0.02}})");
  const std::string one = tool + " --planner hybrid_astar --scenarios " + scenes +
                          " --only perpendicular_slot --track --track-config ";
  const auto configured = parkbench::test::run_command(one + "'" + config.string() + "'");
  INFO(configured.output);
  CHECK(configured.code == 0);
  CHECK(configured.output.find("| hybrid_astar | 1 |") != std::string::npos);
  const auto bad = dir.write("bad.json", R"({"tracker": {"kind": "mpc"}})");
  const auto refused = parkbench::test::run_command(one + "'" + bad.string() + "'");
  INFO(refused.output);
  CHECK(refused.code == 1);
  CHECK(refused.output.find("tracker/kind") != std::string::npos);
  CHECK(refused.output.find("hybrid_astar 1/1") == std::string::npos);  // nothing planned

  // A suite: a tracking row per set, and each set's "track" in the JSON.
  const auto suite = dir.write("suite.json", R"({"suite": "two", "sets": [{"name": "bundled",
      "folder": ")" + parkbench::test::bundled_dir().string() +
                                                 R"("}]})");
  const auto suite_run =
      parkbench::test::run_command(tool + " --planner hybrid_astar --suite '" + suite.string() +
                                   "' --track --json '" + (dir.path / "s.json").string() + "'");
  INFO(suite_run.output);
  REQUIRE(suite_run.code == 0);
  CHECK(suite_run.output.find("| Set | Planned | Tracked (%)") != std::string::npos);
  CHECK(suite_run.output.find("| bundled | 5 | 100.0 |") != std::string::npos);
  const nlohmann::json s = nlohmann::json::parse(parkbench::io::read_file(dir.path / "s.json"));
  CHECK(s["sets"][0]["track"]["tracked"] == 5);

  // A sweep has a row per setting, not a tracked drive per case.
  const auto sweep = parkbench::test::run_command(tool + " --track --sweep '" +
                                                  (dir.path / "r.json").string() + "'");
  CHECK(sweep.code == 1);
  CHECK(sweep.output.find("--track") != std::string::npos);
}

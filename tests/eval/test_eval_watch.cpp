// parkbench_eval --watch RUN_DIR: a row per new checkpoint in RUN_DIR/logged_starts.csv with what
// `parkbench_eval --policy CHECKPOINT` reports, the best kept in best.pbck / best.txt (also
// across restarts), the end once no trainer runs; its flags checked. Skipped when the tool has not
// been built.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
using Run = parkbench::test::CommandRun;
Run watch_eval(const std::string& flags) {
  return parkbench::test::run_command("'" + parkbench::test::eval_tool().string() +
                                      "' --scenarios '" + parkbench::test::bundled_dir().string() +
                                      "' " + flags);
}
//! The CSV row parkbench_eval --policy FILE gives, as --watch writes it for each checkpoint.
std::string expected_row(const std::string& update, const fs::path& policy, const fs::path& dir) {
  const fs::path report = dir / "one.json";
  const Run r = watch_eval("--planner rl --threads 1 --policy '" + policy.string() + "' --json '" +
                           report.string() + "'");
  REQUIRE(r.code == 0);
  const json s = json::parse(parkbench::io::read_file(report));
  const int successes = s.at("successes"), n = s.at("n");
  char row[128];
  std::snprintf(row, sizeof row, "%s,%d,%d,%.4f,%.2f,%.2f", update.c_str(), successes, n,
                static_cast<double>(successes) / n,
                successes ? s.at("mean_distance_m").get<double>() : 0.0,
                successes ? s.at("mean_pivots").get<double>() : 0.0);
  return row;
}
}  // namespace

TEST_CASE("parkbench_eval --watch: a row per checkpoint, the best kept", "[cli][watch]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("eval_watch");
  const fs::path run = dir.path / "run";
  fs::create_directories(run / "checkpoints");
  // Two trained policies (the test fixtures).
  const fs::path first = parkbench::test::generated_scenes_policy();
  const fs::path second = parkbench::test::parkbench_trained_policy();
  fs::copy_file(first, run / "checkpoints/update_00000005.pbck");
  // No trainer runs for this folder: the newest checkpoint is scored and the watch ends.
  Run r = watch_eval("--watch '" + run.string() + "' --period 0");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const std::string row5 = expected_row("5", first, dir.path);
  CHECK(parkbench::io::read_file(run / "logged_starts.csv") ==
        "update,successes,cases,success_rate,distance_m,pivots\n" + row5 + "\n");
  CHECK(r.output.find(row5) != std::string::npos);
  CHECK(parkbench::io::read_file(run / "best.pbck") == parkbench::io::read_file(first));
  // A second start (a resumed run) appends and keeps the best of both.
  fs::copy_file(second, run / "checkpoints/update_00055042.pbck");
  r = watch_eval("--watch '" + run.string() + "' --period 0");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const std::string row55042 = expected_row("55042", second, dir.path);
  CHECK(parkbench::io::read_file(run / "logged_starts.csv") ==
        "update,successes,cases,success_rate,distance_m,pivots\n" + row5 + "\n" + row55042 + "\n");
  const int s5 = std::stoi(row5.substr(2)), s55042 = std::stoi(row55042.substr(6));
  CHECK(parkbench::io::read_file(run / "best.pbck") ==
        parkbench::io::read_file(s55042 > s5 ? second : first));
  CHECK_FALSE(fs::exists(run / (".eval_" + std::to_string(::getpid()) + ".pbck")));
}

TEST_CASE("parkbench_eval --watch: runs while the trainer does", "[cli][watch]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("eval_watch");
  const fs::path run = dir.path / "run";
  fs::create_directories(run / "checkpoints");
  fs::copy_file((parkbench::test::generated_scenes_policy()),
                run / "checkpoints/update_00000005.pbck");
  // A stand-in trainer for 2 s: a process named "parkbench_train --out RUN". The name is put
  // together in the shell, so that the shell's own command line does not match it.
  const auto start = std::chrono::steady_clock::now();
  const Run r = parkbench::test::run_command(
      "n=parkbench_; bash -c \"exec -a '${n}train --out " + run.string() + "' sleep 2\" & '" +
      parkbench::test::eval_tool().string() + "' --scenarios '" +
      parkbench::test::bundled_dir().string() + "' --watch '" + run.string() +
      "' --period 0.25; status=$?; wait; exit $status");
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(elapsed_s >= 2.0);
  CHECK(elapsed_s < 30.0);
  // One checkpoint, one row, however many looks.
  const std::string csv = parkbench::io::read_file(run / "logged_starts.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 2);
}

TEST_CASE("parkbench_eval --watch: flags that do not apply", "[cli][watch]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("eval_watch");
  const std::string watch = " --watch '" + dir.path.string() + "'";
  const struct {
    std::string flags, message;
  } cases[] = {
      {"--watch /nonexistent/run", "--watch: Directory does not exist: /nonexistent/run"},
      {"--period 5", "--period requires --watch"},
      {watch + " --period -1", "--period: '-1' must be >= 0"},
      {watch + " --planner hybrid_astar", "--planner rl only"},
      {watch + " --json r.json", "--watch: --json does not apply"},
      {watch + " --policy '" + (parkbench::test::parkbench_trained_policy()).string() + "'",
       "--watch: --policy does not apply"},
  };
  for (const auto& c : cases) {
    INFO("flags: " << c.flags);
    const Run r = watch_eval(c.flags);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find("error: ") != std::string::npos);
    CHECK(r.output.find(c.message) != std::string::npos);
  }
}

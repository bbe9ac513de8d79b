// The tools keep what they compute and say how it was made: unwritable outputs fail before any
// work, naming the flag, the path and the OS's reason; missing output folders are made; the table
// is printed before the files, so a write that fails after the work loses nothing shown; a
// training run folder is never mixed with another run; every --json report (folder, suite,
// sweep) carries its provenance; every tool answers --version. Skipped when a tool is not built.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace trust_cli {

bool trust_built(const std::string& tool) { return fs::exists(parkbench::test::bin_dir() / tool); }

//! `tool` with `arguments`, run from the repository root.
parkbench::test::CommandRun trust_run(const std::string& tool, const std::string& arguments) {
  const fs::path cwd = parkbench::test::repo_dir();
  return parkbench::test::run_command("cd '" + cwd.string() + "' && '" +
                                      (parkbench::test::bin_dir() / tool).string() + "' " +
                                      arguments);
}

std::string trust_q(const fs::path& p) { return "'" + p.string() + "'"; }

//! Every file under `dir` with its contents.
std::vector<std::pair<std::string, std::string>> trust_snapshot(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      files.emplace_back(e.path().string(), parkbench::io::read_file(e.path()));
  std::sort(files.begin(), files.end());
  return files;
}

//! A folder of two bundled scenes.
struct TrustScenes {
  TrustScenes() : dir("trust_cli") {
    fs::create_directories(scenes);
    for (const char* name : {"perpendicular_slot", "angled_slot"})
      fs::copy_file(parkbench::test::bundled_dir() / (std::string(name) + ".json"),
                    scenes / (std::string(name) + ".json"));
  }
  parkbench::test::TempDir dir;
  const fs::path scenes = dir.path / "scenes";
  std::string eval() const {
    return "--planner hybrid_astar --time-budget 2 --scenarios " + trust_q(scenes);
  }
};

}  // namespace trust_cli

using namespace trust_cli;

TEST_CASE(
    "parkbench_eval: an unwritable output fails before any planning, naming flag, path "
    "and reason",
    "[trust][cli]") {
  if (!trust_built("parkbench_eval")) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const TrustScenes in;
  const fs::path file = in.dir.write("plain.txt", "a file, not a folder");
  const struct {
    std::string flag, path, reason;
  } cases[] = {
      {"--json", (file / "r.json").string(), "Not a directory"},
      {"--csv", (file / "sub/r.csv").string(), "Not a directory"},
      {"--svg-dir", (file / "svgs").string(), "Not a directory"},
      {"--json", "/proc/r.json", "cannot write in '/proc'"},
      {"--svg-dir", "/proc/svgs", "cannot create the folder '/proc/svgs'"},
      {"--json", in.dir.path.string(), "is a folder; give a file path"},
      {"--svg-dir", file.string(), "exists and is not a folder"},
  };
  for (const auto& c : cases) {
    const auto r = trust_run("parkbench_eval", in.eval() + " " + c.flag + " " + trust_q(c.path));
    INFO(c.flag << " " << c.path << "\n" << r.output);
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Catch::Contains("error: [parkbench] " + c.flag + " '" + c.path + "'"));
    CHECK_THAT(r.output, Catch::Contains(c.reason));
    CHECK_THAT(r.output, !Catch::Contains("scenarios from"));  // before the scenes were loaded
    CHECK_THAT(r.output, !Catch::Contains("filesystem error"));
    CHECK_THAT(r.output, !Catch::Contains(".tmp."));
  }
}

TEST_CASE("parkbench_eval makes missing output folders and prints the table before the files",
          "[trust][cli]") {
  if (!trust_built("parkbench_eval")) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const TrustScenes in;
  const fs::path out = in.dir.path / "no/such/dir";
  const auto ok = trust_run("parkbench_eval", in.eval() + " --json " + trust_q(out / "r.json") +
                                                  " --csv " + trust_q(out / "c/r.csv") +
                                                  " --svg-dir " + trust_q(out / "svgs"));
  INFO(ok.output);
  REQUIRE(ok.code == 0);
  CHECK(fs::is_regular_file(out / "r.json"));
  CHECK(fs::is_regular_file(out / "c/r.csv"));
  CHECK(fs::is_regular_file(out / "svgs/angled_slot.svg"));
  for (const auto& e : fs::recursive_directory_iterator(in.dir.path))  // no probe file is left
    CHECK(e.path().filename().string().rfind(".parkbench_probe", 0) != 0);

  // A write that fails after the work (a folder where an SVG goes): the table is out already,
  // and the error names the flag.
  const fs::path svgs = in.dir.path / "blocked";
  fs::create_directories(svgs / "angled_slot.svg" / "inside");
  const auto late = trust_run("parkbench_eval", in.eval() + " --svg-dir " + trust_q(svgs));
  INFO(late.output);
  CHECK(late.code == 1);
  CHECK_THAT(late.output, Catch::Contains("| hybrid_astar |"));
  CHECK_THAT(late.output, Catch::Contains("error: [parkbench] --svg-dir '" + svgs.string() + "'"));
  CHECK(late.output.find("| hybrid_astar |") < late.output.find("error:"));
}

TEST_CASE("Every tool answers --version with the parkbench version and commit", "[trust][cli]") {
  for (const char* tool :
       {"parkbench_eval", "parkbench_train", "parkbench_table", "parkbench_render",
        "parkbench_generate", "parkbench_curve", "parkbench_demos", "parkbench_attention"}) {
    if (!trust_built(tool)) continue;
    const auto r = trust_run(tool, "--version");
    INFO(tool << ": " << r.output);
    CHECK(r.code == 0);
    CHECK_THAT(r.output, Catch::StartsWith(std::string(tool) + ": parkbench 0.1.0 (commit "));
  }
}

TEST_CASE(
    "parkbench_train never mixes runs: an existing run needs --resume, a resume the same "
    "run",
    "[trust][cli][train]") {
  if (!trust_built("parkbench_train")) {
    WARN("parkbench_train not built; skipping");
    return;
  }
  const TrustScenes in;
  const std::string tiny =
      R"({"num_envs": 1, "num_threads": 1, "checkpoint_every": 1, "total_env_steps": 32,
          "ppo": {"n_steps": 32, "batch_size": 32, "n_epochs": 1})";
  const fs::path config = in.dir.write("c.json", tiny + "}");
  const fs::path other = in.dir.write("other.json", tiny + R"(, "seed": 5})");
  const fs::path run = in.dir.path / "run";
  const std::string base = "--scenarios " + trust_q(in.scenes) + " --out " + trust_q(run);
  const auto first = trust_run("parkbench_train", base + " --config " + trust_q(config));
  INFO(first.output);
  REQUIRE(first.code == 0);
  const auto before = trust_snapshot(run);
  // Again without --resume, by either training tool: refused, nothing in the folder changes.
  for (const auto& [tool, again] :
       {std::pair<std::string, std::string>{"parkbench_train",
                                            base + " --config " + trust_q(config)},
        {"parkbench_ppo_check", "--env cartpole --out " + trust_q(run)}}) {
    if (!trust_built(tool)) continue;
    const auto r = trust_run(tool, again);
    INFO(tool << " " << again << "\n" << r.output);
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Catch::Contains("--out '" + run.string() + "' holds a run"));
    CHECK_THAT(r.output, Catch::Contains("pass --resume"));
    CHECK(trust_snapshot(run) == before);
  }
  // --resume with another run's config: refused, nothing changes.
  const auto mixed = trust_run("parkbench_train", base + " --resume --config " + trust_q(other));
  INFO(mixed.output);
  CHECK(mixed.code == 1);
  CHECK_THAT(mixed.output, Catch::Contains("--resume: " + (run / "config.json").string() +
                                           " has seed = 0, the config given has 5"));
  CHECK(trust_snapshot(run) == before);
  // The same run resumes (a longer budget is a step setting: it may change).
  const auto resumed =
      trust_run("parkbench_train", base + " --resume --total-steps 64 --config " + trust_q(config));
  INFO(resumed.output);
  CHECK(resumed.code == 0);
  // An unwritable run folder fails at once, naming --out.
  const auto bad = trust_run("parkbench_train", "--scenarios " + trust_q(in.scenes) + " --config " +
                                                    trust_q(config) + " --out /proc/run");
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Catch::Contains("--out '/proc/run': cannot create the folder"));
}

TEST_CASE("Every --json report carries its provenance: folder, suite and sweep",
          "[trust][cli][provenance]") {
  if (!trust_built("parkbench_eval")) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const TrustScenes in;
  const fs::path policy = in.dir.path / "policy.pbck";
  fs::copy_file(parkbench::test::generated_scenes_policy(), policy);
  const fs::path report = in.dir.path / "r.json";
  const auto r =
      trust_run("parkbench_eval", "--planner rl --preset retry --policy " + trust_q(policy) +
                                      " --seed 7 --threads 2 " + "--time-budget 3 --scenarios " +
                                      trust_q(in.scenes) + " --json " + trust_q(report));
  INFO(r.output);
  REQUIRE(r.code == 0);
  const json j = json::parse(parkbench::io::read_file(report));
  CHECK(j.at("schema") == "parkbench.report");
  CHECK(j.at("schema_version") == 2);
  for (const char* key : {"median_time_s", "p90_time_s", "max_time_s", "mean_time_s", "cases"})
    CHECK(j.contains(key));
  const json& p = j.at("provenance");
  CHECK(p.at("parkbench").at("version") == "0.1.0");
  CHECK(p.at("parkbench").contains("commit"));
  CHECK(p.at("machine").at("cores").get<int>() >= 1);
  CHECK(p.at("machine").contains("cpu_model"));
  CHECK(p.at("date_utc").get<std::string>().back() == 'Z');
  const json& planner = p.at("planner");
  CHECK(planner.at("name") == "rl");
  CHECK(planner.at("preset") == "retry");
  CHECK(planner.at("policy").at("file") == policy.string());
  const auto sum = parkbench::test::run_command("sha256sum " + trust_q(policy));
  if (sum.code == 0) CHECK(planner.at("policy").at("sha256") == sum.output.substr(0, 64));
  for (const char* key : {"retry", "shield", "goal_shot", "max_steps", "policy"})
    CHECK(planner.at("settings").contains(key));  // every field, the preset's included
  const json& run = p.at("run");
  CHECK(run.at("time_budget_s") == 3.0);
  CHECK(run.at("threads") == 2);
  CHECK(run.at("seed") == 7);
  CHECK(run.at("judge_vehicle").contains("wheelbase"));
  CHECK(run.at("perturbation").at("active") == false);

  // A suite of one folder set, and a sweep of two settings.
  const fs::path suite =
      in.dir.write("suite.json", R"({"suite": "tiny", "sets": [{"name": "two", "folder": ")" +
                                     in.scenes.string() + R"("}]})");
  const fs::path sweep =
      in.dir.write("sweep.json", R"({"settings": [{"label": "coarse", "set": "xy_resolution_m=1.0"},
                                     {"label": "fine"}]})");
  const fs::path suite_report = in.dir.path / "suite_report.json",
                 sweep_report = in.dir.path / "sweep_report.json";
  const auto s =
      trust_run("parkbench_eval", "--planner hybrid_astar --time-budget 2 --suite " +
                                      trust_q(suite) + " --json " + trust_q(suite_report));
  INFO(s.output);
  REQUIRE(s.code == 0);
  const json sj = json::parse(parkbench::io::read_file(suite_report));
  CHECK(sj.at("schema_version") == 2);
  CHECK(sj.at("provenance").at("planner").at("settings").contains("xy_resolution_m"));
  CHECK(sj.at("sets").at(0).contains("median_time_s"));
  const auto w = trust_run("parkbench_eval", in.eval() + " --sweep " + trust_q(sweep) + " --json " +
                                                 trust_q(sweep_report));
  INFO(w.output);
  REQUIRE(w.code == 0);
  const json wj = json::parse(parkbench::io::read_file(sweep_report));
  CHECK(wj.at("schema_version") == 2);
  CHECK(
      wj.at("settings").at(0).at("provenance").at("planner").at("settings").at("xy_resolution_m") ==
      1.0);
  CHECK(
      wj.at("settings").at(1).at("provenance").at("planner").at("settings").at("xy_resolution_m") ==
      0.5);

  // parkbench_table reads all three.
  if (!trust_built("parkbench_table")) return;
  const auto t = trust_run("parkbench_table", trust_q(report) + " " + trust_q(suite_report) + " " +
                                                  trust_q(sweep_report));
  INFO(t.output);
  CHECK(t.code == 0);
  CHECK_THAT(
      t.output,
      Catch::Contains("| rl (retry) [policy policy.pbck " +
                      planner.at("policy").at("sha256").get<std::string>().substr(0, 8) + "] |"));
  CHECK_THAT(t.output, Catch::Contains("| hybrid_astar: two |"));
  CHECK_THAT(t.output, Catch::Contains("| coarse |"));
  CHECK_THAT(t.output, Catch::Contains("| fine |"));
}

TEST_CASE("Without --scenarios the tools look where the download script puts the data",
          "[trust][cli][data]") {
  if (!trust_built("parkbench_eval")) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const TrustScenes in;
  // data/parkbench/rear_in, relative to the working directory, comes first.
  const fs::path cwd = in.dir.path / "checkout";
  fs::create_directories(cwd / "data/parkbench");
  fs::create_directories(cwd / "scenarios");  // would be the last resort
  fs::copy(in.scenes, cwd / "data/parkbench/rear_in");
  const auto found = parkbench::test::run_command(
      "cd " + trust_q(cwd) + " && env -u PARKBENCH_DATA " +
      trust_q(parkbench::test::bin_dir() / "parkbench_eval") + " --time-budget 2");
  INFO(found.output);
  CHECK(found.code == 0);
  CHECK_THAT(found.output, Catch::Contains("2 scenarios from data/parkbench/rear_in"));
  // $PARKBENCH_DATA comes before it; one that does not exist is an error, not a fallback.
  const auto missing =
      parkbench::test::run_command("cd " + trust_q(cwd) + " && PARKBENCH_DATA=/no/such/data " +
                                   trust_q(parkbench::test::bin_dir() / "parkbench_eval"));
  CHECK(missing.code == 1);
  CHECK_THAT(missing.output,
             Catch::Contains("$PARKBENCH_DATA '/no/such/data': no such scenario folder"));
  // Nothing anywhere: one line that says how to get the data.
  const fs::path empty = in.dir.path / "empty";
  fs::create_directories(empty);
  const auto none =
      parkbench::test::run_command("cd " + trust_q(empty) + " && env -u PARKBENCH_DATA " +
                                   trust_q(parkbench::test::bin_dir() / "parkbench_eval"));
  CHECK(none.code == 1);
  CHECK_THAT(none.output, Catch::Contains("scripts/download_data.sh parkbench"));
  CHECK(std::count(none.output.begin(), none.output.end(), '\n') == 1);
}

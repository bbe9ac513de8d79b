// parkbench_eval --sweep FILE: each setting's row is what a separate run with that --preset/--set
// gives, and with perturbations each cell what a run with those flags and --repeat gives; a bad
// sweep file or a flag that does not apply is an error before any case runs. A setting's
// spawn_stage gives it the cases --spawn-stage would.
// Skipped when the tool has not been built.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
using Run = parkbench::test::CommandRun;
//! parkbench_eval with the ParkBench-trained fixture policy on the bundled scenarios
//! (deterministic: greedy or seeded samples), one thread.
Run sweep_eval(const std::string& flags) {
  return parkbench::test::run_command(
      "'" + parkbench::test::eval_tool().string() + "' --planner rl --policy '" +
      (parkbench::test::parkbench_trained_policy()).string() + "' --scenarios '" +
      parkbench::test::bundled_dir().string() + "' --threads 1 " + flags);
}
}  // namespace

TEST_CASE("parkbench_eval --sweep: a row per setting, as separate runs give", "[cli][sweep]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("eval_sweep");
  const fs::path sweep = dir.path / "sweep.json";
  std::ofstream(sweep) << R"({"settings": [
    {"label": "greedy"},
    {"label": "shielded preset", "preset": "shielded"},
    {"label": "shield + goal shot", "set": "shield/enabled=true,goal_shot/enabled=true"}]})";
  const fs::path report = dir.path / "report.json";
  const Run r = sweep_eval("--sweep '" + sweep.string() + "' --json '" + report.string() + "'");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(r.output.find("| setting | success | time (ms) | distance (m) | pivots |") !=
        std::string::npos);
  const json swept = json::parse(parkbench::io::read_file(report));
  REQUIRE(swept.at("settings").size() == 3);
  const char* flags[] = {"", "--preset shielded",
                         "--set shield/enabled=true,goal_shot/enabled=true"};
  const char* labels[] = {"greedy", "shielded preset", "shield + goal shot"};
  for (int i = 0; i < 3; ++i) {
    INFO("setting " << labels[i]);
    const fs::path one = dir.path / ("one_" + std::to_string(i) + ".json");
    const Run single = sweep_eval(std::string(flags[i]) + " --json '" + one.string() + "'");
    REQUIRE(single.code == 0);
    const json expected = json::parse(parkbench::io::read_file(one));
    const json& got = swept["settings"][i];
    CHECK(got.at("label") == labels[i]);
    CHECK(got.at("successes") == expected.at("successes"));
    CHECK(got.at("n") == expected.at("n"));
    CHECK(got.at("mean_distance_m") == expected.at("mean_distance_m"));
    CHECK(got.at("mean_pivots") == expected.at("mean_pivots"));
    const std::string row = "| " + std::string(labels[i]) + " | " +
                            std::to_string(expected.at("successes").get<int>()) + "/" +
                            std::to_string(expected.at("n").get<int>()) + " | ";
    CHECK(r.output.find(row) != std::string::npos);
  }
}

TEST_CASE("parkbench_eval --sweep with perturbations: per-seed successes as --repeat gives",
          "[cli][sweep]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("eval_sweep");
  const fs::path sweep = dir.path / "grid.json";
  std::ofstream(sweep)
      << R"({"settings": [{"label": "greedy"}, {"label": "sh", "preset": "shielded"}],
    "perturbations": [{"label": "none"},
                      {"label": "noise", "point_noise": 0.05, "repeat": 2},
                      {"label": "shift", "perturb_start": "0.3,5", "keep_points": 0.5}]})";
  const fs::path report = dir.path / "grid_report.json";
  const Run r =
      sweep_eval("--seed 4 --sweep '" + sweep.string() + "' --json '" + report.string() + "'");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(r.output.find("| perturbation | flags | greedy | sh |\n|---|---|---:|---:|\n") !=
        std::string::npos);
  const json runs = json::parse(parkbench::io::read_file(report)).at("runs");
  REQUIRE(runs.size() == 6);
  const char* flags[] = {"", "--point-noise 0.05 --repeat 2",
                         "--perturb-start 0.3,5 --keep-points 0.5"};
  const char* shown[] = {"", "`--point-noise 0.05`", "`--perturb-start 0.3,5 --keep-points 0.5`"};
  const char* labels[] = {"none", "noise", "shift"};
  for (int p = 0; p < 3; ++p) {
    std::string row = "| " + std::string(labels[p]) + " | " + shown[p] + " |";
    for (int s = 0; s < 2; ++s) {
      INFO("perturbation " << labels[p] << ", setting " << s);
      const fs::path one = dir.path / "one.json";
      const Run single =
          sweep_eval("--seed 4 " + std::string(flags[p]) + (s == 1 ? " --preset shielded" : "") +
                     " --json '" + one.string() + "'");
      INFO(single.output);
      REQUIRE(single.code == 0);
      const json expected = json::parse(parkbench::io::read_file(one));
      const json& got = runs[2 * p + s];
      CHECK(got.at("perturbation") == labels[p]);
      auto successes = [](const json& cases) {
        std::vector<bool> out;
        for (const json& c : cases) out.push_back(c.at("success").get<bool>());
        return out;
      };
      CHECK(successes(got.at("cases")) == successes(expected.at("cases")));
      std::size_t total = 0;
      std::string counts;
      const json& cases = expected.at("cases");
      const std::size_t seeds = p == 1 ? 2 : 1, per = cases.size() / seeds;
      for (std::size_t k = 0; k < seeds; ++k) {
        int n = 0;
        for (std::size_t c = k * per; c < (k + 1) * per; ++c)
          n += cases[c].at("success").get<bool>();
        counts += (k ? ", " : "") + std::to_string(n);
        total += static_cast<std::size_t>(n);
      }
      char rate[32];
      std::snprintf(rate, sizeof rate, "%.1f", 100.0 * total / cases.size());
      row += " " + counts + " of " + std::to_string(per) + " (" + rate + " %) |";
      CHECK(got.at("successes") == expected.at("successes"));
    }
    INFO("row " << row);
    CHECK(r.output.find(row + "\n") != std::string::npos);
  }
}

TEST_CASE("parkbench_eval --sweep with spawn stages: each setting's cases as --spawn-stage gives",
          "[cli][sweep]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("eval_sweep");
  const fs::path sweep = dir.path / "stages.json";
  std::ofstream(sweep) << R"({"settings": [
    {"label": "stage 2", "spawn_stage": 2},
    {"label": "stage 5 shielded", "spawn_stage": 5, "preset": "shielded"},
    {"label": "logged"},
    {"label": "stage 2 again", "spawn_stage": 2, "preset": "shielded"}]})";
  const fs::path report = dir.path / "stages_report.json";
  const Run r = sweep_eval("--spawns 6 --seed 3 --sweep '" + sweep.string() + "' --json '" +
                           report.string() + "'");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const json swept = json::parse(parkbench::io::read_file(report)).at("settings");
  REQUIRE(swept.size() == 4);
  const char* flags[] = {"--spawn-stage 2", "--spawn-stage 5 --preset shielded", "",
                         "--spawn-stage 2 --preset shielded"};
  for (int i = 0; i < 4; ++i) {
    INFO("setting " << i);
    const fs::path one = dir.path / "one.json";
    const Run single = sweep_eval("--spawns 6 --seed 3 " + std::string(flags[i]) + " --json '" +
                                  one.string() + "'");
    REQUIRE(single.code == 0);
    const json expected = json::parse(parkbench::io::read_file(one));
    const json& got = swept[i];
    REQUIRE(got.at("cases").size() == expected.at("cases").size());
    for (std::size_t k = 0; k < got.at("cases").size(); ++k) {
      const json &a = got["cases"][k], &b = expected["cases"][k];
      CHECK(a.at("scenario") == b.at("scenario"));
      CHECK(a.at("success") == b.at("success"));
      CHECK(a.at("distance_m") == b.at("distance_m"));
    }
  }
  CHECK(swept[2].at("cases").size() == 5);  // the bundled folder's logged starts
  // Each report names the stage its cases were spawned as; the logged starts' names none.
  CHECK(swept[0].at("spawn_stage") == 2);
  CHECK(swept[1].at("spawn_stage") == 5);
  CHECK_FALSE(swept[2].contains("spawn_stage"));
  CHECK(swept[3].at("spawn_stage") == 2);
}

TEST_CASE("parkbench_eval --sweep: bad files and flags that do not apply", "[cli][sweep]") {
  if (!fs::exists(parkbench::test::eval_tool())) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("eval_sweep");
  auto file = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.path / name) << text;
    return " --sweep '" + (dir.path / name).string() + "'";
  };
  const std::string good = file("good.json", R"({"settings": [{"label": "greedy"}]})");
  const struct {
    std::string flags, message;
  } cases[] = {
      {" --sweep /nonexistent/s.json", "--sweep: File does not exist: /nonexistent/s.json"},
      {file("empty.json", R"({"settings": []})"), "with at least one setting"},
      {file("key.json", R"({"settings": [{"label": "a", "sett": "x=1"}]})"),
       "key.json: config key 'settings/0/sett': unknown key"},
      {file("label.json", R"({"settings": [{"set": "shield/enabled=true"}]})"),
       "label.json: config key 'settings/0/label': missing"},
      {file("twice.json", R"({"settings": [{"label": "a"}, {"label": "a"}]})"),
       "twice.json: config key 'settings/1/label': 'a' repeats settings[0]'s label"},
      {file("ptwice.json", R"({"settings": [{"label": "a"}], "perturbations": [{"label": "p"},
          {"label": "q"}, {"label": "p"}]})"),
       "ptwice.json: config key 'perturbations/2/label': 'p' repeats perturbations[0]'s label"},
      {file("pempty.json", R"({"settings": [{"label": "a"}], "perturbations": [{"label": ""}]})"),
       "pempty.json: config key 'perturbations/0/label': empty"},
      {file("type.json", R"({"settings": [{"label": "a", "set": {"shield": {"enabled": true}}}]})"),
       "type.json: config key 'settings/0/set': expected a string"},
      {file("bad_set.json", R"({"settings": [{"label": "mine", "set": "no_such_key=1"}]})"),
       "setting 'mine': "},
      {good + " --csv x.csv", "--sweep: --csv does not apply"},
      {good + " --label x", "--sweep: --label does not apply"},
      {good + " --suite generalisation", "--suite excludes --sweep"},
      {file("stage0.json", R"({"settings": [{"label": "a", "spawn_stage": 0}]})"),
       "stage0.json: config key 'settings/0/spawn_stage': 0 is out of range [1, 7]"},
      {file("stage8.json", R"({"settings": [{"label": "a", "spawn_stage": 8}]})"),
       "stage8.json: config key 'settings/0/spawn_stage': 8 is out of range [1, 7]"},
      {file("stages.json", R"({"settings": [{"label": "s", "spawn_stage": 3}]})") +
           " --spawn-stage 2",
       "--sweep: --spawn-stage does not apply: setting 's' of "},
      {file("pkey.json", R"({"settings": [{"label": "a"}], "perturbations": [{"label": "p",
          "noise": 1}]})"),
       "pkey.json: config key 'perturbations/0/noise': unknown key"},
      {file("prep.json", R"({"settings": [{"label": "a"}], "perturbations": [{"label": "p",
          "repeat": 3}]})"),
       "prep.json: config key 'perturbations/0/repeat': without a perturbation"},
      {file("pkeep.json", R"({"settings": [{"label": "a"}], "perturbations": [{"label": "p",
          "keep_points": 2}]})"),
       "pkeep.json: config key 'perturbations/0': "},
      {file("pstart.json", R"({"settings": [{"label": "a"}], "perturbations": [{"label": "p",
          "perturb_start": 0.3}]})"),
       "pstart.json: config key 'perturbations/0/perturb_start': expected a string"},
      {file("pcomma.json", R"({"settings": [{"label": "a"}], "perturbations": [{"label": "p",
          "perturb_start": "0.3"}]})"),
       "pcomma.json: config key 'perturbations/0/perturb_start': expected \"M,DEG\""},
      {file("pnum.json", R"({"settings": [{"label": "a"}], "perturbations": [{"label": "p",
          "perturb_start": "0.3,x"}]})"),
       "pnum.json: config key 'perturbations/0/perturb_start': DEG = 'x': not a finite number"},
      {file("grid.json", R"({"settings": [{"label": "a"}], "perturbations": [{"label": "p"}]})") +
           " --point-noise 0.1",
       "--sweep: --point-noise does not apply"},
  };
  for (const auto& c : cases) {
    INFO("flags: " << c.flags);
    const Run r = sweep_eval(c.flags);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find("error: ") != std::string::npos);
    CHECK(r.output.find(c.message) != std::string::npos);
    CHECK(r.output.find("| setting |") == std::string::npos);
  }
}

// Several planners in one run (parkbench_eval --planner a,b), the success-against-budget plot,
// path files for parkbench_render, and the conventions: parkbench_train --set and
// --print-config, a progress line in parkbench_generate, --quiet, the render legend and default
// title. Skipped when a tool is not built.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace trust_compare {

bool compare_built(const std::string& tool) {
  return fs::exists(parkbench::test::bin_dir() / tool);
}

parkbench::test::CommandRun compare_run(const std::string& tool, const std::string& arguments) {
  return parkbench::test::run_command("cd '" + parkbench::test::repo_dir().string() + "' && '" +
                                      (parkbench::test::bin_dir() / tool).string() + "' " +
                                      arguments);
}

std::string compare_q(const fs::path& p) { return "'" + p.string() + "'"; }

}  // namespace trust_compare

using namespace trust_compare;

TEST_CASE(
    "parkbench_eval --planner a,b: the same cases, one table, one report, a budget plot "
    "and path files",
    "[trust][cli][compare]") {
  if (!compare_built("parkbench_eval") || !compare_built("parkbench_render")) {
    WARN("tools not built; skipping");
    return;
  }
  const parkbench::test::TempDir dir("trust_compare");
  const fs::path scenes = dir.path / "scenes";
  fs::create_directories(scenes);
  for (const char* name : {"perpendicular_slot", "angled_slot"})
    fs::copy_file(parkbench::test::bundled_dir() / (std::string(name) + ".json"),
                  scenes / (std::string(name) + ".json"));
  const fs::path out = dir.path / "out";
  const auto r =
      compare_run("parkbench_eval", "--planner hybrid_astar,rl --time-budget 2 --scenarios " +
                                        compare_q(scenes) + " --json " + compare_q(out / "r.json") +
                                        " --budget-plot " + compare_q(out / "budget.svg") +
                                        " --paths-dir " + compare_q(out / "paths"));
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("| hybrid_astar |"));
  CHECK_THAT(r.output, Catch::Contains("| rl |"));
  CHECK(r.output.find("| Method |") == r.output.rfind("| Method |"));  // one table
  const json j = json::parse(parkbench::io::read_file(out / "r.json"));
  CHECK(j.at("schema_version") == 2);
  CHECK(j.at("planners") == json::array({"hybrid_astar", "rl"}));
  REQUIRE(j.at("runs").size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const json& run = j.at("runs").at(i);
    CHECK(run.at("n") == 2);
    CHECK(run.at("cases").at(0).at("scenario") == "angled_slot");  // the same cases, in order
    CHECK(run.at("provenance").at("planner").at("name") == j.at("planners").at(i));
  }
  CHECK(j.at("runs").at(1).at("provenance").at("planner").at("policy").contains("sha256"));
  const std::string svg = parkbench::io::read_file(out / "budget.svg");
  CHECK_THAT(svg, Catch::StartsWith("<"));
  CHECK_THAT(svg, Catch::Contains("hybrid_astar"));
  CHECK_THAT(svg, Catch::Contains("cases solved"));
  // The path files are what parkbench_render --path reads.
  const fs::path path = out / "paths" / "hybrid_astar" / "angled_slot.json";
  REQUIRE(fs::is_regular_file(path));
  const auto render =
      compare_run("parkbench_render", compare_q(scenes / "angled_slot.json") + " --path " +
                                          compare_q(path) + " -o " + compare_q(dir.path / "a.svg"));
  INFO(render.output);
  CHECK(render.code == 0);
  const std::string picture = parkbench::io::read_file(dir.path / "a.svg");
  CHECK_THAT(picture, Catch::Contains("class=\"legend\""));
  CHECK_THAT(picture, Catch::Contains("path, reverse"));
  CHECK_THAT(picture, Catch::Contains(">angled_slot<"));  // the default title
  const auto bare =
      compare_run("parkbench_render", compare_q(scenes / "angled_slot.json") + " --no-legend -o " +
                                          compare_q(dir.path / "b.svg"));
  CHECK(bare.code == 0);
  CHECK_THAT(parkbench::io::read_file(dir.path / "b.svg"), !Catch::Contains("class=\"legend\""));

  // A single planner's folder run writes path files and a budget plot too.
  const auto one =
      compare_run("parkbench_eval", "--time-budget 2 --scenarios " + compare_q(scenes) +
                                        " --paths-dir " + compare_q(out / "one") +
                                        " --budget-plot " + compare_q(out / "one.svg"));
  INFO(one.output);
  CHECK(one.code == 0);
  CHECK(fs::is_regular_file(out / "one" / "perpendicular_slot.json"));
  CHECK(fs::is_regular_file(out / "one.svg"));

  // Mistakes: an unknown or repeated planner, a setting that applies to one planner.
  const struct {
    std::string arguments, message;
  } bad[] = {
      {"--planner hybrid_astar,hybrid_star", "--planner: hybrid_star not in {"},
      {"--planner rl,rl", "--planner: rl is named twice"},
      {"--planner rl,hybrid_astar --preset retry",
       "--planner rl,hybrid_astar: --preset applies to one planner"},
      {"--planner hybrid_astar,rl --vehicle tpcap",
       "--planner rl: --vehicle: the rl planner drives the car its policy was trained with"},
      {"--suite generalisation --paths-dir " + compare_q(out / "p"),
       "--paths-dir: writes the paths of a folder run"},
  };
  for (const auto& b : bad) {
    const auto e =
        compare_run("parkbench_eval", "--scenarios " + compare_q(scenes) + " " + b.arguments);
    INFO(b.arguments << "\n" << e.output);
    CHECK(e.code == 1);
    CHECK_THAT(e.output, Catch::Contains(b.message));
  }
}

TEST_CASE("parkbench_train --set and --print-config, --quiet, parkbench_generate progress",
          "[trust][cli][conventions]") {
  const parkbench::test::TempDir dir("trust_conventions");
  if (compare_built("parkbench_train")) {
    const fs::path config = dir.write("c.json", R"({"num_envs": 2})");
    const fs::path run = dir.path / "run";
    const auto p = compare_run("parkbench_train",
                               "--config " + compare_q(config) +
                                   " --set ppo/learning_rate=0.0001,seed=9 --print-config --out " +
                                   compare_q(run));
    INFO(p.output);
    REQUIRE(p.code == 0);
    const json printed = json::parse(p.output);
    CHECK(printed.at("num_envs") == 2);  // from --config
    CHECK(printed.at("seed") == 9);      // from --set
    CHECK(printed.at("ppo").at("learning_rate") == 0.0001);
    CHECK(printed.contains("network"));  // defaults filled in
    CHECK(!fs::exists(run));             // nothing touched
    const auto typo = compare_run("parkbench_train", "--set ppo/learnin_rate=1 --print-config");
    CHECK(typo.code == 1);
    CHECK_THAT(typo.output, Catch::Contains("--set 'ppo/learnin_rate=1'"));
    CHECK_THAT(typo.output, Catch::Contains("learnin_rate"));
    const auto classic = compare_run("parkbench_train", "--env cartpole --set seed=1");
    CHECK(classic.code == 1);
    CHECK_THAT(classic.output, Catch::Contains("parkbench_ppo_check --env cartpole"));
  }
  if (compare_built("parkbench_generate")) {
    const std::string args = "--family rear_in --n 2 --seed 3 --no-check --out ";
    const auto g = compare_run("parkbench_generate", args + compare_q(dir.path / "g"));
    INFO(g.output);
    CHECK(g.code == 0);
    CHECK_THAT(g.output, Catch::Contains("generate 2/2"));
    CHECK_THAT(g.output, Catch::Contains("scenes/s"));
    CHECK_THAT(g.output, Catch::Contains("ETA"));
    const auto quiet =
        compare_run("parkbench_generate", args + compare_q(dir.path / "q") + " --quiet");
    CHECK(quiet.code == 0);
    CHECK_THAT(quiet.output, !Catch::Contains("scenes/s"));
    CHECK_THAT(quiet.output, Catch::Contains("wrote 2 scenes"));  // the result itself stays
  }
  if (compare_built("parkbench_eval")) {
    // --print-config: the planner's every field, no scenarios needed, nothing written.
    const auto printed =
        parkbench::test::run_command("cd " + compare_q(dir.path) + " && " +
                                     compare_q(parkbench::test::bin_dir() / "parkbench_eval") +
                                     " --preset paper --set n_steer=6 --json " +
                                     compare_q(dir.path / "never/r.json") + " --print-config");
    INFO(printed.output);
    REQUIRE(printed.code == 0);
    const json settings = json::parse(printed.output);
    CHECK(settings.at("n_steer") == 6);
    CHECK(settings.contains("xy_resolution_m"));
    CHECK(!fs::exists(dir.path / "never"));
    const auto quiet = compare_run("parkbench_eval",
                                   "--scenarios scenarios --only angled_slot "
                                   "--time-budget 2 --quiet");
    CHECK(quiet.code == 0);
    CHECK_THAT(quiet.output, !Catch::Contains("info"));
    CHECK_THAT(quiet.output, !Catch::Contains("cases/s"));
    CHECK_THAT(quiet.output, Catch::Contains("| hybrid_astar |"));
  }
}

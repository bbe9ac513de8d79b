// The evaluation runner, its JSON / CSV / table output, the planner registry and the CLI.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "parkbench/core/error.hpp"
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/ompl_planner.hpp"
#include "test_support.hpp"

using namespace parkbench;
using nlohmann::json;

namespace {

Scenario straight(const std::string& name, double distance) {
  Scenario s;
  s.name = name;
  s.start = {0.0, 0.0, 0.0};
  s.target = {distance, 0.0, 0.0};
  return s;
}

//! A planner that drives straight ahead `overshoot` past the target's x (to exercise failures).
class StraightLine final : public Planner {
public:
  std::string name() const override { return "straight_line"; }
  PlanResult plan(const Scenario& s, const PlanOptions&) override {
    PlanResult r;
    r.status = PlanStatus::Success;
    const double end = s.target.x + (s.name == "miss" ? 1.0 : 0.0);
    for (double x = 0.0; x < end; x += 0.1) r.path.push_back({{x, 0.0, 0.0}, 0.0, 1});
    r.path.push_back({{end, 0.0, 0.0}, 0.0, 1});
    return r;
  }
};

}  // namespace

TEST_CASE("evaluate scores every case and summarises", "[evaluation]") {
  const std::vector<Scenario> scenarios{straight("a", 5.0), straight("miss", 5.0),
                                        straight("b", 8.0)};
  eval::EvalOptions options;
  std::size_t calls = 0;
  const eval::EvalReport report = eval::evaluate(
      scenarios, [] { return std::make_unique<StraightLine>(); }, options,
      [&](std::size_t done, std::size_t total, const eval::CaseResult&) {
        ++calls;
        CHECK(done <= total);
      });
  CHECK(calls == 3);
  CHECK(report.planner == "straight_line");
  REQUIRE(report.cases.size() == 3);
  CHECK(report.cases[0].scenario == "a");
  CHECK(report.cases[0].metrics.success);
  CHECK_FALSE(report.cases[1].metrics.success);
  CHECK(report.summary.successes == 2);
  CHECK(report.summary.success_rate == Approx(2.0 / 3.0));
  CHECK(report.summary.mean_distance_m == Approx(6.5));

  options.threads = 0;
  REQUIRE_THROWS_WITH(eval::evaluate(
                          scenarios, [] { return std::make_unique<StraightLine>(); }, options),
                      Catch::Contains("threads = 0"));
}

TEST_CASE("evaluate gives the same cases on 1 and 2 threads", "[evaluation]") {
  std::vector<Scenario> scenarios;
  for (int i = 0; i < 4; ++i) scenarios.push_back(straight("s" + std::to_string(i), 4.0 + i));
  scenarios[2].target = {-6.0, 2.0, 0.3};  // needs reversing
  auto factory = [] { return make_planner("hybrid_astar", json::object()); };
  eval::EvalOptions options;
  const eval::EvalReport one = eval::evaluate(scenarios, factory, options);
  options.threads = 2;
  const eval::EvalReport two = eval::evaluate(scenarios, factory, options);
  REQUIRE(one.cases.size() == two.cases.size());
  for (std::size_t i = 0; i < one.cases.size(); ++i) {
    CHECK(one.cases[i].metrics.success);
    CHECK(one.cases[i].metrics.distance_m == two.cases[i].metrics.distance_m);
    CHECK(one.cases[i].metrics.pivots == two.cases[i].metrics.pivots);
    CHECK(one.cases[i].plan.path.size() == two.cases[i].plan.path.size());
  }
}

TEST_CASE("report JSON, CSV and table", "[evaluation][report]") {
  const std::vector<Scenario> scenarios{straight("a", 5.0), straight("miss", 5.0)};
  const eval::EvalReport report =
      eval::evaluate(scenarios, [] { return std::make_unique<StraightLine>(); }, {});
  const json j = json::parse(eval::report_to_json(report));
  for (const char* key :
       {"planner", "n", "success_rate", "mean_time_s", "mean_distance_m", "mean_pivots", "cases"})
    CHECK(j.contains(key));
  CHECK(j["planner"] == "straight_line");
  CHECK(j["n"] == 2);
  CHECK(j["success_rate"].get<double>() == Approx(0.5));
  REQUIRE(j["cases"].size() == 2);
  for (const char* key : {"scenario", "success", "status", "time_s", "distance_m", "pivots"})
    CHECK(j["cases"][0].contains(key));
  CHECK(j["cases"][0]["status"] == "success");
  CHECK(j["cases"][1]["success"] == false);

  const std::string csv = eval::report_to_csv(report);
  CHECK(csv.rfind("scenario,success,status,time_s,distance_m,pivots", 0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);

  score::Summary s;
  s.success_rate = 0.471;
  s.mean_time_s = 0.4249;
  s.mean_distance_m = 22.34;
  s.mean_pivots = 3.16;
  const std::string table = eval::format_table({{"Hybrid A*", s}});
  CHECK_THAT(table, Catch::Contains("| Method | Succ. (%) | Time (s) | Dist. (m) | Pivots |"));
  CHECK_THAT(table, Catch::Contains("| Hybrid A* | 47.1 | 0.42 | 22.3 | 3.2 |"));

  const auto file = std::filesystem::temp_directory_path() / "parkbench_test_report.json";
  eval::save_report_json(report, file);
  CHECK(json::parse(io::read_file(file))["n"] == 2);
  std::filesystem::remove(file);
}

TEST_CASE("paper-layout table with CL and Chunking columns, from saved reports", "[evaluation]") {
  eval::EvalReport report;
  report.planner = "rl";
  report.label = "PPO (ours)";
  report.cl = "yes";
  report.chunking = "h = 4";
  report.summary.n = 51;
  report.summary.successes = 50;
  report.summary.success_rate = 50.0 / 51.0;
  report.summary.mean_time_s = 0.00312;
  report.summary.mean_distance_m = 18.26;
  report.summary.mean_pivots = 2.04;
  const auto dir = std::filesystem::temp_directory_path() / "parkbench_test_table";
  std::filesystem::create_directories(dir);
  eval::save_report_json(report, dir / "r.json");
  const eval::EvalReport back = eval::load_report_summary(dir / "r.json");
  CHECK(back.label == "PPO (ours)");
  CHECK(back.summary.successes == 50);
  const std::string table = eval::format_table(
      {{back.label, back.summary, back.cl, back.chunking}, {"Hybrid A*", back.summary}});
  CHECK_THAT(table, Catch::StartsWith("| Method | CL | Chunking | Succ. (%) | Time (s) |"));
  CHECK_THAT(table, Catch::Contains("| PPO (ours) | yes | h = 4 | 98.0 | 0.0031 | 18.3 | 2.0 |"));
  CHECK_THAT(table, Catch::Contains("| Hybrid A* | - | - | 98.0 |"));
  score::Summary none;
  none.n = 51;
  CHECK_THAT(eval::format_table({{"PPO", none}}), Catch::Contains("| PPO | 0.0 | - | - | - |"));
  score::Summary paper;  // a row typed in from a paper: no case count
  paper.success_rate = 0.922;
  paper.mean_time_s = 0.2;
  CHECK_THAT(eval::format_table({{"paper", paper}}), Catch::Contains("| paper | 92.2 | 0.20 |"));

  io::write_file_atomically(dir / "bad.json", "{\"n\": 51, \"success_rate\": 1.5}");
  CHECK_THROWS_WITH(eval::load_report_summary(dir / "bad.json"), Catch::Contains("bad.json"));
  io::write_file_atomically(dir / "cut.json", "{\"n\": 51, \"succ");
  CHECK_THROWS_WITH(eval::load_report_summary(dir / "cut.json"), Catch::Contains("malformed JSON"));
  io::write_file_atomically(dir / "nan.json",
                            "{\"n\": 5, \"success_rate\": 0.5, \"mean_time_s\": \"x\"}");
  CHECK_THROWS_WITH(eval::load_report_summary(dir / "nan.json"), Catch::Contains("mean_time_s"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("planner registry", "[evaluation][registry]") {
  CHECK(has_planner("hybrid_astar"));
  auto planner = make_planner("hybrid_astar", json{{"preset", "paper_new"}, {"n_steer", 9}});
  auto* hybrid = dynamic_cast<HybridAStar*>(planner.get());
  REQUIRE(hybrid);
  CHECK(hybrid->config().switch_back_cost == 2.0);
  CHECK(hybrid->config().n_steer == 9);
  CHECK(make_planner("hybrid_astar", json()) != nullptr);
  REQUIRE_THROWS_WITH(
      make_planner("dijkstra", json::object()),
      Catch::Contains("unknown planner 'dijkstra'") && Catch::Contains("hybrid_astar"));
  REQUIRE_THROWS_WITH(make_planner("hybrid_astar", json{{"n_stear", 9}}),
                      Catch::Contains("'n_stear'"));
  REQUIRE_THROWS_WITH(make_planner("hybrid_astar", json{{"xy_resolution_m", "big"}}),
                      Catch::Contains("xy_resolution_m"));
  REQUIRE_THROWS_WITH(make_planner("hybrid_astar", json{{"preset", "nope"}}),
                      Catch::Contains("unknown preset 'nope'"));
  // The OMPL planners are registered in every build; their configs are checked in every build.
  CHECK(has_planner("ompl_rrtconnect"));
  CHECK(has_planner("ompl_rrtstar"));
  CHECK(has_planner("ompl_bitstar"));
  REQUIRE_THROWS_WITH(make_planner("ompl_rrtconnect", json{{"range_m", -2.0}}),
                      Catch::Contains("range_m = -2"));
  REQUIRE_THROWS_WITH(make_planner("ompl_rrtstar", json{{"rang_m", 2.0}}),
                      Catch::Contains("'rang_m'"));
  REQUIRE_THROWS_WITH(make_planner("ompl_bitstar", json{{"algorithm", "rrtstar"}}),
                      Catch::Contains("set by the planner's name"));
  if (ompl_available()) {
    CHECK(make_planner("ompl_bitstar", json::object())->name() == "ompl_bitstar");
  } else {
    REQUIRE_THROWS_WITH(make_planner("ompl_rrtconnect", json::object()),
                        Catch::Contains("-DPARKBENCH_WITH_OMPL=ON"));
  }
  register_planner(
      {"straight_line", test::kTestPlannerDescription,
       [](const json&) -> std::unique_ptr<Planner> { return std::make_unique<StraightLine>(); }});
  CHECK(make_planner("straight_line", json())->name() == "straight_line");
  // Each entry names the presets its config takes; one without presets names none.
  for (const PlannerEntry& e : planner_entries()) {
    if (e.name == "hybrid_astar") CHECK(e.presets == HybridAStarConfig::preset_names());
    if (e.name == "straight_line" || e.name == "primitive_astar") CHECK(e.presets.empty());
  }
  // JSON round trip of the config, degrees included.
  json j;
  j = nlohmann::json(HybridAStarConfig::preset("paper_new"));
  CHECK(j["yaw_resolution_deg"].get<double>() == Approx(5.0));
  HybridAStarConfig back;
  parkbench::io::read_into(j, back);
  CHECK(back.heuristic_cost == 1.0);
  CHECK(back.yaw_resolution_rad == Approx(deg_to_rad(5.0)));
}

TEST_CASE("parkbench_eval CLI", "[evaluation][cli]") {
  const auto exe = test::bin_dir() / "parkbench_eval";
  if (!std::filesystem::exists(exe)) {
    WARN("parkbench_eval not built at " << exe << "; skipped");
    return;
  }
  const auto dir = std::filesystem::temp_directory_path() / "parkbench_test_eval_cli";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "scenarios");
  for (const auto& [name, distance] : {std::pair<const char*, double>{"one", 6.0}, {"two", 9.0}}) {
    Scenario s = straight(name, distance);
    s.obstacles.push_back({{{-5.0, 6.0}, {20.0, 6.0}}});  // the loader wants an obstacle
    save_scenario(s, dir / "scenarios" / (std::string(name) + ".json"));
  }
  const std::string base = exe.string() + " --scenarios " + (dir / "scenarios").string();
  const std::string quiet = " > " + (dir / "out.txt").string() + " 2>&1";
  REQUIRE(std::system((base + " --threads 2 --json " + (dir / "r.json").string() + " --csv " +
                       (dir / "r.csv").string() + quiet)
                          .c_str()) == 0);
  const json j = json::parse(io::read_file(dir / "r.json"));
  CHECK(j["n"] == 2);
  CHECK(j["success_rate"] == 1.0);
  CHECK_THAT(io::read_file(dir / "out.txt"), Catch::Contains("| hybrid_astar | ✗ | ✗ | 100.0 |"));
  // Bad input: a clear error and exit status 1.
  CHECK(std::system((base + " --planner nope" + quiet).c_str()) != 0);
  CHECK_THAT(io::read_file(dir / "out.txt"), Catch::Contains("--planner: nope not in {"));
  CHECK(std::system((base + " --preset nope" + quiet).c_str()) != 0);
  CHECK(std::system((base + " --threads x" + quiet).c_str()) != 0);
  CHECK(std::system((exe.string() + " --scenarios /nonexistent/dir" + quiet).c_str()) != 0);
  CHECK(std::system((base + " --repeat 2" + quiet).c_str()) != 0);
  CHECK_THAT(io::read_file(dir / "out.txt"), Catch::Contains("without a perturbation"));
  CHECK(std::system((base + " --perturb-start 0.3" + quiet).c_str()) != 0);
  CHECK_THAT(io::read_file(dir / "out.txt"), Catch::Contains("expected M,DEG"));
  CHECK(std::system((base + " --spawn-stage 8" + quiet).c_str()) != 0);
  CHECK_THAT(io::read_file(dir / "out.txt"), Catch::Contains("--spawn-stage"));
  // --planner rl without --policy runs the shipped policy (the tests run in the source tree).
  REQUIRE(std::filesystem::exists("models/generalist/policy.pbck"));
  REQUIRE(std::system(
              (base + " --planner rl --json " + (dir / "rl.json").string() + quiet).c_str()) == 0);
  const json rl = json::parse(io::read_file(dir / "rl.json"));
  CHECK(rl["planner"] == "rl");
  CHECK(rl["chunking"] == "✓ (h = 4, sequence)");
  CHECK(rl["cl"] == "✓");
  // The same policy with the safety shield: a planner preset, labelled as such.
  REQUIRE(std::system((base + " --planner rl --preset shielded --json " +
                       (dir / "shielded.json").string() + quiet)
                          .c_str()) == 0);
  const json shielded = json::parse(io::read_file(dir / "shielded.json"));
  CHECK(shielded["label"] == "rl (shielded)");
  CHECK(shielded["successes"].get<int>() >= rl["successes"].get<int>());
  // Retry keeps every greedy success and may add some.
  REQUIRE(std::system((base + " --planner rl --preset retry --json " +
                       (dir / "retry.json").string() + quiet)
                          .c_str()) == 0);
  const json retry = json::parse(io::read_file(dir / "retry.json"));
  CHECK(retry["label"] == "rl (retry)");
  CHECK(retry["successes"].get<int>() >= rl["successes"].get<int>());
  std::filesystem::remove_all(dir);
}

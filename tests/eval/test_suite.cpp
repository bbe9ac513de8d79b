// Evaluation suites: the suite file (default suite, bad files), loading and generating its sets,
// the suite's JSON and table, and parkbench_eval --suite.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/eval/suite.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

//! Jumps from the start straight to the target: a success whenever both poses are free, with
//! the start-target distance as its length. Fast and exact, for checking the bookkeeping.
class Teleport final : public Planner {
public:
  std::string name() const override { return "teleport"; }
  PlanResult plan(const Scenario& s, const PlanOptions&) override {
    PlanResult r;
    r.status = PlanStatus::Success;
    r.path = {{s.start, 0.0, 1}, {s.target, 0.0, 1}};
    return r;
  }
};

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("parkbench_test_suite_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

//! Writes `text` as a suite file and parses it; the file is named `bad.json`.
eval::Suite parse_text(const std::string& text) {
  const fs::path file = temp_dir("bad") / "bad.json";
  io::write_file_atomically(file, text);
  return eval::load_suite(file);
}

const char* kSmallSuite = R"({"suite": "small", "sets": [
  {"name": "bundled", "folder": "BUNDLED"},
  {"name": "tiny", "generate": {"family": "parallel", "seed": 2000123, "n": 2}},
  {"name": "absent", "folder": "/nonexistent/parkbench/folder", "optional": true}]})";

std::string small_suite_text() {
  std::string text = kSmallSuite;
  text.replace(text.find("BUNDLED"), 7, test::bundled_dir().string());
  return text;
}

}  // namespace

TEST_CASE(
    "the default suite: ParkBench, a 50-scene test set per family, real_lot validation and test "
    "sets, TPCAP, bundled",
    "[suite]") {
  const fs::path file = eval::find_suite("generalisation", {"configs/suites"});
  CHECK(file == fs::path("configs/suites/generalisation.json"));
  const eval::Suite suite = eval::load_suite(file);
  CHECK(suite.name == "generalisation");
  REQUIRE(suite.sets.size() == 15);
  std::set<generator::Family> families;
  std::set<std::string> folders;
  int lot_sets = 0;
  for (const eval::SuiteSet& set : suite.sets) {
    INFO(set.name);
    if (set.generated && set.generate.level == "real_lot") {
      // One validation and one test set per family: choose on the first, report the second.
      ++lot_sets;
      const bool validation = set.name.find("_val") != std::string::npos;
      CHECK(eval::seed_range(set.generate.seed) ==
            (validation ? eval::SeedRange::Validation : eval::SeedRange::Test));
      CHECK(set.generate.n == 25);
    } else if (set.generated) {
      families.insert(set.generate.family);
      CHECK(set.generate.n == 50);
      CHECK(eval::seed_range(set.generate.seed) == eval::SeedRange::Test);
      CHECK(set.generate.check_solvable);
    } else {
      folders.insert(set.folder.string());
    }
  }
  CHECK(families.size() == 4);
  CHECK(lot_sets == 8);
  // The download scripts' folders first (../shared/ and $PARKBENCH_DATA: test_trust_suite.cpp).
  CHECK(folders == std::set<std::string>{"data/parkbench/rear_in", "data/tpcap", "scenarios"});
  REQUIRE_THROWS_WITH(eval::find_suite("nope", {"configs/suites"}),
                      Catch::Contains("suite 'nope' not found (looked for nope, "
                                      "configs/suites/nope.json)"));
}

TEST_CASE("seed ranges: train, validation, test, nothing beyond", "[suite]") {
  CHECK(eval::seed_range(parkbench::kTrainSeedBegin) == eval::SeedRange::Train);
  CHECK(eval::seed_range(parkbench::kValidationSeedBegin - 1) == eval::SeedRange::Train);
  CHECK(eval::seed_range(parkbench::kValidationSeedBegin) == eval::SeedRange::Validation);
  CHECK(eval::seed_range(parkbench::kTestSeedBegin - 1) == eval::SeedRange::Validation);
  CHECK(eval::seed_range(parkbench::kTestSeedBegin) == eval::SeedRange::Test);
  CHECK(eval::seed_range(parkbench::kSeedEnd - 1) == eval::SeedRange::Test);
  REQUIRE_THROWS_WITH(eval::seed_range(parkbench::kSeedEnd),
                      Catch::Contains("seed 3000000 lies outside the reserved ranges"));
}

TEST_CASE("a small suite: one JSON entry and table row per set, skipped sets listed", "[suite]") {
  const fs::path file = temp_dir("small") / "small.json";
  io::write_file_atomically(file, small_suite_text());
  const eval::Suite suite = eval::load_suite(file);
  const std::vector<eval::LoadedSet> sets = eval::load_suite_sets(suite, 2);
  REQUIRE(sets.size() == 3);
  CHECK(sets[0].scenarios.size() == 5);
  REQUIRE(sets[1].scenarios.size() == 2);
  CHECK(sets[1].kind == "generated");
  CHECK(sets[2].skipped);
  // The generated set does not depend on the thread count.
  const std::vector<eval::LoadedSet> again = eval::load_suite_sets(suite, 1);
  CHECK(scenario_to_json(again[1].scenarios[1]) == scenario_to_json(sets[1].scenarios[1]));

  eval::EvalOptions options;
  options.threads = 2;
  std::size_t calls = 0;
  const eval::SuiteReport report = eval::run_suite(
      suite.name, sets, [] { return std::make_unique<Teleport>(); }, options,
      [&](const std::string&, std::size_t, std::size_t, const eval::CaseResult&) { ++calls; });
  CHECK(calls == 7);
  const json j = json::parse(eval::suite_report_to_json(report));
  CHECK(j["suite"] == "small");
  CHECK(j["planner"] == "teleport");
  REQUIRE(j["sets"].size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const json& set = j["sets"][i];
    INFO(set.dump().substr(0, 200));
    for (const char* key : {"name", "kind", "origin", "n", "successes", "success_rate",
                            "mean_time_s", "mean_distance_m", "mean_pivots", "cases"})
      CHECK(set.contains(key));
    CHECK(set["cases"].size() == set["n"].get<std::size_t>());
    // The summary is the one score::summarize() gives for that set alone.
    const score::Summary& s = report.sets[i].report.summary;
    CHECK(set["success_rate"].get<double>() == s.success_rate);
    CHECK(set["mean_distance_m"].get<double>() == s.mean_distance_m);
    double distance = 0.0;
    int successes = 0;
    for (const json& c : set["cases"]) {
      for (const char* key : {"scenario", "success", "status", "time_s", "distance_m", "pivots"})
        CHECK(c.contains(key));
      if (c["success"].get<bool>()) {
        distance += c["distance_m"].get<double>();
        ++successes;
      }
    }
    CHECK(set["successes"] == successes);
    if (successes > 0) CHECK(set["mean_distance_m"].get<double>() == Approx(distance / successes));
  }
  CHECK(j["sets"][0]["name"] == "bundled");
  CHECK(j["sets"][0]["kind"] == "folder");
  CHECK(j["sets"][1]["name"] == "tiny");
  CHECK_THAT(j["sets"][1]["origin"].get<std::string>(), Catch::Contains("(test seeds)"));
  REQUIRE(j["skipped"].size() == 1);
  CHECK(j["skipped"][0]["name"] == "absent");

  const std::string table = eval::format_suite_table(report);
  CHECK_THAT(table, Catch::StartsWith("| Set | Succ. (%) | Time (s) | Dist. (m) | Pivots |"));
  CHECK_THAT(table, Catch::Contains("| bundled (n = 5) |"));
  CHECK_THAT(table, Catch::Contains("| tiny (n = 2) |"));
  CHECK_THAT(table, Catch::Contains("absent: skipped"));
}

TEST_CASE("bad suite files name the file and the key", "[suite][errors]") {
  using Catch::Contains;
  REQUIRE_THROWS_WITH(parse_text("{\"sets\": ["), Contains("bad.json: malformed JSON"));
  REQUIRE_THROWS_WITH(parse_text("[]"), Contains("bad.json: suite: expected a JSON object"));
  REQUIRE_THROWS_WITH(parse_text("{}"), Contains("bad.json: config key 'sets': missing"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": []})"),
                      Contains("bad.json: config key 'sets': expected a non-empty array"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": [{"name": "a", "folder": "x"}], "set": 1})"),
                      Contains("bad.json: config key 'set': unknown key"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": [{"name": "a", "folder": "x", "n": 3}]})"),
                      Contains("bad.json: config key 'sets/0/n': unknown key"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": [{"folder": "x"}]})"),
                      Contains("bad.json: config key 'sets/0/name': missing"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": [{"name": "", "folder": "x"}]})"),
                      Contains("bad.json: config key 'sets/0/name': empty"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": [{"name": 3, "folder": "x"}]})"),
                      Contains("bad.json: config key 'sets/0/name': expected a string"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": [{"name": "a"}]})"),
                      Contains("bad.json: config key 'sets/0/folder': a set has either"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": [{"name": "a", "folder": "x",
                               "generate": {"family": "angled", "seed": 2000000, "n": 1}}]})"),
                      Contains("bad.json: config key 'sets/0/folder': a set has either"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": [{"name": "a", "folder": "x"},
                                              {"name": "a", "folder": "y"}]})"),
                      Contains("bad.json: config key 'sets/1/name': 'a' names two sets"));
  const std::string gen = R"({"sets": [{"name": "g", "generate": GEN}]})";
  auto with = [&](const std::string& request) {
    std::string text = gen;
    return parse_text(text.replace(text.find("GEN"), 3, request));
  };
  REQUIRE_THROWS_WITH(with(R"({"family": "diagonal", "seed": 2000000, "n": 1})"),
                      Contains("bad.json: config key 'sets/0/generate/family': "));
  REQUIRE_THROWS_WITH(with(R"({"family": "diagonal", "seed": 2000000, "n": 1})"),
                      Contains("diagonal"));
  REQUIRE_THROWS_WITH(with(R"({"seed": 2000000, "n": 1})"),
                      Contains("bad.json: config key 'sets/0/generate/family': missing"));
  REQUIRE_THROWS_WITH(with(R"({"family": "angled", "n": 1})"),
                      Contains("bad.json: config key 'sets/0/generate/seed': missing"));
  REQUIRE_THROWS_WITH(with(R"({"family": "angled", "seed": -1, "n": 1})"),
                      Contains("'sets/0/generate/seed': expected a non-negative integer, got -1"));
  REQUIRE_THROWS_WITH(with(R"({"family": "angled", "seed": 2.5, "n": 1})"),
                      Contains("'sets/0/generate/seed': expected a non-negative integer"));
  REQUIRE_THROWS_WITH(with(R"({"family": "angled", "seed": 9000000, "n": 1})"),
                      Contains("'sets/0/generate/seed': seed 9000000 lies outside the reserved"));
  REQUIRE_THROWS_WITH(with(R"({"family": "angled", "seed": 2000000})"),
                      Contains("'sets/0/generate/n': missing"));
  REQUIRE_THROWS_WITH(with(R"({"family": "angled", "seed": 2000000, "n": 0})"),
                      Contains("'sets/0/generate/n': 0 is out of range [1, 10000]"));
  // A set is held whole while it is evaluated: 100,000 scenes (3.6 GB) are refused at once.
  REQUIRE_THROWS_WITH(with(R"({"family": "angled", "seed": 2000000, "n": 100000})"),
                      Contains("'sets/0/generate/n': 100000 is out of range [1, 10000]"));
  REQUIRE_THROWS_WITH(with(R"({"family": "angled", "seed": 2000000, "n": "5"})"),
                      Contains("'sets/0/generate/n': expected an integer"));
  REQUIRE_THROWS_WITH(with(R"({"family": "angled", "seed": 2000000, "n": 1, "threads": 4})"),
                      Contains("'sets/0/generate/threads': unknown key"));
  REQUIRE_THROWS_WITH(parse_text(R"({"sets": [{"name": "g", "optional": true,
                               "generate": {"family": "angled", "seed": 2000000, "n": 1}}]})"),
                      Contains("'sets/0/optional': only a folder set can be optional"));
  REQUIRE_THROWS_WITH(eval::load_suite("/nonexistent/suite.json"),
                      Contains("/nonexistent/suite.json: no such suite file"));
  // A required folder that is absent fails when the sets are loaded, naming file and set.
  const eval::Suite missing =
      parse_text(R"({"sets": [{"name": "m", "folder": "/nonexistent/x"}]})");
  REQUIRE_THROWS_WITH(eval::load_suite_sets(missing),
                      Contains("bad.json: sets/0 ('m'): folder /nonexistent/x not found"));
  // A set that names an unknown generator level fails the same way.
  const eval::Suite level = parse_text(
      R"({"sets": [{"name": "l", "generate": {"family": "angled", "level": "no_such_level",
                                               "seed": 2000000, "n": 1}}]})");
  REQUIRE_THROWS_WITH(eval::load_suite_sets(level), Contains("bad.json: sets/0 ('l'): "));
}

TEST_CASE("parkbench_eval --suite", "[suite][cli]") {
  const auto exe = test::bin_dir() / "parkbench_eval";
  if (!fs::exists(exe)) {
    WARN("parkbench_eval not built at " << exe << "; skipped");
    return;
  }
  const fs::path dir = temp_dir("cli");
  io::write_file_atomically(dir / "small.json", small_suite_text());
  const std::string quiet = " > " + (dir / "out.txt").string() + " 2>&1";
  const std::string base = exe.string() + " --planner hybrid_astar --threads 2 --time-budget 5";
  REQUIRE(std::system((base + " --suite " + (dir / "small.json").string() + " --json " +
                       (dir / "r.json").string() + quiet)
                          .c_str()) == 0);
  const std::string out = io::read_file(dir / "out.txt");
  CHECK_THAT(out, Catch::Contains("| bundled (n = 5) |"));
  CHECK_THAT(out, Catch::Contains("| tiny (n = 2) |"));
  const json j = json::parse(io::read_file(dir / "r.json"));
  CHECK(j["planner"] == "hybrid_astar");
  CHECK(j["sets"].size() == 2);
  // Bad input: exit status 1 and a message naming the file and key.
  io::write_file_atomically(dir / "bad.json", R"({"sets": [{"name": "a", "folder": 7}]})");
  CHECK(std::system((base + " --suite " + (dir / "bad.json").string() + quiet).c_str()) != 0);
  CHECK_THAT(io::read_file(dir / "out.txt"),
             Catch::Contains("bad.json: config key 'sets/0/folder': expected a string"));
  CHECK(std::system((base + " --suite no_such_suite" + quiet).c_str()) != 0);
  CHECK_THAT(io::read_file(dir / "out.txt"), Catch::Contains("suite 'no_such_suite' not found"));
  CHECK(std::system((base + " --suite generalisation --scenarios scenarios" + quiet).c_str()) != 0);
  CHECK_THAT(io::read_file(dir / "out.txt"), Catch::Contains("--scenarios does not apply"));
  fs::remove_all(dir);
}

// The regression check of parkbench_eval's results: each planner variant below runs on the suite
// tests/data/golden_eval/suite.json (the bundled scenarios and a few generated scenes) and on the
// folder scenarios/ (with --paths-dir), and what it reports must equal the committed golden file
// tests/data/golden_eval/<variant>.json exactly: every case's status, success, length, pivots and
// message (which holds a search's expansions) and every path point. Measured times, provenance
// and schema stamps are left out (strip_volatile).
//
// A change that is meant to change results regenerates the golden files on purpose:
//   PARKBENCH_UPDATE_GOLDEN=1 build/bin/test_tools "[golden]"
// writes them (the test then passes with a warning); review and commit the diff with the change.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fs = std::filesystem;
namespace test = parkbench::test;
using nlohmann::json;

namespace {

struct Variant {
  std::string name;       //!< the golden file's stem
  std::string arguments;  //!< parkbench_eval's planner options
};

//! The planners whose results are held fixed: Hybrid A* in its default set-up and with either
//! search direction and heuristic, the fixture policy (trained on generated scenes) alone and
//! searching with it.
std::vector<Variant> variants() {
  const std::string policy = test::generated_scenes_policy().string();
  return {{"hybrid_astar", "--planner hybrid_astar"},
          {"hybrid_astar_from_start", "--planner hybrid_astar --set search_from_goal=false"},
          {"hybrid_astar_holonomic",
           "--planner hybrid_astar --set 'heuristic=\"holonomic\",search_from_goal=false'"},
          {"rl", "--planner rl --policy '" + policy + "'"},
          {"rl_search", "--planner rl_search --policy '" + policy + "'"}};
}

//! Drops what differs from run to run: measured times (every key in seconds, "..._s"), the
//! provenance (command line, host, commit) and the schema stamps.
void strip_volatile(json& j) {
  if (j.is_array()) {
    for (json& e : j) strip_volatile(e);
    return;
  }
  if (!j.is_object()) return;
  for (auto it = j.begin(); it != j.end();) {
    const std::string& key = it.key();
    const bool seconds = key.size() > 2 && key.compare(key.size() - 2, 2, "_s") == 0;
    if (seconds || key == "provenance" || key == "schema" || key == "schema_version") {
      it = j.erase(it);
    } else {
      strip_volatile(it.value());
      ++it;
    }
  }
}

//! Every place where `actual` differs from `golden`, as "JSON/POINTER: golden G, now A".
void differences(const json& golden, const json& actual, const std::string& where,
                 std::vector<std::string>& out) {
  if (golden.type() == actual.type() && golden.is_object()) {
    for (auto it = golden.begin(); it != golden.end(); ++it)
      if (!actual.contains(it.key()))
        out.push_back(where + "/" + it.key() + ": in the golden file, missing now");
      else
        differences(*it, actual.at(it.key()), where + "/" + it.key(), out);
    for (auto it = actual.begin(); it != actual.end(); ++it)
      if (!golden.contains(it.key()))
        out.push_back(where + "/" + it.key() + ": new, not in the golden file");
    return;
  }
  if (golden.type() == actual.type() && golden.is_array()) {
    if (golden.size() != actual.size())
      out.push_back(where + ": " + std::to_string(golden.size()) + " entries in the golden file, " +
                    std::to_string(actual.size()) + " now");
    for (std::size_t i = 0; i < golden.size() && i < actual.size(); ++i)
      differences(golden[i], actual[i], where + "/" + std::to_string(i), out);
    return;
  }
  if (golden != actual)
    out.push_back(where + ": golden " + golden.dump() + ", now " + actual.dump());
}

//! JSON with one line per object key and per array entry, except that an array of numbers
//! (a path point) stays on one line: the golden files stay small and their diffs readable.
void write_compact(const json& j, int indent, std::ostream& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string inner(static_cast<std::size_t>(indent + 1), ' ');
  const bool flat = j.is_array() &&
                    std::all_of(j.begin(), j.end(), [](const json& e) { return e.is_primitive(); });
  if (j.is_primitive() || j.empty() || flat) {
    out << j.dump();
  } else if (j.is_object()) {
    out << "{\n";
    for (auto it = j.begin(); it != j.end(); ++it) {
      out << inner << json(it.key()).dump() << ": ";
      write_compact(*it, indent + 1, out);
      out << (std::next(it) == j.end() ? "\n" : ",\n");
    }
    out << pad << '}';
  } else {
    out << "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out << inner;
      write_compact(j[i], indent + 1, out);
      out << (i + 1 == j.size() ? "\n" : ",\n");
    }
    out << pad << ']';
  }
}

json read_json(const fs::path& file) {
  std::ifstream in(file);
  INFO("reading " << file);
  REQUIRE(in.good());
  return json::parse(in);
}

//! parkbench_eval with `arguments`, from the repository's root (the suite names scenarios/
//! relative to it); fails the test, showing the output, unless it exits 0.
void run_eval(const std::string& arguments) {
  const std::string command =
      "cd '" + test::repo_dir().string() + "' && '" + test::eval_tool().string() + "' " + arguments;
  const test::CommandRun run = test::run_command(command);
  INFO(command << "\n" << run.output);
  REQUIRE(run.code == 0);
}

//! What the golden file holds for one variant: the suite's report, the folder's report and the
//! folder's paths, each point [x, y, heading, steer, direction].
json evaluate(const Variant& variant, const fs::path& work) {
  // A budget no case comes near (the slowest takes well under a second): a search that stops at
  // its deadline would make the results depend on the machine's load.
  const std::string common = variant.arguments + " --threads 1 --seed 1 --time-budget 120";
  const fs::path suite = test::repo_dir() / "tests" / "data" / "golden_eval" / "suite.json";
  run_eval(common + " --suite '" + suite.string() + "' --json '" + (work / "suite.json").string() +
           "'");
  run_eval(common + " --scenarios scenarios --json '" + (work / "folder.json").string() +
           "' --paths-dir '" + (work / "paths").string() + "'");
  json result{{"suite", read_json(work / "suite.json")},
              {"folder", read_json(work / "folder.json")},
              {"paths", json::object()}};
  for (const fs::path& file : test::json_files(work / "paths")) {
    const json saved = read_json(file);
    json points = json::array();
    for (const json& p : saved.at("path"))
      points.push_back(
          json::array({p.at("x"), p.at("y"), p.at("heading"), p.at("steer"), p.at("direction")}));
    result["paths"][file.stem().string()] = std::move(points);
  }
  strip_volatile(result);
  return result;
}

}  // namespace

TEST_CASE("parkbench_eval's results equal the golden files", "[golden][tools]") {
  if (!fs::exists(test::eval_tool())) {
    test::report_skip("parkbench_eval not built (PARKBENCH_BUILD_TOOLS=OFF)");
    return;
  }
  const char* update = std::getenv("PARKBENCH_UPDATE_GOLDEN");
  const bool regenerate = update && std::string(update) == "1";
  std::size_t compared = 0;
  for (const Variant& variant : variants()) {
    const test::TempDir work("golden_" + variant.name);
    const json actual = evaluate(variant, work.path);
    const fs::path golden_file =
        test::repo_dir() / "tests" / "data" / "golden_eval" / (variant.name + ".json");
    if (regenerate) {
      std::ofstream out(golden_file);
      write_compact(actual, 0, out);
      out << '\n';
      WARN("PARKBENCH_UPDATE_GOLDEN=1: wrote " << golden_file);
      continue;
    }
    std::vector<std::string> diffs;
    differences(read_json(golden_file), actual, variant.name, diffs);
    std::string shown;
    for (std::size_t i = 0; i < diffs.size() && i < 20; ++i) shown += "  " + diffs[i] + "\n";
    if (diffs.size() > 20) shown += "  ... and " + std::to_string(diffs.size() - 20) + " more\n";
    INFO(diffs.size() << " difference(s) from " << golden_file
                      << " (PARKBENCH_UPDATE_GOLDEN=1 regenerates it after a change meant to "
                         "change results):\n"
                      << shown);
    CHECK(diffs.empty());
    // Every variant plans paths: a golden file without them would hold nothing fixed.
    CHECK(actual.at("paths").size() == 5);
    ++compared;
  }
  CHECK(compared == (regenerate ? 0 : variants().size()));
}

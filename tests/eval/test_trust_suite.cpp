// Where a suite's folder sets find their data: "env" (e.g. $PARKBENCH_DATA) first, then the
// folders of "folder" in order (the download scripts' data/ first in the shipped suite), and a
// one-line skip message saying how to get the data ("get").
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/eval/suite.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace trust_suite {

//! Sets the environment variable `name` for the scope, then restores it.
class TrustEnv {
public:
  TrustEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~TrustEnv() {
    if (old_.empty())
      ::unsetenv(name_);
    else
      ::setenv(name_, old_.c_str(), 1);
  }
  TrustEnv(const TrustEnv&) = delete;
  TrustEnv& operator=(const TrustEnv&) = delete;

private:
  const char* name_;
  std::string old_;
};

parkbench::eval::Suite trust_suite_of(const std::string& set) {
  return parkbench::eval::parse_suite(nlohmann::json::parse(R"({"sets": [)" + set + "]}"),
                                      "t.json");
}

}  // namespace trust_suite

using namespace trust_suite;

TEST_CASE(
    "A suite's folder set: $env first, then its folders in order, then a skip saying how "
    "to get the data",
    "[trust][suite]") {
  const parkbench::test::TempDir dir("trust_suite");
  const fs::path one = dir.path / "one", two = dir.path / "two";
  fs::create_directories(one);
  fs::create_directories(two);
  fs::copy_file(parkbench::test::bundled_dir() / "angled_slot.json", one / "a.json");
  fs::copy_file(parkbench::test::bundled_dir() / "angled_slot.json", two / "a.json");
  fs::copy_file(parkbench::test::bundled_dir() / "narrow_aisle.json", two / "b.json");
  const std::string missing = (dir.path / "missing").string();
  const std::string set = R"({"name": "p", "folder": [")" + missing + R"(", ")" + two.string() +
                          R"(", ")" + one.string() +
                          R"("], "env": "PARKBENCH_TRUST_DATA", "get": "scripts/get.sh",
                          "optional": true})";
  const parkbench::eval::Suite suite = trust_suite_of(set);
  REQUIRE(suite.sets.size() == 1);
  CHECK(suite.sets[0].folder == missing);
  CHECK(suite.sets[0].fallbacks.size() == 2);
  ::unsetenv("PARKBENCH_TRUST_DATA");
  {  // the first folder that exists
    const auto sets = parkbench::eval::load_suite_sets(suite, 1);
    CHECK(sets[0].origin == two.string());
    CHECK(sets[0].scenarios.size() == 2);
  }
  {  // the variable wins
    const TrustEnv env("PARKBENCH_TRUST_DATA", one.string());
    const auto sets = parkbench::eval::load_suite_sets(suite, 1);
    CHECK(sets[0].origin == one.string());
    CHECK(sets[0].scenarios.size() == 1);
  }
  {  // a variable naming no folder is an error, not a silent skip
    const TrustEnv env("PARKBENCH_TRUST_DATA", missing);
    CHECK_THROWS_WITH(parkbench::eval::load_suite_sets(suite, 1),
                      Catch::Contains("$PARKBENCH_TRUST_DATA '" + missing + "': no such folder"));
  }
  {  // nothing there: skipped, the reason says where it looked and how to get the data
    const parkbench::eval::Suite none = trust_suite_of(
        R"({"name": "p", "folder": [")" + missing + R"(", ")" + missing +
        R"(2"], "env": "PARKBENCH_TRUST_DATA", "get": "scripts/get.sh", "optional": true})");
    const auto sets = parkbench::eval::load_suite_sets(none, 1);
    REQUIRE(sets[0].skipped);
    CHECK_THAT(sets[0].skip_reason, Catch::Contains("folder " + missing + ", " + missing + "2"));
    CHECK_THAT(sets[0].skip_reason,
               Catch::Contains("get it with scripts/get.sh or set $PARKBENCH_TRUST_DATA"));
    CHECK(sets[0].skip_reason.find('\n') == std::string::npos);
  }
  // A single folder reads as before.
  CHECK(trust_suite_of(R"({"name": "b", "folder": "scenarios"})").sets[0].fallbacks.empty());
  // Bad files name the key.
  CHECK_THROWS_WITH(trust_suite_of(R"({"name": "b", "folder": []})"),
                    Catch::Contains("sets/0/folder"));
  CHECK_THROWS_WITH(trust_suite_of(R"({"name": "b", "folder": ["a", 3]})"),
                    Catch::Contains("expected a folder path, got 3"));
  CHECK_THROWS_WITH(
      trust_suite_of(
          R"({"name": "g", "env": "X", "generate": {"family": "rear_in", "seed": 2000000, "n": 1}})"),
      Catch::Contains("only a folder set has \"env\" and \"get\""));
}

TEST_CASE(
    "The shipped suite reads ParkBench and TPCAP from the download scripts' folders and "
    "their variables",
    "[trust][suite]") {
  const parkbench::eval::Suite suite = parkbench::eval::load_suite(
      parkbench::test::repo_dir() / "configs/suites/generalisation.json");
  bool parkbench_set = false, tpcap_set = false;
  for (const auto& set : suite.sets) {
    if (set.name == "parkbench") {
      parkbench_set = true;
      CHECK(set.folder == "data/parkbench/rear_in");
      CHECK(set.env == "PARKBENCH_DATA");
      CHECK(set.get == "scripts/download_data.sh parkbench");
    }
    if (set.name == "tpcap") {
      tpcap_set = true;
      CHECK(set.folder == "data/tpcap");
      CHECK(set.env == "PARKBENCH_TPCAP_DATA");
      CHECK(set.get == "scripts/download_data.sh tpcap");
    }
  }
  CHECK(parkbench_set);
  CHECK(tpcap_set);
  // The script's defaults are those folders.
  const std::string script =
      parkbench::io::read_file(parkbench::test::repo_dir() / "scripts/download_data.sh");
  CHECK_THAT(script, Catch::Contains(R"(parkbench) target=${2:-data/parkbench/rear_in})"));
  CHECK_THAT(script, Catch::Contains(R"(tpcap) target=${2:-data/tpcap})"));
}

TEST_CASE("A suite's generated set, streamed with its progress, holds generate_set's scenes",
          "[trust][suite]") {
  const parkbench::eval::Suite suite = trust_suite_of(
      R"({"name": "g", "generate": {"family": "parallel", "seed": 2000077, "n": 3,
          "check_solvable": false}})");
  const auto sets = parkbench::eval::load_suite_sets(suite, 1);
  REQUIRE(sets.size() == 1);
  const auto direct = parkbench::generator::generate_set(
      parkbench::generator::default_generator_config(), suite.sets[0].generate);
  REQUIRE(sets[0].scenarios.size() == direct.scenes.size());
  for (std::size_t i = 0; i < direct.scenes.size(); ++i) {
    CHECK(sets[0].scenarios[i].name == direct.scenes[i].name);
    CHECK(sets[0].scenarios[i].start.x == direct.scenes[i].start.x);
    CHECK(sets[0].scenarios[i].obstacle_points.size() == direct.scenes[i].obstacle_points.size());
  }
}

// Config inheritance through "base": merge rules, path lookup, and the errors for bad chains.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "parkbench/core/error.hpp"
#include "parkbench/io/json_file.hpp"
#include "test_support.hpp"

using namespace parkbench;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}
}  // namespace

TEST_CASE("merge_json merges objects key by key and replaces everything else", "[json_file]") {
  json base = {{"seed", 0}, {"ppo", {{"lr", 3e-4}, {"epochs", 10}}}, {"sizes", {1, 2, 3}}};
  io::merge_json(base, {{"seed", 1}, {"ppo", {{"epochs", 4}}}, {"sizes", {7}}, {"new", true}});
  CHECK(base ==
        json{{"seed", 1}, {"ppo", {{"lr", 3e-4}, {"epochs", 4}}}, {"sizes", {7}}, {"new", true}});
}

TEST_CASE("a config's base is found from its folder upwards and merged under it", "[json_file]") {
  const test::TempDir dir("json_file");
  write(dir.path / "configs/base.json", R"({"seed": 0, "ppo": {"lr": 0.1, "epochs": 10}})");
  write(dir.path / "experiments/run/config.json",
        R"({"base": "configs/base.json", "ppo": {"epochs": 2}})");
  const json j = parkbench::io::read_config_json(dir.path / "experiments/run/config.json");
  CHECK(j == json{{"seed", 0}, {"ppo", {{"lr", 0.1}, {"epochs", 2}}}});
  CHECK_FALSE(j.contains("base"));

  SECTION("a base may itself have a base") {
    write(dir.path / "experiments/run2/config.json",
          R"({"base": "experiments/run/config.json", "seed": 5})");
    const json k = parkbench::io::read_config_json(dir.path / "experiments/run2/config.json");
    CHECK(k == json{{"seed", 5}, {"ppo", {{"lr", 0.1}, {"epochs", 2}}}});
  }
  SECTION("a file without base reads as it is") {
    CHECK(parkbench::io::read_config_json(dir.path / "configs/base.json") ==
          io::read_json_file(dir.path / "configs/base.json"));
  }
}

TEST_CASE("bad base chains are clear errors naming the file", "[json_file]") {
  const test::TempDir dir("json_file");
  const fs::path a = dir.path / "a.json", b = dir.path / "b.json";
  SECTION("missing base") {
    write(a, R"({"base": "nowhere.json"})");
    CHECK_THROWS_WITH(parkbench::io::read_config_json(a),
                      Catch::Contains("a.json") && Catch::Contains("nowhere.json"));
  }
  SECTION("base that is not a string") {
    write(a, R"({"base": 3})");
    CHECK_THROWS_WITH(parkbench::io::read_config_json(a), Catch::Contains("non-empty string"));
  }
  SECTION("a cycle") {
    write(a, R"({"base": "b.json"})");
    write(b, R"({"base": "a.json"})");
    CHECK_THROWS_WITH(parkbench::io::read_config_json(a), Catch::Contains("comes back"));
  }
  SECTION("a base that is not an object") {
    write(b, "[1, 2]");
    write(a, R"({"base": "b.json"})");
    CHECK_THROWS_WITH(parkbench::io::read_config_json(a), Catch::Contains("JSON object"));
  }
}

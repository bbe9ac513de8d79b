// The generator config: the committed default, JSON round trip, and bad input.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "parkbench/core/error.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::generator;
using Catch::Matchers::Contains;

namespace {

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "parkbench_test_generator_config";
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  io::write_file_atomically(file, text);
  return file;
}

std::filesystem::path committed_config() {
  return test::bundled_dir().parent_path() / "configs" / "generator.json";
}

}  // namespace

TEST_CASE("the committed configs/generator.json equals default_generator_config()", "[generator]") {
  const GeneratorConfig loaded = load_generator_config(committed_config());
  CHECK(generator_config_to_string(loaded) ==
        generator_config_to_string(default_generator_config()));
  // Byte for byte, so that `parkbench_generate --print-config > configs/generator.json` is the
  // way to update it.
  CHECK(io::read_file(committed_config()) ==
        generator_config_to_string(default_generator_config()));
}

TEST_CASE(
    "the default config validates and every family has easy, medium, hard, dead_end, real_lot",
    "[generator]") {
  const GeneratorConfig config = default_generator_config();
  REQUIRE_NOTHROW(config.validate());
  for (const Family f : {Family::RearIn, Family::HeadIn, Family::Parallel, Family::Angled}) {
    CHECK(config.family(f).levels.size() == 5);
    CHECK(config.level(f, "dead_end").aisle_end_prob == 1.0);
    CHECK(config.level(f, "real_lot").lot_prob == 1.0);
    CHECK(config.level(f, "real_lot").start_distance_m.max == 40.0);
    CHECK(config.level(f, "medium").lot_prob == 0.0);
    CHECK(config.level(f, "medium").sensor_spacing_m == 0.0);
    CHECK(config.level(f, "medium").aisle_end_prob == 0.0);
    CHECK(config.level_name(f, "") == "medium");
    CHECK_NOTHROW(config.level(f, "easy"));
    CHECK_NOTHROW(config.level(f, "hard"));
  }
}

TEST_CASE("a config file may override single fields of a level", "[generator]") {
  const auto file = temp_file("override.json",
                              R"({"rear_in": {"levels": {"medium": {"aisle_width_m": [7, 8]}}}})");
  const GeneratorConfig config = load_generator_config(file);
  CHECK(config.level(Family::RearIn, "medium").aisle_width_m.min == 7.0);
  CHECK(config.level(Family::RearIn, "medium").slot_width_m.min ==
        default_generator_config().level(Family::RearIn, "medium").slot_width_m.min);
  // Levels the file does not name keep their built-in values; a new name adds a level.
  CHECK(config.rear_in.levels.size() == 5);
  const auto added = temp_file(
      "added.json", R"({"head_in": {"levels": {"tight": {"slot_width_m": [2.2, 2.3]}}}})");
  const GeneratorConfig more = load_generator_config(added);
  CHECK(more.head_in.levels.size() == 6);
  CHECK(more.level(Family::HeadIn, "tight").slot_width_m.max == 2.3);
}

TEST_CASE("bad generator configs are errors naming the file and the key", "[generator]") {
  SECTION("unknown key") {
    const auto file =
        temp_file("typo.json", R"({"rear_in": {"levels": {"medium": {"aisle_widht_m": [6, 7]}}}})");
    REQUIRE_THROWS_WITH(load_generator_config(file),
                        Contains("typo.json") && Contains("rear_in/levels/medium/aisle_widht_m") &&
                            Contains("unknown key"));
  }
  SECTION("a range that is not [min, max]") {
    const auto file =
        temp_file("range.json", R"({"parallel": {"levels": {"easy": {"slot_depth_m": 2.4}}}})");
    REQUIRE_THROWS_WITH(load_generator_config(file),
                        Contains("range.json") && Contains("parallel/levels/easy/slot_depth_m") &&
                            Contains("expected [min, max]"));
  }
  SECTION("min above max") {
    const auto file =
        temp_file("order.json", R"({"angled": {"levels": {"hard": {"aisle_width_m": [6, 5]}}}})");
    REQUIRE_THROWS_WITH(load_generator_config(file),
                        Contains("order.json") && Contains("angled.hard.aisle_width_m = [6, 5]"));
  }
  SECTION("slot narrower than the car") {
    const auto file = temp_file(
        "narrow.json", R"({"rear_in": {"levels": {"medium": {"slot_width_m": [1.9, 2.4]}}}})");
    REQUIRE_THROWS_WITH(load_generator_config(file), Contains("narrow.json") &&
                                                         Contains("rear_in.medium.slot_width_m") &&
                                                         Contains("slot narrower than the car"));
  }
  SECTION("parallel slot shorter than the car") {
    const auto file = temp_file(
        "short.json", R"({"parallel": {"levels": {"medium": {"slot_width_m": [5.0, 6.0]}}}})");
    REQUIRE_THROWS_WITH(load_generator_config(file), Contains("parallel.medium.slot_width_m") &&
                                                         Contains("slot shorter than the car"));
  }
  SECTION("aisle too narrow") {
    const auto file = temp_file(
        "aisle.json", R"({"head_in": {"levels": {"easy": {"aisle_width_m": [2.5, 6.0]}}}})");
    REQUIRE_THROWS_WITH(load_generator_config(file),
                        Contains("head_in.easy.aisle_width_m") && Contains("aisle too narrow"));
  }
  SECTION("probability out of [0, 1]") {
    const auto file =
        temp_file("prob.json", R"({"rear_in": {"levels": {"hard": {"gap_prob": 1.5}}}})");
    REQUIRE_THROWS_WITH(load_generator_config(file), Contains("rear_in.hard.gap_prob = 1.5"));
  }
  SECTION("a default level that does not exist") {
    const auto file = temp_file("default.json", R"({"rear_in": {"default_level": "extreme"}})");
    REQUIRE_THROWS_WITH(load_generator_config(file),
                        Contains("default.json") && Contains("rear_in.default_level = 'extreme'"));
  }
  SECTION("non-numeric value") {
    const auto file = temp_file("type.json", R"({"check": {"hybrid_max_expansions": "many"}})");
    REQUIRE_THROWS_WITH(load_generator_config(file),
                        Contains("check/hybrid_max_expansions") && Contains("expected an integer"));
  }
  SECTION("malformed JSON") {
    const auto file = temp_file("broken.json", R"({"rear_in": )");
    REQUIRE_THROWS_WITH(load_generator_config(file),
                        Contains("broken.json") && Contains("malformed JSON"));
  }
  SECTION("missing file") {
    REQUIRE_THROWS_WITH(load_generator_config("/nonexistent/generator.json"),
                        Contains("/nonexistent/generator.json"));
  }
}

TEST_CASE("seeds must lie in a reserved range", "[generator]") {
  CHECK(std::string(seed_purpose(0)) == "training");
  CHECK(std::string(seed_purpose(kValidationSeedBegin - 1)) == "training");
  CHECK(std::string(seed_purpose(kValidationSeedBegin)) == "validation");
  CHECK(std::string(seed_purpose(kTestSeedBegin)) == "test");
  CHECK(std::string(seed_purpose(kSeedEnd - 1)) == "test");
  REQUIRE_THROWS_WITH(validate_seed(kSeedEnd),
                      Contains("seed 3000000") && Contains("reserved ranges"));
}

TEST_CASE("family names", "[generator]") {
  for (const Family f : {Family::RearIn, Family::HeadIn, Family::Parallel, Family::Angled})
    CHECK(family_from_string(to_string(f)) == f);
  // The names are core's (what a training config is checked against), in the enum's order.
  for (std::size_t i = 0; i < std::size(kFamilyNames); ++i) {
    CHECK(std::string(kFamilyNames[i].name) == kSceneFamilyNames[i]);
    CHECK(static_cast<std::size_t>(kFamilyNames[i].value) == i);
  }
  REQUIRE_THROWS_WITH(family_from_string("diagonal"),
                      Contains("unknown scene family 'diagonal'") && Contains("rear_in, head_in"));
}

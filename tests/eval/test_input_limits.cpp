// Input limits shared by every reader: JSON nested deeper than io::kMaxJsonDepth, JSON
// text over io::kMaxJsonBytes and files over io::kMaxReadBytes get a parkbench::Error naming the
// file, before anything can overflow the stack or exhaust memory. Each reader is tried, since each
// must go through io::parse_json / io::read_file.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/io/path_io.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner_config.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/demonstration.hpp"

using namespace parkbench;
namespace fs = std::filesystem;

namespace {
std::string nested(int depth, char open = '[', char close = ']') {
  return std::string(static_cast<std::size_t>(depth), open) +
         std::string(static_cast<std::size_t>(depth), close);
}
std::string nested_objects(int depth) {
  std::string text;
  for (int i = 0; i < depth; ++i) text += "{\"a\":";
  text += "0";
  text += std::string(static_cast<std::size_t>(depth), '}');
  return text;
}
}  // namespace

TEST_CASE("JSON nesting: the limit, brackets in strings, objects", "[input_limits]") {
  CHECK_NOTHROW(io::check_json_limits(nested(io::kMaxJsonDepth), "t"));
  REQUIRE_THROWS_WITH(io::check_json_limits(nested(io::kMaxJsonDepth + 1), "t.json"),
                      Catch::Contains("t.json") && Catch::Contains("deeper than 64"));
  CHECK_THROWS_WITH(io::check_json_limits(nested_objects(io::kMaxJsonDepth + 1), "t"),
                    Catch::Contains("deeper than"));
  // Brackets inside strings, escaped quotes included, are text, not nesting.
  const std::string in_string = "[\"" + nested(1000) + "\\\"" + nested(1000) + "\"]";
  CHECK_NOTHROW(io::check_json_limits(in_string, "t"));
  CHECK(io::parse_json(in_string, "t").size() == 1);
  CHECK_THROWS_WITH(io::parse_json("[1, 2", "cut.json"),
                    Catch::Contains("cut.json") && Catch::Contains("malformed JSON"));
}

TEST_CASE("100,000 nested arrays: every JSON reader says so, none overflows", "[input_limits]") {
  // Regression: this scenario file killed parkbench_eval with SIGSEGV (nlohmann's
  // copy constructor recursing once per level).
  const parkbench::test::TempDir dir("input_limits");
  const std::string deep = nested(100000);
  const auto deep_file = [&](const std::string& name) { return dir.write(name, deep); };
  const auto rejects = [](const fs::path& file, auto&& load) {
    INFO(file);
    REQUIRE_THROWS_WITH(
        load(file), Catch::Contains(file.filename().string()) && Catch::Contains("deeper than"));
  };
  rejects(deep_file("scene.json"), [](const fs::path& f) { return load_scenario(f); });
  rejects(deep_file("path.json"), [](const fs::path& f) { return io::load_path(f); });
  rejects(deep_file("config.json"),
          [](const fs::path& f) { return io::load_config<RlPlannerConfig>(f); });
  rejects(deep_file("train.json"),
          [](const fs::path& f) { return parkbench::io::read_config_json(f); });
  rejects(deep_file("report.json"), [](const fs::path& f) { return eval::load_report_summary(f); });
  rejects(deep_file("demos.json"), [](const fs::path& f) { return rl::load_demonstrations(f); });
  CHECK_THROWS_WITH(parse_scenario(nested_objects(100000), "objects.json"),
                    Catch::Contains("objects.json") && Catch::Contains("deeper than"));
}

TEST_CASE("Oversized input files are refused before they are read", "[input_limits]") {
  const parkbench::test::TempDir dir("input_limits");
  // A sparse 1 GiB file: no disk blocks and no memory, but file_size() says 1 GiB.
  const fs::path huge = dir.path / "huge.json";
  std::ofstream(huge).put(' ');
  fs::resize_file(huge, std::uintmax_t{1} << 30);
  REQUIRE_THROWS_WITH(load_scenario(huge),
                      Catch::Contains("huge.json") && Catch::Contains("larger than the limit"));
  CHECK_THROWS_WITH(rl::load_checkpoint(huge), Catch::Contains("larger than the limit"));
  CHECK_THROWS_WITH(io::load_path(huge), Catch::Contains("larger than the limit"));
  const fs::path huge_csv = dir.path / "huge.csv";  // a TPCAP case
  std::ofstream(huge_csv).put(' ');
  fs::resize_file(huge_csv, std::uintmax_t{1} << 30);
  CHECK_THROWS_WITH(load_scenario(huge_csv),
                    Catch::Contains("huge.csv") && Catch::Contains("larger than the limit"));
  // A stream without a size up front (a character device) is cut off at the limit while read.
  CHECK_THROWS_WITH(io::read_file("/dev/zero", 1 << 20), Catch::Contains("larger than"));
  // JSON text is capped lower than files: the parsed document takes ~17x the text.
  const fs::path big = dir.path / "big.json";
  std::ofstream(big) << std::string(io::kMaxJsonBytes + 1, ' ');
  CHECK_THROWS_WITH(load_scenario(big),
                    Catch::Contains("big.json") && Catch::Contains("larger than the limit"));
}

// The parkbench_render command line: a good run writes SVG, bad input says "error: ..." and
// exits 1. Skipped when the tool has not been built.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "parkbench/io/atomic_file.hpp"
#include "svg_check.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {
using Run = parkbench::test::CommandRun;
Run run_render(const std::string& arguments) {
  return parkbench::test::run_command((parkbench::test::bin_dir() / "parkbench_render").string() +
                                      " " + arguments);
}
void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }
}  // namespace

TEST_CASE("parkbench_render draws scenarios and rejects bad input", "[render][cli]") {
  if (!fs::exists(parkbench::test::bin_dir() / "parkbench_render")) {
    WARN("parkbench_render not built; skipping");
    return;
  }
  const fs::path tmp = fs::temp_directory_path();
  const std::string scenario =
      (parkbench::test::bundled_dir() / "perpendicular_slot.json").string();
  const fs::path out = tmp / "parkbench_test_cli.svg", path = tmp / "parkbench_test_cli_path.json",
                 weights = tmp / "parkbench_test_cli_weights.json";
  write(path, R"({"path": [{"x": -6.5, "y": 3.2, "heading": 0}, {"x": -6.0, "y": 3.2, "heading": 0},
                          {"x": -6.2, "y": 3.0, "heading": 0.2, "direction": -1}]})");
  write(weights, R"({"points": [[1.0, -1.0, 0.5], [2.0, -1.0, 0.9]]})");

  const Run ok =
      run_render(scenario + " --path " + path.string() + " --weights " + weights.string() +
                 " --footprints-every 0.5 --title CLI -o " + out.string());
  INFO(ok.output);
  REQUIRE(ok.code == 0);
  const std::string svg = parkbench::io::read_file(out);
  CHECK(parkbench::test::svg_problem(svg).empty());
  CHECK(svg.find("path-reverse") != std::string::npos);
  CHECK(svg.find(">CLI</text>") != std::string::npos);

  write(weights, R"({"weights": [1, 2, 3]})");
  const Run misaligned =
      run_render(scenario + " --weights " + weights.string() + " -o " + out.string());
  CHECK(misaligned.code == 1);
  CHECK(misaligned.output.find("error: ") != std::string::npos);
  CHECK(misaligned.output.find("3 values, but the scenario has") != std::string::npos);

  const Run missing = run_render("/nonexistent.json -o " + out.string());
  CHECK(missing.code == 1);
  CHECK(missing.output.find("error: [parkbench] /nonexistent.json: no such scenario file") !=
        std::string::npos);
  const Run no_out = run_render(scenario);
  CHECK(no_out.code == 1);
  CHECK(no_out.output.find("error: [parkbench] --out is required") != std::string::npos);
  write(path, R"({"path": [{"x": 1}]})");
  const Run bad_path = run_render(scenario + " --path " + path.string() + " -o " + out.string());
  CHECK(bad_path.code == 1);
  CHECK(bad_path.output.find("missing key 'y'") != std::string::npos);
  for (const fs::path& f : {out, path, weights}) fs::remove(f);
}

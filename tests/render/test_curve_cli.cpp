// parkbench_curve's options for evaluation curves (parkbench_ppo_check): another column than
// success_rate with empty cells skipped, a dashed reference line, a fixed y range.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {
using Run = parkbench::test::CommandRun;
Run run_curve(const std::string& arguments) {
  return parkbench::test::run_command((parkbench::test::bin_dir() / "parkbench_curve").string() +
                                      " " + arguments);
}
}  // namespace

TEST_CASE("parkbench_curve plots an evaluation column with a reference line", "[render][cli]") {
  if (!fs::exists(parkbench::test::bin_dir() / "parkbench_curve")) {
    WARN("parkbench_curve not built; skipping");
    return;
  }
  const fs::path tmp = fs::temp_directory_path();
  const fs::path csv = tmp / "parkbench_test_curve.csv";
  const fs::path svg = tmp / "parkbench_test_curve.svg";
  std::ofstream(csv)
      << "update,env_steps,eval_mean_return\n1,256,\n2,512,120.5\n3,768,\n4,1024,480\n";
  Run r = run_curve(csv.string() +
                    "=seed0 --column eval_mean_return --reference 500=RLZooMark "
                    "--y-min 0 --y-max 550 -o " +
                    svg.string());
  INFO(r.output);
  REQUIRE(r.code == 0);
  const std::string text = parkbench::io::read_file(svg);
  CHECK(text.find("RLZooMark") != std::string::npos);
  CHECK(text.find("seed0") != std::string::npos);
  CHECK(text.find("eval_mean_return") != std::string::npos);
  r = run_curve(csv.string() + " --column nope -o " + svg.string());
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Contains("no column 'nope'"));
  r = run_curve(csv.string() + " --column eval_mean_return --y-min 5 --y-max 1 -o " + svg.string());
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Contains("y-min < y-max"));
  r = run_curve(csv.string() + " --column eval_mean_return --reference abc=x -o " + svg.string());
  CHECK(r.code == 1);
  // CRLF line endings (Python's csv module writes them) read as LF ones.
  std::ofstream(csv, std::ios::binary)
      << "update,env_steps,success_rate\r\n1,256,0.25\r\n2,512,0.5\r\n";
  r = run_curve(csv.string() + "=crlf -o " + svg.string());
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK(parkbench::io::read_file(svg).find("crlf") != std::string::npos);
  fs::remove(csv);
  fs::remove(svg);
}

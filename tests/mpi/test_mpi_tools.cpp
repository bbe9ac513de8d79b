// parkbench_demos and parkbench_generate under `mpirun --oversubscribe -np 2`: the ranks split
// the searches and the solvability checks, rank 0 writes exactly the one-process output.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "mpi_test_support.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace parkbench;

namespace {
int exit_code_of(const std::string& command) {
  const test::CommandRun run = test::run_mpi_command(command, 300);
  UNSCOPED_INFO(run.output);
  return run.code;
}
std::string two_ranks() { return std::string(PARKBENCH_TEST_MPIEXEC) + " --oversubscribe -np 2 "; }
fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}
}  // namespace

TEST_CASE("parkbench_demos on 2 ranks writes the one-process demonstrations", "[mpi][cli]") {
  const fs::path demos = test::bin_dir() / "parkbench_demos";
  if (!fs::exists(demos)) return;
  // Three scenes (1 + 2 per rank), one perturbed start each: searches seeded by global job.
  const fs::path scenes = temp("parkbench_test_mpi_demo_scenes");
  fs::remove_all(scenes);
  fs::create_directories(scenes);
  for (const char* name : {"angled_slot", "perpendicular_slot", "narrow_aisle"})
    fs::copy_file(test::bundled_dir() / (std::string(name) + ".json"),
                  scenes / (std::string(name) + ".json"));
  const fs::path one = temp("parkbench_test_mpi_demos_1") += ".json";
  const fs::path two = temp("parkbench_test_mpi_demos_2") += ".json";
  const std::string args = " --scenarios " + scenes.string() + " --extra 1 --seed 3 -o ";
  REQUIRE(exit_code_of(demos.string() + args + one.string()) == 0);
  REQUIRE(exit_code_of(two_ranks() + demos.string() + args + two.string()) == 0);
  CHECK(io::read_file(one) == io::read_file(two));
  fs::remove_all(scenes);
  fs::remove(one);
  fs::remove(two);
}

TEST_CASE("parkbench_generate on 2 ranks writes the one-process scenes", "[mpi][cli]") {
  const fs::path generate = test::bin_dir() / "parkbench_generate";
  if (!fs::exists(generate)) return;
  const fs::path one = temp("parkbench_test_mpi_generate_1");
  const fs::path two = temp("parkbench_test_mpi_generate_2");
  fs::remove_all(one);
  fs::remove_all(two);
  const std::string args = " --family rear_in --level medium --n 5 --seed 11 --out ";
  REQUIRE(exit_code_of(generate.string() + args + one.string()) == 0);
  REQUIRE(exit_code_of(two_ranks() + generate.string() + args + two.string()) == 0);
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(one)) {
    INFO(entry.path().filename().string());
    REQUIRE(fs::exists(two / entry.path().filename()));
    CHECK(io::read_file(entry.path()) == io::read_file(two / entry.path().filename()));
    ++compared;
  }
  CHECK(compared == 5);
  fs::remove_all(one);
  fs::remove_all(two);
}

// parkbench_eval under `mpirun --oversubscribe -np 2`: the ranks split the cases (of a folder,
// and of every set of a suite) and rank 0 writes one JSON and one table, identical to one
// process except for the measured times; a planner config that fails ends every rank with the
// error.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "mpi_test_support.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace parkbench;

namespace {
using Run = test::CommandRun;

Run run_shell(const std::string& command) { return test::run_mpi_command(command, 120); }

//! The report without its measured times (every key with "time" in its name).
nlohmann::json without_times(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      // How a run was made (command line, date, threads) differs between the two runs by design.
      if (it.key().find("time") == std::string::npos && it.key() != "provenance")
        out[it.key()] = without_times(it.value());
    return out;
  }
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : j) out.push_back(without_times(v));
    return out;
  }
  return j;
}
}  // namespace

TEST_CASE("parkbench_eval on 2 ranks writes the one-process report", "[mpi][cli][eval]") {
  const fs::path eval = test::bin_dir() / "parkbench_eval";
  if (!fs::exists(eval)) {
    WARN("parkbench_eval not built; skipping");
    return;
  }
  const std::string pid = std::to_string(::getpid());
  const fs::path one = fs::temp_directory_path() / ("parkbench_test_mpi_eval_1_" + pid + ".json");
  const fs::path two = fs::temp_directory_path() / ("parkbench_test_mpi_eval_2_" + pid + ".json");
  // 5 scenarios: 2 + 3 cases; a start perturbation makes the seeds matter too.
  const std::string args = " --planner hybrid_astar --scenarios " + test::bundled_dir().string() +
                           " --perturb-start 0.3,10 --seed 4 --json ";
  const Run single = run_shell(eval.string() + args + one.string());
  INFO(single.output);
  REQUIRE(single.code == 0);
  const Run ranks = run_shell(std::string(PARKBENCH_TEST_MPIEXEC) + " --oversubscribe -np 2 " +
                              eval.string() + args + two.string());
  INFO(ranks.output);
  REQUIRE(ranks.code == 0);
  const auto a = nlohmann::json::parse(io::read_file(one));
  const auto b = nlohmann::json::parse(io::read_file(two));
  CHECK(a["cases"].size() == 5);
  CHECK(without_times(a) == without_times(b));
  CHECK(ranks.output.find("| hybrid_astar |") != std::string::npos);
  CHECK(ranks.output.find("rank 1") == std::string::npos);  // one table, from rank 0
  fs::remove(one);
  fs::remove(two);

  // A bad planner config fails on every rank alike: one clear error each, no hang.
  const Run bad =
      run_shell(std::string(PARKBENCH_TEST_MPIEXEC) + " --oversubscribe -np 2 " + eval.string() +
                " --planner no_such_planner --scenarios " + test::bundled_dir().string());
  INFO(bad.output);
  CHECK(bad.code != 0);
  CHECK(bad.code != 124);
  CHECK(bad.output.find("no_such_planner") != std::string::npos);
}

TEST_CASE("parkbench_eval --suite on 2 ranks writes the one-process suite report",
          "[mpi][cli][eval][suite]") {
  const fs::path eval = test::bin_dir() / "parkbench_eval";
  if (!fs::exists(eval)) return;
  const std::string pid = std::to_string(::getpid());
  const fs::path suite = fs::temp_directory_path() / ("parkbench_test_mpi_suite_" + pid + ".json");
  io::write_file_atomically(
      suite, "{\"suite\": \"mpi_test\", \"sets\": [{\"name\": \"bundled\", \"folder\": \"" +
                 test::bundled_dir().string() +
                 "\"}, {\"name\": \"gen\", \"generate\": {\"family\": \"rear_in\", "
                 "\"seed\": 2000000, \"n\": 3}}]}\n");
  const fs::path one = fs::temp_directory_path() / ("parkbench_test_mpi_suite_1_" + pid + ".json");
  const fs::path two = fs::temp_directory_path() / ("parkbench_test_mpi_suite_2_" + pid + ".json");
  const std::string args = " --planner hybrid_astar --suite " + suite.string() + " --json ";
  const Run single = run_shell(eval.string() + args + one.string());
  INFO(single.output);
  REQUIRE(single.code == 0);
  const Run ranks = run_shell(std::string(PARKBENCH_TEST_MPIEXEC) + " --oversubscribe -np 2 " +
                              eval.string() + args + two.string());
  INFO(ranks.output);
  REQUIRE(ranks.code == 0);
  const auto a = nlohmann::json::parse(io::read_file(one));
  CHECK(without_times(a) == without_times(nlohmann::json::parse(io::read_file(two))));
  CHECK(a.dump().find("gen") != std::string::npos);
  for (const fs::path& f : {suite, one, two}) fs::remove(f);
}

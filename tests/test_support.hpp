#pragma once
// Helpers shared by the tests: where the real ParkBench copy and the bundled scenarios live, and
// running a command-line tool with its output captured.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/core/scenario.hpp"

namespace parkbench::test {

//! The real ParkBench folder: $PARKBENCH_DATA if set, else ../shared/parkbench/rear_in.
inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("PARKBENCH_DATA"); env && *env) return env;
  return PARKBENCH_TEST_SHARED_DIR;
}
//! The TPCAP cases: $PARKBENCH_TPCAP_DATA if set, else ../shared/tpcap.
inline std::filesystem::path tpcap_dir() {
  if (const char* env = std::getenv("PARKBENCH_TPCAP_DATA"); env && *env) return env;
  return PARKBENCH_TEST_TPCAP_DIR;
}
inline std::filesystem::path bundled_dir() { return PARKBENCH_TEST_SCENARIO_DIR; }

inline std::filesystem::path bin_dir() { return PARKBENCH_TEST_BIN_DIR; }
inline std::filesystem::path repo_dir() { return bundled_dir().parent_path(); }
inline std::filesystem::path eval_tool() { return bin_dir() / "parkbench_eval"; }
//! Fixed policies for tests (tests/data/policies/README.md), so that shipping a new policy in
//! models/ changes no test but the shipped-policy one: one trained on generated scenes only...
inline std::filesystem::path generated_scenes_policy() {
  return repo_dir() / "tests/data/policies/generated_scenes.pbck";
}
//! ...and one trained on the 51 ParkBench scenes.
inline std::filesystem::path parkbench_trained_policy() {
  return repo_dir() / "tests/data/policies/parkbench_trained.pbck";
}
//! The description of planners that tests register (fakes that may claim anything), so that a
//! test about the library's planners can pass over them.
inline constexpr const char* kTestPlannerDescription = "test planner";

//! An empty folder `name` + "_" + the process id under the system's temp folder (emptied if it
//! exists): CTest runs the test cases of one file in parallel processes, so a fixed name races.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

//! fresh_dir("parkbench_test_" + tag), removed with everything in it at the end of the scope.
class TempDir {
public:
  explicit TempDir(const std::string& tag) : path(fresh_dir("parkbench_test_" + tag)) {}
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  //! Writes `text` to the file `name` in the folder and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name, std::ios::binary) << text;
    return path / name;
  }
  const std::filesystem::path path;
};

//! A shell command's exit code (-1 when a signal ended it) and what it printed (stdout and
//! stderr together).
struct CommandRun {
  int code;
  std::string output;
};

//! Runs `command` through the shell, its output captured in a log named by the process id:
//! CTest runs the test cases of one file in parallel processes, so a shared name would race.
inline CommandRun run_command(const std::string& command) {
  const std::filesystem::path log =
      std::filesystem::temp_directory_path() /
      ("parkbench_test_command_" + std::to_string(::getpid()) + ".log");
  const int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  std::ostringstream output;
  output << std::ifstream(log).rdbuf();
  std::filesystem::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output.str()};
}

//! All *.json files of a folder, sorted by name (empty if the folder is missing).
inline std::vector<std::filesystem::path> json_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

//! The line that marks a test case as skipped. tests/CMakeLists.txt gives it to CTest as the
//! SKIP_REGULAR_EXPRESSION of every test, so CTest counts the case as skipped (not passed) and
//! scripts/test.sh lists the reasons after the summary.
inline constexpr const char* kSkipMarker = "PARKBENCH_TEST_SKIPPED:";

//! Prints the skip line with `reason`; the test case then returns without checking anything.
inline void report_skip(const std::string& reason) {
  std::cout << kSkipMarker << ' ' << reason << std::endl;
}

//! The external data sets: licensed apart from the code, so a fresh clone has neither.
enum class Dataset { ParkBench, Tpcap };

//! The files of a data set (ParkBench: the 51 *.json scenes; TPCAP: Case1.csv .. Case20.csv),
//! sorted; empty after printing the skip line when the copy is missing or incomplete. For tests of
//! the data itself: `const auto files = test::dataset_files(test::Dataset::Tpcap);
//! if (files.empty()) return;`.
inline std::vector<std::filesystem::path> dataset_files(Dataset dataset) {
  std::vector<std::filesystem::path> files;
  if (dataset == Dataset::ParkBench) {
    const std::filesystem::path dir = shared_dir();
    files = json_files(dir);
    if (files.empty())
      report_skip("needs the ParkBench scenes, none found at " + dir.string() +
                  " (set PARKBENCH_DATA)");
    return files;
  }
  const std::filesystem::path dir = tpcap_dir();
  for (int k = 1; k <= 20; ++k) {
    const std::filesystem::path file = dir / ("Case" + std::to_string(k) + ".csv");
    if (!std::filesystem::is_regular_file(file)) {
      report_skip("needs the 20 TPCAP cases, " + file.string() +
                  " not found (set PARKBENCH_TPCAP_DATA)");
      return {};
    }
    files.push_back(file);
  }
  return files;
}

//! Scene files for a test of a property that any real scene has, not of the ParkBench data
//! itself: the ParkBench scenes where present, else the bundled scenarios/ (always in the
//! repository), so that such a test runs on a fresh clone too.
inline std::vector<std::filesystem::path> real_scene_files() {
  std::vector<std::filesystem::path> files = json_files(shared_dir());
  return files.empty() ? json_files(bundled_dir()) : files;
}

//! Adds a straight wall from a to b, with points every 0.1 m as the loader would make them.
inline void add_wall(Scenario& s, Point2 a, Point2 b) {
  s.obstacles.push_back({{a, b}});
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = static_cast<int>(std::floor(len / 0.1));
  for (int i = 0; i <= n; ++i) {
    const double t = len > 0.0 ? (0.1 * i) / len : 0.0;
    s.obstacle_points.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
  }
}

//! A scene of bare obstacle points (no polylines), start at the origin, target at (5, 1, 0.5).
inline Scenario scenario_with_points(std::vector<Point2> points) {
  Scenario s;
  s.name = "points";
  s.start = {0.0, 0.0, 0.0};
  s.target = {5.0, 1.0, 0.5};
  s.obstacle_points = std::move(points);
  return s;
}

}  // namespace parkbench::test

// The user mistakes of docs/mistakes.md, one row each: every one exits 1 (never 0, never by a
// signal) with "error: " and the message the table gives. Keep the two in step: a row's number
// here is its number there. Skipped for a tool that is not built.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace trust_mistakes {

struct Mistake {
  int number;
  const char* tool;
  std::string arguments;  //!< {S} scenes, {E} empty folder, {F} a plain file, {N} notes.txt,
                          //!< {R} a run folder, {P} progress.csv, {D} the temp folder
  std::string message;    //!< a part of the error, same placeholders
};

std::string fill(std::string text, const parkbench::test::TempDir& dir) {
  const std::pair<const char*, fs::path> places[] = {{"{S}", dir.path / "scenes"},
                                                     {"{E}", dir.path / "empty"},
                                                     {"{F}", dir.path / "plain.txt"},
                                                     {"{N}", dir.path / "notes.txt"},
                                                     {"{R}", dir.path / "run"},
                                                     {"{P}", dir.path / "progress.csv"},
                                                     {"{D}", dir.path}};
  for (const auto& [key, path] : places)
    for (std::size_t at; (at = text.find(key)) != std::string::npos;)
      text.replace(at, 3, path.string());
  return text;
}

}  // namespace trust_mistakes

using namespace trust_mistakes;

TEST_CASE("Every mistake of docs/mistakes.md exits 1 with its message", "[trust][mistakes]") {
  const parkbench::test::TempDir dir("trust_mistakes");
  fs::create_directories(dir.path / "scenes");
  fs::create_directories(dir.path / "empty");
  fs::create_directories(dir.path / "run");
  fs::copy_file(parkbench::test::bundled_dir() / "angled_slot.json",
                dir.path / "scenes" / "angled_slot.json");
  dir.write("plain.txt", "a file");
  dir.write("notes.txt", "not a checkpoint");
  dir.write("run/policy.pbck", "a finished run's policy");
  dir.write("progress.csv", "env_steps,success_rate\n0,0.1\n");
  const std::string eval = "--scenarios {S} --time-budget 1 ";
  const Mistake mistakes[] = {
      {1, "parkbench_eval", eval + "--planer hybrid_astar",
       "were not expected: hybrid_astar --planer; did you mean --planner (for --planer)?"},
      {2, "parkbench_eval", eval + "--planner hybrid_star", "--planner: hybrid_star not in {"},
      {3, "parkbench_eval", eval + "--threads 0", "--threads: Value 0 not in range 1 to 256"},
      {4, "parkbench_eval", "--scenarios {E}", "{E}: folder holds no *.json (ParkBench)"},
      {5, "parkbench_eval", "--scenarios {S}/angled_slot.json",
       "--scenarios '{S}/angled_slot.json': is a file; --scenarios takes a folder"},
      {6, "parkbench_eval", "--scenarios {D}/nothing", "--scenarios '{D}/nothing': no such folder"},
      {7, "parkbench_eval", eval + "--planner rl --policy {N}",
       "--planner rl: {N}: not a parkbench checkpoint (bad magic)"},
      {8, "parkbench_eval", eval + "--policy {D}/missing.pbck",
       "--policy: File does not exist: {D}/missing.pbck"},
      {9, "parkbench_eval", eval + "--json {F}/r.json",
       "--json '{F}/r.json': cannot create the folder '{F}': Not a directory"},
      {10, "parkbench_eval", eval + "--json /proc/r.json",
       "--json '/proc/r.json': cannot write in '/proc'"},
      {11, "parkbench_eval", eval + "--svg-dir /proc/svgs",
       "--svg-dir '/proc/svgs': cannot create the folder '/proc/svgs'"},
      {12, "parkbench_eval", eval + "--csv {S}", "--csv '{S}' is the input folder --scenarios"},
      {13, "parkbench_eval", eval + "--json {E}", "--json '{E}': is a folder; give a file path"},
      {14, "parkbench_eval", eval + "--json {D}/r.json --csv {D}/r.json", "are the same file"},
      {15, "parkbench_eval", "--suite generalization", "known suites: generalisation"},
      {16, "parkbench_eval", eval + "--only angled_slot.json",
       "(names are file stems, e.g. angled_slot)"},
      {17, "parkbench_eval", eval + "--planner rl --preset retyr", "unknown preset 'retyr'"},
      {18, "parkbench_eval", eval + "--time-budget -1", "--time-budget: '-1' must be > 0"},
      {19, "parkbench_eval", eval + "--set xy_resolution=1.0", "xy_resolution"},
      {20, "parkbench_eval", eval + "--repeat 3",
       "--repeat: without a perturbation every repeat is the same run"},
      {21, "parkbench_eval", "--suite generalisation --scenarios {S}",
       "--suite: --scenarios does not apply to a suite"},
      {22, "parkbench_eval", eval + "--planner rl --vehicle tpcap",
       "--vehicle: the rl planner drives the car its policy was trained with"},
      {23, "parkbench_eval", eval + "--verbose --quiet", "--verbose excludes --quiet"},
      {24, "parkbench_eval", eval + "--perturb-start 1", "expected M,DEG (two finite numbers)"},
      {25, "parkbench_generate", "--family rear_in --n -5 --seed 1 --out {D}/g",
       "--n: Value -5 not in range 1 to 1000000"},
      {26, "parkbench_generate", "--family rear_in --n 1 --seed 5000000 --out {D}/g",
       "--seed: generator: seed 5000000 lies outside the reserved ranges"},
      {27, "parkbench_generate", "--family rear_in --n 1 --seed 1 --out /proc/g",
       "--out '/proc/g': cannot create the folder '/proc/g'"},
      {28, "parkbench_generate", "--family rear_in --n 1 --seed 1", "option --out is required"},
      {29, "parkbench_generate", "--family diagonal --n 1 --seed 1 --out {D}/g", "diagonal"},
      {30, "parkbench_train", "--scenarios {S} --out {R}",
       "--out '{R}' holds a run (policy.pbck); pass --resume to continue it"},
      {31, "parkbench_train", "--scenarios {S} --out /proc/run",
       "--out '/proc/run': cannot create the folder '/proc/run'"},
      {32, "parkbench_ppo_check", "--env cartpole", "--env cartpole needs --out RUN_DIR"},
      {33, "parkbench_train", "--scenarios {S} --out {S}", "--out '{S}' is the input folder"},
      {34, "parkbench_train", "--scenarios {S} --out {D}/fresh --resume", "no checkpoint"},
      {35, "parkbench_render", "{S}/angled_slot.json", "--out is required"},
      {36, "parkbench_render", "{S}/angled_slot.json -o /proc/x.svg",
       "-o/--out '/proc/x.svg': cannot write in '/proc'"},
      {37, "parkbench_table", "{N}", "{N}: malformed JSON"},
      {38, "parkbench_table", "", "REPORT.json is required"},
      {39, "parkbench_curve", "{P} -o {P}", "-o/--out '{P}' is the input file PROGRESS.csv"},
      {40, "parkbench_demos", "--scenarios {S} -o {F}/d.json",
       "-o/--out '{F}/d.json': cannot create the folder"},
  };
  int last = 0;
  for (const Mistake& m : mistakes) {
    CHECK(m.number == last + 1);  // numbered as in docs/mistakes.md
    last = m.number;
    if (!fs::exists(parkbench::test::bin_dir() / m.tool)) continue;
    const std::string arguments = fill(m.arguments, dir);
    const auto r = parkbench::test::run_command(
        "cd '" + parkbench::test::repo_dir().string() + "' && env -u PARKBENCH_DATA '" +
        (parkbench::test::bin_dir() / m.tool).string() + "' " + arguments);
    INFO("#" << m.number << ": " << m.tool << " " << arguments << "\n" << r.output);
    CHECK(r.code == 1);  // -1: a signal
    CHECK_THAT(r.output, Catch::Contains("error: "));
    CHECK_THAT(r.output, Catch::Contains(fill(m.message, dir)));
  }
  CHECK(last >= 30);
}

// The command-line tools under adversarial use, beyond the scenario files: outputs that are
// inputs (cli::check_outputs), flag errors that must name the flag, errors that must name the
// file and key, duplicate sweep labels, and the curve reader's bound and row order. Every case
// is a regression of a fault the tools had; each runs in well under a second. Skipped when a
// tool is not built.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/eval/report.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace reliability_cli {

using RelRun = parkbench::test::CommandRun;

bool rel_built(const std::string& tool) { return fs::exists(parkbench::test::bin_dir() / tool); }

//! `tool` with `arguments`, from the repository root (the shipped policy is found there).
RelRun rel_run_tool(const std::string& tool, const std::string& arguments) {
  return parkbench::test::run_command("cd '" + parkbench::test::repo_dir().string() + "' && '" +
                                      (parkbench::test::bin_dir() / tool).string() + "' " +
                                      arguments);
}

std::string rel_q(const fs::path& p) { return "'" + p.string() + "'"; }

//! A folder of one scene, a planner config, a sweep, a policy (a copy: never the repository's),
//! a progress CSV and a generator config.
struct RelInputs {
  RelInputs() : dir("reliability_cli") {
    fs::create_directories(scenes);
    fs::copy_file(parkbench::test::bundled_dir() / "perpendicular_slot.json", scene);
    fs::copy_file(parkbench::test::generated_scenes_policy(), policy);
    dir.write("config.json", "{}");
    dir.write("sweep.json", R"({"settings": [{"label": "a"}]})");
    dir.write("progress.csv", "env_steps,success_rate\n0,0.1\n100,0.5\n");
    dir.write("generator.json", "{}");
    fs::create_symlink(dir.path / "config.json", dir.path / "link.json");
  }
  parkbench::test::TempDir dir;
  const fs::path scenes = dir.path / "scenes", scene = scenes / "slot.json",
                 policy = dir.path / "policy.pbck", config = dir.path / "config.json",
                 sweep = dir.path / "sweep.json", csv = dir.path / "progress.csv",
                 generator = dir.path / "generator.json";
};

//! Every file under `dir` with its contents.
std::vector<std::pair<std::string, std::string>> rel_snapshot(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && !e.is_symlink())
      files.emplace_back(e.path().string(), parkbench::io::read_file(e.path()));
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace reliability_cli

using namespace reliability_cli;

TEST_CASE("An output that is an input is refused before any work, naming both flags",
          "[cli][reliability]") {
  if (!rel_built("parkbench_eval") || !rel_built("parkbench_train")) {
    WARN("tools not built; skipping");
    return;
  }
  const RelInputs in;
  const std::string eval = "--planner hybrid_astar --time-budget 1 --scenarios " + rel_q(in.scenes);
  const struct {
    std::string tool, arguments, output_flag, input_flag;
  } cases[] = {
      {"parkbench_eval", eval + " --json " + rel_q(in.scene), "--json", "--scenarios"},
      {"parkbench_eval", eval + " --csv " + rel_q(in.scene), "--csv", "--scenarios"},
      {"parkbench_eval", eval + " --svg-dir " + rel_q(in.scenes), "--svg-dir", "--scenarios"},
      {"parkbench_eval", eval + " --svg-dir " + rel_q(in.dir.path), "--svg-dir", "--scenarios"},
      {"parkbench_eval",
       "--planner rl --scenarios " + rel_q(in.scenes) + " --policy " + rel_q(in.policy) +
           " --csv " + rel_q(in.policy),
       "--csv", "--policy"},
      {"parkbench_eval", eval + " --config " + rel_q(in.config) + " --json " + rel_q(in.config),
       "--json", "--config"},
      // Another name for the same file: caught by its inode.
      {"parkbench_eval",
       eval + " --config " + rel_q(in.config) + " --json " + rel_q(in.dir.path / "link.json"),
       "--json", "--config"},
      {"parkbench_eval",
       eval + " --config " + rel_q(in.config) + " --json " +
           rel_q(in.dir.path / "scenes/../config.json"),
       "--json", "--config"},
      {"parkbench_eval", eval + " --sweep " + rel_q(in.sweep) + " --json " + rel_q(in.sweep),
       "--json", "--sweep"},
      {"parkbench_eval",
       eval + " --json " + rel_q(in.dir.path / "r.json") + " --csv " +
           rel_q(in.dir.path / "r.json"),
       "--csv", "--json"},
      {"parkbench_render", rel_q(in.scene) + " -o " + rel_q(in.scene), "-o/--out", "SCENARIO.json"},
      {"parkbench_curve", rel_q(in.csv) + " -o " + rel_q(in.csv), "-o/--out", "PROGRESS.csv"},
      {"parkbench_curve", rel_q(in.csv) + "=label -o " + rel_q(in.csv), "-o/--out", "PROGRESS.csv"},
      {"parkbench_train",
       "--total-steps 1 --scenarios " + rel_q(in.scenes) + " --out " + rel_q(in.scenes), "--out",
       "--scenarios"},
      {"parkbench_train",
       "--total-steps 1 --scenarios " + rel_q(in.scenes) + " --config " + rel_q(in.config) +
           " --out " + rel_q(in.dir.path),
       "--out", "--scenarios"},
      {"parkbench_train", "--export " + rel_q(in.policy) + " --out " + rel_q(in.policy), "--out",
       "--export"},
      {"parkbench_demos",
       "--extra 0 --scenarios " + rel_q(in.scenes) + " --config " + rel_q(in.config) + " -o " +
           rel_q(in.config),
       "-o/--out", "--config"},
      {"parkbench_demos", "--extra 0 --scenarios " + rel_q(in.scenes) + " -o " + rel_q(in.scene),
       "-o/--out", "--scenarios"},
      {"parkbench_generate",
       "--family rear_in --n 1 --seed 0 --no-check --config " + rel_q(in.generator) + " --out " +
           rel_q(in.dir.path),
       "--out", "--config"},
  };
  const auto before = rel_snapshot(in.dir.path);
  for (const auto& c : cases) {
    if (!rel_built(c.tool)) continue;
    INFO(c.tool << " " << c.arguments);
    const RelRun r = rel_run_tool(c.tool, c.arguments);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find("error: ") != std::string::npos);
    CHECK(r.output.find(c.output_flag + " '") != std::string::npos);
    CHECK(r.output.find(c.input_flag + " '") != std::string::npos);
    CHECK(r.output.find("choose another output") != std::string::npos);
    CHECK(rel_snapshot(in.dir.path) == before);  // nothing written, nothing overwritten
  }
  // A new file beside the inputs is fine.
  const RelRun ok =
      rel_run_tool("parkbench_eval", eval + " --json " + rel_q(in.dir.path / "report.json"));
  INFO(ok.output);
  CHECK(ok.code == 0);
  CHECK(fs::is_regular_file(in.dir.path / "report.json"));
}

TEST_CASE("Flag errors name the flag the user typed, and huge values are bounded",
          "[cli][reliability]") {
  const RelInputs in;
  const struct {
    std::string tool, arguments, message, internal;
  } cases[] = {
      {"parkbench_train",
       "--scenarios " + rel_q(in.scenes) + " --out " + rel_q(in.dir.path / "run") +
           " --total-steps -1",
       "--total-steps", "TrainConfig"},
      {"parkbench_train",
       "--scenarios " + rel_q(in.scenes) + " --out " + rel_q(in.dir.path / "run") +
           " --bc-only --bc-epochs 0",
       "--bc-epochs", "epochs ="},
      {"parkbench_eval", "--scenarios " + rel_q(in.scenes) + " --perturb-start 1e308,5",
       "--perturb-start", "Perturbation"},
      {"parkbench_eval", "--scenarios " + rel_q(in.scenes) + " --perturb-start 0.3,500",
       "--perturb-start", "Perturbation"},
      {"parkbench_eval", "--scenarios " + rel_q(in.scenes) + " --point-noise 5", "--point-noise",
       "Perturbation"},
      {"parkbench_eval", "--scenarios " + rel_q(in.scenes) + " --keep-points 0", "--keep-points",
       "Perturbation"},
      {"parkbench_demos",
       "--scenarios " + rel_q(in.scenes) + " --extra -5 -o " + rel_q(in.dir.path / "d"), "--extra",
       "extra_per_scenario"},
      {"parkbench_demos",
       "--scenarios " + rel_q(in.scenes) + " --extra 2000000000 -o " + rel_q(in.dir.path / "d"),
       "--extra", "bad_alloc"},
  };
  for (const auto& c : cases) {
    if (!rel_built(c.tool)) continue;
    INFO(c.tool << " " << c.arguments);
    const RelRun r = rel_run_tool(c.tool, c.arguments);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find("error: ") != std::string::npos);
    CHECK(r.output.find(c.message) != std::string::npos);
    CHECK(r.output.find(c.internal) == std::string::npos);
  }
}

TEST_CASE("Errors name the file and the key they come from", "[cli][reliability]") {
  const RelInputs in;
  if (rel_built("parkbench_train")) {
    // A generated set larger than the generator makes: the config file and key, not only the
    // generator's own bound.
    const fs::path config = in.dir.write(
        "train.json",
        R"({"scenes": {"generated": [{"family": "rear_in", "seed": 0, "n": 10000000}]}})");
    const RelRun r = rel_run_tool(
        "parkbench_train", "--config " + rel_q(config) + " --out " + rel_q(in.dir.path / "run"));
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find(config.string() + ": ") != std::string::npos);
    CHECK(r.output.find("generated[0].n = 10000000") != std::string::npos);
  }
  if (rel_built("parkbench_eval")) {
    const fs::path sweep = in.dir.write(
        "novalue.json", R"({"settings": [{"label": "a"}, {"label": "b", "set": "novalue"}]})");
    const RelRun r = rel_run_tool("parkbench_eval", "--scenarios " + rel_q(in.scenes) +
                                                        " --time-budget 1 --sweep " + rel_q(sweep));
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find(sweep.string() + ": settings[1].set (setting 'b'): 'novalue' is not "
                                         "KEY=VALUE") != std::string::npos);
    CHECK(r.output.find("option --set") == std::string::npos);
  }
}

TEST_CASE("Duplicate sweep labels are refused", "[cli][reliability]") {
  if (!rel_built("parkbench_eval")) return;
  const RelInputs in;
  const fs::path twice = in.dir.write(
      "twice.json", R"({"settings": [{"label": "a"}, {"label": "a", "preset": "paper"}]})");
  const fs::path rows = in.dir.write(
      "rows.json",
      R"({"settings": [{"label": "a"}], "perturbations": [{"label": "p"}, {"label": "p"}]})");
  for (const auto& [file, key] :
       {std::pair{twice, "settings/1/label"}, {rows, "perturbations/1/label"}}) {
    const RelRun r = rel_run_tool("parkbench_eval", "--scenarios " + rel_q(in.scenes) +
                                                        " --time-budget 1 --sweep " + rel_q(file));
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find(file.string()) != std::string::npos);
    CHECK(r.output.find(key) != std::string::npos);
    CHECK(r.output.find("repeats") != std::string::npos);
  }
}

TEST_CASE("parkbench_curve: bounded input, rows in order", "[cli][reliability]") {
  if (!rel_built("parkbench_curve")) return;
  const RelInputs in;
  const fs::path svg = in.dir.path / "c.svg";
  // 70 MB without a newline on a pipe: cut off at the reader's limit, not read to the end.
  const RelRun big = parkbench::test::run_command(
      "head -c 70000000 /dev/zero | '" + (parkbench::test::bin_dir() / "parkbench_curve").string() +
      "' /dev/stdin -o " + rel_q(svg));
  INFO(big.output);
  CHECK(big.code == 1);
  CHECK(big.output.find("limit") != std::string::npos);
  // Steps that go back: refused with the line, nothing written.
  const fs::path back =
      in.dir.write("back.csv", "env_steps,success_rate\n100,0.5\n50,0.3\n0,0.1\n");
  const RelRun r = rel_run_tool("parkbench_curve", rel_q(back) + " -o " + rel_q(svg));
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK(r.output.find("back.csv: line 3: env_steps 50 is below the previous row's 100") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(svg));
  CHECK(rel_run_tool("parkbench_curve", rel_q(in.csv) + " -o " + rel_q(svg)).code == 0);
}

TEST_CASE("Table rows keep their numbers and line ends with a 600-character label",
          "[cli][reliability][report]") {
  parkbench::score::Summary s;
  s.n = 2;
  s.successes = 1;
  s.success_rate = 0.5;
  s.mean_time_s = 0.25;
  s.mean_distance_m = 12.0;
  s.mean_pivots = 2.0;
  const std::string label(600, 'L');
  const std::string table = parkbench::eval::format_table({{label, s, "", ""}, {"b", s, "", ""}});
  INFO(table);
  CHECK(table.find("| " + label + " | 50.0 | 0.25 | 12.0 | 2.0 |\n| b | 50.0 |") !=
        std::string::npos);
  if (!rel_built("parkbench_eval") || !rel_built("parkbench_table")) return;
  // End to end: a report with that label, tabled twice, gives two whole rows.
  const RelInputs in;
  const fs::path report = in.dir.path / "r.json";
  const RelRun eval = rel_run_tool(
      "parkbench_eval", "--planner hybrid_astar --time-budget 2 --scenarios " + rel_q(in.scenes) +
                            " --label " + label + " --json " + rel_q(report));
  INFO(eval.output);
  REQUIRE(eval.code == 0);
  CHECK(eval.output.find("| " + label + " | ✗ | ✗ | 100.0 | ") != std::string::npos);
  const RelRun t = rel_run_tool("parkbench_table", rel_q(report) + " " + rel_q(report));
  INFO(t.output);
  CHECK(t.code == 0);
  std::size_t rows = 0;
  for (std::size_t at = 0; (at = t.output.find("| " + label + " |", at)) != std::string::npos;
       ++at) {
    const std::size_t end = t.output.find('\n', at);
    REQUIRE(end != std::string::npos);
    CHECK(t.output.substr(at, end - at).find(" | 100.0 | ") != std::string::npos);
    CHECK(t.output.substr(at, end - at).find(label, label.size() + 2) == std::string::npos);
    ++rows;
  }
  CHECK(rows == 2);
}

// The one-command pipeline through parkbench_train with tests/data/generalist_smoke.json (a few
// generated scenes, a few updates, three DAgger rounds): every phase runs and leaves its files; an
// interrupted run resumed with --resume ends bit-identical to an uninterrupted one; a run folder
// is never restarted by accident; --reuse takes another run's scenes and demonstrations where the
// config would make them the same way; a config that trains on validation seeds is refused. Skipped
// when the tool has not been built.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/io/atomic_file.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace parkbench;

namespace {
using Run = test::CommandRun;
Run run_train(const std::string& arguments) {
  return test::run_command((test::bin_dir() / "parkbench_train").string() + " " + arguments);
}
fs::path smoke_config() { return test::repo_dir() / "tests/data/generalist_smoke.json"; }
fs::path fresh(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  return dir;
}
}  // namespace

TEST_CASE("parkbench_train runs the whole pipeline from a config and resumes it exactly",
          "[pipeline][cli][resume]") {
  if (!fs::exists(test::bin_dir() / "parkbench_train")) {
    WARN("parkbench_train not built; skipping");
    return;
  }
  REQUIRE(fs::exists(smoke_config()));
  const std::string config = "--config " + smoke_config().string();
  const nlohmann::json smoke = nlohmann::json::parse(io::read_file(smoke_config()));
  const auto total = smoke["total_env_steps"].get<long>();

  // Uninterrupted.
  const fs::path a = fresh("parkbench_test_pipeline_a");
  const Run full = run_train(config + " --out " + a.string());
  INFO(full.output);
  REQUIRE(full.code == 0);
  for (const char* file :
       {"sources.json", "scenes/set_rear_in_easy_0_2.bin", "scenes/set_rear_in_easy_1000000_1.bin",
        "demos/part_00000.json", "demonstrations.json", "bc.csv", "bc_policy.pbck", "config.json",
        "progress.csv", "best.pbck", "policy.pbck", "learning_curve.svg"})
    CHECK(fs::exists(a / file));
  const std::string progress = io::read_file(a / "progress.csv");
  CHECK(progress.find("rear_in/easy:stage") != std::string::npos);
  CHECK(progress.find("val:rear_in/easy") != std::string::npos);

  // Interrupted half-way, at update 8, between the smoke config's checkpoint boundaries (every 3
  // updates): the resume starts from the boundary at update 6 and runs 7 and 8 again, since the
  // episodes in flight at 8 are not in its checkpoint. Same scenes (from the cache),
  // demonstrations and cloning skipped, same end.
  const fs::path b = fresh("parkbench_test_pipeline_b");
  const Run half =
      run_train(config + " --out " + b.string() + " --total-steps " + std::to_string(total / 2));
  INFO(half.output);
  REQUIRE(half.code == 0);
  const Run again = run_train(config + " --out " + b.string());
  CHECK(again.code == 1);
  CHECK(again.output.find("pass --resume") != std::string::npos);
  const Run resumed = run_train(config + " --out " + b.string() + " --resume");
  INFO(resumed.output);
  REQUIRE(resumed.code == 0);
  CHECK(resumed.output.find("3 generated sets read from") != std::string::npos);
  CHECK(resumed.output.find("generating") == std::string::npos);
  CHECK(resumed.output.find("behaviour cloning on") == std::string::npos);
  CHECK(resumed.output.find("resumed from") != std::string::npos);
  CHECK(resumed.output.find("update_00000008.pbck was written by a stop between checkpoint "
                            "boundaries") != std::string::npos);
  CHECK(resumed.output.find("resuming from the boundary at update 6") != std::string::npos);
  // The same state (the embedded config names each run's own folder, so not the same bytes).
  const fs::path end_a = rl::latest_checkpoint(a), end_b = rl::latest_checkpoint(b);
  CHECK(end_a.filename() == end_b.filename());
  const rl::Checkpoint ca = rl::load_checkpoint(end_a), cb = rl::load_checkpoint(end_b);
  CHECK(ca.network == cb.network);
  CHECK(ca.optimizer == cb.optimizer);
  CHECK(ca.trainer.env_steps == cb.trainer.env_steps);
  CHECK(ca.trainer.episodes == cb.trainer.episodes);
  for (int i = 0; i < 4; ++i) CHECK(ca.trainer.rng[i] == cb.trainer.rng[i]);
  CHECK(ca.extra_sections == cb.extra_sections);
  CHECK(ca.extra_sections.count("auto_curriculum") == 1);
  CHECK(rl::load_checkpoint(a / "best.pbck").network ==
        rl::load_checkpoint(b / "best.pbck").network);
  CHECK(io::read_file(a / "demonstrations.json") == io::read_file(b / "demonstrations.json"));
  // DAgger rounds (every 5 of the 16 updates in the smoke config): the one before the
  // interruption at update 8 is read back on resume, the later ones run; both runs aggregate
  // the same demonstrations.
  CHECK(full.output.find("DAgger round at update 5: policy failed") != std::string::npos);
  CHECK(half.output.find("DAgger round at update 5: policy failed") != std::string::npos);
  CHECK(half.output.find("DAgger round at update 10") == std::string::npos);
  CHECK(resumed.output.find("DAgger: 1 earlier rounds read back") != std::string::npos);
  CHECK(resumed.output.find("DAgger round at update 10: policy failed") != std::string::npos);
  // The smoke config's start_fraction also starts episodes at the rounds' recovery states; the
  // resumed run adds the read-back round's before it goes on, so it still ends as the full run.
  CHECK(full.output.find("recovery starts added") != std::string::npos);
  for (const char* round :
       {"dagger/round_00000005.json", "dagger/round_00000010.json", "dagger/round_00000015.json"}) {
    REQUIRE(fs::exists(a / round));
    CHECK(io::read_file(a / round) == io::read_file(b / round));
  }

  // Training on validation seeds is refused before anything runs.
  nlohmann::json bad = smoke;
  bad["scenes"]["generated"][0]["seed"] = 1'000'000;
  const fs::path bad_file = fs::temp_directory_path() / "parkbench_test_pipeline_bad.json";
  io::write_file_atomically(bad_file, bad.dump());
  const fs::path c = fresh("parkbench_test_pipeline_c");
  const Run refused = run_train("--config " + bad_file.string() + " --out " + c.string());
  CHECK(refused.code == 1);
  CHECK(refused.output.find("training seed range") != std::string::npos);
  CHECK_FALSE(fs::exists(c));
  // An unknown level fails while making the scenes and leaves no record of a run behind.
  bad = smoke;
  bad["scenes"]["generated"][0]["level"] = "impossible";
  io::write_file_atomically(bad_file, bad.dump());
  const Run unknown = run_train("--config " + bad_file.string() + " --out " + c.string());
  CHECK(unknown.code == 1);
  CHECK(unknown.output.find("impossible") != std::string::npos);
  CHECK_FALSE(fs::exists(c / "sources.json"));
  fs::remove_all(c);
  fs::remove(bad_file);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("parkbench_train --reuse takes another run's scenes and demonstrations, and only those",
          "[pipeline][cli][reuse]") {
  if (!fs::exists(test::bin_dir() / "parkbench_train")) {
    WARN("parkbench_train not built; skipping");
    return;
  }
  const std::string config = "--config " + smoke_config().string();
  const fs::path a = fresh("parkbench_test_reuse_a");
  const Run first = run_train(config + " --out " + a.string());
  INFO(first.output);
  REQUIRE(first.code == 0);
  REQUIRE(first.output.find("demonstrations: part 1/") != std::string::npos);

  // Same config: nothing is generated or searched again, and the run ends as the first did.
  const fs::path b = fresh("parkbench_test_reuse_b");
  const Run reused = run_train(config + " --out " + b.string() + " --reuse " + a.string());
  INFO(reused.output);
  REQUIRE(reused.code == 0);
  CHECK(reused.output.find("--reuse: 3 generated scene sets copied from") != std::string::npos);
  CHECK(reused.output.find("--reuse: the expert's demonstrations copied") != std::string::npos);
  CHECK(reused.output.find("3 generated sets read from") != std::string::npos);
  CHECK(reused.output.find("generating") == std::string::npos);
  CHECK(reused.output.find("demonstrations: part") == std::string::npos);
  CHECK(reused.output.find("behaviour cloning on") != std::string::npos);  // not taken
  CHECK(io::read_file(a / "demonstrations.json") == io::read_file(b / "demonstrations.json"));
  CHECK(io::read_file(a / "sources.json") == io::read_file(b / "sources.json"));
  const fs::path end_a = rl::latest_checkpoint(a), end_b = rl::latest_checkpoint(b);
  CHECK(end_a.filename() == end_b.filename());
  CHECK(rl::load_checkpoint(end_a).network == rl::load_checkpoint(end_b).network);

  // Other cloning settings: the demonstrations are still the same search's.
  const fs::path e = fresh("parkbench_test_reuse_e");
  const Run cloning = run_train(config + " --set expert/bc_epochs=1 --total-steps 1 --out " +
                                e.string() + " --reuse " + a.string());
  INFO(cloning.output);
  REQUIRE(cloning.code == 0);
  CHECK(cloning.output.find("--reuse: the expert's demonstrations copied") != std::string::npos);
  CHECK(cloning.output.find("demonstrations: part") == std::string::npos);

  // Another env: the scenes are still taken (their cache key is the scene request), the
  // demonstrations are searched again under the new env.
  const fs::path c = fresh("parkbench_test_reuse_c");
  const Run other = run_train(config + " --set env/collision/safety_margin_m=0.01 --total-steps 1" +
                              " --out " + c.string() + " --reuse " + a.string());
  INFO(other.output);
  REQUIRE(other.code == 0);
  CHECK(other.output.find("not taken (" + (a / "sources.json").string() +
                          " records another 'env' section); the expert searches them") !=
        std::string::npos);
  CHECK(other.output.find("3 generated sets read from") != std::string::npos);
  CHECK(other.output.find("demonstrations: part 1/") != std::string::npos);

  // Refused before any work: a folder that is not a run, --out itself, and with --resume.
  const fs::path d = fresh("parkbench_test_reuse_d");
  const Run not_run =
      run_train(config + " --out " + d.string() + " --reuse " + (a / "scenes").string());
  CHECK(not_run.code == 1);
  CHECK(not_run.output.find("no sources.json, so not a parkbench_train run folder") !=
        std::string::npos);
  const Run itself = run_train(config + " --out " + a.string() + " --reuse " + a.string());
  CHECK(itself.code == 1);
  CHECK(itself.output.find("is the input folder") != std::string::npos);
  const Run with_resume =
      run_train(config + " --out " + b.string() + " --resume --reuse " + a.string());
  CHECK(with_resume.code == 1);
  CHECK(with_resume.output.find("excludes") != std::string::npos);
  for (const fs::path& dir : {a, b, c, d, e}) fs::remove_all(dir);
}

// parkbench_train under `mpirun --oversubscribe -np 2` against one process (docs/cluster.md):
// 2 ranks with E envs each write exactly the checkpoints of one process with 2E envs (an even
// and an uneven split, the scenario-folder mode and the whole pipeline); a resume works, with the
// same or another rank count; ranks with different configs or binaries, a missing hostfile and
// a killed rank end the job with a clear error, no hang and no run folder.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "mpi_test_support.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace parkbench;

namespace {
using Run = test::CommandRun;

std::string pid_name(const std::string& name) { return name + "_" + std::to_string(::getpid()); }

//! Runs `command` under a 120 s timeout (exit code 124 is a hang), output captured per process.
Run run_shell_train(const std::string& command) { return test::run_mpi_command(command, 120); }

std::string train_bin() { return (test::bin_dir() / "parkbench_train").string(); }
std::string mpirun(int ranks) {
  return std::string(PARKBENCH_TEST_MPIEXEC) + " --oversubscribe -np " + std::to_string(ranks) +
         " ";
}

fs::path write_config(const std::string& name, int num_envs, int checkpoint_every) {
  const fs::path file = fs::temp_directory_path() / (pid_name(name) + ".json");
  io::write_file_atomically(
      file, "{\"num_envs\": " + std::to_string(num_envs) +
                ", \"num_threads\": 1, \"checkpoint_every\": " + std::to_string(checkpoint_every) +
                ", \"total_env_steps\": 2000, \"seed\": 7,"
                " \"ppo\": {\"n_steps\": 16, \"batch_size\": 24, \"n_epochs\": 2},"
                " \"network\": {\"embed_dim\": 16, \"point_hidden\": 16, \"ego_hidden\": 16,"
                " \"trunk_hidden\": 32}}\n");
  return file;
}

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / pid_name(name);
  fs::remove_all(dir);
  return dir;
}

//! progress.csv without its wall-time columns (steps_per_s, eta_s, elapsed_s).
std::string progress_without_times(const fs::path& run_dir) {
  std::string out, line;
  std::istringstream in(io::read_file(run_dir / "progress.csv"));
  while (std::getline(in, line)) {
    std::string kept;
    std::size_t column = 0, begin = 0;
    for (std::size_t i = 0; i <= line.size(); ++i)
      if (i == line.size() || line[i] == ',') {
        if (column < 4 || column > 6) kept += line.substr(begin, i - begin) + ",";
        ++column;
        begin = i + 1;
      }
    out += kept + "\n";
  }
  return out;
}

//! Every checkpoint, the exported policies and the progress of two run folders agree.
void require_same_run(const fs::path& a, const fs::path& b) {
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(a / "checkpoints")) {
    const fs::path other = b / "checkpoints" / entry.path().filename();
    INFO(entry.path().string());
    REQUIRE(fs::exists(other));
    CHECK(io::read_file(entry.path()) == io::read_file(other));
    ++compared;
  }
  CHECK(compared > 0);
  for (const char* file : {"policy.pbck", "best.pbck", "demonstrations.json", "bc_policy.pbck"})
    if (fs::exists(a / file)) {
      INFO(file);
      CHECK(io::read_file(a / file) == io::read_file(b / file));
    }
  CHECK(progress_without_times(a) == progress_without_times(b));
}

//! One process into `dir`, moved to `dir`_single; then `ranks` ranks into `dir` (the same path,
//! so that the config text in the checkpoints is the same too).
fs::path single_then_ranks(const std::string& arguments, const fs::path& dir, int ranks) {
  const fs::path single = dir.string() + "_single";
  fs::remove_all(single);
  const Run one = run_shell_train(train_bin() + " " + arguments + " --out " + dir.string());
  INFO(one.output);
  REQUIRE(one.code == 0);
  fs::rename(dir, single);
  const Run many =
      run_shell_train(mpirun(ranks) + train_bin() + " " + arguments + " --out " + dir.string());
  INFO(many.output);
  REQUIRE(many.code == 0);
  return single;
}

bool built() {
  if (fs::exists(test::bin_dir() / "parkbench_train")) return true;
  WARN("parkbench_train not built; skipping");
  return false;
}
}  // namespace

TEST_CASE("2 ranks with E envs each give the checkpoints of one process with 2E envs",
          "[mpi][cli]") {
  if (!built()) return;
  // 4 envs: 2 + 2; 3 envs: 1 + 2 (a rank's one-column forwards, the uneven split).
  for (int num_envs : {4, 3}) {
    INFO("num_envs " << num_envs);
    const fs::path config = write_config("parkbench_test_mpi_config", num_envs, 2);
    const fs::path dir = fresh("parkbench_test_mpi_scenarios");
    const fs::path single = single_then_ranks(
        "--scenarios " + test::bundled_dir().string() + " --config " + config.string(), dir, 2);
    require_same_run(single, dir);
    fs::remove_all(single);
    fs::remove_all(dir);
    fs::remove(config);
  }
}

TEST_CASE("the whole pipeline on 2 ranks ends as in one process", "[mpi][cli][pipeline]") {
  if (!built()) return;
  const fs::path smoke = test::repo_dir() / "tests/data/generalist_smoke.json";
  // DAgger rounds run in one process: under mpirun they are refused, clearly, before any work.
  const fs::path dir = fresh("parkbench_test_mpi_pipeline");
  const Run refused = run_shell_train(mpirun(2) + train_bin() + " --config " + smoke.string() +
                                      " --out " + dir.string());
  CHECK(refused.code != 0);
  CHECK(refused.output.find("the 'dagger' rounds run in one process") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "sources.json"));
  fs::remove_all(dir);
  // Every other phase: the smoke config without its rounds.
  nlohmann::json config = nlohmann::json::parse(io::read_file(smoke));
  config.erase("dagger");
  const fs::path no_dagger = fs::temp_directory_path() / "parkbench_test_mpi_smoke.json";
  io::write_file_atomically(no_dagger, config.dump(2));
  const fs::path single = single_then_ranks("--config " + no_dagger.string(), dir, 2);
  require_same_run(single, dir);
  fs::remove_all(single);
  fs::remove_all(dir);
  fs::remove(no_dagger);
}

TEST_CASE("a run of 2 ranks resumes exactly, with 2 ranks or with 1", "[mpi][cli][resume]") {
  if (!built()) return;
  const fs::path config = write_config("parkbench_test_mpi_resume_config", 4, 1);
  const std::string args =
      "--scenarios " + test::bundled_dir().string() + " --config " + config.string();
  const fs::path full = fresh("parkbench_test_mpi_resume");
  const fs::path single = single_then_ranks(args, full, 2);  // single: uninterrupted reference
  for (int resume_ranks : {2, 1}) {
    INFO("resumed on " << resume_ranks << " rank(s)");
    fs::remove_all(full);
    const Run half = run_shell_train(mpirun(2) + train_bin() + " " + args +
                                     " --total-steps 1000 --out " + full.string());
    INFO(half.output);
    REQUIRE(half.code == 0);
    const Run rest = run_shell_train((resume_ranks > 1 ? mpirun(resume_ranks) : std::string()) +
                                     train_bin() + " " + args + " --resume --out " + full.string());
    INFO(rest.output);
    REQUIRE(rest.code == 0);
    CHECK(io::read_file(full / "policy.pbck") == io::read_file(single / "policy.pbck"));
  }
  fs::remove_all(single);
  fs::remove_all(full);
  fs::remove(config);
}

TEST_CASE("bad MPI input ends every rank with a clear error, no hang, no run folder",
          "[mpi][cli][errors]") {
  if (!built()) return;
  const fs::path config = write_config("parkbench_test_mpi_bad_a", 4, 1);
  const fs::path other = write_config("parkbench_test_mpi_bad_b", 2, 1);
  const std::string scenarios = " --scenarios " + test::bundled_dir().string();
  const fs::path dir = fresh("parkbench_test_mpi_bad");
  const std::string mpiexec = std::string(PARKBENCH_TEST_MPIEXEC) + " --oversubscribe ";

  SECTION("ranks with different configs") {
    const Run r =
        run_shell_train(mpiexec + "-np 1 " + train_bin() + scenarios + " --config " +
                        config.string() + " --out " + dir.string() + " : -np 1 " + train_bin() +
                        scenarios + " --config " + other.string() + " --out " + dir.string());
    INFO(r.output);
    CHECK(r.code != 0);
    CHECK(r.code != 124);
    CHECK(r.output.find("error (rank 0 of 2): [parkbench] ranks differ in the effective config") !=
          std::string::npos);
    CHECK(r.output.find("error (rank 1 of 2): [parkbench] ranks differ in the effective config") !=
          std::string::npos);
  }
  SECTION("ranks with different binaries") {
    const fs::path copy = fs::temp_directory_path() / pid_name("parkbench_test_mpi_train_copy");
    fs::copy_file(train_bin(), copy, fs::copy_options::overwrite_existing);
    run_shell_train("sh -c 'printf x >> " + copy.string() + "'");  // runs the same, is another file
    const Run r =
        run_shell_train(mpiexec + "-np 1 " + train_bin() + scenarios + " --config " +
                        config.string() + " --out " + dir.string() + " : -np 1 " + copy.string() +
                        scenarios + " --config " + config.string() + " --out " + dir.string());
    INFO(r.output);
    CHECK(r.code != 0);
    CHECK(r.code != 124);
    CHECK(r.output.find("error (rank 1 of 2): [parkbench] ranks differ in the executable") !=
          std::string::npos);
    fs::remove(copy);
  }
  SECTION("a missing hostfile") {
    const Run r = run_shell_train(mpiexec + "--hostfile " + (dir.string() + "_no_such_hostfile") +
                                  " -np 2 " + train_bin() + scenarios + " --config " +
                                  config.string() + " --out " + dir.string());
    INFO(r.output);
    CHECK(r.code != 0);
    CHECK(r.code != 124);
    CHECK(r.output.find("hostfile") != std::string::npos);
  }
  SECTION("fewer envs than ranks") {
    const Run r = run_shell_train(mpirun(3) + train_bin() + scenarios + " --config " +
                                  other.string() + " --out " + dir.string());
    INFO(r.output);
    CHECK(r.code != 0);
    CHECK(r.code != 124);
    CHECK(r.output.find("error (rank 2 of 3): [parkbench] TrainConfig.num_envs = 2: fewer envs "
                        "than the 3 ranks") != std::string::npos);
  }
  SECTION("a rank killed during training") {
    const fs::path long_config =
        fs::temp_directory_path() / pid_name("parkbench_test_mpi_long.json");
    std::string text = io::read_file(config);
    text.replace(text.find("2000"), 4, "200000000");
    io::write_file_atomically(long_config, text);
    const std::string run =
        scenarios + " --config " + long_config.string() + " --out " + dir.string();
    const Run r = run_shell_train(mpiexec + "-np 1 " + train_bin() + run +
                                  " : -np 1 timeout -s KILL 3 " + train_bin() + run);
    INFO(r.output);
    CHECK(r.code != 0);
    CHECK(r.code != 124);  // mpirun ended the job: no rank waits for the dead one
    CHECK(r.output.find("rank 1") != std::string::npos);
    fs::remove(long_config);
    fs::remove_all(dir);  // this one started: rank 0 wrote its config before the kill
  }
  CHECK_FALSE(fs::exists(dir / "checkpoints"));
  fs::remove_all(dir);
  fs::remove(config);
  fs::remove(other);
}

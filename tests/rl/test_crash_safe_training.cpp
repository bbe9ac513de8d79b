// Crash-safe training: parkbench_train is killed with SIGKILL at random moments, some
// of them inside a checkpoint write, and resumed each time. After every kill the newest
// checkpoint loads and is a finished file (never a temp file of a killed writer), at most one
// checkpoint interval of updates is lost, and the checkpoints only move forward; at the end a
// resumed run trains on to its budget and exports its policy. Skipped when the tool is not built.
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "test_support.hpp"

extern char** environ;

using namespace parkbench;
namespace fs = std::filesystem;

namespace {
constexpr int kCheckpointEvery = 2;  // [updates]

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE(rc == 0);
  return pid;
}

// The highest update of progress.csv's complete rows (a killed writer may leave a cut last line).
std::int64_t last_logged_update(const fs::path& csv) {
  if (!fs::exists(csv)) return 0;
  const std::string text = io::read_file(csv);
  std::int64_t best = 0;
  std::size_t begin = text.find('\n');  // after the header
  while (begin != std::string::npos && begin + 1 < text.size()) {
    const std::size_t end = text.find('\n', begin + 1);
    if (end == std::string::npos) break;  // the cut last line
    best = std::max<std::int64_t>(best, std::stoll(text.substr(begin + 1, end - begin - 1)));
    begin = end;
  }
  return best;
}

std::vector<fs::path> temp_files(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) out.push_back(e.path());
  return out;
}
}  // namespace

TEST_CASE("parkbench_train survives SIGKILL at random moments, checkpoint writes included",
          "[checkpoint][crash]") {
  const fs::path train = test::bin_dir() / "parkbench_train";
  if (!fs::exists(train)) {
    WARN("parkbench_train not built; skipping");
    return;
  }
  const parkbench::test::TempDir tmp("crash_safe");
  const fs::path scenes = tmp.path / "scenes", run = tmp.path / "run", log = tmp.path / "log.txt";
  fs::create_directories(scenes);
  fs::copy_file(test::bundled_dir() / "perpendicular_slot.json", scenes / "one.json");
  // Tiny updates (32 transitions, one epoch), a checkpoint every second one; a budget no run
  // reaches before it is killed.
  std::ofstream(tmp.path / "config.json")
      << R"({"num_envs": 1, "num_threads": 1, "checkpoint_every": )" << kCheckpointEvery
      << R"(, "total_env_steps": 1000000000, "ppo": {"n_steps": 32, "batch_size": 32,
             "n_epochs": 1}})";
  const std::vector<std::string> base = {train.string(),
                                         "--scenarios",
                                         scenes.string(),
                                         "--config",
                                         (tmp.path / "config.json").string(),
                                         "--out",
                                         run.string()};
  const fs::path checkpoints = run / "checkpoints";
  fs::create_directories(checkpoints);
  const int watch = inotify_init1(IN_NONBLOCK);
  REQUIRE(watch >= 0);
  // IN_CREATE: a writer's temp file appears; IN_MOVED_TO: it was renamed, a checkpoint is done.
  REQUIRE(inotify_add_watch(watch, checkpoints.c_str(), IN_CREATE | IN_MOVED_TO) >= 0);
  // Waits up to 3 s for an event of `mask` in the checkpoint folder.
  auto wait_for = [&](std::uint32_t mask) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{watch, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      alignas(inotify_event) char buffer[4096];
      const ssize_t n = read(watch, buffer, sizeof buffer);
      for (ssize_t at = 0; at < n;) {
        const auto* event = reinterpret_cast<const inotify_event*>(buffer + at);
        if (event->mask & mask) return;
        at += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
      }
    }
  };

  std::mt19937 random(17);
  int kills = 0, kills_in_write = 0;
  std::int64_t newest = -1;
  for (int attempt = 0; attempt < 400 && (kills < 24 || kills_in_write < 3); ++attempt) {
    std::vector<std::string> args = base;
    if (newest >= 0) args.push_back("--resume");
    char drain[4096];
    while (read(watch, drain, sizeof drain) > 0) {
    }
    const pid_t pid = spawn(args, log);
    if (attempt % 2 == 0) {
      // A random moment: start-up, a rollout, an update or a write.
      std::this_thread::sleep_for(
          std::chrono::microseconds(std::uniform_int_distribution<int>(0, 300'000)(random)));
    } else {
      // Right when the next checkpoint's temp file appears (the writer is writing it). While
      // the run has no checkpoint yet, only after its first one is finished: on a slow build
      // (sanitizers) the random moments may all fall before it, and a kill in every first
      // write would keep the run from ever getting one.
      if (newest < 0) wait_for(IN_MOVED_TO);
      wait_for(IN_CREATE);
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    INFO("attempt " << attempt << ", log:\n" << io::read_file(log));
    REQUIRE((WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL));  // it never ends by itself
    ++kills;
    const std::vector<fs::path> temps = temp_files(checkpoints);
    if (std::any_of(temps.begin(), temps.end(), [&](const fs::path& f) {
          return f.filename().string().find(".tmp." + std::to_string(pid)) != std::string::npos;
        }))
      ++kills_in_write;
    fs::path latest;
    try {
      latest = rl::latest_checkpoint(run);
    } catch (const Error&) {
      CHECK(newest < 0);  // killed before the first checkpoint: the next run starts afresh
      continue;
    }
    // The newest is a finished file of the update its name says, never a killed writer's temp.
    CHECK(latest.filename().string().find(".tmp") == std::string::npos);
    const rl::Checkpoint c = rl::load_checkpoint(latest);
    CHECK(latest == rl::checkpoint_path(run, c.trainer.updates));
    CHECK(c.trainer.updates % kCheckpointEvery == 0);
    CHECK(c.trainer.updates >= newest);  // checkpoints only move forward
    newest = c.trainer.updates;
    CHECK(last_logged_update(run / "progress.csv") - c.trainer.updates <= kCheckpointEvery);
  }
  close(watch);
  WARN(kills << " kills, " << kills_in_write << " inside a checkpoint write");
  CHECK(kills >= 20);
  CHECK(kills_in_write >= 3);
  REQUIRE(newest > 0);

  // Resuming continues: two more updates' worth of steps, then the run ends and exports.
  const rl::Checkpoint last = rl::load_checkpoint(rl::latest_checkpoint(run));
  std::vector<std::string> args = base;
  args.insert(args.end(),
              {"--resume", "--total-steps", std::to_string(last.trainer.env_steps + 64)});
  const pid_t pid = spawn(args, log);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  INFO(io::read_file(log));
  REQUIRE((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  const rl::Checkpoint end = rl::load_checkpoint(rl::latest_checkpoint(run));
  CHECK(end.trainer.updates > last.trainer.updates);
  CHECK(end.trainer.env_steps >= last.trainer.env_steps + 64);
  CHECK_NOTHROW(rl::load_checkpoint(run / "policy.pbck"));
  CHECK(temp_files(checkpoints).empty());  // the finished run left no temp file behind
  // progress.csv: one complete row per update, in order, none twice (re-run rows were replaced).
  const std::string csv = io::read_file(run / "progress.csv");
  REQUIRE(!csv.empty());
  CHECK(csv.back() == '\n');
  std::int64_t expected = 1;
  std::size_t begin = csv.find('\n') + 1;
  for (std::size_t end; (end = csv.find('\n', begin)) != std::string::npos; begin = end + 1) {
    const std::string row = csv.substr(begin, end - begin);
    INFO("row: " << row);
    CHECK(row.substr(0, row.find(',')) == std::to_string(expected++));
  }
  CHECK(expected - 1 == end.trainer.updates);
}

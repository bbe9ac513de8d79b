// DAgger rounds: greedy rollouts from every training scene's logged start, expert searches from
// states of the failed ones, cached per round in the run folder.
#include "parkbench/train/dagger_rounds.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <thread>

#include "parkbench/core/error.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/rl/trainer.hpp"
#include "parkbench/train/demonstration_search.hpp"

namespace fs = std::filesystem;

namespace parkbench::train {
namespace {
//! The states the expert searches from, per failed scene: `per_failure` states spread evenly
//! over the rollout before its end (the last ones are where the policy went wrong).
struct FailedRollout {
  int world{0};
  std::vector<VehicleState> states;
};

std::vector<FailedRollout> failed_rollouts(const rl::Checkpoint& policy, const WorldSet& worlds,
                                           const rl::DaggerConfig& config) {
  const int n = static_cast<int>(worlds.size());
  std::vector<FailedRollout> per_world(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> failed(static_cast<std::size_t>(n), 0);
  // Each thread plans a stride of the worlds with a planner of its own; the rollouts do not
  // depend on each other, so the thread count changes nothing.
  auto plan_stride = [&](int first, int stride) {
    RlPlanner planner(policy, config.max_episode_steps);
    for (int w = first; w < n; w += stride) {
      const World& world = *worlds[static_cast<std::size_t>(w)];
      const PlanResult r = planner.plan(world.scenario(), {});
      if (r.status == PlanStatus::Success || r.path.size() < 2) continue;
      failed[static_cast<std::size_t>(w)] = 1;
      FailedRollout& f = per_world[static_cast<std::size_t>(w)];
      f.world = w;
      for (int k = 1; k <= config.states_per_failure; ++k) {
        const std::size_t i = (r.path.size() - 1) * static_cast<std::size_t>(k) /
                              static_cast<std::size_t>(config.states_per_failure + 1);
        const PathPoint& p = r.path[i];
        if (!world.checker().collides(p.pose)) f.states.push_back({p.pose, p.steer_rad});
      }
    }
  };
  const int threads = std::max(1, std::min(config.threads, n));
  // An error in a worker reaches the caller as the exception it was, not as std::terminate.
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  auto guarded = [&](int first) {
    try {
      plan_stride(first, threads);
    } catch (...) {
      errors[static_cast<std::size_t>(first)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(guarded, t);
  guarded(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  std::vector<FailedRollout> out;
  for (int w = 0; w < n; ++w)
    if (failed[static_cast<std::size_t>(w)])
      out.push_back(std::move(per_world[static_cast<std::size_t>(w)]));
  return out;
}
}  // namespace

fs::path dagger_round_file(const fs::path& run_dir, std::int64_t update) {
  char name[40];
  std::snprintf(name, sizeof name, "round_%08lld.json", static_cast<long long>(update));
  return run_dir / "dagger" / name;
}

DaggerRound dagger_round(const rl::Checkpoint& policy, const WorldSet& worlds, const EnvConfig& env,
                         const rl::DaggerConfig& config, std::int64_t update,
                         const fs::path& run_dir) {
  config.validate();
  DaggerRound round;
  round.update = update;
  const fs::path file = dagger_round_file(run_dir, update);
  if (fs::exists(file)) {
    round.demos = rl::load_demonstrations(file);
    round.read_back = true;
    return round;
  }
  const std::vector<FailedRollout> failures = failed_rollouts(policy, worlds, config);
  round.failed_starts = static_cast<int>(failures.size());
  // Thin the failed scenes evenly (not the first ones: the worlds are ordered by family and
  // level, and every group should get its share of the searches).
  const int keep =
      std::min(round.failed_starts, std::max(1, config.max_searches / config.states_per_failure));
  std::vector<int> world_index;
  std::vector<VehicleState> starts;
  for (int i = 0; i < keep; ++i) {
    const FailedRollout& f = failures[static_cast<std::size_t>(static_cast<std::int64_t>(i) *
                                                               round.failed_starts / keep)];
    for (const VehicleState& s : f.states) {
      if (static_cast<int>(starts.size()) >= config.max_searches) break;
      world_index.push_back(f.world);
      starts.push_back(s);
    }
  }
  DemonstrationConfig search;
  search.extra_per_scenario = 0;
  search.threads = config.threads;
  const DemonstrationSet set = demonstrations_from_states(worlds, env, search, world_index, starts);
  round.demos = set.demos;
  round.searches = set.searches;
  round.search_failures = static_cast<int>(set.failures.size());
  round.search_s = set.search_s;
  fs::create_directories(file.parent_path());
  rl::save_demonstrations(round.demos, file);
  return round;
}

std::vector<DaggerRound> dagger_rounds_until(const fs::path& run_dir, std::int64_t up_to_update) {
  std::vector<DaggerRound> rounds;
  const fs::path dir = run_dir / "dagger";
  if (!fs::exists(dir)) return rounds;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    // round_UUUUUUUU.json only; the atomic writer's temporary files and anything else are not
    // rounds.
    const std::string prefix = "round_", suffix = ".json";
    if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string digits =
        name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.size() > 18 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    const std::int64_t update = std::stoll(digits);
    if (dagger_round_file(run_dir, update).filename() != name) continue;
    if (update > up_to_update) continue;
    DaggerRound round;
    round.update = update;
    round.read_back = true;
    round.demos = rl::load_demonstrations(entry.path());
    rounds.push_back(std::move(round));
  }
  std::sort(rounds.begin(), rounds.end(),
            [](const DaggerRound& a, const DaggerRound& b) { return a.update < b.update; });
  return rounds;
}

DaggerRounds::DaggerRounds(const WorldSet& worlds, const rl::DaggerConfig& config, fs::path run_dir,
                           LogFn log)
    : worlds_(worlds), config_(config), run_dir_(std::move(run_dir)), log_(std::move(log)) {
  config_.validate();
}

bool DaggerRounds::on_update(rl::Trainer& trainer, const rl::TrainProgress& progress) {
  if (!config_.enabled() || progress.update % config_.every_updates != 0) return false;
  const DaggerRound round = dagger_round(trainer.export_policy(), worlds_, trainer.config().env,
                                         config_, progress.update, run_dir_);
  std::vector<rl::ReplayFailure> skipped;
  const int samples = trainer.add_demonstrations(round.demos, &skipped);
  const int starts = config_.start_fraction > 0.0 ? trainer.add_recovery_starts(round.demos) : 0;
  if (!log_) return false;
  for (const rl::ReplayFailure& f : skipped)
    log_("DAgger round at update " + std::to_string(round.update) + ": demonstration " +
         std::to_string(f.demo_index) + " skipped: " + f.reason);
  char line[320];
  if (round.read_back)
    std::snprintf(line, sizeof line,
                  "DAgger round at update %lld: %zu demonstrations read from %s, %d cloning "
                  "samples added",
                  static_cast<long long>(round.update), round.demos.size(),
                  dagger_round_file(run_dir_, round.update).string().c_str(), samples);
  else
    std::snprintf(line, sizeof line,
                  "DAgger round at update %lld: policy failed %d/%zu logged starts; %zu "
                  "demonstrations from %d searches (%d unsolved, %.1f s of search), %d cloning "
                  "samples added",
                  static_cast<long long>(round.update), round.failed_starts, worlds_.size(),
                  round.demos.size(), round.searches, round.search_failures, round.search_s,
                  samples);
  log_(line);
  if (starts > 0)
    log_("DAgger round at update " + std::to_string(round.update) + ": " + std::to_string(starts) +
         " recovery starts added");
  return false;
}

int restore_dagger_rounds(rl::Trainer& trainer, const fs::path& run_dir, const LogFn& log) {
  const std::vector<DaggerRound> rounds = dagger_rounds_until(run_dir, trainer.updates());
  std::size_t demos = 0;
  int samples = 0;
  for (const DaggerRound& round : rounds) {
    demos += round.demos.size();
    std::vector<rl::ReplayFailure> skipped;
    samples += trainer.add_demonstrations(round.demos, &skipped);
    if (trainer.config().dagger.start_fraction > 0.0) trainer.add_recovery_starts(round.demos);
    if (log)
      for (const rl::ReplayFailure& f : skipped)
        log("DAgger round at update " + std::to_string(round.update) + ": demonstration " +
            std::to_string(f.demo_index) + " skipped: " + f.reason);
  }
  if (log && !rounds.empty())
    log("DAgger: " + std::to_string(rounds.size()) + " earlier rounds read back, " +
        std::to_string(demos) + " demonstrations, " + std::to_string(samples) +
        " cloning samples added");
  return static_cast<int>(rounds.size());
}

}  // namespace parkbench::train

#include "parkbench/train/demonstration_search.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "parkbench/core/byte_stream.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/mpi/communicator.hpp"
#include "parkbench/mpi/work_share.hpp"

namespace parkbench::train {

std::vector<PrimitiveSearchConfig> DemonstrationConfig::default_cascade() {
  PrimitiveSearchConfig fine;  // 0.1 m, 2 deg, weight 1.5
  fine.max_expansions = 300'000;
  PrimitiveSearchConfig medium = fine;
  medium.xy_resolution_m = 0.15;
  medium.yaw_resolution_deg = 3.0;
  medium.heuristic_weight = 2.0;
  medium.max_expansions = 600'000;
  PrimitiveSearchConfig greedy = medium;
  greedy.heuristic_weight = 3.0;
  greedy.max_expansions = 1'500'000;
  return {fine, medium, greedy};
}

void DemonstrationConfig::validate() const {
  if (cascade.empty()) throw Error("DemonstrationConfig.cascade is empty");
  for (const PrimitiveSearchConfig& c : cascade) c.validate();
  auto check = [](bool ok, const char* field, double value, const char* reason) {
    if (!ok) throw Error(detail::field_message("DemonstrationConfig", field, value, reason));
  };
  check(extra_per_scenario >= 0, "extra_per_scenario", extra_per_scenario, "must be >= 0");
  check(start_share >= 0 && start_share <= 1, "start_share", start_share, "must be in [0, 1]");
  check(std::isfinite(perturb_xy_m) && perturb_xy_m >= 0, "perturb_xy_m", perturb_xy_m,
        "must be >= 0");
  check(std::isfinite(perturb_heading_deg) && perturb_heading_deg >= 0, "perturb_heading_deg",
        perturb_heading_deg, "must be >= 0");
  check(threads >= 1, "threads", threads, "must be >= 1");
}

namespace {

struct Job {
  int world{0};
  int extra{-1};  // -1: the logged start
};

struct SearchOutcome {
  std::optional<rl::Demonstration> demo;
  std::string reason;
  double time_s{0.0};
};

// Tries the cascade from `start`; the first success wins.
SearchOutcome search(const World& world, const EnvConfig& env, const DemonstrationConfig& config,
                     const VehicleState& start) {
  SearchOutcome out;
  std::string reasons;
  for (const PrimitiveSearchConfig& c : config.cascade) {
    const PrimitiveSearchResult r = search_primitives(world, env, start, 0, c, 1e9);
    out.time_s += r.time_s;
    if (r.status == PlanStatus::Success) {
      if (r.actions.empty()) {
        out.reason = "the start is already at the goal";
        return out;
      }
      out.demo = rl::Demonstration{world.scenario().name, start, r.actions};
      return out;
    }
    reasons += (reasons.empty() ? "" : "; ") + r.message;
    if (r.status == PlanStatus::StartInCollision || r.status == PlanStatus::InvalidInput) break;
  }
  out.reason = reasons;
  return out;
}

// A collision-free, in-bounds perturbation of `base`; nullopt after 50 tries.
std::optional<VehicleState> perturb(const World& world, const VehicleState& base,
                                    const DemonstrationConfig& config, Rng& rng) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    VehicleState s = base;
    s.pose.x += rng.uniform(-config.perturb_xy_m, config.perturb_xy_m);
    s.pose.y += rng.uniform(-config.perturb_xy_m, config.perturb_xy_m);
    s.pose.heading_rad =
        normalize_angle(s.pose.heading_rad + deg_to_rad(rng.uniform(-config.perturb_heading_deg,
                                                                    config.perturb_heading_deg)));
    if (!world.checker().collides(s.pose) && world.bounds().contains({s.pose.x, s.pose.y}))
      return s;
  }
  return std::nullopt;
}

// Adds one search's demonstration, or its failure, to `set`.
void collect(DemonstrationSet& set, const SearchOutcome& outcome, const World& world,
             bool logged_start) {
  set.search_s += outcome.time_s;
  if (outcome.demo)
    set.demos.push_back(*outcome.demo);
  else
    set.failures.push_back({world.scenario().name, logged_start, outcome.reason});
}

// Runs jobs [0, count) on `threads` threads; `progress` is called on the calling thread.
template <class Work>
void run_parallel(int count, int threads, const Work& work,
                  const std::function<void(int, int)>& progress, int done_before, int total) {
  std::atomic<int> next{0};
  std::mutex mutex;
  std::condition_variable changed;
  int done = 0;
  auto worker = [&] {
    for (int i = next++; i < count; i = next++) {
      work(i);
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      changed.notify_one();
    }
  };
  std::vector<std::thread> pool;
  // The calling thread only reports progress; `threads` workers search.
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mutex);
    int reported = -1;
    while (true) {
      changed.wait_for(lock, std::chrono::seconds(2), [&] { return done != reported; });
      if (done != reported) {
        reported = done;
        if (progress) {
          lock.unlock();
          progress(done_before + reported, total);
          lock.lock();
        }
      }
      if (done == count) break;
    }
  }
  for (std::thread& t : pool) t.join();
}

}  // namespace

namespace {
void pack_outcome(ByteWriter& w, const SearchOutcome& o) {
  w.put<std::uint8_t>(o.demo ? 1 : 0);
  if (o.demo) {
    w.put_string(o.demo->scenario);
    w.put(o.demo->start);
    w.put_vector(o.demo->actions);
  }
  w.put_string(o.reason);
  w.put(o.time_s);
}

SearchOutcome unpack_outcome(ByteReader& r) {
  SearchOutcome o;
  if (r.get<std::uint8_t>()) {
    rl::Demonstration d;
    d.scenario = r.get_string();
    d.start = r.get<VehicleState>();
    d.actions = r.get_vector<int>();
    o.demo = std::move(d);
  }
  o.reason = r.get_string();
  o.time_s = r.get<double>();
  return o;
}

// Every rank's block of `base` (worlds) and `extra` (their jobs) to every rank.
void exchange_outcomes(const mpi::Communicator& comm, int n, int per_world,
                       std::vector<SearchOutcome>& base, std::vector<SearchOutcome>& extra) {
  const mpi::Block mine = mpi::my_block(n, comm);
  ByteWriter w;
  for (int i = mine.begin; i < mine.end(); ++i) pack_outcome(w, base[static_cast<std::size_t>(i)]);
  for (int job = mine.begin * per_world; job < mine.end() * per_world; ++job)
    pack_outcome(w, extra[static_cast<std::size_t>(job)]);
  const std::vector<std::string> pieces = mpi::allgather_strings(comm, w.bytes());
  for (int rank = 0; rank < comm.size(); ++rank) {
    if (rank == comm.rank()) continue;
    const mpi::Block b = mpi::block_of(n, rank, comm.size());
    ByteReader r(pieces[static_cast<std::size_t>(rank)],
                 "demonstrations of rank " + std::to_string(rank));
    for (int i = b.begin; i < b.end(); ++i) base[static_cast<std::size_t>(i)] = unpack_outcome(r);
    for (int job = b.begin * per_world; job < b.end() * per_world; ++job)
      extra[static_cast<std::size_t>(job)] = unpack_outcome(r);
  }
}
}  // namespace

DemonstrationSet generate_demonstrations(const WorldSet& worlds, const EnvConfig& env,
                                         const DemonstrationConfig& config,
                                         const std::function<void(int, int)>& progress,
                                         const mpi::Communicator* comm) {
  config.validate();
  env.validate();
  const int n = static_cast<int>(worlds.size());
  if (comm && comm->size() == 1) comm = nullptr;
  // This rank's worlds; a world's perturbed jobs stay with it (they start along its demo).
  const mpi::Block mine = comm ? mpi::my_block(n, *comm) : mpi::Block{0, n};
  const int total = mine.count * (1 + config.extra_per_scenario);
  DemonstrationSet set;

  // Phase 1: the logged starts (zero steering, as ParkingEnv's default start).
  std::vector<SearchOutcome> base(static_cast<std::size_t>(n));
  run_parallel(
      mine.count, config.threads,
      [&, first = mine.begin](int local) {
        const int i = first + local;
        VehicleState start;
        start.pose = worlds[static_cast<std::size_t>(i)]->scenario().start;
        base[static_cast<std::size_t>(i)] =
            search(*worlds[static_cast<std::size_t>(i)], env, config, start);
      },
      progress, 0, total);

  // Phase 2: perturbed starts and perturbed states along the first demonstration. Each job's
  // randomness comes from its own seed, so the thread count does not matter.
  const int extras = n * config.extra_per_scenario;
  std::vector<SearchOutcome> extra(static_cast<std::size_t>(extras));
  run_parallel(
      mine.count * config.extra_per_scenario, config.threads,
      [&, first_job = mine.begin * config.extra_per_scenario](int local) {
        const int job = first_job + local;
        const int i = job / std::max(1, config.extra_per_scenario);
        const int k = job % std::max(1, config.extra_per_scenario);
        const World& world = *worlds[static_cast<std::size_t>(i)];
        Rng rng(config.seed ^ (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(job + 1)));
        VehicleState around;
        around.pose = world.scenario().start;
        const bool along =
            k >= static_cast<int>(std::lround(config.start_share * config.extra_per_scenario));
        const auto& first = base[static_cast<std::size_t>(i)].demo;
        if (along && first) {
          const std::vector<VehicleState> states = rl::demonstration_path(*first, env);
          around = states[static_cast<std::size_t>(rng.below(states.size()))];
        }
        const auto start = perturb(world, around, config, rng);
        SearchOutcome& out = extra[static_cast<std::size_t>(job)];
        if (!start) {
          out.reason = "no collision-free perturbation found";
          return;
        }
        out = search(world, env, config, *start);
      },
      progress, mine.count, total);
  if (comm) exchange_outcomes(*comm, n, config.extra_per_scenario, base, extra);

  for (int i = 0; i < n; ++i)
    collect(set, base[static_cast<std::size_t>(i)], *worlds[static_cast<std::size_t>(i)], true);
  for (int job = 0; job < extras; ++job)
    collect(set, extra[static_cast<std::size_t>(job)],
            *worlds[static_cast<std::size_t>(job / config.extra_per_scenario)], false);
  set.searches = n * (1 + config.extra_per_scenario);
  return set;
}

DemonstrationSet demonstrations_from_states(const WorldSet& worlds, const EnvConfig& env,
                                            const DemonstrationConfig& config,
                                            const std::vector<int>& world_index,
                                            const std::vector<VehicleState>& starts,
                                            const std::function<void(int, int)>& progress) {
  config.validate();
  env.validate();
  if (world_index.size() != starts.size())
    throw Error("demonstrations_from_states: " + std::to_string(world_index.size()) +
                " world indices for " + std::to_string(starts.size()) + " starts");
  for (int w : world_index)
    if (w < 0 || w >= static_cast<int>(worlds.size()))
      throw Error("demonstrations_from_states: world index " + std::to_string(w) + " out of range");
  const int count = static_cast<int>(starts.size());
  std::vector<SearchOutcome> outcomes(static_cast<std::size_t>(count));
  run_parallel(
      count, config.threads,
      [&](int i) {
        const auto k = static_cast<std::size_t>(i);
        outcomes[k] =
            search(*worlds[static_cast<std::size_t>(world_index[k])], env, config, starts[k]);
      },
      progress, 0, count);
  DemonstrationSet set;
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    collect(set, outcomes[k], *worlds[static_cast<std::size_t>(world_index[k])], false);
  }
  set.searches = count;
  return set;
}

}  // namespace parkbench::train

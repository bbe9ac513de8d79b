// generate_set: the first n candidates of a (family, level, seed) stream that pass the check.
#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/env/thread_pool.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/generator/scene_mirror.hpp"
#include "parkbench/generator/solvability.hpp"
#include "parkbench/mpi/work_share.hpp"
#include "spdlog/spdlog.h"

namespace parkbench::generator {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

void validate_seed(std::uint64_t seed) {
  if (seed >= kSeedEnd)
    throw Error("generator: seed " + std::to_string(seed) +
                " lies outside the reserved ranges (training [0, 1000000), validation [1000000, "
                "2000000), test [2000000, 3000000))");
}

const char* seed_purpose(std::uint64_t seed) {
  validate_seed(seed);
  if (seed >= kTestSeedBegin) return "test";
  if (seed >= kValidationSeedBegin) return "validation";
  return "training";
}

SetResult generate_set(const GeneratorConfig& config, const SetRequest& request,
                       const mpi::Communicator* comm) {
  std::vector<Scenario> scenes;
  SetResult result = stream_set(
      config, request, [&](Scenario&& s) { scenes.push_back(std::move(s)); }, comm);
  result.scenes = std::move(scenes);
  return result;
}

SetResult stream_set(const GeneratorConfig& config, const SetRequest& request,
                     const SceneSink& sink, const mpi::Communicator* comm) {
  if (comm && comm->size() == 1) comm = nullptr;
  const int ranks = comm ? comm->size() : 1;
  config.validate();
  const std::string level = config.level_name(request.family, request.level);
  // Throws on an unknown level.
  const std::string& preset = config.level(request.family, level).check_hybrid_preset;
  if (request.n < 1 || request.n > kMaxSetScenes)
    throw Error("generator: n = " + std::to_string(request.n) + " must be in [1, " +
                std::to_string(kMaxSetScenes) + "]");
  if (request.threads < 1 || request.threads > 256)
    throw Error("generator: threads = " + std::to_string(request.threads) + " must be in [1, 256]");
  validate_seed(request.seed);
  // The seed's range must hold the whole set's scenes: indices never leave the set's own seed,
  // so one check of the seed suffices.

  // A level whose scenes the check rejects nearly always is a config error, not bad luck.
  const int max_candidates = 20 * request.n + 100;
  SetResult result;
  ThreadPool pool(request.threads);
  std::vector<Scenario> batch;
  std::vector<char> solved;
  int next = 0, kept = 0;
  const int batch_cap = std::max(kMaxBatch, request.threads * ranks);
  while (kept < request.n) {
    if (next >= max_candidates)
      throw Error("generator: only " + std::to_string(kept) + " of " + std::to_string(request.n) +
                  " scenes of " + to_string(request.family) + "/" + level +
                  " passed the solvability check in " + std::to_string(next) +
                  " candidates; the level is too hard for the check's budgets");
    // Batches only decide how much work runs in parallel; which scenes are kept depends on the
    // index order alone, so the set is the same for every thread count.
    const int missing = request.n - kept;
    const int size =
        std::min({max_candidates - next, std::max(missing + missing / 8, request.threads * ranks),
                  batch_cap});
    batch.assign(static_cast<std::size_t>(size), Scenario{});
    solved.assign(static_cast<std::size_t>(size), 1);
    const auto t0 = Clock::now();
    auto make = [&](int i) {
      batch[static_cast<std::size_t>(i)] = generate_scene(
          config, request.family, level, request.seed, static_cast<std::size_t>(next + i));
    };
    pool.parallel_for(size, make);
    result.generate_s += seconds_since(t0);
    if (request.check_solvable) {
      const auto t1 = Clock::now();
      const mpi::Block mine = comm ? mpi::my_block(size, *comm) : mpi::Block{0, size};
      auto check = [&](int k) {
        const auto i = static_cast<std::size_t>(mine.begin + k);
        solved[i] = check_solvable(batch[i], config, preset).solved ? 1 : 0;
      };
      pool.parallel_for(mine.count, check);
      result.check_s += seconds_since(t1);
      // Blocks in rank order: the gathered verdicts are the batch's, in index order.
      if (comm)
        solved = mpi::allgather_values(*comm, solved.data() + mine.begin,
                                       static_cast<std::size_t>(mine.count));
    }
    for (int i = 0; i < size && kept < request.n; ++i) {
      ++result.candidates;
      if (solved[static_cast<std::size_t>(i)]) {
        ++kept;
        Scenario& scene = batch[static_cast<std::size_t>(i)];
        sink(request.mirror ? mirror_scene(scene) : std::move(scene));
      } else {
        ++result.discarded;
      }
    }
    next += size;
  }
  return result;
}

SetResult generate_set_with_progress(const GeneratorConfig& config, const SetRequest& request,
                                     const std::string& label) {
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  std::vector<Scenario> scenes;
  const auto wanted = static_cast<std::size_t>(std::max(request.n, 0));
  SetResult result = stream_set(config, request, [&](Scenario&& scene) {
    scenes.push_back(std::move(scene));
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::seconds(2) || scenes.size() == wanted) return;
    last = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double eta =
        elapsed / static_cast<double>(scenes.size()) * static_cast<double>(wanted - scenes.size());
    spdlog::info("{}: {}/{} scenes generated, elapsed {:.1f} s, ETA {:.1f} s", label, scenes.size(),
                 wanted, elapsed, eta);
  });
  result.scenes = std::move(scenes);
  return result;
}

}  // namespace parkbench::generator

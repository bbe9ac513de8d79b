// Validation of the scene sources and of the pipeline sections of TrainConfig.
#include "parkbench/rl/scene_sources.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/scene_families.hpp"
#include "parkbench/core/seed_ranges.hpp"
#include "parkbench/rl/train_config.hpp"

namespace parkbench::rl {
namespace {
using ::parkbench::detail::require;
}  // namespace

void SceneSources::validate(const std::string& owner, std::uint64_t seed_begin,
                            std::uint64_t seed_end, const std::string& range) const {
  require(threads >= 1, owner, "threads", threads, "must be >= 1");
  // The generator's family names, from core: the generator sits above this library.
  std::string families;
  for (const char* f : kSceneFamilyNames)
    families += (families.empty() ? "" : ", ") + std::string(f);
  auto require_family = [&](const std::string& family, const std::string& field) {
    const bool known = std::find(std::begin(kSceneFamilyNames), std::end(kSceneFamilyNames),
                                 family) != std::end(kSceneFamilyNames);
    require(known, owner, field + ".family", family, "is not one of " + families);
  };
  auto require_seed = [&](std::uint64_t seed, const std::string& field) {
    require(seed >= seed_begin && seed < seed_end, owner, field + ".seed", seed,
            "lies outside the " + range + " seed range [" + std::to_string(seed_begin) + ", " +
                std::to_string(seed_end) + ")");
  };
  for (std::size_t i = 0; i < streamed.size(); ++i) {
    const StreamedScenes& s = streamed[i];
    const std::string field = "streamed[" + std::to_string(i) + "]";
    require_family(s.family, field);
    require_seed(s.seed, field);
    require(std::isfinite(s.mirror_share) && s.mirror_share >= 0.0 && s.mirror_share <= 1.0, owner,
            field + ".mirror_share", s.mirror_share, "must be in [0, 1]");
  }
  for (std::size_t i = 0; i < generated.size(); ++i) {
    const GeneratedScenes& g = generated[i];
    const std::string field = "generated[" + std::to_string(i) + "]";
    require_family(g.family, field);
    // The generator's own bound, checked here so that the message names the config key.
    require(g.n >= 1 && g.n <= parkbench::kMaxSetScenes, owner, field + ".n", g.n,
            "must be in [1, " + std::to_string(parkbench::kMaxSetScenes) + "]");
    require_seed(g.seed, field);
    // A set's scenes are (seed, index 0 .. n-1); two sets of one family, level and mirroring
    // must not share a seed, or they would hold the same scenes twice.
    for (std::size_t k = 0; k < i; ++k)
      require(!(generated[k].family == g.family && generated[k].level == g.level &&
                generated[k].seed == g.seed && generated[k].mirror == g.mirror),
              owner, field + ".seed", g.seed,
              "repeats generated[" + std::to_string(k) + "] (same family, level, seed, mirror)");
  }
  for (std::size_t i = 0; i < folders.size(); ++i)
    require(!folders[i].empty(), owner, "folders[" + std::to_string(i) + "]", "\"\"",
            "must name a folder");
}

void ValidationConfig::validate() const {
  const std::string owner = "TrainConfig.validation";
  require(every_updates >= 0, owner, "every_updates", every_updates, "must be >= 0 (0: off)");
  require(max_episode_steps >= 1, owner, "max_episode_steps", max_episode_steps, "must be >= 1");
  require(scenes.folders.empty(), owner, "scenes.folders.size()", scenes.folders.size(),
          "validation uses generated validation sets only (their seeds are checked)");
  require(scenes.streamed.empty(), owner, "scenes.streamed.size()", scenes.streamed.size(),
          "validation uses fixed generated sets only, the same scenes at every validation");
  scenes.validate(owner + ".scenes", parkbench::kValidationSeedBegin, parkbench::kTestSeedBegin,
                  "validation");
}

void ExpertConfig::validate() const {
  const std::string owner = "TrainConfig.expert";
  require(extra_per_scenario >= 0, owner, "extra_per_scenario", extra_per_scenario, "must be >= 0");
  require(start_share >= 0.0 && start_share <= 1.0, owner, "start_share", start_share,
          "must be in [0, 1]");
  require(std::isfinite(perturb_xy_m) && perturb_xy_m >= 0.0, owner, "perturb_xy_m", perturb_xy_m,
          "must be finite and >= 0");
  require(std::isfinite(perturb_heading_deg) && perturb_heading_deg >= 0.0, owner,
          "perturb_heading_deg", perturb_heading_deg, "must be finite and >= 0");
  require(threads >= 1, owner, "threads", threads, "must be >= 1");
  require(part_scenes >= 1, owner, "part_scenes", part_scenes, "must be >= 1");
  require(bc_epochs >= 0, owner, "bc_epochs", bc_epochs, "must be >= 0");
  require(std::isfinite(bc_learning_rate) && bc_learning_rate > 0.0, owner, "bc_learning_rate",
          bc_learning_rate, "must be finite and > 0");
}

void DaggerConfig::validate() const {
  const std::string owner = "TrainConfig.dagger";
  require(every_updates >= 0, owner, "every_updates", every_updates, "must be >= 0 (0: off)");
  require(states_per_failure >= 1, owner, "states_per_failure", states_per_failure, "must be >= 1");
  require(max_searches >= 1, owner, "max_searches", max_searches, "must be >= 1");
  require(max_episode_steps >= 1, owner, "max_episode_steps", max_episode_steps, "must be >= 1");
  require(threads >= 1, owner, "threads", threads, "must be >= 1");
  require(std::isfinite(start_fraction) && start_fraction >= 0.0 && start_fraction <= 1.0, owner,
          "start_fraction", start_fraction, "must lie in [0, 1]");
}

}  // namespace parkbench::rl

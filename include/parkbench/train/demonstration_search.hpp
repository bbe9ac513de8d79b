#pragma once
// Demonstrations for behaviour cloning, made by the primitive A* expert (primitive_search.hpp):
// one from each scenario's logged start, plus searches from perturbed starts and from perturbed
// states along that first demonstration, so that the cloned policy has seen how to recover when
// it drifts off the demonstrated path.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "parkbench/mpi/communicator.hpp"
#include "parkbench/planners/primitive_search.hpp"
#include "parkbench/rl/demonstration.hpp"

namespace parkbench::train {

struct DemonstrationConfig {
  //! Search settings tried in order until one succeeds; their max_expansions bound the effort
  //! (not wall time, so the output does not depend on the machine). Default: fine and nearly
  //! optimal first, coarser and greedier after.
  std::vector<PrimitiveSearchConfig> cascade{default_cascade()};
  int extra_per_scenario{16};  //!< searches from perturbed states per scenario
  double start_share{0.5};     //!< share of those around the logged start (rest: along the demo)
  double perturb_xy_m{0.3};    //!< uniform shift in x and y, +- [m]
  double perturb_heading_deg{6.0};  //!< uniform heading change, +- [deg]
  std::uint64_t seed{1};
  int threads{2};
  void validate() const;  //!< throws parkbench::Error naming the field
  static std::vector<PrimitiveSearchConfig> default_cascade();
};

struct DemonstrationFailure {
  std::string scenario;
  bool logged_start{true};  //!< the search from the logged start failed (else a perturbed one)
  std::string reason;
};

struct DemonstrationSet {
  std::vector<rl::Demonstration> demos;  //!< logged-start ones first, in scenario order
  std::vector<DemonstrationFailure> failures;
  int searches{0};
  double search_s{0.0};  //!< summed search time (over threads) [s]
};

//! DAgger-style aggregation: expert demonstrations from `starts` (e.g. states a policy visited
//! before it failed), one search each, on config.threads threads; `world_index[i]` names the
//! world of `starts[i]`. Failures are listed with logged_start = false. Deterministic.
DemonstrationSet demonstrations_from_states(const WorldSet& worlds, const EnvConfig& env,
                                            const DemonstrationConfig& config,
                                            const std::vector<int>& world_index,
                                            const std::vector<VehicleState>& starts,
                                            const std::function<void(int, int)>& progress = {});

//! Runs the searches on config.threads threads. Deterministic: the result does not depend on the
//! thread count. `progress(done, total)` is called from the calling thread only.
//!
//! With `comm` of several ranks (collective; docs/cluster.md) each rank searches its block of
//! the worlds (their logged starts and their perturbed starts, each seeded by its global job
//! index) and every rank returns the whole set, identical to one process except search_s;
//! `progress` counts this rank's searches.
DemonstrationSet generate_demonstrations(const WorldSet& worlds, const EnvConfig& env,
                                         const DemonstrationConfig& config,
                                         const std::function<void(int, int)>& progress = {},
                                         const mpi::Communicator* comm = nullptr);

}  // namespace parkbench::train

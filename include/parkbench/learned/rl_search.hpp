#pragma once
// Policy-guided search ("rl_search"): best-first search over the policy's chunks, ordered by how
// far a path deviates from what the policy would do. The first path tried is the greedy rollout;
// where it crashes or wanders the search backs up to the decision where the policy was least
// sure (policy-guided best-first search; with order Levin, Levin tree search, Orseau et al.
// 2018). Children are simulated with the env's own rules when popped, so a crash is never
// expanded; the network runs once per reached node (or once per batch of them); Hybrid A*'s
// Reeds-Shepp goal shot is tried at every expanded node; duplicate states are pruned on a grid.
// Where the policy's tree holds no path within `max_expansions`, Hybrid A* plans in the time that
// is left: the planner fails only where Hybrid A* fails in that time.
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/core/field_table.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/learned/goal_shot.hpp"
#include "parkbench/learned/rl_planner_config.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/planner.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/policy_network.hpp"

namespace parkbench {

//! How the open list orders nodes. A child's `log_prior` adds, to its parent's, the log-odds of
//! its chunk against the policy's most probable chunk at the parent: following the policy costs
//! nothing, each deviation what the policy thinks of it.
enum class SearchOrder {
  //! Least deviation from the policy first: priority -log_prior, ties to the newest node. The
  //! first path tried is the greedy rollout; then the rollouts that deviate where the policy was
  //! least sure (a limited-discrepancy search weighted by the policy).
  Probability,
  //! Levin tree search: priority log(depth + 1) - log_prior, which charges depth too, so that
  //! every node is expanded in the end (complete over the tree), at the price of more expansions
  //! where the policy is right.
  Levin,
};
inline constexpr config::Choice<SearchOrder> kSearchOrderNames[] = {
    {"probability", SearchOrder::Probability}, {"levin", SearchOrder::Levin}};

struct RlSearchConfig {
  std::string policy;   //!< checkpoint or exported policy file (.pbck)
  int max_steps{1000};  //!< primitive steps of a path at most (the env's step limit) [steps]
  //! The support of the prior (env/action_mask.hpp): children only from chunks whose every
  //! executed primitive the mask allows, each head in the state the earlier heads reach. "off":
  //! any chunk (one that crashes is dropped when simulated).
  ActionMaskKind action_mask{ActionMaskKind::Exact};
  //! Clearance every path keeps from every obstacle [m], as RlPlannerConfig's: added to the
  //! policy's collision margin in the search's env (its mask, its shots, its acceptance) and to
  //! search_fallback's safety margin. 0: the policy's own env.
  double clearance_m{0.0};
  SearchOrder order{SearchOrder::Probability};
  //! Children per expansion: the most probable chunks under the policy (simulated only when
  //! popped; one that crashes is dropped then).
  int children{4};
  //! Also each primitive held for a whole chunk (8 more children), the lattice the primitive
  //! A* expert searches, so that the tree does not depend on the policy alone.
  bool lattice_children{true};
  //! Weight of the policy prior; 0: a uniform prior (each child of a node equally probable),
  //! the baseline that measures what the prior is worth.
  double prior_weight{1.0};
  //! Weight of the critic's value in the priority (subtracted: a higher value is expanded
  //! sooner); 0: the value is not used.
  double value_weight{0.0};
  //! Priority cost of each direction change on the way (0: pivots cost nothing); a policy's
  //! path that shuffles back and forth then yields to one that does not.
  double pivot_weight{0.1};
  int batch{1};  //!< nodes expanded per network call (one batched forward over them)
  //! Duplicate grid: a state whose rear axle, heading, steering and motion sign fall in the cell
  //! of a state already reached is not added again.
  double xy_resolution_m{0.1};
  double yaw_resolution_deg{3.0};
  //! The goal shot (goal_shot.hpp), tried at expanded nodes within its radius: at the first,
  //! then after every ceil(d / shot_spacing_m) expansions, d the distance to the target (Hybrid
  //! A*'s schedule); shot_spacing_m 0: at every expansion.
  RlGoalShotConfig goal_shot{true, GoalShotConfig{}, 0.0};
  double shot_spacing_m{0.0};
  //! true: the shot is Hybrid A*'s analytic expansion itself (exact_goal_shot: the Reeds-Shepp
  //! paths at full lock within goal_shot's max_pivots, cheapest first by search_fallback's path
  //! cost, checked pose by pose), and the path ends on those curves; false: the shot driven with
  //! the primitives (goal_shot's candidates, steer_levels and max_pivots), so that the path is
  //! primitive steps throughout.
  bool exact_shot{true};
  //! Then Hybrid A* (search_fallback) plans in the remaining budget [expansions].
  int max_expansions{200};
  bool hybrid_fallback{true};         //!< false: NoPath once the policy's tree is exhausted
  HybridAStarConfig search_fallback;  //!< the fallback's settings (its vehicle: the policy's)
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("policy", self.policy);
    v.field("max_steps", self.max_steps);
    v.choice("action_mask", self.action_mask, kActionMaskNames);
    v.field("clearance_m", self.clearance_m);
    v.choice("order", self.order, kSearchOrderNames);
    v.field("children", self.children);
    v.field("lattice_children", self.lattice_children);
    v.field("prior_weight", self.prior_weight);
    v.field("value_weight", self.value_weight);
    v.field("pivot_weight", self.pivot_weight);
    v.field("batch", self.batch);
    v.field("xy_resolution_m", self.xy_resolution_m);
    v.field("yaw_resolution_deg", self.yaw_resolution_deg);
    v.object("goal_shot", self.goal_shot);
    v.field("shot_spacing_m", self.shot_spacing_m);
    v.field("exact_shot", self.exact_shot);
    v.field("max_expansions", self.max_expansions);
    v.field("hybrid_fallback", self.hybrid_fallback);
    v.object("search_fallback", self.search_fallback);
  }
  void validate() const;  //!< throws parkbench::Error naming the field and its value
  //! "default"; "clearance": every path 3 cm clear of every obstacle where one exists, for a
  //! plan a tracker drives (docs/trajectory.md, "rl_search"). Throws parkbench::Error on others.
  static RlSearchConfig preset(const std::string& name);
  static std::vector<std::string> preset_names();
};

//! What the last plan() did.
struct RlSearchStats {
  std::size_t expansions{0};           //!< nodes of the policy's tree expanded
  std::size_t nodes{0};                //!< nodes added to it
  std::size_t network_calls{0};        //!< forward passes (one per batch)
  std::size_t shots{0};                //!< goal shots tried
  std::size_t duplicates{0};           //!< children dropped on the duplicate grid
  float root_value{0.0f};              //!< the critic's value at the start
  bool by_shot{false};                 //!< the path ends with a goal shot
  bool by_fallback{false};             //!< Hybrid A* found the path
  std::size_t fallback_expansions{0};  //!< Hybrid A*'s expansions
  //! (x, y) of every node of the tree expanded (PlanResult::expanded adds Hybrid A*'s after).
  std::vector<Point2> expanded;
};

class RlSearch final : public Planner {
public:
  //! Loads `config.policy`; throws parkbench::Error naming the file or the field.
  explicit RlSearch(const RlSearchConfig& config);
  //! From a policy in memory; `config.policy` is ignored.
  RlSearch(const rl::Checkpoint& policy, const RlSearchConfig& config);
  ~RlSearch() override;

  std::string name() const override { return "rl_search"; }
  //! Success: one PathPoint per primitive step (0.08 m apart) from the start, then, after an
  //! exact shot, the Reeds-Shepp curves search_fallback.path_step_m apart; every pose free of
  //! ALL the scenario's obstacles and the last within the goal tolerances (the evaluation's
  //! check, repeated before returning); or Hybrid A*'s path. NoPath when both searches are
  //! exhausted, Timeout past options.time_budget_s, StartInCollision, InvalidInput.
  PlanResult plan(const Scenario& scenario, const PlanOptions& options) override;

  const RlSearchStats& last_stats() const { return stats_; }
  const EnvConfig& env_config() const { return env_config_; }
  const rl::NetworkConfig& network_config() const { return network_->config(); }

private:
  struct Search;  // one plan()'s tree (rl_search.cpp)
  void init(const rl::Checkpoint& policy);
  //! Hybrid A* in the time left, after `why` (the start of its message).
  PlanResult hand_over(const Scenario& scenario, const PlanOptions& options, const std::string& why,
                       std::chrono::steady_clock::time_point t0);

  RlSearchConfig config_;
  EnvConfig env_config_;
  EnvConfig shot_env_config_;  // env_config_ with the shot's margin
  ActionChunkingConfig chunking_;
  ShotPrimitives shot_primitives_;
  std::unique_ptr<rl::PolicyNetwork> network_;
  RlSearchStats stats_;
};

}  // namespace parkbench

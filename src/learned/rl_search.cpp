#include "parkbench/learned/rl_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <queue>
#include <unordered_set>
#include <utility>

#include "chunk_enumeration.hpp"
#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/learned/safety_shield.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/rl/ppo.hpp"
#include "parkbench/rl/ppo_loss.hpp"
#include "parkbench/score/metrics.hpp"
#include "planning_env.hpp"

namespace parkbench {

namespace {

//! Packs a state's duplicate-grid cell: 20 bits each of x and y (the grid repeats every
//! 2^20 cells, 100 km at 0.1 m, far beyond any scene), 10 of heading, 8 of steering, 2 of the
//! motion sign.
std::uint64_t grid_key(const LookaheadState& s, double xy_m, double yaw_rad, double steer_step) {
  auto cell = [](double v, double size, int bits) {
    const auto index = static_cast<std::int64_t>(std::floor(v / size));
    return static_cast<std::uint64_t>(index) & ((std::uint64_t{1} << bits) - 1);
  };
  const VehicleState& v = s.vehicle;
  return cell(v.pose.x, xy_m, 20) | cell(v.pose.y, xy_m, 20) << 20 |
         cell(normalize_angle(v.pose.heading_rad) + kPi, yaw_rad, 10) << 40 |
         cell(v.steer_rad + 0.5 * steer_step, steer_step, 8) << 50 |
         static_cast<std::uint64_t>(s.last_direction + 1) << 58;
}

}  // namespace

//! One plan()'s tree. Nodes are chunk boundaries the search has reached; the open list holds
//! chunks not yet simulated (deferred evaluation: a child costs its simulation only when it is
//! popped, so the many children never popped cost nothing). A node's network output is computed
//! when it is reached, once per batch of nodes.
struct RlSearch::Search {
  struct Node {
    LookaheadState state;
    int parent{-1};
    int depth{0};
    double log_prior{0.0};
    int output{-1};  // index into `logits` / `values` once evaluated
    int pivots{0};   // direction changes from the start
  };
  struct Open {
    double priority;
    std::size_t order;  // insertion order: ties go to the newer entry, so a dive goes on
    int parent;
    double log_prior;
    std::size_t chunk;  // offset of its `heads` actions in `pending`
    int reached{-1};    // the node it reached, once simulated and requeued for its pivots
    int simulated{-1};  // index into `simulations` when the mask's search drove it
  };
  //! A child chunk the mask's search already drove: the pop reads it instead of driving again.
  struct Simulation {
    LookaheadState end;
    Outcome outcome;
    int direction_changes;
  };
  struct Later {  // the open list pops the lowest priority first, of equal ones the newest
    bool operator()(const Open& a, const Open& b) const {
      return a.priority > b.priority || (a.priority == b.priority && a.order < b.order);
    }
  };

  const RlSearch& self;
  const ParkingEnv& env;
  const ParkingEnv& shot_env;
  int heads, choices;
  std::vector<Node> nodes;
  std::vector<int> chunks;   // heads actions per node: the chunk that reached it
  std::vector<int> pending;  // heads actions per open entry
  std::vector<Simulation> simulations;
  std::vector<float> logits;
  std::vector<float> values;
  std::priority_queue<Open, std::vector<Open>, Later> open;
  std::size_t pushed{0};
  std::unordered_set<std::uint64_t> seen;
  rl::ObservationBatch batch;
  rl::ForwardCache cache;
  rl::NetworkOutput output;
  rl::SingleOutput single;
  Observation observation;
  std::vector<std::vector<int>> kids;
  std::vector<SafeChunk> allowed_kids;
  std::vector<int> shot;
  std::vector<float> uniform;
  std::vector<int> uniform_fill;  // heads after the episode ends inside a chunk: not executed
  double yaw_rad, steer_step;

  Search(const RlSearch& s, const ParkingEnv& e, const ParkingEnv& shot_e)
      : self(s),
        env(e),
        shot_env(shot_e),
        heads(s.network_->config().action_heads),
        choices(s.network_->config().action_choices),
        uniform(static_cast<std::size_t>(heads * choices), 0.0f),
        uniform_fill(static_cast<std::size_t>(heads), 0),
        yaw_rad(deg_to_rad(s.config_.yaw_resolution_deg)),
        steer_step(std::max(e.config().vehicle.max_steer_rad / 64.0, 1e-6)) {}

  std::uint64_t key(const LookaheadState& s) const {
    return grid_key(s, self.config_.xy_resolution_m, yaw_rad, steer_step);
  }
  //! Runs the network on the nodes of `ids`: one act() for one node, one batched forward for
  //! several.
  void evaluate(const std::vector<int>& ids, RlSearchStats& stats) {
    if (ids.empty()) return;
    const int width = heads * choices;
    ++stats.network_calls;
    if (ids.size() == 1) {
      Node& n = nodes[static_cast<std::size_t>(ids[0])];
      env.observe(n.state, observation);
      self.network_->act(observation, single);
      n.output = static_cast<int>(values.size());
      logits.insert(logits.end(), single.logits.data(), single.logits.data() + width);
      values.push_back(single.value);
      return;
    }
    batch.resize(self.network_->config(), static_cast<int>(ids.size()));
    for (std::size_t b = 0; b < ids.size(); ++b) {
      env.observe(nodes[static_cast<std::size_t>(ids[b])].state, observation);
      batch.set(static_cast<int>(b), observation);
    }
    self.network_->forward(batch, cache, output);
    for (std::size_t b = 0; b < ids.size(); ++b) {
      Node& n = nodes[static_cast<std::size_t>(ids[b])];
      n.output = static_cast<int>(values.size());
      const float* column = output.logits.data() + static_cast<std::ptrdiff_t>(b) * width;
      logits.insert(logits.end(), column, column + width);
      values.push_back(output.values[static_cast<Eigen::Index>(b)]);
    }
  }
  const float* logits_of(const Node& n) const {
    return logits.data() + static_cast<std::ptrdiff_t>(n.output) * heads * choices;
  }
  //! The primitive steps from the start to node `id`, then `tail`.
  std::vector<int> primitives_to(int id, const std::vector<int>& tail) const {
    std::vector<int> path_nodes;
    for (int i = id; i > 0; i = nodes[static_cast<std::size_t>(i)].parent) path_nodes.push_back(i);
    std::vector<int> out;
    for (auto it = path_nodes.rbegin(); it != path_nodes.rend(); ++it)
      detail::append_primitives(
          self.chunking_, chunks.data() + static_cast<std::ptrdiff_t>(*it) * heads, heads, out);
    out.insert(out.end(), tail.begin(), tail.end());
    return out;
  }
  int add(const LookaheadState& state, int parent, const int* actions, double log_prior) {
    Node n;
    n.state = state;
    n.parent = parent;
    n.depth = parent < 0 ? 0 : nodes[static_cast<std::size_t>(parent)].depth + 1;
    n.log_prior = log_prior;
    nodes.push_back(n);
    chunks.insert(chunks.end(), actions, actions + heads);
    return static_cast<int>(nodes.size()) - 1;
  }
  //! Queues the children of evaluated node `id`: the most probable chunks under its prior, and
  //! with lattice_children each primitive held for the whole chunk.
  void push_children(int id) {
    const RlSearchConfig& c = self.config_;
    const Node& n = nodes[static_cast<std::size_t>(id)];
    const bool uniform_prior = c.prior_weight == 0.0;
    const float* node_logits = logits_of(n);
    const float* prior = uniform_prior ? uniform.data() : node_logits;
    if (c.action_mask == ActionMaskKind::Off) {
      detail::most_probable_chunks(prior, heads, choices, c.children, kids);
    } else {
      // The most probable chunks among those the mask allows: the shield's exact best-first
      // search over allowed prefixes.
      safe_chunks(env, n.state, self.chunking_, prior, heads, choices, ShieldConfig{}, c.children,
                  uniform_fill.data(), allowed_kids, c.action_mask);
      kids.clear();
      for (const SafeChunk& kid : allowed_kids) kids.push_back(kid.actions);
    }
    const std::size_t driven_kids = c.action_mask == ActionMaskKind::Off ? 0 : kids.size();
    if (c.lattice_children)
      for (int primitive = 0; primitive < choices; ++primitive) {
        std::vector<int> hold(static_cast<std::size_t>(heads), primitive);
        if (std::find(kids.begin(), kids.end(), hold) != kids.end()) continue;
        // The exact mask allows what the pop's simulation keeps (no collision, within bounds),
        // so a held primitive is tested only if it is popped: the same tree, without eight
        // chunk simulations per expansion. The look-ahead mask also rejects chunks that end in
        // a dead end, which the pop does not see, so it is tested here.
        if (c.action_mask == ActionMaskKind::Lookahead &&
            !chunk_allowed(env, self.chunking_, n.state, hold.data(), heads, c.action_mask))
          continue;
        kids.push_back(hold);
      }
    if (kids.empty()) return;  // a dead end: nothing is allowed
    // Each child's log-probability relative to the most probable chunk (kids[0]): following
    // the policy costs nothing, each deviation its log-odds against the policy's choice.
    double best = 0.0;
    for (int head = 0; head < heads; ++head) best += node_logits[head * choices + kids[0][head]];
    for (std::size_t k = 0; k < kids.size(); ++k) {
      const std::vector<int>& kid = kids[k];
      double step = 0.0;
      if (!uniform_prior) {
        double sum = 0.0;
        for (int head = 0; head < heads; ++head) sum += node_logits[head * choices + kid[head]];
        step = c.prior_weight * (sum - best);
      }
      const double log_prior = n.log_prior + step;
      double priority = -log_prior + c.pivot_weight * n.pivots;
      if (c.order == SearchOrder::Levin) priority += std::log(n.depth + 2.0);
      if (c.value_weight > 0.0)
        priority -= c.value_weight * values[static_cast<std::size_t>(n.output)];
      int simulated = -1;
      if (k < driven_kids) {
        const SafeChunk& driven = allowed_kids[k];
        simulated = static_cast<int>(simulations.size());
        simulations.push_back({driven.end, driven.outcome, driven.direction_changes});
      }
      open.push({priority, pushed++, id, log_prior, pending.size(), -1, simulated});
      pending.insert(pending.end(), kid.begin(), kid.end());
    }
  }
};

RlSearch::RlSearch(const RlSearchConfig& config) : config_(config) {
  config.validate();
  init(rl::load_checkpoint(config.policy));
}

RlSearch::RlSearch(const rl::Checkpoint& policy, const RlSearchConfig& config) : config_(config) {
  if (config_.policy.empty()) config_.policy = "(in memory)";
  config_.validate();
  init(policy);
}

RlSearch::~RlSearch() = default;

void RlSearch::init(const rl::Checkpoint& policy) {
  env_config_ = detail::planning_env_config(policy, config_.max_steps, config_.action_mask,
                                            config_.clearance_m, "RlSearchConfig");
  chunking_ = policy.chunking;
  network_ = std::make_unique<rl::PolicyNetwork>(rl::deserialize_network(policy.network, "policy"));
  // The fallback drives the policy's car, so that both parts are judged on one vehicle.
  config_.search_fallback.vehicle = env_config_.vehicle;
  if (config_.goal_shot.enabled)
    shot_primitives_ = require_shot_primitives(env_config_.actions, "RlSearchConfig");
  shot_env_config_ = env_config_;
  shot_env_config_.collision.safety_margin_m += config_.goal_shot.margin_m;
}

PlanResult RlSearch::plan(const Scenario& scenario, const PlanOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  stats_ = RlSearchStats{};
  if (const std::string why = invalid_plan_input(scenario, options); !why.empty())
    return plan_failure(PlanStatus::InvalidInput, why, t0);
  auto world = std::make_shared<const World>(scenario, env_config_);
  if (world->checker().collides(scenario.start)) {
    // Within the clearance of an obstacle, but perhaps not touching it: Hybrid A* decides.
    if (config_.clearance_m > 0.0 && config_.hybrid_fallback)
      return hand_over(scenario, options, "the start lies within the clearance", t0);
    return plan_failure(PlanStatus::StartInCollision, "the start pose collides with an obstacle",
                        t0);
  }
  ParkingEnv env(WorldSet{world}, env_config_);
  env.set_max_episode_steps(config_.max_steps);
  ResetOptions reset;
  reset.scenario_index = 0;
  reset.start = scenario.start;
  StepResult step;
  env.reset(0, reset, step);
  std::unique_ptr<ParkingEnv> margin_env;
  if (config_.goal_shot.enabled && config_.goal_shot.margin_m > 0.0) {
    margin_env = std::make_unique<ParkingEnv>(
        WorldSet{std::make_shared<const World>(scenario, shot_env_config_)}, shot_env_config_);
    margin_env->set_max_episode_steps(config_.max_steps);
    margin_env->reset(0, reset, step);
  }

  // Replays `primitives` from the start and keeps the path when it ends on the goal with every
  // pose free of every obstacle (the env's checker: its margin is >= 0, so at least as strict as
  // the evaluation's) and within the goal tolerances.
  PlanResult result;
  score::SuccessCriteria goal;
  goal.position_tol_m = env_config_.goal_position_tol_m;
  goal.heading_tol_rad = env_config_.goal_heading_tol_rad;
  goal.vehicle = env_config_.vehicle;
  // With `curves`, the primitives end on a node and the path goes on along those exact curves.
  auto accept = [&](const std::vector<int>& primitives, const rs::Path* curves = nullptr) {
    env.reset(0, reset, step);
    for (const int primitive : primitives) {
      env.step_unobserved(&primitive, step);
      if (step.terminated || step.truncated) break;
    }
    if (curves ? step.terminated || step.truncated
               : !step.terminated || step.info.outcome != Outcome::Goal)
      return false;
    std::vector<PathPoint> path;
    int direction = 1;
    for (const TrajectoryPoint& p : env.trajectory()) {
      if (p.direction != 0) direction = p.direction;
      path.push_back({p.state.pose, p.state.steer_rad, direction});
    }
    if (curves) append_exact_shot(path, *curves, env_config_.vehicle, config_.search_fallback);
    if (!score::reaches_target(path.back().pose, scenario.target, goal) ||
        score::first_collision(path, world->checker()) != path.size())
      return false;
    result.status = PlanStatus::Success;
    result.path = std::move(path);
    return true;
  };

  Search search(*this, env, margin_env ? *margin_env : env);
  // The goal shot follows Hybrid A*'s schedule: at the start, then after every
  // ceil(d / shot_spacing_m) expansions, d the distance to the target.
  std::size_t next_shot = 0;
  bool found = false;
  auto expand = [&](int id) {
    ++stats_.expansions;
    const LookaheadState& state = search.nodes[static_cast<std::size_t>(id)].state;
    stats_.expanded.push_back({state.vehicle.pose.x, state.vehicle.pose.y});
    if (config_.goal_shot.enabled && stats_.expansions > next_shot) {
      const double d = std::hypot(state.vehicle.pose.x - scenario.target.x,
                                  state.vehicle.pose.y - scenario.target.y);
      if (d <= config_.goal_shot.shot.radius_m) {
        ++stats_.shots;
        next_shot = stats_.expansions +
                    (config_.shot_spacing_m > 0.0
                         ? static_cast<std::size_t>(std::ceil(d / config_.shot_spacing_m))
                         : 0);
        if (config_.exact_shot) {
          const std::optional<rs::Path> curves = exact_goal_shot(
              state, scenario.target, env_config_.vehicle, config_.goal_shot.shot.max_pivots,
              config_.search_fallback, search.shot_env.current_world().checker());
          if (curves && accept(search.primitives_to(id, {}), &*curves)) {
            stats_.by_shot = true;
            found = true;
            return;
          }
        } else if (goal_shot(search.shot_env, state, shot_primitives_, config_.goal_shot.shot,
                             search.shot) &&
                   accept(search.primitives_to(id, search.shot))) {
          stats_.by_shot = true;
          found = true;
          return;
        }
      }
    }
    search.push_children(id);
  };
  if (elapsed() > options.time_budget_s)
    return plan_failure(PlanStatus::Timeout, "time budget exceeded before the search began", t0);
  const std::vector<int> no_chunk(static_cast<std::size_t>(search.heads), 0);  // the root's
  search.add(env.lookahead_state(), -1, no_chunk.data(), 0.0);
  search.seen.insert(search.key(search.nodes[0].state));
  search.evaluate({0}, stats_);
  stats_.root_value = search.values[0];
  expand(0);
  std::vector<int> reached;
  std::vector<int> tail;
  bool timed_out = false;
  while (!found && !search.open.empty() &&
         stats_.expansions < static_cast<std::size_t>(config_.max_expansions)) {
    if (elapsed() > options.time_budget_s) {
      timed_out = true;
      break;
    }
    // Pop entries until `batch` of them reach new states; their network outputs come in one
    // forward pass.
    reached.clear();
    while (!found && !search.open.empty() && static_cast<int>(reached.size()) < config_.batch &&
           stats_.expansions + reached.size() < static_cast<std::size_t>(config_.max_expansions)) {
      const Search::Open entry = search.open.top();
      search.open.pop();
      if (entry.reached >= 0) {  // simulated before, its pivots now in its priority
        reached.push_back(entry.reached);
        continue;
      }
      const int* chunk = search.pending.data() + static_cast<std::ptrdiff_t>(entry.chunk);
      const Search::Node& parent = search.nodes[static_cast<std::size_t>(entry.parent)];
      LookaheadState end = parent.state;
      tail.clear();
      detail::append_primitives(chunking_, chunk, search.heads, tail);
      Outcome outcome = Outcome::Running;
      int changes = 0;
      if (entry.simulated >= 0) {
        const Search::Simulation& driven =
            search.simulations[static_cast<std::size_t>(entry.simulated)];
        end = driven.end;
        outcome = driven.outcome;
        changes = driven.direction_changes;
      } else {
        for (const int primitive : tail) {
          const LookaheadStep step = env.simulate(end, primitive);
          changes += step.direction_change ? 1 : 0;
          if ((outcome = step.outcome) != Outcome::Running) break;
        }
      }
      if (outcome == Outcome::Goal) {
        found = accept(search.primitives_to(entry.parent, tail));
        continue;
      }
      if (outcome != Outcome::Running) continue;  // a crash, or the step limit
      if (!search.seen.insert(search.key(end)).second) {
        ++stats_.duplicates;
        continue;
      }
      const int pivots = parent.pivots + changes;
      const int id = search.add(end, entry.parent, chunk, entry.log_prior);
      search.nodes[static_cast<std::size_t>(id)].pivots = pivots;
      // A direction change costs pivot_weight: the node goes back in the queue at its true
      // priority (deferred evaluation learns its pivots only now).
      if (changes > 0 && config_.pivot_weight > 0.0) {
        Search::Open again = entry;
        again.priority += config_.pivot_weight * changes;
        again.order = search.pushed++;
        again.reached = id;
        search.open.push(again);
        continue;
      }
      reached.push_back(id);
    }
    if (found) break;
    search.evaluate(reached, stats_);
    for (const int id : reached) {
      expand(id);
      if (found) break;
    }
  }
  stats_.nodes = search.nodes.size();
  if (found) {
    result.time_s = elapsed();
    result.message = "the policy's tree, " + std::to_string(stats_.expansions) + " expansions" +
                     (stats_.by_shot ? ", ending with a goal shot" : "");
    result.expanded = stats_.expanded;
    return result;
  }
  const double left = options.time_budget_s - elapsed();
  if (config_.hybrid_fallback && left > 0.0) {
    PlanResult r = hand_over(
        scenario, options,
        "the policy's tree (" + std::to_string(stats_.expansions) + " expansions) held no path",
        t0);
    r.expanded.insert(r.expanded.begin(), stats_.expanded.begin(), stats_.expanded.end());
    return r;
  }
  PlanResult failed =
      timed_out || left <= 0.0
          ? plan_failure(PlanStatus::Timeout, "time budget exceeded", t0)
          : plan_failure(PlanStatus::NoPath,
                         "no path in the policy's tree after " + std::to_string(stats_.expansions) +
                             " expansions" + (search.open.empty() ? " (exhausted)" : ""),
                         t0);
  failed.expanded = stats_.expanded;
  return failed;
}

}  // namespace parkbench

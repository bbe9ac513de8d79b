// Safety shield: its pick equals the brute-force best of all 8^4 chunks, it intervenes only
// where the greedy chunk crashes, and with it an RlPlanner rollout never crashes.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "parkbench/core/rng.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/learned/safety_shield.hpp"
#include "parkbench/rl/ppo_loss.hpp"
#include "test_support.hpp"
#include "untrained_policy.hpp"

using namespace parkbench;

namespace {

constexpr int kHeads = 4;
constexpr int kChoices = 8;

// A tight box around the car (bumpers 0.175 m and 0.275 m from its ends, sides 0.5 m away) and
// the target far away, so that no chunk reaches the goal and many chunks crash.
Scenario boxed_scene() {
  Scenario s;
  s.name = "box";
  s.start = {0.0, 0.0, 0.0};
  s.target = {-30.0, 0.0, 0.0};
  test::add_wall(s, {-1.3, -1.5}, {4.1, -1.5});
  test::add_wall(s, {4.1, -1.5}, {4.1, 1.5});
  test::add_wall(s, {4.1, 1.5}, {-1.3, 1.5});
  test::add_wall(s, {-1.3, 1.5}, {-1.3, -1.5});
  return s;
}

struct Brute {
  bool found{false};
  double score{-std::numeric_limits<double>::infinity()};
  std::array<int, kHeads> chunk{};
};

// Every chunk executed on a copy of the env with step(); the best safe one by the shield's score.
Brute brute_force(const ParkingEnv& env, const float* logits, double pivot_penalty) {
  Brute best;
  std::array<double, kHeads> norm{};
  for (int h = 0; h < kHeads; ++h)
    norm[h] = rl::detail::log_sum_exp(logits + h * kChoices, kChoices);
  for (int code = 0; code < 4096; ++code) {
    std::array<int, kHeads> chunk{code & 7, (code >> 3) & 7, (code >> 6) & 7, (code >> 9) & 7};
    ParkingEnv copy = env;
    StepResult r;
    double score = 0.0;
    bool crashed = false;
    for (int h = 0; h < kHeads; ++h) {
      copy.step(&chunk[h], r);
      score += logits[h * kChoices + chunk[h]] - norm[h] -
               (r.info.direction_change ? pivot_penalty : 0.0);
      if (r.info.outcome == Outcome::Collision || r.info.outcome == Outcome::OutOfBounds)
        crashed = true;
      if (r.terminated || r.truncated) break;
    }
    if (!crashed && score > best.score) best = {true, score, chunk};
  }
  return best;
}

}  // namespace

TEST_CASE("Shield picks the brute-force best safe chunk, and only when the greedy one crashes",
          "[shield]") {
  const Scenario scene = boxed_scene();
  const WorldSet worlds = make_worlds({scene}, EnvConfig{});
  ParkingEnv env(worlds);
  const ActionChunkingConfig chunking;  // h = 4, sequence
  Rng rng(2024);
  int interventions = 0, kept = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // A random safe state in the box: up to 40 random primitives that do not crash, then random
    // logits.
    ResetOptions options;
    env.reset(trial, options);
    StepResult r;
    for (int t = 0; t < 40; ++t) {
      int a = static_cast<int>(rng.below(8));
      LookaheadState probe = env.lookahead_state();
      const Outcome next = env.simulate(probe, a).outcome;
      if (next == Outcome::Collision || next == Outcome::OutOfBounds) continue;
      env.step(&a, r);
    }
    std::vector<float> logits(kHeads * kChoices);
    for (float& z : logits) z = static_cast<float>(rng.uniform(-3.0, 3.0));
    // Make the greedy chunk drive hard forward half of the time, so that it often crashes.
    if (trial % 2 == 0)
      for (int h = 0; h < kHeads; ++h) logits[h * kChoices + 1] = 6.0f;
    std::array<int, kHeads> greedy{};
    rl::greedy_actions(logits.data(), kHeads, kChoices, greedy.data());
    const double penalty = trial % 3 == 0 ? 0.0 : 1.5;
    const Brute best = brute_force(env, logits.data(), penalty);
    std::array<int, kHeads> actions = greedy;
    const bool replaced = shield_chunk(env, chunking, logits.data(), kHeads, kChoices,
                                       {penalty, 1 << 20}, actions.data());
    // Greedy safe <=> the brute-force best safe chunk at penalty 0 could be the greedy one.
    ParkingEnv copy = env;
    bool greedy_crashes = false;
    for (int h = 0; h < kHeads && !greedy_crashes; ++h) {
      copy.step(&greedy[h], r);
      greedy_crashes =
          r.info.outcome == Outcome::Collision || r.info.outcome == Outcome::OutOfBounds;
      if (r.terminated || r.truncated) break;
    }
    INFO("trial " << trial);
    CHECK(replaced == (greedy_crashes && best.found));
    if (replaced) {
      ++interventions;
      CHECK(actions == best.chunk);
    } else {
      ++kept;
      CHECK(actions == greedy);
    }
  }
  CHECK(interventions >= 5);  // the test exercises both branches
  CHECK(kept >= 5);
}

TEST_CASE("Shield: a node budget too small for any safe chunk keeps the greedy one", "[shield]") {
  const Scenario scene = boxed_scene();
  ParkingEnv env(make_worlds({scene}, EnvConfig{}));
  env.reset(0);
  StepResult r;
  std::vector<float> logits(kHeads * kChoices, 0.0f);
  for (int h = 0; h < kHeads; ++h) logits[h * kChoices + 1] = 5.0f;  // straight on
  std::array<int, kHeads> actions{1, 1, 1, 1};
  CHECK_FALSE(shield_chunk(env, {}, logits.data(), kHeads, kChoices, {0.0, 1}, actions.data()));
  CHECK(actions == std::array<int, kHeads>{1, 1, 1, 1});
  CHECK(shield_chunk(env, {}, logits.data(), kHeads, kChoices, {0.0, 4096}, actions.data()));
  LookaheadState s = env.lookahead_state();
  for (int a : actions) {
    const Outcome o = env.simulate(s, a).outcome;
    CHECK(o != Outcome::Collision);
  }
}

TEST_CASE("RlPlanner with the shield never ends in a collision", "[shield][rl_planner]") {
  const auto files = test::json_files(test::bundled_dir());
  REQUIRE(!files.empty());
  int unshielded_crashes = 0;
  for (const auto& file : files) {
    const Scenario s = load_scenario(file);
    const rl::Checkpoint policy = test::untrained_policy(s, 11);
    RlPlannerConfig config;
    config.max_steps = 300;
    config.action_mask = ActionMaskKind::Off;  // the shield's work, without the mask's
    RlPlanner plain(policy, config);
    config.shield.enabled = true;
    RlPlanner shielded(policy, config);
    RlPlannerConfig guarded_config = RlPlannerConfig::preset("shielded");
    guarded_config.max_steps = 300;
    RlPlanner guarded(policy, guarded_config);  // look-ahead and loop guard
    const PlanResult a = plain.plan(s, {});
    const PlanResult b = shielded.plan(s, {});
    const PlanResult c = guarded.plan(s, {});
    const PlanResult c_again = guarded.plan(s, {});  // no state leaks from one plan to the next
    CHECK(c.message.find("collision") == std::string::npos);
    CHECK(c.message.find("out_of_bounds") == std::string::npos);
    REQUIRE(c_again.path.size() == c.path.size());
    CHECK(c_again.path.back().pose.x == c.path.back().pose.x);
    INFO(file << ": " << a.message << " / " << b.message);
    if (a.message.find("collision") != std::string::npos ||
        a.message.find("out_of_bounds") != std::string::npos)
      ++unshielded_crashes;
    CHECK(b.message.find("collision") == std::string::npos);
    CHECK(b.message.find("out_of_bounds") == std::string::npos);
    CHECK((plain.shield_interventions() == 0));
    if (a.message.find("collision") != std::string::npos)
      CHECK(shielded.shield_interventions() > 0);
  }
  CHECK(unshielded_crashes > 0);  // without the shield the untrained policy does crash
}

TEST_CASE("Shield config is validated", "[shield][config]") {
  RlPlannerConfig c;
  c.policy = "p.pbck";
  c.shield.search.pivot_penalty = -1.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("RlShieldConfig.pivot_penalty"));
  c.shield.search.pivot_penalty = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("RlShieldConfig.pivot_penalty"));
  c.shield.search.pivot_penalty = 0.0;
  c.shield.search.max_nodes = 0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("RlShieldConfig.max_nodes"));
}

TEST_CASE(
    "RL presets: greedy is the masked policy, unmasked the paper's planner, the others add "
    "test-time aids",
    "[shield][config]") {
  const RlPlannerConfig greedy = RlPlannerConfig::preset("greedy");
  CHECK(greedy.action_mask == ActionMaskKind::Exact);
  const RlPlannerConfig unmasked = RlPlannerConfig::preset("unmasked");
  CHECK(unmasked.action_mask == ActionMaskKind::Off);
  CHECK_FALSE(unmasked.shield.enabled);
  CHECK_FALSE(greedy.shield.enabled);
  CHECK_FALSE(greedy.goal_shot.enabled);
  CHECK(greedy.retry.rollouts == 1);
  const RlPlannerConfig shielded = RlPlannerConfig::preset("shielded");
  CHECK(shielded.shield.enabled);
  CHECK(shielded.shield.lookahead == 1);
  CHECK(shielded.shield.avoid_revisits);
  CHECK_FALSE(shielded.goal_shot.enabled);
  const RlPlannerConfig shot = RlPlannerConfig::preset("shielded_shot");
  CHECK(shot.shield.enabled);
  CHECK(shot.shield.lookahead == 0);
  CHECK(shot.goal_shot.enabled);
  CHECK(shot.retry.rollouts == 1);
  const RlPlannerConfig retry = RlPlannerConfig::preset("retry");
  CHECK(retry.shield.enabled);
  CHECK(retry.goal_shot.enabled);
  CHECK(retry.retry.rollouts == 8);
  CHECK(retry.retry.temperature == 0.5);
  CHECK(retry.retry.selection == RolloutSelection::BestIfGreedyFails);
  CHECK(retry.retry.stop_greedy_loops);
  CHECK_FALSE(shot.retry.stop_greedy_loops);
  for (const char* name : {"shielded", "shielded_shot", "retry"})
    CHECK(RlPlannerConfig::preset(name).action_mask == ActionMaskKind::Off);
  CHECK(RlPlannerConfig::preset_names() == std::vector<std::string>{"greedy", "unmasked",
                                                                    "shielded", "shielded_shot",
                                                                    "retry", "clearance"});
  CHECK(RlPlannerConfig::preset("clearance").clearance_m == 0.03);
  CHECK(RlPlannerConfig::preset("clearance").action_mask == ActionMaskKind::Exact);
  REQUIRE_THROWS_WITH(
      RlPlannerConfig::preset("bogus"),
      Catch::Contains("known: greedy, unmasked, shielded, shielded_shot, retry, clearance"));
}

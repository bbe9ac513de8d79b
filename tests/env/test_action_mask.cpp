// Action masks: the mask is what the evaluator's checker says of each simulated primitive, chunk
// heads are masked in the state the earlier heads reach, a state with nothing allowed ends the
// episode as Stuck (at the start and after a step), the look-ahead kind masks dead ends, the
// mask features extend the ego vector, and old checkpoints' configs mean "off".
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/action_mask.hpp"
#include "parkbench/env/parking_env.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {

//! Car at the origin facing +x, target 10 m behind, a wall `gap_m` ahead of the front bumper
//! (3.925 m ahead of the rear axle) and another 1.5 m to the left.
Scenario mask_walled_scene(double gap_m) {
  Scenario s;
  s.name = "walled";
  s.start = {0.0, 0.0, 0.0};
  s.target = {-10.0, 0.0, 0.0};
  const double x = VehicleParams{}.front_overhang + gap_m;
  test::add_wall(s, {x, -6.0}, {x, 6.0});
  test::add_wall(s, {-12.0, 2.5}, {x, 2.5});
  return s;
}

//! Only forward primitives (the pre-steer ones also drive): a car against a wall has no way on.
EnvConfig mask_forward_only() {
  EnvConfig c;
  for (std::size_t j = 0; j < kNumPrimitives; ++j)
    c.actions.primitives[j] = {j % 3 == 0 ? -8.0 : (j % 3 == 1 ? 0.0 : 8.0), 0.8, "forward"};
  return c;
}

ParkingEnv mask_test_env(const Scenario& s, const EnvConfig& config) {
  return ParkingEnv(make_worlds({s}, config), config);
}

//! The evaluator's verdict on primitive j from `state`: the step's pose checked with a
//! CollisionChecker of the whole scene (the evaluation's class) and the env's bounds.
bool mask_evaluator_allows(const ParkingEnv& env, const VehicleState& state, int j) {
  const Scenario& scene = env.current_world().scenario();
  const CollisionChecker checker(scene, env.config().vehicle, env.config().collision);
  const VehicleState next = bicycle_step(
      state, env.config().actions.control(static_cast<std::size_t>(j)), env.config().vehicle);
  return !checker.collides(next.pose) &&
         env.current_world().bounds().contains({next.pose.x, next.pose.y});
}

}  // namespace

TEST_CASE("Action mask: names, and off allows everything", "[env][action_mask]") {
  CHECK(std::string(to_string(ActionMaskKind::Off)) == "off");
  CHECK(std::string(to_string(ActionMaskKind::Exact)) == "exact");
  CHECK(std::string(to_string(ActionMaskKind::Lookahead)) == "lookahead");
  CHECK(std::string(to_string(Outcome::Stuck)) == "stuck");
  CHECK(count_allowed(kAllPrimitives) == 8);
  CHECK(EnvConfig{}.action_mask == ActionMaskKind::Exact);

  EnvConfig off;
  off.action_mask = ActionMaskKind::Off;
  ParkingEnv env = mask_test_env(mask_walled_scene(0.02), off);
  env.reset(0);
  CHECK_FALSE(env.masks_actions());
  std::uint8_t row[8];
  CHECK(env.action_mask(nullptr, 0, row) == 8);
  for (std::uint8_t b : row) CHECK(b == 1);
}

TEST_CASE("Action mask: agrees with the evaluator's check of each primitive",
          "[env][action_mask]") {
  ParkingEnv env = mask_test_env(mask_walled_scene(0.05), EnvConfig{});
  env.reset(0);
  // Forward into the wall is masked, reverse and pre-steer are not.
  const PrimitiveMask at_start = env.current_mask();
  CHECK_FALSE(allows(at_start, 1));
  CHECK(allows(at_start, 4));
  CHECK(allows(at_start, 6));
  Rng rng(7);
  int disagreements = 0, masked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    LookaheadState s;
    s.vehicle.pose = {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.5), rng.uniform(-0.6, 0.6)};
    s.vehicle.steer_rad = rng.uniform(-1.0, 1.0) * env.config().vehicle.max_steer_rad;
    const PrimitiveMask mask = allowed_primitives(env, s, ActionMaskKind::Exact);
    for (int j = 0; j < 8; ++j) {
      disagreements += allows(mask, j) != mask_evaluator_allows(env, s.vehicle, j) ? 1 : 0;
      masked += allows(mask, j) ? 0 : 1;
    }
  }
  CHECK(disagreements == 0);
  CHECK(masked > 100);  // the states reach into the walls, so the test can fail
}

TEST_CASE("Action mask: a start with nothing allowed ends the episode as stuck",
          "[env][action_mask][stuck]") {
  ParkingEnv env = mask_test_env(mask_walled_scene(0.05), mask_forward_only());
  StepResult r = env.reset(0);
  CHECK(env.current_mask() == 0);
  std::uint8_t row[8];
  CHECK(env.action_mask(nullptr, 0, row) == 0);
  r = env.step(1);
  CHECK(r.terminated);
  CHECK_FALSE(r.truncated);
  CHECK(r.info.outcome == Outcome::Stuck);
  CHECK(r.info.path_length_m == 0.0);
  CHECK(env.state().pose.x == 0.0);
  CHECK(r.reward == Approx(env.config().reward.time + env.config().reward.collision));
  for (float f : r.observation.ego) CHECK(std::isfinite(f));
  // The episode is over: step() replays its end.
  const StepResult again = env.step(2);
  CHECK(again.info.outcome == Outcome::Stuck);
}

TEST_CASE("Action mask: a step into a dead end ends the episode as stuck",
          "[env][action_mask][stuck]") {
  // 0.1 m ahead: one 0.08 m step fits, then no forward primitive does.
  ParkingEnv env = mask_test_env(mask_walled_scene(0.1), mask_forward_only());
  env.reset(0);
  REQUIRE(allows(env.current_mask(), 1));
  const StepResult r = env.step(1);
  CHECK(r.terminated);
  CHECK(r.info.outcome == Outcome::Stuck);
  CHECK(r.info.steps == 1);
  CHECK(env.state().pose.x == Approx(0.08));
  CHECK(r.reward == Approx(env.config().reward.time + env.config().reward.collision));

  // Unmasked, the same step runs on and the next one collides.
  EnvConfig off = mask_forward_only();
  off.action_mask = ActionMaskKind::Off;
  ParkingEnv plain = mask_test_env(mask_walled_scene(0.1), off);
  plain.reset(0);
  CHECK(plain.step(1).info.outcome == Outcome::Running);
  CHECK(plain.step(1).info.outcome == Outcome::Collision);
}

TEST_CASE("Action mask: chunk heads are masked in the state the earlier heads reach",
          "[env][action_mask][chunking]") {
  // 0.1 m ahead: head 0 may go forward, but after it head 1 may not.
  ActionChunking env(
      std::make_unique<ParkingEnv>(mask_test_env(mask_walled_scene(0.1), EnvConfig{})));
  env.reset(0);
  REQUIRE(env.masks_actions());
  std::uint8_t row[8];
  const int straight[3] = {1, 1, 1};
  env.action_mask(straight, 0, row);
  CHECK(row[1] == 1);
  env.action_mask(straight, 1, row);
  CHECK(row[1] == 0);
  CHECK(row[4] == 1);  // reversing is fine
  const int back[3] = {4, 4, 4};
  env.action_mask(back, 1, row);
  CHECK(row[1] == 1);

  // choose_masked_action: head by head, each choice from its own row.
  int action[4];
  std::uint8_t masks[32];
  std::vector<int> heads_asked;
  const int chosen = env.choose_masked_action(
      [&](int head, const std::uint8_t* mask) {
        heads_asked.push_back(head);
        return mask[1] ? 1 : 4;  // forward while it is allowed
      },
      0, action, masks);
  CHECK(chosen == 4);
  CHECK(heads_asked == std::vector<int>{0, 1, 2, 3});
  CHECK(action[0] == 1);
  CHECK(action[1] == 4);
  CHECK(masks[8 + 1] == 0);
  // Each row equals action_mask with the chosen prefix.
  for (int head = 0; head < 4; ++head) {
    env.action_mask(action, head, row);
    for (int j = 0; j < 8; ++j) CHECK(masks[head * 8 + j] == row[j]);
  }
  StepResult r;
  env.step(action, r);
  CHECK(r.info.outcome == Outcome::Running);
}

TEST_CASE("Action mask: heads after the episode would end have nothing allowed",
          "[env][action_mask][chunking][stuck]") {
  ActionChunking env(
      std::make_unique<ParkingEnv>(mask_test_env(mask_walled_scene(0.1), mask_forward_only())));
  env.reset(0);
  int action[4];
  std::uint8_t masks[32];
  int calls = 0;
  const int chosen = env.choose_masked_action(
      [&](int, const std::uint8_t*) {
        ++calls;
        return 1;
      },
      7, action, masks);
  // Head 0 drives into the dead end; the env ends there, so heads 1-3 are not the policy's.
  CHECK(chosen == 1);
  CHECK(calls == 1);
  CHECK(action[1] == 7);
  for (int j = 8; j < 32; ++j) CHECK(masks[j] == 0);
  StepResult r;
  env.step(action, r);
  CHECK(r.info.outcome == Outcome::Stuck);
  CHECK(r.info.primitive_steps == 1);
}

TEST_CASE("Action mask: repeat chunking masks a choice any of whose steps is masked",
          "[env][action_mask][chunking]") {
  ActionChunkingConfig repeat;
  repeat.mode = ChunkMode::Repeat;
  // 0.2 m ahead: one 0.08 m step fits, four do not.
  ActionChunking env(
      std::make_unique<ParkingEnv>(mask_test_env(mask_walled_scene(0.2), EnvConfig{})), repeat);
  env.reset(0);
  std::uint8_t row[8];
  env.action_mask(nullptr, 0, row);
  CHECK(row[1] == 0);
  CHECK(row[4] == 1);
  auto& inner = static_cast<ParkingEnv&>(env.inner());
  CHECK(allows(inner.current_mask(), 1));
}

TEST_CASE("Action mask: look-ahead also masks a step into a dead end", "[env][action_mask]") {
  EnvConfig exact = mask_forward_only();
  EnvConfig lookahead = mask_forward_only();
  lookahead.action_mask = ActionMaskKind::Lookahead;
  ParkingEnv e = mask_test_env(mask_walled_scene(0.1), exact);
  ParkingEnv l = mask_test_env(mask_walled_scene(0.1), lookahead);
  e.reset(0);
  l.reset(0);
  CHECK(allows(e.current_mask(), 1));
  CHECK_FALSE(allows(l.current_mask(), 1));  // its successor is a dead end
  // Look-ahead is at least as strict as exact everywhere.
  Rng rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    LookaheadState s;
    s.vehicle.pose = {rng.uniform(-1.0, 0.3), rng.uniform(-1.0, 1.0), rng.uniform(-0.5, 0.5)};
    const PrimitiveMask a = allowed_primitives(e, s, ActionMaskKind::Exact);
    const PrimitiveMask b = allowed_primitives(l, s, ActionMaskKind::Lookahead);
    CHECK((b & ~a) == 0);
  }
  // A successor that ends the episode needs no way on: near the step limit nothing is a dead end.
  l.set_max_episode_steps(1);
  l.reset(0);
  CHECK(allows(l.current_mask(), 1));
}

TEST_CASE("Action mask: the mask features extend the ego observation", "[env][action_mask]") {
  EnvConfig c;
  c.observation.action_mask_features = true;
  ParkingEnv env = mask_test_env(mask_walled_scene(0.05), c);
  CHECK(env.observation_space().ego_dim == 14);
  const StepResult r = env.reset(0);
  REQUIRE(r.observation.ego.size() == 14);
  const PrimitiveMask mask = env.current_mask();
  for (int j = 0; j < 8; ++j) CHECK(r.observation.ego[6 + j] == (allows(mask, j) ? 1.0f : 0.0f));
  // The look-ahead observation computes the mask of its own state.
  Observation o;
  env.observe(env.lookahead_state(), o);
  CHECK(o.ego == r.observation.ego);

  EnvConfig bad = c;
  bad.action_mask = ActionMaskKind::Off;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("action_mask_features"));
}

TEST_CASE("Action mask: a masked env steps as an unmasked one until it is stuck",
          "[env][action_mask]") {
  // The mask only adds the Stuck ending: every other result is the same, bit for bit.
  EnvConfig off;
  off.action_mask = ActionMaskKind::Off;
  ParkingEnv masked = mask_test_env(mask_walled_scene(1.0), EnvConfig{});
  ParkingEnv plain = mask_test_env(mask_walled_scene(1.0), off);
  StepResult a = masked.reset(4), b = plain.reset(4);
  Rng rng(11);
  for (int k = 0; k < 200 && !a.terminated; ++k) {
    const int primitive = static_cast<int>(rng.below(8));
    a = masked.step(primitive);
    b = plain.step(primitive);
    CHECK(a.reward == b.reward);
    CHECK(a.info.outcome == b.info.outcome);
    CHECK(a.observation.ego == b.observation.ego);
  }
}

TEST_CASE("Action mask: choose_masked_chunk from a state is the env's own choice there",
          "[env][action_mask][chunking]") {
  for (const ChunkMode mode : {ChunkMode::Sequence, ChunkMode::Repeat}) {
    ActionChunkingConfig chunking;
    chunking.mode = mode;
    ActionChunking env(
        std::make_unique<ParkingEnv>(mask_test_env(mask_walled_scene(0.3), EnvConfig{})), chunking);
    const auto& inner = static_cast<const ParkingEnv&>(env.inner());
    StepResult r = env.reset(0);
    Rng rng(5);
    for (int decision = 0; decision < 30 && !r.terminated && !r.truncated; ++decision) {
      // The same uniforms for both: pick the k-th allowed choice.
      const std::uint64_t draw = rng.next_u64();
      auto pick = [&](int head, const std::uint8_t* mask) {
        int allowed = 0;
        for (int j = 0; j < 8; ++j) allowed += mask[j];
        int k = static_cast<int>((draw >> (8 * head)) % static_cast<std::uint64_t>(allowed));
        for (int j = 0; j < 8; ++j)
          if (mask[j] && k-- == 0) return j;
        return -1;
      };
      int a[4], b[4];
      std::uint8_t ma[32], mb[32];
      const int na = env.choose_masked_action(pick, 0, a, ma);
      const int nb = choose_masked_chunk(inner, chunking, inner.lookahead_state(), pick, 0, b, mb);
      const int heads = env.action_space().heads;
      REQUIRE(na == nb);
      for (int k = 0; k < heads; ++k) CHECK(a[k] == b[k]);
      for (int j = 0; j < heads * 8; ++j) CHECK(ma[j] == mb[j]);
      env.step(a, r);
      CHECK(r.info.outcome != Outcome::Collision);
      CHECK(r.info.outcome != Outcome::OutOfBounds);
    }
  }
}

// ParkingEnv: Eq. (2) rewards on hand-built scenes, determinism, no-op after termination, and
// that the hot path does not allocate (the observation: test_observation.cpp).
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "allocation_counter.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {

constexpr double kDs = 0.08;  // 0.8 m/s * 0.1 s

//! Car at the origin facing +x, target 10 m ahead, a far wall so the bounds are roomy.
Scenario open_scene() {
  Scenario s;
  s.name = "open";
  s.start = {0.0, 0.0, 0.0};
  s.target = {10.0, 0.0, 0.0};
  test::add_wall(s, {-2.0, 8.0}, {12.0, 8.0});
  return s;
}

ParkingEnv make_env(const Scenario& s, const EnvConfig& config = {}) {
  return ParkingEnv(make_worlds({s}, config), config);
}

bool same(const StepResult& a, const StepResult& b) {
  return a.observation.ego == b.observation.ego && a.observation.points == b.observation.points &&
         a.observation.mask == b.observation.mask && a.reward == b.reward &&
         a.terminated == b.terminated && a.truncated == b.truncated &&
         a.info.outcome == b.info.outcome && a.info.steps == b.info.steps &&
         a.info.direction_change == b.info.direction_change && a.info.idle == b.info.idle &&
         a.info.path_length_m == b.info.path_length_m && a.info.pivots == b.info.pivots &&
         a.info.position_error_m == b.info.position_error_m &&
         a.info.heading_error_rad == b.info.heading_error_rad &&
         a.info.scenario_index == b.info.scenario_index;
}

}  // namespace

TEST_CASE("Spaces and outcome names", "[env]") {
  ParkingEnv env = make_env(open_scene());
  const ObservationSpace space = env.observation_space();
  CHECK(space.ego_dim == 6);
  CHECK(space.max_points == 64);
  CHECK(space.point_dim == 2);
  CHECK(space.low == -1.0f);
  CHECK(space.high == 1.0f);
  CHECK(env.action_space().heads == 1);
  CHECK(env.action_space().choices == 8);
  const StepResult r = env.reset(0);
  CHECK(r.observation.ego.size() == 6);
  CHECK(r.observation.points.size() == 128);
  CHECK(r.observation.mask.size() == 64);
  CHECK(r.reward == 0.0);
  CHECK(r.info.outcome == Outcome::Running);
  CHECK(std::string(to_string(Outcome::OutOfBounds)) == "out_of_bounds");
  CHECK(std::string(to_string(Outcome::Goal)) == "goal");
}

TEST_CASE("Reward: time penalty and collision with a wall behind the car", "[env][reward]") {
  Scenario s = open_scene();
  test::add_wall(s, {-1.06, -2.0},
                 {-1.06, 2.0});  // rear bumper at -1.025: one reverse step hits it
  ParkingEnv env = make_env(s);
  env.reset(1);
  const StepResult fwd = env.step(1);
  CHECK(fwd.reward == Approx(-0.01));
  CHECK_FALSE(fwd.terminated);
  env.reset(1);
  const StepResult hit = env.step(4);
  CHECK(hit.terminated);
  CHECK_FALSE(hit.truncated);
  CHECK(hit.info.outcome == Outcome::Collision);
  CHECK(hit.reward == Approx(-3.0 - 0.01));
}

TEST_CASE("Reward: goal within tolerance", "[env][reward]") {
  Scenario s = open_scene();
  s.start = {9.75, 0.0, 0.0};  // 0.25 m short; one forward step brings it to 0.17 m
  ParkingEnv env = make_env(s);
  const StepResult r0 = env.reset(0);
  CHECK(r0.info.position_error_m == Approx(0.25));
  const StepResult r = env.step(1);
  CHECK(r.terminated);
  CHECK(r.info.outcome == Outcome::Goal);
  CHECK(r.reward == Approx(3.0 - 0.01));
  CHECK(r.info.position_error_m == Approx(0.17));
}

TEST_CASE("Goal tolerance edges: 0.19 vs 0.21 m, 2.9 vs 3.1 deg", "[env][reward]") {
  const Scenario s = open_scene();
  ParkingEnv env = make_env(s);
  // Pre-steer (action 7) moves nothing, so the step is judged at the start pose itself.
  auto outcome_at = [&](Pose start) {
    ResetOptions options;
    options.start = start;
    env.reset(0, options);
    return env.step(7).info.outcome;
  };
  CHECK(outcome_at({10.0, 0.19, 0.0}) == Outcome::Goal);
  CHECK(outcome_at({10.0, 0.21, 0.0}) == Outcome::Running);
  CHECK(outcome_at({10.0, 0.0, deg_to_rad(2.9)}) == Outcome::Goal);
  CHECK(outcome_at({10.0, 0.0, deg_to_rad(-2.9)}) == Outcome::Goal);
  CHECK(outcome_at({10.0, 0.0, deg_to_rad(3.1)}) == Outcome::Running);
  // Position is judged at the geometric centre: a rear axle 0.19 m off diagonally still counts.
  CHECK(outcome_at({10.0 - 0.19 / std::sqrt(2.0), 0.19 / std::sqrt(2.0), 0.0}) == Outcome::Goal);
}

TEST_CASE("Reward: idle when pre-steering at the limit", "[env][reward]") {
  ParkingEnv env = make_env(open_scene());
  ResetOptions options;
  options.start_steer_rad = env.config().vehicle.max_steer_rad;
  env.reset(0, options);
  const StepResult r = env.step(7);
  CHECK(r.info.idle);
  CHECK(r.reward == Approx(-0.2 - 0.01));
  CHECK(r.observation.ego[4] == 1.0f);
  const StepResult away = env.step(6);  // steering back off the limit is not idle
  CHECK_FALSE(away.info.idle);
  CHECK(away.reward == Approx(-0.01));
}

TEST_CASE("Reward: direction changes, pivots, path length and trajectory", "[env][reward]") {
  ParkingEnv env = make_env(open_scene());
  env.reset(0);
  CHECK(env.step(1).reward == Approx(-0.01));
  const StepResult rev = env.step(4);
  CHECK(rev.info.direction_change);
  CHECK(rev.reward == Approx(-0.02));
  CHECK(rev.info.pivots == 1);
  CHECK(rev.observation.ego[5] == -1.0f);
  const StepResult steer = env.step(7);  // no motion: the gear stays reverse
  CHECK_FALSE(steer.info.direction_change);
  CHECK(steer.observation.ego[5] == -1.0f);
  CHECK_FALSE(env.step(5).info.direction_change);
  const StepResult fwd = env.step(2);
  CHECK(fwd.info.direction_change);
  CHECK(fwd.info.pivots == 2);
  CHECK(fwd.info.steps == 5);
  CHECK(fwd.info.path_length_m == Approx(4 * kDs));
  const auto& traj = env.trajectory();
  REQUIRE(traj.size() == 6);
  CHECK(traj[0].state.pose.x == 0.0);
  CHECK(traj[0].direction == 0);
  CHECK(traj[1].direction == 1);
  CHECK(traj[2].direction == -1);
  CHECK(traj[3].direction == 0);
  CHECK(traj[4].direction == -1);
  CHECK(traj[5].direction == 1);
  CHECK(traj[1].state.pose.x == Approx(kDs));
  CHECK(traj[5].state.pose.x == env.state().pose.x);
  env.reset(0);
  CHECK(env.trajectory().size() == 1);
}

TEST_CASE("Out of bounds when driving straight away", "[env][reward]") {
  // Bounds: x in [-2 - 3, 12 + 3]; reversing from x = 0 leaves at step 63 (x = -5.04).
  ParkingEnv env = make_env(open_scene());
  env.reset(0);
  StepResult r;
  int steps = 0;
  do {
    r = env.step(4);
    ++steps;
  } while (!r.terminated && steps < 200);
  CHECK(steps == 63);
  CHECK(r.info.outcome == Outcome::OutOfBounds);
  CHECK(r.reward == Approx(-3.0 - 0.01));
  CHECK(env.state().pose.x < env.current_world().bounds().min_x);
}

TEST_CASE("charge_remaining_time: an early crash costs what running out of time would",
          "[env][reward]") {
  EnvConfig config;
  config.reward.charge_remaining_time = true;
  config.max_episode_steps = 400;
  Scenario s = open_scene();
  test::add_wall(s, {-1.06, -2.0}, {-1.06, 2.0});
  ParkingEnv env = make_env(s, config);
  env.reset(1);
  CHECK(env.step(1).reward == Approx(-0.01));  // ordinary steps unchanged
  env.reset(1);
  const StepResult hit = env.step(4);  // crash at step 1: 399 steps left
  CHECK(hit.info.outcome == Outcome::Collision);
  CHECK(hit.reward == Approx(-3.0 - 0.01 - 0.01 * 399));
  // Out of bounds at step 63 of 400, in the open scene.
  ParkingEnv open = make_env(open_scene(), config);
  open.reset(0);
  StepResult r;
  do r = open.step(4);
  while (!r.terminated);
  CHECK(r.info.outcome == Outcome::OutOfBounds);
  CHECK(r.reward == Approx(-3.0 - 0.01 - 0.01 * (400 - 63)));
  // The goal and truncation are not charged.
  config.max_episode_steps = 3;
  ParkingEnv short_env = make_env(open_scene(), config);
  short_env.reset(0);
  short_env.step(1);
  short_env.step(1);
  CHECK(short_env.step(1).reward == Approx(-0.01));
}

TEST_CASE("Truncation at max_episode_steps", "[env][reward]") {
  EnvConfig config;
  config.max_episode_steps = 5;
  ParkingEnv env = make_env(open_scene(), config);
  env.reset(0);
  for (int i = 0; i < 4; ++i) REQUIRE_FALSE(env.step(i % 2 ? 6 : 7).truncated);
  const StepResult r = env.step(7);
  CHECK(r.truncated);
  CHECK_FALSE(r.terminated);
  CHECK(r.info.outcome == Outcome::Truncated);
  CHECK(r.reward == Approx(-0.01));
  env.set_max_episode_steps(2);
  env.reset(0);
  env.step(1);
  CHECK(env.step(1).truncated);
  CHECK_THROWS_WITH(env.set_max_episode_steps(0), Catch::Contains("max_episode_steps = 0"));
}

TEST_CASE("After termination step() is a no-op returning the terminal result", "[env]") {
  Scenario s = open_scene();
  test::add_wall(s, {-1.06, -2.0}, {-1.06, 2.0});
  ParkingEnv env = make_env(s);
  env.reset(0);
  const StepResult hit = env.step(4);
  REQUIRE(hit.terminated);
  const VehicleState state = env.state();
  for (int a : {1, 4, 7, -3, 99}) {
    const StepResult again = env.step(a);
    CHECK(same(again, hit));
    CHECK(env.state().pose.x == state.pose.x);
    CHECK(env.trajectory().size() == 2);
  }
  CHECK_FALSE(env.reset(0).terminated);
  CHECK(env.step(1).info.steps == 1);
}

TEST_CASE("Out-of-range actions are clamped", "[env]") {
  ParkingEnv a = make_env(open_scene()), b = make_env(open_scene());
  a.reset(0);
  b.reset(0);
  CHECK(same(a.step(-5), b.step(0)));
  CHECK(same(a.step(42), b.step(7)));
}

TEST_CASE("Bundled scenarios: clear logged start, the target pose counts as the goal",
          "[env][data]") {
  const auto files = test::json_files(test::bundled_dir());
  if (files.empty()) {
    WARN("no bundled scenarios at " << test::bundled_dir() << "; skipped");
    return;
  }
  for (const auto& file : files) {
    INFO(file);
    ParkingEnv env(make_worlds({load_scenario(file)}, EnvConfig{}));
    const StepResult r = env.reset(0);
    CHECK_FALSE(env.current_world().checker().collides(env.state().pose));
    CHECK(env.current_world().bounds().contains({env.state().pose.x, env.state().pose.y}));
    CHECK(r.observation.mask[0] == 1.0f);
    ResetOptions at_target;
    at_target.start = env.current_world().scenario().target;
    env.reset(0, at_target);
    CHECK(env.step(7).info.outcome == Outcome::Goal);
  }
}

TEST_CASE("Determinism: same seed, same episodes, bit for bit", "[env][determinism]") {
  const std::uint64_t seed = 31337;
  INFO("seed " << seed);
  std::vector<Scenario> scenes{open_scene(), open_scene()};
  scenes[1].start = {2.0, 1.0, 0.3};
  test::add_wall(scenes[1], {8.0, -3.0}, {8.0, 3.0});
  EnvConfig config;
  config.max_episode_steps = 300;  // several episodes, some of them truncated
  const WorldSet worlds = make_worlds(scenes, config);
  auto sampler = [](const World& world, int, Rng& rng) {
    VehicleState st;
    st.pose = world.scenario().start;
    st.pose.x += rng.uniform(-0.5, 0.5);
    st.pose.heading_rad += rng.uniform(-0.2, 0.2);
    return st;
  };
  ParkingEnv a(worlds, config), b(worlds, config);
  a.set_start_sampler(sampler);
  b.set_start_sampler(sampler);
  Rng ra(seed), rb(seed);
  StepResult oa, ob;
  a.reset(seed, {}, oa);
  b.reset(seed, {}, ob);
  int episodes = 0;
  for (int t = 0; t < 3000; ++t) {
    REQUIRE(same(oa, ob));
    int xa = static_cast<int>(ra.below(8)), xb = static_cast<int>(rb.below(8));
    a.step(&xa, oa);
    b.step(&xb, ob);
    if (oa.terminated || oa.truncated) {
      REQUIRE(same(oa, ob));
      REQUIRE(a.trajectory().size() == b.trajectory().size());
      a.reset(std::nullopt, {}, oa);
      b.reset(std::nullopt, {}, ob);
      ++episodes;
    }
  }
  CHECK(episodes > 3);
  // A fresh env reseeded with the same seed replays the first episode's start.
  ParkingEnv c(worlds);
  c.set_start_sampler(sampler);
  ParkingEnv d(worlds);
  d.set_start_sampler(sampler);
  CHECK(same(c.reset(seed), d.reset(seed)));
  CHECK(c.state().pose.x == d.state().pose.x);
}

TEST_CASE("step() does not allocate", "[env][alloc]") {
  Scenario s = open_scene();
  test::add_wall(s, {6.0, -3.0}, {6.0, 3.0});
  ParkingEnv env = make_env(s);
  StepResult out;
  env.reset(5, {}, out);
  Rng rng(5);
  long allocations = 0;
  bool moved = false;
  for (int t = 0; t < 2000; ++t) {
    int a = static_cast<int>(rng.below(8));
    const float* ego = out.observation.ego.data();
    const float* points = out.observation.points.data();
    const float* mask = out.observation.mask.data();
    const TrajectoryPoint* traj = env.trajectory().data();
    const long before = g_allocations.load();
    env.step(&a, out);
    allocations += g_allocations.load() - before;
    moved = moved || ego != out.observation.ego.data() || points != out.observation.points.data() ||
            mask != out.observation.mask.data() || traj != env.trajectory().data();
    if (out.terminated || out.truncated) env.reset(std::nullopt, {}, out);
  }
  CHECK(allocations == 0);
  CHECK_FALSE(moved);
  if (!PARKBENCH_COUNT_ALLOCATIONS) WARN("allocation counting is off under AddressSanitizer");
}

TEST_CASE("Config validation and reset errors name the field and value", "[env][config]") {
  EnvConfig c;
  c.reward.goal = std::nan("");
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("RewardConfig.goal = nan"));
  c = {};
  c.observation.max_points = 0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("ObservationConfig.max_points = 0"));
  c = {};
  c.observation.sensing_range_m = -1.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("ObservationConfig.sensing_range_m = -1"));
  c = {};
  c.goal_position_tol_m = 0.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("EnvConfig.goal_position_tol_m = 0"));
  c = {};
  c.goal_heading_tol_rad = 4.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("EnvConfig.goal_heading_tol_rad = 4"));
  c = {};
  c.max_episode_steps = 0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("EnvConfig.max_episode_steps = 0"));
  c = {};
  c.bounds_margin_m = -2.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("EnvConfig.bounds_margin_m = -2"));
  c = {};
  c.collision.cell_size_m = 0.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("CollisionConfig.cell_size_m = 0"));
  c = {};
  c.vehicle.wheelbase = -1.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("VehicleParams.wheelbase"));
  CHECK_THROWS_WITH(ParkingEnv(make_worlds({open_scene()}, EnvConfig{}), c),
                    Catch::Contains("wheelbase"));
  CHECK_NOTHROW(EnvConfig{}.validate());

  CHECK_THROWS_WITH(ParkingEnv(WorldSet{}), Catch::Contains("world set is empty"));
  CHECK_THROWS_WITH(ParkingEnv(WorldSet{nullptr}), Catch::Contains("worlds[0] is null"));
  ParkingEnv env = make_env(open_scene());
  ResetOptions bad_index;
  bad_index.scenario_index = 5;
  CHECK_THROWS_WITH(env.reset(0, bad_index), Catch::Contains("scenario_index = 5"));
  ResetOptions bad_start;
  bad_start.start = Pose{0.0, std::nan(""), 0.0};
  CHECK_THROWS_WITH(env.reset(0, bad_start), Catch::Contains("ResetOptions.start"));
  ResetOptions bad_steer;
  bad_steer.start_steer_rad = 1.0;
  CHECK_THROWS_WITH(env.reset(0, bad_steer), Catch::Contains("start_steer_rad = 1"));
  env.set_start_sampler([](const World&, int, Rng&) {
    VehicleState st;
    st.pose.x = std::nan("");
    return st;
  });
  CHECK_THROWS_WITH(env.reset(0), Catch::Contains("non-finite state"));
}

TEST_CASE("simulate() and observe(state) predict step() exactly and leave the env alone",
          "[env][lookahead]") {
  std::vector<Scenario> scenes{open_scene()};
  test::add_wall(scenes[0], {6.0, -3.0}, {6.0, 3.0});  // forward runs hit it (bumper 2.1 m from it)
  EnvConfig config;
  config.max_episode_steps = 120;
  const WorldSet worlds = make_worlds(scenes, config);
  ParkingEnv env(worlds, config);
  Rng rng(7);
  StepResult out;
  env.reset(7, {}, out);
  int checked = 0;
  std::vector<int> ends(5, 0);
  for (int t = 0; t < 20000; ++t) {
    const int action = static_cast<int>(rng.below(8));
    LookaheadState predicted = env.lookahead_state();
    const VehicleState before = env.state();
    const LookaheadStep step = env.simulate(predicted, action);
    CHECK(env.state().pose.x == before.pose.x);  // simulate changed nothing
    Observation seen;
    env.observe(predicted, seen);  // what the env will observe there
    env.step(&action, out);
    REQUIRE(seen.ego == out.observation.ego);
    REQUIRE(seen.points == out.observation.points);
    REQUIRE(seen.mask == out.observation.mask);
    REQUIRE(step.outcome == out.info.outcome);
    REQUIRE(step.direction_change == out.info.direction_change);
    REQUIRE(predicted.vehicle.pose.x == env.state().pose.x);
    REQUIRE(predicted.vehicle.pose.y == env.state().pose.y);
    REQUIRE(predicted.vehicle.pose.heading_rad == env.state().pose.heading_rad);
    REQUIRE(predicted.vehicle.steer_rad == env.state().steer_rad);
    REQUIRE(predicted.steps == out.info.steps);
    ++checked;
    if (out.terminated || out.truncated) {
      ++ends[static_cast<int>(out.info.outcome)];
      // After the end simulate() replays the end, like step().
      LookaheadState after = env.lookahead_state();
      CHECK(env.simulate(after, 1).outcome == out.info.outcome);
      env.reset(std::nullopt, {}, out);
    }
  }
  CHECK(checked == 20000);
  INFO("collisions " << ends[2] << ", out of bounds " << ends[3] << ", truncated " << ends[4]);
  CHECK(ends[static_cast<int>(Outcome::Collision)] > 0);
  CHECK(ends[static_cast<int>(Outcome::OutOfBounds)] + ends[static_cast<int>(Outcome::Truncated)] >
        0);
}

// The scene generator: determinism, loadable and solvable scenes of every family and level,
// the ParkBench round trip, and bad requests.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/core/hash.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/generator/scene_mirror.hpp"
#include "parkbench/generator/scene_stats.hpp"
#include "parkbench/generator/solvability.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::generator;
using Catch::Matchers::Contains;

namespace {

const Family kFamilies[] = {Family::RearIn, Family::HeadIn, Family::Parallel, Family::Angled};

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("parkbench_test_generator_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void require_same_points(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].x == b[i].x);
    REQUIRE(a[i].y == b[i].y);
  }
}

}  // namespace

TEST_CASE("generate_scene is a function of (config, family, level, seed, index)", "[generator]") {
  const GeneratorConfig config = default_generator_config();
  for (const Family f : kFamilies) {
    const std::string a = scenario_to_json(generate_scene(config, f, "medium", 17, 3));
    CHECK(a == scenario_to_json(generate_scene(config, f, "medium", 17, 3)));
    CHECK(a == scenario_to_json(generate_scene(config, f, "", 17, 3)));  // default level
    CHECK(a != scenario_to_json(generate_scene(config, f, "medium", 17, 4)));
    CHECK(a != scenario_to_json(generate_scene(config, f, "medium", 18, 3)));
    CHECK(a != scenario_to_json(generate_scene(config, f, "hard", 17, 3)));
  }
  CHECK(generate_scene(config, Family::Angled, "easy", 2'000'000, 12).name ==
        "angled_easy_2000000_12");
}

TEST_CASE("generate_set gives the same files for 1 and 3 threads", "[generator]") {
  const GeneratorConfig config = default_generator_config();
  SetRequest request;
  request.family = Family::RearIn;
  request.seed = 1'000'123;
  request.n = 6;
  request.check_solvable = true;
  request.threads = 1;
  const SetResult one = generate_set(config, request);
  request.threads = 3;
  const SetResult three = generate_set(config, request);
  REQUIRE(one.scenes.size() == 6);
  REQUIRE(three.scenes.size() == 6);
  CHECK(one.candidates == three.candidates);
  CHECK(one.discarded == three.discarded);
  CHECK(one.candidates == one.discarded + 6);
  for (std::size_t i = 0; i < 6; ++i)
    CHECK(scenario_to_json(one.scenes[i]) == scenario_to_json(three.scenes[i]));
}

TEST_CASE("every family and level emits loadable, collision-free-start, solvable scenes",
          "[generator]") {
  const GeneratorConfig config = default_generator_config();
  const auto dir = temp_dir("families");
  for (const Family f : kFamilies) {
    for (const auto& [level, unused] : config.family(f).levels) {
      (void)unused;
      SetRequest request;
      request.family = f;
      request.level = level;
      request.seed = 42;
      request.n = 1;
      request.threads = 1;
      const SetResult set = generate_set(config, request);
      INFO(to_string(f) << "/" << level << ": " << set.candidates << " candidates, "
                        << set.discarded << " discarded");
      REQUIRE(set.scenes.size() == 1);
      CHECK(set.candidates == set.discarded + 1);
      for (const Scenario& scene : set.scenes) {
        INFO(scene.name);
        const auto file = dir / (scene.name + ".json");
        save_scenario(scene, file);
        const Scenario loaded = load_scenario(file);
        CHECK(loaded.dropped_outliers == 0);
        const CollisionChecker checker(loaded, config.vehicle);
        CHECK_FALSE(checker.collides(loaded.start));
        CHECK_FALSE(checker.collides(loaded.target));
        // Enough obstacles to be a car park, not an empty field.
        CHECK(loaded.obstacle_points.size() > 100);
        CHECK(check_solvable(loaded, config, config.level(f, level).check_hybrid_preset).solved);
      }
    }
  }
}

TEST_CASE("save_scenario and load_scenario round-trip a generated scene unchanged", "[generator]") {
  const GeneratorConfig config = default_generator_config();
  const auto dir = temp_dir("roundtrip");
  for (const Family f : kFamilies) {
    for (std::size_t index = 0; index < 8; ++index) {
      const Scenario scene = generate_scene(config, f, "hard", 7, index);
      INFO(scene.name);
      const auto file = dir / (scene.name + ".json");
      save_scenario(scene, file);
      const Scenario loaded = load_scenario(file);
      CHECK(loaded.name == scene.name);
      CHECK(loaded.start.x == scene.start.x);
      CHECK(loaded.start.y == scene.start.y);
      CHECK(loaded.start.heading_rad == scene.start.heading_rad);
      CHECK(loaded.target.x == scene.target.x);
      CHECK(loaded.target.y == scene.target.y);
      CHECK(loaded.target.heading_rad == scene.target.heading_rad);
      CHECK(loaded.dropped_outliers == 0);
      REQUIRE(loaded.obstacles.size() == scene.obstacles.size());
      for (std::size_t k = 0; k < scene.obstacles.size(); ++k)
        require_same_points(loaded.obstacles[k].nodes, scene.obstacles[k].nodes);
      require_same_points(loaded.obstacle_points, scene.obstacle_points);
      CHECK(scenario_to_json(loaded) == scenario_to_json(scene));
    }
  }
}

TEST_CASE("the start lies in the aisle, heading along it", "[generator]") {
  const GeneratorConfig config = default_generator_config();
  for (const Family f : kFamilies) {
    int forward = 0, backward = 0;
    for (std::size_t index = 0; index < 40; ++index) {
      const Scenario s = generate_scene(config, f, "medium", 3, index);
      const double change = std::abs(angle_diff(s.start.heading_rad, s.target.heading_rad));
      if (f == Family::Parallel) {
        CHECK(change < deg_to_rad(12.0));  // parallel: start and target along the aisle
      } else if (f == Family::Angled) {
        CHECK(change > deg_to_rad(30.0));
        CHECK(change < deg_to_rad(90.0));
      } else {
        CHECK(std::abs(change - kPi / 2) < deg_to_rad(12.0));
      }
      // Both directions of travel occur: the target lies left or right of the start heading.
      const double dx = s.target.x - s.start.x, dy = s.target.y - s.start.y;
      const double side = std::cos(s.start.heading_rad) * dy - std::sin(s.start.heading_rad) * dx;
      (side > 0 ? forward : backward) += 1;
    }
    INFO(to_string(f));
    CHECK(forward > 5);
    CHECK(backward > 5);
  }
}

TEST_CASE("measure_scene against hand values", "[generator]") {
  const VehicleParams v;  // front overhang 3.925 m, rear 1.025 m, width 2.0 m
  Scenario s;
  s.target = {0.0, 0.0, 0.0};
  s.start = {10.0, 4.0, kPi / 2};                  // heading +y
  s.obstacle_points = {{1.0, 1.3},                 // beside the target's length, left: 1.3 m
                       {2.0, -0.9},                // right: 0.9 m
                       {3.925 + 2.5, 0.2},         // ahead of the target's bumper: 2.5 m
                       {10.5, 4.0 + 3.925 + 1.5},  // ahead of the start's bumper: 1.5 m
                       {10.0, 4.0 + 3.925 + 0.7 + 20.0}};  // beyond 20 m: not counted
  const SceneStats m = measure_scene(s, v);
  CHECK(m.slot_width_m == Approx(2.2));
  CHECK(m.free_ahead_m == Approx(2.5));
  CHECK(m.start_free_ahead_m == Approx(1.5));
  CHECK(m.start_distance_m == Approx(std::hypot(10.0, 4.0)));
  CHECK(m.heading_change_deg == Approx(90.0));
  CHECK(m.start_ahead_m == Approx(10.0));
  CHECK(m.start_lateral_m == Approx(4.0));
  CHECK(m.points == 5.0);
  CHECK(m.target_clearance_m == 0.0);         // (2.0, -0.9) lies inside the parked car
  CHECK(m.start_clearance_m == Approx(1.5));  // the point ahead of the start's bumper
  s.obstacle_points.erase(s.obstacle_points.begin() + 3);
  CHECK(std::isnan(measure_scene(s, v).start_free_ahead_m));  // open ahead
  REQUIRE(scene_stat_names().size() == 15);
  CHECK(scene_stat_names()[7] == "start_free_ahead_m");
  CHECK(scene_stat(m, 7) == m.start_free_ahead_m);
  CHECK(scene_stat_names()[12] == "point_spacing_m");
  CHECK(std::isnan(scene_stat(m, 12)));  // point_spacing_m: no two points within 1 m
  CHECK(std::isnan(m.point_spacing_m));
  CHECK(scene_stat_names()[13] == "target_clearance_m");
  CHECK(scene_stat(m, 14) == m.start_clearance_m);
}

TEST_CASE("measure_scene: the aisle at the start, the outlines and the point spacing",
          "[generator]") {
  const VehicleParams v;  // front overhang 3.925 m, rear 1.025 m, width 2.0 m
  Scenario s;
  s.target = {0.0, 0.0, 0.0};
  s.start = {20.0, 0.0, 0.0};
  // A closed 1 m square far from both cars, a 3 m wall left of the start 2.5 m away and a 1 m
  // one right of it 3.5 m away (both beside its length), and a 2-node fragment.
  s.obstacles = {Polyline{{{-10, -10}, {-9, -10}, {-9, -9}, {-10, -9}, {-10, -10}}},
                 Polyline{{{19.0, 2.5}, {22.0, 2.5}}}, Polyline{{{20.0, -3.5}, {21.0, -3.5}}},
                 Polyline{{{-20.0, 5.0}, {-19.5, 5.0}}}};
  // Points: three 0.1 m apart and two 0.3 m apart; nearest-neighbour distances 0.1, 0.1, 0.1,
  // 0.3, 0.3 (median 0.1); a lone point 5 m from all the others is not counted.
  s.obstacle_points = {{19.0, 2.5},  {19.1, 2.5},  {19.2, 2.5},
                       {20.0, -3.5}, {20.3, -3.5}, {40.0, 40.0}};
  const SceneStats m = measure_scene(s, v);
  CHECK(m.start_free_across_m == Approx(2.5 + 3.5));
  CHECK(m.obstacles == 4.0);
  CHECK(m.outline_length_m == Approx((1.0 + 3.0) / 2.0));  // lengths 4, 3, 1, 0.5: median 2
  CHECK(m.closed_share == Approx(0.25));
  CHECK(m.point_spacing_m == Approx(0.1));
  s.obstacle_points = {{19.0, 2.5}};  // nothing right of the start: the aisle is unbounded
  CHECK(std::isnan(measure_scene(s, v).start_free_across_m));
  CHECK(std::isnan(measure_scene(s, v).point_spacing_m));
}

TEST_CASE("dead_end: a wall across the aisle ahead of the start, drawn after everything else",
          "[generator]") {
  const GeneratorConfig config = default_generator_config();
  const VehicleParams& v = config.vehicle;
  for (const Family f : kFamilies) {
    INFO(to_string(f));
    const LevelConfig& level = config.level(f, "dead_end");
    int blocked = 0, open = 0;
    for (std::size_t index = 0; index < 20; ++index) {
      const double ahead =
          measure_scene(generate_scene(config, f, "dead_end", 5, index), v).start_free_ahead_m;
      // The heading's few degrees and the fragments' gaps put the nearest point a little
      // farther than the wall's distance from the foremost corner; never nearer.
      if (!std::isnan(ahead)) CHECK(ahead >= level.aisle_end_gap_m.min - 1e-3);
      if (ahead <= level.aisle_end_gap_m.max + 0.5) ++blocked;  // false for NaN (open)
      if (std::isnan(
              measure_scene(generate_scene(config, f, "medium", 5, index), v).start_free_ahead_m))
        ++open;
    }
    CHECK(blocked >= 18);  // a gap in the fragments may let a lane through now and then
    CHECK(open >= 10);     // without the wall the aisle ahead is mostly open
  }

  // The wall only adds to a scene: with it switched on under the same level name, start,
  // target and every earlier obstacle are unchanged, so levels without it (aisle_end_prob 0)
  // keep the scenes they had before the field existed.
  GeneratorConfig with_wall = config;
  with_wall.rear_in.levels["medium"].aisle_end_prob = 1.0;
  GeneratorConfig other_gap = config;
  other_gap.rear_in.levels["medium"].aisle_end_gap_m = {7.0, 9.0};  // not drawn at prob 0
  for (std::size_t index = 0; index < 5; ++index) {
    const Scenario plain = generate_scene(config, Family::RearIn, "medium", 8, index);
    const Scenario walled = generate_scene(with_wall, Family::RearIn, "medium", 8, index);
    CHECK(scenario_to_json(plain) ==
          scenario_to_json(generate_scene(other_gap, Family::RearIn, "medium", 8, index)));
    CHECK(walled.start.x == plain.start.x);
    CHECK(walled.start.heading_rad == plain.start.heading_rad);
    CHECK(walled.target.y == plain.target.y);
    REQUIRE(walled.obstacles.size() > plain.obstacles.size());
    for (std::size_t i = 0; i < plain.obstacles.size(); ++i) {
      REQUIRE(walled.obstacles[i].nodes.size() == plain.obstacles[i].nodes.size());
      CHECK(walled.obstacles[i].nodes.front().x == plain.obstacles[i].nodes.front().x);
    }
  }
}

TEST_CASE("bad set requests are errors", "[generator]") {
  const GeneratorConfig config = default_generator_config();
  SetRequest request;
  request.check_solvable = false;
  SECTION("unknown level") {
    request.level = "extreme";
    REQUIRE_THROWS_WITH(generate_set(config, request),
                        Contains("unknown level 'extreme'") && Contains("easy, hard, medium"));
    REQUIRE_THROWS_WITH(generate_scene(config, Family::Parallel, "extreme", 0, 0),
                        Contains("unknown level 'extreme' of family parallel"));
  }
  SECTION("n < 1") {
    request.n = 0;
    REQUIRE_THROWS_WITH(generate_set(config, request), Contains("n = 0"));
  }
  SECTION("threads < 1") {
    request.threads = 0;
    REQUIRE_THROWS_WITH(generate_set(config, request), Contains("threads = 0"));
  }
  SECTION("seed outside the reserved ranges") {
    request.seed = kSeedEnd + 5;
    REQUIRE_THROWS_WITH(generate_set(config, request), Contains("seed 3000005"));
  }
  SECTION("an invalid config") {
    GeneratorConfig bad = config;
    bad.rear_in.levels["medium"].slot_width_m = {2.0, 2.2};
    REQUIRE_THROWS_WITH(generate_set(bad, request), Contains("slot narrower than the car"));
  }
}

TEST_CASE("parkbench_generate writes a set and rejects bad input with exit code 1",
          "[generator][cli]") {
  const auto tool = test::bin_dir() / "parkbench_generate";
  if (!std::filesystem::exists(tool)) {
    WARN("parkbench_generate not built; skipped");
    return;
  }
  const auto dir = temp_dir("cli");
  auto run = [&](const std::string& args) {
    const std::string command =
        tool.string() + " " + args + " > " + (dir / "log.txt").string() + " 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  CHECK(run("--family parallel --level easy --n 2 --seed 5 --no-check --threads 2 --out " +
            (dir / "set").string()) == 0);
  CHECK(test::json_files(dir / "set").size() == 2);
  // --mirror: the same scenes, left and right swapped, named ..._mirror.
  CHECK(run("--family parallel --level easy --n 2 --seed 5 --no-check --mirror --out " +
            (dir / "mirrored").string()) == 0);
  CHECK(std::filesystem::exists(dir / "mirrored" / "parallel_easy_5_1_mirror.json"));
  CHECK(scenario_to_json(load_scenario(dir / "mirrored" / "parallel_easy_5_1_mirror.json")) ==
        scenario_to_json(mirror_scene(load_scenario(dir / "set" / "parallel_easy_5_1.json"))));
  CHECK(run("--family head_in --n 2 --seed 3000000 --out " + (dir / "bad").string()) == 1);
  CHECK(run("--family diagonal --n 2 --seed 5 --out " + (dir / "bad").string()) == 1);
  CHECK(run("--family rear_in --level extreme --n 2 --seed 5 --out " + (dir / "bad").string()) ==
        1);
  CHECK(run("--family rear_in --n 0 --seed 5 --out " + (dir / "bad").string()) == 1);
  CHECK(run("--family rear_in --n 2 --seed 5 --config /nonexistent.json --out " +
            (dir / "bad").string()) == 1);
  CHECK_FALSE(std::filesystem::exists(dir / "bad"));
}

// The scenes of every documented training, validation and test set are named by seeds alone, so
// a seed must give the same scene with any compiler and optimisation level (the sanitizer build
// is Clang at -O1, the default one GCC at -O3). Fingerprints of scene 0 and 5 of seed 1,000,000
// for every family and level; a deliberate change to the generator updates them (the failure
// prints the new value) and regenerates what the docs measured on generated scenes.
TEST_CASE("a seed gives the same scenes with any compiler (scene fingerprints)", "[generator]") {
  const GeneratorConfig config = default_generator_config();
  std::map<std::string, std::uint64_t> fingerprints;
  for (const Family f : kFamilies)
    for (const auto& [level, unused] : config.family(f).levels)
      for (const int index : {0, 5}) {
        const std::string json =
            scenario_to_json(generate_scene(config, f, level, 1'000'000, index));
        fingerprints[std::string(to_string(f)) + "/" + level + "/" + std::to_string(index)] =
            fnv1a(json);
      }
  const std::map<std::string, std::uint64_t> expected = {
#include "scene_fingerprints.inc"
  };
  for (const auto& [name, value] : fingerprints) {
    INFO(name << ": 0x" << std::hex << value);
    const auto it = expected.find(name);
    CHECK((it != expected.end() && it->second == value));
  }
  CHECK(expected.size() == fingerprints.size());
}

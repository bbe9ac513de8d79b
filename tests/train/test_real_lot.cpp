// The real_lot levels: car parks with far starts, a sensor model, mirrored scenes and the
// per-episode scene stream. Seeds are fixed and printed by the names in the messages.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/generator/scene_mirror.hpp"
#include "parkbench/generator/scene_stream.hpp"
#include "parkbench/generator/solvability.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/scene_sources.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::generator;
using Catch::Matchers::Contains;

namespace real_lot_test {

const Family kLotFamilies[] = {Family::RearIn, Family::HeadIn, Family::Parallel, Family::Angled};
const std::string kLotLevel = "real_lot";

double start_distance(const Scenario& s) {
  return std::hypot(s.start.x - s.target.x, s.start.y - s.target.y);
}

std::size_t node_count(const Scenario& s) {
  std::size_t n = 0;
  for (const Polyline& line : s.obstacles) n += line.nodes.size();
  return n;
}

//! The built-in config with one change to the rear_in real_lot level.
template <class Edit>
GeneratorConfig with_level(Edit edit) {
  GeneratorConfig config = default_generator_config();
  edit(config.rear_in.levels.at(kLotLevel));
  return config;
}

}  // namespace real_lot_test

using namespace real_lot_test;

TEST_CASE("seed ranges: training, validation and test are disjoint, up to kSeedEnd",
          "[generator][real_lot]") {
  STATIC_REQUIRE(kTrainSeedBegin == 0);
  STATIC_REQUIRE(kTrainSeedBegin < kValidationSeedBegin);
  STATIC_REQUIRE(kValidationSeedBegin < kTestSeedBegin);
  STATIC_REQUIRE(kTestSeedBegin < kSeedEnd);
  CHECK(std::string(seed_purpose(kValidationSeedBegin - 1)) == "training");
  CHECK(std::string(seed_purpose(kValidationSeedBegin)) == "validation");
  CHECK(std::string(seed_purpose(kTestSeedBegin - 1)) == "validation");
  CHECK(std::string(seed_purpose(kTestSeedBegin)) == "test");
  CHECK(std::string(seed_purpose(kSeedEnd - 1)) == "test");
  CHECK_THROWS_AS(seed_purpose(kSeedEnd), Error);
  // The suite's real_lot sets: the validation set in the validation range, the test set in the
  // test range, so a choice made on the one never sees the other.
  const nlohmann::json suite = nlohmann::json::parse(io::read_file(
      test::bundled_dir().parent_path() / "configs" / "suites" / "generalisation.json"));
  std::set<std::string> purposes;
  for (const auto& set : suite.at("sets")) {
    if (!set.contains("generate") || set["generate"].value("level", "") != kLotLevel) continue;
    const std::string name = set.at("name");
    const std::string purpose = seed_purpose(set["generate"].at("seed").get<std::uint64_t>());
    INFO(name);
    CHECK(name.find(purpose == "validation" ? "_val" : "_test") != std::string::npos);
    CHECK(purpose != "training");
    purposes.insert(purpose);
  }
  CHECK(purposes == std::set<std::string>{"validation", "test"});
}

TEST_CASE("real_lot: the same (family, seed, index) gives the same scene, bit for bit",
          "[generator][real_lot]") {
  const GeneratorConfig config = default_generator_config();
  for (const Family f : kLotFamilies) {
    INFO(to_string(f));
    const std::string a = scenario_to_json(generate_scene(config, f, kLotLevel, 1'000'007, 5));
    CHECK(a == scenario_to_json(generate_scene(config, f, kLotLevel, 1'000'007, 5)));
    CHECK(a != scenario_to_json(generate_scene(config, f, kLotLevel, 1'000'007, 6)));
    CHECK(a != scenario_to_json(generate_scene(config, f, kLotLevel, 1'000'008, 5)));
  }
  SetRequest request;
  request.family = Family::HeadIn;
  request.level = kLotLevel;
  request.seed = 1'000'321;
  request.n = 4;
  request.threads = 1;
  const SetResult one = generate_set(config, request);
  request.threads = 3;
  const SetResult three = generate_set(config, request);
  REQUIRE(one.scenes.size() == 4);
  REQUIRE(three.scenes.size() == 4);
  for (std::size_t i = 0; i < 4; ++i)
    CHECK(scenario_to_json(one.scenes[i]) == scenario_to_json(three.scenes[i]));
}

TEST_CASE("real_lot: starts lie 5-40 m from the slot, over the whole range, collision-free",
          "[generator][real_lot]") {
  const GeneratorConfig config = default_generator_config();
  for (const Family f : kLotFamilies) {
    INFO(to_string(f));
    int bins[4] = {0, 0, 0, 0};  // [5, 10), [10, 20), [20, 30), [30, 40]
    int free_starts = 0;
    const int n = 150;
    for (int i = 0; i < n; ++i) {
      const Scenario s =
          generate_scene(config, f, kLotLevel, 1'000'000, static_cast<std::size_t>(i));
      const double d = start_distance(s);
      INFO(s.name << ": start " << d << " m from the target");
      CHECK(d >= 5.0 - 1e-3);
      CHECK(d <= 40.0 + 1e-3);
      ++bins[d < 10.0 ? 0 : d < 20.0 ? 1 : d < 30.0 ? 2 : 3];
      const CollisionChecker checker(s, config.vehicle);
      if (!checker.collides(s.start)) ++free_starts;
      CHECK_FALSE(checker.collides(s.target));
    }
    for (int b = 0; b < 4; ++b) {
      INFO("distance bin " << b << ": " << bins[b] << " of " << n);
      CHECK(bins[b] >= n / 20);
    }
    CHECK(free_starts >= n * 9 / 10);
  }
}

TEST_CASE("real_lot: every kept scene is parked by the expert planners, few are discarded",
          "[generator][real_lot]") {
  // 4 families x 50 seeds: the solvability check is the generator's, re-run on the scene read
  // back from its file; the discard rate says how often a start is not reachable.
  const GeneratorConfig config = default_generator_config();
  const auto dir = std::filesystem::temp_directory_path() / "parkbench_test_real_lot";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const Family f : kLotFamilies) {
    SetRequest request;
    request.family = f;
    request.level = kLotLevel;
    request.seed = 777;
    request.n = 50;
    request.threads = 2;
    const SetResult set = generate_set(config, request);
    INFO(to_string(f) << ": " << set.candidates << " candidates, " << set.discarded
                      << " discarded");
    REQUIRE(set.scenes.size() == 50);
    CHECK(set.discarded * 4 <= set.candidates);
    const std::string& preset = config.level(f, kLotLevel).check_hybrid_preset;
    for (std::size_t i = 0; i < set.scenes.size(); i += 5) {
      const Scenario& scene = set.scenes[i];
      INFO(scene.name);
      const auto file = dir / (scene.name + ".json");
      save_scenario(scene, file);
      const Scenario loaded = load_scenario(file);
      CHECK(loaded.dropped_outliers == 0);
      CHECK(scenario_to_json(loaded) == scenario_to_json(scene));
      const SolvabilityResult r = check_solvable(loaded, config, preset);
      CHECK(r.solved);
    }
  }
}

TEST_CASE("mirror_scene is the exact reflection across the target's axis",
          "[generator][real_lot]") {
  const GeneratorConfig config = default_generator_config();
  const Scenario s = generate_scene(config, Family::RearIn, kLotLevel, 1'000'011, 2);
  const Scenario m = mirror_scene(s);
  CHECK(m.name == s.name + "_mirror");
  CHECK(m.target.x == s.target.x);
  CHECK(m.target.y == s.target.y);
  CHECK(m.target.heading_rad == s.target.heading_rad);
  REQUIRE(m.obstacles.size() == s.obstacles.size());
  REQUIRE(m.obstacle_points.size() == s.obstacle_points.size());
  // In the target's frame a mirrored point is (x, -y) of the original.
  const double c = std::cos(s.target.heading_rad), sn = std::sin(s.target.heading_rad);
  auto local = [&](const Point2& p) {
    const double dx = p.x - s.target.x, dy = p.y - s.target.y;
    return Point2{c * dx + sn * dy, -sn * dx + c * dy};
  };
  for (std::size_t i = 0; i < s.obstacle_points.size(); ++i) {
    const Point2 a = local(s.obstacle_points[i]), b = local(m.obstacle_points[i]);
    REQUIRE(b.x == Approx(a.x).margin(1e-9));
    REQUIRE(b.y == Approx(-a.y).margin(1e-9));
  }
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    REQUIRE(m.obstacles[i].nodes.size() == s.obstacles[i].nodes.size());
    for (std::size_t k = 0; k < s.obstacles[i].nodes.size(); ++k) {
      const Point2 a = local(s.obstacles[i].nodes[k]), b = local(m.obstacles[i].nodes[k]);
      REQUIRE(b.x == Approx(a.x).margin(1e-9));
      REQUIRE(b.y == Approx(-a.y).margin(1e-9));
    }
  }
  const Point2 a = local({s.start.x, s.start.y}), b = local({m.start.x, m.start.y});
  CHECK(b.x == Approx(a.x).margin(1e-9));
  CHECK(b.y == Approx(-a.y).margin(1e-9));
  const double rel = angle_diff(s.start.heading_rad, s.target.heading_rad);
  CHECK(angle_diff(m.start.heading_rad, m.target.heading_rad) == Approx(-rel).margin(1e-9));
  // Twice is the original, up to the last bits of the arithmetic.
  const Scenario back = mirror_scene(m);
  for (std::size_t i = 0; i < s.obstacle_points.size(); ++i) {
    REQUIRE(back.obstacle_points[i].x == Approx(s.obstacle_points[i].x).margin(1e-9));
    REQUIRE(back.obstacle_points[i].y == Approx(s.obstacle_points[i].y).margin(1e-9));
  }
  // Collision is mirror-symmetric: the mirrored start is free exactly when the original is.
  const CollisionChecker original(s, config.vehicle), mirrored(m, config.vehicle);
  CHECK(original.collides(s.start) == mirrored.collides(m.start));
  CHECK_FALSE(mirrored.collides(m.target));
}

TEST_CASE("a mirrored set is the mirror of the set, and is drivable", "[generator][real_lot]") {
  const GeneratorConfig config = default_generator_config();
  // Hybrid A*'s grid is not mirror-symmetric, so a mirror may need more expansions than the
  // check's budget gives the original: the mirror is checked with ten times that budget.
  GeneratorConfig generous = config;
  generous.check.hybrid_max_expansions *= 10;
  SetRequest request;
  request.family = Family::Angled;
  request.level = kLotLevel;
  request.seed = 1'000'500;
  request.n = 3;
  const SetResult plain = generate_set(config, request);
  request.mirror = true;
  const SetResult mirrored = generate_set(config, request);
  REQUIRE(mirrored.scenes.size() == 3);
  CHECK(mirrored.candidates == plain.candidates);
  for (std::size_t i = 0; i < 3; ++i) {
    INFO(mirrored.scenes[i].name);
    CHECK(scenario_to_json(mirrored.scenes[i]) == scenario_to_json(mirror_scene(plain.scenes[i])));
    CHECK(check_solvable(mirrored.scenes[i], generous, "default").solved);
  }
}

TEST_CASE("sensor options change only what they act on", "[generator][real_lot]") {
  // A clean reference: sensor points 10 cm apart, no noise, dropout or clutter.
  const auto clean_level = [](LevelConfig& l) {
    l.point_noise_m = 0.0;
    l.point_dropout_prob = 0.0;
    l.clutter_points = {0.0, 0.0};
  };
  const GeneratorConfig clean = with_level(clean_level);
  for (std::size_t index = 0; index < 6; ++index) {
    const Scenario ref = generate_scene(clean, Family::RearIn, kLotLevel, 1'000'900, index);
    INFO(ref.name);
    auto same_poses = [&](const Scenario& s) {
      CHECK(s.start.x == ref.start.x);
      CHECK(s.start.y == ref.start.y);
      CHECK(s.start.heading_rad == ref.start.heading_rad);
      CHECK(s.target.x == ref.target.x);
      CHECK(s.target.heading_rad == ref.target.heading_rad);
    };
    SECTION("noise moves every point by at most 3 sigma and adds or removes none") {
      const GeneratorConfig noisy = with_level([&](LevelConfig& l) {
        clean_level(l);
        l.point_noise_m = 0.04;
      });
      const Scenario s = generate_scene(noisy, Family::RearIn, kLotLevel, 1'000'900, index);
      same_poses(s);
      REQUIRE(s.obstacles.size() == ref.obstacles.size());
      std::size_t moved = 0;
      for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
        REQUIRE(s.obstacles[i].nodes.size() == ref.obstacles[i].nodes.size());
        for (std::size_t k = 0; k < s.obstacles[i].nodes.size(); ++k) {
          const Point2& a = s.obstacles[i].nodes[k];
          const Point2& b = ref.obstacles[i].nodes[k];
          REQUIRE(std::abs(a.x - b.x) <= 0.12 + 1e-4);
          REQUIRE(std::abs(a.y - b.y) <= 0.12 + 1e-4);
          moved += (a.x != b.x || a.y != b.y) ? 1 : 0;
        }
      }
      CHECK(moved > node_count(ref) * 9 / 10);
    }
    SECTION("dropout only removes points") {
      const GeneratorConfig sparse = with_level([&](LevelConfig& l) {
        clean_level(l);
        l.point_dropout_prob = 0.1;
      });
      const Scenario s = generate_scene(sparse, Family::RearIn, kLotLevel, 1'000'900, index);
      same_poses(s);
      std::set<std::pair<double, double>> kept;
      for (const Polyline& line : ref.obstacles)
        for (const Point2& p : line.nodes) kept.insert({p.x, p.y});
      for (const Polyline& line : s.obstacles) {
        REQUIRE(line.nodes.size() >= 2);
        for (const Point2& p : line.nodes) REQUIRE(kept.count({p.x, p.y}) == 1);
      }
      CHECK(node_count(s) < node_count(ref) * 95 / 100);
      CHECK(node_count(s) > node_count(ref) * 75 / 100);
    }
    SECTION("clutter only adds short polylines near obstacles, clear of start and target") {
      const GeneratorConfig cluttered = with_level([&](LevelConfig& l) {
        clean_level(l);
        l.clutter_points = {30.0, 30.0};
      });
      const Scenario s = generate_scene(cluttered, Family::RearIn, kLotLevel, 1'000'900, index);
      same_poses(s);
      REQUIRE(s.obstacles.size() > ref.obstacles.size());
      CHECK(s.obstacles.size() <= ref.obstacles.size() + 30);
      CHECK(s.obstacles.size() >= ref.obstacles.size() + 25);  // of 8 tries, nearly all succeed
      for (std::size_t i = 0; i < ref.obstacles.size(); ++i) {
        REQUIRE(s.obstacles[i].nodes.size() == ref.obstacles[i].nodes.size());
        for (std::size_t k = 0; k < ref.obstacles[i].nodes.size(); ++k) {
          REQUIRE(s.obstacles[i].nodes[k].x == ref.obstacles[i].nodes[k].x);
          REQUIRE(s.obstacles[i].nodes[k].y == ref.obstacles[i].nodes[k].y);
        }
      }
      const Footprint footprint(cluttered.vehicle);
      const CollisionChecker ref_checker(ref, cluttered.vehicle);
      const CollisionChecker checker(s, cluttered.vehicle);
      CHECK_FALSE(checker.collides(s.target));
      CHECK(checker.collides(s.start) == ref_checker.collides(ref.start));
      for (std::size_t i = ref.obstacles.size(); i < s.obstacles.size(); ++i) {
        const Polyline& stray = s.obstacles[i];
        REQUIRE(stray.nodes.size() == 2);
        CHECK(std::hypot(stray.nodes[1].x - stray.nodes[0].x, stray.nodes[1].y - stray.nodes[0].y) <
              0.03);
      }
    }
  }
}

TEST_CASE("sensor and lot fields: bad values are errors naming the field",
          "[generator][real_lot]") {
  auto bad = [](auto edit) {
    GeneratorConfig config = default_generator_config();
    edit(config.rear_in.levels.at(kLotLevel));
    return config;
  };
  CHECK_THROWS_WITH(bad([](LevelConfig& l) { l.sensor_spacing_m = 0.0; }).validate(),
                    Contains("sensor_spacing_m") && Contains("point_noise_m"));
  CHECK_THROWS_WITH(bad([](LevelConfig& l) { l.start_cross_aisle_prob = 0.9; }).validate(),
                    Contains("start_cross_aisle_prob + start_second_aisle_prob"));
  CHECK_THROWS_WITH(bad([](LevelConfig& l) { l.check_hybrid_preset = "fast"; }).validate(),
                    Contains("check_hybrid_preset") && Contains("'fast'"));
  CHECK_THROWS_WITH(bad([](LevelConfig& l) {
                      l.start_distance_m = {10.0, 5.0};
                    }).validate(),
                    Contains("start_distance_m"));
  CHECK_THROWS_WITH(bad([](LevelConfig& l) { l.point_dropout_prob = 1.5; }).validate(),
                    Contains("point_dropout_prob"));
}

TEST_CASE("SceneStream: one fresh scene per episode, the same for any thread count",
          "[generator][real_lot]") {
  StreamRequest request;
  request.family = Family::RearIn;
  request.level = kLotLevel;
  request.seed = 4242;
  request.mirror_share = 0.5;
  const SceneStream stream(default_generator_config(), request);
  const std::vector<Scenario> one = stream.scenes(100, 8, 1);
  const std::vector<Scenario> three = stream.scenes(100, 8, 3);
  REQUIRE(one.size() == 8);
  std::set<std::string> names;
  int mirrored = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    INFO(one[i].name);
    CHECK(scenario_to_json(one[i]) == scenario_to_json(three[i]));
    CHECK(scenario_to_json(one[i]) == scenario_to_json(stream.scene(100 + i)));
    names.insert(one[i].name);
    mirrored += one[i].name.find("_mirror") != std::string::npos ? 1 : 0;
    // Episode e owns the candidate indices [16 e, 16 e + 16) of the stream's seed.
    const std::string prefix = "rear_in_real_lot_4242_";
    REQUIRE(one[i].name.rfind(prefix, 0) == 0);
    const std::size_t index = std::stoul(one[i].name.substr(prefix.size()));
    CHECK(index / kStreamTries == 100 + i);
  }
  CHECK(names.size() == 8);
  CHECK(mirrored > 0);
  CHECK(mirrored < 8);
  // A stream is for training: validation and test seeds are refused.
  request.seed = kValidationSeedBegin;
  CHECK_THROWS_WITH(SceneStream(default_generator_config(), request),
                    Contains("training range") && Contains("1000000"));
  request.seed = 1;
  request.mirror_share = 1.5;
  CHECK_THROWS_WITH(SceneStream(default_generator_config(), request), Contains("mirror_share"));
  request.mirror_share = 0.0;
  request.level = "nope";
  CHECK_THROWS_WITH(SceneStream(default_generator_config(), request), Contains("unknown level"));
}

TEST_CASE("training scene sources: a stream in the training range, mirrored sets beside plain ones",
          "[generator][real_lot]") {
  rl::SceneSources sources;
  sources.generated.push_back({"rear_in", "real_lot", 5, 10, false});
  sources.generated.push_back({"rear_in", "real_lot", 5, 10, true});  // its mirror: allowed
  sources.streamed.push_back({"rear_in", "real_lot", 6, 0.5});
  const auto train = [&] {
    sources.validate("TrainConfig.scenes", kTrainSeedBegin, kValidationSeedBegin, "training");
  };
  CHECK_NOTHROW(train());
  sources.generated.push_back({"rear_in", "real_lot", 5, 10, true});
  CHECK_THROWS_WITH(train(), Contains("generated[2].seed") && Contains("repeats generated[1]"));
  sources.generated.pop_back();
  sources.streamed[0].seed = kValidationSeedBegin;
  CHECK_THROWS_WITH(train(), Contains("streamed[0].seed") && Contains("training seed range"));
  sources.streamed[0].seed = 6;
  sources.streamed[0].mirror_share = 1.5;
  CHECK_THROWS_WITH(train(), Contains("streamed[0].mirror_share"));
  sources.streamed[0].mirror_share = 0.5;
  sources.streamed[0].family = "diagonal";
  CHECK_THROWS_WITH(train(), Contains("streamed[0].family"));
}

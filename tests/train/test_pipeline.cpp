// The pipeline's pieces on the bundled scenes: scene sources and their groups, expert
// demonstrations cached in parts (an interrupted phase resumes to the same file, for any thread
// count), behaviour cloning's files, and the run folder's record of its sources.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/train/dagger_rounds.hpp"
#include "parkbench/train/expert_phases.hpp"
#include "parkbench/train/scene_cache.hpp"
#include "parkbench/train/training_scenes.hpp"
#include "rl_test_network.hpp"
#include "test_support.hpp"

using namespace parkbench;
namespace fs = std::filesystem;

namespace {
//! A set maker that hands out copies of the bundled scenes, renamed per set (the real one is
//! generator_set_maker(), tested with the generator).
train::SetMaker bundled_maker(int* calls = nullptr) {
  return [calls](const rl::GeneratedScenes& set, const rl::SceneSources&) {
    if (calls) ++*calls;
    const std::vector<Scenario> bundled = load_scenario_dir(test::bundled_dir());
    std::vector<Scenario> out;
    for (int i = 0; i < set.n; ++i) {
      Scenario s = bundled[static_cast<std::size_t>(i) % bundled.size()];
      s.name = set.family + "_" + set.level + "_" + std::to_string(set.seed) + "_" +
               std::to_string(i) + (set.mirror ? "_mirror" : "");
      out.push_back(s);
    }
    return out;
  };
}

//! Five generated easy rear-in scenes (the expert parks them in about a second each).
WorldSet easy_rear_in_worlds(const EnvConfig& env) {
  rl::SceneSources sources;
  sources.generated = {{"rear_in", "easy", 0, 5}};
  return make_worlds(train::make_scene_set(sources, train::generator_set_maker()).scenes, env);
}

//! A trainer config with a tiny network and rollout: the pipeline tests need a network, not
//! a good one.
rl::TrainConfig tiny_train_config() {
  rl::TrainConfig config;
  config.num_envs = 2;
  config.ppo.n_steps = 8;
  config.ppo.batch_size = 8;
  config.network = test::small_network();
  return config;
}

rl::ExpertConfig small_expert() {
  rl::ExpertConfig e;
  e.enabled = true;
  e.extra_per_scenario = 1;
  e.part_scenes = 2;
  e.threads = 2;
  e.bc_epochs = 2;
  return e;
}
}  // namespace

TEST_CASE("Scene sources: generated sets and folders, grouped by family and level", "[pipeline]") {
  rl::SceneSources sources;
  sources.generated = {{"rear_in", "easy", 0, 2},
                       {"parallel", "", 5, 1},
                       {"rear_in", "hard", 9, 3},
                       {"rear_in", "easy", 11, 1}};
  sources.folders = {test::bundled_dir().string()};
  int calls = 0;
  const train::SceneSet set = train::make_scene_set(sources, bundled_maker(&calls));
  CHECK(calls == 4);
  REQUIRE(set.scenes.size() == 2 + 1 + 3 + 1 + 5);
  REQUIRE(set.groups.groups.size() == 4);
  CHECK(set.groups.groups[0].name == "rear_in/easy");
  CHECK(set.groups.groups[0].level == 0);
  CHECK(set.groups.groups[1].name == "parallel/default");
  CHECK(set.groups.groups[1].level == 0);
  CHECK(set.groups.groups[2].name == "rear_in/hard");
  CHECK(set.groups.groups[2].level == 1);  // the second level of rear_in to appear
  CHECK(set.groups.groups[3].name == "scenarios");
  CHECK(set.groups.scenario_group == std::vector<int>{0, 0, 1, 2, 2, 2, 0, 3, 3, 3, 3, 3});
  CHECK(set.scenes[6].name == "rear_in_easy_11_0");
  CHECK(set.summary.size() == 5);

  // Two scenes of one name would confuse the demonstrations.
  sources.folders.push_back(test::bundled_dir().string() + "/");
  CHECK_THROWS_WITH(train::make_scene_set(sources, bundled_maker()),
                    Catch::Contains("group name 'scenarios' is taken"));
  sources.folders.clear();
  sources.generated = {{"rear_in", "easy", 0, 2}};
  auto short_maker = [](const rl::GeneratedScenes&, const rl::SceneSources&) {
    return std::vector<Scenario>(1);
  };
  CHECK_THROWS_WITH(train::make_scene_set(sources, short_maker),
                    Catch::Contains("made 1 scenes, 2 asked for"));
  CHECK_THROWS_WITH(train::make_scene_set(rl::SceneSources{}, bundled_maker()),
                    Catch::Contains("no sources"));
}

TEST_CASE("Expert demonstrations are cached in parts and resume to the same file",
          "[pipeline][demonstrations]") {
  const EnvConfig env;
  const WorldSet worlds = easy_rear_in_worlds(env);
  REQUIRE(worlds.size() == 5);
  const fs::path a = test::fresh_dir("parkbench_test_expert_a");
  rl::ExpertConfig expert = small_expert();
  expert.extra_per_scenario = 0;
  std::vector<std::string> log;
  const train::ExpertDemos first = train::expert_demonstrations(
      worlds, env, expert, a, [&](const std::string& line) { log.push_back(line); });
  REQUIRE(first.complete);
  CHECK(first.parts_searched == 3);  // 2 + 2 + 1 scenes
  CHECK(first.demos.size() == 5);
  CHECK(first.failed_logged_starts == 0);
  CHECK(fs::exists(a / "demos" / "part_00000.json"));
  CHECK(fs::exists(a / "demos" / "part_00002.json"));
  const std::string merged = io::read_file(a / "demonstrations.json");

  // Done: read back, nothing searched.
  const train::ExpertDemos again = train::expert_demonstrations(worlds, env, expert, a);
  CHECK(again.parts_searched == 0);
  CHECK(again.demos.size() == first.demos.size());

  // Interrupted after part 0 (parts 1, 2 and the merged file missing), with another thread
  // count: resumes at part 1 and writes the same bytes.
  fs::remove(a / "demonstrations.json");
  fs::remove(a / "demos" / "part_00001.json");
  fs::remove(a / "demos" / "part_00002.json");
  std::atomic<bool> stop{true};
  const train::ExpertDemos stopped =
      train::expert_demonstrations(worlds, env, expert, a, {}, &stop);
  CHECK_FALSE(stopped.complete);
  CHECK_FALSE(fs::exists(a / "demonstrations.json"));
  rl::ExpertConfig one_thread = expert;
  one_thread.threads = 1;
  const train::ExpertDemos resumed = train::expert_demonstrations(worlds, env, one_thread, a);
  CHECK(resumed.complete);
  CHECK(resumed.parts_searched == 2);
  CHECK(io::read_file(a / "demonstrations.json") == merged);

  // Behaviour cloning writes its log and its policy; the policy's weights are the network's.
  rl::Trainer trainer(tiny_train_config(), worlds);
  const auto before = trainer.network().parameters();
  train::behaviour_clone_phase(trainer, resumed.demos, worlds, 2, 1e-3, 0, a, "{}");
  CHECK(trainer.network().parameters() != before);
  const rl::Checkpoint bc = rl::load_checkpoint(a / "bc_policy.pbck");
  CHECK(bc.is_policy());
  CHECK(bc.network == rl::serialize_network(trainer.network()));
  const std::string csv = io::read_file(a / "bc.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);  // header + 2 epochs
  fs::remove_all(a);
}

TEST_CASE("A run folder records its sources, and a resume with other sources is refused",
          "[pipeline]") {
  const fs::path dir = test::fresh_dir("parkbench_test_sources");
  rl::TrainConfig config;
  config.scenes.generated = {{"rear_in", "", 0, 10}};
  train::check_run_sources(config, dir, false);  // check only: nothing written
  CHECK_FALSE(fs::exists(dir / "sources.json"));
  train::check_run_sources(config, dir);
  REQUIRE(fs::exists(dir / "sources.json"));
  CHECK_NOTHROW(train::check_run_sources(config, dir));
  config.scenes.threads = 7;  // thread counts change no result
  config.expert.threads = 3;
  CHECK_NOTHROW(train::check_run_sources(config, dir));
  config.scenes.generated[0].n = 11;
  CHECK_THROWS_WITH(train::check_run_sources(config, dir), Catch::Contains("'scenes' section"));
  config.scenes.generated[0].n = 10;
  config.expert.extra_per_scenario = 5;
  CHECK_THROWS_WITH(train::check_run_sources(config, dir), Catch::Contains("'expert' section"));
  config.expert.extra_per_scenario = rl::ExpertConfig{}.extra_per_scenario;
  // DAgger rounds are recorded when used (runs made before them resume unchanged), and a run
  // with rounds does not resume without them, or with others.
  config.dagger.every_updates = 100;
  CHECK_THROWS_WITH(train::check_run_sources(config, dir), Catch::Contains("'dagger' section"));
  fs::remove(dir / "sources.json");
  train::check_run_sources(config, dir);
  config.dagger.threads = 5;
  CHECK_NOTHROW(train::check_run_sources(config, dir));
  config.dagger.states_per_failure = 2;
  CHECK_THROWS_WITH(train::check_run_sources(config, dir), Catch::Contains("'dagger' section"));
  config.dagger.every_updates = 0;
  CHECK_THROWS_WITH(train::check_run_sources(config, dir), Catch::Contains("'dagger' section"));
  fs::remove_all(dir);
}

TEST_CASE("DAgger rounds: the expert searches from the failed rollouts, cached per round",
          "[pipeline][dagger]") {
  const EnvConfig env;
  const WorldSet worlds = easy_rear_in_worlds(env);
  const test::TempDir a("dagger_a"), b("dagger_b");
  // An untrained network fails every logged start: the expert then has work.
  rl::ExpertConfig expert = small_expert();
  expert.extra_per_scenario = 0;
  const train::ExpertDemos start = train::expert_demonstrations(worlds, env, expert, a.path);
  REQUIRE(start.demos.size() == 5);
  rl::TrainConfig config = tiny_train_config();
  config.ppo.bc_coef = 0.3;
  config.demonstrations = (a.path / "demonstrations.json").string();
  rl::Trainer trainer(config, worlds);
  rl::DaggerConfig dagger;
  dagger.every_updates = 10;
  dagger.states_per_failure = 2;
  dagger.max_searches = 4;  // 5 failed scenes, 2 searches each: thinned to 2 scenes
  dagger.max_episode_steps = 150;
  const train::DaggerRound round =
      train::dagger_round(trainer.export_policy(), worlds, env, dagger, 10, a.path);
  CHECK_FALSE(round.read_back);
  CHECK(round.failed_starts == 5);
  CHECK(round.searches == 4);
  CHECK(round.demos.size() + static_cast<std::size_t>(round.search_failures) == 4);
  REQUIRE_FALSE(round.demos.empty());
  // Scenes 0 and 2 (thinned evenly).
  std::set<std::string> scenes;
  for (const rl::Demonstration& d : round.demos) scenes.insert(d.scenario);
  CHECK(scenes.size() <= 2);
  CHECK(scenes.count(worlds[1]->scenario().name) == 0);
  const fs::path file = train::dagger_round_file(a.path, 10);
  CHECK(file.filename() == "round_00000010.json");
  REQUIRE(fs::exists(file));

  // Read back, not run again; and one thread gives the same file.
  const train::DaggerRound again =
      train::dagger_round(trainer.export_policy(), worlds, env, dagger, 10, a.path);
  CHECK(again.read_back);
  CHECK(again.searches == 0);
  CHECK(again.demos.size() == round.demos.size());
  rl::DaggerConfig one_thread = dagger;
  one_thread.threads = 1;
  train::dagger_round(trainer.export_policy(), worlds, env, one_thread, 10, b.path);
  CHECK(io::read_file(train::dagger_round_file(b.path, 10)) == io::read_file(file));

  // The rounds a resume at an update had: only those up to it, in order; stray files ignored.
  rl::save_demonstrations({}, train::dagger_round_file(a.path, 30));
  io::write_file_atomically(a.path / "dagger" / "round_00000020.json.tmp", "{");
  io::write_file_atomically(a.path / "dagger" / "notes.txt", "x");
  CHECK(train::dagger_rounds_until(a.path, 9).empty());
  const std::vector<train::DaggerRound> upto29 = train::dagger_rounds_until(a.path, 29);
  REQUIRE(upto29.size() == 1);
  CHECK(upto29[0].update == 10);
  const std::vector<train::DaggerRound> all = train::dagger_rounds_until(a.path, 1000);
  REQUIRE(all.size() == 2);
  CHECK(all[1].update == 30);

  // The round's demonstrations join the cloning samples.
  const int added = trainer.add_demonstrations(round.demos);
  CHECK(added > 0);
  std::vector<rl::ReplayFailure> skipped;
  rl::Demonstration stray = round.demos.front();
  stray.scenario = "not_a_training_scene";
  CHECK(trainer.add_demonstrations({stray}, &skipped) == 0);
  REQUIRE(skipped.size() == 1);
  CHECK(skipped[0].demo_index == 0);
  CHECK(train::restore_dagger_rounds(trainer, a.path) == 0);  // the trainer is at update 0
  // A corrupt round file is an error naming it, not a silent skip.
  io::write_file_atomically(train::dagger_round_file(a.path, 40), "[{\"scenario\": 3}]");
  CHECK_THROWS_WITH(train::dagger_rounds_until(a.path, 1000),
                    Catch::Contains("round_00000040.json"));

  // Bad settings are refused by name.
  rl::DaggerConfig bad = dagger;
  bad.states_per_failure = 0;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("states_per_failure"));
  rl::TrainConfig no_cloning = config;
  no_cloning.ppo.bc_coef = 0.0;
  no_cloning.demonstrations.clear();
  no_cloning.dagger = dagger;
  CHECK_THROWS_WITH(no_cloning.validate(), Catch::Contains("needs ppo.bc_coef > 0"));
  bad = dagger;
  bad.start_fraction = 1.5;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("start_fraction"));
  bad.start_fraction = std::nan("");
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("start_fraction"));
  rl::TrainConfig fixed_curriculum = config;
  fixed_curriculum.dagger = dagger;
  fixed_curriculum.dagger.start_fraction = 0.5;
  fixed_curriculum.auto_curriculum.enabled = false;
  CHECK_THROWS_WITH(fixed_curriculum.validate(), Catch::Contains("needs auto_curriculum.enabled"));
  // The share changes where episodes start, not how a round is made: sources.json leaves it
  // out, so a run may resume with another share (and the runs before it keep their bytes).
  const test::TempDir sources_dir("dagger_sources");
  rl::TrainConfig with_starts = config;
  with_starts.dagger = dagger;
  rl::TrainConfig without = with_starts;
  with_starts.dagger.start_fraction = 0.5;
  train::check_run_sources(with_starts, sources_dir.path);
  CHECK(io::read_file(sources_dir.path / "sources.json").find("start_fraction") ==
        std::string::npos);
  CHECK_NOTHROW(train::check_run_sources(without, sources_dir.path, false));
  without.dagger.states_per_failure += 1;
  CHECK_THROWS_WITH(train::check_run_sources(without, sources_dir.path, false),
                    Catch::Contains("dagger"));
}

TEST_CASE("The scene cache gives back each generated set bit for bit, only for its request",
          "[pipeline][cache]") {
  const fs::path dir = test::fresh_dir("parkbench_test_scene_cache");
  rl::SceneSources sources;
  sources.generated = {{"parallel", "easy", 3, 3}, {"rear_in", "easy", 4, 2}};
  sources.folders = {test::bundled_dir().string()};
  sources.threads = 2;
  int cached = 0;
  const train::SceneSet made = train::make_scene_set(
      sources, train::cached_set_maker(train::generator_set_maker(), dir, &cached));
  CHECK(cached == 0);
  CHECK(fs::exists(dir / "set_parallel_easy_3_3.bin"));
  sources.threads = 1;  // not part of the key
  int calls = 0;
  const train::SceneSet read =
      train::make_scene_set(sources, train::cached_set_maker(bundled_maker(&calls), dir, &cached));
  CHECK(cached == 2);
  CHECK(calls == 0);
  REQUIRE(read.scenes.size() == made.scenes.size());
  for (std::size_t i = 0; i < made.scenes.size(); ++i) {
    const Scenario& x = made.scenes[i];
    const Scenario& y = read.scenes[i];
    CHECK(x.name == y.name);
    CHECK(x.source_path == y.source_path);
    CHECK((x.start.x == y.start.x && x.start.y == y.start.y &&
           x.start.heading_rad == y.start.heading_rad));
    CHECK((x.target.x == y.target.x && x.target.heading_rad == y.target.heading_rad));
    REQUIRE(x.obstacles.size() == y.obstacles.size());
    for (std::size_t k = 0; k < x.obstacles.size(); ++k)
      for (std::size_t m = 0; m < x.obstacles[k].nodes.size(); ++m)
        CHECK((x.obstacles[k].nodes[m].x == y.obstacles[k].nodes[m].x &&
               x.obstacles[k].nodes[m].y == y.obstacles[k].nodes[m].y));
    REQUIRE(x.obstacle_points.size() == y.obstacle_points.size());
    bool same = true;
    for (std::size_t k = 0; k < x.obstacle_points.size(); ++k)
      same = same && x.obstacle_points[k].x == y.obstacle_points[k].x &&
             x.obstacle_points[k].y == y.obstacle_points[k].y;
    CHECK(same);
  }
  CHECK(read.groups.scenario_group == made.groups.scenario_group);
  CHECK(read.summary == made.summary);

  // Another request: only that set is made again.
  sources.generated[1].n = 1;
  cached = 0;
  train::make_scene_set(sources, train::cached_set_maker(bundled_maker(&calls), dir, &cached));
  CHECK(cached == 1);
  CHECK(calls == 1);
  // A set and its mirror image are both kept: the second start makes neither again.
  sources.generated.push_back(sources.generated[0]);
  sources.generated.back().mirror = true;
  train::make_scene_set(sources, train::cached_set_maker(bundled_maker(&calls), dir, &cached));
  CHECK(fs::exists(dir / "set_parallel_easy_3_3_mirror.bin"));
  calls = cached = 0;
  train::make_scene_set(sources, train::cached_set_maker(bundled_maker(&calls), dir, &cached));
  CHECK(calls == 0);
  CHECK(cached == 3);
  sources.generated.pop_back();
  // A damaged file is an error naming it.
  const fs::path file = dir / "set_parallel_easy_3_3.bin";
  std::string bytes = io::read_file(file);
  bytes[bytes.size() / 2] ^= 0x5a;
  io::write_file_atomically(file, bytes);
  CHECK_THROWS_WITH(train::make_scene_set(sources, train::cached_set_maker(bundled_maker(), dir)),
                    Catch::Contains("set_parallel_easy_3_3.bin: checksum mismatch"));
  io::write_file_atomically(file, "nonsense");
  CHECK_THROWS_WITH(train::make_scene_set(sources, train::cached_set_maker(bundled_maker(), dir)),
                    Catch::Contains("bad magic"));
  fs::remove_all(dir);
}

TEST_CASE("The scene cache key follows the resolved generator settings, not the file's text",
          "[pipeline][cache]") {
  const fs::path dir = test::fresh_dir("parkbench_test_scene_key");
  const rl::GeneratedScenes set{"rear_in", "easy", 5, 4};
  rl::SceneSources sources;
  // Each key from fresh GeneratorConfigs, as a new run reads the files afresh.
  auto key = [&](const rl::GeneratedScenes& of) {
    train::GeneratorConfigs configs;
    return train::generated_set_key(of, sources, configs);
  };
  const std::string builtin = key(set);
  CHECK_THAT(builtin, Catch::Contains("\"generator_version\":" +
                                      std::to_string(generator::kSceneGeneratorVersion)));
  // The built-in config written out, reformatted: the same scenes, so the same key.
  nlohmann::json config = nlohmann::json::parse(
      generator::generator_config_to_string(generator::default_generator_config()));
  sources.generator_config = (dir / "generator.json").string();
  io::write_file_atomically(sources.generator_config, config.dump(1));
  CHECK(key(set) == builtin);
  // One GeneratorConfigs reads a file once: the maker and the key it serves agree all run long.
  train::GeneratorConfigs shared;
  const std::string first = train::generated_set_key(set, sources, shared);
  nlohmann::json edited = config;
  edited["rear_in"]["levels"]["easy"]["pillar_prob"] = 0.5;
  io::write_file_atomically(sources.generator_config, edited.dump());
  CHECK(train::generated_set_key(set, sources, shared) == first);
  CHECK(key(set) != first);
  // Another level of the family edited: this set's scenes do not change.
  config["rear_in"]["levels"]["hard"]["pillar_prob"] = 0.5;
  io::write_file_atomically(sources.generator_config, config.dump());
  CHECK(key(set) == builtin);
  // The set's own level, the check's budget or the vehicle edited: another key.
  for (const char* edit : {"level", "check", "vehicle"}) {
    nlohmann::json changed = config;
    if (std::string(edit) == "level") changed["rear_in"]["levels"]["easy"]["pillar_prob"] = 0.5;
    if (std::string(edit) == "check") changed["check"]["hybrid_max_expansions"] = 4000;
    if (std::string(edit) == "vehicle") changed["vehicle"]["wheelbase"] = 2.9;
    io::write_file_atomically(sources.generator_config, changed.dump());
    INFO(edit);
    CHECK(key(set) != builtin);
  }
  sources.generator_config.clear();
  sources.check_solvable = !sources.check_solvable;
  CHECK(key(set) != builtin);
  CHECK_THROWS_WITH(key({"rear_in", "nope", 5, 4}), Catch::Contains("nope"));
  fs::remove_all(dir);
}

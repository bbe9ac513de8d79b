// Sets stream: parkbench_generate --n 1000000 used to hold the whole set (and a first batch of
// 1.1 M candidates) in memory and died of bad_alloc with nothing written. stream_set hands each
// scene on as its batch is checked, and batches hold at most kMaxBatch candidates.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"

using namespace parkbench;
using namespace parkbench::generator;

namespace {
struct EnoughScenes {};
}  // namespace

TEST_CASE("A million-scene set streams its first scenes at once, as generate_set makes them",
          "[generator][reliability]") {
  const GeneratorConfig config = default_generator_config();
  SetRequest request;
  request.family = Family::RearIn;
  request.seed = 0;
  request.n = kMaxSetScenes;
  request.check_solvable = false;
  std::vector<std::string> names;
  // The sink stops the set after 300 scenes: two batches of at most kMaxBatch were made.
  CHECK_THROWS_AS(stream_set(config, request,
                             [&](Scenario&& s) {
                               names.push_back(s.name);
                               if (names.size() == 300) throw EnoughScenes{};
                             }),
                  EnoughScenes);
  REQUIRE(names.size() == 300);
  request.n = 300;
  const SetResult whole = generate_set(config, request);
  REQUIRE(whole.scenes.size() == 300);
  for (std::size_t i = 0; i < names.size(); ++i) CHECK(whole.scenes[i].name == names[i]);
  // Streamed, the result holds the counts but no scenes.
  std::size_t streamed = 0;
  const SetResult counts = stream_set(config, request, [&](Scenario&&) { ++streamed; });
  CHECK(streamed == 300);
  CHECK(counts.scenes.empty());
  CHECK(counts.candidates == whole.candidates);
}

TEST_CASE("generate_set_with_progress makes generate_set's scenes, checked ones included",
          "[generator]") {
  const GeneratorConfig config = default_generator_config();
  SetRequest request;
  request.family = Family::Parallel;
  request.seed = 1'000'000;
  request.n = 6;
  const SetResult plain = generate_set(config, request);
  const SetResult logged = generate_set_with_progress(config, request, "test set");
  REQUIRE(logged.scenes.size() == plain.scenes.size());
  for (std::size_t i = 0; i < plain.scenes.size(); ++i) {
    CHECK(logged.scenes[i].name == plain.scenes[i].name);
    CHECK(logged.scenes[i].start.x == plain.scenes[i].start.x);
  }
  CHECK(logged.candidates == plain.candidates);
  CHECK(logged.discarded == plain.discarded);
}

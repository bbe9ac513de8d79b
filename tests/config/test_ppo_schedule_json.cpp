// PpoConfig's JSON form of SB3 / RL Zoo schedules: a number (constant) or "lin_<number>";
// negative, non-finite or malformed values fail naming the key.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "parkbench/core/error.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/parkbench.hpp"

using namespace parkbench;
using namespace parkbench::rl;

TEST_CASE("PpoConfig JSON: lin_ schedules and bad values", "[ppo][schedule][config]") {
  using nlohmann::json;
  const PpoConfig lin =
      json{{"learning_rate", "lin_0.001"}, {"clip_range", "lin_0.2"}}.get<PpoConfig>();
  CHECK(lin.learning_rate == 0.001);
  CHECK(lin.learning_rate_schedule == Schedule::Linear);
  CHECK(lin.clip_range == 0.2);
  CHECK(lin.clip_range_schedule == Schedule::Linear);
  // Round trip; a constant stays a plain number (the existing configs' form).
  const json back = lin;
  CHECK(back.at("learning_rate") == "lin_0.001");
  CHECK(back.get<PpoConfig>().learning_rate == 0.001);
  const json constant = PpoConfig{};
  CHECK(constant.at("learning_rate").is_number());
  CHECK(constant.at("clip_range").is_number());

  auto fails_with = [](const json& j, const std::string& text) {
    INFO(j.dump());
    REQUIRE_THROWS_WITH(j.get<PpoConfig>(), Catch::Contains(text));
  };
  fails_with({{"learning_rate", "lin_-0.001"}}, "config key 'learning_rate'");
  fails_with({{"learning_rate", "lin_nan"}}, "config key 'learning_rate'");
  fails_with({{"clip_range", "lin_inf"}}, "config key 'clip_range'");
  fails_with({{"clip_range", "lin_0.2x"}}, "config key 'clip_range'");
  fails_with({{"clip_range", "exp_0.2"}}, "lin_<number>");
  fails_with({{"learning_rate", -3e-4}}, "PpoConfig.learning_rate = -0.0003");
  fails_with({{"clip_range", "lin_0"}}, "PpoConfig.clip_range = 0");
  fails_with({{"learning_rate", true}}, "config key 'learning_rate'");
  PpoConfig p;
  p.learning_rate = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_WITH(p.validate(), Catch::Contains("learning_rate = inf"));
  p = PpoConfig{};
  p.clip_range_vf = std::nan("");
  REQUIRE_THROWS_WITH(p.validate(), Catch::Contains("clip_range_vf"));
}

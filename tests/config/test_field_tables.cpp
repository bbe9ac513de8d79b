// The field tables (core/field_table.hpp) of every config struct: each field, changed on its own,
// survives JSON out and in and changes the written JSON (so no field is left out of a table);
// the checkpoint's metadata carries the env, chunking and network tables; error paths.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "parkbench/io/field_json.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/parkbench.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/rl/policy_network.hpp"

using namespace parkbench;
using nlohmann::json;

namespace {

//! Changes the `target`-th leaf of a table (depth first) with the `variant`-th candidate value,
//! and counts the leaves it passes.
struct ChangeOne {
  ChangeOne(int target_leaf, int candidate_variant)
      : target(target_leaf), variant(candidate_variant) {}
  int target;
  int variant;
  int leaf = 0;
  std::string changed_key;

  bool mine(const char* key) {
    const bool hit = leaf++ == target;
    if (hit) changed_key = key;
    return hit;
  }
  double candidate(double x) const {
    const double candidates[] = {x * 1.25 + 0.01, x * 0.8, x + 1.0, x - 0.005};
    return candidates[variant % 4];
  }
  void change(double& x) { x = candidate(x); }
  void change(int& x) { x += variant % 2 == 0 ? 1 + variant / 2 : -1 - variant / 2; }
  void change(std::int64_t& x) { x += variant % 2 == 0 ? 3 : -1; }
  void change(std::uint64_t& x) { x += 3; }
  void change(bool& x) { x = !x; }
  void change(std::string& x) { x += "_x"; }
  void change(std::vector<std::string>& x) { x.push_back("folder"); }
  void change(std::vector<std::int64_t>& x) { x.push_back(1000); }

  template <class T>
  void field(const char* key, T& value, config::FieldOptions = {}) {
    if (mine(key)) change(value);
  }
  void angle(const char* key, double& value, config::FieldOptions = {}) {
    if (mine(key)) value = candidate(value);
  }
  template <class E, std::size_t N>
  void choice(const char* key, E& value, const config::Choice<E> (&names)[N],
              config::FieldOptions = {}) {
    if (!mine(key)) return;
    for (std::size_t i = 0; i < N; ++i)
      if (names[i].value == value) {
        value = names[(i + 1 + variant % (N - 1)) % N].value;  // never the same one
        return;
      }
  }
  template <class T>
  void object(const char*, T& value, config::FieldOptions = {}) {
    T::fields(value, *this);
  }
  template <class List>
  void list(const char*, List& values, config::FieldOptions = {}) {
    for (auto& value : values) std::decay_t<decltype(value)>::fields(value, *this);
  }
  void optional(const char* key, std::optional<double>& value, config::FieldOptions = {}) {
    if (mine(key)) value = value ? candidate(*value) : 0.02 + 0.01 * variant;
  }
  template <class S>
  void schedule(const char* key, double& value, S& schedule, config::FieldOptions = {}) {
    if (!mine(key)) return;
    value = candidate(value);
    if (variant % 2 == 0) schedule = schedule == S::Constant ? S::Linear : S::Constant;
  }
  void label(const char*, const char*, config::FieldOptions = {}) {}
};

template <class T>
int count_leaves(T value) {
  ChangeOne counter(-1, 0);
  T::fields(value, counter);
  return counter.leaf;
}

//! Equal JSON, numbers within 1e-12 relative: degrees -> radians -> degrees need not be exact.
bool same_json(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(x));
  }
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key()) || !same_json(it.value(), b.at(it.key()))) return false;
    return true;
  }
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same_json(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

struct FieldReport {
  std::vector<std::string> not_written;  //!< changing it left the JSON as it was
  std::vector<std::string> not_read;     //!< its JSON did not come back
  std::vector<std::string> untested;     //!< no candidate value passed validate()
};

//! Every leaf of T's table, changed on its own to a value that T::validate() accepts, must
//! change the written JSON and come back from it.
template <class T>
FieldReport check_every_field(const T& base) {
  const json base_json = base;
  FieldReport report;
  const int leaves = count_leaves(base);
  REQUIRE(leaves > 0);
  for (int target = 0; target < leaves; ++target) {
    bool tested = false;
    std::string key;
    for (int variant = 0; variant < 4 && !tested; ++variant) {
      T changed = base;
      ChangeOne change(target, variant);
      T::fields(changed, change);
      key = change.changed_key;
      const json written = changed;
      T back = base;
      try {
        parkbench::io::read_into(written, back);
      } catch (const Error&) {
        continue;  // this candidate is out of the field's range: try the next one
      }
      if (same_json(written, base_json)) report.not_written.push_back(key);
      if (!same_json(json(back), written)) report.not_read.push_back(key);
      tested = true;
    }
    if (!tested) report.untested.push_back(key);
  }
  return report;
}

using Keys = std::vector<std::string>;
//! The vehicle's three lengths must add up, so none changes alone.
const Keys kVehicleLengths{"length", "rear_overhang", "front_overhang"};

template <class T>
void check_table(const T& base, const Keys& untested = {}) {
  const FieldReport report = check_every_field(base);
  CHECK(report.not_written == Keys{});
  CHECK(report.not_read == Keys{});
  CHECK(report.untested == untested);
}

}  // namespace

TEST_CASE("every field of every config table goes out to JSON and back", "[config][fields]") {
  check_table(VehicleParams{}, kVehicleLengths);
  check_table(ActionSet{});
  check_table(CollisionConfig{});
  check_table(LoaderConfig{}, kVehicleLengths);
  check_table(RewardConfig{});
  check_table(ObservationConfig{});
  check_table(EnvConfig{}, kVehicleLengths);
  check_table(HybridAStarConfig{}, kVehicleLengths);
  check_table(PrimitiveSearchConfig{});
  check_table(OmplPlannerConfig{}, kVehicleLengths);
  check_table(ActionChunkingConfig{});
  check_table(RolloutConfig{});
  // The shares are written for demonstration stages only: all but the logged-start one here.
  CurriculumConfig curriculum;
  for (std::size_t s = 0; s + 1 < curriculum.stages.size(); ++s)
    curriculum.stages[s].mode = StartMode::Demonstration;
  const Keys logged_start_shares{"min_share", "max_share"};
  CHECK(check_every_field(curriculum).not_written == logged_start_shares);
  // The logged-start stage has no distances, so no other mode is valid for it, and
  // fixed_schedule needs stage_env_steps.
  CHECK(check_every_field(curriculum).untested == Keys{"mode", "rule"});
  check_table(AutoCurriculumConfig{});
  RlPlannerConfig rl_planner;
  rl_planner.policy = "policy.pbck";  // validate() wants one
  rl_planner.goal_shot.exact = true;  // goal_shot.finish_m needs it
  check_table(rl_planner);
  check_table(rl::NetworkConfig{});
  check_table(rl::PpoConfig{});
  rl::SceneSources sources;
  sources.generated.push_back({});
  check_table(sources);
  check_table(rl::ExpertConfig{});
  check_table(rl::DaggerConfig{});
  rl::TrainConfig train;
  train.expert.enabled = true;  // the optional sections are written only when used
  train.auto_curriculum.enabled = true;
  train.validation.every_updates = 10;
  train.dagger.every_updates = 10;
  train.ppo.bc_coef = 0.3;  // DAgger's rounds need the cloning term
  train.scenes = sources;
  train.curriculum = curriculum;
  const FieldReport report = check_every_field(train);
  CHECK(report.not_written == logged_start_shares);
  // Disabled, the expert and automatic-curriculum sections are not written, so their
  // "enabled": false does not come back: by design, an unused section stays out of the file.
  CHECK(report.not_read == Keys{"enabled", "enabled"});
  // TrainConfig::validate() knows the generator's families and wants existing folders.
  CHECK(report.untested ==
        Keys{"length", "rear_overhang", "front_overhang", "mode", "rule", "family", "folders"});
}

TEST_CASE("the curriculum's rollout settings are read and written", "[config][fields]") {
  CurriculumConfig c;
  c.rollout.max_attempts = 3;
  c.rollout.reverse_probability = 0.4;
  const json j = c;
  CHECK(j["rollout"]["max_attempts"] == 3);
  const auto back = j.get<CurriculumConfig>();
  CHECK(back.rollout.max_attempts == 3);
  CHECK(back.rollout.reverse_probability == 0.4);
}

TEST_CASE("config errors name the whole key path in one format", "[config][fields]") {
  const auto message = [](const json& j) {
    try {
      (void)j.get<rl::TrainConfig>();
    } catch (const Error& e) {
      return e.message();
    }
    return std::string("no error");
  };
  CHECK(message(json::parse(R"({"curriculum": {"stages": [{}, {"mode": "fly"}]}})")) ==
        "config key 'curriculum/stages/1/mode': \"fly\" is not one of rollout_heading, "
        "sampled_heading, logged_start, demonstration");
  CHECK(message(json::parse(R"({"env": {"vehicle": {"wheelbase": "long"}}})")) ==
        "config key 'env/vehicle/wheelbase': expected a finite number, got \"long\"");
  CHECK_THAT(
      message(json::parse(
          R"({"env": {"actions": {"primitives": [{}, {}, {}, {}, {}, {}, {}, {"speed": 1}]}}})")),
      Catch::StartsWith("config key 'env/actions/primitives/7/speed': unknown key"));
  CHECK_THAT(message(json::parse(R"({"ppo": {"batch_size": 0}})")),
             Catch::StartsWith("config key 'ppo': PpoConfig.batch_size = 0"));
  CHECK_THAT(message(json::parse(R"({"env": {"vehicle": {"preset": "truck"}}})")),
             Catch::StartsWith("config key 'env/vehicle/preset': unknown vehicle"));
  CHECK(message(json::parse(R"({"curriculum": {"rollout": {"max_attempts": 1.5}}})")) ==
        "config key 'curriculum/rollout/max_attempts': expected an integer, got 1.5");
}

TEST_CASE("the reader's ranges: a number outside its bounds names the key and the bounds",
          "[config][fields]") {
  const json j = json::parse(R"({"repeat": 1001, "n": 0, "scale": 0.5})");
  auto error = [&](auto read) {
    try {
      io::detail::JsonReader r(j, "sets/0");
      read(r);
    } catch (const Error& e) {
      return e.message();
    }
    return std::string("no error");
  };
  int repeat = 1, n = 1, absent = 7;
  double scale = 1.0;
  CHECK(error([&](auto& r) { r.field_in("repeat", repeat, 1, 1000); }) ==
        "config key 'sets/0/repeat': 1001 is out of range [1, 1000]");
  CHECK(error([&](auto& r) { r.required_in("n", n, 1, 100000, "scenes"); }) ==
        "config key 'sets/0/n': 0 is out of range [1, 100000]");
  CHECK(error([&](auto& r) { r.required_in("count", n, 1, 9, "what it counts"); }) ==
        "config key 'sets/0/count': missing (what it counts)");
  CHECK(error([&](auto& r) { r.field_in("scale", scale, 0.0, 1.0); }) == "no error");
  CHECK(scale == 0.5);
  // An absent key keeps its default, even one outside the range (the caller's choice).
  CHECK(error([&](auto& r) { r.field_in("absent", absent, 1, 5); }) == "no error");
  CHECK(absent == 7);
}

TEST_CASE("Error::message() is the message without its prefix", "[config][fields]") {
  const Error e("something is wrong");
  CHECK(std::string(e.what()) == "[parkbench] something is wrong");
  CHECK(e.message() == "something is wrong");
}

TEST_CASE("the checkpoint's metadata carries every field of the env, chunking and network tables",
          "[config][fields][checkpoint]") {
  rl::Checkpoint c;
  c.env.vehicle = VehicleParams::tpcap();
  c.env.actions.primitives[3].dsteer_deg = -6.0;
  c.env.reward.charge_remaining_time = true;
  c.env.reward.goal = 4.5;
  c.env.observation.selection = PointSelection::Nearest;
  c.env.observation.max_points = 16;
  c.env.collision.safety_margin_m = 0.05;
  c.env.goal_heading_tol_rad = deg_to_rad(4.0);
  c.chunking.horizon = 2;
  c.chunking.mode = ChunkMode::Repeat;
  rl::NetworkConfig network;
  network.max_points = 16;
  network.action_heads = 2;
  network.trunk_hidden = 24;
  network.trunk_activation = rl::Activation::ReLU;
  c.network = rl::serialize_network(rl::PolicyNetwork(network, 7));
  const rl::Checkpoint back = rl::deserialize_checkpoint(rl::serialize_checkpoint(c), "test");
  CHECK(json(back.env) == json(c.env));
  CHECK(json(back.chunking) == json(c.chunking));
  CHECK(json(back.network_config) == json(network));
  CHECK(rl::check_compatible(back, c.env, c.chunking, network, "test").empty());
  EnvConfig other = c.env;
  other.actions.primitives[3].dsteer_deg = -8.0;
  CHECK_THROWS_WITH(rl::check_compatible(back, other, c.chunking, network, "test"),
                    Catch::Contains("env.actions.primitives.3.dsteer_deg = -6 in the checkpoint"));
}

#include "parkbench/rl/demonstration.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::rl {

using nlohmann::json;

void save_demonstrations(const std::vector<Demonstration>& demos,
                         const std::filesystem::path& file) {
  json list = json::array();
  for (const Demonstration& d : demos) {
    list.push_back({{"scenario", d.scenario},
                    {"start", {d.start.pose.x, d.start.pose.y, d.start.pose.heading_rad}},
                    {"start_steer_rad", d.start.steer_rad},
                    {"actions", d.actions}});
  }
  const json j = {{"format", "parkbench-demonstrations"}, {"version", 1}, {"demonstrations", list}};
  io::write_file_atomically(file, j.dump() + "\n");
}

std::vector<Demonstration> load_demonstrations(const std::filesystem::path& file) {
  const std::string where = file.string();
  const json j = io::parse_json(io::read_file(file, io::kMaxJsonBytes), where);
  if (!j.is_object() || j.value("format", "") != "parkbench-demonstrations")
    throw Error(where +
                ": not a demonstrations file (no \"format\": \"parkbench-demonstrations\")");
  if (j.value("version", 0) != 1)
    throw Error(where + ": unsupported demonstrations version " +
                j.value("version", json(0)).dump());
  const auto list = j.find("demonstrations");
  if (list == j.end() || !list->is_array()) throw Error(where + ": no \"demonstrations\" array");
  std::vector<Demonstration> demos;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const json& e = (*list)[i];
    const std::string entry = where + ": demonstrations[" + std::to_string(i) + "]";
    auto number = [&](const json& v, const char* what) {
      if (!v.is_number()) throw Error(entry + "." + what + " is not a number");
      const double x = v.get<double>();
      if (!std::isfinite(x)) throw Error(entry + "." + what + " is not finite");
      return x;
    };
    if (!e.is_object()) throw Error(entry + " is not an object");
    for (const char* key : {"scenario", "start", "start_steer_rad", "actions"})
      if (!e.contains(key)) throw Error(entry + " has no \"" + key + "\"");
    Demonstration d;
    if (!e["scenario"].is_string()) throw Error(entry + ".scenario is not a string");
    d.scenario = e["scenario"].get<std::string>();
    const json& start = e["start"];
    if (!start.is_array() || start.size() != 3)
      throw Error(entry + ".start is not [x, y, heading]");
    d.start.pose = {number(start[0], "start[0]"), number(start[1], "start[1]"),
                    number(start[2], "start[2]")};
    d.start.steer_rad = number(e["start_steer_rad"], "start_steer_rad");
    if (!e["actions"].is_array() || e["actions"].empty())
      throw Error(entry + ".actions is not a non-empty array");
    for (const json& a : e["actions"]) {
      if (!a.is_number_integer() || a.get<int>() < 0 ||
          a.get<int>() >= static_cast<int>(kNumPrimitives))
        throw Error(entry + ".actions holds " + a.dump() + ", not a primitive index 0..7");
      d.actions.push_back(a.get<int>());
    }
    demos.push_back(std::move(d));
  }
  return demos;
}

namespace {

// A steering primitive at the steering limit moves exactly as its straight twin; demonstrations
// name the twin so that equal states never carry different labels.
std::vector<int> canonical_actions(const Demonstration& demo, const EnvConfig& env) {
  std::vector<int> out = demo.actions;
  VehicleState s = demo.start;
  for (int& a : out) {
    const Primitive& p = env.actions.primitives[static_cast<std::size_t>(a)];
    const VehicleState next =
        bicycle_step(s, env.actions.control(static_cast<std::size_t>(a)), env.vehicle);
    if (p.dsteer_deg != 0.0 && p.speed_mps != 0.0 && next.steer_rad == s.steer_rad) {
      for (std::size_t j = 0; j < kNumPrimitives; ++j)
        if (env.actions.primitives[j].dsteer_deg == 0.0 &&
            env.actions.primitives[j].speed_mps == p.speed_mps)
          a = static_cast<int>(j);
    }
    s = next;
  }
  return out;
}

}  // namespace

std::vector<VehicleState> demonstration_path(const Demonstration& demo, const EnvConfig& env) {
  std::vector<VehicleState> states{demo.start};
  for (std::size_t k = 0; k + 1 < demo.actions.size(); ++k)
    states.push_back(bicycle_step(states.back(),
                                  env.actions.control(static_cast<std::size_t>(demo.actions[k])),
                                  env.vehicle));
  return states;
}

DemonstrationStates demonstration_states(const std::vector<Demonstration>& demos,
                                         const WorldSet& worlds, const EnvConfig& env) {
  std::map<std::string, std::size_t> index_of;
  for (std::size_t i = 0; i < worlds.size(); ++i) index_of.emplace(worlds[i]->scenario().name, i);
  DemonstrationStates out(worlds.size());
  for (const Demonstration& demo : demos) {
    const auto found = index_of.find(demo.scenario);
    if (found == index_of.end()) continue;
    std::vector<VehicleState> path = demonstration_path(demo, env);
    // A start must be free under the env's own checker: an env with a wider safety margin than
    // the expert planned with would otherwise begin episodes inside an obstacle.
    const CollisionChecker& checker = worlds[found->second]->checker();
    if (std::any_of(path.begin(), path.end(),
                    [&](const VehicleState& s) { return checker.collides(s.pose); }))
      continue;
    out[found->second].push_back(std::move(path));
  }
  return out;
}

DemoSamples replay_demonstrations(const std::vector<Demonstration>& demos, const WorldSet& worlds,
                                  const EnvConfig& env, const ActionChunkingConfig& chunking,
                                  std::vector<ReplayFailure>* failures) {
  chunking.validate();
  std::map<std::string, int> index_of;
  for (std::size_t i = 0; i < worlds.size(); ++i)
    index_of.emplace(worlds[i]->scenario().name, static_cast<int>(i));
  auto fail = [&](int demo, std::string reason) {
    if (failures) failures->push_back({demo, std::move(reason)});
  };
  const int h = chunking.horizon;
  const bool sequence = chunking.mode == ChunkMode::Sequence;
  DemoSamples samples;
  samples.heads = sequence ? h : 1;
  samples.choices = static_cast<int>(kNumPrimitives);
  const auto mask_row = static_cast<std::size_t>(samples.heads * samples.choices);

  auto parking = std::make_unique<ParkingEnv>(worlds, env);
  ParkingEnv* inner = parking.get();
  ActionChunking wrapped(std::move(parking), chunking);
  StepResult r;
  for (std::size_t d = 0; d < demos.size(); ++d) {
    const Demonstration& demo = demos[d];
    const auto found = index_of.find(demo.scenario);
    if (found == index_of.end()) {
      fail(static_cast<int>(d), "scenario " + demo.scenario + " is not loaded");
      continue;
    }
    const std::vector<int> actions = canonical_actions(demo, env);
    const int n = static_cast<int>(actions.size());
    if (!sequence) {
      bool fits = true;
      for (int k = 0; k < n && fits; k += h)
        for (int j = k + 1; j < std::min(n, k + h); ++j) fits = fits && actions[j] == actions[k];
      if (!fits) {
        fail(static_cast<int>(d), "not made of repeated-action chunks");
        continue;
      }
    }
    inner->set_max_episode_steps(n + h);
    ResetOptions reset;
    reset.scenario_index = found->second;
    reset.start = demo.start.pose;
    reset.start_steer_rad = demo.start.steer_rad;
    try {
      wrapped.reset(0, reset, r);
    } catch (const Error& e) {
      fail(static_cast<int>(d), e.what());
      continue;
    }
    const std::size_t first = samples.observations.size();
    std::vector<double> rewards;
    std::vector<int> chunk(static_cast<std::size_t>(samples.heads));
    for (int k = 0; k < n && !r.terminated && !r.truncated; k += h) {
      samples.observations.push_back(r.observation);
      for (int j = 0; j < samples.heads; ++j)
        chunk[static_cast<std::size_t>(j)] =
            actions[static_cast<std::size_t>(std::min(n - 1, k + j))];
      samples.actions.insert(samples.actions.end(), chunk.begin(), chunk.end());
      samples.demo_index.push_back(static_cast<int>(d));
      if (wrapped.masks_actions()) {
        const std::size_t at = samples.masks.size();
        samples.masks.resize(at + mask_row);
        for (int j = 0; j < samples.heads; ++j)
          wrapped.action_mask(
              chunk.data(), j,
              samples.masks.data() + at +
                  static_cast<std::size_t>(j) * static_cast<std::size_t>(samples.choices));
      }
      wrapped.step(chunk.data(), r);
      rewards.push_back(r.reward);
    }
    if (r.info.outcome != Outcome::Goal) {
      samples.observations.resize(first);
      samples.actions.resize(first * static_cast<std::size_t>(samples.heads));
      samples.demo_index.resize(first);
      if (wrapped.masks_actions()) samples.masks.resize(first * mask_row);
      fail(static_cast<int>(d), std::string("replay ended in ") + to_string(r.info.outcome) +
                                    " after " + std::to_string(r.info.steps) + " steps");
      continue;
    }
    double to_go = 0.0;
    std::vector<float> returns(rewards.size());
    for (std::size_t k = rewards.size(); k-- > 0;) {
      to_go += rewards[k];
      returns[k] = static_cast<float>(to_go);
    }
    samples.returns.insert(samples.returns.end(), returns.begin(), returns.end());
  }
  return samples;
}

}  // namespace parkbench::rl

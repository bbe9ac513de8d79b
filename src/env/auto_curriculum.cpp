// Automatic curriculum: per-group stages, promotion / demotion / mastery rules and the
// scenario chooser and start sampler that carry them into the envs.
#include "parkbench/env/auto_curriculum.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/text_lines.hpp"
#include "parkbench/env/detail/format_steps.hpp"
#include "parkbench/env/vector_env.hpp"

namespace parkbench {
namespace {
using ::parkbench::detail::require;
}  // namespace

void AutoCurriculumConfig::validate() const {
  const std::string owner = "AutoCurriculumConfig";
  require(std::isfinite(lo) && lo >= 0.0 && lo <= 1.0, owner, "lo", lo, "must be in [0, 1]");
  require(std::isfinite(hi) && hi > lo && hi <= 1.0, owner, "hi", hi, "must be in (lo, 1]");
  require(window_episodes >= 1, owner, "window_episodes", window_episodes, "must be >= 1");
  require(min_episodes >= 0, owner, "min_episodes", min_episodes, "must be >= 0");
  require(std::isfinite(mastered_weight) && mastered_weight >= 0.0 && mastered_weight <= 1.0, owner,
          "mastered_weight", mastered_weight, "must be in [0, 1]");
  require(max_stage_episodes >= 0, owner, "max_stage_episodes", max_stage_episodes,
          "must be >= 0 (0: no cap)");
}

void SceneGroups::validate(std::size_t num_worlds) const {
  const std::string owner = "SceneGroups";
  require(!groups.empty(), owner, "groups.size()", groups.size(), "needs at least one group");
  require(scenario_group.size() == num_worlds, owner, "scenario_group.size()",
          scenario_group.size(),
          "must equal the number of worlds (" + std::to_string(num_worlds) + ")");
  std::vector<int> count(groups.size(), 0);
  for (std::size_t i = 0; i < scenario_group.size(); ++i) {
    const int g = scenario_group[i];
    require(g >= 0 && g < static_cast<int>(groups.size()), owner,
            "scenario_group[" + std::to_string(i) + "]", g, "is not a group index");
    ++count[static_cast<std::size_t>(g)];
  }
  std::map<std::string, std::vector<int>> levels;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    require(count[g] > 0, owner, "groups[" + std::to_string(g) + "] ('" + groups[g].name + "')", 0,
            "has no worlds");
    require(!groups[g].name.empty() && groups[g].name.find_first_of(" \n\t") == std::string::npos,
            owner, "groups[" + std::to_string(g) + "].name", groups[g].name,
            "must be non-empty and without white space");
    for (std::size_t h = 0; h < g; ++h)
      require(groups[h].name != groups[g].name, owner, "groups[" + std::to_string(g) + "].name",
              groups[g].name, "is not unique");
    levels[groups[g].family].push_back(groups[g].level);
  }
  for (auto& [family, list] : levels) {
    std::sort(list.begin(), list.end());
    for (std::size_t k = 0; k < list.size(); ++k)
      require(list[k] == static_cast<int>(k), owner, "levels of family '" + family + "'", list[k],
              "must be 0, 1, 2, ... (one group per level)");
  }
}

SceneGroups SceneGroups::single(std::size_t num_worlds, const std::string& name) {
  SceneGroups g;
  g.groups.push_back({name, name, 0});
  g.scenario_group.assign(num_worlds, 0);
  return g;
}

std::string GroupEvent::message() const {
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.2f", success_rate);
  std::string what;
  switch (kind) {
    case Kind::Promoted:
    case Kind::Demoted:
      what = "stage " + std::to_string(from_stage) + " -> " + std::to_string(to_stage);
      break;
    case Kind::Mastered:
      what = "mastered at stage " + std::to_string(to_stage);
      break;
    case Kind::Unmastered:
      what = "no longer mastered (stage " + std::to_string(to_stage) + ")";
      break;
    case Kind::Unlocked:
      what = "unlocked";
      break;
  }
  return "auto curriculum: " + name + " " + what + " at " + detail::format_steps(env_steps) +
         " steps (success " + rate + ")";
}

AutoCurriculum::AutoCurriculum(AutoCurriculumConfig config, CurriculumConfig curriculum,
                               SceneGroups groups)
    : config_(config), curriculum_(std::move(curriculum)), groups_(std::move(groups)) {
  config_.validate();
  curriculum_.validate();
  groups_.validate(groups_.scenario_group.size());
  members_.assign(groups_.groups.size(), {});
  for (std::size_t i = 0; i < groups_.scenario_group.size(); ++i)
    members_[static_cast<std::size_t>(groups_.scenario_group[i])].push_back(static_cast<int>(i));
  state_.assign(groups_.groups.size(), GroupState{});
  successes_.assign(groups_.groups.size(), 0);
  for (std::size_t g = 0; g < groups_.groups.size(); ++g)
    state_[g].unlocked = groups_.groups[g].level == 0;
}

void AutoCurriculum::record_episode(int scenario_index, bool success) {
  if (scenario_index < 0 || scenario_index >= static_cast<int>(groups_.scenario_group.size()))
    throw Error(detail::field_message("AutoCurriculum", "scenario_index", scenario_index,
                                      "is not a world of this curriculum"));
  const auto g =
      static_cast<std::size_t>(groups_.scenario_group[static_cast<std::size_t>(scenario_index)]);
  GroupState& s = state_[g];
  s.window.push_back(success ? 1 : 0);
  successes_[g] += success ? 1 : 0;
  if (static_cast<int>(s.window.size()) > config_.window_episodes) {
    successes_[g] -= s.window.front();
    s.window.erase(s.window.begin());
  }
  ++s.episodes;
  ++s.episodes_in_stage;
}

double AutoCurriculum::success_rate(int group) const {
  const auto g = static_cast<std::size_t>(group);
  return state_[g].window.empty()
             ? 0.0
             : static_cast<double>(successes_[g]) / static_cast<double>(state_[g].window.size());
}

int AutoCurriculum::window_size(int group) const {
  return static_cast<int>(state_[static_cast<std::size_t>(group)].window.size());
}

std::vector<GroupEvent> AutoCurriculum::update(std::int64_t env_steps) {
  std::vector<GroupEvent> events;
  const int last = num_stages();
  for (int g = 0; g < num_groups(); ++g) {
    GroupState& s = state_[static_cast<std::size_t>(g)];
    if (!s.unlocked) continue;
    const bool measured = static_cast<int>(s.window.size()) >= config_.window_episodes &&
                          s.episodes_in_stage >= config_.min_episodes;
    if (!measured) continue;
    const double rate = success_rate(g);
    GroupEvent e;
    e.group = g;
    e.name = groups_.groups[static_cast<std::size_t>(g)].name;
    e.from_stage = s.stage;
    e.success_rate = rate;
    e.env_steps = env_steps;
    bool changed_stage = false;
    const bool capped = config_.max_stage_episodes > 0 &&
                        s.episodes_in_stage >= config_.max_stage_episodes && rate >= config_.lo;
    if (rate >= config_.hi || capped) {
      if (s.stage < last) {
        e.kind = GroupEvent::Kind::Promoted;
        ++s.stage;
        changed_stage = true;
      } else if (!s.mastered) {
        e.kind = GroupEvent::Kind::Mastered;
        s.mastered = true;
      } else {
        continue;
      }
    } else if (rate < config_.lo) {
      if (s.mastered) {
        // A mastered group that forgot is first sampled at full weight again, at its stage.
        e.kind = GroupEvent::Kind::Unmastered;
        s.mastered = false;
        changed_stage = true;  // a fresh window: judge it on what it does from now on
      } else if (s.stage > 1) {
        e.kind = GroupEvent::Kind::Demoted;
        --s.stage;
        changed_stage = true;
      } else {
        continue;
      }
    } else {
      continue;
    }
    if (changed_stage) {
      s.window.clear();
      successes_[static_cast<std::size_t>(g)] = 0;
      s.episodes_in_stage = 0;
    }
    e.to_stage = s.stage;
    events.push_back(e);
  }
  // Unlock: the next level of a family once its level is mastered (never locked again).
  for (int g = 0; g < num_groups(); ++g) {
    const SceneGroup& group = groups_.groups[static_cast<std::size_t>(g)];
    GroupState& s = state_[static_cast<std::size_t>(g)];
    if (s.unlocked) continue;
    for (int h = 0; h < num_groups(); ++h) {
      const SceneGroup& easier = groups_.groups[static_cast<std::size_t>(h)];
      if (easier.family == group.family && easier.level + 1 == group.level &&
          state_[static_cast<std::size_t>(h)].mastered) {
        s.unlocked = true;
        GroupEvent e;
        e.kind = GroupEvent::Kind::Unlocked;
        e.group = g;
        e.name = group.name;
        e.from_stage = e.to_stage = s.stage;
        e.success_rate = success_rate(h);
        e.env_steps = env_steps;
        events.push_back(e);
      }
    }
  }
  return events;
}

std::vector<double> AutoCurriculum::weights() const {
  std::vector<double> w(state_.size(), 0.0);
  for (std::size_t g = 0; g < state_.size(); ++g)
    if (state_[g].unlocked) w[g] = state_[g].mastered ? config_.mastered_weight : 1.0;
  return w;
}

std::vector<double> AutoCurriculum::shares() const {
  std::vector<double> w = weights();
  double total = 0.0;
  for (double x : w) total += x;
  for (double& x : w) x = total > 0.0 ? x / total : 1.0 / static_cast<double>(w.size());
  return w;
}

ScenarioChooser AutoCurriculum::make_chooser() const {
  // Cumulative weights; all zero (everything mastered with mastered_weight 0): uniform groups.
  std::vector<double> cumulative;
  double total = 0.0;
  for (double x : weights()) cumulative.push_back(total += x);
  if (total <= 0.0) {
    total = 0.0;
    for (double& c : cumulative) c = total += 1.0;
  }
  return [cumulative = std::move(cumulative), total, members = members_](Rng& rng) {
    const double u = rng.uniform() * total;
    std::size_t g = static_cast<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    g = std::min(g, cumulative.size() - 1);
    // Skip zero-weight groups that upper_bound can land on only through rounding at the top.
    while (g > 0 && cumulative[g] == cumulative[g - 1]) --g;
    const auto& list = members[g];
    return list[static_cast<std::size_t>(rng.below(list.size()))];
  };
}

void AutoCurriculum::apply(ParkingEnv& env) const {
  std::vector<int> world_stage(groups_.scenario_group.size(), 1);
  std::vector<int> limits(groups_.scenario_group.size(), 1);
  for (std::size_t i = 0; i < world_stage.size(); ++i) {
    world_stage[i] = state_[static_cast<std::size_t>(groups_.scenario_group[i])].stage;
    limits[i] = curriculum_.stages[static_cast<std::size_t>(world_stage[i] - 1)].max_episode_steps;
  }
  // As make_start_sampler, with the stage looked up per world.
  env.set_start_sampler(
      [stages = curriculum_.stages, rollout = curriculum_.rollout,
       replay = curriculum_.replay_fraction, world_stage, demos = demos_, recovery = recovery_,
       recovery_fraction = recovery_fraction_](const World& world, int scenario_index, Rng& rng) {
        if (recovery) {
          const std::vector<VehicleState>& starts =
              (*recovery)[static_cast<std::size_t>(scenario_index)];
          if (!starts.empty() && rng.uniform() < recovery_fraction)
            return starts[static_cast<std::size_t>(rng.below(starts.size()))];
        }
        std::size_t s =
            static_cast<std::size_t>(world_stage[static_cast<std::size_t>(scenario_index)] - 1);
        if (s > 0 && replay > 0.0 && rng.uniform() < replay)
          s = static_cast<std::size_t>(rng.below(s));
        if (stages[s].mode == StartMode::Demonstration)
          return demonstration_start(world, scenario_index, stages[s], rollout, demos.get(), rng);
        return rollout_from_target(world, stages[s], rollout, rng);
      });
  env.set_scenario_step_limits(std::move(limits));
  env.set_scenario_chooser(make_chooser());
}

void AutoCurriculum::set_recovery_starts(std::shared_ptr<const RecoveryStarts> starts,
                                         double fraction) {
  const std::string owner = "AutoCurriculum::set_recovery_starts";
  require(std::isfinite(fraction) && fraction >= 0.0 && fraction <= 1.0, owner, "fraction",
          fraction, "must lie in [0, 1]");
  if (starts)
    require(starts->size() == groups_.scenario_group.size(), owner, "starts.size()", starts->size(),
            "must equal the curriculum's worlds (" + std::to_string(groups_.scenario_group.size()) +
                ")");
  recovery_ = std::move(starts);
  recovery_fraction_ = fraction;
}

void AutoCurriculum::apply(VectorEnv& envs) const {
  for (int i = 0; i < envs.num_envs(); ++i) {
    ParkingEnv& env = parking_env_at(envs, i, "AutoCurriculum::apply");
    if (env.worlds().size() != groups_.scenario_group.size())
      throw Error("AutoCurriculum::apply: env " + std::to_string(i) + " has " +
                  std::to_string(env.worlds().size()) + " worlds, the curriculum " +
                  std::to_string(groups_.scenario_group.size()));
    apply(env);
  }
}

std::vector<GroupState> AutoCurriculum::state() const { return state_; }

void AutoCurriculum::restore(const std::vector<GroupState>& state) {
  const std::string owner = "AutoCurriculum state";
  require(state.size() == state_.size(), owner, "groups", state.size(),
          "must equal this curriculum's groups (" + std::to_string(state_.size()) + ")");
  for (std::size_t g = 0; g < state.size(); ++g) {
    const std::string field = "groups[" + std::to_string(g) + "]";
    require(state[g].stage >= 1 && state[g].stage <= num_stages(), owner, field + ".stage",
            state[g].stage, "out of range for this curriculum");
    require(state[g].window.size() <= static_cast<std::size_t>(config_.window_episodes), owner,
            field + ".window.size()", state[g].window.size(), "exceeds window_episodes");
    require(state[g].episodes >= 0 && state[g].episodes_in_stage >= 0 &&
                state[g].episodes_in_stage <= state[g].episodes,
            owner, field + ".episodes_in_stage", state[g].episodes_in_stage,
            "must be in [0, episodes]");
  }
  state_ = state;
  for (std::size_t g = 0; g < state_.size(); ++g) {
    successes_[g] = 0;
    for (std::uint8_t x : state_[g].window) successes_[g] += x ? 1 : 0;
  }
}

std::string AutoCurriculum::serialize_state() const {
  std::string text;
  for (std::size_t g = 0; g < state_.size(); ++g) {
    const GroupState& s = state_[g];
    std::string window;
    for (std::uint8_t x : s.window) window += x ? '1' : '0';
    if (window.empty()) window = "-";
    text += groups_.groups[g].name + " " + std::to_string(s.stage) + " " +
            (s.unlocked ? "1" : "0") + " " + (s.mastered ? "1" : "0") + " " +
            std::to_string(s.episodes) + " " + std::to_string(s.episodes_in_stage) + " " + window +
            "\n";
  }
  return text;
}

void AutoCurriculum::restore_serialized(const std::string& text, const std::string& context) {
  std::vector<GroupState> state;
  for_each_line(text, [&](int number, const std::string& line) {
    std::istringstream fields(line);
    std::string name, window;
    int unlocked = -1, mastered = -1;
    GroupState s;
    const auto at = context + ": auto curriculum line " + std::to_string(number);
    if (!(fields >> name >> s.stage >> unlocked >> mastered >> s.episodes >> s.episodes_in_stage >>
          window) ||
        (unlocked != 0 && unlocked != 1) || (mastered != 0 && mastered != 1))
      throw Error(at +
                  " is not 'name stage unlocked mastered episodes episodes_in_stage "
                  "window': '" +
                  line + "'");
    const std::size_t g = state.size();
    if (g >= groups_.groups.size() || groups_.groups[g].name != name)
      throw Error(at + ": group '" + name + "' where this run has " +
                  (g < groups_.groups.size() ? "'" + groups_.groups[g].name + "'"
                                             : std::string("no more groups")) +
                  " (the scene sources changed?)");
    s.unlocked = unlocked == 1;
    s.mastered = mastered == 1;
    if (window != "-")
      for (char c : window) {
        if (c != '0' && c != '1') throw Error(at + ": window '" + window + "' is not a 0/1 string");
        s.window.push_back(c == '1' ? 1 : 0);
      }
    state.push_back(std::move(s));
  });
  try {
    restore(state);
  } catch (const Error& e) {
    throw Error(context + ": " + e.message());
  }
}

}  // namespace parkbench

#pragma once
// Automatic curriculum (the paper's future work, section 6): instead of one fixed list of stages
// for all scenes, every scene group (a generator family x level, or a scenario folder) has its
// own curriculum stage, moved by the success measured on that group, and the trainer draws its
// episodes from the groups where there is something to learn. docs/generalist.md has the rules.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench {

class VectorEnv;

struct AutoCurriculumConfig {
  bool enabled{false};  //!< off: the fixed CurriculumScheduler drives every scene
  //! A group whose window success falls below lo goes back one stage (a mastered one first
  //! loses its mastery); lo and hi bound the band the trainer samples in.
  double lo{0.3};
  double hi{0.8};  //!< window success that promotes a group (masters it at its last stage)
  int window_episodes{100};  //!< per-group success window [episodes]
  int min_episodes{100};     //!< episodes in a group's stage before it may move [episodes]
  //! Sampling weight of a mastered group, against forgetting (a learning group has weight 1,
  //! a locked one 0).
  double mastered_weight{0.1};
  //! A group that has run this many episodes in its stage with a window success of at least lo
  //! moves on as if it had reached hi (promoted, or mastered at the last stage), so that a
  //! plateau below hi cannot hold a family's harder levels back for ever. 0 = no cap [episodes].
  int max_stage_episodes{0};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("enabled", self.enabled);
    v.field("lo", self.lo);
    v.field("hi", self.hi);
    v.field("window_episodes", self.window_episodes);
    v.field("min_episodes", self.min_episodes);
    v.field("mastered_weight", self.mastered_weight);
    v.field("max_stage_episodes", self.max_stage_episodes);
  }
  void validate() const;  //!< throws parkbench::Error naming the field
};

//! One group of scenes: its name (for logs and the checkpoint), its family and its level's rank
//! in the family (0 = the easiest). A family's level k + 1 is unlocked once level k is mastered.
struct SceneGroup {
  std::string name;    //!< e.g. "rear_in/easy"
  std::string family;  //!< groups of one family share it
  int level{0};        //!< rank within the family, 0 first
};

//! The groups of a WorldSet: `scenario_group[i]` is the group of world i.
struct SceneGroups {
  std::vector<SceneGroup> groups;
  std::vector<int> scenario_group;
  bool empty() const { return groups.empty(); }
  //! Throws parkbench::Error unless every world has a valid group, every group has a world,
  //! names are unique and each family's levels are 0, 1, 2, ...
  void validate(std::size_t num_worlds) const;
  //! One group named `name` holding all `num_worlds` worlds.
  static SceneGroups single(std::size_t num_worlds, const std::string& name = "all");
};

//! Checkpointable state of one group.
struct GroupState {
  int stage{1};  //!< 1-based
  bool unlocked{false};
  bool mastered{false};
  std::int64_t episodes{0};  //!< episodes finished in the group, all stages
  std::int64_t episodes_in_stage{0};
  std::vector<std::uint8_t> window{};  //!< recent outcomes (1 = success), oldest first
};

//! A stage change or a change of a group's status, for the log.
struct GroupEvent {
  enum class Kind { Promoted, Demoted, Mastered, Unmastered, Unlocked };
  Kind kind{Kind::Promoted};
  int group{0};
  std::string name;
  int from_stage{1};
  int to_stage{1};
  double success_rate{0.0};  //!< the window success that decided it
  std::int64_t env_steps{0};
  std::string message()
      const;  //!< "auto curriculum: rear_in/easy stage 2 -> 3 at 1.2M steps (success 0.81)"
};

//! Per world (index into the env's WorldSet), extra start states.
using RecoveryStarts = std::vector<std::vector<VehicleState>>;

//! Per-group stages and weights. Not thread-safe: record episodes and update() on the
//! learner's thread, between vector-env steps; apply() hands each env an immutable copy of the
//! stages and weights, so envs stepping on other threads never see a change mid-step.
class AutoCurriculum {
public:
  //! Throws parkbench::Error on an invalid config, curriculum or grouping.
  AutoCurriculum(AutoCurriculumConfig config, CurriculumConfig curriculum, SceneGroups groups);

  int num_groups() const { return static_cast<int>(groups_.groups.size()); }
  int num_stages() const { return static_cast<int>(curriculum_.stages.size()); }
  const SceneGroups& groups() const { return groups_; }
  const AutoCurriculumConfig& config() const { return config_; }

  //! An episode of world `scenario_index` ended (with success or not).
  void record_episode(int scenario_index, bool success);
  //! Applies the rules to every group, then unlocks the next level of each family whose
  //! level is mastered; returns what changed (empty: nothing). Deterministic.
  std::vector<GroupEvent> update(std::int64_t env_steps);

  int stage(int group) const { return state_[static_cast<std::size_t>(group)].stage; }
  bool unlocked(int group) const { return state_[static_cast<std::size_t>(group)].unlocked; }
  bool mastered(int group) const { return state_[static_cast<std::size_t>(group)].mastered; }
  double success_rate(int group) const;  //!< window success (0 if empty)
  int window_size(int group) const;
  //! Sampling weight per group: 0 locked, mastered_weight mastered, 1 otherwise.
  std::vector<double> weights() const;
  //! Share of episodes each group gets (weights normalised; all zero: uniform).
  std::vector<double> shares() const;

  //! Sets each ParkingEnv's scenario chooser (group by weight, then a world of it uniformly),
  //! start sampler (each world's group stage, with the curriculum's replay fraction) and
  //! per-world step limits (its group stage's). Acts from the next reset on.
  void apply(VectorEnv& envs) const;
  void apply(ParkingEnv& env) const;
  void set_demonstrations(std::shared_ptr<const DemonstrationStates> demos) {
    demos_ = std::move(demos);
  }
  //! Per world, states to start from besides its stage's spawns (DAgger's recovery states): an
  //! episode of a world that has some starts at one of them, drawn uniformly, with probability
  //! `fraction`; worlds without any draw exactly as before. Acts from the next apply().
  void set_recovery_starts(std::shared_ptr<const RecoveryStarts> starts, double fraction);

  std::vector<GroupState> state() const;
  //! Throws parkbench::Error on a state that does not fit (group count, stage range, window).
  void restore(const std::vector<GroupState>& state);

  //! Text form for checkpoints: one line per group, "name stage unlocked mastered episodes
  //! episodes_in_stage window" (window as a 0/1 string, "-" when empty).
  std::string serialize_state() const;
  //! Restores from serialize_state() text; errors name `context`, the line and the field.
  void restore_serialized(const std::string& text, const std::string& context);

private:
  ScenarioChooser make_chooser() const;

  AutoCurriculumConfig config_;
  CurriculumConfig curriculum_;
  SceneGroups groups_;
  std::vector<std::vector<int>> members_;  // worlds of each group, ascending
  std::vector<GroupState> state_;
  std::vector<int> successes_;  // per group, in the window
  std::shared_ptr<const DemonstrationStates> demos_;
  std::shared_ptr<const RecoveryStarts> recovery_;
  double recovery_fraction_{0.0};
};

}  // namespace parkbench

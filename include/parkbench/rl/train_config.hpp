#pragma once
// Everything one training run needs (paper appendix F, Algorithm 1): the simulator, the chunking
// wrapper, the curriculum, the network, PPO and the run's own settings.
#include <cstdint>
#include <string>

#include "parkbench/core/field_table.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/auto_curriculum.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/rl/network_config.hpp"
#include "parkbench/rl/ppo_config.hpp"
#include "parkbench/rl/scene_sources.hpp"

namespace parkbench::rl {

//! Validation during training (model selection on generated validation scenes only): every
//! `every_updates` updates the greedy policy drives each validation scene from its logged start.
struct ValidationConfig {
  SceneSources scenes{};        //!< generated sets with seeds in the validation range only
  int every_updates{0};         //!< period [updates]; 0 = no validation
  int max_episode_steps{1000};  //!< step limit of a validation episode [primitive steps]
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.object("scenes", self.scenes);
    v.field("every_updates", self.every_updates);
    v.field("max_episode_steps", self.max_episode_steps);
  }
  //! The trainer validates on the scenes it is given (Trainer::set_validation_scenes);
  //! parkbench_train gives it `scenes`.
  bool enabled() const { return every_updates > 0; }
  void validate() const;
};

//! The expert phases before PPO, run by parkbench_train when `enabled`: demonstrations from
//! the primitive A* expert (train/demonstration_search.hpp) on every training scene, cached
//! in the run folder in parts of `part_scenes` scenes, then behaviour cloning on them.
struct ExpertConfig {
  bool enabled{false};
  int extra_per_scenario{2};        //!< searches from perturbed states per scene
  double start_share{0.5};          //!< share of those around the logged start
  double perturb_xy_m{0.3};         //!< uniform shift in x and y, +- [m]
  double perturb_heading_deg{6.0};  //!< uniform heading change, +- [deg]
  std::uint64_t seed{1};            //!< perturbations; part k uses seed + k
  int threads{2};                   //!< search threads (results do not depend on it)
  int part_scenes{50};              //!< scenes per cached part file: the resume granularity
  int bc_epochs{40};                //!< behaviour-cloning epochs (0 = no cloning)
  double bc_learning_rate{1e-3};    //!< behaviour-cloning Adam step size
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("enabled", self.enabled);
    v.field("extra_per_scenario", self.extra_per_scenario);
    v.field("start_share", self.start_share);
    v.field("perturb_xy_m", self.perturb_xy_m);
    v.field("perturb_heading_deg", self.perturb_heading_deg);
    v.field("seed", self.seed);
    v.field("threads", self.threads);
    v.field("part_scenes", self.part_scenes);
    v.field("bc_epochs", self.bc_epochs);
    v.field("bc_learning_rate", self.bc_learning_rate);
  }
  void validate() const;
};

//! DAgger rounds during PPO, run by parkbench_train's pipeline when `every_updates` > 0: every
//! that many updates the current policy plans greedily from each training scene's logged start,
//! and the expert (train/demonstration_search.hpp) searches from `states_per_failure` states
//! of each failed rollout, spread evenly before its end; its demonstrations join the cloning
//! term's samples (ppo.bc_coef) for the rest of the run. Each round is cached in the run folder
//! (dagger/round_UUUUUUUU.json), so a resumed run aggregates exactly the same demonstrations.
struct DaggerConfig {
  int every_updates{0};         //!< updates between rounds (0 = no DAgger)
  int states_per_failure{3};    //!< expert searches per failed rollout
  int max_searches{300};        //!< per round; failed scenes are thinned evenly to fit
  int max_episode_steps{1000};  //!< primitive steps of each policy rollout
  int threads{2};               //!< search threads (results do not depend on it)
  //! Share of the episodes of a training scene with recovery states (the states its rounds'
  //! searches started from, on the policy's failed rollouts) that start at one of them, so that
  //! PPO practises them too; 0: the rounds feed the cloning term only. Needs auto_curriculum.
  double start_fraction{0.0};
  bool enabled() const { return every_updates > 0; }
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("every_updates", self.every_updates);
    v.field("states_per_failure", self.states_per_failure);
    v.field("max_searches", self.max_searches);
    v.field("max_episode_steps", self.max_episode_steps);
    v.field("threads", self.threads);
    // Written only when set, so that the configs and sources.json of earlier runs keep their bytes.
    v.field("start_fraction", self.start_fraction, config::written_if(self.start_fraction != 0.0));
  }
  void validate() const;
};

struct TrainConfig {
  EnvConfig env{};                  //!< the simulator (max_episode_steps: set per stage)
  ActionChunkingConfig chunking{};  //!< h = 4, Sequence (paper 4.1); horizon 1 = no chunking
  CurriculumConfig curriculum{};    //!< 8 stages, success-rate promotion
  //! The network's architecture. Its observation sizes (ego_dim, max_points, point_dim) and
  //! action sizes (action_heads, action_choices) are overwritten from the env's spaces.
  NetworkConfig network{};
  PpoConfig ppo{};
  int num_envs{8};                           //!< parallel environments (VectorEnv)
  int num_threads{2};                        //!< threads stepping them, caller included
  std::int64_t total_env_steps{20'000'000};  //!< training budget [primitive env steps]
  std::uint64_t seed{0};                     //!< one seed for the network, the envs and PPO
  //! Checkpoint period [updates]; envs are re-seeded at each of these boundaries (also when no
  //! checkpoint is saved) so that a resumed run is bit-identical (docs/training.md). 0 = never.
  int checkpoint_every{50};
  int start_stage{1};  //!< curriculum stage to begin in (1-based)
  //! Demonstrations file (parkbench_demos) that Demonstration curriculum stages spawn on;
  //! empty: none (those stages then fall back to rollouts).
  std::string demonstrations{};
  //! Not in the paper: the scenes to train on (parkbench_train then needs no --scenarios).
  //! Generated sets must use training seeds (parkbench::kTrainSeedBegin ..).
  SceneSources scenes{};
  ValidationConfig validation{};
  ExpertConfig expert{};
  DaggerConfig dagger{};
  //! Per-scene-group stages instead of one stage for all (auto_curriculum.hpp).
  AutoCurriculumConfig auto_curriculum{};

  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    using config::written_if;
    v.object("env", self.env);
    v.object("chunking", self.chunking);
    v.object("curriculum", self.curriculum);
    v.object("network", self.network);
    v.object("ppo", self.ppo);
    v.field("num_envs", self.num_envs);
    v.field("num_threads", self.num_threads);
    v.field("total_env_steps", self.total_env_steps);
    v.field("seed", self.seed);
    v.field("checkpoint_every", self.checkpoint_every);
    v.field("start_stage", self.start_stage);
    // The optional sections only where used, so that older configs write what they always did.
    v.field("demonstrations", self.demonstrations, written_if(!self.demonstrations.empty()));
    v.object("scenes", self.scenes, written_if(!self.scenes.empty()));
    v.object("validation", self.validation,
             written_if(self.validation.every_updates > 0 || !self.validation.scenes.empty()));
    v.object("expert", self.expert, written_if(self.expert.enabled));
    v.object("dagger", self.dagger, written_if(self.dagger.enabled()));
    v.object("auto_curriculum", self.auto_curriculum, written_if(self.auto_curriculum.enabled));
  }

  //! Throws parkbench::Error naming the field and value; also validates the nested configs.
  void validate() const;
};

//! The network config a trainer builds: `config.network`'s architecture with the observation
//! and action sizes of the (wrapped) env's spaces.
NetworkConfig effective_network_config(const TrainConfig& config, const ObservationSpace& obs,
                                       const ActionSpace& actions);

}  // namespace parkbench::rl

#pragma once
// Everything one training run needs (paper appendix F, Algorithm 1): the simulator, the chunking
// wrapper, the curriculum, the network, PPO and the run's own settings.
#include <cstdint>
#include <string>

#include "parkbench/curriculum.hpp"
#include "parkbench/env.hpp"
#include "parkbench/rl/network_config.hpp"
#include "parkbench/rl/ppo_config.hpp"
#include "parkbench/wrappers/action_chunking.hpp"

namespace parkbench::rl {

struct TrainConfig {
  EnvConfig env {};                    //!< the simulator (max_episode_steps: set per stage)
  ActionChunkingConfig chunking {};    //!< h = 4, Sequence (paper 4.1); horizon 1 = no chunking
  CurriculumConfig curriculum {};      //!< 8 stages, success-rate promotion
  //! The network's architecture. Its observation sizes (ego_dim, max_points, point_dim) and
  //! action sizes (action_heads, action_choices) are overwritten from the env's spaces.
  NetworkConfig network {};
  PpoConfig ppo {};
  int num_envs {8};                    //!< parallel environments (VectorEnv)
  int num_threads {2};                 //!< threads stepping them, caller included
  std::int64_t total_env_steps {20'000'000};  //!< training budget [primitive env steps]
  std::uint64_t seed {0};              //!< one seed for the network, the envs and PPO
  //! Checkpoint period [updates]; envs are re-seeded at each of these boundaries (also when no
  //! checkpoint is saved) so that a resumed run is bit-identical (docs/training.md). 0 = never.
  int checkpoint_every {50};
  int start_stage {1};                 //!< curriculum stage to begin in (1-based)
  //! Demonstrations file (parkbench_demos) that Demonstration curriculum stages spawn on;
  //! empty: none (those stages then fall back to rollouts).
  std::string demonstrations {};

  //! Throws parkbench::Error naming the field and value; also validates the nested configs.
  void validate() const;
};

//! The network config a trainer builds: `config.network`'s architecture with the observation
//! and action sizes of the (wrapped) env's spaces.
NetworkConfig effective_network_config(const TrainConfig& config, const ObservationSpace& obs,
                                       const ActionSpace& actions);

}  // namespace parkbench::rl

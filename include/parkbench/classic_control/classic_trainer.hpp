#pragma once
// PPO on the classic-control tasks (CartPole-v1, Acrobot-v1) with Stable-Baselines3's semantics,
// to check our PPO against the RL Baselines3 Zoo's published results (docs/ppo_check.md). It
// uses the same parts as the parking Trainer (rl::Ppo, rl::RolloutBuffer, rl::PolicyNetwork in
// its MlpPolicy form: max_points = 0, VectorEnv) and adds what SB3's PPO.learn() does around
// them for these tasks: VecNormalize (running observation and return normalisation), the
// truncation bootstrap, and the lin_ schedules driven by progress_remaining.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/classic_control/acrobot.hpp"
#include "parkbench/classic_control/cartpole.hpp"
#include "parkbench/core/field_table.hpp"
#include "parkbench/rl/network_config.hpp"
#include "parkbench/rl/policy_network.hpp"
#include "parkbench/rl/ppo.hpp"
#include "parkbench/rl/running_mean_std.hpp"

namespace parkbench::classic_control {

//! The environments this module provides, by their --env name.
const std::vector<std::string>& env_names();  //!< {"cartpole", "acrobot"}
//! Gymnasium's id of an env name ("cartpole" -> "CartPole-v1").
std::string gym_id(const std::string& env);

//! SB3's PPO defaults (v2.x): n_steps 2048, batch 64, 10 epochs, gamma 0.99, lambda 0.95,
//! clip 0.2, no entropy bonus, vf_coef 0.5, max_grad_norm 0.5, lr 3e-4, constant schedules.
rl::PpoConfig sb3_ppo_defaults();

struct ClassicTrainConfig {
  std::string env{"cartpole"};  //!< "cartpole" or "acrobot"
  CartPoleConfig cartpole{};    //!< used when env = "cartpole"
  AcrobotConfig acrobot{};      //!< used when env = "acrobot"
  //! Trunk architecture (SB3 MlpPolicy: pi = vf = [64, 64], tanh); the observation and action
  //! sizes are set from the env, max_points = 0.
  rl::NetworkConfig network{};
  rl::PpoConfig ppo{sb3_ppo_defaults()};
  int num_envs{8};                        //!< parallel envs (Zoo: n_envs)
  int num_threads{1};                     //!< threads stepping them (these envs are cheap)
  std::int64_t total_env_steps{100'000};  //!< budget [env steps] (Zoo: n_timesteps)
  std::uint64_t seed{0};                  //!< network, envs, PPO and evaluation
  //! VecNormalize (Zoo: normalize: true sets both, with gamma = ppo.gamma).
  bool normalize_observations{false};
  bool normalize_rewards{false};
  double clip_observations{10.0};         //!< VecNormalize clip_obs
  double clip_rewards{10.0};              //!< VecNormalize clip_reward
  int eval_episodes{20};                  //!< episodes of the final (and periodic) evaluation
  std::int64_t eval_every_steps{10'000};  //!< periodic evaluation period [env steps]; 0 = none

  //! Throws parkbench::Error naming the field and value (also the nested configs).
  void validate() const;
  //! The Zoo's hyper-parameters (hyperparams/ppo.yml) for `env`; configs/<env>.json holds the
  //! same values. Throws parkbench::Error for an unknown env.
  static ClassicTrainConfig zoo(const std::string& env);

  //! The JSON form (classic_config_json.hpp); only the chosen env's section is written.
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("env", self.env);
    v.object("cartpole", self.cartpole, config::written_if(self.env == "cartpole"));
    v.object("acrobot", self.acrobot, config::written_if(self.env == "acrobot"));
    v.object("network", self.network);
    v.object("ppo", self.ppo);
    v.field("num_envs", self.num_envs);
    v.field("num_threads", self.num_threads);
    v.field("total_env_steps", self.total_env_steps);
    v.field("seed", self.seed);
    v.field("normalize_observations", self.normalize_observations);
    v.field("normalize_rewards", self.normalize_rewards);
    v.field("clip_observations", self.clip_observations);
    v.field("clip_rewards", self.clip_rewards);
    v.field("eval_episodes", self.eval_episodes);
    v.field("eval_every_steps", self.eval_every_steps);
  }
};

//! Builds one env of `config.env` (throws parkbench::Error for an unknown name).
std::unique_ptr<Environment> make_classic_env(const ClassicTrainConfig& config);

struct ClassicEval {
  int episodes{0};
  double mean_return{0.0};  //!< undiscounted, raw rewards
  double std_return{0.0};   //!< population standard deviation (as SB3's evaluate_policy)
  double mean_length{0.0};  //!< [steps]
};

//! What the progress callback sees after each PPO update.
struct ClassicProgress {
  std::int64_t update{0};
  std::int64_t env_steps{0};
  std::int64_t episodes{0};        //!< training episodes finished so far
  int rollout_episodes{0};         //!< of them, during this update's rollout
  double mean_return{0.0};         //!< their mean raw return (NaN if none)
  double mean_length{0.0};         //!< their mean length (NaN if none)
  double progress_remaining{1.0};  //!< SB3's, after this rollout
  double elapsed_s{0.0};
  bool evaluated{false};  //!< an evaluation ran after this update
  ClassicEval eval{};     //!< valid when evaluated
  rl::UpdateStats ppo{};
};

class ClassicTrainer {
public:
  //! Validates `config` and builds envs, network and optimiser, all seeded from config.seed.
  explicit ClassicTrainer(const ClassicTrainConfig& config);
  ~ClassicTrainer();
  ClassicTrainer(const ClassicTrainer&) = delete;
  ClassicTrainer& operator=(const ClassicTrainer&) = delete;

  //! Trains for config.total_env_steps; `on_update` (may be empty) runs after every update.
  //! Returns the final evaluation (config.eval_episodes, greedy policy).
  ClassicEval train(const std::function<void(const ClassicProgress&)>& on_update = {});
  //! `episodes` episodes on a fresh env from `seed` with the greedy (arg-max) policy, the
  //! observation normalisation frozen, raw rewards. Does not touch the training state.
  ClassicEval evaluate(int episodes, std::uint64_t seed) const;

  const ClassicTrainConfig& config() const { return config_; }
  const rl::NetworkConfig& network_config() const { return network_config_; }
  const rl::PolicyNetwork& network() const { return *network_; }
  const rl::RunningMeanStd& observation_stats() const { return obs_rms_; }
  std::int64_t env_steps() const { return env_steps_; }
  //! The seed evaluate() uses in train() (derived from config.seed, apart from the training's).
  std::uint64_t eval_seed() const;

private:
  struct State;
  void collect_rollout();
  void normalize_observations(bool update);
  float normalize_reward(double reward) const;

  ClassicTrainConfig config_;
  rl::NetworkConfig network_config_;
  std::unique_ptr<State> state_;
  std::unique_ptr<rl::PolicyNetwork> network_;
  std::unique_ptr<rl::Ppo> ppo_;
  rl::RunningMeanStd obs_rms_, ret_rms_;
  std::int64_t env_steps_{0}, episodes_{0}, updates_{0};
  int rollout_episodes_{0};
  double rollout_return_{0.0}, rollout_length_{0.0};
};

}  // namespace parkbench::classic_control

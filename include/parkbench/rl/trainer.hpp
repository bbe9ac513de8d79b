#pragma once
// The training loop of paper appendix F (Algorithm 1): PPO on a VectorEnv of ParkingEnvs wrapped
// in ActionChunking, with the curriculum scheduler choosing the start poses. As ensmallen's
// optimisers, train() takes callbacks (logging, checkpointing, stopping, progress; see
// callbacks.hpp); the library itself never prints and never configures logging.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/env/auto_curriculum.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/env/vector_env.hpp"
#include "parkbench/mpi/communicator.hpp"
#include "parkbench/mpi/work_share.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/demonstration.hpp"
#include "parkbench/rl/policy_network.hpp"
#include "parkbench/rl/ppo.hpp"
#include "parkbench/rl/rollout_buffer.hpp"
#include "parkbench/rl/train_config.hpp"

namespace parkbench::rl {

//! One scene group of the automatic curriculum after an update.
struct GroupProgress {
  std::string name;
  int stage{1};
  double success_rate{0.0};  //!< window success
  int window{0};             //!< episodes in the window
  double share{0.0};         //!< share of new episodes it gets
  bool unlocked{false};
  bool mastered{false};
};

//! The latest validation (ValidationConfig): greedy success from each validation scene's start.
struct ValidationProgress {
  bool ran{false};                    //!< measured at this update
  std::int64_t update{0};             //!< update it was measured at (0: never yet)
  double success_rate{0.0};           //!< over all validation scenes
  std::vector<double> group_success;  //!< per validation group, in validation_groups() order
  bool new_best{false};               //!< this measurement beat every earlier one
  double best_success{-1.0};          //!< best so far (-1: none yet)
  std::int64_t best_update{0};        //!< update of the best
};

//! What a callback sees after each PPO update.
struct TrainProgress {
  std::int64_t update{0};           //!< updates done (1 after the first)
  std::int64_t env_steps{0};        //!< primitive env steps done
  std::int64_t total_env_steps{0};  //!< the budget
  std::int64_t episodes{0};         //!< finished episodes
  int stage{1};                     //!< curriculum stage (1-based) after this update
  double success_rate{0.0};         //!< curriculum window success rate
  int window{0};                    //!< episodes in that window
  int rollout_episodes{0};          //!< episodes finished during this update's rollout
  double mean_return{0.0};          //!< their mean undiscounted return (0 if none)
  double mean_length{0.0};          //!< their mean length [primitive steps] (0 if none)
  double steps_per_s{0.0};          //!< env steps / wall time of this update (collect + learn)
  double elapsed_s{0.0};            //!< wall time since train() began [s]
  double collect_s{0.0};            //!< wall time of this update's rollout collection [s]
  double learn_s{0.0};              //!< wall time of this update's PPO epochs [s]
  //! Of collect_s: the ranks' rollout exchange (0 in one process) [s]; ppo.exchange_s is
  //! learn_s's shard exchanges.
  double gather_s{0.0};
  //! Time left for the stage's budget (FixedSchedule) or else for the whole budget [s].
  double eta_s{0.0};
  bool promoted{false};  //!< the stage changed at this update
  UpdateStats ppo{};
  std::vector<GroupProgress> groups;  //!< automatic curriculum only, one per scene group
  ValidationProgress validation{};    //!< with ValidationConfig only
};

class Trainer;

//! What the config's demonstrations file gave the trainer at construction.
struct DemonstrationUse {
  int read{0};             //!< demonstrations in the file
  int start_paths{0};      //!< of them, free under the env's checker: Demonstration stage starts
  int cloned{0};           //!< of them, replayed to the goal: the cloning term's (ppo.bc_coef > 0)
  int cloning_samples{0};  //!< the chunked decisions the cloning term trains on
};

//! Outcome shares of an evaluation run (Trainer::evaluate).
struct EvalResult {
  int episodes{0};
  double success_rate{0.0};    //!< share that reached the goal
  double collision_rate{0.0};  //!< share that hit an obstacle
  double out_of_bounds_rate{0.0};
  double truncated_rate{0.0};  //!< share that ran into the step limit
  double stuck_rate{0.0};      //!< share that ended where the action mask allows nothing
  double mean_length{0.0};     //!< mean episode length [primitive steps]
};

//! Base of all callbacks; every hook is optional.
class TrainCallback {
public:
  virtual ~TrainCallback() = default;
  virtual void on_train_begin(Trainer& /*trainer*/) {}
  //! After each update. Return true to stop training (as in ensmallen).
  virtual bool on_update(Trainer& /*trainer*/, const TrainProgress& /*progress*/) { return false; }
  virtual void on_promotion(Trainer& /*trainer*/, const PromotionEvent& /*event*/) {}
  //! A change made by the automatic curriculum (after the update, before on_update).
  virtual void on_group_event(Trainer& /*trainer*/, const GroupEvent& /*event*/) {}
  //! At each checkpoint boundary (every checkpoint_every updates) and when training stops
  //! between boundaries: the moment to save trainer.checkpoint().
  virtual void on_checkpoint(Trainer& /*trainer*/) {}
  virtual void on_train_end(Trainer& /*trainer*/, const TrainProgress& /*progress*/) {}
};

class Trainer {
public:
  //! Validates `config`, builds the envs over `worlds` (shared, read-only), the network and the
  //! optimiser, all seeded from config.seed. With config.auto_curriculum.enabled, `groups`
  //! groups the worlds (empty: one group of all). Throws parkbench::Error.
  //!
  //! With `comm` of N ranks (not owned; must outlive this; docs/cluster.md), this rank steps its
  //! block of the config.num_envs envs (mpi::block_of), the ranks exchange their rollouts and
  //! PPO shards, and every rank ends each update with the same bits as one process with all
  //! config.num_envs envs. Every rank must construct, restore and train() alike; callbacks that
  //! write files belong on rank 0 only.
  Trainer(const TrainConfig& config, WorldSet worlds, SceneGroups groups = {},
          const mpi::Communicator* comm = nullptr);
  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  //! Trains until config.total_env_steps, a callback returns true or request_stop(). Callbacks
  //! are taken by reference for the call, ensmallen style: train(ProgressCsv(f), StopFlag(s)).
  template <class... Callbacks>
  TrainProgress train(Callbacks&&... callbacks) {
    std::vector<TrainCallback*> list{static_cast<TrainCallback*>(&callbacks)...};
    return train_with(list);
  }
  TrainProgress train_with(const std::vector<TrainCallback*>& callbacks);

  //! Asks train() to stop after the current update (async-signal-safe: sets an atomic flag).
  void request_stop() { stop_.store(true); }

  //! Everything needed to continue exactly from here (valid between updates).
  Checkpoint checkpoint(const std::string& config_json = "") const;
  //! The network alone, with its env and chunking config (what RlPlanner loads).
  Checkpoint export_policy(const std::string& config_json = "") const;
  //! Continues from `checkpoint`; throws parkbench::Error naming the first mismatching field if
  //! it does not fit this trainer's config, or if it is an exported policy. Returns the reward
  //! weights that changed (check_compatible), for the log.
  std::vector<std::string> restore(const Checkpoint& checkpoint,
                                   const std::string& context = "checkpoint");

  //! Runs `episodes` episodes of one fresh env at the current stage, from `seed`, with greedy
  //! (arg-max) or sampled actions (sampling from an Rng seeded with `seed` too). Does not touch
  //! the training envs or RNG.
  EvalResult evaluate(int episodes, std::uint64_t seed, bool greedy = true);

  //! Adds `demos` (e.g. a DAgger round's) to the cloning term's samples for every later update;
  //! returns the samples added. Demonstrations that do not replay to the goal are skipped and
  //! listed in `failures` (if given). Needs ppo.bc_coef > 0. Deterministic; collective in the
  //! sense that every rank must add the same demonstrations at the same update.
  int add_demonstrations(const std::vector<Demonstration>& demos,
                         std::vector<ReplayFailure>* failures = nullptr);
  //! Adds the start state of each of `demos` to its scene's recovery starts, where the automatic
  //! curriculum begins a config.dagger.start_fraction share of that scene's episodes from the
  //! next reset on; returns the starts added (demonstrations of unknown scenes are passed over).
  //! Needs the automatic curriculum. Deterministic, like add_demonstrations.
  int add_recovery_starts(const std::vector<Demonstration>& demos);

  const TrainConfig& config() const { return config_; }
  const NetworkConfig& network_config() const { return network_config_; }
  PolicyNetwork& network() { return *network_; }
  const PolicyNetwork& network() const { return *network_; }
  const CurriculumScheduler& curriculum() const { return curriculum_; }
  //! The automatic curriculum, or nullptr when config.auto_curriculum is off.
  const AutoCurriculum* auto_curriculum() const { return auto_.get(); }

  //! The scenes validation runs on (config.validation.every_updates > 0 needs them before
  //! train()); `groups` groups them for the per-group numbers (empty: one group).
  void set_validation_scenes(WorldSet worlds, SceneGroups groups = {});
  const SceneGroups& validation_groups() const { return validation_groups_; }
  //! Greedy episodes from every validation scene's logged start; per-scene success (1/0) in
  //! world order. Does not touch the training envs or RNG. Deterministic. Collective with ranks
  //! > 1 (each runs its block of the scenes).
  std::vector<std::uint8_t> validate_policy() const;
  std::int64_t updates() const { return updates_; }
  //! How many of config.demonstrations' demonstrations serve as starts and as cloning samples
  //! (a wider safety margin than the expert's leaves some out).
  const DemonstrationUse& demonstration_use() const { return demo_use_; }
  const mpi::Communicator& communicator() const { return *comm_; }
  //! This rank's block of the config.num_envs envs (all of them in one process).
  mpi::Block env_share() const { return share_; }
  std::int64_t env_steps() const { return env_steps_; }

private:
  void sync_envs();
  void collect_rollout();
  void on_episode(bool success, int scenario_index, double episode_return, int length);
  //! Ranks > 1: the ranks' rollouts into buffer_, episodes and env steps merged in global order.
  void gather_rollout(std::int64_t local_steps);
  bool agreed_stop(bool stop) const;
  void bootstrap_truncations(RolloutBuffer& buffer);
  //! Columns of a batch of `count` that forward_like_one_process needs (2 for a padded one).
  static int batch_columns(int count, int total);
  //! Forward of `batch`'s first `count` columns (sized by batch_columns), with the bits one
  //! process gets when it forwards them within a batch of `total`.
  void forward_like_one_process(ObservationBatch& batch, int count, int total, NetworkOutput& out);
  void check_same_state() const;
  void run_validation(ValidationProgress& out);

  //! A finished episode, kept until the rollout ends so that the ranks' episodes can be
  //! replayed in the single-process order (step, global env index).
  struct EpisodeRecord {
    std::int32_t step, env, scenario_index, length;
    std::uint8_t success;
    double episode_return;
  };

  TrainConfig config_;
  const mpi::Communicator* comm_;
  mpi::Block share_;
  WorldSet worlds_;
  NetworkConfig network_config_;
  Rng rng_;
  std::unique_ptr<PolicyNetwork> network_;
  std::unique_ptr<Ppo> ppo_;
  DemoSamples demo_samples_;                                // for ppo.bc_coef > 0
  int demo_count_{0};                                       // demonstrations behind them
  DemonstrationUse demo_use_;                               // of the config's file
  RecoveryStarts recovery_starts_;                          // per world, dagger.start_fraction
  std::unique_ptr<RolloutBuffer> buffer_;                   // the whole rollout (all ranks' envs)
  std::unique_ptr<RolloutBuffer> local_buffer_;             // ranks > 1: this rank's envs
  std::vector<std::unique_ptr<RolloutBuffer>> rank_parts_;  // ranks > 1: scratch per rank
  std::vector<EpisodeRecord> episode_records_;
  std::vector<std::uint8_t> pack_scratch_;
  double gather_s_{0.0};  // wall time of the last gather_rollout
  std::unique_ptr<VectorEnv> envs_;
  CurriculumScheduler curriculum_;
  std::unique_ptr<AutoCurriculum> auto_;
  WorldSet validation_worlds_;
  SceneGroups validation_groups_;
  ValidationProgress validation_;  // the latest validation and the best so far
  std::vector<PromotionEvent> promotions_;
  std::atomic<bool> stop_{false};
  bool synced_{false};
  std::int64_t updates_{0}, env_steps_{0}, episodes_{0};
  std::int64_t seen_vec_steps_{0};
  // Per-rollout episode statistics.
  int rollout_episodes_{0};
  double rollout_return_{0.0}, rollout_length_{0.0};
  // Acting scratch (allocated once).
  ObservationBatch act_batch_, final_batch_;
  ForwardCache act_cache_;
  NetworkOutput act_out_, final_out_;
  std::vector<int> actions_;
  // Truncated episodes' final observations of this rollout, bootstrapped after it.
  std::vector<Observation> final_observations_;
  std::vector<int> final_env_, finals_per_step_;
  std::vector<float> last_values_, log_probs_;
  // Action masks (EnvConfig::action_mask): one head-by-head choice per env, on its own pool.
  bool masked_{false};
  std::unique_ptr<ThreadPool> mask_pool_;
  std::vector<double> uniforms_;
  std::vector<std::uint8_t> masks_;
};

}  // namespace parkbench::rl

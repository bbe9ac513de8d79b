#include "parkbench/rl/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/core/seed_ranges.hpp"
#include "parkbench/rl/demonstration.hpp"
#include "parkbench/rl/network_io.hpp"
#include "trainer_env.hpp"

namespace parkbench::rl {

namespace {
// Upper bounds that keep a typo (1e9 envs) from allocating until the kernel kills the run: the
// rollout buffer holds num_envs * n_steps observations (docs/reliability.md).
constexpr int kMaxEnvs = 4096, kMaxThreads = 256;
constexpr std::int64_t kMaxRolloutTransitions = 1 << 20;
}  // namespace

void TrainConfig::validate() const {
  auto fail = [](const char* field, auto value, const char* reason) {
    throw Error(parkbench::detail::field_message("TrainConfig", field, value, reason));
  };
  env.validate();
  chunking.validate();
  curriculum.validate();
  ppo.validate();
  if (num_envs <= 0 || num_envs > kMaxEnvs) fail("num_envs", num_envs, "must be in [1, 4096]");
  if (num_threads <= 0 || num_threads > kMaxThreads)
    fail("num_threads", num_threads, "must be in [1, 256]");
  if (static_cast<std::int64_t>(num_envs) * ppo.n_steps > kMaxRolloutTransitions)
    fail("num_envs", num_envs,
         ("times ppo.n_steps = " + std::to_string(ppo.n_steps) +
          " must be <= 1048576 transitions per rollout")
             .c_str());
  if (total_env_steps <= 0) fail("total_env_steps", total_env_steps, "must be > 0");
  if (checkpoint_every < 0) fail("checkpoint_every", checkpoint_every, "must be >= 0");
  if (start_stage < 1 || start_stage > static_cast<int>(curriculum.stages.size()))
    fail("start_stage", start_stage, "must lie in [1, number of curriculum stages]");
  // Training scenes from the training seed range only: validation and test scenes stay unseen.
  scenes.validate("TrainConfig.scenes", parkbench::kTrainSeedBegin, parkbench::kValidationSeedBegin,
                  "training");
  validation.validate();
  expert.validate();
  dagger.validate();
  // A round's demonstrations act through the cloning term only.
  if (dagger.enabled() && ppo.bc_coef <= 0.0)
    fail("dagger.every_updates", dagger.every_updates, "needs ppo.bc_coef > 0");
  // Recovery starts are spawned by the per-group sampler.
  if (dagger.start_fraction > 0.0 && !auto_curriculum.enabled)
    fail("dagger.start_fraction", dagger.start_fraction, "needs auto_curriculum.enabled");
  auto_curriculum.validate();
}

NetworkConfig effective_network_config(const TrainConfig& config, const ObservationSpace& obs,
                                       const ActionSpace& actions) {
  NetworkConfig n = config.network;
  n.ego_dim = obs.ego_dim;
  n.max_points = obs.max_points;
  n.point_dim = obs.point_dim;
  n.action_heads = actions.heads;
  n.action_choices = actions.choices;
  n.validate();
  return n;
}

namespace {
CurriculumConfig checked(const TrainConfig& config) {
  config.validate();
  return config.curriculum;
}

const mpi::Communicator& single_process() {
  static const mpi::SingleProcess single;
  return single;
}
}  // namespace

Trainer::Trainer(const TrainConfig& config, WorldSet worlds, SceneGroups groups,
                 const mpi::Communicator* comm)
    : config_(config),
      comm_(comm ? comm : &single_process()),
      share_(mpi::my_block(config.num_envs, *comm_)),
      worlds_(std::move(worlds)),
      rng_(config.seed),
      curriculum_(checked(config)) {
  if (worlds_.empty()) throw Error("Trainer: no scenarios to train on");
  if (config_.num_envs < comm_->size())
    throw mpi::CollectiveError(parkbench::detail::field_message(
        "TrainConfig", "num_envs", config_.num_envs,
        "fewer envs than the " + std::to_string(comm_->size()) +
            " ranks (num_envs counts the envs of all ranks together; each needs one)"));
  if (config_.auto_curriculum.enabled)
    auto_ = std::make_unique<AutoCurriculum>(
        config_.auto_curriculum, config_.curriculum,
        groups.empty() ? SceneGroups::single(worlds_.size()) : std::move(groups));
  VectorEnvConfig vec;
  vec.num_envs = share_.count;
  vec.first_env_index = share_.begin;
  vec.num_threads = config_.num_threads;
  const int stage = config_.start_stage;
  envs_ = std::make_unique<VectorEnv>(
      [this, stage](int) { return detail::make_env(worlds_, config_, stage, config_.curriculum); },
      vec);
  network_config_ =
      effective_network_config(config_, envs_->observation_space(), envs_->action_space());
  network_ = std::make_unique<PolicyNetwork>(network_config_, rng_.split());
  ppo_ = std::make_unique<Ppo>(*network_, config_.ppo, config_.num_threads);
  ppo_->set_communicator(comm_);
  masked_ = config_.env.action_mask != ActionMaskKind::Off;
  buffer_ = std::make_unique<RolloutBuffer>(network_config_, config_.ppo.n_steps, config_.num_envs,
                                            masked_);
  if (comm_->size() > 1)
    local_buffer_ = std::make_unique<RolloutBuffer>(network_config_, config_.ppo.n_steps,
                                                    share_.count, masked_);
  if (stage > 1) {
    CurriculumState s;
    s.stage = stage;
    curriculum_.restore(s);
  }
  if (!config_.demonstrations.empty()) {
    const std::vector<Demonstration> demos = load_demonstrations(config_.demonstrations);
    auto states = std::make_shared<const DemonstrationStates>(
        demonstration_states(demos, worlds_, config_.env));
    curriculum_.set_demonstrations(states);
    if (auto_) auto_->set_demonstrations(states);
    demo_use_.read = static_cast<int>(demos.size());
    for (const auto& paths : *states) demo_use_.start_paths += static_cast<int>(paths.size());
    if (config_.ppo.bc_coef > 0.0) {
      std::vector<ReplayFailure> failures;
      demo_samples_ =
          replay_demonstrations(demos, worlds_, config_.env, config_.chunking, &failures);
      demo_count_ = static_cast<int>(demos.size());
      demo_use_.cloned = demo_use_.read - static_cast<int>(failures.size());
      demo_use_.cloning_samples = demo_samples_.size();
      ppo_->set_demonstrations(&demo_samples_);
    }
  } else if (config_.ppo.bc_coef > 0.0) {
    throw Error("TrainConfig: ppo.bc_coef > 0 needs \"demonstrations\": FILE");
  }
  curriculum_.set_promotion_callback([this](const PromotionEvent& e) { promotions_.push_back(e); });
  // Episodes are replayed after the rollout, in (step, global env) order: the order one process
  // sees them in, whatever the ranks. Nothing reads the curriculum during a rollout.
  envs_->set_episode_callback([this](const EpisodeStats& stats, const StepInfo&) {
    const RolloutBuffer& collecting = local_buffer_ ? *local_buffer_ : *buffer_;
    episode_records_.push_back(
        {collecting.size() / collecting.n_envs(), stats.env_index, stats.scenario_index,
         stats.length, static_cast<std::uint8_t>(stats.success ? 1 : 0), stats.episode_return});
  });
  const int n = share_.count;
  act_batch_.resize(network_config_, batch_columns(n, config_.num_envs));
  actions_.assign(static_cast<std::size_t>(n * network_config_.action_heads), 0);
  last_values_.assign(static_cast<std::size_t>(n), 0.0f);
  log_probs_.assign(static_cast<std::size_t>(n), 0.0f);
  if (masked_) {
    mask_pool_ = std::make_unique<ThreadPool>(std::min(config_.num_threads, n));
    uniforms_.assign(static_cast<std::size_t>(n * network_config_.action_heads), 0.0);
    masks_.assign(static_cast<std::size_t>(n * network_config_.logits_size()), 1);
  }
  finals_per_step_.assign(static_cast<std::size_t>(config_.ppo.n_steps), 0);
}

Trainer::~Trainer() = default;

void Trainer::on_episode(bool success, int scenario_index, double episode_return, int length) {
  curriculum_.record_episode(success);
  if (auto_) auto_->record_episode(scenario_index, success);
  ++episodes_;
  ++rollout_episodes_;
  rollout_return_ += episode_return;
  rollout_length_ += length;
}

// Re-seeding every env from the trainer's RNG at checkpoint boundaries makes the env state a
// function of the checkpointed state alone: a resumed run then repeats the uninterrupted one.
void Trainer::sync_envs() {
  curriculum_.apply(*envs_);
  if (auto_) auto_->apply(*envs_);
  envs_->reset(rng_.split());
  seen_vec_steps_ = envs_->env_steps();
  synced_ = true;
}

void Trainer::collect_rollout() {
  const int n = share_.count;
  const int heads = network_config_.action_heads;
  const int choices = network_config_.action_choices;
  const int row = network_config_.logits_size();
  RolloutBuffer& buffer = local_buffer_ ? *local_buffer_ : *buffer_;
  // One process draws `heads` uniforms per env in env order; a rank draws its own envs' and
  // skips the others', so that the stream stays the single-process one.
  const auto per_env = static_cast<std::uint64_t>(heads);
  const auto skip_before = static_cast<std::uint64_t>(share_.begin) * per_env;
  const auto skip_after = static_cast<std::uint64_t>(config_.num_envs - share_.end()) * per_env;
  buffer.reset();
  episode_records_.clear();
  rollout_episodes_ = 0;
  rollout_return_ = rollout_length_ = 0.0;
  std::fill(finals_per_step_.begin(), finals_per_step_.end(), 0);
  final_env_.clear();
  std::size_t finals = 0;
  while (!buffer.full()) {
    const int t = buffer.size() / buffer.n_envs();
    for (int e = 0; e < n; ++e) {
      const Observation& obs = envs_->result(e).observation;
      act_batch_.set(e, obs);
      buffer.set_observation(e, obs);
    }
    forward_like_one_process(act_batch_, n, config_.num_envs, act_out_);
    rng_.discard(skip_before);
    if (masked_) {
      // The same draws as unmasked sampling (one uniform per head, env order), made first: the
      // envs then choose head by head in parallel, each from its own draws.
      for (double& u : uniforms_) u = rng_.uniform();
      auto choose = [&](int e) {
        log_probs_[static_cast<std::size_t>(e)] = sample_masked_actions(
            envs_->env(e), act_out_.logits.data() + static_cast<long>(e) * row,
            uniforms_.data() + static_cast<long>(e) * heads,
            actions_.data() + static_cast<long>(e) * heads,
            masks_.data() + static_cast<long>(e) * row);
      };
      mask_pool_->parallel_for(n, choose);
    } else {
      for (int e = 0; e < n; ++e)
        log_probs_[static_cast<std::size_t>(e)] =
            sample_actions(act_out_.logits.data() + static_cast<long>(e) * row, heads, choices,
                           rng_, actions_.data() + static_cast<long>(e) * heads);
    }
    rng_.discard(skip_after);
    envs_->step(actions_.data());
    for (int e = 0; e < n; ++e) {
      if (envs_->truncated()[e] && !envs_->terminated()[e]) {
        // Kept for bootstrap_truncations (assignment reuses the stored vectors' capacity).
        if (finals == final_observations_.size()) final_observations_.emplace_back();
        final_observations_[finals++] = envs_->final_observation(e);
        final_env_.push_back(e);
        ++finals_per_step_[static_cast<std::size_t>(t)];
      }
      buffer.set_transition(e, actions_.data() + static_cast<long>(e) * heads,
                            log_probs_[static_cast<std::size_t>(e)], act_out_.values[e],
                            static_cast<float>(envs_->rewards()[e]), envs_->done(e),
                            masked_ ? masks_.data() + static_cast<long>(e) * row : nullptr);
    }
    buffer.advance();
  }
  bootstrap_truncations(buffer);
  for (int e = 0; e < n; ++e) act_batch_.set(e, envs_->result(e).observation);
  forward_like_one_process(act_batch_, n, config_.num_envs, act_out_);
  for (int e = 0; e < n; ++e) last_values_[static_cast<std::size_t>(e)] = act_out_.values[e];
  // GAE runs along each env's own steps, so each rank can run it on its envs alone.
  buffer.compute_returns_and_advantages(last_values_.data(), config_.ppo.gamma,
                                        config_.ppo.gae_lambda);
  const std::int64_t local_steps = envs_->env_steps() - seen_vec_steps_;
  seen_vec_steps_ = envs_->env_steps();
  gather_rollout(local_steps);
}

TrainProgress Trainer::train_with(const std::vector<TrainCallback*>& callbacks) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  stop_.store(false);
  if (config_.validation.enabled() && validation_worlds_.empty())
    throw Error("Trainer: validation.every_updates > 0 needs set_validation_scenes() first");
  check_same_state();  // e.g. a rank that resumed from another checkpoint
  for (TrainCallback* cb : callbacks) cb->on_train_begin(*this);
  TrainProgress progress;
  progress.env_steps = env_steps_;
  progress.update = updates_;
  progress.stage = curriculum_.stage();
  progress.total_env_steps = config_.total_env_steps;
  bool at_boundary = true;
  bool stop = false;
  // Every rank stops at the same update: a stop asked on one (a callback, a signal) is agreed.
  while (env_steps_ < config_.total_env_steps && !agreed_stop(stop || stop_.load())) {
    if (!synced_) sync_envs();
    const auto t0 = Clock::now();
    const std::int64_t steps_before = env_steps_;
    collect_rollout();
    const auto t1 = Clock::now();
    // SB3's progress_remaining drives lin_ schedules; constant ones (the defaults) ignore it.
    const double progress_remaining =
        1.0 - static_cast<double>(env_steps_) / static_cast<double>(config_.total_env_steps);
    progress.ppo = ppo_->update(*buffer_, rng_, progress_remaining);
    check_same_state();
    progress.collect_s = std::chrono::duration<double>(t1 - t0).count();
    progress.learn_s = std::chrono::duration<double>(Clock::now() - t1).count();
    progress.gather_s = gather_s_;
    ++updates_;
    const int stage_before = curriculum_.stage();
    std::vector<GroupEvent> group_events;
    if (auto_) {
      // Per-group stages replace the global promotion; decided here, on the learner's thread,
      // between vector-env steps, so the thread count cannot change what the envs see.
      group_events = auto_->update(env_steps_);
      if (!group_events.empty()) auto_->apply(*envs_);
    } else if (curriculum_.maybe_promote(env_steps_)) {
      curriculum_.apply(*envs_);
    }
    validation_.ran = false;
    validation_.new_best = false;
    if (config_.validation.enabled() && updates_ % config_.validation.every_updates == 0)
      run_validation(validation_);
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();

    progress.update = updates_;
    progress.env_steps = env_steps_;
    progress.episodes = episodes_;
    progress.stage = curriculum_.stage();
    progress.promoted = progress.stage != stage_before;
    progress.success_rate = curriculum_.success_rate();
    progress.window = curriculum_.window_size();
    progress.rollout_episodes = rollout_episodes_;
    progress.mean_return = rollout_episodes_ ? rollout_return_ / rollout_episodes_ : 0.0;
    progress.mean_length = rollout_episodes_ ? rollout_length_ / rollout_episodes_ : 0.0;
    progress.steps_per_s = dt > 0.0 ? static_cast<double>(env_steps_ - steps_before) / dt : 0.0;
    progress.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    std::int64_t budget_end = config_.total_env_steps;
    const auto& fixed = config_.curriculum.stage_env_steps;
    if (config_.curriculum.rule == PromotionRule::FixedSchedule &&
        static_cast<std::size_t>(progress.stage - 1) < fixed.size())
      budget_end = std::min(budget_end, curriculum_.state().stage_start_env_steps +
                                            fixed[static_cast<std::size_t>(progress.stage - 1)]);
    progress.eta_s = progress.steps_per_s > 0.0
                         ? static_cast<double>(std::max<std::int64_t>(0, budget_end - env_steps_)) /
                               progress.steps_per_s
                         : 0.0;

    if (auto_) {
      progress.groups.resize(static_cast<std::size_t>(auto_->num_groups()));
      const std::vector<double> shares = auto_->shares();
      for (int g = 0; g < auto_->num_groups(); ++g) {
        GroupProgress& gp = progress.groups[static_cast<std::size_t>(g)];
        gp.name = auto_->groups().groups[static_cast<std::size_t>(g)].name;
        gp.stage = auto_->stage(g);
        gp.success_rate = auto_->success_rate(g);
        gp.window = auto_->window_size(g);
        gp.share = shares[static_cast<std::size_t>(g)];
        gp.unlocked = auto_->unlocked(g);
        gp.mastered = auto_->mastered(g);
      }
    }
    progress.validation = validation_;

    for (const PromotionEvent& e : promotions_)
      for (TrainCallback* cb : callbacks) cb->on_promotion(*this, e);
    promotions_.clear();
    for (const GroupEvent& e : group_events)
      for (TrainCallback* cb : callbacks) cb->on_group_event(*this, e);
    for (TrainCallback* cb : callbacks) stop = cb->on_update(*this, progress) || stop;
    at_boundary = config_.checkpoint_every > 0 && updates_ % config_.checkpoint_every == 0;
    if (at_boundary) {
      for (TrainCallback* cb : callbacks) cb->on_checkpoint(*this);
      synced_ = false;  // the next rollout starts from re-seeded envs
    }
  }
  if (!at_boundary)
    for (TrainCallback* cb : callbacks) cb->on_checkpoint(*this);
  for (TrainCallback* cb : callbacks) cb->on_train_end(*this, progress);
  return progress;
}

int Trainer::add_demonstrations(const std::vector<Demonstration>& demos,
                                std::vector<ReplayFailure>* failures) {
  if (config_.ppo.bc_coef <= 0.0)
    throw Error("Trainer::add_demonstrations: needs ppo.bc_coef > 0 (the cloning term)");
  DemoSamples added =
      replay_demonstrations(demos, worlds_, config_.env, config_.chunking, failures);
  for (int& index : added.demo_index) index += demo_count_;
  demo_count_ += static_cast<int>(demos.size());
  auto append = [](auto& to, const auto& from) { to.insert(to.end(), from.begin(), from.end()); };
  append(demo_samples_.observations, added.observations);
  append(demo_samples_.actions, added.actions);
  append(demo_samples_.returns, added.returns);
  append(demo_samples_.demo_index, added.demo_index);
  append(demo_samples_.masks, added.masks);
  demo_samples_.heads = added.heads;
  ppo_->set_demonstrations(&demo_samples_);  // checks the heads again
  return added.size();
}

int Trainer::add_recovery_starts(const std::vector<Demonstration>& demos) {
  if (!auto_)
    throw Error("Trainer::add_recovery_starts: needs the automatic curriculum (auto_curriculum)");
  // demonstration_states() maps each demonstration to its world; a path's first state is its start.
  const DemonstrationStates paths = demonstration_states(demos, worlds_, config_.env);
  recovery_starts_.resize(worlds_.size());
  int added = 0;
  for (std::size_t w = 0; w < paths.size(); ++w)
    for (const std::vector<VehicleState>& path : paths[w]) {
      recovery_starts_[w].push_back(path.front());
      ++added;
    }
  auto_->set_recovery_starts(std::make_shared<const RecoveryStarts>(recovery_starts_),
                             config_.dagger.start_fraction);
  auto_->apply(*envs_);  // between vector-env steps, as the curriculum's own changes
  return added;
}

}  // namespace parkbench::rl

#include "parkbench/classic_control/classic_trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "parkbench/core/error.hpp"
#include "parkbench/env/vector_env.hpp"
#include "parkbench/rl/rollout_buffer.hpp"

namespace parkbench::classic_control {

const std::vector<std::string>& env_names() {
  static const std::vector<std::string> names{"cartpole", "acrobot"};
  return names;
}

namespace {
std::string known_envs() {
  std::string s;
  for (const std::string& n : env_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}
void require_env(const std::string& env) {
  if (std::find(env_names().begin(), env_names().end(), env) == env_names().end())
    throw Error("unknown env '" + env + "' (known: " + known_envs() + ")");
}
}  // namespace

std::string gym_id(const std::string& env) {
  require_env(env);
  return env == "cartpole" ? "CartPole-v1" : "Acrobot-v1";
}

rl::PpoConfig sb3_ppo_defaults() {
  rl::PpoConfig p;
  p.n_steps = 2048;
  p.batch_size = 64;
  p.n_epochs = 10;
  p.gamma = 0.99;
  p.gae_lambda = 0.95;
  p.clip_range = 0.2;
  p.clip_range_vf.reset();
  p.normalize_advantage = true;
  p.ent_coef = 0.0;
  p.vf_coef = 0.5;
  p.max_grad_norm = 0.5;
  p.target_kl.reset();
  p.learning_rate = 3e-4;
  p.learning_rate_schedule = rl::Schedule::Constant;
  p.clip_range_schedule = rl::Schedule::Constant;
  return p;
}

ClassicTrainConfig ClassicTrainConfig::zoo(const std::string& env) {
  require_env(env);
  ClassicTrainConfig c;
  c.env = env;
  if (env == "cartpole") {
    // hyperparams/ppo.yml, CartPole-v1 ("Tuned").
    c.num_envs = 8;
    c.total_env_steps = 100'000;
    c.ppo.n_steps = 32;
    c.ppo.batch_size = 256;
    c.ppo.gae_lambda = 0.8;
    c.ppo.gamma = 0.98;
    c.ppo.n_epochs = 20;
    c.ppo.ent_coef = 0.0;
    c.ppo.learning_rate = 1e-3;
    c.ppo.learning_rate_schedule = rl::Schedule::Linear;
    c.ppo.clip_range = 0.2;
    c.ppo.clip_range_schedule = rl::Schedule::Linear;
    c.eval_every_steps = 10'000;
  } else {
    // hyperparams/ppo.yml, Acrobot-v1: normalize: true, the rest SB3 defaults.
    c.normalize_observations = true;
    c.normalize_rewards = true;
    c.num_envs = 16;
    c.total_env_steps = 1'000'000;
    c.ppo.n_steps = 256;
    c.ppo.gae_lambda = 0.94;
    c.ppo.gamma = 0.99;
    c.ppo.n_epochs = 4;
    c.ppo.ent_coef = 0.0;
    c.eval_every_steps = 50'000;
  }
  return c;
}

void ClassicTrainConfig::validate() const {
  auto fail = [](const char* field, auto value, const char* reason) {
    throw Error(parkbench::detail::field_message("ClassicTrainConfig", field, value, reason));
  };
  if (std::find(env_names().begin(), env_names().end(), env) == env_names().end())
    fail("env", env, ("unknown env (known: " + known_envs() + ")").c_str());
  cartpole.validate();
  acrobot.validate();
  ppo.validate();
  if (num_envs <= 0) fail("num_envs", num_envs, "must be > 0");
  if (num_threads <= 0) fail("num_threads", num_threads, "must be > 0");
  if (total_env_steps <= 0) fail("total_env_steps", total_env_steps, "must be > 0");
  if (!(clip_observations > 0.0) || !std::isfinite(clip_observations))
    fail("clip_observations", clip_observations, "must be finite and > 0");
  if (!(clip_rewards > 0.0) || !std::isfinite(clip_rewards))
    fail("clip_rewards", clip_rewards, "must be finite and > 0");
  if (eval_episodes <= 0) fail("eval_episodes", eval_episodes, "must be > 0");
  if (eval_every_steps < 0) fail("eval_every_steps", eval_every_steps, "must be >= 0");
}

std::unique_ptr<Environment> make_classic_env(const ClassicTrainConfig& config) {
  require_env(config.env);
  if (config.env == "cartpole") return std::make_unique<CartPole>(config.cartpole);
  return std::make_unique<Acrobot>(config.acrobot);
}

// Everything of the loop that the header need not show.
struct ClassicTrainer::State {
  std::unique_ptr<VectorEnv> envs;
  std::unique_ptr<rl::RolloutBuffer> buffer;
  Rng rng;
  std::vector<Observation> observations;  //!< per env, normalised as the policy sees them
  Observation final_observation;
  std::vector<double> returns;  //!< VecNormalize's discounted running returns
  std::vector<double> scratch;
  rl::ObservationBatch batch, final_batch;
  rl::ForwardCache cache;
  rl::NetworkOutput out, final_out;
  std::vector<int> actions;
  std::vector<float> log_probs, last_values;
};

namespace {
constexpr std::uint64_t kEvalStream = 0x5EED0E7A1ULL;  // keeps evaluation apart from training
}

std::uint64_t ClassicTrainer::eval_seed() const {
  return derive_env_seed(config_.seed, 0) ^ kEvalStream;
}

ClassicTrainer::ClassicTrainer(const ClassicTrainConfig& config)
    : config_(config), state_(std::make_unique<State>()) {
  config_.validate();
  State& s = *state_;
  s.rng = Rng(config_.seed);
  VectorEnvConfig vec;
  vec.num_envs = config_.num_envs;
  vec.num_threads = config_.num_threads;
  s.envs = std::make_unique<VectorEnv>([this](int) { return make_classic_env(config_); }, vec);
  const ObservationSpace obs = s.envs->observation_space();
  const ActionSpace act = s.envs->action_space();
  network_config_ = config_.network;
  network_config_.ego_dim = obs.ego_dim;
  network_config_.max_points = 0;
  network_config_.action_heads = act.heads;
  network_config_.action_choices = act.choices;
  network_config_.validate();
  network_ = std::make_unique<rl::PolicyNetwork>(network_config_, s.rng.split());
  ppo_ = std::make_unique<rl::Ppo>(*network_, config_.ppo, 1);
  s.buffer =
      std::make_unique<rl::RolloutBuffer>(network_config_, config_.ppo.n_steps, config_.num_envs);
  obs_rms_ = rl::RunningMeanStd(obs.ego_dim);
  ret_rms_ = rl::RunningMeanStd(1);
  const auto n = static_cast<std::size_t>(config_.num_envs);
  s.observations.resize(n);
  s.returns.assign(n, 0.0);
  s.batch.resize(network_config_, config_.num_envs);
  s.actions.assign(n * static_cast<std::size_t>(act.heads), 0);
  s.log_probs.assign(n, 0.0f);
  s.last_values.assign(n, 0.0f);
  s.envs->set_episode_callback([this](const EpisodeStats& stats, const StepInfo&) {
    ++episodes_;
    ++rollout_episodes_;
    rollout_return_ += stats.episode_return;
    rollout_length_ += stats.length;
  });
  s.envs->reset(s.rng.split());
  normalize_observations(true);  // VecNormalize.reset() folds in the first observations
}

ClassicTrainer::~ClassicTrainer() = default;

// VecNormalize: the observations of this step (first ones of new episodes for the envs that
// just ended) update the running statistics, then every env's is normalised with them.
void ClassicTrainer::normalize_observations(bool update) {
  State& s = *state_;
  const int n = config_.num_envs;
  const int d = network_config_.ego_dim;
  if (config_.normalize_observations && update) {
    s.scratch.resize(static_cast<std::size_t>(n * d));
    for (int e = 0; e < n; ++e)
      for (int k = 0; k < d; ++k)
        s.scratch[static_cast<std::size_t>(e * d + k)] =
            s.envs->result(e).observation.ego[static_cast<std::size_t>(k)];
    obs_rms_.update(s.scratch.data(), n);
  }
  for (int e = 0; e < n; ++e) {
    Observation& o = s.observations[static_cast<std::size_t>(e)];
    o = s.envs->result(e).observation;
    if (config_.normalize_observations)
      obs_rms_.normalize(o.ego.data(), o.ego.data(), config_.clip_observations);
  }
}

// VecNormalize's reward scaling: divide by the running std of the discounted return.
float ClassicTrainer::normalize_reward(double reward) const {
  if (!config_.normalize_rewards) return static_cast<float>(reward);
  const double scale = std::sqrt(ret_rms_.var()[0] + 1e-8);
  return static_cast<float>(
      std::clamp(reward / scale, -config_.clip_rewards, config_.clip_rewards));
}

void ClassicTrainer::collect_rollout() {
  State& s = *state_;
  const int n = config_.num_envs;
  const int heads = network_config_.action_heads;
  const int choices = network_config_.action_choices;
  const int row = network_config_.logits_size();
  const double gamma = config_.ppo.gamma;
  s.buffer->reset();
  rollout_episodes_ = 0;
  rollout_return_ = rollout_length_ = 0.0;
  while (!s.buffer->full()) {
    for (int e = 0; e < n; ++e) {
      s.batch.set(e, s.observations[static_cast<std::size_t>(e)]);
      s.buffer->set_observation(e, s.observations[static_cast<std::size_t>(e)]);
    }
    network_->forward(s.batch, s.cache, s.out);
    for (int e = 0; e < n; ++e)
      s.log_probs[static_cast<std::size_t>(e)] =
          rl::sample_actions(s.out.logits.data() + static_cast<long>(e) * row, heads, choices,
                             s.rng, s.actions.data() + static_cast<long>(e) * heads);
    s.envs->step(s.actions.data());
    env_steps_ += n;
    normalize_observations(true);
    if (config_.normalize_rewards) {
      for (int e = 0; e < n; ++e)
        s.returns[static_cast<std::size_t>(e)] =
            s.returns[static_cast<std::size_t>(e)] * gamma + s.envs->rewards()[e];
      ret_rms_.update(s.returns.data(), n);
    }
    for (int e = 0; e < n; ++e) {
      float reward = normalize_reward(s.envs->rewards()[e]);
      // SB3's truncation handling: a time-limit end is not terminal, so the reward gets
      // gamma * V(final observation), the observation normalised without updating the stats.
      if (s.envs->truncated()[e] && !s.envs->terminated()[e]) {
        s.final_observation = s.envs->final_observation(e);
        if (config_.normalize_observations)
          obs_rms_.normalize(s.final_observation.ego.data(), s.final_observation.ego.data(),
                             config_.clip_observations);
        s.final_batch.resize(network_config_, 1);
        s.final_batch.set(0, s.final_observation);
        network_->forward(s.final_batch, s.cache, s.final_out);
        reward += static_cast<float>(gamma) * s.final_out.values[0];
      }
      s.buffer->set_transition(e, s.actions.data() + static_cast<long>(e) * heads,
                               s.log_probs[static_cast<std::size_t>(e)], s.out.values[e], reward,
                               s.envs->done(e));
      if (s.envs->done(e)) s.returns[static_cast<std::size_t>(e)] = 0.0;
    }
    s.buffer->advance();
  }
  for (int e = 0; e < n; ++e) s.batch.set(e, s.observations[static_cast<std::size_t>(e)]);
  network_->forward(s.batch, s.cache, s.out);
  for (int e = 0; e < n; ++e) s.last_values[static_cast<std::size_t>(e)] = s.out.values[e];
  s.buffer->compute_returns_and_advantages(s.last_values.data(), config_.ppo.gamma,
                                           config_.ppo.gae_lambda);
}

ClassicEval ClassicTrainer::train(const std::function<void(const ClassicProgress&)>& on_update) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::int64_t next_eval = config_.eval_every_steps;
  while (env_steps_ < config_.total_env_steps) {
    collect_rollout();
    // SB3: _update_current_progress_remaining(num_timesteps, total_timesteps) before train().
    const double progress_remaining =
        1.0 - static_cast<double>(env_steps_) / static_cast<double>(config_.total_env_steps);
    ClassicProgress p;
    p.ppo = ppo_->update(*state_->buffer, state_->rng, progress_remaining);
    ++updates_;
    p.update = updates_;
    p.env_steps = env_steps_;
    p.episodes = episodes_;
    p.rollout_episodes = rollout_episodes_;
    p.mean_return = rollout_episodes_ ? rollout_return_ / rollout_episodes_ : nan;
    p.mean_length = rollout_episodes_ ? rollout_length_ / rollout_episodes_ : nan;
    p.progress_remaining = progress_remaining;
    if (config_.eval_every_steps > 0 && env_steps_ >= next_eval &&
        env_steps_ < config_.total_env_steps) {
      p.evaluated = true;
      p.eval = evaluate(config_.eval_episodes, eval_seed());
      while (next_eval <= env_steps_) next_eval += config_.eval_every_steps;
    }
    if (env_steps_ >= config_.total_env_steps) {
      p.evaluated = true;
      p.eval = evaluate(config_.eval_episodes, eval_seed());
    }
    p.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (on_update) on_update(p);
    if (env_steps_ >= config_.total_env_steps) return p.eval;
  }
  return evaluate(config_.eval_episodes, eval_seed());
}

ClassicEval ClassicTrainer::evaluate(int episodes, std::uint64_t seed) const {
  auto env = make_classic_env(config_);
  StepResult r;
  rl::SingleOutput out;
  rl::ActWorkspace ws;
  Observation o;
  std::vector<int> actions(static_cast<std::size_t>(network_config_.action_heads));
  ClassicEval result;
  result.episodes = episodes;
  std::vector<double> returns;
  for (int k = 0; k < episodes; ++k) {
    env->reset(k == 0 ? std::optional<std::uint64_t>(seed) : std::nullopt, {}, r);
    double ret = 0.0;
    while (true) {
      o = r.observation;
      if (config_.normalize_observations)
        obs_rms_.normalize(o.ego.data(), o.ego.data(), config_.clip_observations);
      network_->act(o, ws, out);
      rl::greedy_actions(out.logits.data(), network_config_.action_heads,
                         network_config_.action_choices, actions.data());
      env->step(actions.data(), r);
      ret += r.reward;
      if (r.terminated || r.truncated) break;
    }
    returns.push_back(ret);
    result.mean_length += r.info.steps;
  }
  double sum = 0.0;
  for (double v : returns) sum += v;
  result.mean_return = sum / episodes;
  double var = 0.0;
  for (double v : returns) var += (v - result.mean_return) * (v - result.mean_return);
  result.std_return = std::sqrt(var / episodes);
  result.mean_length /= episodes;
  return result;
}

}  // namespace parkbench::classic_control

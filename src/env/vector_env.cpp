#include "parkbench/env/vector_env.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "parkbench/core/error.hpp"
#include "parkbench/core/hash.hpp"

namespace parkbench {
namespace {
std::size_t at(int i) { return static_cast<std::size_t>(i); }
}  // namespace

void VectorEnvConfig::validate() const {
  if (num_envs < 1)
    throw Error(detail::field_message("VectorEnvConfig", "num_envs", num_envs, "must be >= 1"));
  if (first_env_index < 0)
    throw Error(detail::field_message("VectorEnvConfig", "first_env_index", first_env_index,
                                      "must be >= 0"));
  if (num_threads < 1 || num_threads > 256)
    throw Error(detail::field_message("VectorEnvConfig", "num_threads", num_threads,
                                      "must be in [1, 256]"));
}

std::uint64_t derive_env_seed(std::uint64_t seed, int index) {
  // Two rounds so that neighbouring (seed, index) pairs give unrelated streams.
  return splitmix64(splitmix64(seed) ^
                    (0xD1B54A32D192ED03ULL * (static_cast<std::uint64_t>(index) + 1)));
}

VectorEnv::VectorEnv(const EnvFactory& factory, const VectorEnvConfig& config)
    : pool_((config.validate(), std::min(config.num_threads, config.num_envs))),
      observe_(config.observe),
      first_env_index_(config.first_env_index) {
  if (!factory) throw Error("VectorEnv: the env factory is empty");
  envs_.reserve(at(config.num_envs));
  for (int i = 0; i < config.num_envs; ++i) {
    auto env = factory(i);
    if (!env)
      throw Error("VectorEnv: the factory returned a null env for index " + std::to_string(i));
    const ObservationSpace obs = env->observation_space();
    const ActionSpace act = env->action_space();
    if (i == 0) {
      observation_space_ = obs;
      action_space_ = act;
    } else if (obs.ego_dim != observation_space_.ego_dim ||
               obs.max_points != observation_space_.max_points ||
               obs.point_dim != observation_space_.point_dim || act.heads != action_space_.heads ||
               act.choices != action_space_.choices) {
      throw Error("VectorEnv: env " + std::to_string(i) +
                  " has other observation/action spaces than env 0 (action heads " +
                  std::to_string(act.heads) + " vs " + std::to_string(action_space_.heads) + ")");
    }
    envs_.push_back(std::move(env));
  }
  const std::size_t n = envs_.size();
  results_.resize(n);
  final_observations_.resize(n);
  final_infos_.resize(n);
  rewards_.assign(n, 0.0);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  done_.assign(n, 0);
  returns_.assign(n, 0.0);
  decisions_.assign(n, 0);
  primitive_steps_.assign(n, 0);
  finished_.resize(n);
  seeds_.assign(n, 0);
  has_seed_.assign(n, 0);
}

void VectorEnv::reset_one(int i) {
  const std::size_t k = at(i);
  StepResult& r = results_[k];
  envs_[k]->reset(has_seed_[k] ? std::optional<std::uint64_t>(seeds_[k]) : std::nullopt,
                  ResetOptions{}, r);
  // Same-sized buffers in the final slot, so that the swap in step_one never reallocates.
  final_observations_[k] = r.observation;
  final_infos_[k] = StepInfo{};
  rewards_[k] = 0.0;
  terminated_[k] = truncated_[k] = done_[k] = 0;
  returns_[k] = 0.0;
  decisions_[k] = 0;
  primitive_steps_[k] = 0;
}

void VectorEnv::reset(std::optional<std::uint64_t> seed) {
  for (int i = 0; i < num_envs(); ++i) {
    has_seed_[at(i)] = seed.has_value();
    seeds_[at(i)] = seed ? derive_env_seed(*seed, first_env_index_ + i) : 0;
  }
  auto body = [this](int i) { reset_one(i); };
  pool_.parallel_for(num_envs(), body);
}

void VectorEnv::step_one(int i) {
  const std::size_t k = at(i);
  StepResult& r = results_[k];
  const int* action = actions_ + static_cast<std::ptrdiff_t>(i) * action_space_.heads;
  if (observe_)
    envs_[k]->step(action, r);
  else
    envs_[k]->step_unobserved(action, r);
  returns_[k] += r.reward;
  decisions_[k] += 1;
  primitive_steps_[k] = r.info.primitive_steps > 0 ? r.info.primitive_steps : 1;
  rewards_[k] = r.reward;
  terminated_[k] = r.terminated ? 1 : 0;
  truncated_[k] = r.truncated ? 1 : 0;
  if (!r.terminated && !r.truncated) {
    done_[k] = 0;
    return;
  }
  done_[k] = 1;
  const StepInfo& info = r.info;
  EpisodeStats& stats = finished_[k];
  stats.env_index = first_env_index_ + i;
  stats.success = info.outcome == Outcome::Goal;
  stats.outcome = info.outcome;
  stats.episode_return = returns_[k];
  stats.length = info.steps;
  stats.decisions = decisions_[k];
  stats.pivots = info.pivots;
  stats.path_length_m = info.path_length_m;
  stats.scenario_index = info.scenario_index;
  final_infos_[k] = info;
  std::swap(final_observations_[k], r.observation);  // buffers trade places, nothing is copied
  const double reward = r.reward;
  const bool terminated = r.terminated, truncated = r.truncated;
  envs_[k]->reset(std::nullopt, ResetOptions{}, r);
  r.reward = reward;
  r.terminated = terminated;
  r.truncated = truncated;
  returns_[k] = 0.0;
  decisions_[k] = 0;
}

void VectorEnv::step(const int* actions) {
  actions_ = actions;
  auto body = [this](int i) { step_one(i); };
  pool_.parallel_for(num_envs(), body);
  actions_ = nullptr;
  // Bookkeeping and callbacks on the caller, in index order: deterministic whatever the threads.
  for (int i = 0; i < num_envs(); ++i) {
    env_steps_ += primitive_steps_[at(i)];
    if (!done_[at(i)]) continue;
    ++episodes_;
    if (callback_) callback_(finished_[at(i)], final_infos_[at(i)]);
  }
}

void VectorEnv::gather_observations(float* ego, float* points, float* mask) const {
  const std::size_t ego_dim = at(observation_space_.ego_dim);
  const std::size_t point_len = at(observation_space_.max_points * observation_space_.point_dim);
  const std::size_t mask_len = at(observation_space_.max_points);
  // Copies at most the declared size and zero-fills a short vector, so that a misbehaving env
  // cannot write past its row.
  auto copy_row = [](const std::vector<float>& src, std::size_t len, float* dst) {
    const std::size_t n = std::min(len, src.size());
    std::copy(src.begin(), src.begin() + static_cast<std::ptrdiff_t>(n), dst);
    std::fill(dst + n, dst + len, 0.0f);
  };
  for (std::size_t k = 0; k < results_.size(); ++k) {
    const Observation& obs = results_[k].observation;
    if (ego) copy_row(obs.ego, ego_dim, ego + k * ego_dim);
    if (points) copy_row(obs.points, point_len, points + k * point_len);
    if (mask) copy_row(obs.mask, mask_len, mask + k * mask_len);
  }
}

}  // namespace parkbench

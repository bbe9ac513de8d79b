#include "parkbench/rl/ppo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/rl/behaviour_cloning.hpp"
#include "parkbench/rl/grad_clip.hpp"
#include "parkbench/rl/masked_categorical.hpp"

namespace parkbench::rl {

namespace {
//! The library's field check with this file's owner.
void require(bool ok, const char* field, double value, const char* reason) {
  ::parkbench::detail::require(ok, "PpoConfig", field, value, reason);
}
}  // namespace

void PpoConfig::validate() const {
  require(n_steps > 0, "n_steps", n_steps, "must be > 0");
  require(batch_size > 0, "batch_size", batch_size, "must be > 0");
  require(n_epochs > 0, "n_epochs", n_epochs, "must be > 0");
  require(gamma >= 0.0 && gamma <= 1.0, "gamma", gamma, "must lie in [0, 1]");
  require(gae_lambda >= 0.0 && gae_lambda <= 1.0, "gae_lambda", gae_lambda, "must lie in [0, 1]");
  require(clip_range > 0.0 && std::isfinite(clip_range), "clip_range", clip_range,
          "must be finite and > 0");
  if (clip_range_vf)
    require(*clip_range_vf > 0.0 && std::isfinite(*clip_range_vf), "clip_range_vf", *clip_range_vf,
            "must be finite and > 0 (or null)");
  require(ent_coef >= 0.0 && std::isfinite(ent_coef), "ent_coef", ent_coef, "must be >= 0");
  require(bc_coef >= 0.0 && std::isfinite(bc_coef), "bc_coef", bc_coef, "must be >= 0");
  require(bc_batch_size >= 1, "bc_batch_size", bc_batch_size, "must be >= 1");
  require(vf_coef >= 0.0 && std::isfinite(vf_coef), "vf_coef", vf_coef, "must be >= 0");
  require(max_grad_norm > 0.0, "max_grad_norm", max_grad_norm, "must be > 0");
  if (target_kl) require(*target_kl > 0.0, "target_kl", *target_kl, "must be > 0 (or null)");
  require(learning_rate > 0.0 && std::isfinite(learning_rate), "learning_rate", learning_rate,
          "must be finite and > 0");
  auto known = [](Schedule s) { return s == Schedule::Constant || s == Schedule::Linear; };
  require(known(learning_rate_schedule), "learning_rate_schedule",
          static_cast<int>(learning_rate_schedule), "unknown schedule (constant or linear)");
  require(known(clip_range_schedule), "clip_range_schedule", static_cast<int>(clip_range_schedule),
          "unknown schedule (constant or linear)");
}

float sample_actions(const float* logits, int heads, int choices, Rng& rng, int* actions) {
  double log_prob = 0.0;
  for (int k = 0; k < heads; ++k) {
    const float* z = logits + k * choices;
    const double lse = detail::log_sum_exp(z, choices);
    const double u = rng.uniform();
    double cdf = 0.0;
    int chosen = choices - 1;  // rounding may leave the CDF a hair below 1
    for (int j = 0; j < choices; ++j) {
      cdf += std::exp(z[j] - lse);
      if (u < cdf) {
        chosen = j;
        break;
      }
    }
    actions[k] = chosen;
    log_prob += z[chosen] - lse;
  }
  return static_cast<float>(log_prob);
}

float greedy_actions(const float* logits, int heads, int choices, int* actions) {
  double log_prob = 0.0;
  for (int k = 0; k < heads; ++k) {
    const float* z = logits + k * choices;
    actions[k] = static_cast<int>(std::max_element(z, z + choices) - z);
    log_prob += z[actions[k]] - detail::log_sum_exp(z, choices);
  }
  return static_cast<float>(log_prob);
}

float sample_masked_actions(const Environment& env, const float* logits, const double* uniforms,
                            int* actions, std::uint8_t* masks) {
  const int choices = env.action_space().choices;
  double log_prob = 0.0;
  env.choose_masked_action(
      [&](int head, const std::uint8_t* mask) {
        double head_log_prob = 0.0;
        const int chosen = sample_masked_head(logits + head * choices, mask, choices,
                                              uniforms[head], head_log_prob);
        log_prob += head_log_prob;
        return chosen;
      },
      0, actions, masks);
  return static_cast<float>(log_prob);
}

float greedy_masked_actions(const Environment& env, const float* logits, int* actions,
                            std::uint8_t* masks) {
  const int choices = env.action_space().choices;
  double log_prob = 0.0;
  env.choose_masked_action(
      [&](int head, const std::uint8_t* mask) {
        const float* z = logits + head * choices;
        const int chosen = greedy_masked_head(z, mask, choices);
        log_prob += z[chosen] - masked_log_sum_exp(z, mask, choices);
        return chosen;
      },
      0, actions, masks);
  return static_cast<float>(log_prob);
}

namespace {
AdamConfig adam_config(const PpoConfig& config) {
  config.validate();
  AdamConfig adam;
  adam.learning_rate = config.learning_rate;
  return adam;
}

//! 1 - Var(y - y_pred) / Var(y), NaN-free: 0 when Var(y) = 0 (SB3 returns NaN there).
double explained_variance(const std::vector<float>& values, const std::vector<float>& returns) {
  const auto n = static_cast<double>(returns.size());
  if (n < 2) return 0.0;
  double mean_y = 0.0, mean_d = 0.0;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    mean_y += returns[i];
    mean_d += returns[i] - values[i];
  }
  mean_y /= n;
  mean_d /= n;
  double var_y = 0.0, var_d = 0.0;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    var_y += (returns[i] - mean_y) * (returns[i] - mean_y);
    const double d = returns[i] - values[i] - mean_d;
    var_d += d * d;
  }
  return var_y <= 0.0 ? 0.0 : 1.0 - var_d / var_y;
}
}  // namespace

Ppo::Ppo(PolicyNetwork& network, const PpoConfig& config, int num_threads)
    : network_(network),
      config_(config),
      adam_(adam_config(config), network.num_parameters()),
      shards_(static_cast<std::size_t>(kPpoShards)),
      pool_(std::make_unique<ThreadPool>(num_threads)) {
  for (Shard& shard : shards_) shard.network = std::make_unique<PolicyNetwork>(network);
}

Ppo::~Ppo() = default;

// Phase 0: gather the shard's transitions and run its forward on parameters copied from the
// main network; phase 1: its backward into the replica's own gradients. A shard only touches its
// own state, so any thread may run it.
void Ppo::run_shards(int phase) {
  const auto start = std::chrono::steady_clock::now();
  auto body = [this, phase](int s) {
    Shard& shard = shards_[static_cast<std::size_t>(s)];
    if (shard.count == 0 || !my_shards_.contains(s)) return;
    if (phase == 0) {
      shard.network->parameters() = network_.parameters();
      shard_buffer_->gather(*shard_indices_, shard_offset_ + shard.begin, shard.count,
                            shard.minibatch);
      shard.network->forward(shard.minibatch.observations, shard.cache, shard.output);
    } else {
      shard.dlogits = dlogits_.middleCols(shard.begin, shard.count);
      shard.dvalues = dvalues_.segment(shard.begin, shard.count);
      shard.network->zero_grad();
      shard.network->backward(shard.cache, shard.dlogits, shard.dvalues);
    }
  };
  pool_->parallel_for(kPpoShards, body);
  shard_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Ppo::set_communicator(const mpi::Communicator* comm) {
  comm_ = comm && comm->size() > 1 ? comm : nullptr;
  my_shards_ = comm_ ? mpi::my_block(kPpoShards, *comm_) : mpi::Block{0, kPpoShards};
}

void Ppo::exchange_shards(int phase) {
  if (!comm_) return;
  const auto start = std::chrono::steady_clock::now();
  const int logits = network_.config().logits_size();
  const auto params = static_cast<std::size_t>(network_.num_parameters());
  auto shard_floats = [&](const Shard& s) {
    return phase == 0 ? static_cast<std::size_t>(s.count) * static_cast<std::size_t>(logits + 1)
                      : params;
  };
  send_.clear();
  for (int s = my_shards_.begin; s < my_shards_.end(); ++s) {
    const Shard& shard = shards_[static_cast<std::size_t>(s)];
    if (shard.count == 0) continue;
    if (phase == 0) {
      send_.insert(send_.end(), shard.output.logits.data(),
                   shard.output.logits.data() + shard.output.logits.size());
      send_.insert(send_.end(), shard.output.values.data(),
                   shard.output.values.data() + shard.output.values.size());
    } else {
      const auto& g = shard.network->gradients();
      send_.insert(send_.end(), g.data(), g.data() + g.size());
    }
  }
  received_ = mpi::allgather_values(*comm_, send_);
  // Rank blocks are in shard order, so the concatenation is the shards' data in shard order.
  std::size_t at = 0;
  for (int s = 0; s < kPpoShards; ++s) {
    Shard& shard = shards_[static_cast<std::size_t>(s)];
    if (shard.count == 0) continue;
    const float* data = received_.data() + at;
    at += shard_floats(shard);
    if (my_shards_.contains(s)) continue;
    if (phase == 0) {
      shard.output.logits = Eigen::Map<const Mat<float>>(data, logits, shard.count);
      shard.output.values = Eigen::Map<const Vec<float>>(
          data + static_cast<std::ptrdiff_t>(logits) * shard.count, shard.count);
    } else {
      shard.network->gradients() =
          Eigen::Map<const Vec<float>>(data, static_cast<Eigen::Index>(params));
    }
  }
  if (at != received_.size())
    throw mpi::CollectiveError("Ppo: the ranks' shard " +
                               std::string(phase == 0 ? "outputs" : "gradients") +
                               " do not add up (" + std::to_string(received_.size()) + " floats, " +
                               std::to_string(at) + " expected)");
  exchange_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Ppo::set_demonstrations(const DemoSamples* demos) {
  if (demos && demos->size() > 0 && demos->heads != network_.config().action_heads)
    throw Error("Ppo::set_demonstrations: samples have " + std::to_string(demos->heads) +
                " action heads, the network " + std::to_string(network_.config().action_heads));
  if (demos && !demos->masks.empty() &&
      demos->masks.size() != static_cast<std::size_t>(demos->size()) *
                                 static_cast<std::size_t>(network_.config().logits_size()))
    throw Error("Ppo::set_demonstrations: the samples' action masks do not match the network's " +
                std::to_string(network_.config().logits_size()) + " logits per sample");
  demos_ = demos;
}

// bc_coef * d(cross-entropy)/d(parameters) on bc_batch_size demonstration samples drawn with
// `rng`, added to the network's gradients (the actor only: the demonstrations' returns are not
// the current policy's). Returns the minibatch's cross-entropy.
double Ppo::add_bc_gradient(Rng& rng) {
  const NetworkConfig& net = network_.config();
  const int count = config_.bc_batch_size;
  bc_batch_.resize(net, count);
  bc_actions_.resize(static_cast<std::size_t>(count) * net.action_heads);
  bc_returns_.assign(static_cast<std::size_t>(count), 0.0f);
  const int row = net.logits_size();
  const bool masked = !demos_->masks.empty();
  bc_masks_.resize(masked ? static_cast<std::size_t>(count) * static_cast<std::size_t>(row) : 0);
  for (int b = 0; b < count; ++b) {
    const auto s = static_cast<std::size_t>(rng.below(static_cast<std::uint64_t>(demos_->size())));
    bc_batch_.set(b, demos_->observations[s]);
    std::copy_n(demos_->actions.begin() + static_cast<std::ptrdiff_t>(s) * net.action_heads,
                net.action_heads,
                bc_actions_.begin() + static_cast<std::ptrdiff_t>(b) * net.action_heads);
    if (masked)
      std::copy_n(demos_->masks.begin() + static_cast<std::ptrdiff_t>(s) * row, row,
                  bc_masks_.begin() + static_cast<std::ptrdiff_t>(b) * row);
  }
  network_.forward(bc_batch_, bc_cache_, bc_output_);
  bc_dlogits_.resize(net.logits_size(), count);
  bc_dvalues_.setZero(count);
  const BcLossTerms terms = bc_loss(
      count, net.action_heads, net.action_choices, bc_output_.logits.data(),
      bc_output_.values.data(), bc_actions_.data(), bc_returns_.data(), 0.0, bc_dlogits_.data(),
      static_cast<float*>(nullptr), masked ? bc_masks_.data() : nullptr);
  bc_dlogits_ *= static_cast<float>(config_.bc_coef);
  network_.backward(bc_cache_, bc_dlogits_, bc_dvalues_);  // accumulates
  return terms.action_loss;
}

UpdateStats Ppo::update(const RolloutBuffer& buffer, Rng& rng, double progress_remaining) {
  UpdateStats stats;
  const NetworkConfig& net = network_.config();
  progress_remaining = std::clamp(progress_remaining, 0.0, 1.0);
  const PpoLossParams params = config_.loss_params(progress_remaining);
  // As SB3's _update_learning_rate at the start of train(); a constant schedule leaves the
  // optimiser's rate alone (a resumed parking run may have set it from its own config).
  if (config_.learning_rate_schedule != Schedule::Constant)
    adam_.set_learning_rate(config_.learning_rate_at(progress_remaining));
  stats.learning_rate = adam_.config().learning_rate;
  stats.clip_range = params.clip_range;
  const int total = buffer.size();
  exchange_s_ = shard_s_ = 0.0;
  double pg_sum = 0.0, vl_sum = 0.0, ent_sum = 0.0, clip_sum = 0.0, norm_sum = 0.0, bc_sum = 0.0;
  int counted = 0;
  for (int epoch = 0; epoch < config_.n_epochs && !stats.early_stopped; ++epoch) {
    buffer.shuffled_indices(rng, indices_);
    double kl_sum = 0.0;
    int kl_count = 0;
    for (int begin = 0; begin < total; begin += config_.batch_size) {
      const int count = std::min(config_.batch_size, total - begin);
      buffer.gather(indices_, begin, count, minibatch_);
      advantages_.resize(static_cast<std::size_t>(count));
      if (config_.normalize_advantage)
        normalize_advantages(minibatch_.advantages.data(), count, advantages_.data());
      else
        std::copy_n(minibatch_.advantages.data(), count, advantages_.data());

      // Sharded forward: fixed shard boundaries, so the result is independent of the threads.
      shard_buffer_ = &buffer;
      shard_indices_ = &indices_;
      shard_offset_ = begin;
      for (int s = 0; s < kPpoShards; ++s) {
        Shard& shard = shards_[static_cast<std::size_t>(s)];
        shard.begin = s * count / kPpoShards;
        shard.count = (s + 1) * count / kPpoShards - shard.begin;
      }
      run_shards(0);
      exchange_shards(0);
      output_.logits.resize(net.logits_size(), count);
      output_.values.resize(count);
      for (const Shard& shard : shards_) {
        if (shard.count == 0) continue;
        output_.logits.middleCols(shard.begin, shard.count) = shard.output.logits;
        output_.values.segment(shard.begin, shard.count) = shard.output.values;
      }
      dlogits_.resize(net.logits_size(), count);
      dvalues_.resize(count);
      PpoBatch<float> batch;
      batch.size = count;
      batch.heads = net.action_heads;
      batch.choices = net.action_choices;
      batch.logits = output_.logits.data();
      batch.values = output_.values.data();
      batch.actions = minibatch_.actions.data();
      batch.old_log_probs = minibatch_.old_log_probs.data();
      batch.old_values = minibatch_.old_values.data();
      batch.advantages = advantages_.data();
      batch.returns = minibatch_.returns.data();
      batch.masks = minibatch_.masks.empty() ? nullptr : minibatch_.masks.data();
      const PpoLossTerms terms = ppo_loss(batch, params, dlogits_.data(), dvalues_.data());
      pg_sum += terms.policy_loss;
      vl_sum += terms.value_loss;
      ent_sum += terms.entropy_loss;
      clip_sum += terms.clip_fraction;
      kl_sum += terms.approx_kl;
      ++kl_count;
      ++counted;
      stats.loss = terms.loss;
      // SB3 checks the KL of this minibatch before stepping and stops the whole update.
      if (config_.target_kl && terms.approx_kl > 1.5 * *config_.target_kl) {
        stats.early_stopped = true;
        break;
      }
      run_shards(1);
      exchange_shards(1);
      // Shard gradients summed in shard order (deterministic).
      network_.zero_grad();
      for (const Shard& shard : shards_)
        if (shard.count > 0) network_.gradients() += shard.network->gradients();
      if (demos_ && config_.bc_coef > 0.0 && demos_->size() > 0) bc_sum += add_bc_gradient(rng);
      norm_sum += clip_grad_norm(network_.gradients(), static_cast<float>(config_.max_grad_norm));
      adam_.step(network_.parameters(), network_.gradients());
      ++stats.minibatches;
    }
    stats.approx_kl = kl_count ? kl_sum / kl_count : 0.0;
    ++stats.epochs;
  }
  if (counted) {
    stats.policy_loss = pg_sum / counted;
    stats.value_loss = vl_sum / counted;
    stats.entropy_loss = ent_sum / counted;
    stats.clip_fraction = clip_sum / counted;
  }
  if (stats.minibatches) {
    stats.grad_norm = norm_sum / stats.minibatches;
    stats.bc_loss = bc_sum / stats.minibatches;
  }
  stats.explained_variance = explained_variance(buffer.values(), buffer.returns());
  stats.exchange_s = exchange_s_;
  stats.shard_s = shard_s_;
  return stats;
}

}  // namespace parkbench::rl

#include "parkbench/rl/behaviour_cloning.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "parkbench/core/error.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/rl/adam.hpp"
#include "parkbench/rl/grad_clip.hpp"
#include "parkbench/rl/observation_batch.hpp"

namespace parkbench::rl {

void BehaviourCloningConfig::validate() const {
  auto check = [](bool ok, const char* field, double value, const char* reason) {
    if (!ok) throw Error(detail::field_message("BehaviourCloningConfig", field, value, reason));
  };
  check(epochs >= 1, "epochs", epochs, "must be >= 1");
  check(batch_size >= 1, "batch_size", batch_size, "must be >= 1");
  check(std::isfinite(learning_rate) && learning_rate > 0, "learning_rate", learning_rate,
        "must be > 0");
  check(std::isfinite(value_coef) && value_coef >= 0, "value_coef", value_coef, "must be >= 0");
  check(std::isfinite(max_grad_norm) && max_grad_norm > 0, "max_grad_norm", max_grad_norm,
        "must be > 0");
}

std::vector<BcEpochStats> behaviour_clone(
    PolicyNetwork& network, const DemoSamples& samples, const BehaviourCloningConfig& config,
    const std::function<void(const BcEpochStats&)>& on_epoch) {
  config.validate();
  const NetworkConfig& net = network.config();
  const int n = samples.size();
  if (n == 0) throw Error("behaviour cloning: no demonstration samples");
  if (samples.heads != net.action_heads)
    throw Error("behaviour cloning: samples have " + std::to_string(samples.heads) +
                " action heads, the network " + std::to_string(net.action_heads) +
                " (was it made with the same chunking?)");
  if (samples.actions.size() != static_cast<std::size_t>(n) * samples.heads ||
      samples.returns.size() != static_cast<std::size_t>(n))
    throw Error("behaviour cloning: samples' actions/returns do not match their observations");
  for (int a : samples.actions)
    if (a < 0 || a >= net.action_choices)
      throw Error("behaviour cloning: action " + std::to_string(a) + " outside 0.." +
                  std::to_string(net.action_choices - 1));
  for (int i = 0; i < n; ++i)
    check_observation(net, samples.observations[static_cast<std::size_t>(i)], i);
  const int row = net.action_heads * net.action_choices;
  const bool masked = !samples.masks.empty();
  if (masked && samples.masks.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(row))
    throw Error("behaviour cloning: samples' action masks do not match their observations");

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  AdamConfig adam_config;
  adam_config.learning_rate = config.learning_rate;
  Adam adam(adam_config, network.num_parameters());
  Rng rng(config.seed);
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  ObservationBatch batch;
  ForwardCache cache;
  NetworkOutput out;
  std::vector<int> actions;
  std::vector<std::uint8_t> masks;
  std::vector<float> returns;
  Mat<float> dlogits;
  Vec<float> dvalues;
  std::vector<BcEpochStats> history;
  for (int epoch = 1; epoch <= config.epochs; ++epoch) {
    // Fisher-Yates with our own RNG: the same seed gives the same minibatches everywhere.
    for (int i = n - 1; i > 0; --i)
      std::swap(order[static_cast<std::size_t>(i)],
                order[static_cast<std::size_t>(rng.below(static_cast<std::uint64_t>(i) + 1))]);
    BcEpochStats stats;
    stats.epoch = epoch;
    int batches = 0;
    for (int first = 0; first < n; first += config.batch_size) {
      const int size = std::min(config.batch_size, n - first);
      batch.resize(net, size);
      actions.resize(static_cast<std::size_t>(size) * net.action_heads);
      returns.resize(static_cast<std::size_t>(size));
      for (int b = 0; b < size; ++b) {
        const int s = order[static_cast<std::size_t>(first + b)];
        batch.set(b, samples.observations[static_cast<std::size_t>(s)]);
        std::copy_n(samples.actions.begin() + static_cast<std::ptrdiff_t>(s) * net.action_heads,
                    net.action_heads,
                    actions.begin() + static_cast<std::ptrdiff_t>(b) * net.action_heads);
        returns[static_cast<std::size_t>(b)] = samples.returns[static_cast<std::size_t>(s)];
        if (masked) {
          masks.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(row));
          std::copy_n(samples.masks.begin() + static_cast<std::ptrdiff_t>(s) * row, row,
                      masks.begin() + static_cast<std::ptrdiff_t>(b) * row);
        }
      }
      network.forward(batch, cache, out);
      dlogits.resize(row, size);
      dvalues.resize(size);
      const BcLossTerms t =
          bc_loss(size, net.action_heads, net.action_choices, out.logits.data(), out.values.data(),
                  actions.data(), returns.data(), config.value_coef, dlogits.data(), dvalues.data(),
                  masked ? masks.data() : nullptr);
      network.zero_grad();
      network.backward(cache, dlogits, dvalues);
      clip_grad_norm(network.gradients(), static_cast<float>(config.max_grad_norm));
      adam.step(network.parameters(), network.gradients());
      stats.terms.action_loss += t.action_loss;
      stats.terms.value_loss += t.value_loss;
      stats.terms.loss += t.loss;
      stats.terms.head_accuracy += t.head_accuracy;
      stats.terms.chunk_accuracy += t.chunk_accuracy;
      ++batches;
    }
    for (double* v : {&stats.terms.action_loss, &stats.terms.value_loss, &stats.terms.loss,
                      &stats.terms.head_accuracy, &stats.terms.chunk_accuracy})
      *v /= batches;
    stats.elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
    history.push_back(stats);
    if (on_epoch) on_epoch(stats);
  }
  return history;
}

}  // namespace parkbench::rl

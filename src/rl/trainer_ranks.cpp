// The parts of Trainer that keep the ranks of an MPI job in step with one process
// (docs/cluster.md, "How the bits stay those of one process"): the rollout exchange, the
// one-process batch shapes, the agreed stop and the per-update state check. With one rank each
// is a no-op or the plain single-process step.
#include <algorithm>
#include <chrono>

#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/rl/trainer.hpp"

namespace parkbench::rl {

int Trainer::batch_columns(int count, int total) { return count == 1 && total > 1 ? 2 : count; }

void Trainer::gather_rollout(std::int64_t local_steps) {
  const auto start = std::chrono::steady_clock::now();
  if (local_buffer_) {
    local_buffer_->pack(pack_scratch_);
    std::vector<std::uint8_t> all;
    std::vector<std::size_t> sizes;
    comm_->allgather(pack_scratch_.data(), pack_scratch_.size(), all, sizes);
    std::size_t at = 0;
    for (int r = 0; r < comm_->size(); ++r) {
      const mpi::Block block = mpi::block_of(config_.num_envs, r, comm_->size());
      // Blocks differ by at most one env: at most two scratch shapes.
      auto part = std::find_if(rank_parts_.begin(), rank_parts_.end(),
                               [&](const auto& p) { return p->n_envs() == block.count; });
      if (part == rank_parts_.end())
        part = rank_parts_.insert(
            rank_parts_.end(), std::make_unique<RolloutBuffer>(network_config_, config_.ppo.n_steps,
                                                               block.count, masked_));
      (*part)->unpack(all.data() + at, sizes[static_cast<std::size_t>(r)]);
      buffer_->copy_envs_from(**part, block.begin);
      at += sizes[static_cast<std::size_t>(r)];
    }
    for (std::int64_t steps : mpi::allgather_value(*comm_, local_steps)) env_steps_ += steps;
    episode_records_ = mpi::allgather_values(*comm_, episode_records_);
    // Each rank's records are in (step, env) order and the ranks' env blocks in rank order.
    std::stable_sort(
        episode_records_.begin(), episode_records_.end(),
        [](const EpisodeRecord& a, const EpisodeRecord& b) { return a.step < b.step; });
  } else {
    env_steps_ += local_steps;
  }
  for (const EpisodeRecord& e : episode_records_)
    on_episode(e.success != 0, e.scenario_index, e.episode_return, e.length);
  episode_records_.clear();
  gather_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Eigen computes a one-column product as a matrix-vector product, whose sums run in another
// order than the matrix-matrix product of two or more columns (which gives each column the same
// bits whatever the column count). So a rank whose share of a batch is one column, where one
// process would forward two or more, forwards its column twice.
void Trainer::forward_like_one_process(ObservationBatch& batch, int count, int total,
                                       NetworkOutput& out) {
  if (count == 1 && total > 1) {
    batch.ego.col(1) = batch.ego.col(0);
    const int points = network_config_.max_points;
    batch.points.middleCols(points, points) = batch.points.middleCols(0, points);
    batch.mask.col(1) = batch.mask.col(0);
  }
  network_->forward(batch, act_cache_, out);
}

// SB3's truncation handling: a time-limit end is not a terminal state, so its reward gets
// gamma * V(final observation) added, as if the episode went on. One forward per step over that
// step's truncated envs, as one process does it; run after the rollout so that the ranks need
// to agree only once on how many envs each step had truncated.
void Trainer::bootstrap_truncations(RolloutBuffer& buffer) {
  std::vector<int> global = finals_per_step_;
  if (comm_->size() > 1) {
    const std::vector<int> all = mpi::allgather_values(*comm_, finals_per_step_);
    std::fill(global.begin(), global.end(), 0);
    for (std::size_t i = 0; i < all.size(); ++i) global[i % global.size()] += all[i];
  }
  const auto gamma = static_cast<float>(config_.ppo.gamma);
  std::size_t k = 0;
  for (int t = 0; t < config_.ppo.n_steps; ++t) {
    const int count = finals_per_step_[static_cast<std::size_t>(t)];
    if (count == 0) continue;
    final_batch_.resize(network_config_, batch_columns(count, global[static_cast<std::size_t>(t)]));
    for (int j = 0; j < count; ++j)
      final_batch_.set(j, final_observations_[k + static_cast<std::size_t>(j)]);
    forward_like_one_process(final_batch_, count, global[static_cast<std::size_t>(t)], final_out_);
    for (int j = 0; j < count; ++j, ++k)
      buffer.add_reward(t, final_env_[k], gamma * final_out_.values[j]);
  }
}

bool Trainer::agreed_stop(bool stop) const {
  return comm_->size() > 1 ? mpi::any_rank(*comm_, stop) : stop;
}

// Every rank must hold the same bits after each update; a checksum of everything an update
// changes finds a rank that went its own way (another binary, a lost message) at once.
void Trainer::check_same_state() const {
  if (comm_->size() == 1) return;
  const auto& p = network_->parameters();
  const Adam& adam = ppo_->optimizer();
  std::uint64_t h = fnv1a(p.data(), sizeof(float) * static_cast<std::size_t>(p.size()));
  h = fnv1a(adam.first_moment().data(), sizeof(float) * static_cast<std::size_t>(adam.size()), h);
  h = fnv1a(adam.second_moment().data(), sizeof(float) * static_cast<std::size_t>(adam.size()), h);
  h = fnv1a(rng_.state(), 4 * sizeof(std::uint64_t), h);
  mpi::require_same_on_all_ranks(
      *comm_, h, "the parameters, optimiser state and RNG at update " + std::to_string(updates_));
}

}  // namespace parkbench::rl

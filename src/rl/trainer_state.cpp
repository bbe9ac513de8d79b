// The Trainer's state in and out, and its judgements: the exported policy, checkpoints and
// their exact restore, validation on the validation scenes, greedy or sampled evaluation. Split
// from trainer.cpp, which holds the construction and the PPO loop.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/rl/trainer.hpp"
#include "trainer_env.hpp"

namespace parkbench::rl {
Checkpoint Trainer::export_policy(const std::string& config_json) const {
  Checkpoint c;
  c.env = config_.env;
  c.chunking = config_.chunking;
  c.network_config = network_config_;
  c.network = serialize_network(*network_);
  c.curriculum = curriculum_.state();
  c.trainer.updates = updates_;
  c.trainer.env_steps = env_steps_;
  c.trainer.episodes = episodes_;
  c.trainer.seed = config_.seed;
  c.config_json = config_json;
  return c;
}

namespace {
std::string format_exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string serialize_validation(const ValidationProgress& v) {
  std::string text = "update " + std::to_string(v.update) + "\nsuccess_rate " +
                     format_exact(v.success_rate) + "\nbest_success " +
                     format_exact(v.best_success) + "\nbest_update " +
                     std::to_string(v.best_update) + "\ngroup_success";
  for (double x : v.group_success) text += " " + format_exact(x);
  return text + "\n";
}

ValidationProgress parse_validation(const std::string& text, std::size_t groups,
                                    const std::string& context) {
  ValidationProgress v;
  std::istringstream in(text);
  std::string key, group_key;
  bool ok = static_cast<bool>(in >> key >> v.update) && key == "update" &&
            (in >> key >> v.success_rate) && key == "success_rate" &&
            (in >> key >> v.best_success) && key == "best_success" &&
            (in >> key >> v.best_update) && key == "best_update" && (in >> group_key) &&
            group_key == "group_success";
  double x = 0.0;
  while (ok && in >> x) v.group_success.push_back(x);
  if (!ok || (v.update > 0 && v.group_success.size() != groups))
    throw Error(context + ": section 'validation' is malformed or has " +
                std::to_string(v.group_success.size()) + " group values for " +
                std::to_string(groups) + " validation groups");
  return v;
}
}  // namespace

Checkpoint Trainer::checkpoint(const std::string& config_json) const {
  Checkpoint c = export_policy(config_json);
  c.optimizer = ppo_->optimizer().serialize();
  for (int i = 0; i < 4; ++i) c.trainer.rng[i] = rng_.state()[i];
  // Optional sections only where the run uses them: other checkpoints keep their bytes.
  if (auto_) c.extra_sections["auto_curriculum"] = auto_->serialize_state();
  if (config_.validation.enabled())
    c.extra_sections["validation"] = serialize_validation(validation_);
  return c;
}

std::vector<std::string> Trainer::restore(const Checkpoint& checkpoint,
                                          const std::string& context) {
  if (checkpoint.is_policy())
    throw Error(context + ": an exported policy has no optimiser state; cannot resume from it");
  std::vector<std::string> reward_changes =
      check_compatible(checkpoint, config_.env, config_.chunking, network_config_, context);
  load_parameters(*network_, checkpoint.network, context);
  ppo_->optimizer().deserialize(checkpoint.optimizer, context + " (optimizer)");
  // The optimiser's learning rate follows the current config (a resumed run may change it).
  ppo_->optimizer().set_learning_rate(config_.ppo.learning_rate);
  curriculum_.restore(checkpoint.curriculum);
  updates_ = checkpoint.trainer.updates;
  env_steps_ = checkpoint.trainer.env_steps;
  episodes_ = checkpoint.trainer.episodes;
  std::uint64_t s[4];
  for (int i = 0; i < 4; ++i) s[i] = checkpoint.trainer.rng[i];
  rng_.set_state(s);
  if (auto_) {
    // A checkpoint from before the automatic curriculum was switched on starts it fresh.
    const auto it = checkpoint.extra_sections.find("auto_curriculum");
    if (it != checkpoint.extra_sections.end()) auto_->restore_serialized(it->second, context);
  }
  if (config_.validation.enabled()) {
    const auto it = checkpoint.extra_sections.find("validation");
    if (it != checkpoint.extra_sections.end()) {
      validation_ = parse_validation(it->second, validation_groups_.groups.size(), context);
      validation_.group_success.resize(validation_groups_.groups.size(), 0.0);
    }
  }
  synced_ = false;
  return reward_changes;
}

void Trainer::set_validation_scenes(WorldSet worlds, SceneGroups groups) {
  if (worlds.empty()) throw Error("Trainer::set_validation_scenes: no validation scenes");
  if (groups.empty()) groups = SceneGroups::single(worlds.size(), "validation");
  groups.validate(worlds.size());
  validation_worlds_ = std::move(worlds);
  validation_groups_ = std::move(groups);
  // One value per group from the start, so every progress row has the same columns.
  validation_.group_success.assign(validation_groups_.groups.size(), 0.0);
}

std::vector<std::uint8_t> Trainer::validate_policy() const {
  if (validation_worlds_.empty())
    throw Error("Trainer::validate_policy: no validation scenes (set_validation_scenes)");
  auto parking = std::make_unique<ParkingEnv>(validation_worlds_, config_.env);
  parking->set_max_episode_steps(config_.validation.max_episode_steps);
  ActionChunking env(std::move(parking), config_.chunking);
  StepResult r;
  SingleOutput out;
  std::vector<int> actions(static_cast<std::size_t>(network_config_.action_heads));
  std::vector<std::uint8_t> masks(static_cast<std::size_t>(network_config_.logits_size()));
  // Each rank runs its block of the scenes (an episode depends on its scene alone).
  const mpi::Block mine = mpi::my_block(static_cast<int>(validation_worlds_.size()), *comm_);
  std::vector<std::uint8_t> success(static_cast<std::size_t>(mine.count), 0);
  ResetOptions options;
  for (int k = 0; k < mine.count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    // No start sampler: the scene's logged start, so the RNG plays no part.
    options.scenario_index = mine.begin + k;
    env.reset(std::uint64_t{0}, options, r);
    while (!r.terminated && !r.truncated) {
      network_->act(r.observation, out);
      if (masked_)
        greedy_masked_actions(env, out.logits.data(), actions.data(), masks.data());
      else
        greedy_actions(out.logits.data(), network_config_.action_heads,
                       network_config_.action_choices, actions.data());
      env.step(actions.data(), r);
    }
    success[i] = r.info.outcome == Outcome::Goal ? 1 : 0;
  }
  return comm_->size() > 1 ? mpi::allgather_values(*comm_, success) : success;
}

void Trainer::run_validation(ValidationProgress& v) {
  const std::vector<std::uint8_t> success = validate_policy();
  const std::size_t groups = validation_groups_.groups.size();
  std::vector<double> hits(groups, 0.0), counts(groups, 0.0);
  double total = 0.0;
  for (std::size_t i = 0; i < success.size(); ++i) {
    const auto g = static_cast<std::size_t>(validation_groups_.scenario_group[i]);
    hits[g] += success[i];
    counts[g] += 1.0;
    total += success[i];
  }
  v.ran = true;
  v.update = updates_;
  v.success_rate = total / static_cast<double>(success.size());
  v.group_success.assign(groups, 0.0);
  for (std::size_t g = 0; g < groups; ++g) v.group_success[g] = hits[g] / counts[g];
  // Strictly better only: of equal checkpoints the earliest stays the best.
  v.new_best = v.success_rate > v.best_success;
  if (v.new_best) {
    v.best_success = v.success_rate;
    v.best_update = updates_;
  }
}

EvalResult Trainer::evaluate(int episodes, std::uint64_t seed, bool greedy) {
  auto env = detail::make_env(worlds_, config_, curriculum_.stage(), config_.curriculum);
  Rng rng(seed);
  StepResult r;
  SingleOutput out;
  std::vector<int> actions(static_cast<std::size_t>(network_config_.action_heads));
  std::vector<std::uint8_t> masks(static_cast<std::size_t>(network_config_.logits_size()));
  std::vector<double> uniforms(static_cast<std::size_t>(network_config_.action_heads));
  EvalResult result;
  result.episodes = episodes;
  for (int k = 0; k < episodes; ++k) {
    env->reset(k == 0 ? std::optional<std::uint64_t>(seed) : std::nullopt, {}, r);
    while (!r.terminated && !r.truncated) {
      network_->act(r.observation, out);
      if (masked_ && greedy) {
        greedy_masked_actions(*env, out.logits.data(), actions.data(), masks.data());
      } else if (masked_) {
        for (double& u : uniforms) u = rng.uniform();
        sample_masked_actions(*env, out.logits.data(), uniforms.data(), actions.data(),
                              masks.data());
      } else if (greedy) {
        greedy_actions(out.logits.data(), network_config_.action_heads,
                       network_config_.action_choices, actions.data());
      } else {
        sample_actions(out.logits.data(), network_config_.action_heads,
                       network_config_.action_choices, rng, actions.data());
      }
      env->step(actions.data(), r);
    }
    const Outcome o = r.info.outcome;
    result.success_rate += o == Outcome::Goal;
    result.collision_rate += o == Outcome::Collision;
    result.out_of_bounds_rate += o == Outcome::OutOfBounds;
    result.truncated_rate += o == Outcome::Truncated || (r.truncated && o != Outcome::Goal);
    result.stuck_rate += o == Outcome::Stuck;
    result.mean_length += r.info.steps;
  }
  if (episodes > 0) {
    result.success_rate /= episodes;
    result.collision_rate /= episodes;
    result.out_of_bounds_rate /= episodes;
    result.truncated_rate /= episodes;
    result.stuck_rate /= episodes;
    result.mean_length /= episodes;
  }
  return result;
}

}  // namespace parkbench::rl

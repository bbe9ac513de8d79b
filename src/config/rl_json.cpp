// JSON for the rl configs (conventions: include/parkbench/config/config_json.hpp).
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "parkbench/config/config_json.hpp"

namespace parkbench {

namespace {
using nlohmann::json;

template <class T>
void read_integer(detail::ConfigReader& r, const char* key, T& field, const std::string& owner) {
  const json* v = r.take(key);
  if (!v) return;
  if (!v->is_number_integer())
    throw Error("config key '" + owner + "/" + key + "': expected an integer, got " + v->dump());
  field = v->get<T>();
}
void read_optional(detail::ConfigReader& r, const char* key, std::optional<double>& field,
                   const std::string& owner) {
  const json* v = r.take(key);
  if (!v) return;
  if (v->is_null()) {
    field.reset();
  } else if (v->is_number()) {
    field = v->get<double>();
  } else {
    throw Error("config key '" + owner + "/" + key + "': expected a number or null, got " +
                v->dump());
  }
}
template <class E, std::size_t N>
void read_enum(detail::ConfigReader& r, const char* key, E& field, const std::string& owner,
               const std::pair<const char*, E> (&names)[N]) {
  const json* v = r.take(key);
  if (!v) return;
  std::string known;
  for (const auto& [name, value] : names) {
    if (v->is_string() && v->get<std::string>() == name) {
      field = value;
      return;
    }
    known += std::string(known.empty() ? "" : ", ") + name;
  }
  throw Error("config key '" + owner + "/" + key + "': " + v->dump() + " is not one of " + known);
}
json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// A scheduled hyper-parameter as the RL Zoo writes it: a number (constant) or "lin_<number>"
// (linear in progress_remaining, SB3's linear_schedule). The value's range is checked by
// PpoConfig::validate(); here only the form.
void read_schedule(detail::ConfigReader& r, const char* key, double& value, rl::Schedule& schedule,
                   const std::string& owner) {
  const json* v = r.take(key);
  if (!v) return;
  const std::string where = "config key '" + owner + "/" + key + "': ";
  if (v->is_number()) {
    if (!std::isfinite(v->get<double>()))
      throw Error(where + "value " + v->dump() + " must be finite");
    value = v->get<double>();
    schedule = rl::Schedule::Constant;
    return;
  }
  if (!v->is_string())
    throw Error(where + "expected a number or \"lin_<number>\", got " + v->dump());
  const std::string text = v->get<std::string>();
  const std::string prefix = "lin_";
  std::size_t used = 0;
  double parsed = 0.0;
  bool ok = text.rfind(prefix, 0) == 0 && text.size() > prefix.size();
  if (ok) {
    try {
      parsed = std::stod(text.substr(prefix.size()), &used);
    } catch (const std::exception&) {
      ok = false;
    }
    ok = ok && used == text.size() - prefix.size();
  }
  if (!ok) throw Error(where + "expected a number or \"lin_<number>\", got " + v->dump());
  if (!std::isfinite(parsed) || parsed < 0.0)
    throw Error(where + "schedule value " + v->dump() + " must be finite and >= 0");
  value = parsed;
  schedule = rl::Schedule::Linear;
}
json schedule_json(double value, rl::Schedule schedule) {
  if (schedule == rl::Schedule::Constant) return json(value);
  std::ostringstream text;
  text.precision(17);
  text << "lin_" << value;
  return json(text.str());
}

constexpr std::pair<const char*, ChunkMode> kChunkModes[] = {{"sequence", ChunkMode::Sequence},
                                                             {"repeat", ChunkMode::Repeat}};
constexpr std::pair<const char*, StartMode> kStartModes[] = {
    {"rollout_heading", StartMode::RolloutHeading},
    {"sampled_heading", StartMode::SampledHeading},
    {"logged_start", StartMode::LoggedStart},
    {"demonstration", StartMode::Demonstration}};
constexpr std::pair<const char*, PromotionRule> kRules[] = {
    {"success_rate", PromotionRule::SuccessRate}, {"fixed_schedule", PromotionRule::FixedSchedule}};
constexpr std::pair<const char*, RolloutSelection> kRolloutSelections[] = {
    {"best_of_all", RolloutSelection::BestOfAll},
    {"best_if_greedy_fails", RolloutSelection::BestIfGreedyFails},
    {"first_success", RolloutSelection::FirstSuccess}};
constexpr std::pair<const char*, rl::Activation> kActivations[] = {
    {"relu", rl::Activation::ReLU}, {"tanh", rl::Activation::Tanh}};
template <class E, std::size_t N>
const char* name_of(E value, const std::pair<const char*, E> (&names)[N]) {
  for (const auto& [name, v] : names)
    if (v == value) return name;
  return "?";
}
}  // namespace

void to_json(json& j, const ActionChunkingConfig& v) {
  j = json {{"horizon", v.horizon}, {"mode", name_of(v.mode, kChunkModes)}};
}
void from_json(const json& j, ActionChunkingConfig& v) {
  parkbench::detail::ConfigReader r(j, "chunking");
  r.read("horizon", v.horizon);
  read_enum(r, "mode", v.mode, "chunking", kChunkModes);
  r.finish();
  v.validate();
}

void to_json(json& j, const CurriculumStage& v) {
  j = json {{"mode", name_of(v.mode, kStartModes)}, {"min_distance_m", v.min_distance_m},
            {"max_distance_m", v.max_distance_m}, {"max_heading_deg", v.max_heading_deg},
            {"max_episode_steps", v.max_episode_steps}};
  if (v.mode == StartMode::Demonstration) {
    j["min_share"] = v.min_share;
    j["max_share"] = v.max_share;
  }
}
void from_json(const json& j, CurriculumStage& v) {
  parkbench::detail::ConfigReader r(j, "stage");
  read_enum(r, "mode", v.mode, "stage", kStartModes);
  r.read("min_distance_m", v.min_distance_m);
  r.read("max_distance_m", v.max_distance_m);
  r.read("max_heading_deg", v.max_heading_deg);
  r.read("max_episode_steps", v.max_episode_steps);
  r.read("min_share", v.min_share);
  r.read("max_share", v.max_share);
  r.finish();
}

void to_json(json& j, const AutoCurriculumConfig& v) {
  j = json {{"enabled", v.enabled},
            {"lo", v.lo},
            {"hi", v.hi},
            {"window_episodes", v.window_episodes},
            {"min_episodes", v.min_episodes},
            {"mastered_weight", v.mastered_weight},
            {"max_stage_episodes", v.max_stage_episodes}};
}
void from_json(const json& j, AutoCurriculumConfig& v) {
  parkbench::detail::ConfigReader r(j, "auto_curriculum");
  r.read("enabled", v.enabled);
  r.read("lo", v.lo);
  r.read("hi", v.hi);
  r.read("window_episodes", v.window_episodes);
  r.read("min_episodes", v.min_episodes);
  r.read("mastered_weight", v.mastered_weight);
  r.read("max_stage_episodes", v.max_stage_episodes);
  r.finish();
  v.validate();
}

void to_json(json& j, const CurriculumConfig& v) {
  j = json {{"stages", v.stages},
            {"rule", name_of(v.rule, kRules)},
            {"window_episodes", v.window_episodes},
            {"success_threshold", v.success_threshold},
            {"min_episodes_per_stage", v.min_episodes_per_stage},
            {"max_stage_env_steps", v.max_stage_env_steps},
            {"stage_env_steps", v.stage_env_steps},
            {"replay_fraction", v.replay_fraction}};
}
void from_json(const json& j, CurriculumConfig& v) {
  parkbench::detail::ConfigReader r(j, "curriculum");
  if (const json* stages = r.take("stages")) {
    if (!stages->is_array()) throw Error("config key 'curriculum/stages': expected an array");
    v.stages.clear();
    for (std::size_t i = 0; i < stages->size(); ++i) {
      CurriculumStage s;
      try {
        from_json((*stages)[i], s);
      } catch (const Error& e) {
        throw Error("config key 'curriculum/stages/" + std::to_string(i) + "': " + e.what());
      }
      v.stages.push_back(s);
    }
  }
  read_enum(r, "rule", v.rule, "curriculum", kRules);
  r.read("window_episodes", v.window_episodes);
  r.read("success_threshold", v.success_threshold);
  r.read("min_episodes_per_stage", v.min_episodes_per_stage);
  if (const json* cap = r.take("max_stage_env_steps")) {
    if (!cap->is_number_integer())
      throw Error("config key 'curriculum/max_stage_env_steps': expected an integer, got " +
                  cap->dump());
    v.max_stage_env_steps = cap->get<std::int64_t>();
  }
  if (const json* steps = r.take("stage_env_steps")) v.stage_env_steps = steps->get<std::vector<std::int64_t>>();
  r.read("replay_fraction", v.replay_fraction);
  r.finish();
  v.validate();
}

void to_json(json& j, const RlPlannerConfig& v) {
  j = json {{"policy", v.policy},
            {"max_steps", v.max_steps},
            {"shield", v.shield},
            {"shield_pivot_penalty", v.shield_pivot_penalty},
            {"shield_max_nodes", v.shield_max_nodes},
            {"shield_lookahead", v.shield_lookahead},
            {"shield_candidates", v.shield_candidates},
            {"shield_avoid_revisits", v.shield_avoid_revisits},
            {"rollouts", v.rollouts},
            {"sample_temperature", v.sample_temperature},
            {"sample_seed", v.sample_seed},
            {"sample_max_steps", v.sample_max_steps},
            {"rollout_selection", name_of(v.rollout_selection, kRolloutSelections)},
            {"stop_greedy_loops", v.stop_greedy_loops},
            {"goal_shot", v.goal_shot},
            {"goal_shot_radius_m", v.goal_shot_radius_m},
            {"goal_shot_candidates", v.goal_shot_candidates},
            {"goal_shot_steer_levels", v.goal_shot_steer_levels},
            {"goal_shot_max_pivots", v.goal_shot_max_pivots},
            {"goal_shot_margin_m", v.goal_shot_margin_m}};
}
void from_json(const json& j, RlPlannerConfig& v) {
  parkbench::detail::ConfigReader r(j, "rl");
  // A preset replaces the whole struct first; the other keys then override single fields.
  std::string preset;
  r.read("preset", preset);
  if (!preset.empty()) {
    try {
      v = RlPlannerConfig::preset(preset);
    } catch (const Error& e) {
      throw Error("config key 'preset' (rl): " + std::string(e.what()).substr(12));
    }
  }
  r.read("policy", v.policy);
  r.read("max_steps", v.max_steps);
  r.read("shield", v.shield);
  r.read("shield_pivot_penalty", v.shield_pivot_penalty);
  r.read("shield_max_nodes", v.shield_max_nodes);
  r.read("shield_lookahead", v.shield_lookahead);
  r.read("shield_candidates", v.shield_candidates);
  r.read("shield_avoid_revisits", v.shield_avoid_revisits);
  r.read("rollouts", v.rollouts);
  r.read("sample_temperature", v.sample_temperature);
  r.read("sample_seed", v.sample_seed);
  r.read("sample_max_steps", v.sample_max_steps);
  read_enum(r, "rollout_selection", v.rollout_selection, "rl", kRolloutSelections);
  r.read("stop_greedy_loops", v.stop_greedy_loops);
  r.read("goal_shot", v.goal_shot);
  r.read("goal_shot_radius_m", v.goal_shot_radius_m);
  r.read("goal_shot_candidates", v.goal_shot_candidates);
  r.read("goal_shot_steer_levels", v.goal_shot_steer_levels);
  r.read("goal_shot_max_pivots", v.goal_shot_max_pivots);
  r.read("goal_shot_margin_m", v.goal_shot_margin_m);
  r.finish();
  v.validate();
}

namespace rl {

void to_json(json& j, const NetworkConfig& v) {
  j = json {{"ego_dim", v.ego_dim},           {"max_points", v.max_points},
            {"point_dim", v.point_dim},       {"embed_dim", v.embed_dim},
            {"num_heads", v.num_heads},       {"point_hidden", v.point_hidden},
            {"ego_hidden", v.ego_hidden},     {"trunk_hidden", v.trunk_hidden},
            {"trunk_layers", v.trunk_layers}, {"action_heads", v.action_heads},
            {"action_choices", v.action_choices}, {"shared_trunk", v.shared_trunk},
            {"layer_norm", v.layer_norm},
            {"encoder_activation", name_of(v.encoder_activation, kActivations)},
            {"trunk_activation", name_of(v.trunk_activation, kActivations)}};
}
void from_json(const json& j, NetworkConfig& v) {
  parkbench::detail::ConfigReader r(j, "network");
  r.read("ego_dim", v.ego_dim);
  r.read("max_points", v.max_points);
  r.read("point_dim", v.point_dim);
  r.read("embed_dim", v.embed_dim);
  r.read("num_heads", v.num_heads);
  r.read("point_hidden", v.point_hidden);
  r.read("ego_hidden", v.ego_hidden);
  r.read("trunk_hidden", v.trunk_hidden);
  r.read("trunk_layers", v.trunk_layers);
  r.read("action_heads", v.action_heads);
  r.read("action_choices", v.action_choices);
  r.read("shared_trunk", v.shared_trunk);
  r.read("layer_norm", v.layer_norm);
  read_enum(r, "encoder_activation", v.encoder_activation, "network", kActivations);
  read_enum(r, "trunk_activation", v.trunk_activation, "network", kActivations);
  r.finish();
  v.validate();
}

void to_json(json& j, const PpoConfig& v) {
  j = json {{"n_steps", v.n_steps},
            {"batch_size", v.batch_size},
            {"n_epochs", v.n_epochs},
            {"gamma", v.gamma},
            {"gae_lambda", v.gae_lambda},
            {"clip_range", schedule_json(v.clip_range, v.clip_range_schedule)},
            {"clip_range_vf", optional_json(v.clip_range_vf)},
            {"normalize_advantage", v.normalize_advantage},
            {"ent_coef", v.ent_coef},
            {"bc_coef", v.bc_coef},
            {"bc_batch_size", v.bc_batch_size},
            {"vf_coef", v.vf_coef},
            {"max_grad_norm", v.max_grad_norm},
            {"target_kl", optional_json(v.target_kl)},
            {"learning_rate", schedule_json(v.learning_rate, v.learning_rate_schedule)}};
}
void from_json(const json& j, PpoConfig& v) {
  parkbench::detail::ConfigReader r(j, "ppo");
  r.read("n_steps", v.n_steps);
  r.read("batch_size", v.batch_size);
  r.read("n_epochs", v.n_epochs);
  r.read("gamma", v.gamma);
  r.read("gae_lambda", v.gae_lambda);
  read_schedule(r, "clip_range", v.clip_range, v.clip_range_schedule, "ppo");
  read_optional(r, "clip_range_vf", v.clip_range_vf, "ppo");
  r.read("normalize_advantage", v.normalize_advantage);
  r.read("ent_coef", v.ent_coef);
  r.read("bc_coef", v.bc_coef);
  r.read("bc_batch_size", v.bc_batch_size);
  r.read("vf_coef", v.vf_coef);
  r.read("max_grad_norm", v.max_grad_norm);
  read_optional(r, "target_kl", v.target_kl, "ppo");
  read_schedule(r, "learning_rate", v.learning_rate, v.learning_rate_schedule, "ppo");
  r.finish();
  v.validate();
}

void to_json(json& j, const TrainConfig& v) {
  j = json {{"env", v.env},
            {"chunking", v.chunking},
            {"curriculum", v.curriculum},
            {"network", v.network},
            {"ppo", v.ppo},
            {"num_envs", v.num_envs},
            {"num_threads", v.num_threads},
            {"total_env_steps", v.total_env_steps},
            {"seed", v.seed},
            {"checkpoint_every", v.checkpoint_every},
            {"start_stage", v.start_stage}};
  if (!v.demonstrations.empty()) j["demonstrations"] = v.demonstrations;
  // The pipeline sections only where used, so that older configs write what they always did.
  if (!v.scenes.empty()) j["scenes"] = v.scenes;
  if (v.validation.every_updates > 0 || !v.validation.scenes.empty()) j["validation"] = v.validation;
  if (v.expert.enabled) j["expert"] = v.expert;
  if (v.auto_curriculum.enabled) j["auto_curriculum"] = v.auto_curriculum;
}

void to_json(json& j, const GeneratedScenes& v) {
  j = json {{"family", v.family}, {"level", v.level}, {"seed", v.seed}, {"n", v.n}};
}
void from_json(const json& j, GeneratedScenes& v) {
  parkbench::detail::ConfigReader r(j, "generated");
  r.read("family", v.family);
  r.read("level", v.level);
  read_integer(r, "seed", v.seed, "generated");
  r.read("n", v.n);
  r.finish();
}

void to_json(json& j, const SceneSources& v) {
  j = json {{"generated", v.generated}, {"folders", v.folders},
            {"generator_config", v.generator_config}, {"check_solvable", v.check_solvable},
            {"threads", v.threads}};
}
void from_json(const json& j, SceneSources& v) {
  parkbench::detail::ConfigReader r(j, "scenes");
  if (const json* list = r.take("generated")) {
    if (!list->is_array()) throw Error("config key 'scenes/generated': expected an array");
    v.generated.clear();
    for (std::size_t i = 0; i < list->size(); ++i) {
      GeneratedScenes g;
      try {
        from_json((*list)[i], g);
      } catch (const Error& e) {
        throw Error("config key 'scenes/generated/" + std::to_string(i) + "': " + e.what());
      }
      v.generated.push_back(g);
    }
  }
  if (const json* list = r.take("folders")) {
    if (!list->is_array()) throw Error("config key 'scenes/folders': expected an array");
    v.folders.clear();
    for (std::size_t i = 0; i < list->size(); ++i) {
      if (!(*list)[i].is_string())
        throw Error("config key 'scenes/folders/" + std::to_string(i) +
                    "': expected a string, got " + (*list)[i].dump());
      v.folders.push_back((*list)[i].get<std::string>());
    }
  }
  r.read("generator_config", v.generator_config);
  r.read("check_solvable", v.check_solvable);
  r.read("threads", v.threads);
  r.finish();
}

void to_json(json& j, const ValidationConfig& v) {
  j = json {{"scenes", v.scenes}, {"every_updates", v.every_updates},
            {"max_episode_steps", v.max_episode_steps}};
}
void from_json(const json& j, ValidationConfig& v) {
  parkbench::detail::ConfigReader r(j, "validation");
  r.read_object("scenes", v.scenes);
  r.read("every_updates", v.every_updates);
  r.read("max_episode_steps", v.max_episode_steps);
  r.finish();
}

void to_json(json& j, const ExpertConfig& v) {
  j = json {{"enabled", v.enabled},
            {"extra_per_scenario", v.extra_per_scenario},
            {"start_share", v.start_share},
            {"perturb_xy_m", v.perturb_xy_m},
            {"perturb_heading_deg", v.perturb_heading_deg},
            {"seed", v.seed},
            {"threads", v.threads},
            {"part_scenes", v.part_scenes},
            {"bc_epochs", v.bc_epochs},
            {"bc_learning_rate", v.bc_learning_rate}};
}
void from_json(const json& j, ExpertConfig& v) {
  parkbench::detail::ConfigReader r(j, "expert");
  r.read("enabled", v.enabled);
  r.read("extra_per_scenario", v.extra_per_scenario);
  r.read("start_share", v.start_share);
  r.read("perturb_xy_m", v.perturb_xy_m);
  r.read("perturb_heading_deg", v.perturb_heading_deg);
  read_integer(r, "seed", v.seed, "expert");
  r.read("threads", v.threads);
  r.read("part_scenes", v.part_scenes);
  r.read("bc_epochs", v.bc_epochs);
  r.read("bc_learning_rate", v.bc_learning_rate);
  r.finish();
}
void from_json(const json& j, TrainConfig& v) {
  parkbench::detail::ConfigReader r(j, "train");
  r.read_object("env", v.env);
  r.read_object("chunking", v.chunking);
  r.read_object("curriculum", v.curriculum);
  r.read_object("network", v.network);
  r.read_object("ppo", v.ppo);
  r.read("num_envs", v.num_envs);
  r.read("num_threads", v.num_threads);
  read_integer(r, "total_env_steps", v.total_env_steps, "train");
  read_integer(r, "seed", v.seed, "train");
  r.read("checkpoint_every", v.checkpoint_every);
  r.read("start_stage", v.start_stage);
  r.read("demonstrations", v.demonstrations);
  r.read_object("scenes", v.scenes);
  r.read_object("validation", v.validation);
  r.read_object("expert", v.expert);
  r.read_object("auto_curriculum", v.auto_curriculum);
  r.finish();
  v.validate();
}

}  // namespace rl
}  // namespace parkbench

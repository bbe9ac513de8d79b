#include "parkbench/classic/classic_config_json.hpp"

#include <algorithm>
#include <type_traits>

#include "parkbench/config/config_json.hpp"

namespace parkbench::classic {

using nlohmann::json;

void to_json(json& j, const CartPoleConfig& v) {
  j = json{{"max_episode_steps", v.max_episode_steps}};
}
void from_json(const json& j, CartPoleConfig& v) {
  parkbench::detail::ConfigReader r(j, "cartpole");
  r.read("max_episode_steps", v.max_episode_steps);
  r.finish();
  v.validate();
}
void to_json(json& j, const AcrobotConfig& v) {
  j = json{{"max_episode_steps", v.max_episode_steps}};
}
void from_json(const json& j, AcrobotConfig& v) {
  parkbench::detail::ConfigReader r(j, "acrobot");
  r.read("max_episode_steps", v.max_episode_steps);
  r.finish();
  v.validate();
}

void to_json(json& j, const ClassicTrainConfig& v) {
  j = json{{"env", v.env},
           {"network", v.network},
           {"ppo", v.ppo},
           {"num_envs", v.num_envs},
           {"num_threads", v.num_threads},
           {"total_env_steps", v.total_env_steps},
           {"seed", v.seed},
           {"normalize_observations", v.normalize_observations},
           {"normalize_rewards", v.normalize_rewards},
           {"clip_observations", v.clip_observations},
           {"clip_rewards", v.clip_rewards},
           {"eval_episodes", v.eval_episodes},
           {"eval_every_steps", v.eval_every_steps}};
  if (v.env == "cartpole") j["cartpole"] = v.cartpole;
  if (v.env == "acrobot") j["acrobot"] = v.acrobot;
}

namespace {
template <class T>
void read_int64(const json& j, const char* key, T& field) {
  const json* v = j.contains(key) ? &j.at(key) : nullptr;
  if (!v) return;
  if (!v->is_number_integer() || (std::is_unsigned_v<T> && v->get<long long>() < 0))
    throw Error(std::string("config key 'classic/") + key +
                "': expected a non-negative integer, got " + v->dump());
  field = v->get<T>();
}
}  // namespace

void from_json(const json& j, ClassicTrainConfig& v) {
  if (!j.is_object()) throw Error("classic config: expected a JSON object, got " + j.dump());
  parkbench::detail::ConfigReader r(j, "classic");
  r.read("env", v.env);
  if (std::find(env_names().begin(), env_names().end(), v.env) == env_names().end())
    throw Error("config key 'classic/env': unknown env \"" + v.env +
                "\" (known: cartpole, acrobot)");
  for (const std::string& other : env_names())
    if (other != v.env && j.contains(other))
      throw Error("config key 'classic/" + other + "': belongs to env '" + other +
                  "', not to the chosen env '" + v.env + "'");
  if (v.env == "cartpole") r.read_object("cartpole", v.cartpole);
  if (v.env == "acrobot") r.read_object("acrobot", v.acrobot);
  r.read_object("network", v.network);
  r.read_object("ppo", v.ppo);
  r.read("num_envs", v.num_envs);
  r.read("num_threads", v.num_threads);
  r.take("total_env_steps");
  read_int64(j, "total_env_steps", v.total_env_steps);
  r.take("seed");
  read_int64(j, "seed", v.seed);
  r.read("normalize_observations", v.normalize_observations);
  r.read("normalize_rewards", v.normalize_rewards);
  r.read("clip_observations", v.clip_observations);
  r.read("clip_rewards", v.clip_rewards);
  r.read("eval_episodes", v.eval_episodes);
  r.take("eval_every_steps");
  read_int64(j, "eval_every_steps", v.eval_every_steps);
  r.finish();
  v.validate();
}

ClassicTrainConfig load_classic_config(const std::filesystem::path& file, const std::string& env) {
  ClassicTrainConfig config;
  config.env = env;
  const json j = parkbench::detail::read_json_file(file);
  try {
    if (j.is_object() && j.contains("env") && j.at("env") != json(env))
      throw Error("config key 'classic/env': " + j.at("env").dump() + " does not match --env " +
                  env);
    from_json(j, config);
  } catch (const Error& e) {
    throw parkbench::detail::file_error(file, e);
  }
  return config;
}

}  // namespace parkbench::classic

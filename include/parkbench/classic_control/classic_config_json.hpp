#pragma once
// JSON form of the classic-control configs (conventions: parkbench/io/json_file.hpp). A
// ClassicTrainConfig file reads as the RL Zoo's hyperparams/ppo.yml entry does: keys left out
// keep SB3's defaults; "learning_rate" and "clip_range" take a number or "lin_<number>"; the
// env's own section ("cartpole" or "acrobot") is allowed only for that env.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/classic_control/classic_trainer.hpp"
#include "parkbench/io/field_json.hpp"

namespace parkbench::classic_control {

// CartPoleConfig and AcrobotConfig read and write through their field tables alone.
void to_json(nlohmann::json& j, const ClassicTrainConfig& value);
//! Reads onto `value` (its env is the default when the object has no "env" key).
void from_json(const nlohmann::json& j, ClassicTrainConfig& value);

//! Reads a config file for `env`: SB3's defaults, then the file's keys. Throws
//! parkbench::Error naming the file and the key if the file's "env" is another env, if it has
//! another env's section, or on any bad key or value.
ClassicTrainConfig load_classic_config(const std::filesystem::path& file, const std::string& env);

}  // namespace parkbench::classic_control

namespace parkbench::io {
template <>
struct CustomJson<classic_control::ClassicTrainConfig> : std::true_type {};
}  // namespace parkbench::io

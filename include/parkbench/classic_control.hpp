#pragma once
// Module classic_control in one include: CartPole and Acrobot, the PPO check against the RL Zoo.
#include "parkbench/classic_control/acrobot.hpp"
#include "parkbench/classic_control/cartpole.hpp"
#include "parkbench/classic_control/classic_config_json.hpp"
#include "parkbench/classic_control/classic_trainer.hpp"

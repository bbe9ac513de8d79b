#pragma once
// Umbrella header: the whole public API of parkbench in one include.

// World model
#include "parkbench/actions.hpp"
#include "parkbench/bicycle_model.hpp"
#include "parkbench/collision.hpp"
#include "parkbench/error.hpp"
#include "parkbench/footprint.hpp"
#include "parkbench/pose.hpp"
#include "parkbench/rng.hpp"
#include "parkbench/scenario.hpp"
#include "parkbench/vehicle.hpp"

// Scenario files, paths, configs
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/config_json.hpp"
#include "parkbench/io/path_io.hpp"
#include "parkbench/scenario_io.hpp"

// Environment and training environments
#include "parkbench/curriculum.hpp"
#include "parkbench/env.hpp"
#include "parkbench/environment.hpp"
#include "parkbench/thread_pool.hpp"
#include "parkbench/vector_env.hpp"
#include "parkbench/wrappers/action_chunking.hpp"

// Learning
#include "parkbench/rl/adam.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/policy_network.hpp"
#include "parkbench/rl/ppo.hpp"
#include "parkbench/rl/trainer.hpp"

// Planners and evaluation
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/eval/metrics.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/planner.hpp"
#include "parkbench/planners/planner_registry.hpp"
#include "parkbench/planners/reeds_shepp.hpp"
#include "parkbench/planners/rl_planner.hpp"
#include "parkbench/planners/safety_shield.hpp"

// Classic-control tasks (the PPO check against published SB3 results)
#include "parkbench/classic/acrobot.hpp"
#include "parkbench/classic/cartpole.hpp"
#include "parkbench/classic/classic_trainer.hpp"

// Rendering
#include "parkbench/render/line_plot.hpp"
#include "parkbench/render/svg_renderer.hpp"

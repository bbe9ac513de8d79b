#pragma once
// Umbrella header: the whole public API of parkbench in one include, module by module
// (include/parkbench/<module>/ mirrors src/<module>/; internals in <module>/detail/ are left out).

// The planning core (header-only: parkbench::core)
#include "parkbench/core/actions.hpp"
#include "parkbench/core/bicycle_model.hpp"
#include "parkbench/core/collision.hpp"
#include "parkbench/core/collision_config.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/core/limits.hpp"
#include "parkbench/core/path_point.hpp"
#include "parkbench/core/plan_result.hpp"
#include "parkbench/core/pose.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/core/vehicle.hpp"

// Scenario, path and TPCAP files
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/io/path_io.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/io/tpcap_io.hpp"

// Environment and training environments
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/angular_sector.hpp"
#include "parkbench/env/auto_curriculum.hpp"
#include "parkbench/env/bounds.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/curriculum_config.hpp"
#include "parkbench/env/curriculum_spawn.hpp"
#include "parkbench/env/env_config.hpp"
#include "parkbench/env/environment.hpp"
#include "parkbench/env/lookahead.hpp"
#include "parkbench/env/observation.hpp"
#include "parkbench/env/outcome.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/env/reset_options.hpp"
#include "parkbench/env/spaces.hpp"
#include "parkbench/env/start_sampler.hpp"
#include "parkbench/env/step_result.hpp"
#include "parkbench/env/thread_pool.hpp"
#include "parkbench/env/trajectory_point.hpp"
#include "parkbench/env/vector_env.hpp"
#include "parkbench/env/world.hpp"

// Ranks of a data-parallel job
#include "parkbench/mpi/byte_stream.hpp"
#include "parkbench/mpi/communicator.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/mpi/root_work.hpp"
#include "parkbench/mpi/work_share.hpp"

// Learning
#include "parkbench/rl/activation.hpp"
#include "parkbench/rl/adam.hpp"
#include "parkbench/rl/behaviour_cloning.hpp"
#include "parkbench/rl/callbacks.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/cross_attention.hpp"
#include "parkbench/rl/demonstration.hpp"
#include "parkbench/rl/gae.hpp"
#include "parkbench/rl/grad_clip.hpp"
#include "parkbench/rl/layer_norm.hpp"
#include "parkbench/rl/linear.hpp"
#include "parkbench/rl/masked_softmax.hpp"
#include "parkbench/rl/network_config.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/rl/observation_batch.hpp"
#include "parkbench/rl/parameters.hpp"
#include "parkbench/rl/policy_network.hpp"
#include "parkbench/rl/ppo.hpp"
#include "parkbench/rl/ppo_config.hpp"
#include "parkbench/rl/ppo_loss.hpp"
#include "parkbench/rl/rollout_buffer.hpp"
#include "parkbench/rl/running_mean_std.hpp"
#include "parkbench/rl/scene_sources.hpp"
#include "parkbench/rl/train_config.hpp"
#include "parkbench/rl/trainer.hpp"

// Search planners
#include "parkbench/planners/holonomic_heuristic.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/ompl_planner.hpp"
#include "parkbench/planners/planner.hpp"
#include "parkbench/planners/primitive_search.hpp"

// Planning with a learned policy
#include "parkbench/learned/goal_shot.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/learned/rl_search.hpp"
#include "parkbench/learned/safety_shield.hpp"
#include "parkbench/train/demonstration_search.hpp"

// Rendering
#include "parkbench/render/line_plot.hpp"
#include "parkbench/render/svg_renderer.hpp"
#include "parkbench/render/svg_writer.hpp"

// JSON configs
#include "parkbench/io/json_file.hpp"

// Evaluation and the planner registry
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/rank_evaluation.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/score/metrics.hpp"
#include "parkbench/score/perturbation.hpp"

// Scene generator
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/generator/scene_stats.hpp"
#include "parkbench/generator/solvability.hpp"

// Evaluation suites
#include "parkbench/eval/suite.hpp"

// From a path to a drive: smoothing, speed profiles, trajectories, closed-loop tracking
#include "parkbench/trajectory/motion_limits.hpp"
#include "parkbench/trajectory/smoother.hpp"
#include "parkbench/trajectory/speed_profile.hpp"
#include "parkbench/trajectory/tracked_evaluation.hpp"
#include "parkbench/trajectory/tracker.hpp"
#include "parkbench/trajectory/trajectory.hpp"
#include "parkbench/trajectory/trajectory_config_json.hpp"
#include "parkbench/trajectory/trajectory_io.hpp"
#include "parkbench/trajectory/trajectory_plots.hpp"

// Training pipeline
#include "parkbench/train/expert_phases.hpp"
#include "parkbench/train/scene_cache.hpp"
#include "parkbench/train/training_scenes.hpp"

// Classic-control tasks (the PPO check against published SB3 results)
#include "parkbench/classic_control/acrobot.hpp"
#include "parkbench/classic_control/cartpole.hpp"
#include "parkbench/classic_control/classic_config_json.hpp"
#include "parkbench/classic_control/classic_trainer.hpp"

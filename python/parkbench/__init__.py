"""parkbench: learned and classical path planning for tight parking spaces, from Python.

The C++ parking env with the Gymnasium API (ParkingEnv), a batched vector env stepped in C++
(VectorEnv), scene loading (ParkBench JSON, TPCAP CSV, generated scenes: generate), every
planner of the registry (plan) and evaluations with parkbench_eval's JSON (evaluate,
evaluate_suite); env ids for gymnasium.make (make, make_vec without gymnasium) and an SB3 VecEnv
(parkbench.sb3). See docs/python.md.
"""
from ._core import Error, Scene, load_path, parse_scene, set_log_level
from ._gym import AutoresetMode
from ._inputs import SHIPPED_POLICY, load_scenes
from .envs import HAVE_GYMNASIUM, OUTCOMES, ParkingEnv, VectorEnv, derive_env_seed
from .generation import (FAMILIES, SEED_RANGES, evaluate_suite, generate, generate_scene,
                         generator_levels)
from .planning import Plan, evaluate, plan, planner_presets, planners, render_svg, score
from .registration import DEFAULT_SCENARIOS, ENV_IDS, make, make_vec, register_envs

register_envs()  # gymnasium.make("parkbench/Parking-v0") after `import parkbench`

__all__ = [
    "Error", "Scene", "load_scenes", "parse_scene", "load_path", "derive_env_seed",
    "ParkingEnv", "VectorEnv", "OUTCOMES", "HAVE_GYMNASIUM", "SHIPPED_POLICY", "AutoresetMode",
    "ENV_IDS", "DEFAULT_SCENARIOS", "make", "make_vec",
    "set_log_level", "Plan", "plan", "score", "evaluate", "planners", "planner_presets", "render_svg",
    "FAMILIES", "SEED_RANGES", "generate", "generate_scene", "generator_levels", "evaluate_suite",
]
__version__ = "0.1.0"

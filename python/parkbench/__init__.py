"""parkbench: learned and classical path planning for tight parking spaces, from Python.

The C++ parking env with the Gymnasium API (ParkingEnv), a batched vector env stepped in C++
(VectorEnv), scene loading (ParkBench JSON, TPCAP CSV, generated scenes: generate), every
planner of the registry (plan) and evaluations with parkbench_eval's JSON (evaluate,
evaluate_suite). See docs/python.md.
"""
from ._core import Error, Scene, derive_env_seed, load_path, parse_scene, set_log_level
from ._inputs import SHIPPED_POLICY, load_scenes
from .envs import HAVE_GYMNASIUM, OUTCOMES, ParkingEnv, VectorEnv
from .generation import (FAMILIES, SEED_RANGES, evaluate_suite, generate, generate_scene,
                         generator_levels)
from .planning import Plan, evaluate, plan, planner_presets, planners, render_svg, score

__all__ = [
    "Error", "Scene", "load_scenes", "parse_scene", "load_path", "derive_env_seed",
    "ParkingEnv", "VectorEnv", "OUTCOMES", "HAVE_GYMNASIUM", "SHIPPED_POLICY",
    "set_log_level", "Plan", "plan", "score", "evaluate", "planners", "planner_presets", "render_svg",
]
__version__ = "0.1.0"

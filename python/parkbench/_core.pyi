"""Type stubs of the extension module parkbench._core (python/src/*.cpp).

Use the parkbench package; these classes are its C++ engine.
"""
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, "os.PathLike[str]"]
_Pose = Tuple[float, float, float]

class Error(ValueError):
    """parkbench::Error: bad input (file, config key, value); the message names it."""

class Scene:
    name: str
    source_path: str
    start: _Pose
    target: _Pose
    dropped_outliers: int
    @property
    def obstacles(self) -> List[npt.NDArray[np.float64]]: ...
    @property
    def obstacle_points(self) -> npt.NDArray[np.float64]: ...
    def copy(self) -> "Scene": ...
    def to_json(self) -> str: ...
    def save(self, file: _Path) -> None: ...

def load_scene(file: _Path, loader_json: str = "{}") -> Scene: ...
def load_scene_dir(dir: _Path, loader_json: str = "{}") -> List[Scene]: ...
def parse_scene(text: str, source: str = "text", loader_json: str = "{}") -> Scene: ...
def default_scene_dir(fallback: _Path) -> str: ...
def render_svg(scene: Scene, path: Optional[npt.ArrayLike] = None, title: str = "",
               footprints_every_m: float = 0.0, draw_points: bool = True) -> str: ...
def set_log_level(level: str) -> None: ...

_Obs = Dict[str, npt.NDArray[np.float32]]
OUTCOMES: Tuple[str, ...]

class ParkingEnv:
    def __init__(self, scenes: Sequence[Scene], config_json: str = "{}",
                 config_source: str = "config", chunking_json: Optional[str] = None,
                 curriculum_json: Optional[str] = None, curriculum_stage: int = 1,
                 promote: bool = True, observe: bool = True) -> None: ...
    def reset(self, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[_Obs, Dict[str, Any]]: ...
    def step(self, action: Any) -> Tuple[Optional[_Obs], float, bool, bool, Dict[str, Any]]: ...
    def render(self, footprints_every_m: float = 1.0) -> str: ...
    def action_masks(self, prefix: Sequence[int] = ()) -> npt.NDArray[np.bool_]: ...
    def set_curriculum_stage(self, stage: int) -> None: ...
    curriculum_stage: Optional[int]
    ego_dim: int
    max_points: int
    point_dim: int
    low: float
    high: float
    heads: int
    choices: int
    env_steps: int
    done: bool
    state: Tuple[float, float, float, float]
    trajectory: npt.NDArray[np.float64]
    scene: Scene
    scenes: List[Scene]
    num_scenes: int

class VectorEnv:
    def __init__(self, scenes: Sequence[Scene], num_envs: int, num_threads: int = 1,
                 copy: bool = True, config_json: str = "{}", config_source: str = "config",
                 chunking_json: Optional[str] = None, curriculum_json: Optional[str] = None,
                 curriculum_stage: int = 1, promote: bool = True, observe: bool = True) -> None: ...
    def reset(self, seed: Optional[int] = None,
              options: None = None) -> Tuple[_Obs, Dict[str, Any]]: ...
    def step(self, actions: npt.ArrayLike) -> Tuple[
        Optional[_Obs], npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.bool_],
        Dict[str, Any]]: ...
    def render(self, index: int = 0, footprints_every_m: float = 1.0) -> str: ...
    def set_curriculum_stage(self, stage: int) -> None: ...
    curriculum_stage: Optional[int]
    num_envs: int
    num_threads: int
    ego_dim: int
    max_points: int
    point_dim: int
    low: float
    high: float
    heads: int
    choices: int
    env_steps: int
    episodes: int

def planners() -> List[Tuple[str, str]]: ...
def planner_presets(planner: str) -> List[str]: ...
def plan(scene: Scene, planner: str, config_json: str, time_budget_s: float) -> Dict[str, Any]: ...
def score(scene: Scene, path: npt.ArrayLike) -> Dict[str, Any]: ...
def evaluate(scenes: Sequence[Scene], planner: str, config_json: str, threads: int,
             time_budget_s: float, label: str, cl: Optional[str], chunking: Optional[str],
             json_file: Optional[_Path], csv_file: Optional[_Path]) -> str: ...
def path_to_json(path: npt.ArrayLike) -> str: ...
def load_path(file: _Path) -> npt.NDArray[np.float64]: ...
def derive_env_seed(seed: int, index: int) -> int: ...

FAMILIES: Tuple[str, ...]
SEED_RANGES: Dict[str, Tuple[int, int]]
def generate(family: str, level: str, seed: int, n: int, threads: int, check_solvable: bool,
             config_file: Optional[_Path]) -> Tuple[List[Scene], Dict[str, Any]]: ...
def generate_scene(family: str, level: str, seed: int, index: int,
                   config_file: Optional[_Path]) -> Scene: ...
def generator_levels(family: str, config_file: Optional[_Path]) -> Tuple[List[str], str]: ...
def evaluate_suite(suite: str, search_dirs: Sequence[_Path], planner: str, config_json: str,
                   threads: int, time_budget_s: float, label: str,
                   json_file: Optional[_Path]) -> str: ...

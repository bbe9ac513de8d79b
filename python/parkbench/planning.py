"""Planning (every planner of the C++ registry) and evaluation (parkbench_eval's JSON)."""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from . import _core
from ._inputs import SHIPPED_POLICY, PathLike, ScenesLike, config_dict, load_scenes


@dataclass
class Trajectory:
    """A plan smoothed and timed (docs/trajectory.md): curvature-continuous pieces, a
    jerk-limited speed profile per piece, a stop at every gear change."""

    points: np.ndarray           #: (N, 8): t_s, x, y, yaw_rad, v_mps, a_mps2, steer_rad, gear
    duration_s: float
    segments: List[Dict[str, Any]]  #: per piece: gear, outcome, length_m, start_s, stop_s, ...
    _texts: Dict[str, str] = field(default_factory=dict, repr=False)

    def to_csv(self) -> str:
        """The CSV parkbench writes (header t_s,x_m,y_m,yaw_rad,v_mps,a_mps2,steer_rad,gear)."""
        return self._texts["csv"]

    def to_json(self) -> str:
        """The JSON parkbench writes ({"duration_s", "segments", "points"})."""
        return self._texts["json"]

    def speed_svg(self) -> str:
        """Speed and acceleration against time, as SVG text."""
        return self._texts["speed_svg"]

    def curvature_svg(self) -> str:
        """Curvature and steering against time, as SVG text."""
        return self._texts["curvature_svg"]


@dataclass
class Plan:
    """One planner answer, judged by the evaluator's own check (as parkbench_eval judges it).

    ``success`` is the evaluator's verdict: the path ends at the target within the env's
    tolerances and no pose on it collides with any obstacle of the scene; ``status`` is what
    the planner itself reported.
    """

    planner: str
    status: str                  #: "success", "no_path", "timeout", "start_in_collision", ...
    path: np.ndarray             #: (K, 5): x, y, heading_rad, steer_rad, direction (+1 / -1)
    time_s: float                #: planning wall time [s]
    message: str
    success: bool
    reached: bool                #: the final pose is within the goal tolerances
    collision_free: bool
    distance_m: float
    pivots: int
    final_position_error_m: float
    final_heading_error_rad: float
    scene: Optional[_core.Scene] = field(default=None, repr=False, compare=False)  #: planned in

    def to_json(self) -> str:
        """The path as the JSON the CLIs read ({"path": [{"x", "y", "heading", ...}]})."""
        return _core.path_to_json(self.path)

    def trajectory(self, config: Any = None, *, limits: str = "default",
                   margin_m: Optional[float] = None, dt_s: Optional[float] = None) -> Trajectory:
        """The path smoothed against the scene it was planned in and timed (docs/trajectory.md).

        Args:
            config: the module's settings (dict, JSON file or text), keys as parkbench_eval
                --track-config takes them: {"smoother": {...}, "limits": {...},
                "trajectory": {...}}.
            limits: "default" (2 m/s, 1 m/s², 2 m/s³, 0.5 rad/s) or "tpcap" (TPCAP 2022's),
                under the config's "limits".
            margin_m: clearance every smoothed pose keeps from the obstacles (where a piece
                cannot keep it the planner's own is kept: segments[i]["outcome"] == "kept").
            dt_s: spacing of the samples in time.

        Raises ValueError (parkbench.Error) for a plan without a path or scene, or a bad setting.
        """
        if self.scene is None:
            raise ValueError("trajectory: this Plan has no scene (parkbench.plan() keeps it)")
        if len(self.path) == 0:
            raise ValueError("trajectory: the plan has no path")
        c = config_dict(config, "trajectory config")
        if margin_m is not None:
            c.setdefault("smoother", {})["margin_m"] = float(margin_m)
        if dt_s is not None:
            c.setdefault("trajectory", {})["dt_s"] = float(dt_s)
        d = _core.plan_trajectory(self.scene, self.path, json.dumps(c), str(limits))
        return Trajectory(points=d["points"], duration_s=d["duration_s"],
                          segments=json.loads(d["json"])["segments"],
                          _texts={k: d[k] for k in ("csv", "json", "speed_svg", "curvature_svg")})


def planners() -> List[Tuple[str, str]]:
    """(name, description) of every registered planner, sorted by name."""
    return list(_core.planners())


def planner_presets(planner: str) -> List[str]:
    """The preset names a planner accepts (empty when it has none)."""
    return list(_core.planner_presets(planner))


def _planner_config(planner: str, preset: Optional[str], config: Any,
                    policy: Optional[PathLike]) -> Dict[str, Any]:
    c = config_dict(config, f"planner '{planner}' config")
    if preset is not None:
        c["preset"] = preset
    if policy is not None:
        c["policy"] = os.fspath(policy)
    if planner in ("rl", "rl_search") and "policy" not in c:
        c["policy"] = SHIPPED_POLICY
    return c


def _scene(scene: Any) -> _core.Scene:
    if isinstance(scene, _core.Scene):
        return scene
    scenes = load_scenes(scene)
    if len(scenes) != 1:
        raise ValueError(f"scene: expected one scene, got {len(scenes)}")
    return scenes[0]


def plan(scene: Any, planner: str = "hybrid_astar", preset: Optional[str] = None,
         config: Any = None, *, policy: Optional[PathLike] = None,
         time_budget_s: float = 10.0) -> Plan:
    """Plans from the scene's start to its target.

    Args:
        scene: a Scene or a ParkBench JSON file.
        planner: a name of planners(): "hybrid_astar", "primitive_astar", "rl", "rl_search", ...
        preset: a named config (planner_presets(planner)), e.g. "paper_new" for Hybrid A*,
            "greedy", "unmasked", "shielded", "shielded_shot" or "retry" for "rl".
        config: the planner's config keys (dict, JSON file or text), applied after the preset.
        policy: "rl", "rl_search": the checkpoint or exported policy; default the shipped one.
        time_budget_s: the planner returns "timeout" past this wall time.

    Raises parkbench.Error (a ValueError) naming the unknown planner, preset or config key.
    """
    scene = _scene(scene)
    c = _planner_config(planner, preset, config, policy)
    d = _core.plan(scene, planner, json.dumps(c), float(time_budget_s))
    return Plan(planner=d["planner"], status=d["status"], path=d["path"], time_s=d["time_s"],
                message=d["message"], **d["metrics"], scene=scene)


def score(scene: Any, path: Any) -> Dict[str, Any]:
    """The evaluator's check of any path ((K, 5) or (K, 3) array): success, reached,
    collision_free, distance_m, pivots, final errors. An empty path raises ValueError: there is
    no final pose to judge."""
    poses = np.asarray(path, dtype=np.float64)
    if poses.ndim >= 1 and poses.shape[0] == 0:
        raise ValueError(f"path: no poses (shape {poses.shape}); score needs at least one")
    return dict(_core.score(_scene(scene), poses))


def evaluate(scenarios: ScenesLike, planner: str = "hybrid_astar", preset: Optional[str] = None,
             config: Any = None, *, policy: Optional[PathLike] = None, threads: int = 1,
             time_budget_s: float = 10.0, label: Optional[str] = None, cl: Optional[str] = None,
             chunking: Optional[str] = None, json_path: Optional[PathLike] = None,
             csv_path: Optional[PathLike] = None) -> Dict[str, Any]:
    """Plans every scene from its logged start and scores it: parkbench_eval's protocol.

    Returns the report as the dict of parkbench_eval's --json file (same keys, same values but
    the measured times); json_path / csv_path also write its JSON and CSV files (atomically).
    label defaults to parkbench_eval's ("planner (preset)"), cl / chunking to its columns.
    """
    scenes = load_scenes(scenarios)
    c = _planner_config(planner, preset, config, policy)
    if label is None:
        label = planner + (f" ({preset})" if preset is not None else "")
    text = _core.evaluate(scenes, planner, json.dumps(c), int(threads), float(time_budget_s),
                          label, cl, chunking,
                          None if json_path is None else os.fspath(json_path),
                          None if csv_path is None else os.fspath(csv_path))
    return json.loads(text)


def render_svg(scene: Any, path: Any = None, *, title: str = "",
               footprints_every_m: float = 0.0, draw_points: bool = True) -> str:
    """The scene (and a path, e.g. Plan.path) as SVG text in the paper's colours."""
    if isinstance(path, Plan):
        path = path.path
    return _core.render_svg(_scene(scene), None if path is None else np.asarray(path, np.float64),
                            title, float(footprints_every_m), bool(draw_points))

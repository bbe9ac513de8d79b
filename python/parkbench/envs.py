"""ParkingEnv and VectorEnv: the C++ parking simulator with the Gymnasium API."""
from __future__ import annotations

import functools
import operator
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._gym import (HAVE_GYMNASIUM, AutoresetMode, Closed, EnvBase, Seeding, VectorEnvBase,
                   entropy_seed, spaces as _spaces)
from ._inputs import (ScenesLike, check_seed, chunking_json, config_json, curriculum_json,
                      load_scenes)

#: The values of info["outcome"] (the VectorEnv's info["outcome"] holds their index):
#: "running", "goal", "collision", "out_of_bounds", "truncated", "stuck" (C++ kOutcomeNames).
OUTCOMES: Tuple[str, ...] = tuple(_core.OUTCOMES)
RENDER_MODES = (None, "svg", "rgb_array")


def _check_render_mode(render_mode: Optional[str]) -> None:
    if render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode: {render_mode!r} is not one of None, 'svg', 'rgb_array'")


def derive_env_seed(seed: int, index: int) -> int:
    """The seed VectorEnv.reset(seed=seed) gives env `index`: a splitmix64 hash of the pair."""
    return _core.derive_env_seed(check_seed(seed, allow_none=False), operator.index(index))


def _observation_space(core: Any, batch: Optional[int] = None) -> Any:
    lead = () if batch is None else (batch,)
    return _spaces.Dict({
        "ego": _spaces.Box(core.low, core.high, lead + (core.ego_dim,), np.float32),
        "points": _spaces.Box(core.low, core.high, lead + (core.max_points, core.point_dim),
                              np.float32),
        "mask": _spaces.Box(0.0, 1.0, lead + (core.max_points,), np.float32),
    })


def _action_space(core: Any, batch: Optional[int] = None) -> Any:
    if batch is None:
        if core.heads == 1:
            return _spaces.Discrete(core.choices)
        return _spaces.MultiDiscrete([core.choices] * core.heads)
    shape = (batch,) if core.heads == 1 else (batch, core.heads)
    return _spaces.MultiDiscrete(np.full(shape, core.choices, dtype=np.int64))


class ParkingEnv(Seeding, EnvBase):
    """The parking env of the paper (kinematic bicycle, 8 primitives, eq. (2) reward) with the
    Gymnasium API.

    Args:
        scenarios: a folder of ParkBench JSON files, one file, a Scene, or a list of these. Each
            reset draws one of them (or takes ``options["scenario_index"]``).
        config: the EnvConfig as a dict, a JSON file or JSON text (keys as in
            docs/environment.md; an unknown key is an error); None for the defaults.
        chunking: action chunking (paper section 3.5): a horizon h (one action = h primitives,
            ``MultiDiscrete([8] * h)``) or ``{"horizon": h, "mode": "sequence" | "repeat"}``.
        curriculum: True for the paper's 8 curriculum stages (start poses rolled out of the
            target), or a CurriculumConfig dict / file; None for the logged start poses.
        curriculum_stage: the stage (1-based) to start in.
        promote: let the curriculum promote itself by its rule after each finished episode.
        observe: False skips building observations in step() (returns None instead), a speed
            mode for rollouts that need none; reset() and episode ends still observe.
        render_mode: "svg" (render() returns the SVG text), "rgb_array" (the same picture as an
            (H, W, 3) uint8 array, the longer side 600 pixels) or None.

    Observations are dicts {"ego": (6,), "points": (N, 2), "mask": (N,)} of float32 in
    [-1, 1] (ego frame, divided by the sensing range), the layout the C++ networks take.
    Seeding as Gymnasium's: reset(seed=s) reseeds the env; the first reset without a seed
    draws one from the OS (``env.np_random_seed`` tells which), later ones continue the stream.
    Bad input raises: ValueError (parkbench.Error for bad configs and files, ValueError for a
    wrong action or seed), RuntimeError for step() before reset(), after the episode ended or
    after close().
    """

    metadata = {"render_modes": ["svg", "rgb_array"], "render_fps": 10}

    def __init__(self, scenarios: ScenesLike, config: Any = None, *, chunking: Any = None,
                 curriculum: Any = None, curriculum_stage: int = 1, promote: bool = True,
                 observe: bool = True, render_mode: Optional[str] = "svg") -> None:
        _check_render_mode(render_mode)
        text, source = config_json(config)
        self._core = _core.ParkingEnv(load_scenes(scenarios), text, source,
                                      chunking_json(chunking), curriculum_json(curriculum),
                                      curriculum_stage, promote, observe)
        self.render_mode = render_mode
        self.observation_space = _observation_space(self._core)
        self.action_space = _action_space(self._core)
        self._seeded = False  # has the C++ RNG had a seed yet?

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[Dict[str, np.ndarray], dict]:
        """Starts an episode; a seed reseeds the env (same seed, same episode). Without one the
        random stream continues, but the first reset draws its seed from the OS, so unseeded
        envs differ. options: "scenario_index", "start" (x, y, heading_rad) and
        "start_steer_rad". Returns (observation, info)."""
        seed = check_seed(seed)
        if seed is None and not self._seeded:
            seed = entropy_seed()
        if seed is not None:
            self._seed_np_random(seed)
            self._seeded = True
        return self._core.reset(seed, options)

    def step(self, action: Any) -> Tuple[Any, float, bool, bool, dict]:
        """One agent action (an int in [0, 8), or h of them with chunking), exactly as
        ``action_space.contains`` accepts it. Returns (observation, reward, terminated,
        truncated, info)."""
        return self._core.step(action)

    def render(self) -> Union[str, np.ndarray, None]:
        """The episode so far: obstacles, start and target footprints, the driven path (solid
        forward, dashed reverse in the SVG) with footprints every metre; SVG text, or an
        (H, W, 3) uint8 image with render_mode "rgb_array"."""
        if self.render_mode is None:
            return None
        if self.render_mode == "rgb_array":
            return self._core.render_rgb()
        return self._core.render()

    def close(self) -> None:
        """Releases the C++ env; any later use raises RuntimeError. Closing twice is fine."""
        self._core = Closed("ParkingEnv")

    def action_masks(self, prefix: Sequence[int] = ()) -> np.ndarray:
        """sb3-contrib's MaskablePPO convention: which choices of the next action's head
        len(prefix) are allowed (bool, one per choice), given that the heads before it take
        ``prefix``. A plain env has one head, so ``action_masks()`` is MaskablePPO's mask; under
        chunking each head is masked in the state the earlier heads reach. All True when the
        config's "action_mask" is "off"."""
        return self._core.action_masks(list(prefix))

    def set_curriculum_stage(self, stage: int) -> None:
        """Moves the curriculum to `stage` (1-based): start sampler and step limit."""
        self._core.set_curriculum_stage(stage)

    @property
    def curriculum_stage(self) -> Optional[int]:
        """The current curriculum stage, None without a curriculum."""
        return self._core.curriculum_stage

    @property
    def state(self) -> Tuple[float, float, float, float]:
        """(x, y, heading_rad, steer_rad) of the rear axle now."""
        return self._core.state

    @property
    def trajectory(self) -> np.ndarray:
        """The episode's states, (K, 5): x, y, heading_rad, steer_rad, direction."""
        return self._core.trajectory

    @property
    def scene(self) -> _core.Scene:
        """The scene of the current episode."""
        return self._core.scene

    @property
    def scenes(self) -> list:
        """All scenes the env draws from."""
        return self._core.scenes

    def __repr__(self) -> str:
        if isinstance(self._core, Closed):
            return "<parkbench.ParkingEnv: closed>"
        return f"<parkbench.ParkingEnv: {self._core.num_scenes} scenes, {self.action_space}>"


class VectorEnv(Seeding, VectorEnvBase):
    """N ParkingEnvs stepped in C++ in one call, batched NumPy results (EnvPool / Gymnasium
    vector-env conventions), same-step auto-reset as parkbench::VectorEnv.

    ``step(actions)`` takes an integer array of shape (N,) (or (N, h) with chunking) and returns
    (obs, rewards, terminated, truncated, infos): obs = {"ego": (N, 6), "points": (N, P, 2),
    "mask": (N, P)}; rewards float64 (N,); terminated / truncated bool (N,); infos a dict of
    (N,) arrays (the fields of ParkingEnv's info; "outcome" as an index into OUTCOMES).
    Where env i's episode ended, its entry of obs is already the first observation of the next
    episode; the ending observation and info are in infos["final_obs"] / infos["final_info"]
    (rows where infos["_final_obs"] is True; final_info also has "episode_return",
    "episode_length" and "episode_decisions").

    Args beyond ParkingEnv's:
        num_envs: N.
        num_threads: threads that step the envs (the caller's included); results are
            bit-identical for any count.
        copy: True (default, as Gymnasium) returns fresh arrays from every call. False returns
            the same arrays every time, overwritten by the next step(): rewards, terminated and
            truncated are then read-only views of the C++ buffers, nothing is copied.
        render_mode: "svg" (render() returns env 0's SVG text), "rgb_array" (its (H, W, 3) uint8
            image) or None.

    Seeding: ``reset(seed=s)`` seeds env i with ``derive_env_seed(s, i)`` (not Gymnasium's
    ``s + i``: neighbouring seeds would share streams); a ``ParkingEnv`` reset with that seed
    and stepped with the same actions gives the same results. The first reset without a seed
    draws ``s`` from the OS (``np_random_seed`` tells which), later ones continue every env's
    stream. With gymnasium importable this is a ``gymnasium.vector.VectorEnv``;
    ``metadata["autoreset_mode"]`` is ``AutoresetMode.SAME_STEP``; every info key ``k`` has the
    mask ``"_k"`` (all true: every env reports every key), ``final_info``'s masks are
    ``_final_info``.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": ["svg", "rgb_array"]}

    def __init__(self, scenarios: ScenesLike, num_envs: int = 8, config: Any = None, *,
                 num_threads: int = 1, copy: bool = True, chunking: Any = None,
                 curriculum: Any = None, curriculum_stage: int = 1, promote: bool = True,
                 observe: bool = True, render_mode: Optional[str] = "svg") -> None:
        _check_render_mode(render_mode)
        self.render_mode = render_mode
        text, source = config_json(config)
        self._core = _core.VectorEnv(load_scenes(scenarios), num_envs, num_threads, copy, text,
                                     source, chunking_json(chunking), curriculum_json(curriculum),
                                     curriculum_stage, promote, observe)
        self.num_envs = self._core.num_envs
        self.single_observation_space = _observation_space(self._core)
        self.single_action_space = _action_space(self._core)
        self.observation_space = _observation_space(self._core, self.num_envs)
        self.action_space = _action_space(self._core, self.num_envs)
        self.closed = False
        self._seeded = False

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[Dict[str, np.ndarray], dict]:
        """Resets every env: env i with derive_env_seed(seed, i); without a seed the first reset
        draws it from the OS, later ones continue each env's stream. Returns (obs, infos)."""
        if isinstance(seed, (list, tuple, np.ndarray)):
            raise TypeError("seed: expected one int or None (env i gets derive_env_seed(seed, i)), "
                            "got a sequence of per-env seeds")
        seed = check_seed(seed)
        if seed is None and not self._seeded:
            seed = entropy_seed()
        if seed is not None:
            self._seed_np_random(seed)
            self._seeded = True
        return self._core.reset(seed, options)

    def step(self, actions: Any) -> Tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Steps every env once; see the class docstring for the results."""
        return self._core.step(actions)

    def render(self, index: int = 0) -> Union[str, np.ndarray, None]:
        """Env `index`'s episode so far as SVG text, or as an (H, W, 3) uint8 image with
        render_mode "rgb_array" (``call("render")`` gives all of them); None with render_mode
        None."""
        if self.render_mode is None:
            return None
        if self.render_mode == "rgb_array":
            return self._core.render_rgb(index)
        return self._core.render(index)

    def close(self, **kwargs: Any) -> None:
        """Releases the C++ envs; any later use raises RuntimeError. Closing twice is fine.
        Views handed out with copy=False stay valid."""
        self._core = Closed("VectorEnv")
        self.closed = True

    # Gymnasium's call / get_attr / set_attr. The envs live in C++, so these reach what one env
    # exposes: its spaces, render, metadata, render_mode, spec and the (shared) curriculum.
    _PER_ENV = ("render", "observation_space", "action_space", "metadata", "render_mode", "spec",
                "curriculum_stage", "set_curriculum_stage")

    def env_attr(self, name: str, index: int) -> Any:
        """Attribute `name` of env `index` (one of _PER_ENV), as a ParkingEnv would have it."""
        if name == "render":
            return functools.partial(self.render, index)
        if name in ("observation_space", "action_space"):
            return getattr(self, "single_" + name)
        if name == "metadata":
            return ParkingEnv.metadata
        if name in self._PER_ENV:
            return getattr(self, name)
        raise AttributeError(f"VectorEnv: the envs have no attribute {name!r} reachable one by "
                             f"one (known: {', '.join(self._PER_ENV)})")

    def call(self, name: str, *args: Any, **kwargs: Any) -> Tuple[Any, ...]:
        """Calls method `name` of every env (or reads the attribute), as Gymnasium's."""
        out = []
        for i in range(self.num_envs):
            value = self.env_attr(name, i)
            out.append(value(*args, **kwargs) if callable(value) else value)
        return tuple(out)

    def get_attr(self, name: str) -> Tuple[Any, ...]:
        """Attribute `name` of every env (Gymnasium's get_attr: methods are called)."""
        return self.call(name)

    def set_attr(self, name: str, values: Any) -> None:
        """Sets attribute `name` of every env: only "curriculum_stage", which the envs share, so
        a list must hold one value N times."""
        if name != "curriculum_stage":
            raise AttributeError(f"VectorEnv.set_attr: {name!r} cannot be set per env (only "
                                 "'curriculum_stage')")
        if isinstance(values, (list, tuple)):
            if len(values) != self.num_envs or len(set(values)) != 1:
                raise ValueError(f"VectorEnv.set_attr: the envs share one curriculum, so "
                                 f"'curriculum_stage' takes one value or {self.num_envs} equal "
                                 f"ones, got {list(values)}")
            values = values[0]
        self.set_curriculum_stage(values)

    def set_curriculum_stage(self, stage: int) -> None:
        """Moves every env's curriculum to `stage` (1-based)."""
        self._core.set_curriculum_stage(stage)

    @property
    def curriculum_stage(self) -> Optional[int]:
        return self._core.curriculum_stage

    @curriculum_stage.setter
    def curriculum_stage(self, stage: int) -> None:
        self._core.set_curriculum_stage(stage)

    @property
    def env_steps(self) -> int:
        """Primitive steps executed since construction."""
        return self._core.env_steps

    @property
    def episodes(self) -> int:
        """Episodes finished since construction."""
        return self._core.episodes

    def __repr__(self) -> str:
        if self.closed:
            return "<parkbench.VectorEnv: closed>"
        return f"<parkbench.VectorEnv: {self.num_envs} envs, {self.single_action_space}>"

"""parkbench.VectorEnv as a Stable-Baselines3 VecEnv, so that SB3 keeps the C++ batching.

    from stable_baselines3 import PPO
    from parkbench.sb3 import VecEnv

    env = VecEnv("scenarios", num_envs=16, chunking=4, curriculum=True)
    model = PPO("MultiInputPolicy", env, n_steps=64, seed=0).learn(200_000)

It derives from stable_baselines3.common.vec_env.VecEnv when SB3 is importable (SB3 then uses it
as it is, without a DummyVecEnv) and has the same interface without it.
"""
from __future__ import annotations

import time
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

import numpy as np

from ._inputs import ScenesLike, check_seed
from .envs import OUTCOMES, VectorEnv as _VectorEnv, derive_env_seed

try:
    from stable_baselines3.common.vec_env import VecEnv as _VecEnvBase

    HAVE_SB3 = True
except ImportError:  # not packaged in Debian: the same interface on its own
    _VecEnvBase = object
    HAVE_SB3 = False

Indices = Union[None, int, Iterable[int]]


class VecEnv(_VecEnvBase):  # type: ignore[misc, valid-type]
    """N parking envs stepped in C++ (a parkbench.VectorEnv), with SB3's VecEnv contract.

    Arguments as ``parkbench.VectorEnv`` (scenarios, num_envs, config, num_threads, chunking,
    curriculum, ...), except ``copy``: SB3 keeps the arrays it gets, so they are always fresh.

    - ``reset()`` returns the observation only (a dict of (N, ...) arrays); the reset infos are
      in ``reset_infos``. It applies the seed of ``seed(s)``: env i gets
      ``derive_env_seed(s, i)``, as ``VectorEnv.reset(seed=s)``. Without ``seed()``, the
      VectorEnv's rule: the first reset draws a seed from the OS.
    - ``step(actions)`` (or ``step_async`` + ``step_wait``) returns (obs, rewards float32 (N,),
      dones bool (N,), infos, a list of N dicts). Where env i's episode ended, obs[i] is the
      next episode's first observation, infos[i] is the ending step's info with
      "terminal_observation" (a dict of arrays), "TimeLimit.truncated" (truncated and not
      terminated) and "episode" ({"r", "l", "t"} as SB3's Monitor writes it); the next
      episode's reset info is in ``reset_infos[i]``.
    - ``get_attr`` / ``set_attr`` / ``env_method`` reach what ``VectorEnv.env_attr`` reaches
      (spaces, render, render_mode, curriculum_stage, set_curriculum_stage);
      ``env_is_wrapped`` is False for every env (no Gymnasium wrapper is inside).
    """

    def __init__(self, scenarios: ScenesLike, num_envs: int = 8, config: Any = None,
                 **kwargs: Any) -> None:
        if "copy" in kwargs:
            raise TypeError("copy: parkbench.sb3.VecEnv always returns fresh arrays (SB3 keeps "
                            "them); pass no copy argument")
        self.venv = _VectorEnv(scenarios, num_envs, config, copy=True, **kwargs)
        # SB3's VecEnv.__init__ sets these; set here so that both paths agree.
        self.num_envs = self.venv.num_envs
        self.observation_space = self.venv.single_observation_space
        self.action_space = self.venv.single_action_space
        self.render_mode = self.venv.render_mode
        self.metadata = {"render_modes": list(self.venv.metadata["render_modes"])}
        self.reset_infos: List[Dict[str, Any]] = [{} for _ in range(self.num_envs)]
        self._seeds: List[Optional[int]] = []
        self._options: List[Dict[str, Any]] = [{} for _ in range(self.num_envs)]
        self._next_seed: Optional[int] = None
        self._actions: Optional[np.ndarray] = None
        self._start_time = time.time()

    # --- SB3's abstract methods -------------------------------------------------------------
    def reset(self) -> Dict[str, np.ndarray]:
        obs, infos = self.venv.reset(seed=self._next_seed)
        self._next_seed = None
        self._seeds = []
        self.reset_infos = self._info_rows(infos)
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        if self._actions is None:
            raise RuntimeError("VecEnv.step_wait: call step_async(actions) first")
        actions, self._actions = self._actions, None
        obs, rewards, terminated, truncated, infos = self.venv.step(actions)
        dones = terminated | truncated
        rows = self._info_rows(infos)
        for row, ended in zip(rows, dones.tolist()):  # DummyVecEnv sets it on every step
            if not ended:
                row["TimeLimit.truncated"] = False
        done = np.flatnonzero(dones)
        if done.size:
            final_rows = self._info_rows(infos["final_info"])
            final_obs = infos["final_obs"]
            elapsed = round(time.time() - self._start_time, 6)
            for i in done:
                info = final_rows[i]
                info["terminal_observation"] = {k: v[i].copy() for k, v in final_obs.items()}
                info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                info["episode"] = {"r": float(infos["final_info"]["episode_return"][i]),
                                   "l": int(infos["final_info"]["episode_length"][i]),
                                   "t": elapsed}
                self.reset_infos[i] = rows[i]
                rows[i] = info
        return obs, rewards.astype(np.float32), dones, rows

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices: Indices = None) -> List[Any]:
        return [self.venv.env_attr(attr_name, i) for i in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Indices = None) -> None:
        if list(self._get_indices(indices)) != list(range(self.num_envs)):
            raise ValueError(f"VecEnv.set_attr: {attr_name!r} is shared by all envs; pass "
                             "indices=None")
        self.venv.set_attr(attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Indices = None,
                   **method_kwargs: Any) -> List[Any]:
        out = []
        for i in self._get_indices(indices):
            method = self.venv.env_attr(method_name, i)
            if not callable(method):
                raise TypeError(f"VecEnv.env_method: {method_name!r} is not a method")
            out.append(method(*method_args, **method_kwargs))
        return out

    def env_is_wrapped(self, wrapper_class: type, indices: Indices = None) -> List[bool]:
        return [False for _ in self._get_indices(indices)]

    # --- the rest of SB3's VecEnv ------------------------------------------------------------
    def step(self, actions: np.ndarray):
        self.step_async(actions)
        return self.step_wait()

    def seed(self, seed: Optional[int] = None) -> Sequence[Optional[int]]:
        """The seed of the next reset(); env i gets derive_env_seed(seed, i), which is returned.
        Without a seed one is drawn from NumPy's global generator, as SB3 does (so that SB3's
        set_random_seed makes it repeatable)."""
        if seed is None:
            seed = int(np.random.randint(0, np.iinfo(np.uint32).max, dtype=np.uint32))
        self._next_seed = check_seed(seed)
        self._seeds = [derive_env_seed(self._next_seed, i) for i in range(self.num_envs)]
        return self._seeds

    def set_options(self, options: Union[None, dict, List[dict]] = None) -> None:
        """VectorEnv.reset takes no options, so only None or empty dicts are accepted."""
        rows = options if isinstance(options, list) else [options or {}]
        if any(rows):
            raise ValueError("options: parkbench's VectorEnv.reset takes no options; use "
                             "parkbench.ParkingEnv for per-episode options")

    def get_images(self) -> List[np.ndarray]:
        """Every env's episode so far as an (H, W, 3) uint8 image, as SB3 expects."""
        return [self.venv._core.render_rgb(i) for i in range(self.num_envs)]

    def render(self, mode: Optional[str] = None) -> Union[str, np.ndarray, None]:
        """Env 0's episode: SVG text for "svg", an (H, W, 3) uint8 image for "rgb_array" (the
        scenes differ in size, so the envs' images are not tiled); None with render_mode None."""
        mode = mode or self.render_mode
        if mode == "rgb_array":
            return self.get_images()[0]
        if mode != "svg":
            return None
        return self.venv.render(0)

    @property
    def unwrapped(self) -> "VecEnv":
        return self

    def getattr_depth_check(self, name: str, already_found: bool) -> Optional[str]:
        if hasattr(self, name) and already_found:
            return f"{type(self).__module__}.{type(self).__name__}"
        return None

    def _get_indices(self, indices: Indices) -> Iterable[int]:
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, (int, np.integer)):
            return [int(indices)]
        return indices

    @staticmethod
    def _info_rows(infos: Dict[str, Any]) -> List[Dict[str, Any]]:
        """The VectorEnv's (N,) info arrays as N dicts of Python values, ParkingEnv's layout."""
        columns = {k: v.tolist() for k, v in infos.items()
                   if not k.startswith("_") and isinstance(v, np.ndarray)}
        outcome = columns.pop("outcome")
        rows = [{k: column[i] for k, column in columns.items()} for i in range(len(outcome))]
        for row, code in zip(rows, outcome):
            row["outcome"] = OUTCOMES[code]
        return rows

    def __repr__(self) -> str:
        return f"<parkbench.sb3.VecEnv: {self.num_envs} envs, {self.action_space}>"

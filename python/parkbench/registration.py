"""Env ids: registered with gymnasium when it is importable (gymnasium.make("parkbench/Parking-v0"),
gymnasium.make_vec(..., vectorization_mode="vector_entry_point")), and make / make_vec here,
which build the same envs, with ``env.spec`` set, with or without gymnasium."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Optional

from ._gym import HAVE_GYMNASIUM, gym
from .envs import ParkingEnv, VectorEnv

#: The bundled scenes (scenarios/*.json of the repository), the registered ids' default.
DEFAULT_SCENARIOS = str(Path(__file__).resolve().parent / "data" / "scenarios")

#: Each id's keyword arguments beyond scenarios=DEFAULT_SCENARIOS; any of them can be
#: overridden in make(..., **kwargs). The envs truncate at their own step limit
#: (config "max_episode_steps"), so no TimeLimit is registered.
ENV_IDS: Dict[str, Dict[str, Any]] = {
    "parkbench/Parking-v0": {},  # one primitive per step, logged starts
    "parkbench/ParkingChunked-v0": {"chunking": 4},  # the paper's h = 4 chunks
    "parkbench/ParkingCurriculum-v0": {"chunking": 4, "curriculum": True},  # its training set-up
}

ENTRY_POINT = "parkbench.envs:ParkingEnv"
VECTOR_ENTRY_POINT = "parkbench.envs:VectorEnv"


@dataclass
class EnvSpec:
    """The fields of gymnasium.envs.registration.EnvSpec that describe a parkbench id (the
    spec of envs from make() when gymnasium is not importable)."""

    id: str
    entry_point: str = ENTRY_POINT
    vector_entry_point: str = VECTOR_ENTRY_POINT
    kwargs: Dict[str, Any] = field(default_factory=dict)
    max_episode_steps: Optional[int] = None
    nondeterministic: bool = False


def _kwargs(env_id: str, overrides: Dict[str, Any]) -> Dict[str, Any]:
    if env_id not in ENV_IDS:
        raise ValueError(f"env_id: unknown id {env_id!r} (known: {', '.join(ENV_IDS)})")
    return {"scenarios": DEFAULT_SCENARIOS, **ENV_IDS[env_id], **overrides}


def spec(env_id: str) -> Any:
    """The id's spec: gymnasium's registered one when gymnasium is importable, else EnvSpec."""
    kwargs = _kwargs(env_id, {})
    if HAVE_GYMNASIUM:
        return gym.spec(env_id)
    return EnvSpec(id=env_id, kwargs=kwargs)


def make(env_id: str, **kwargs: Any) -> ParkingEnv:
    """The ParkingEnv of a registered id (kwargs override the id's), with no wrapper around it
    (gymnasium.make adds its checker and order wrappers)."""
    env = ParkingEnv(**_kwargs(env_id, kwargs))
    env.spec = spec(env_id)
    return env


def make_vec(env_id: str, num_envs: int = 8, **kwargs: Any) -> VectorEnv:
    """The VectorEnv of a registered id with `num_envs` envs (kwargs override the id's)."""
    env = VectorEnv(num_envs=num_envs, **_kwargs(env_id, kwargs))
    env.spec = spec(env_id)
    return env


def register_envs() -> None:
    """Registers ENV_IDS with gymnasium (skipping ids already there); a no-op without it."""
    if not HAVE_GYMNASIUM:
        return
    for env_id in ENV_IDS:
        if env_id in gym.registry:
            continue
        kwargs = _kwargs(env_id, {})
        try:
            gym.register(id=env_id, entry_point=ENTRY_POINT,
                         vector_entry_point=VECTOR_ENTRY_POINT, kwargs=kwargs)
        except TypeError:  # a gymnasium without vector entry points
            gym.register(id=env_id, entry_point=ENTRY_POINT, kwargs=kwargs)

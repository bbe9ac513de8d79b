"""Gymnasium when it is importable, else stand-ins with the same names: the base classes of the
envs, the spaces, AutoresetMode, and the seeding rule the envs share."""
from __future__ import annotations

import enum
import os
from typing import Any, Optional, Tuple

import numpy as np

AutoresetMode: Any = None
try:  # real gymnasium.Env / gymnasium.vector.VectorEnv, so that Gymnasium's wrappers apply
    import gymnasium as gym
    import gymnasium.vector
    from gymnasium import spaces

    EnvBase: Any = gym.Env
    VectorEnvBase: Any = gym.vector.VectorEnv
    AutoresetMode = getattr(gym.vector, "AutoresetMode", None)  # Gymnasium >= 1.1
    HAVE_GYMNASIUM = True
except ImportError:  # Debian does not package gymnasium
    gym = None
    from . import spaces  # type: ignore[no-redef]

    HAVE_GYMNASIUM = False

    class _Lifecycle:
        """What parkbench uses of gymnasium.Env and gymnasium.vector.VectorEnv, same names."""

        metadata: dict = {"render_modes": []}
        render_mode: Optional[str] = None
        spec: Any = None

        def close(self) -> None:
            pass

        @property
        def unwrapped(self) -> Any:
            return self

        def get_wrapper_attr(self, name: str) -> Any:
            return getattr(self, name)

        def has_wrapper_attr(self, name: str) -> bool:
            return hasattr(self, name)

        def set_wrapper_attr(self, name: str, value: Any) -> None:
            setattr(self, name, value)

        def __enter__(self) -> Any:
            return self

        def __exit__(self, *args: Any) -> bool:
            self.close()
            return False

    class EnvBase(_Lifecycle):  # type: ignore[no-redef]
        """Stands in for gymnasium.Env."""

    class VectorEnvBase(_Lifecycle):  # type: ignore[no-redef]
        """Stands in for gymnasium.vector.VectorEnv."""

        closed = False

if AutoresetMode is None:
    class AutoresetMode(str, enum.Enum):  # type: ignore[no-redef]
        """Gymnasium's vector auto-reset modes (gymnasium.vector.AutoresetMode, same values);
        a str too, so that it still equals the plain "SameStep" of older code."""

        NEXT_STEP = "NextStep"
        SAME_STEP = "SameStep"
        DISABLED = "Disabled"


def entropy_seed() -> int:
    """A 64-bit seed from the OS, for envs reset without one (Gymnasium seeds from the OS too)."""
    return int.from_bytes(os.urandom(8), "little")


def np_random(seed: Optional[int] = None) -> Tuple[np.random.Generator, int]:
    """(generator, seed) as gymnasium.utils.seeding.np_random makes them: PCG64 on a
    SeedSequence; without a seed the sequence's OS entropy is the seed."""
    sequence = np.random.SeedSequence(seed)
    return np.random.Generator(np.random.PCG64(sequence)), int(sequence.entropy)


class Seeding:
    """np_random / np_random_seed as Gymnasium's (lazily from the OS when never seeded); the envs
    set them from the seed their C++ RNGs got."""

    _np_random: Optional[np.random.Generator] = None
    _np_random_seed: Optional[int] = None

    def _seed_np_random(self, seed: int) -> None:
        self._np_random, self._np_random_seed = np_random(seed)

    @property
    def np_random(self) -> np.random.Generator:
        """The env's NumPy generator (seeded with the seed of the last seeded reset)."""
        if self._np_random is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random

    @np_random.setter
    def np_random(self, value: np.random.Generator) -> None:
        self._np_random, self._np_random_seed = value, -1  # -1: unknown, as Gymnasium's

    @property
    def np_random_seed(self) -> int:
        """The seed of the last seeded reset (drawn from the OS when the first reset had none):
        reset(seed=env.np_random_seed) on a new env repeats that episode."""
        if self._np_random_seed is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random_seed


class Closed:
    """Stands in for the C++ env after close(): any use raises, naming the env."""

    def __init__(self, owner: str) -> None:
        self._owner = owner

    def __getattr__(self, name: str) -> Any:
        raise RuntimeError(f"{self._owner}.{name}: the env is closed")

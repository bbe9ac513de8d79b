"""Minimal stand-ins for ``gymnasium.spaces`` (Box, Discrete, MultiDiscrete, Dict).

parkbench uses the real ``gymnasium.spaces`` when gymnasium is importable; Debian does not
package it, so these cover what the envs need without it: ``shape``, ``dtype``, ``seed()``,
``sample()`` and ``contains()`` with Gymnasium's meaning.
"""
from __future__ import annotations

from typing import Any, Dict as TDict, Mapping, Optional, Sequence, Tuple

import numpy as np


class Space:
    """Base class: a set of values with a seeded sampler."""

    def __init__(self, shape: Tuple[int, ...], dtype: Any, seed: Optional[int] = None) -> None:
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self._np_random = np.random.default_rng(seed)

    def seed(self, seed: Optional[int] = None) -> list:
        """Reseeds the sampler; returns ``[seed]`` as Gymnasium does."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    @property
    def np_random(self) -> np.random.Generator:
        return self._np_random

    def sample(self) -> Any:  # pragma: no cover - overridden
        raise NotImplementedError

    def contains(self, x: Any) -> bool:  # pragma: no cover - overridden
        raise NotImplementedError

    def __contains__(self, x: Any) -> bool:
        return self.contains(x)


class Box(Space):
    """Real-valued box ``[low, high]`` of a fixed shape."""

    def __init__(self, low: float, high: float, shape: Sequence[int], dtype: Any = np.float32,
                 seed: Optional[int] = None) -> None:
        super().__init__(tuple(shape), dtype, seed)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)

    def sample(self) -> np.ndarray:
        return self._np_random.uniform(self.low, self.high, self.shape).astype(self.dtype)

    def contains(self, x: Any) -> bool:
        if not isinstance(x, np.ndarray):
            return False
        return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

    def __repr__(self) -> str:
        return f"Box({self.low.flat[0]}, {self.high.flat[0]}, {self.shape}, {self.dtype})"

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))


class Discrete(Space):
    """The integers ``0 .. n-1``."""

    def __init__(self, n: int, seed: Optional[int] = None) -> None:
        super().__init__((), np.int64, seed)
        self.n = int(n)
        self.start = 0

    def sample(self) -> np.int64:
        return np.int64(self._np_random.integers(self.n))

    def contains(self, x: Any) -> bool:
        if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
            return 0 <= int(x) < self.n
        if isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            return 0 <= int(x) < self.n
        return False

    def __repr__(self) -> str:
        return f"Discrete({self.n})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Discrete) and self.n == other.n


class MultiDiscrete(Space):
    """Integer arrays with entry ``i`` in ``0 .. nvec[i]-1``."""

    def __init__(self, nvec: Sequence[int], seed: Optional[int] = None) -> None:
        self.nvec = np.asarray(nvec, dtype=np.int64)
        super().__init__(self.nvec.shape, np.int64, seed)

    def sample(self) -> np.ndarray:
        return self._np_random.integers(self.nvec).astype(np.int64)

    def contains(self, x: Any) -> bool:
        if isinstance(x, Sequence) and not isinstance(x, (str, bytes)):
            x = np.asarray(x)
        if not isinstance(x, np.ndarray) or not np.issubdtype(x.dtype, np.integer):
            return False
        return x.shape == self.shape and bool(np.all(x >= 0)) and bool(np.all(x < self.nvec))

    def __repr__(self) -> str:
        return f"MultiDiscrete({self.nvec.tolist()})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, MultiDiscrete) and np.array_equal(self.nvec, other.nvec)


class Dict(Space):
    """A dict of named sub-spaces (keys in insertion order)."""

    def __init__(self, spaces: Mapping[str, Space], seed: Optional[int] = None) -> None:
        self.spaces: TDict[str, Space] = dict(spaces)
        super().__init__((), object, None)
        self.shape = None  # type: ignore[assignment]
        self.dtype = None  # type: ignore[assignment]
        self.seed(seed)

    def seed(self, seed: Optional[int] = None) -> list:
        rng = np.random.default_rng(seed)
        seeds = [seed]
        for space in self.spaces.values():
            seeds += space.seed(int(rng.integers(2**31)))
        return seeds

    def sample(self) -> TDict[str, Any]:
        return {key: space.sample() for key, space in self.spaces.items()}

    def contains(self, x: Any) -> bool:
        return (isinstance(x, dict) and x.keys() == self.spaces.keys()
                and all(self.spaces[k].contains(v) for k, v in x.items()))

    def __getitem__(self, key: str) -> Space:
        return self.spaces[key]

    def keys(self):
        return self.spaces.keys()

    def __repr__(self) -> str:
        return "Dict(" + ", ".join(f"{k!r}: {v!r}" for k, v in self.spaces.items()) + ")"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Dict) and self.spaces == other.spaces

"""Generated scenes (the four parking families of the scene generator) and evaluation suites."""
from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

from . import _core
from ._inputs import PathLike, check_seed
from .planning import _planner_config

#: Families of generate(): "rear_in", "head_in", "parallel", "angled" (C++ kFamilyNames).
FAMILIES: Tuple[str, ...] = tuple(_core.FAMILIES)
#: The reserved seed ranges [begin, end) per purpose (docs/generator.md): training,
#: validation and test scenes never share a seed.
SEED_RANGES: Dict[str, Tuple[int, int]] = dict(_core.SEED_RANGES)

_DATA = Path(__file__).resolve().parent / "data"


def _config_file(config: Optional[PathLike]) -> Optional[str]:
    return None if config is None else os.fspath(config)


def generate(family: str = "rear_in", level: Optional[str] = None, seed: int = 0, n: int = 1, *,
             threads: int = 1, check_solvable: bool = True, config: Optional[PathLike] = None,
             return_stats: bool = False) -> Any:
    """A set of generated scenes, as parkbench_generate makes it: the first `n` candidates of
    (family, level, seed) that pass the solvability check (Hybrid A*, then the primitive
    expert, within their expansion budgets), named "<family>_<level>_<seed>_<index>".

    Deterministic: the same arguments give the same scenes for any thread count. `seed` must lie
    in one of SEED_RANGES; `config` is a generator config file (default: the built-in one,
    configs/generator.json). With return_stats, returns (scenes, {"candidates", "discarded",
    "generate_s", "check_s"}).
    """
    scenes, stats = _core.generate(family, level or "", check_seed(seed, allow_none=False), int(n),
                                   int(threads), bool(check_solvable), _config_file(config))
    return (list(scenes), dict(stats)) if return_stats else list(scenes)


def generate_scene(family: str = "rear_in", level: Optional[str] = None, seed: int = 0,
                   index: int = 0, *, config: Optional[PathLike] = None) -> _core.Scene:
    """One candidate scene of (family, level, seed, index), without the solvability check."""
    return _core.generate_scene(family, level or "", check_seed(seed, allow_none=False),
                                int(index), _config_file(config))


def generator_levels(family: str, config: Optional[PathLike] = None) -> Tuple[List[str], str]:
    """(level names, default level) of a family."""
    names, default = _core.generator_levels(family, _config_file(config))
    return list(names), default


def evaluate_suite(suite: PathLike = "generalisation", planner: str = "hybrid_astar",
                   preset: Optional[str] = None, config: Any = None, *,
                   policy: Optional[PathLike] = None, threads: int = 1,
                   time_budget_s: float = 10.0, label: Optional[str] = None,
                   json_path: Optional[PathLike] = None) -> Dict[str, Any]:
    """parkbench_eval --suite: one planner on every set of a suite (docs/suite.md), one report
    per set. `suite` is a file or a name looked up as configs/suites/NAME.json in the working
    directory, then among the suites shipped with the package. Returns (and with json_path
    writes) the JSON of `parkbench_eval --suite ... --json`."""
    c = _planner_config(planner, preset, config, policy)
    if label is None:
        label = planner + (f" ({preset})" if preset is not None else "")
    search = [Path("configs") / "suites", _DATA / "suites"]
    text = _core.evaluate_suite(os.fspath(suite), search, planner, json.dumps(c), int(threads),
                                float(time_budget_s), label,
                                None if json_path is None else os.fspath(json_path))
    return json.loads(text)

"""Turning the Python-side arguments (paths, dicts, Scene objects) into what _core takes."""
from __future__ import annotations

import json
import operator
import os
from pathlib import Path
from typing import Any, Iterable, List, Optional, Tuple, Union

from . import _core

PathLike = Union[str, "os.PathLike[str]"]
ScenesLike = Union[PathLike, _core.Scene, Iterable[Union[PathLike, _core.Scene]]]

#: The shipped policy (models/generalist/policy.pbck), the "rl" planner's default.
SHIPPED_POLICY = str(Path(__file__).resolve().parent / "data" / "policy.pbck")


def load_scenes(scenarios: ScenesLike, loader: Any = None) -> List[_core.Scene]:
    """Scenes from a folder (every scene file, sorted by name), a file, a Scene, or a list of
    these. `loader`: the LoaderConfig (dict, JSON file or text: point_spacing_m,
    outlier_radius_m, clear_target_footprint, vehicle). Raises parkbench.Error naming the file
    on bad input."""
    if isinstance(scenarios, _core.Scene):
        return [scenarios]
    text = config_json(loader, "loader")[0]
    if isinstance(scenarios, (str, os.PathLike)):
        return _load_path(Path(scenarios), text)
    if isinstance(scenarios, Iterable):
        scenes: List[_core.Scene] = []
        for item in scenarios:
            scenes += load_scenes(item, loader)
        if not scenes:
            raise ValueError("scenarios: the list is empty")
        return scenes
    raise TypeError(f"scenarios: expected a folder, a file, a Scene or a list of them, got "
                    f"{type(scenarios).__name__}")


def _load_path(path: Path, loader_json: str) -> List[_core.Scene]:
    if path.is_dir():
        return list(_core.load_scene_dir(path, loader_json))
    return [_core.load_scene(path, loader_json)]


def config_json(config: Any, what: str = "config") -> Tuple[str, str]:
    """(JSON text, source name) of a config given as None, a dict, a JSON file or JSON text."""
    if config is None:
        return "{}", what
    if isinstance(config, dict):
        return json.dumps(config), what
    if isinstance(config, (str, os.PathLike)):
        text = os.fspath(config)
        if isinstance(config, str) and text.lstrip().startswith("{"):
            return text, what
        path = Path(text)
        if not path.is_file():
            raise _core.Error(f"[parkbench] {what}: no such file '{text}'")
        return path.read_text(), str(path)
    raise TypeError(f"{what}: expected None, a dict, a JSON file or JSON text, got "
                    f"{type(config).__name__}")


def config_dict(config: Any, what: str = "config") -> dict:
    """A config (None, dict, file, JSON text) as a dict, for adding keys such as "preset"."""
    text, source = config_json(config, what)
    try:
        value = json.loads(text)
    except json.JSONDecodeError as e:
        raise _core.Error(f"[parkbench] {source}: not valid JSON: {e}") from None
    if not isinstance(value, dict):
        raise _core.Error(f"[parkbench] {source}: expected a JSON object")
    return value


def chunking_json(chunking: Any) -> Optional[str]:
    """None (no chunking), a horizon (sequence mode), or an ActionChunkingConfig dict."""
    if chunking is None or chunking is False:
        return None
    if isinstance(chunking, bool):
        return "{}"
    if isinstance(chunking, int):
        return json.dumps({"horizon": chunking})
    if isinstance(chunking, dict):
        return json.dumps(chunking)
    raise TypeError(f"chunking: expected None, a horizon or a dict, got {type(chunking).__name__}")


def curriculum_json(curriculum: Any) -> Optional[str]:
    """None/False (logged starts), True (the paper's 8 stages) or a CurriculumConfig dict/file."""
    if curriculum is None or curriculum is False:
        return None
    if curriculum is True:
        return "{}"
    return config_json(curriculum, "curriculum")[0]


def check_seed(seed: Any, what: str = "seed", allow_none: bool = True) -> Optional[int]:
    """None (if allowed) or an int in [0, 2**64), the seeds the C++ RNGs take; anything else
    raises an error naming `what` (pybind's own would only dump the function signature)."""
    if seed is None and allow_none:
        return None
    if isinstance(seed, bool):
        raise TypeError(f"{what}: expected an int or None, got bool")
    try:
        value = operator.index(seed)  # int, NumPy integers; not 5.0 or "5"
    except TypeError:
        raise TypeError(f"{what}: expected an int or None, got {type(seed).__name__}") from None
    if not 0 <= value < 2**64:
        raise ValueError(f"{what} = {value} is out of range [0, 2**64)")
    return value

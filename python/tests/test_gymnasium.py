"""The Gymnasium integration on both paths: without gymnasium (the fallback base classes and
spaces), with a minimal stand-in gymnasium package (Debian packages none, and there is no
PyPI here), and with a real gymnasium when one is installed. Each runs gym_api_checks.py in a
fresh interpreter, since the choice is made at import."""
import importlib.util
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

CHECKS = Path(__file__).resolve().parent / "gym_api_checks.py"
HAVE_REAL_GYMNASIUM = importlib.util.find_spec("gymnasium") is not None

# The parts of gymnasium that parkbench touches, with Gymnasium 1.x's names and behaviour.
STAND_IN = {
    "__init__.py": '''
        import importlib
        from . import spaces, vector

        class Env:
            metadata = {"render_modes": []}
            render_mode = None
            spec = None
            _np_random = None
            _np_random_seed = None
            def reset(self, *, seed=None, options=None):
                raise AssertionError("parkbench seeds np_random itself")
            def close(self):
                pass
            @property
            def unwrapped(self):
                return self
            def __enter__(self):
                return self
            def __exit__(self, *args):
                self.close()
                return False

        class EnvSpec:
            def __init__(self, id, entry_point, vector_entry_point=None, kwargs=None):
                self.id, self.entry_point = id, entry_point
                self.vector_entry_point, self.kwargs = vector_entry_point, dict(kwargs or {})

        registry = {}

        def register(id, entry_point, vector_entry_point=None, kwargs=None, **other):
            registry[id] = EnvSpec(id, entry_point, vector_entry_point, kwargs)

        def spec(id):
            return registry[id]

        def _load(entry_point):
            module, name = entry_point.split(":")
            return getattr(importlib.import_module(module), name)

        def make(id, **kwargs):
            s = registry[id]
            env = _load(s.entry_point)(**{**s.kwargs, **kwargs})
            env.unwrapped.spec = s
            return env

        def make_vec(id, num_envs=1, vectorization_mode="vector_entry_point", **kwargs):
            assert vectorization_mode == "vector_entry_point"
            s = registry[id]
            env = _load(s.vector_entry_point)(num_envs=num_envs, **{**s.kwargs, **kwargs})
            env.spec = s
            return env
    ''',
    "spaces.py": '''
        from parkbench.spaces import Box, Dict, Discrete, MultiDiscrete, Space  # noqa: F401
    ''',
    "vector/__init__.py": '''
        import enum

        class AutoresetMode(enum.Enum):
            NEXT_STEP = "NextStep"
            SAME_STEP = "SameStep"
            DISABLED = "Disabled"

        class VectorEnv:
            metadata = {}
            spec = None
            render_mode = None
            closed = False
            def close(self, **kwargs):
                self.closed = True
            @property
            def unwrapped(self):
                return self
            def __enter__(self):
                return self
            def __exit__(self, *args):
                self.close()
                return False
            def __del__(self):
                if not getattr(self, "closed", True):
                    self.close()
    ''',
}


def run_checks(mode, scenario_dir, extra_path=None):
    env = dict(os.environ)
    paths = [str(extra_path)] if extra_path else []
    env["PYTHONPATH"] = os.pathsep.join(paths + [p for p in sys.path if p])
    out = subprocess.run([sys.executable, str(CHECKS), mode, str(scenario_dir)], env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout.strip().endswith("ok")


def write_stand_in(root, without_autoreset_mode=False):
    for name, text in STAND_IN.items():
        path = root / "gymnasium" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        text = textwrap.dedent(text)
        if without_autoreset_mode and name == "vector/__init__.py":
            text = text.replace("class AutoresetMode(enum.Enum):", "class _Gone(enum.Enum):")
        path.write_text(text)
    return root


@pytest.mark.skipif(HAVE_REAL_GYMNASIUM, reason="gymnasium is installed: no fallback to test")
def test_without_gymnasium(scenario_dir):
    run_checks("fallback", scenario_dir)


@pytest.mark.parametrize("without_autoreset_mode", [False, True])
def test_with_a_stand_in_gymnasium(tmp_path, scenario_dir, without_autoreset_mode):
    """Also a gymnasium without AutoresetMode (before 1.1): then parkbench's own enum."""
    run_checks("stand-in", scenario_dir, write_stand_in(tmp_path, without_autoreset_mode))


@pytest.mark.skipif(not HAVE_REAL_GYMNASIUM,
                    reason="gymnasium is not installed (Debian has no package): the real-"
                           "gymnasium checks ran against the stand-in only")
def test_with_the_real_gymnasium(scenario_dir):  # pragma: no cover - only with gymnasium
    run_checks("real", scenario_dir)

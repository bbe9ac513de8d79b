"""Shared fixtures: where the bundled scenes, the ParkBench copy and the CLIs are.

ctest sets PYTHONPATH to BUILD/python and the PARKBENCH_TEST_* variables; run by hand with
    PYTHONPATH=build/python python3 -m pytest python/tests
from the repository root.
"""
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def scenario_dir() -> Path:
    return Path(os.environ.get("PARKBENCH_TEST_SCENARIO_DIR", ROOT / "scenarios"))


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    path = Path(os.environ.get("PARKBENCH_DATA") or os.environ.get(
        "PARKBENCH_TEST_SHARED_DIR", ROOT.parent / "shared" / "parkbench" / "rear_in"))
    if not path.is_dir() or not any(path.glob("*.json")):
        pytest.skip(f"ParkBench data not found at {path}")
    return path


@pytest.fixture(scope="session")
def bin_dir() -> Path:
    return Path(os.environ.get("PARKBENCH_TEST_BIN_DIR", ROOT / "build" / "bin"))

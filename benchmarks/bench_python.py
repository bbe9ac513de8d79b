#!/usr/bin/env python3
"""Steps per second from Python: parkbench.ParkingEnv and parkbench.VectorEnv(8), with and
without observations, next to the C++ figures of the same work: build/bin/bench_env
(BM_EnvStep: ParkingEnv::step) and build/bin/bench_vector_env (BM_VectorEnvStep: VectorEnv::step
over 8 envs), same scenes, same uniformly random primitives.

Same protocol as bench_env: the real ParkBench scenes when present (else the bundled ones),
default EnvConfig, uniformly random primitives, auto-reset on every episode end, one thread;
the process is pinned to one CPU. Each figure is the median of --repetitions timed runs of
--seconds each (spread = min .. max). Rates are per second of this process's CPU time, as
Google Benchmark's rate counters in bench_env are: on a shared machine wall time also counts
other processes' turns on the core (run on an idle machine, the two agree).

    cmake -S . -B build -DPARKBENCH_PYTHON=ON -DPARKBENCH_BUILD_BENCHMARKS=ON
    cmake --build build --target parkbench_python bench_env bench_vector_env
    PYTHONPATH=build/python python3 benchmarks/bench_python.py
"""
import argparse
import json
import os
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

import parkbench as pb

ROOT = Path(__file__).resolve().parents[1]


def data_dir():
    if os.environ.get("PARKBENCH_DATA"):
        return Path(os.environ["PARKBENCH_DATA"])
    shared = ROOT.parent / "shared" / "parkbench" / "rear_in"
    return shared if shared.is_dir() else ROOT / "scenarios"


NEAREST = {"observation": {"point_selection": "nearest"}}


def time_single(scenes, observe, seconds, config=None):
    env = pb.ParkingEnv(scenes, config, observe=observe)
    actions = np.random.default_rng(12345).integers(8, size=1 << 16).tolist()
    env.reset(seed=12345)
    step, reset = env.step, env.reset
    steps, k = 0, 0
    start = time.process_time()
    deadline = start + seconds
    while True:
        for _ in range(1000):
            _, _, terminated, truncated, _ = step(actions[k])
            k = (k + 1) & 0xFFFF
            if terminated or truncated:
                reset()
        steps += 1000
        now = time.process_time()
        if now >= deadline:
            return steps / (now - start)


def time_vector(scenes, observe, copy, seconds, config=None, num_envs=8):
    venv = pb.VectorEnv(scenes, num_envs, config, observe=observe, copy=copy)
    actions = np.random.default_rng(12345).integers(8, size=(1024, num_envs))
    venv.reset(seed=12345)
    step = venv.step
    calls = 0
    start = time.process_time()
    deadline = start + seconds
    while True:
        for k in range(256):
            step(actions[k])
        calls += 256
        now = time.process_time()
        if now >= deadline:
            return calls * num_envs / (now - start)


def cpp_figures(repetitions):
    """{benchmark name: (median, min, max) steps_per_s} of the C++ benchmarks that are built."""
    figures = {}
    for tool in ("bench_env", "bench_vector_env"):
        path = ROOT / "build" / "bin" / tool
        if not path.exists():
            continue
        out = ROOT / "build" / f"{tool}_for_python.json"
        subprocess.run([str(path), "--benchmark_filter=Step", f"--benchmark_repetitions={repetitions}",
                        f"--benchmark_out={out}", "--benchmark_out_format=json"],
                       check=True, capture_output=True, cwd=ROOT)
        runs = {}
        for b in json.loads(out.read_text())["benchmarks"]:
            if b.get("run_type") == "iteration":
                runs.setdefault(b["run_name"].split("/min_time")[0], []).append(b["steps_per_s"])
        for name, values in runs.items():
            figures[name] = (statistics.median(values), min(values), max(values))
    return figures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=1.0, help="per timed run")
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--cpu", type=int, default=None, help="CPU to pin to (default: the "
                        "first one this process may use)")
    args = parser.parse_args()
    cpu = args.cpu if args.cpu is not None else min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    pb.set_log_level("error")  # the loader's outlier warnings
    scenes = pb.load_scenes(data_dir())
    print(f"{len(scenes)} scenes from {data_dir()}, pinned to CPU {cpu}, "
          f"median of {args.repetitions} x {args.seconds} s")

    # (case, Python timing, the C++ benchmark of the same work)
    cases = [
        ("ParkingEnv.step, sector observation (default)",
         lambda: time_single(scenes, True, args.seconds), "BM_EnvStep/1"),
        ("ParkingEnv.step, nearest-point observation",
         lambda: time_single(scenes, True, args.seconds, NEAREST), "BM_EnvStep/0"),
        ("ParkingEnv.step, observe=False",
         lambda: time_single(scenes, False, args.seconds), None),
        ("VectorEnv(8).step, sector observation, copy=False",
         lambda: time_vector(scenes, True, False, args.seconds), "BM_VectorEnvStep/1/1"),
        ("VectorEnv(8).step, sector observation, copy=True",
         lambda: time_vector(scenes, True, True, args.seconds), "BM_VectorEnvStep/1/1"),
        ("VectorEnv(8).step, nearest-point observation, copy=False",
         lambda: time_vector(scenes, True, False, args.seconds, NEAREST), "BM_VectorEnvStep/1/0"),
        ("VectorEnv(8).step, observe=False, copy=False",
         lambda: time_vector(scenes, False, False, args.seconds), "BM_VectorEnvStep/0/1"),
    ]
    rows = []
    for name, run, cpp_name in cases:
        run()  # warm-up
        figures = [run() for _ in range(args.repetitions)]
        rows.append((name, statistics.median(figures), min(figures), max(figures), cpp_name))
    cpp = cpp_figures(args.repetitions)

    def k(x):
        return f"{x / 1e3:.1f} k"

    print(f"\n| case | Python steps/s (median, spread) | C++ steps/s (median) | Python / C++ |")
    print("|---|---:|---:|---:|")
    for name, median, low, high, cpp_name in rows:
        c = cpp.get(cpp_name) if cpp_name else None
        cpp_text = f"{k(c[0])} ({cpp_name})" if c else "-"
        ratio = f"{median / c[0]:.2f}" if c else "-"
        print(f"| {name} | {k(median)} ({k(low)} .. {k(high)}) | {cpp_text} | {ratio} |")
    if not cpp:
        print("\n(C++ figures: build bench_env and bench_vector_env with -DPARKBENCH_BUILD_BENCHMARKS=ON)")


if __name__ == "__main__":
    main()

"""10^6 steps through the bindings: no crash, no growth of the resident memory.

The vector run pushes 10^6 primitive steps through VectorEnv.step (copies on, curriculum
spawns, so allocation and auto-reset paths run ~10^4 times); the single-env run 5 x 10^4 steps
through ParkingEnv.step with observations and info dicts. A leak of one small Python object
per call would grow the RSS by megabytes.
"""
import numpy as np

import parkbench as pb

LIMIT_KB = 4096


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 // 1024


def test_vector_env_million_steps(scenario_dir):
    venv = pb.VectorEnv(scenario_dir, 64, curriculum=True, promote=False, observe=False)
    venv.reset(seed=1)
    actions = np.random.default_rng(1).integers(8, size=(64, 64))
    for t in range(500):  # warm-up: caches, allocator pools
        venv.step(actions[t % 64])
    before = rss_kb()
    start_steps = venv.env_steps
    for t in range(1_000_000 // 64):
        venv.step(actions[t % 64])
    assert venv.env_steps - start_steps == 1_000_000 // 64 * 64
    assert venv.episodes > 1000
    growth = rss_kb() - before
    assert growth < LIMIT_KB, f"RSS grew by {growth} kB over 10^6 steps"


def test_single_env_fifty_thousand_steps(scenario_dir):
    env = pb.ParkingEnv(scenario_dir, curriculum=True, promote=False)
    env.reset(seed=2)
    actions = np.random.default_rng(2).integers(8, size=4096).tolist()

    def run(steps):
        episodes = 0
        for t in range(steps):
            *_, terminated, truncated, _ = env.step(actions[t % 4096])
            if terminated or truncated:
                env.reset()
                episodes += 1
        return episodes

    run(2000)
    before = rss_kb()
    assert run(50_000) > 100
    growth = rss_kb() - before
    assert growth < LIMIT_KB, f"RSS grew by {growth} kB over 5 x 10^4 steps"

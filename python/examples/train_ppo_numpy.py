#!/usr/bin/env python3
"""Trains a small parking policy from Python: PPO written out in NumPy on parkbench.VectorEnv.

The Python counterpart of examples/04_train_ppo.cpp: one bundled scene (angled_slot),
curriculum stage 1 (starts 0.5-1.5 m out of the slot), h = 4 action chunking, 16 envs stepped
in C++ per call. The policy is a two-layer tanh MLP over the flattened observation with one
8-way softmax per chunk step (MultiDiscrete([8] * 4)); the value function a second MLP.
Everything (forward, backward, Adam, GAE, the clipped loss) is below, in NumPy only.
It prints one line per update and the greedy success rate before and after (on spawns of the
training scene: a training number, not a test result).

    PYTHONPATH=build/python python3 python/examples/train_ppo_numpy.py --updates 60
"""
import argparse
import time
from pathlib import Path

import numpy as np

import parkbench as pb

ROOT = Path(__file__).resolve().parents[2]


def flatten(obs):
    """(B, 6 + 2 N + N) float32 rows from the dict observation."""
    ego = obs["ego"].reshape(len(obs["ego"]) if obs["ego"].ndim > 1 else 1, -1)
    points = obs["points"].reshape(ego.shape[0], -1)
    mask = obs["mask"].reshape(ego.shape[0], -1)
    return np.concatenate([ego, points, mask], axis=1).astype(np.float64)


class Mlp:
    """x -> tanh(x W1 + b1) -> tanh(. W2 + b2) -> . W3 + b3, with its own backward pass."""

    def __init__(self, sizes, rng, out_scale):
        self.params = []
        for k, (n_in, n_out) in enumerate(zip(sizes[:-1], sizes[1:])):
            scale = out_scale if k == len(sizes) - 2 else np.sqrt(2.0)
            w = rng.standard_normal((n_in, n_out)) * scale / np.sqrt(n_in)  # ~orthogonal init
            self.params += [w, np.zeros(n_out)]

    def forward(self, x):
        self.cache = [x]
        h = x
        for k in range(0, len(self.params), 2):
            h = h @ self.params[k] + self.params[k + 1]
            if k + 2 < len(self.params):
                h = np.tanh(h)
            self.cache.append(h)
        return h

    def backward(self, d_out):
        grads = [None] * len(self.params)
        d = d_out
        for k in range(len(self.params) - 2, -1, -2):
            h_in = self.cache[k // 2]
            grads[k] = h_in.T @ d
            grads[k + 1] = d.sum(axis=0)
            if k > 0:
                d = (d @ self.params[k].T) * (1.0 - h_in ** 2)  # through tanh
        return grads


class Adam:
    def __init__(self, params, lr, beta1=0.9, beta2=0.999, eps=1e-8):
        self.params, self.lr, self.b1, self.b2, self.eps = params, lr, beta1, beta2, eps
        self.m = [np.zeros_like(p) for p in params]
        self.v = [np.zeros_like(p) for p in params]
        self.t = 0

    def step(self, grads, max_norm=0.5):
        norm = np.sqrt(sum(float((g ** 2).sum()) for g in grads))
        scale = min(1.0, max_norm / (norm + 1e-12))  # global gradient-norm clipping
        self.t += 1
        for p, g, m, v in zip(self.params, grads, self.m, self.v):
            g = g * scale
            m += (1 - self.b1) * (g - m)
            v += (1 - self.b2) * (g * g - v)
            m_hat = m / (1 - self.b1 ** self.t)
            v_hat = v / (1 - self.b2 ** self.t)
            p -= self.lr * m_hat / (np.sqrt(v_hat) + self.eps)


def log_softmax(logits):
    z = logits - logits.max(axis=-1, keepdims=True)
    return z - np.log(np.exp(z).sum(axis=-1, keepdims=True))


class Agent:
    def __init__(self, obs_dim, heads, choices, rng):
        self.heads, self.choices = heads, choices
        self.pi = Mlp([obs_dim, 64, 64, heads * choices], rng, out_scale=0.01)
        self.vf = Mlp([obs_dim, 64, 64, 1], rng, out_scale=1.0)

    def logits(self, x):
        return self.pi.forward(x).reshape(len(x), self.heads, self.choices)

    def act(self, x, rng):
        logp_all = log_softmax(self.logits(x))
        u = rng.random((len(x), self.heads, 1))
        actions = (np.exp(logp_all).cumsum(axis=-1) < u).sum(axis=-1).clip(0, self.choices - 1)
        logp = np.take_along_axis(logp_all, actions[..., None], axis=-1)[..., 0].sum(axis=1)
        return actions, logp, self.vf.forward(x)[:, 0]

    def greedy(self, x):
        return self.logits(x).argmax(axis=-1)


def greedy_success(agent, scene, episodes=50, seed=7):
    env = pb.ParkingEnv(scene, chunking=4, curriculum=True, promote=False)
    successes = 0
    for k in range(episodes):
        obs, _ = env.reset(seed=seed + k)
        while True:
            obs, _, terminated, truncated, info = env.step(agent.greedy(flatten(obs))[0])
            if terminated or truncated:
                successes += info["is_success"]
                break
    return successes / episodes


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--updates", type=int, default=60)
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--steps", type=int, default=64, help="decisions per env per update")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--scene", default=str(ROOT / "scenarios" / "angled_slot.json"))
    args = parser.parse_args()

    gamma, lam, clip, epochs, minibatches = 0.99, 0.95, 0.2, 4, 4
    ent_coef, vf_coef, lr = 0.01, 0.5, 3e-4
    rng = np.random.default_rng(args.seed)
    venv = pb.VectorEnv(args.scene, args.envs, chunking=4, curriculum=True, promote=False)
    n, heads = venv.num_envs, venv.single_action_space.shape[0]
    obs, _ = venv.reset(seed=args.seed)
    x = flatten(obs)
    agent = Agent(x.shape[1], heads, 8, rng)
    pi_opt, vf_opt = Adam(agent.pi.params, lr), Adam(agent.vf.params, lr)
    print(f"greedy success before: {greedy_success(agent, args.scene):.2f}")

    T = args.steps
    xs = np.zeros((T, n, x.shape[1]))
    acts = np.zeros((T, n, heads), np.int64)
    logps, values, rewards = np.zeros((T, n)), np.zeros((T, n)), np.zeros((T, n))
    terminals, next_values = np.zeros((T, n)), np.zeros((T, n))
    for update in range(1, args.updates + 1):
        t0 = time.perf_counter()
        episodes, successes, returns = 0, 0, []
        for t in range(T):
            a, logp, v = agent.act(x, rng)
            obs, r, terminated, truncated, infos = venv.step(a)
            xs[t], acts[t], logps[t], values[t], rewards[t] = x, a, logp, v, r
            x = flatten(obs)
            # Bootstrap from the next state; a truncated episode from its final observation.
            nv = agent.vf.forward(x)[:, 0]
            done = infos["_final_obs"]
            if done.any():
                final_v = agent.vf.forward(flatten({k: a_[done] for k, a_ in
                                                    infos["final_obs"].items()}))[:, 0]
                nv[done] = np.where(terminated[done], 0.0, final_v)
                episodes += int(done.sum())
                successes += int(infos["final_info"]["is_success"][done].sum())
                returns += infos["final_info"]["episode_return"][done].tolist()
            next_values[t], terminals[t] = nv, done
        # GAE(lambda); an episode end cuts the trace (its next value is already set above).
        adv = np.zeros((T, n))
        last = np.zeros(n)
        for t in reversed(range(T)):
            delta = rewards[t] + gamma * next_values[t] - values[t]
            last = delta + gamma * lam * (1.0 - terminals[t]) * last
            adv[t] = last
        ret = adv + values
        b_x, b_a = xs.reshape(T * n, -1), acts.reshape(T * n, heads)
        b_logp, b_adv, b_ret = logps.ravel(), adv.ravel(), ret.ravel()
        size = T * n // minibatches
        for _ in range(epochs):
            order = rng.permutation(T * n)
            for k in range(minibatches):
                idx = order[k * size:(k + 1) * size]
                mb_adv = (b_adv[idx] - b_adv[idx].mean()) / (b_adv[idx].std() + 1e-8)
                logp_all = log_softmax(agent.logits(b_x[idx]))
                p = np.exp(logp_all)
                logp = np.take_along_axis(logp_all, b_a[idx][..., None], -1)[..., 0].sum(1)
                ratio = np.exp(logp - b_logp[idx])
                # d(-min(r A, clip(r) A)) / d logp: -r A where the unclipped term is active.
                active = ~(((mb_adv > 0) & (ratio > 1 + clip)) | ((mb_adv < 0) & (ratio < 1 - clip)))
                d_logp = -(mb_adv * ratio * active) / len(idx)
                onehot = np.zeros_like(p)
                np.put_along_axis(onehot, b_a[idx][..., None], 1.0, -1)
                d_logits = d_logp[:, None, None] * (onehot - p)
                entropy = -(p * logp_all).sum(-1, keepdims=True)  # per head
                d_logits += ent_coef * p * (logp_all + entropy) / len(idx)  # of -ent_coef H
                pi_opt.step(agent.pi.backward(d_logits.reshape(len(idx), -1)))
                v = agent.vf.forward(b_x[idx])[:, 0]
                vf_opt.step(agent.vf.backward((vf_coef * (v - b_ret[idx]) / len(idx))[:, None]))
        rate = successes / episodes if episodes else float("nan")
        mean_return = np.mean(returns) if returns else float("nan")
        print(f"update {update:3d}  episodes {episodes:4d}  success {rate:.2f}  "
              f"return {mean_return:+.2f}  env steps {venv.env_steps:7d}  "
              f"{T * n / (time.perf_counter() - t0):6.0f} decisions/s")
    print(f"greedy success after: {greedy_success(agent, args.scene):.2f}")


if __name__ == "__main__":
    main()

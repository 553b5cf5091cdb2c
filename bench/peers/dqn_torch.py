#!/usr/bin/python3
"""DQN with proportional prioritized replay on CartPole-v1 in PyTorch: the peer of marl-run's
configs/cartpole_dqn.yaml, step for step the same algorithm (bench/peers/README.md).

    bench/peers/dqn_torch.py --steps 20000 --seed 0 [--uniform] [--batch 32] [--width 64]

Prints one JSON line: steps, wall_s (from the first reset to the end of the final evaluation),
steps_per_s, eval_return_mean (greedy, 10 episodes), threads.
"""

import argparse
import json
import math
import random
import time

import numpy as np
import torch
import torch.nn.functional as F


class CartPole:
    """Gymnasium's CartPole-v1: Euler integration, 500-step episodes, +1 per step."""

    gravity, masscart, masspole, length, force_mag, tau = 9.8, 1.0, 0.1, 0.5, 10.0, 0.02
    theta_limit, x_limit, max_steps = 12 * 2 * math.pi / 360, 2.4, 500

    def __init__(self, rng):
        self.rng = rng

    def reset(self):
        self.s = [self.rng.uniform(-0.05, 0.05) for _ in range(4)]
        self.t = 0
        return list(self.s)

    def step(self, a):
        x, x_dot, theta, theta_dot = self.s
        force = self.force_mag if a == 1 else -self.force_mag
        total = self.masscart + self.masspole
        pml = self.masspole * self.length
        cos_t, sin_t = math.cos(theta), math.sin(theta)
        temp = (force + pml * theta_dot * theta_dot * sin_t) / total
        theta_acc = (self.gravity * sin_t - cos_t * temp) / (
            self.length * (4.0 / 3.0 - self.masspole * cos_t * cos_t / total))
        x_acc = temp - pml * theta_acc * cos_t / total
        x += self.tau * x_dot
        x_dot += self.tau * x_acc
        theta += self.tau * theta_dot
        theta_dot += self.tau * theta_acc
        self.s = [x, x_dot, theta, theta_dot]
        self.t += 1
        terminated = abs(x) > self.x_limit or abs(theta) > self.theta_limit
        return list(self.s), 1.0, terminated, self.t >= self.max_steps


class SumTree:
    """Priorities in a binary tree: sampling by prefix sum and updates in O(log N)."""

    def __init__(self, capacity):
        self.size = 1
        while self.size < capacity:
            self.size *= 2
        self.sums = np.zeros(2 * self.size)
        self.mins = np.full(2 * self.size, np.inf)

    def set(self, i, p):
        j = i + self.size
        self.sums[j] = p
        self.mins[j] = p
        j //= 2
        while j >= 1:
            self.sums[j] = self.sums[2 * j] + self.sums[2 * j + 1]
            self.mins[j] = min(self.mins[2 * j], self.mins[2 * j + 1])
            j //= 2

    def find(self, mass):
        j = 1
        while j < self.size:
            left = self.sums[2 * j]
            if mass < left:
                j = 2 * j
            else:
                mass -= left
                j = 2 * j + 1
        return j - self.size


class Replay:
    """FIFO memory; proportional prioritization (Schaul et al. 2016) with stratified sampling,
    new transitions at the largest priority so far, weights normalized by the memory's smallest
    priority, beta annealed from beta0 to 1 over beta_steps samples."""

    def __init__(self, capacity, prioritized, alpha=0.6, beta0=0.4, beta_steps=100000, eps=1e-6):
        self.capacity, self.prioritized = capacity, prioritized
        self.alpha, self.beta0, self.beta_steps, self.eps = alpha, beta0, beta_steps, eps
        self.obs = np.zeros((capacity, 4), np.float32)
        self.next_obs = np.zeros((capacity, 4), np.float32)
        self.actions = np.zeros(capacity, np.int64)
        self.rewards = np.zeros(capacity, np.float32)
        self.terminal = np.zeros(capacity, np.float32)
        self.next, self.size, self.drawn, self.max_priority = 0, 0, 0, 1.0
        self.tree = SumTree(capacity) if prioritized else None

    def add(self, o, a, r, o2, terminal):
        i = self.next
        if self.prioritized:
            self.tree.set(i, self.max_priority)
        self.obs[i], self.actions[i], self.rewards[i] = o, a, r
        self.next_obs[i], self.terminal[i] = o2, float(terminal)
        self.next = (self.next + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def beta(self):
        return self.beta0 + (1 - self.beta0) * min(1.0, self.drawn / self.beta_steps)

    def sample(self, batch, rng):
        if not self.prioritized:
            idx = np.array([rng.randrange(self.size) for _ in range(batch)])
            self.drawn += 1
            return idx, np.ones(batch, np.float32)
        segment = self.tree.sums[1] / batch
        idx = np.array([self.tree.find(segment * (k + rng.random())) for k in range(batch)])
        p = self.tree.sums[idx + self.tree.size]
        w = (p / self.tree.mins[1]) ** -self.beta()
        self.drawn += 1
        return idx, w.astype(np.float32)

    def update(self, idx, td):
        if not self.prioritized:
            return
        for i, e in zip(idx, td):
            p = (abs(float(e)) + self.eps) ** self.alpha
            self.tree.set(int(i), p)
            self.max_priority = max(self.max_priority, p)


def network(width):
    net = torch.nn.Sequential(torch.nn.Linear(4, width), torch.nn.ReLU(),
                              torch.nn.Linear(width, width), torch.nn.ReLU(),
                              torch.nn.Linear(width, 2))
    for m in net:
        if isinstance(m, torch.nn.Linear):
            torch.nn.init.xavier_uniform_(m.weight)
            torch.nn.init.zeros_(m.bias)
    return net


def greedy(net, o):
    with torch.no_grad():
        return int(net(torch.tensor(o, dtype=torch.float32)).argmax())


def evaluate(net, episodes, seed):
    env = CartPole(random.Random(seed))
    total = 0.0
    for _ in range(episodes):
        o, done = env.reset(), False
        while not done:
            o, r, terminated, truncated = env.step(greedy(net, o))
            total += r
            done = terminated or truncated
    return total / episodes


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--uniform", action="store_true")
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--width", type=int, default=64)
    ap.add_argument("--learning-starts", type=int, default=1000)
    ap.add_argument("--eval-episodes", type=int, default=10)
    args = ap.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(args.seed)
    rng = random.Random(args.seed)
    gamma, target_every, eps_start, eps_end, eps_decay = 0.99, 500, 1.0, 0.05, 20000

    online, target = network(args.width), network(args.width)
    target.load_state_dict(online.state_dict())
    opt = torch.optim.Adam(online.parameters(), lr=5e-4, betas=(0.9, 0.999), eps=1e-8)
    replay = Replay(10000, not args.uniform)
    env = CartPole(random.Random(args.seed + 1))

    start = time.perf_counter()
    o = env.reset()
    for step in range(1, args.steps + 1):
        eps = eps_start + (eps_end - eps_start) * min(1.0, step / eps_decay)
        a = rng.randrange(2) if rng.random() < eps else greedy(online, o)
        o2, r, terminated, truncated = env.step(a)
        # Truncation is not termination: the target still bootstraps from s'.
        replay.add(o, a, r, o2, terminated)
        o = env.reset() if terminated or truncated else o2
        if step >= args.learning_starts:
            idx, w = replay.sample(args.batch, rng)
            obs = torch.from_numpy(replay.obs[idx])
            next_obs = torch.from_numpy(replay.next_obs[idx])
            with torch.no_grad():
                # Double DQN (van Hasselt et al. 2016): the online network picks a*, the target
                # network values it.
                best = online(next_obs).argmax(1, keepdim=True)
                q_next = target(next_obs).gather(1, best).squeeze(1)
                y = torch.from_numpy(replay.rewards[idx]) + gamma * q_next * (
                    1 - torch.from_numpy(replay.terminal[idx]))
            q = online(obs).gather(1, torch.from_numpy(replay.actions[idx]).unsqueeze(1)).squeeze(1)
            loss = (torch.from_numpy(w) * F.smooth_l1_loss(q, y, reduction="none")).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            replay.update(idx, (y - q).detach().numpy())
        if step % target_every == 0:
            target.load_state_dict(online.state_dict())
    score = evaluate(online, args.eval_episodes, args.seed + 2)
    wall = time.perf_counter() - start
    print(json.dumps({"steps": args.steps, "wall_s": wall, "steps_per_s": args.steps / wall,
                      "eval_return_mean": score, "threads": torch.get_num_threads()}))


if __name__ == "__main__":
    main()

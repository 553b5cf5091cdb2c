#!/usr/bin/python3
"""One VDN update of configs/uav_area10_cnn.yaml's network in PyTorch: the peer of
bench_team's BM_VdnCnnUpdate, operation for operation the same work.

    bench/peers/cnn_update_torch.py --agents 4 [--batch 32] [--seconds 3]

The network is marl-run's for n agents on 5 x 12 x 12 maps: the agent's one-hot index as n more
constant planes (5 + n channels), conv 16 3x3 relu, maxpool 2, conv 16 3x3 relu, dense 64 relu,
6 Q-values; parameters shared by the team. One update of n x batch observations: the online
network on the next observations (the double-DQN choice), the target network on them, the
team's target r + gamma * sum of the agents' bootstrap values, the online network on the
observations with gradients, the Huber loss of the summed chosen values, backward, Adam. Prints
one JSON line: agents, batch, updates, ms_per_update (median of five timed spells), threads.
"""

import argparse
import json
import statistics
import time

import torch
import torch.nn.functional as F


def network(channels, actions):
    return torch.nn.Sequential(
        torch.nn.Conv2d(channels, 16, 3), torch.nn.ReLU(), torch.nn.MaxPool2d(2),
        torch.nn.Conv2d(16, 16, 3), torch.nn.ReLU(), torch.nn.Flatten(),
        torch.nn.Linear(16 * 3 * 3, 64), torch.nn.ReLU(), torch.nn.Linear(64, actions))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--agents", type=int, default=4)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--seconds", type=float, default=3.0)
    args = ap.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    n, B, actions, gamma = args.agents, args.batch, 6, 0.95
    channels = 5 + n
    online, target = network(channels, actions), network(channels, actions)
    target.load_state_dict(online.state_dict())
    opt = torch.optim.Adam(online.parameters(), lr=5e-4)
    x = torch.rand(n * B, channels, 12, 12)
    x_next = torch.rand(n * B, channels, 12, 12)
    chosen = torch.randint(0, actions, (n * B, 1))
    reward = torch.randn(B)
    done = torch.zeros(B)

    def update():
        with torch.no_grad():
            best = online(x_next).argmax(1, keepdim=True)
            bootstrap = target(x_next).gather(1, best).view(n, B).sum(0)
            y = reward + gamma * (1 - done) * bootstrap
        q_tot = online(x).gather(1, chosen).view(n, B).sum(0)
        loss = F.smooth_l1_loss(q_tot, y)
        opt.zero_grad(set_to_none=False)
        loss.backward()
        opt.step()

    for _ in range(5):
        update()
    spells, total = [], 0
    for _ in range(5):
        count, start = 0, time.perf_counter()
        while time.perf_counter() - start < args.seconds / 5:
            update()
            count += 1
        spells.append((time.perf_counter() - start) / count * 1e3)
        total += count
    print(json.dumps({"agents": n, "batch": B, "updates": total,
                      "ms_per_update": statistics.median(spells),
                      "threads": torch.get_num_threads()}))


if __name__ == "__main__":
    main()

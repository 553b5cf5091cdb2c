#!/usr/bin/python3
"""The Python module's cost: VectorEnv's steps per second against the same steps in C++ alone,
and the PettingZoo dict interface's overhead per step and agent, in one process.

    bench/python_env.py [--build build/test] [--seconds 2]

For GridWorld, Rendezvous, PST and the UAV team (n = 4), copies of the environment are stepped
with every agent taking its first valid action: by VectorEnv.step from a Python loop (the
actions worked out from its masks with NumPy, as a user's policy would), and by the same copies
in a C++ loop (step_first_valid: the same steps and the same reads into the same arrays, no
Python). The ratio is Python's steps per second over C++'s, each the fastest of four timed calls. The dict interface (parallel_env)
steps one environment the same way; its overhead is its time per step less VectorEnv's with one
copy, per agent.
"""

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# Environment, config, overrides, the numbers of copies: a cheap step is worth batching widely
# (a Python call costs about as much as 30 GridWorld steps), a UAV decision (1,000 physics
# steps) is not.
CASES = [
    ("gridworld", "quickstart.yaml", {}, (8, 64, 256)),
    ("rendezvous", "rendezvous2.yaml", {}, (8, 64, 256)),
    ("pst", "pst3.yaml", {}, (8, 64, 256)),
    ("uav_team n=4", "uav_team4.yaml", {}, (4,)),
]


def timed(fn, seconds, repeats=3):
    """Calls fn(count) with counts doubling until a call takes `seconds`, then `repeats` times
    more; (count, the fastest call's seconds)."""
    count = 16
    while True:
        start = time.perf_counter()
        fn(count)
        took = time.perf_counter() - start
        if took >= seconds:
            break
        count *= 2
    for _ in range(repeats):
        start = time.perf_counter()
        fn(count)
        took = min(took, time.perf_counter() - start)
    return count, took


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=str(ROOT / "build/test"))
    parser.add_argument("--seconds", type=float, default=2.0)
    args = parser.parse_args()
    sys.path.insert(0, str(Path(args.build) / "python"))
    sys.path.append(str(ROOT.parent / "shared" / "pydeps"))
    import numpy as np

    import marl_run

    print("| environment | copies | C++ steps/s | VectorEnv steps/s | ratio | dict API us/step/agent |")
    print("| --- | --- | --- | --- | --- | --- |")
    for name, file, overrides, sizes in CASES:
        config = str(ROOT / "configs" / file)
        one = marl_run.VectorEnv(config, 1, threads=1, **overrides)
        one.reset()

        def one_loop(n):
            for _ in range(n):
                one.step(one.masks.argmax(axis=2))

        count, took = timed(one_loop, args.seconds)
        vector_step = took / count
        env = marl_run.parallel_env(config, **overrides)
        state = {"infos": env.reset(seed=0)[1]}

        def dict_loop(n):
            for _ in range(n):
                if not env.agents:
                    state["infos"] = env.reset()[1]
                infos = state["infos"]
                actions = {a: int(np.argmax(infos[a]["action_mask"])) for a in env.agents}
                state["infos"] = env.step(actions)[4]

        count, took = timed(dict_loop, args.seconds)
        overhead = (took / count - vector_step) / len(env.possible_agents) * 1e6
        for copies in sizes:
            vec = marl_run.VectorEnv(config, copies, threads=1, **overrides)
            vec.reset()
            count, took = timed(lambda n: vec._vec.step_first_valid(n), args.seconds)
            cpp = count * copies / took

            def python_loop(n):
                for _ in range(n):
                    vec.step(vec.masks.argmax(axis=2))

            vec.reset()
            count, took = timed(python_loop, args.seconds)
            py = count * copies / took
            print(f"| {name} | {copies} | {cpp:,.0f} | {py:,.0f} | {py / cpp:.2f} | "
                  f"{overhead:.1f} |")


if __name__ == "__main__":
    main()

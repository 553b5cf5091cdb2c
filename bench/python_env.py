#!/usr/bin/python3
"""The Python module's cost: VectorEnv's steps per second against the same steps in C++ alone,
and the PettingZoo dict interface's overhead per step and agent, in one process.

    bench/python_env.py [--build build/test] [--seconds 2]

For GridWorld, Rendezvous, PST and the UAV team (n = 4), copies of the environment are stepped
with every agent taking its first valid action, three ways: in a C++ loop (step_first_valid: the
steps and the reads into the arrays that VectorEnv.step does, no Python); by VectorEnv.step from
a Python loop whose policy is one call (the first valid actions written by C++ into an array, as
a compiled policy would: the binding's own cost); and by VectorEnv.step with the actions worked
out of VectorEnv.masks by NumPy's argmax (a policy in NumPy, whose cost is NumPy's). Each is the
fastest of four timed calls, the three taken in turn so that the machine's drift reaches them
alike. The dict interface (parallel_env) steps one environment the same way; its overhead is its
time per step less VectorEnv's with one copy, per agent.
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


def calibrated(fn, seconds):
    """The count of calls of fn(count) that takes about `seconds`, doubling from 16."""
    count = 16
    while True:
        start = time.perf_counter()
        fn(count)
        if time.perf_counter() - start >= seconds:
            return count
        count *= 2


def fastest(fns, seconds, repeats=4):
    """Each of `fns` timed `repeats` times in turn at its calibrated count; per fn, (count, the
    fastest call's seconds)."""
    counts = [calibrated(fn, seconds) for fn in fns]
    best = [float("inf")] * len(fns)
    for _ in range(repeats):
        for k, fn in enumerate(fns):
            start = time.perf_counter()
            fn(counts[k])
            best[k] = min(best[k], time.perf_counter() - start)
    return list(zip(counts, best))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=str(ROOT / "build/test"))
    parser.add_argument("--seconds", type=float, default=2.0)
    args = parser.parse_args()
    sys.path.insert(0, str(Path(args.build) / "python"))
    sys.path.append(str(ROOT.parent / "shared" / "pydeps"))
    import numpy as np

    import marl_run

    print("| environment | copies | C++ steps/s | VectorEnv, compiled policy | ratio | "
          "VectorEnv, NumPy argmax | ratio | dict API us/step/agent |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, file, overrides, sizes in CASES:
        config = str(ROOT / "configs" / file)
        one = marl_run.VectorEnv(config, 1, threads=1, **overrides)
        one.reset()

        def one_loop(n):
            for _ in range(n):
                one.step(one.masks.argmax(axis=2))

        env = marl_run.parallel_env(config, **overrides)
        state = {"infos": env.reset(seed=0)[1]}

        def dict_loop(n):
            for _ in range(n):
                if not env.agents:
                    state["infos"] = env.reset()[1]
                infos = state["infos"]
                actions = {a: int(np.argmax(infos[a]["action_mask"])) for a in env.agents}
                state["infos"] = env.step(actions)[4]

        (n1, t1), (nd, td) = fastest([one_loop, dict_loop], args.seconds)
        overhead = (td / nd - t1 / n1) / len(env.possible_agents) * 1e6
        for copies in sizes:
            vec = marl_run.VectorEnv(config, copies, threads=1, **overrides)
            vec.reset()
            actions = np.zeros((copies, vec.num_agents), dtype=np.int64)

            def compiled_loop(n):
                for _ in range(n):
                    vec._vec.first_valid(actions)
                    vec.step(actions)

            def numpy_loop(n):
                for _ in range(n):
                    vec.step(vec.masks.argmax(axis=2))

            timings = fastest([vec._vec.step_first_valid, compiled_loop, numpy_loop],
                              args.seconds)
            cpp, compiled, numpy = (count * copies / took for count, took in timings)
            print(f"| {name} | {copies} | {cpp:,.0f} | {compiled:,.0f} | {compiled / cpp:.2f} | "
                  f"{numpy:,.0f} | {numpy / cpp:.2f} | {overhead:.1f} |")


if __name__ == "__main__":
    main()

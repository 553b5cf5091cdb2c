#!/usr/bin/python3
"""Speed-up from experiment.threads: whole runs on 1 and on N threads, alternated.

    bench/threads.py [--marl build/release/marl-run] [--runs 3] [--threads 2] [--case NAME ...]

The cases: value iteration on BlocksWorld with six blocks (model building, sweeps and 1,000
evaluation episodes per sweep on the threads), DQN on CartPole with an evaluation of 100 episodes
every 1,000 steps, and TBVI with a network on the 4x3 grid world (1,000 evaluation episodes every
100 trajectories). Prints the median wall time (summary.json wall_time_s, which includes building
the model) on each thread count, min-max, the speed-up of the medians, and checks that the runs
wrote the same curves.csv and learned files on both counts.
"""

import argparse
import filecmp
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"

CASES = {
    "vi_blocksworld6": [str(CONFIGS / "blocksworld.yaml"), "environment.blocks=6"],
    "dqn_cartpole_eval": [str(CONFIGS / "cartpole_dqn.yaml"), "algorithm.total_steps=20000",
                          "evaluation.every=1000", "evaluation.episodes=100"],
    "tbvi_network": [str(CONFIGS / "tbvi_network.yaml"), "algorithm.max_trajectories=3000"],
}
COMPARED = ("curves.csv", "values.csv", "policy.txt", "model.bin")


def fail(message):
    """Bad input: one line, exit 2."""
    print(f"threads: {message}", file=sys.stderr)
    sys.exit(2)


def run(marl, args, threads, out):
    subprocess.run([marl, *args, f"experiment.threads={threads}", "--quiet", "--out", str(out)],
                   check=True)
    return float(json.loads((out / "summary.json").read_text())["wall_time_s"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--marl", default=str(ROOT / "build/release/marl-run"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--case", action="append", choices=sorted(CASES), help="default: all")
    args = ap.parse_args(argv)
    if not Path(args.marl).exists():
        fail(f"no marl-run at {args.marl}")
    if args.runs < 1 or args.threads < 2:
        fail("--runs must be >= 1 and --threads >= 2")
    print(f"whole runs on 1 and {args.threads} threads, median of {args.runs} alternated (s)")
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.case or sorted(CASES):
            times = {1: [], args.threads: []}
            for r in range(args.runs):
                for t in times:
                    times[t].append(run(args.marl, CASES[name], t, Path(tmp) / f"{name}-{t}-{r}"))
            one, many = (statistics.median(times[t]) for t in times)
            same = all(filecmp.cmp(Path(tmp) / f"{name}-1-0" / f, Path(tmp) / f"{name}-{t}-0" / f,
                                   shallow=False)
                       for t in times for f in COMPARED if (Path(tmp) / f"{name}-1-0" / f).exists())
            print(f"  {name:<22} 1: {one:6.2f} ({min(times[1]):.2f}-{max(times[1]):.2f})   "
                  f"{args.threads}: {many:6.2f} ({min(times[args.threads]):.2f}-"
                  f"{max(times[args.threads]):.2f})   speed-up {one / many:.2f}x   "
                  f"{'same bytes' if same else 'DIFFERENT OUTPUT'}")
            if not same:
                return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""marl-run's DQN against its peers (bench/peers) on the same workload, runs alternated.

    bench/compare.py [--runs 5] [--steps 20000] [--batch 32] [--width 64] [--replay per,uniform]
                     [--marl LABEL=PATH ...] [--libtorch PATH] [--no-torch] [--smoke]

The workload is configs/cartpole_dqn.yaml (CartPole-v1, 4-W-W-2 relu, Xavier-uniform weights,
Adam 5e-4, capacity 10,000, double DQN, Huber loss, a hard target copy every 500 steps, epsilon
1 -> 0.05 over 20,000 steps, proportional PER alpha 0.6 and beta 0.4 -> 1, one update per step,
one thread) for --steps environment steps, then 10 greedy evaluation episodes. Each round runs
every implementation once with the round's seed, in turn, so a slow spell of the machine falls on
all of them. Prints, per replay kind, the median steps/s with min-max over the rounds, the ratios
of the medians, and the mean evaluation return over the rounds (the learning outcome at the same
step count); the ratios are those of the first marl-run to each other implementation. Every
marl-run given with --marl is timed (default: the builds found among build/release, build/test,
build/portable); the PyTorch peer runs with /usr/bin/python3 when
torch imports there, the libtorch peer when its binary exists (-DMARL_BUILD_PEERS=ON).
--smoke: one round of 1,500 steps, to check the whole comparison runs.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
PYTHON = "/usr/bin/python3"


def fail(message):
    """Bad input: one line, exit 2."""
    print(f"compare: {message}", file=sys.stderr)
    sys.exit(2)


def marl_command(binary, args, prioritized, seed, out):
    config = yaml.safe_load((ROOT / "configs/cartpole_dqn.yaml").read_text())
    config["experiment"].update({"seed": seed, "threads": 1})
    config["algorithm"].update({"total_steps": args.steps, "batch_size": args.batch,
                                "learning_starts": args.learning_starts})
    config["network"]["layers"] = [{"dense": args.width, "activation": "relu"}] * 2
    config["replay"]["prioritized"] = prioritized
    config["evaluation"] = {"episodes": 10, "every": args.steps}
    path = Path(out).with_suffix(".yaml")
    path.write_text(yaml.safe_dump(config))
    return [binary, str(path), "--quiet", "--out", out]


def run_marl(binary, args, prioritized, seed, workdir):
    out = os.path.join(workdir, f"marl-{abs(hash(binary))}-{prioritized}-{seed}")
    subprocess.run(marl_command(binary, args, prioritized, seed, out), check=True)
    summary = json.loads(Path(out, "summary.json").read_text())
    wall = float(summary["wall_time_s"])
    return {"steps_per_s": args.steps / wall, "eval_return_mean":
            float(summary["metrics"]["eval_return_mean"])}


def run_peer(command, args, prioritized, seed):
    cmd = command + ["--steps", str(args.steps), "--seed", str(seed), "--batch", str(args.batch),
                     "--width", str(args.width), "--learning-starts", str(args.learning_starts)]
    if not prioritized:
        cmd.append("--uniform")
    proc = subprocess.run(cmd, check=True, capture_output=True, text=True)
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    if result.get("threads") != 1:
        fail(f"{command[-1]} ran on {result.get('threads')} threads, not 1")
    return result


def torch_available():
    proc = subprocess.run([PYTHON, "-c", "import torch"], capture_output=True)
    return proc.returncode == 0


def implementations(args):
    impls = []
    marl = args.marl or [f"{b}={ROOT / b / 'marl-run'}" for b in
                         ("build/release", "build/test", "build/portable")
                         if (ROOT / b / "marl-run").exists()]
    for spec in marl:
        label, _, path = spec.rpartition("=")
        if not label:
            label = Path(path).parent.name
        if not Path(path).exists():
            fail(f"no marl-run at {path}")
        impls.append((f"marl-run {label}", "marl", path))
    if not impls:
        fail("no marl-run build found; build one or pass --marl PATH")
    skipped = []
    if args.no_torch:
        skipped.append("PyTorch (--no-torch)")
    elif torch_available():
        impls.append(("PyTorch", "peer", [PYTHON, str(ROOT / "bench/peers/dqn_torch.py")]))
    else:
        skipped.append("PyTorch (python3-torch not installed: scripts/setup-deps.sh --peers)")
    libtorch = Path(args.libtorch) if args.libtorch else None
    if libtorch is None:
        found = [ROOT / b / "bench/dqn_libtorch" for b in ("build/peers", "build/release")]
        libtorch = next((p for p in found if p.exists()), None)
    if libtorch and libtorch.exists():
        impls.append(("libtorch C++", "peer", [str(libtorch)]))
    else:
        skipped.append("libtorch C++ (configure with -DMARL_BUILD_PEERS=ON, "
                       "scripts/setup-deps.sh --peers)")
    return impls, skipped


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--width", type=int, default=64)
    ap.add_argument("--learning-starts", type=int, default=1000)
    ap.add_argument("--replay", default="per,uniform")
    ap.add_argument("--marl", action="append", default=[], help="LABEL=PATH of a marl-run (the last = splits)")
    ap.add_argument("--libtorch", help="the dqn_libtorch binary")
    ap.add_argument("--no-torch", action="store_true", help="leave the PyTorch peer out")
    ap.add_argument("--smoke", action="store_true", help="one round of 1,500 steps")
    ap.add_argument("--json", help="also write the results here")
    args = ap.parse_args(argv)
    if args.smoke:
        args.runs, args.steps, args.learning_starts = 1, 1500, 500
    if args.runs < 1 or args.steps < args.learning_starts or args.batch < 1 or args.width < 1:
        fail("--runs, --batch and --width must be >= 1 and --steps >= "
                         "--learning-starts")
    kinds = args.replay.split(",")
    if any(k not in ("per", "uniform") for k in kinds):
        fail(f"--replay takes per and/or uniform, not {args.replay}")
    impls, skipped = implementations(args)
    print(f"DQN on CartPole-v1, 4-{args.width}-{args.width}-2, batch {args.batch}, {args.steps} "
          f"steps, {args.runs} alternated rounds, one thread")
    for s in skipped:
        print(f"  skipped: {s}")
    results = {}
    with tempfile.TemporaryDirectory() as workdir:
        for kind in kinds:
            for seed in range(args.runs):
                for label, how, what in impls:
                    r = (run_marl(what, args, kind == "per", seed, workdir) if how == "marl"
                         else run_peer(what, args, kind == "per", seed))
                    results.setdefault(kind, {}).setdefault(label, []).append(r)
    table = {}
    width = max(len(label) for label, _, _ in impls) + 2
    for kind in kinds:
        print(f"\n{'PER' if kind == 'per' else 'uniform'} replay")
        print(f"  {'implementation':<{width}} {'steps/s median':>15} {'min-max':>19} "
              f"{'eval return':>12}")
        medians = {}
        for label, runs in results[kind].items():
            rates = [r["steps_per_s"] for r in runs]
            medians[label] = statistics.median(rates)
            score = statistics.mean(r["eval_return_mean"] for r in runs)
            print(f"  {label:<{width}} {medians[label]:>15,.0f} "
                  f"{min(rates):>9,.0f}-{max(rates):<9,.0f} {score:>12.1f}")
            table.setdefault(kind, {})[label] = {"median_steps_per_s": medians[label],
                                                 "min": min(rates), "max": max(rates),
                                                 "eval_return_mean": score, "runs": runs}
        # The first marl-run is the build under test: its ratio to every other implementation.
        first = impls[0][0]
        for other in medians:
            if other != first:
                print(f"  {first} / {other}: {medians[first] / medians[other]:.2f}x")
    if args.json:
        Path(args.json).write_text(json.dumps({"args": vars(args), "results": table}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Decisions per second of whole VDN runs on the surveillance mission: features and maps over
10 x 10 cells, 2, 4 and 8 vehicles, one thread and two, for one or more marl-run builds.

    bench/team_throughput.py [--marl LABEL=PATH ...] [--configs LABEL=DIR ...]
                             [--set LABEL KEY=VALUE ...] [--steps 2000] [--runs 1]
                             [--agents 2,4,8] [--threads 1,2] [--smoke] [--json FILE]

Each case is configs/uav_area10.yaml (features) or configs/uav_area10_cnn.yaml (maps) with the
team of configs/sweeps/uav_area10*.yaml for n vehicles, cut to --steps decisions (learning from
decision 500, one update per decision, one greedy evaluation episode at the end; the replay
memory holds --steps transitions, all a run makes, so a short run does not pay for zeroing the
30,000 of a whole one). Decisions per
second are --steps over summary.json's wall_time_s, which spans the whole run. Every build runs
each case in turn before the next case, --runs rounds, so a slow spell of the machine falls on
all of them; the table gives the median (min-max), and the ratio of the first build to each
other. --configs gives a build the source tree whose configs it reads (an older build may not
know a newer vehicle file's keys); by default every build reads this tree's. --set gives a build's
runs one more override (the same binary under two labels, one with algorithm.pipeline=true).
--smoke: one short round at n = 2, one thread.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TEAMS = {2: "multirotor,helicopter", 4: "multirotor,helicopter,fixed_wing,multirotor",
         8: "multirotor,helicopter,fixed_wing,multirotor,multirotor,helicopter,fixed_wing,"
            "multirotor"}
KINDS = {"features": "configs/uav_area10.yaml", "maps": "configs/uav_area10_cnn.yaml"}


def fail(message):
    """Bad input: one line, exit 2."""
    print(f"team_throughput: {message}", file=sys.stderr)
    sys.exit(2)


def run(binary, root, config, agents, threads, steps, workdir, tag, extra=()):
    out = os.path.join(workdir, tag)
    # The schedules over the whole cut run: as fractions where the build's config gives them so
    # (an older build's configs give steps, and it knows no fractions).
    if "decay_fraction" in (Path(root) / config).read_text():
        schedules = ["algorithm.epsilon_decay_fraction=1", "optimizer.decay_fraction=1"]
    else:
        schedules = [f"algorithm.epsilon_decay_steps={steps}", f"optimizer.decay_steps={steps}"]
    cmd = [binary, str(Path(root) / config), *extra, f"environment.team={TEAMS[agents]}",
           f"experiment.threads={threads}", f"algorithm.total_steps={steps}",
           f"algorithm.learning_starts={min(500, steps // 2)}", *schedules,
           f"replay.capacity={steps}",
           "evaluation.episodes=1", f"evaluation.every={steps}", "--quiet", "--out", out]
    subprocess.run(cmd, check=True)
    summary = json.loads(Path(out, "summary.json").read_text())
    return steps / float(summary["wall_time_s"])


def ints(text, name):
    try:
        return [int(v) for v in text.split(",")]
    except ValueError:
        fail(f"--{name} takes a comma-separated list of integers, not {text!r}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--marl", action="append", default=[],
                    help="LABEL=PATH of a marl-run (the last = splits)")
    ap.add_argument("--configs", action="append", default=[],
                    help="LABEL=DIR: the source tree whose configs that build reads")
    ap.add_argument("--set", nargs=2, action="append", default=[], metavar=("LABEL", "KEY=VALUE"),
                    help="one more override for that build's runs")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--agents", default="2,4,8")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--kinds", default="features,maps")
    ap.add_argument("--smoke", action="store_true", help="one short round at n = 2, one thread")
    ap.add_argument("--json", help="also write the results here")
    args = ap.parse_args(argv)
    agents, threads = ints(args.agents, "agents"), ints(args.threads, "threads")
    kinds = args.kinds.split(",")
    if args.smoke:
        agents, threads, args.steps, args.runs = [2], [1], 120, 1
    if any(n not in TEAMS for n in agents) or any(t < 1 for t in threads):
        fail("--agents takes sizes among 2, 4, 8 and --threads positive counts")
    if any(k not in KINDS for k in kinds):
        fail(f"--kinds takes features and/or maps, not {args.kinds}")
    if args.steps < 60 or args.runs < 1:
        fail("--steps must be at least 60 and --runs at least 1")
    specs = args.marl or [f"{b}={ROOT / b / 'marl-run'}" for b in ("build/release", "build/test")
                          if (ROOT / b / "marl-run").exists()]
    impls = []
    for spec in specs:
        label, _, path = spec.rpartition("=")
        if not Path(path).exists():
            fail(f"no marl-run at {path}")
        impls.append((label or Path(path).parent.name, path))
    if not impls:
        fail("no marl-run build found; build one or pass --marl PATH")
    roots = {label: ROOT for label, _ in impls}
    for spec in args.configs:
        label, _, path = spec.rpartition("=")
        if label not in roots or not (Path(path) / "configs").is_dir():
            fail(f"--configs {spec}: needs LABEL=DIR with a --marl LABEL and DIR/configs")
        roots[label] = Path(path)
    extras = {label: [] for label, _ in impls}
    for label, override in args.set:
        if label not in extras or "=" not in override:
            fail(f"--set {label} {override}: needs a --marl LABEL and KEY=VALUE")
        extras[label].append(override)
    cases = [(k, n, t) for k in kinds for n in agents for t in threads]
    rates = {label: {c: [] for c in cases} for label, _ in impls}
    with tempfile.TemporaryDirectory() as workdir:
        for r in range(args.runs):
            for case in cases:
                kind, n, t = case
                for i, (label, path) in enumerate(impls):
                    rates[label][case].append(
                        run(path, roots[label], KINDS[kind], n, t, args.steps, workdir,
                            f"{r}-{kind}-{n}-{t}-{i}", extras[label]))
    print(f"VDN on the surveillance mission over 10 x 10 cells, {args.steps} decisions per run, "
          f"{args.runs} round(s): decisions per second, median (min-max)\n")
    header = "| observation | n | threads | " + " | ".join(label for label, _ in impls)
    header += "".join(f" | {impls[0][0]} / {label}" for label, _ in impls[1:]) + " |"
    print(header)
    print("|" + " --- |" * (3 + len(impls) + len(impls) - 1))
    table = []
    for case in cases:
        kind, n, t = case
        meds = [statistics.median(rates[label][case]) for label, _ in impls]
        cells = [f"{statistics.median(rates[label][case]):,.0f} ({min(rates[label][case]):,.0f}-"
                 f"{max(rates[label][case]):,.0f})" for label, _ in impls]
        ratios = [f"{meds[0] / m:.2f}x" for m in meds[1:]]
        print(f"| {kind} | {n} | {t} | " + " | ".join(cells + ratios) + " |")
        table.append({"kind": kind, "agents": n, "threads": t,
                      "decisions_per_s": {label: rates[label][case] for label, _ in impls}})
    if args.json:
        Path(args.json).write_text(json.dumps({"args": vars(args), "results": table}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Run a grid of marl-run configs over seeds, on this machine or on a Slurm cluster.

A sweep file (YAML):

    name: gamma_study            # default: the sweep file's name
    base: ../quickstart.yaml      # relative to the sweep file
    grid:                         # every combination of these dotted keys
      algorithm.gamma: [0.8, 0.95]
    groups:                       # keys that vary together (zipped, not crossed)
      - {environment.slip: [0.1, 0.2], evaluation.episodes: [100, 200]}
    set:                          # fixed overrides of every run, not in the folder names
      algorithm.total_steps: 50000
    seeds: [0, 1, 2]              # or a count: seeds: 3 means 0, 1, 2
    slurm: {partition: debug, time: "00:10:00", cpus_per_task: 1, mem: 1G}

expands into one run folder per combination and seed,
<out>/<key=value,...>/seed=N/ (out defaults to results/sweeps/<name>), and records the expansion
in <out>/sweep.json. Each run's stdout and stderr go to <out>/logs/<combination>/seed=N.out/.err.
--set KEY=VALUE (repeatable) adds to or replaces the file's fixed overrides; since they are not
in the folder names, a sweep folder holds the runs of one set of them only, and another set is
refused there (give it another --out).

    scripts/sweep.py SWEEP.yaml [--out DIR] [--workers N] [--set KEY=VALUE ...]  # local
    scripts/sweep.py SWEEP.yaml --backend slurm [--wait] [--dry-run] [--partition P] ...
    scripts/sweep.py SWEEP.yaml --report [--metric eval_return_mean] [--out DIR]

--report runs nothing: it prints the sweep's results as a Markdown table, one row per
combination (its seeds' values of the summary.json metric, their mean and 95% Student t
interval, and how many seeds have not finished), and writes the same as <out>/report.md and
<out>/report.csv.

A finished run (summary.json with status completed, or diverged: the same seed would diverge
again) is skipped, so an interrupted sweep resumes where it stopped; an unfinished run that left a
checkpoint is continued with `marl-run resume` (to the bytes an uninterrupted run writes), any
other unfinished run folder is cleared and run again. Slurm tasks are submitted with --requeue, so
a preempted task goes back in the queue and resumes from its checkpoint. A failed run is reported and the others carry on; a diverged run is a result
(its curve up to the divergence is kept) and is listed; the exit status is 1 if any run failed, 2
for a bad sweep file.
"""

import argparse
import itertools
import json
import os
import shlex
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import runs  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
KNOWN_KEYS = {"name", "base", "grid", "groups", "set", "seeds", "slurm"}
SLURM_KEYS = {"partition", "time", "cpus_per_task", "mem", "extra"}


class SweepError(Exception):
    """A bad sweep file or command line: one message, exit code 2."""


def fail(where, message):
    raise SweepError(f"{where}: error: {message}")


def format_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def load_sweep(path):
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        fail(path, f"cannot read sweep file: {e.strerror}")
    try:
        spec = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else str(path)
        fail(where, f"malformed YAML: {getattr(e, 'problem', e)}")
    if not isinstance(spec, dict):
        fail(path, "a sweep file is a mapping with base, grid, groups and seeds")
    for key in spec:
        if key not in KNOWN_KEYS:
            fail(path, f"unknown key '{key}'; valid keys are {', '.join(sorted(KNOWN_KEYS))}")
    if "base" not in spec:
        fail(path, "missing required key 'base' (the config every run starts from)")
    base = (path.parent / str(spec["base"])).resolve()
    if not base.is_file():
        fail(path, f"base: config '{spec['base']}' does not exist (looked for {base})")
    grid = spec.get("grid") or {}
    if not isinstance(grid, dict):
        fail(path, "grid: expected a mapping of dotted keys to lists of values")
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            fail(path, f"grid.{key}: expected a non-empty list of values")
    groups = spec.get("groups") or []
    if not isinstance(groups, list):
        fail(path, "groups: expected a list of mappings of keys that vary together")
    for i, group in enumerate(groups):
        if not isinstance(group, dict) or not group:
            fail(path, f"groups[{i}]: expected a mapping of dotted keys to lists of values")
        lengths = {len(v) if isinstance(v, list) else -1 for v in group.values()}
        if len(lengths) != 1 or -1 in lengths:
            fail(path, f"groups[{i}]: every key needs a list, all of the same length")
    seeds = spec.get("seeds", [0])
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        if seeds < 1:
            fail(path, "seeds: a count must be at least 1")
        seeds = list(range(seeds))
    if not isinstance(seeds, list) or not all(isinstance(s, int) and s >= 0 for s in seeds):
        fail(path, "seeds: expected a count or a list of non-negative integers")
    fixed = spec.get("set") or {}
    if not isinstance(fixed, dict):
        fail(path, "set: expected a mapping of dotted keys to single values")
    for key, value in fixed.items():
        if isinstance(value, (list, dict)) or value is None:
            fail(path, f"set.{key}: expected a single value (a key with several goes in grid)")
    keys = list(grid) + [k for g in groups for k in g]
    if len(keys) != len(set(keys)):
        fail(path, "a key appears more than once in grid and groups")
    for key in keys + list(fixed):
        if key in fixed and key in keys:
            fail(path, f"set.{key}: the key is also a grid or groups axis")
        if key.split(".")[-1] == "seed" or key == "experiment.seed":
            fail(path, f"{key}: seeds are given by 'seeds', never as a grid key")
    slurm = spec.get("slurm") or {}
    if not isinstance(slurm, dict):
        fail(path, "slurm: expected a mapping")
    for key in slurm:
        if key not in SLURM_KEYS:
            fail(path, f"slurm: unknown key '{key}'; valid keys are {', '.join(sorted(SLURM_KEYS))}")
    return {
        "name": str(spec.get("name") or path.stem),
        "base": str(base),
        "grid": grid,
        "groups": groups,
        "set": {str(k): format_value(v) for k, v in fixed.items()},
        "seeds": seeds,
        "slurm": slurm,
    }


def expand(sweep):
    """Every combination: a list of (label, overrides) in a stable order."""
    axes = [[[(key, v)] for v in values] for key, values in sweep["grid"].items()]
    for group in sweep["groups"]:
        keys = list(group)
        axes.append([[(k, group[k][i]) for k in keys] for i in range(len(group[keys[0]]))])
    combinations = []
    for choice in itertools.product(*axes) if axes else [()]:
        pairs = [pair for part in choice for pair in part]
        label = ",".join(f"{k}={format_value(v)}" for k, v in pairs) or "base"
        combinations.append((label, [f"{k}={format_value(v)}" for k, v in pairs]))
    return combinations


def fixed_overrides(sweep):
    return [f"{k}={v}" for k, v in sweep["set"].items()]


def plan_runs(sweep, out):
    runs = []
    for label, overrides in expand(sweep):
        if len(label.encode()) > 255:
            fail("sweep file", f"the run folder of combination {label[:80]}... would be named "
                 f"by {len(label.encode())} bytes, and the filesystem allows 255: move the keys "
                 "that do not vary to 'set', or give shorter values")
        overrides = fixed_overrides(sweep) + overrides
        for seed in sweep["seeds"]:
            run_dir = out / label / f"seed={seed}"
            logs = out / "logs" / label
            runs.append({
                "combination": label,
                "seed": seed,
                "overrides": overrides,
                "dir": str(run_dir),
                "stdout": str(logs / f"seed={seed}.out"),
                "stderr": str(logs / f"seed={seed}.err"),
            })
    return runs


def command(run, sweep, marl_run):
    return ([marl_run, sweep["base"]] + run["overrides"] +
            ["--seed", str(run["seed"]), "--out", run["dir"], "--quiet"])


def finished(run):
    return runs.finished(run["dir"])


def diverged(run):
    return runs.finished(run["dir"]) and not runs.completed(run["dir"])


def resumable(run):
    """Whether an unfinished run left a checkpoint (marl-run resume then continues it to the
    bytes an uninterrupted run writes)."""
    run_dir = Path(run["dir"])
    return (not (run_dir / "summary.json").exists() and
            any((run_dir / name).is_file()
                for name in ("checkpoint.bin", "checkpoint.prev.bin", "checkpoint.new")))


def resume_command(run, marl_run):
    return [marl_run, "resume", run["dir"], "--quiet"]


def prepare(run):
    """Clear an unfinished run folder that has no checkpoint, so that marl-run starts it afresh."""
    run_dir = Path(run["dir"])
    Path(run["stdout"]).parent.mkdir(parents=True, exist_ok=True)
    if resumable(run):
        return
    if run_dir.exists():
        shutil.rmtree(run_dir)
    run_dir.parent.mkdir(parents=True, exist_ok=True)
    Path(run["stdout"]).parent.mkdir(parents=True, exist_ok=True)


def check_fixed_overrides(sweep, out):
    """A sweep folder's finished runs are skipped by folder name, which the fixed overrides are
    not part of: runs of other fixed overrides there would pass for this sweep's."""
    try:
        before = json.loads((out / "sweep.json").read_text())["sweep"].get("set", {})
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return
    if before != sweep["set"]:
        def show(fixed):
            return ", ".join(f"{k}={v}" for k, v in fixed.items()) or "none"
        fail("command line", f"{out} holds runs with the fixed overrides {show(before)}, not "
             f"{show(sweep['set'])}: give these another --out")


def write_expansion(sweep, out, runs):
    out.mkdir(parents=True, exist_ok=True)
    record = {"sweep": sweep, "runs": runs}
    tmp = out / "sweep.json.tmp"
    tmp.write_text(json.dumps(record, indent=2) + "\n")
    tmp.replace(out / "sweep.json")


def run_local(sweep, runs, marl_run, workers, quiet):
    todo = [r for r in runs if not finished(r)]
    skipped = len(runs) - len(todo)
    lock = threading.Lock()
    done, failed = [0], []
    start = time.monotonic()
    last_line = [0.0]

    def report(final=False):
        if quiet:
            return
        now = time.monotonic()
        # Off a terminal: a plain line every few seconds, not one per run.
        if not sys.stdout.isatty() and not final and now - last_line[0] < 5 and done[0]:
            return
        last_line[0] = now
        elapsed = now - start
        line = (f"sweep: {done[0]}/{len(todo)} runs done, {len(failed)} failed, "
                f"{skipped} already finished, {elapsed:.0f} s")
        if sys.stdout.isatty():
            print("\r" + line, end="", flush=True)
        else:
            print(line, flush=True)

    def one(run):
        resume = resumable(run)
        prepare(run)
        argv = resume_command(run, marl_run) if resume else command(run, sweep, marl_run)
        with open(run["stdout"], "a" if resume else "w") as out, \
                open(run["stderr"], "a" if resume else "w") as err:
            rc = subprocess.call(argv, stdout=out, stderr=err, stdin=subprocess.DEVNULL)
        with lock:
            done[0] += 1
            if not finished(run):
                failed.append((run, rc))
            report()

    report()
    with ThreadPoolExecutor(max_workers=workers) as pool:
        list(pool.map(one, todo))
    report(final=True)
    if not quiet and sys.stdout.isatty():
        print()
    for run in todo:
        if diverged(run):
            print(f"sweep: diverged: {run['combination']} seed={run['seed']} "
                  f"(log {run['stderr']})", file=sys.stderr)
    for run, rc in failed:
        message = Path(run["stderr"]).read_text().strip().splitlines()
        print(f"sweep: FAILED (exit {rc}): {run['combination']} seed={run['seed']}: "
              f"{message[-1] if message else 'no message'} (log {run['stderr']})",
              file=sys.stderr)
    return 1 if failed else 0


def slurm_script(sweep, out, runs, marl_run, options):
    lines = "\n".join(shlex.join(command(r, sweep, marl_run)) + " > " + shlex.quote(r["stdout"]) +
                      " 2> " + shlex.quote(r["stderr"]) for r in runs)
    marl_run_quoted = shlex.quote(marl_run)
    resources = []
    for key, flag in (("partition", "--partition"), ("time", "--time"),
                      ("cpus_per_task", "--cpus-per-task"), ("mem", "--mem")):
        value = options.get(key)
        if value not in (None, ""):
            resources.append(f"#SBATCH {flag}={value}")
    for extra in options.get("extra") or []:
        resources.append(f"#SBATCH {extra}")
    header = "\n".join([
        "#!/bin/bash",
        f"#SBATCH --job-name={sweep['name']}",
        f"#SBATCH --array=0-{len(runs) - 1}",
        f"#SBATCH --output={out}/logs/slurm-%A_%a.out",
        # A preempted task goes back in the queue, and resumes from its checkpoint.
        "#SBATCH --requeue",
    ] + resources)
    return f"""{header}
# One array task per run of sweep '{sweep['name']}' ({len(runs)} runs); task i runs line i + 1.
set -u
commands=$(cat <<'MARL_RUNS'
{lines}
MARL_RUNS
)
line=$(printf '%s\\n' "$commands" | sed -n "$((SLURM_ARRAY_TASK_ID + 1))p")
run_dir=$(printf '%s\\n' "$line" | sed -E 's/.* --out ([^ ]+) --quiet.*/\\1/')
if [ -f "$run_dir/summary.json" ] && grep -qE '"status": "(completed|diverged)"' "$run_dir/summary.json"; then
  exit 0
fi
if [ ! -f "$run_dir/summary.json" ]; then
  for checkpoint in checkpoint.new checkpoint.bin checkpoint.prev.bin; do
    if [ -f "$run_dir/$checkpoint" ]; then
      # Killed or preempted after a checkpoint: continue it, to the same bytes.
      out_log=$(printf '%s\\n' "$line" | sed -E 's/.* > ([^ ]+) 2> ([^ ]+)$/\\1/')
      err_log=$(printf '%s\\n' "$line" | sed -E 's/.* > ([^ ]+) 2> ([^ ]+)$/\\2/')
      exec {marl_run_quoted} resume "$run_dir" --quiet >> "$out_log" 2>> "$err_log"
    fi
  done
fi
rm -rf "$run_dir"
mkdir -p "$(dirname "$run_dir")"
eval "$line"
"""


def run_slurm(sweep, out, runs, marl_run, options, dry_run, wait, quiet):
    todo = [r for r in runs if not finished(r)]
    if not todo:
        print("sweep: every run has already finished")
        return 0
    for run in todo:
        Path(run["stdout"]).parent.mkdir(parents=True, exist_ok=True)
    script = slurm_script(sweep, out, todo, marl_run, options)
    if dry_run:
        print(script, end="")
        return 0
    path = out / "sweep.sbatch"
    path.write_text(script)
    result = subprocess.run(["sbatch", "--parsable", str(path)], capture_output=True, text=True)
    if result.returncode != 0:
        print(f"sweep: sbatch failed: {result.stderr.strip()}", file=sys.stderr)
        return 1
    job = result.stdout.strip().split(";")[0]
    print(f"sweep: submitted job array {job} with {len(todo)} runs ({path})")
    if not wait:
        return 0
    while True:
        queue = subprocess.run(["squeue", "-h", "-j", job], capture_output=True, text=True)
        if queue.returncode != 0 or not queue.stdout.strip():
            break
        if not quiet:
            print(f"sweep: {len(queue.stdout.strip().splitlines())} tasks of job {job} queued or "
                  "running", flush=True)
        time.sleep(2)
    failed = [r for r in todo if not finished(r)]
    for run in failed:
        print(f"sweep: FAILED: {run['combination']} seed={run['seed']} (log {run['stderr']})",
              file=sys.stderr)
    print(f"sweep: job {job} done, {len(todo) - len(failed)}/{len(todo)} runs completed")
    return 1 if failed else 0


def report(sweep, out, runs_planned, metric):
    """The seed-by-combination table of a sweep's finished runs (Markdown and CSV)."""
    import csv
    import math
    import plot  # noqa: E402 (matplotlib is loaded only for a report)
    rows = []
    for label, _ in expand(sweep):
        values, missing = [], 0
        for run in runs_planned:
            if run["combination"] != label:
                continue
            value = None
            if finished(run):
                value = runs.summary(run["dir"]).get("metrics", {}).get(metric)
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                values.append((run["seed"], float(value)))
            else:
                missing += 1
        mean, low, high = plot.interval([v for _, v in values], "t")
        rows.append((label, values, mean, low, high, missing))
    md = [f"| combination | seeds | per seed ({metric}) | mean [95% t] | missing |",
          "| --- | --- | --- | --- | --- |"]
    with open(out / "report.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["combination", "seeds", "per_seed", "mean", "low", "high", "missing"])
        for label, values, mean, low, high, missing in rows:
            per_seed = ", ".join(f"{seed}: {v:.6g}" for seed, v in values)
            writer.writerow([label, len(values), per_seed, mean, low, high, missing])
            shown = plot.fmt(mean, low, high) if values else "n/a"
            md.append(f"| {label} | {len(values)} | {per_seed} | {shown} | {missing} |")
    text = "\n".join(md) + "\n"
    (out / "report.md").write_text(text)
    print(text, end="")
    return 0 if all(not math.isnan(r[2]) for r in rows) else 1


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep", help="sweep file (YAML)")
    parser.add_argument("--out", help="sweep folder (default results/sweeps/<name>)")
    parser.add_argument("--backend", choices=["local", "slurm"], default="local")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="parallel runs for the local backend (default: cores)")
    parser.add_argument("--marl-run", default=os.environ.get("MARL_RUN"),
                        help="the marl-run binary (default $MARL_RUN or build/release/marl-run)")
    parser.add_argument("--dry-run", action="store_true",
                        help="print what would run (local: each run's command; slurm: the batch "
                        "script) and start nothing")
    parser.add_argument("--wait", action="store_true", help="slurm: wait for the job and report")
    parser.add_argument("--quiet", action="store_true")
    parser.add_argument("--report", action="store_true",
                        help="run nothing: tabulate the finished runs' --metric per combination")
    parser.add_argument("--metric", default="eval_return_mean",
                        help="--report: the summary.json metric (default eval_return_mean)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a fixed override of every run (repeatable; replaces the file's)")
    for key in sorted(SLURM_KEYS - {"extra"}):
        parser.add_argument("--" + key.replace("_", "-"), dest=key, help=f"slurm {key}")
    args = parser.parse_args(argv)
    try:
        sweep = load_sweep(args.sweep)
        varied = set(sweep["grid"]) | {k for g in sweep["groups"] for k in g}
        for item in args.set:
            key, eq, value = item.partition("=")
            if not eq or not key or not value:
                fail("command line", f"--set {item}: expected KEY=VALUE")
            if key in varied:
                fail("command line", f"--set {key}: the key is a grid or groups axis of the sweep")
            if key.split(".")[-1] == "seed":
                fail("command line", f"--set {key}: seeds are given by the sweep's 'seeds'")
            sweep["set"][key] = value
        if args.workers < 1:
            fail("command line", "--workers must be at least 1")
        marl_run = Path(args.marl_run or ROOT / "build/release/marl-run").resolve()
        if not marl_run.is_file():
            fail("command line", f"marl-run binary not found at {marl_run} (build it with "
                 "scripts/quickstart.sh or pass --marl-run)")
    except SweepError as e:
        print(e, file=sys.stderr)
        return 2
    out = Path(args.out or ROOT / "results/sweeps" / sweep["name"]).resolve()
    try:
        check_fixed_overrides(sweep, out)
    except SweepError as e:
        print(e, file=sys.stderr)
        return 2
    try:
        planned = plan_runs(sweep, out)
    except SweepError as e:
        print(e, file=sys.stderr)
        return 2
    if args.report:
        if not (out / "sweep.json").is_file():
            print(f"command line: error: {out} holds no sweep (no sweep.json); run the sweep "
                  "first, or give its --out", file=sys.stderr)
            return 2
        return report(sweep, out, planned, args.metric)
    runs = planned
    if args.dry_run and args.backend == "local":
        # What would run, one command a line, and nothing written or started.
        for run in runs:
            if not finished(run):
                print(shlex.join(command(run, sweep, str(marl_run))))
        return 0
    write_expansion(sweep, out, runs)
    if args.backend == "local":
        return run_local(sweep, runs, str(marl_run), args.workers, args.quiet)
    options = dict(sweep["slurm"])
    for key in SLURM_KEYS - {"extra"}:
        if getattr(args, key):
            options[key] = getattr(args, key)
    return run_slurm(sweep, out, runs, str(marl_run), options, args.dry_run, args.wait,
                     args.quiet)


if __name__ == "__main__":
    sys.exit(main())

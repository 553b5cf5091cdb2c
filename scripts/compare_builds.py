#!/usr/bin/python3
"""Runs every shipped config (and the learners' variants the configs do not ship: iql, qmix,
copies of the environment, checkpoints written along the way) with shortened budgets on two
marl-run binaries and compares what the runs leave byte for byte: curves.csv, the model files,
values.csv, policy.txt and config.resolved.yaml. For a refactor that must not change a result.

  scripts/compare_builds.py OLD_MARL_RUN NEW_MARL_RUN [--only SUBSTRING] [--keep DIR]
                            [--new-key NAME ...]

--new-key NAME: a key the new build adds (with its default, which must not change a run): its
lines in the new resolved config are passed over.

Prints one line per run that differs and closes with "compared N runs; differences: D"; exits 1
when D > 0, 2 when a run fails on either binary.
"""

import argparse
import filecmp
import pathlib
import shutil
import subprocess
import sys
import tempfile

import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent

# The overrides that make each kind of run short (keys the algorithm has, nothing else).
STEP = ["algorithm.total_steps=600", "evaluation.every=200"]
REPLAY = STEP + ["algorithm.learning_starts=100"]
SHORT = {
    "value_iteration": ["algorithm.max_iterations=30"],
    "factored_value_iteration": ["algorithm.max_iterations=3"],
    "tbvi": ["algorithm.max_trajectories=40"],
    "nfq": ["algorithm.iterations=3"],
    "dqn": REPLAY,
    "iql": REPLAY,
    "vdn": REPLAY,
    "qmix": REPLAY,
    "cw_qmix": REPLAY,
    "ow_qmix": REPLAY,
    "drqn": REPLAY,
    "policy_gradient": STEP + ["algorithm.rollout_steps=32"],
    "baseline": [],
}
# What a run leaves that must not change (the summary holds wall-clock times).
COMPARED = ("curves.csv", "values.csv", "policy.txt", "config.resolved.yaml")


def cases():
    """(name, config, overrides) for every shipped config and the variants."""
    out = []
    for config in sorted((ROOT / "configs").glob("*.yaml")):
        doc = yaml.safe_load(config.read_text())
        if not isinstance(doc, dict) or "algorithm" not in doc:
            continue
        algorithm = doc["algorithm"]["type"]
        environment = doc["environment"]["type"]
        overrides = ["evaluation.episodes=3"] + SHORT[algorithm]
        if environment == "uav_team":
            overrides.append("environment.max_decisions=12")
        out.append((config.stem, config, overrides))
        # Variants: every team mixing, copies of the environment, checkpoints on the way.
        if config.stem == "team_rendezvous":
            for mixing in ("iql", "qmix"):
                out.append((f"{config.stem}_{mixing}", config, overrides + [f"algorithm.type={mixing}"]))
        if config.stem in ("dqn_gridworld", "team_rendezvous", "pg_rendezvous", "nfq_gridworld"):
            out.append((f"{config.stem}_copies", config,
                        overrides + ["algorithm.envs=3", "algorithm.env_threads=2"]))
        # (A checkpoint of a map learner's replay is hundreds of megabytes: not every 7 steps.)
        if algorithm != "baseline" and "cnn" not in config.stem:
            out.append((f"{config.stem}_checkpoints", config,
                        overrides + ["experiment.checkpoint_every=7"]))
    return out


def run(binary, config, overrides, out):
    command = [binary, str(config), *overrides, "--quiet", "--out", str(out)]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"compare_builds: {' '.join(command)} exited {done.returncode}: "
                 f"{done.stderr.strip()[-500:]}")


def same(a, b, new_keys=()):
    """Whether two run files hold the same bytes; a resolved config's first line names the
    binary that resolved it, so it is left out, and so are the new build's lines of `new_keys`."""
    if not (a.exists() and b.exists()):
        return False
    if a.name == "config.resolved.yaml":
        def lines(p, drop):
            kept = p.read_text().split("\n")[1:]
            return [l for l in kept if l.strip().split(":", 1)[0] not in drop]
        return lines(a, ()) == lines(b, set(new_keys))
    return filecmp.cmp(a, b, shallow=False)


def compared_files(run_dir):
    names = {p.name for p in run_dir.iterdir() if p.name in COMPARED or p.suffix == ".bin"}
    return names - {"checkpoint.bin", "checkpoint.prev.bin"}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--only", default="", help="only the cases whose name contains this")
    parser.add_argument("--keep", help="keep the run folders here")
    parser.add_argument("--new-key", action="append", default=[],
                        help="a key the new build adds: its resolved-config lines are passed over")
    args = parser.parse_args()
    work = pathlib.Path(args.keep or tempfile.mkdtemp(prefix="compare-builds-"))
    work.mkdir(parents=True, exist_ok=True)
    compared = differences = 0
    for name, config, overrides in cases():
        if args.only not in name:
            continue
        old, new = work / name / "old", work / name / "new"
        for d in (old, new):
            shutil.rmtree(d, ignore_errors=True)
        run(args.old, config, overrides, old)
        run(args.new, config, overrides, new)
        names = compared_files(old) | compared_files(new)
        differing = sorted(n for n in names if not same(old / n, new / n, args.new_key))
        compared += 1
        if differing:
            differences += 1
            print(f"{name}: {', '.join(differing)} differ", flush=True)
    if not args.keep:
        shutil.rmtree(work)
    print(f"compared {compared} runs; differences: {differences}")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Convergence regression: run small configs, compare with committed golden results.

    scripts/regress.py [--cases tests/regression] [--update] [--override KEY=VALUE ...]

Each case in tests/regression/*.yaml names a config, overrides, seeds and rules:

    name: vi_gridworld
    config: ../../configs/quickstart.yaml
    overrides: [evaluation.episodes=100]
    seeds: [0, 1, 2]
    convergence: {key: iterations, max_ratio: 1.25}  # mean over seeds <= 1.25 x golden
    final: {key: eval_return_mean, band: 0.02}      # |mean over seeds - golden| <= band

The convergence rule is optional (a fixed policy has no convergence, only a final value).

Its golden file (<name>.golden.json beside it) holds the golden means and the mean curve. A run
that does not converge (summary metric converged false, or no convergence value) fails the
convergence rule. Prints a table of what moved and exits 1 on any regression; --update re-blesses
the goldens after an intended change. --override applies to every case (to check that a broken
setting is caught).
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import runs  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def run_case(case, path, marl_run, extra, workdir):
    config = (path.parent / case["config"]).resolve()
    results = []
    for seed in case.get("seeds", [0]):
        out = Path(workdir) / f"{case['name']}-seed{seed}"
        cmd = [marl_run, str(config)] + list(case.get("overrides", [])) + list(extra) + [
            "--seed", str(seed), "--out", str(out), "--quiet"]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise SystemExit(f"regress: {case['name']} seed {seed} failed (exit "
                             f"{proc.returncode}): {proc.stderr.strip()}")
        results.append((runs.metrics(out), runs.column(out, case["final"]["key"])))
    return results


def summarise(case, results):
    ckey = case["convergence"]["key"] if "convergence" in case else None
    fkey = case["final"]["key"]
    conv = []
    for metrics, _ in results if ckey else []:
        value = metrics.get(ckey)
        ok = metrics.get("converged", True) is not False and isinstance(value, (int, float))
        conv.append(float(value) if ok else math.nan)
    finals = [float(m.get(fkey, math.nan)) for m, _ in results]
    length = max(len(c) for _, c in results)
    curve = []
    for i in range(length):
        vals = [c[min(i, len(c) - 1)] for _, c in results if c]
        curve.append(sum(vals) / len(vals))
    mean = lambda xs: sum(xs) / len(xs) if xs else math.nan  # noqa: E731
    return {"convergence": mean(conv) if ckey else None, "final": mean(finals), "not_converged":
            sum(1 for c in conv if math.isnan(c)), "seeds": len(results), "curve": curve}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", default=str(ROOT / "tests/regression"))
    parser.add_argument("--update", action="store_true", help="re-bless the goldens")
    parser.add_argument("--override", action="append", default=[], help="KEY=VALUE for all cases")
    parser.add_argument("--only", action="append", default=[], help="run only this case (repeatable)")
    parser.add_argument("--marl-run", default=os.environ.get("MARL_RUN",
                                                             str(ROOT / "build/release/marl-run")))
    args = parser.parse_args(argv)
    paths = sorted(Path(args.cases).glob("*.yaml"))
    if args.only:
        paths = [p for p in paths if p.stem in args.only]
    if not paths:
        raise SystemExit(f"regress: error: no cases in {args.cases}")
    rows, regressions = [], 0
    with tempfile.TemporaryDirectory() as workdir:
        for path in paths:
            case = yaml.safe_load(path.read_text())
            now = summarise(case, run_case(case, path, args.marl_run, args.override, workdir))
            golden_path = path.with_name(case["name"] + ".golden.json")
            if args.update:
                golden_path.write_text(json.dumps(now, indent=1) + "\n")
                shown = now["convergence"] if "convergence" in case else now["final"]
                rows.append((case["name"], "updated", "", f"{shown:.6g}", "", "ok"))
                continue
            if not golden_path.is_file():
                raise SystemExit(f"regress: error: {golden_path} is missing; run with --update")
            golden = json.loads(golden_path.read_text())
            if "convergence" not in case:
                band = case["final"]["band"]
                ok = abs(now["final"] - golden["final"]) <= band
                rows.append((case["name"], case["final"]["key"], f"{golden['final']:.6g}",
                             f"{now['final']:.6g}", f"+- {band:g}", "ok" if ok else "REGRESSION"))
                regressions += not ok
                continue
            ratio = case["convergence"]["max_ratio"]
            limit = golden["convergence"] * ratio
            ok = now["not_converged"] == 0 and now["convergence"] <= limit
            rows.append((case["name"], case["convergence"]["key"], f"{golden['convergence']:.6g}",
                         f"{now['convergence']:.6g}" + (f" ({now['not_converged']} of "
                                                        f"{now['seeds']} not converged)"
                                                        if now["not_converged"] else ""),
                         f"<= {limit:.6g}", "ok" if ok else "REGRESSION"))
            regressions += not ok
            band = case["final"]["band"]
            ok = abs(now["final"] - golden["final"]) <= band
            rows.append((case["name"], case["final"]["key"], f"{golden['final']:.6g}",
                         f"{now['final']:.6g}", f"+- {band:g}", "ok" if ok else "REGRESSION"))
            regressions += not ok
    widths = [max(len(str(r[i])) for r in rows + [("case", "metric", "golden", "now", "limit",
                                                   "status")]) for i in range(6)]
    for r in [("case", "metric", "golden", "now", "limit", "status")] + rows:
        print("  ".join(str(v).ljust(w) for v, w in zip(r, widths)))
    if args.update:
        print(f"regress: updated {len(paths)} goldens")
        return 0
    print(f"regress: {len(rows) - regressions} passed, {regressions} failed")
    return 1 if regressions else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Plot learning curves over seeds, with confidence intervals, and tabulate the results.

    scripts/plot.py RUN_OR_SWEEP_DIR ... [--curve curves|train] [--x iteration]
                    [--y eval_return_mean]
                    [--group-by algorithm.gamma,environment.slip] [--pool] [--ci bootstrap|t]
                    [--reference LABEL=VALUE | LABEL=RUN_OR_SWEEP_DIR ...]
                    [--smooth K] [--out plots/name] [--convergence-key steps_to_convergence]

Every folder below the given paths that holds a summary.json and a curves.csv is a run. Runs are
grouped by the values of the chosen dotted config keys (read from config.resolved.yaml; the seed
is never a group key, so each group's runs are its seeds); without --group-by, by every key whose
value differs between the runs (the experiment section's aside). A group whose runs differ in a
key it is not grouped by (two algorithms in one curve) is refused unless --pool says to average
over them. For each group the mean over seeds is drawn with a shaded 95% interval: Student t
(mean +- t_{0.975, n-1} s / sqrt(n)) or a percentile bootstrap over seeds (2000 resamples, fixed
random seed), named in the legend; a group of three seeds or fewer, where an interval says
little, also shows each seed's curve. Curves of different runs are put on the union of their x
values by linear interpolation, never beyond a run's own range. --x wall_time uses the seconds
in curves_wall.csv.

--curve train draws the training statistics of train.csv instead (x: step by default; any of
its columns, and wall_time_s or steps_per_second from train_wall.csv).

--reference draws a horizontal line: a value, or the mean final --y of the runs in a folder (the
scripted patrol's or the random policy's sweep); where every run's summary.json holds the same
optimal_value and --y is policy_value, the line V* is drawn unasked.

Writes OUT.png, OUT.pdf and a summary table OUT.md and OUT.csv: per group the number of seeds,
each seed's final value, the final value of --y and the convergence key from summary.json (mean
and 95% interval), with runs that did not converge counted and shown, not dropped; the
references follow as rows of their own.
"""

import argparse
import csv
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import runs as runs_lib  # noqa: E402

# Two-sided 95% Student t quantiles t_{0.975, df}, df = 1..30.
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def t975(df):
    if df < 1:
        return math.nan
    if df <= 30:
        return T975[df - 1]
    # Cornish-Fisher expansion around the normal quantile; within 1e-3 for df > 30.
    z = 1.959964
    return z + (z ** 3 + z) / (4 * df) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * df ** 2)


def interval(values, method, rng_seed=0):
    """Mean and 95% interval (low, high) of the values; NaN bounds for fewer than two."""
    values = np.asarray([v for v in values if np.isfinite(v)], dtype=float)
    n = len(values)
    if n == 0:
        return math.nan, math.nan, math.nan
    mean = float(values.mean())
    if n < 2:
        return mean, math.nan, math.nan
    if method == "t":
        half = t975(n - 1) * float(values.std(ddof=1)) / math.sqrt(n)
        return mean, mean - half, mean + half
    rng = np.random.default_rng(rng_seed)
    means = values[rng.integers(0, n, size=(2000, n))].mean(axis=1)
    return mean, float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def find_runs(paths):
    for path in paths:
        if not Path(path).exists():
            raise SystemExit(f"plot: error: {path} does not exist")
    runs = runs_lib.find(paths)
    if not runs:
        raise SystemExit("plot: error: no run folders (summary.json and curves.csv) found")
    return runs


config_value = runs_lib.config_value


def read_curve(run, x, y, name="curves"):
    """The (x, y) points of NAME.csv of a run, a column of NAME_wall.csv (wall_time_s,
    steps_per_second; wall_time for wall_time_s) taken row by row where NAME.csv lacks it."""
    if not (Path(run) / f"{name}.csv").is_file():
        raise SystemExit(f"plot: error: {run} has no {name}.csv"
                         + (" (only the step learners write one, with experiment.train_log_every "
                            "above 0)" if name == "train" else ""))
    rows = runs_lib.curve_rows(run, name)
    if not rows:
        return np.array([]), np.array([])
    wall = None

    def values(key):
        nonlocal wall
        key = "wall_time_s" if key == "wall_time" else key
        if key in rows[0]:
            return np.array([float(r[key]) for r in rows])
        if wall is None:
            wall = (runs_lib.wall_rows(run, name)
                    if (Path(run) / f"{name}_wall.csv").is_file() else [])
        if wall and key in wall[0]:
            return np.array([float(r[key]) for r in wall[:len(rows)]])
        columns = list(rows[0]) + [c for c in (wall[0] if wall else []) if c != "row"]
        raise SystemExit(f"plot: error: {run}/{name}.csv has no column '{key}'; it has "
                         f"{', '.join(columns)}")

    ys = values(y)
    xs = values(x)
    keep = np.isfinite(ys) & np.isfinite(xs)
    return xs[keep], ys[keep]


def smooth(values, k):
    if k <= 1 or len(values) == 0:
        return values
    kernel = np.ones(k)
    sums = np.convolve(values, kernel)[: len(values)]
    counts = np.convolve(np.ones(len(values)), kernel)[: len(values)]
    return sums / counts  # trailing mean over up to k points


def flat(node, prefix=""):
    """A resolved config as {dotted key: value}, the experiment section left out (its name,
    seed, threads and checkpoints do not change what a run learns)."""
    out = {}
    for key, value in (node or {}).items():
        path = f"{prefix}{key}"
        if path == "experiment":
            continue
        if isinstance(value, dict):
            out.update(flat(value, path + "."))
        else:
            out[path] = repr(value)
    return out


def varying_keys(configs):
    """The dotted keys whose values are not the same in every one of the configs."""
    keys = set().union(*(c.keys() for c in configs)) if configs else set()
    return sorted(k for k in keys if len({c.get(k) for c in configs}) > 1)


def group_runs(runs, keys, pool=False):
    """{label: runs}. Without keys, the runs are grouped by every key that varies among them; a
    group whose runs still differ is refused unless pool."""
    configs = {run: flat(runs_lib.config(run)) for run in runs}
    if not keys:
        keys = varying_keys(list(configs.values()))
    groups = {}
    for run in runs:
        config = runs_lib.config(run)
        label = ", ".join(f"{k}={config_value(config, k)}" for k in keys) or "all runs"
        groups.setdefault(label, []).append(run)
    if not pool:
        for label, members in groups.items():
            differ = varying_keys([configs[r] for r in members])
            if differ:
                raise SystemExit(
                    f"plot: error: the group '{label}' would average runs that differ in "
                    f"{', '.join(differ[:6])}{' ...' if len(differ) > 6 else ''}: add them to "
                    "--group-by, or pass --pool to average over them")
    return groups


def reference_value(spec, y, name="curves"):
    """(label, value) of a --reference LABEL=VALUE or LABEL=DIR (the mean final y of its runs)."""
    label, eq, what = spec.partition("=")
    if not eq or not label or not what:
        raise SystemExit(f"plot: error: --reference {spec}: expected LABEL=VALUE or LABEL=DIR")
    try:
        return label, float(what)
    except ValueError:
        pass
    if not Path(what).exists():
        raise SystemExit(f"plot: error: --reference {spec}: {what} is neither a number nor a "
                         "folder")
    finals = []
    for run in find_runs([what]):
        if not (run / f"{name}.csv").is_file():
            continue
        rows = runs_lib.curve_rows(run, name)
        if rows and y in rows[0]:
            values = [float(r[y]) for r in rows if math.isfinite(float(r[y]))]
            if values:
                finals.append(values[-1])
    if not finals:
        raise SystemExit(f"plot: error: --reference {spec}: no run there has a value of '{y}'")
    return label, float(np.mean(finals))


def judged(summary):
    """Whether the run had a reference to converge to (runs without one, such as the UAV
    missions and the scripted baselines, write no "converged")."""
    return isinstance(summary.get("metrics", {}).get("converged"), bool)


def convergence(summary, key):
    """The run's convergence value, or None when it did not converge or had nothing to judge."""
    metrics = summary.get("metrics", {})
    if metrics.get("converged") is not True:
        return None
    value = metrics.get(key)
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def fmt(mean, low, high):
    if not math.isfinite(mean):
        return "n/a"
    if not math.isfinite(low):
        return f"{mean:.6g}"
    return f"{mean:.6g} [{low:.6g}, {high:.6g}]"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("paths", nargs="+", help="run folders or sweep folders")
    parser.add_argument("--curve", choices=["curves", "train"], default="curves",
                        help="curves.csv (the evaluations) or train.csv (training statistics)")
    parser.add_argument("--x", default=None,
                        help="x column, or wall_time (default: iteration; step for train)")
    parser.add_argument("--y", default=None,
                        help="y column (default: eval_return_mean; episode_return_mean for "
                             "train)")
    parser.add_argument("--group-by", default="",
                        help="comma-separated dotted config keys (default: every key that varies)")
    parser.add_argument("--pool", action="store_true",
                        help="average a group's runs even where they differ in other keys")
    parser.add_argument("--reference", action="append", default=[], metavar="LABEL=VALUE|DIR",
                        help="a horizontal reference line: a value, or the mean final value of "
                             "the runs in a folder (repeatable)")
    parser.add_argument("--ci", choices=["bootstrap", "t"], default="t")
    parser.add_argument("--smooth", type=int, default=1, help="trailing moving-average window")
    parser.add_argument("--convergence-key", default="steps_to_convergence")
    parser.add_argument("--out", default="plot", help="output path without extension")
    parser.add_argument("--title", default="")
    parser.add_argument("--label-metric", default="",
                        help="name each group by this summary.json metric of its first run "
                             "(for group keys with long values, such as network.layers)")
    args = parser.parse_args(argv)
    train = args.curve == "train"
    args.x = args.x or ("step" if train else "iteration")
    args.y = args.y or ("episode_return_mean" if train else "eval_return_mean")
    keys = [k for k in args.group_by.split(",") if k]
    for k in keys:
        if k == "seed" or k.endswith(".seed"):
            raise SystemExit("plot: error: the seed is never a group key; seeds are what a "
                             "group averages over")
    if args.smooth < 1:
        raise SystemExit("plot: error: --smooth must be at least 1")
    references = [reference_value(spec, args.y, args.curve) for spec in args.reference]
    found = find_runs(args.paths)
    groups = group_runs(found, keys, args.pool)
    optima = {runs_lib.metrics(run).get("optimal_value") for run in found}
    if args.y == "policy_value" and len(optima) == 1 and isinstance(next(iter(optima)), float):
        references.append(("V*", next(iter(optima))))

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ci_name = "95% CI, Student t" if args.ci == "t" else "95% CI, bootstrap"
    table = []
    for label, runs in sorted(groups.items()):
        curves = [read_curve(run, args.x, args.y, args.curve) for run in runs]
        grid = np.unique(np.concatenate([xs for xs, _ in curves]))
        stacked = np.full((len(curves), len(grid)), np.nan)
        for i, (xs, ys) in enumerate(curves):
            if len(xs) == 0:
                continue
            ys = smooth(ys, args.smooth)
            inside = (grid >= xs.min()) & (grid <= xs.max())
            stacked[i, inside] = np.interp(grid[inside], xs, ys)
        stats = [interval(stacked[:, j], args.ci) for j in range(len(grid))]
        mean = np.array([s[0] for s in stats])
        low = np.array([s[1] for s in stats])
        high = np.array([s[2] for s in stats])
        shown = label
        if args.label_metric:
            metrics = runs_lib.metrics(runs[0])
            shown = f"{args.label_metric}={metrics.get(args.label_metric, '?')}"
        line, = ax.plot(grid, mean, label=f"{shown} (n={len(runs)})")
        ax.fill_between(grid, low, high, color=line.get_color(), alpha=0.25, linewidth=0)
        if len(runs) <= 3:  # an interval of two or three seeds says little: show each
            for xs, ys in curves:
                ax.plot(xs, smooth(ys, args.smooth), color=line.get_color(), linewidth=0.6,
                        alpha=0.6)

        finals = [ys[-1] if len(ys) else math.nan for _, ys in curves]
        summaries = [runs_lib.summary(run) for run in runs]
        conv = [convergence(s, args.convergence_key) for s in summaries]
        converged = [c for c in conv if c is not None]
        table.append({
            "group": label,
            "seeds": len(runs),
            "per_seed": finals,
            "final": interval(finals, args.ci),
            "convergence": interval(converged, args.ci),
            "converged": len(converged),
            "judged": sum(judged(s) for s in summaries),
        })
    for k, (name, value) in enumerate(references):
        ax.axhline(value, color="0.3", linestyle=("--", ":", "-.")[k % 3], linewidth=1,
                   label=f"{name} = {value:.6g}")
    ax.set_xlabel(args.x)
    ax.set_ylabel(args.y + (f" (smoothed over {args.smooth})" if args.smooth > 1 else ""))
    ax.set_title(args.title or f"{args.y}: mean over seeds, shaded {ci_name}")
    ax.legend(title=ci_name, fontsize="small")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out.with_suffix(".png"), dpi=120)
    # No creation date, so the same runs give the same bytes.
    fig.savefig(out.with_suffix(".pdf"), metadata={"CreationDate": None})

    ck = args.convergence_key
    md = [f"| group | seeds | per seed | final {args.y} (mean [95% CI]) | {ck} (mean [95% CI]) | "
          "not converged |",
          "| --- | --- | --- | --- | --- | --- |"]
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["group", "seeds", "per_seed", "final_mean", "final_low", "final_high",
                         f"{ck}_mean", f"{ck}_low", f"{ck}_high", "converged", "not_converged"])
        for row in table:
            fm, fl, fh = row["final"]
            cm, cl, chi = row["convergence"]
            # Runs with no reference are neither converged nor not: counted out of the judged.
            missing = row["judged"] - row["converged"]
            per_seed = " ".join(f"{v:.6g}" for v in row["per_seed"])
            writer.writerow([row["group"], row["seeds"], per_seed, fm, fl, fh, cm, cl, chi,
                             row["converged"] if row["judged"] else "",
                             missing if row["judged"] else ""])
            verdict = f"{missing} of {row['judged']}" if row["judged"] else "no reference"
            md.append(f"| {row['group']} | {row['seeds']} | {per_seed.replace(' ', ', ')} | "
                      f"{fmt(fm, fl, fh)} | {fmt(cm, cl, chi)} | {verdict} |")
        for name, value in references:
            writer.writerow([f"reference: {name}", "", "", value, "", "", "", "", "", "", ""])
            md.append(f"| reference: {name} | | | {value:.6g} | | |")
    out.with_suffix(".md").write_text("\n".join(md) + f"\n\nIntervals: {ci_name} over seeds.\n")
    print(f"plot: wrote {out.with_suffix('.png')}, .pdf, .md and .csv for {len(groups)} groups")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except SystemExit as e:
        if isinstance(e.code, str):  # bad input, said in one line: exit 2, as marl-run does
            print(e.code, file=sys.stderr)
            sys.exit(2)
        raise

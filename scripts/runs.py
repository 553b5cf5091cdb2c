"""Run folders as marl-run writes them, read in one place for every script.

A run folder holds config.resolved.yaml, curves.csv (curves.csv.partial while it runs),
curves_wall.csv and summary.json; a step learner's also train.csv and train_wall.csv (training
statistics on a step timer, their times and steps per second). plot.py, sweep.py, regress.py and reproduce.py read runs only
through these functions.
"""

import csv
import json
from pathlib import Path

import yaml


def summary(run_dir):
    """summary.json of a run as a dict."""
    return json.loads((Path(run_dir) / "summary.json").read_text())


def metrics(run_dir):
    """The final metrics of a run (summary.json's "metrics")."""
    return summary(run_dir).get("metrics", {})


def completed(run_dir):
    """Whether the run finished: its summary.json says "completed" (not failed, not absent)."""
    try:
        return summary(run_dir).get("status") == "completed"
    except (OSError, ValueError):
        return False


def finished(run_dir):
    """Whether the run has its result: completed, or diverged (stopped at its first non-finite
    value, which the same seed repeats, so running it again would only repeat that)."""
    try:
        return summary(run_dir).get("status") in ("completed", "diverged")
    except (OSError, ValueError):
        return False


def config(run_dir):
    """The resolved config the run ran with, as nested dicts."""
    return yaml.safe_load((Path(run_dir) / "config.resolved.yaml").read_text())


def config_value(config_dict, dotted):
    """The value at a dotted key path ("algorithm.batch_size"), or None when absent."""
    node = config_dict
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def curve_rows(run_dir, name="curves"):
    """NAME.csv (curves.csv, or train.csv) as a list of dicts of strings, one per row."""
    with open(Path(run_dir) / f"{name}.csv") as f:
        return list(csv.DictReader(f))


def wall_rows(run_dir, name="curves"):
    """NAME_wall.csv as a list of dicts of strings: each row's index, wall_time_s and (train)
    steps_per_second."""
    with open(Path(run_dir) / f"{name}_wall.csv") as f:
        return list(csv.DictReader(f))


def wall_times(run_dir, name="curves"):
    """The wall-clock time of each row of NAME.csv (NAME_wall.csv), in seconds."""
    return [float(r["wall_time_s"]) for r in wall_rows(run_dir, name)]


def column(run_dir, key, skip_missing=True):
    """One column of curves.csv as floats; rows with nan or no value are left out unless
    skip_missing is False (they are then nan)."""
    values = []
    for row in curve_rows(run_dir):
        text = row.get(key, "")
        if text in ("nan", ""):
            if not skip_missing:
                values.append(float("nan"))
            continue
        values.append(float(text))
    return values


def find(paths):
    """Every run folder (summary.json and curves.csv) at or below the given paths, in order."""
    runs = []
    for path in paths:
        path = Path(path)
        candidates = [path] + sorted(p.parent for p in path.rglob("summary.json"))
        for run in dict.fromkeys(candidates):
            if (run / "summary.json").is_file() and (run / "curves.csv").is_file():
                runs.append(run)
    return runs


def load(run_dir):
    """Everything of a run at once: dir, summary, metrics, curve rows and config."""
    run_dir = Path(run_dir)
    s = summary(run_dir)
    return {"dir": run_dir, "summary": s, "metrics": s.get("metrics", {}),
            "rows": curve_rows(run_dir), "config": config(run_dir)}

"""Shared helpers for the script tests (run under /usr/bin/python3)."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MARL_RUN = os.environ.get("MARL_RUN", str(ROOT / "build/test/marl-run"))


def run_script(name, *args, env=None):
    full_env = dict(os.environ, MARL_RUN=MARL_RUN, **(env or {}))
    return subprocess.run([sys.executable, str(ROOT / "scripts" / name), *map(str, args)],
                          capture_output=True, text=True, env=full_env)


def make_run(folder, config, curve_rows, columns, metrics):
    """A synthetic run folder like marl-run writes."""
    folder.mkdir(parents=True)
    (folder / "config.resolved.yaml").write_text(config)
    lines = [",".join(columns)] + [",".join(str(v) for v in row) for row in curve_rows]
    (folder / "curves.csv").write_text("\n".join(lines) + "\n")
    (folder / "summary.json").write_text(json.dumps({"status": "completed", "metrics": metrics}))

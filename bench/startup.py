#!/usr/bin/python3
"""Start-up time of marl-run: what every run of a sweep pays before it computes anything.

    bench/startup.py [--marl build/release/marl-run] [--baseline OTHER/marl-run] [--runs 30]

Times, alternated and as medians over --runs, `marl-run --version`, `marl-run --help`, and a
whole run that renders nothing (value iteration on the 4x3 GridWorld, a few milliseconds of work),
against /bin/true in the same script (the cost of starting any process here). Prints the shared
libraries each binary loads at start-up (ldd). --baseline times another marl-run the same way,
for a before/after ratio.
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

TINY = f"""experiment: {{name: startup, seed: 0}}
environment: {{type: gridworld, map: {ROOT / 'configs/maps/4x3.txt'}}}
algorithm: {{type: value_iteration, gamma: 0.99}}
evaluation: {{episodes: 1}}
"""


def fail(message):
    """Bad input: one line, exit 2."""
    print(f"startup: {message}", file=sys.stderr)
    sys.exit(2)


def libraries(binary):
    out = subprocess.run(["ldd", binary], capture_output=True, text=True, check=True).stdout
    return len([line for line in out.splitlines() if line.strip()])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--marl", default=str(ROOT / "build/release/marl-run"))
    ap.add_argument("--baseline", help="another marl-run to compare with")
    ap.add_argument("--runs", type=int, default=30)
    args = ap.parse_args(argv)
    binaries = {"marl-run": args.marl}
    if args.baseline:
        binaries["baseline"] = args.baseline
    for b in binaries.values():
        if not Path(b).exists():
            fail(f"no marl-run at {b}")
    with tempfile.TemporaryDirectory() as tmp:
        config = Path(tmp) / "tiny.yaml"
        config.write_text(TINY)
        cases = {"/bin/true": ["/bin/true"]}
        for label, b in binaries.items():
            cases[f"{label} --version"] = [b, "--version"]
            cases[f"{label} --help"] = [b, "--help"]
            cases[f"{label} tiny run"] = [b, str(config), "--quiet", "--out", f"{tmp}/{label}"]
        times = {k: [] for k in cases}
        for i in range(args.runs):
            for label, cmd in cases.items():
                if len(cmd) > 2 and cmd[-2] == "--out":
                    cmd = cmd[:-1] + [f"{cmd[-1]}-{i}"]
                start = time.perf_counter()
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
                times[label].append(time.perf_counter() - start)
    print(f"start-up, median of {args.runs} alternated runs (ms; min-max)")
    for label, t in times.items():
        print(f"  {label:<28} {1000 * statistics.median(t):7.1f}   "
              f"{1000 * min(t):6.1f}-{1000 * max(t):.1f}")
    for label, b in binaries.items():
        print(f"  {label}: {libraries(b)} shared libraries at start-up ({b})")
    if args.baseline:
        for case in ("--version", "tiny run"):
            new = statistics.median(times[f"marl-run {case}"])
            old = statistics.median(times[f"baseline {case}"])
            print(f"  baseline / marl-run, {case}: {old / new:.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())

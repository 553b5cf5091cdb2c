#!/usr/bin/python3
"""One VDN update of configs/uav_area10_cnn.yaml's network: marl-run's builds against PyTorch.

    bench/compare_cnn.py [--agents 2,4,8] [--runs 3] [--bench LABEL=PATH ...] [--no-torch]
                         [--libtorch PATH] [--smoke] [--json FILE]

marl-run's update is bench_team's BM_VdnCnnUpdate (the team learner's update() on 32 team
transitions of the surveillance mission with 5 x 12 x 12 maps); PyTorch's is
bench/peers/cnn_update_torch.py, the same layers, batch, double-DQN targets, Huber loss and
Adam on one thread; libtorch's is bench/peers/cnn_update_libtorch.cpp, the same in C++ (built
with -DMARL_BUILD_PEERS=ON; found in build/peers or build/release unless --libtorch names it). Each round times every implementation once per team size, in turn, so a
slow spell of the machine falls on all of them; the table gives the median milliseconds per
update over the rounds, the first build's speed-up over every other implementation, and the
first build's nominal GFLOP/s: the multiply-adds of three forwards and one backward of the whole
network, as dense arithmetic would do them (the kernels skip the constant agent-index and
energy planes, so they do less), against bench_nn's large Eigen product on the same build (the
core's practical peak). --bench defaults to build/release's and build/test's bench_team;
an older build's binary after the one under test gives a before/after comparison.
--smoke: one round at n = 2 with short timings, to check the whole comparison runs.
"""

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PYTHON = "/usr/bin/python3"
ACTIONS, FILTERS, HIDDEN, BATCH = 6, 16, 64, 32


def fail(message):
    """Bad input: one line, exit 2."""
    print(f"compare_cnn: {message}", file=sys.stderr)
    sys.exit(2)


def nominal_macs(agents):
    """Multiply-adds of one update: online and target forwards of the next observations, the
    online forward of the observations, and its backward (weight gradients of every layer,
    input gradients of every layer but the first)."""
    channels = 5 + agents
    conv1 = FILTERS * channels * 9 * 10 * 10
    conv2 = FILTERS * FILTERS * 9 * 3 * 3
    dense = FILTERS * 3 * 3 * HIDDEN + HIDDEN * ACTIONS
    forward = conv1 + conv2 + dense
    return agents * BATCH * (3 * forward + 2 * forward - conv1)


def run_bench(binary, agents, min_time):
    proc = subprocess.run(
        [binary, f"--benchmark_filter=BM_VdnCnnUpdate/{agents}$", f"--benchmark_min_time={min_time}",
         "--benchmark_format=json"], check=True, capture_output=True, text=True)
    try:
        benchmarks = json.loads(proc.stdout)["benchmarks"]
    except (json.JSONDecodeError, KeyError):  # an older bench_team matches no benchmark
        benchmarks = []
    runs = [b for b in benchmarks if b["run_type"] == "iteration"]
    if not runs:
        fail(f"{binary} has no BM_VdnCnnUpdate/{agents}")
    r = runs[0]
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[r["time_unit"]]
    return r["real_time"] * scale


def run_torch(agents, seconds):
    proc = subprocess.run([PYTHON, str(ROOT / "bench/peers/cnn_update_torch.py"), "--agents",
                           str(agents), "--seconds", str(seconds)],
                          check=True, capture_output=True, text=True)
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    if result["threads"] != 1:
        fail(f"PyTorch ran on {result['threads']} threads, not 1")
    return result["ms_per_update"]


def run_libtorch(binary, agents, seconds):
    proc = subprocess.run([str(binary), "--agents", str(agents), "--seconds", str(seconds)],
                          check=True, capture_output=True, text=True)
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    if result["threads"] != 1:
        fail(f"libtorch ran on {result['threads']} threads, not 1")
    return result["ms_per_update"]


def peak_gflops(bench_team):
    bench_nn = Path(bench_team).with_name("bench_nn")
    if not bench_nn.exists():
        return None
    proc = subprocess.run([str(bench_nn), "--benchmark_filter=BM_EigenGemmPeak",
                           "--benchmark_format=json"], check=True, capture_output=True, text=True)
    return json.loads(proc.stdout)["benchmarks"][0]["GFLOP/s"]


def torch_available():
    return subprocess.run([PYTHON, "-c", "import torch"], capture_output=True).returncode == 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--agents", default="2,4,8")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--bench", action="append", default=[],
                    help="LABEL=PATH of a bench_team (the last = splits)")
    ap.add_argument("--no-torch", action="store_true", help="leave the PyTorch peers out")
    ap.add_argument("--libtorch", help="the cnn_update_libtorch binary")
    ap.add_argument("--smoke", action="store_true", help="one short round at n = 2")
    ap.add_argument("--json", help="also write the results here")
    args = ap.parse_args(argv)
    try:
        team_sizes = [int(a) for a in args.agents.split(",")]
    except ValueError:
        fail(f"--agents takes a comma-separated list of team sizes, not {args.agents!r}")
    if any(n not in (2, 4, 8) for n in team_sizes) or args.runs < 1:
        fail("--agents takes sizes among 2, 4, 8 (bench_team's) and --runs must be >= 1")
    min_time, seconds = 1.0, 3.0
    if args.smoke:
        team_sizes, args.runs, min_time, seconds = [2], 1, 0.05, 0.2
    specs = args.bench or [f"{b}={ROOT / b / 'bench/bench_team'}" for b in
                           ("build/release", "build/test") if (ROOT / b / "bench/bench_team").exists()]
    impls = []
    for spec in specs:
        label, _, path = spec.rpartition("=")
        if not Path(path).exists():
            fail(f"no bench_team at {path}")
        impls.append((f"marl-run {label or Path(path).parent.parent.name}", path))
    if not impls:
        fail("no bench_team found; build one or pass --bench PATH")
    torch = not args.no_torch and torch_available()
    libtorch = Path(args.libtorch) if args.libtorch else next(
        (p for p in (ROOT / b / "bench/cnn_update_libtorch" for b in ("build/peers", "build/release"))
         if p.exists()), None)
    if args.libtorch and not libtorch.exists():
        fail(f"no cnn_update_libtorch at {args.libtorch}")
    libtorch = None if args.no_torch else libtorch
    names = [label for label, _ in impls] + (["PyTorch"] if torch else []) + (
        ["libtorch"] if libtorch else [])
    print(f"One VDN update of the uav_area10_cnn network (32 team transitions, double DQN, "
          f"Adam), {args.runs} alternated rounds, one thread")
    if not torch:
        print("  skipped: PyTorch (" + ("--no-torch" if args.no_torch else
              "python3-torch not installed: scripts/setup-deps.sh --peers") + ")")
    if not libtorch:
        print("  skipped: libtorch (" + ("--no-torch" if args.no_torch else
              "configure with -DMARL_BUILD_PEERS=ON after scripts/setup-deps.sh --peers") + ")")
    times = {name: {n: [] for n in team_sizes} for name in names}
    for _ in range(args.runs):
        for n in team_sizes:
            for label, path in impls:
                times[label][n].append(run_bench(path, n, min_time))
            if torch:
                times["PyTorch"][n].append(run_torch(n, seconds))
            if libtorch:
                times["libtorch"][n].append(run_libtorch(libtorch, n, seconds))
    peak = peak_gflops(impls[0][1])
    first = impls[0][0]
    width = max(len(name) for name in names) + 2
    table = {}
    width = max(width, len(first) + 30)
    print(f"\n  {'ms per update: median (min-max)':<{width}}" +
          "".join(f"{'n = ' + str(n):>24}" for n in team_sizes))
    for name in names:
        cells = ""
        for n in team_sizes:
            t = times[name][n]
            med = statistics.median(t)
            table.setdefault(name, {})[n] = {"median_ms": med, "runs": t}
            cells += f"{med:.3f} ({min(t):.3f}-{max(t):.3f})".rjust(24)
        print(f"  {name:<{width}}{cells}")
    for other in names[1:]:
        ratios = "".join(f"{table[other][n]['median_ms'] / table[first][n]['median_ms']:>23.2f}x"
                         for n in team_sizes)
        print(f"  {'speed-up over ' + other:<{width}}{ratios}")
    gflops = {n: 2 * nominal_macs(n) / (table[first][n]["median_ms"] * 1e-3) * 1e-9
              for n in team_sizes}
    print(f"  {'nominal GFLOP/s of ' + first:<{width}}" +
          "".join(f"{gflops[n]:>24.1f}" for n in team_sizes))
    if peak:
        print(f"  (the same build's large Eigen product: {peak:.1f} GFLOP/s)")
    if args.json:
        Path(args.json).write_text(json.dumps({"args": vars(args), "results": table,
                                               "nominal_gflops": gflops, "peak_gflops": peak},
                                              indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

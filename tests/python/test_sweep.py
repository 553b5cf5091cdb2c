import json
import os
import subprocess
import tempfile
import time
import unittest
from pathlib import Path

from helpers import MARL_RUN, ROOT, run_script
from slurm_cluster import SlurmCluster, available

SWEEP = f"""name: t
base: {ROOT}/configs/quickstart.yaml
grid:
  algorithm.gamma: [0.8, 0.9]
groups:
  - {{environment.slip: [0.1, 0.2], evaluation.episodes: [20, 30]}}
seeds: 2
"""


class SweepTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, text, name="sweep.yaml"):
        path = self.dir / name
        path.write_text(text)
        return path

    def completed(self, out):
        return sorted(str(p.parent.relative_to(out)) for p in out.rglob("summary.json")
                      if json.loads(p.read_text())["status"] == "completed")

    def test_expands_runs_and_resumes(self):
        out = self.dir / "out"
        r = run_script("sweep.py", self.write(SWEEP), "--out", out, "--workers", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        runs = self.completed(out)
        self.assertEqual(len(runs), 2 * 2 * 2)
        self.assertIn("algorithm.gamma=0.8,environment.slip=0.1,evaluation.episodes=20/seed=0",
                      runs)
        self.assertIn("algorithm.gamma=0.9,environment.slip=0.2,evaluation.episodes=30/seed=1",
                      runs)
        record = json.loads((out / "sweep.json").read_text())
        self.assertEqual(len(record["runs"]), 8)
        resolved = (out / "algorithm.gamma=0.9,environment.slip=0.2,evaluation.episodes=30" /
                    "seed=1" / "config.resolved.yaml").read_text()
        self.assertIn("gamma: 0.9\n", resolved)
        self.assertIn("slip: 0.2\n", resolved)
        self.assertIn("seed: 1\n", resolved)
        # A rerun skips everything; an interrupted run (no summary) is redone alone.
        r = run_script("sweep.py", self.write(SWEEP), "--out", out)
        self.assertIn("8 already finished", r.stdout)
        victim = out / runs[0]
        (victim / "summary.json").unlink()
        r = run_script("sweep.py", self.write(SWEEP), "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1/1 runs done, 0 failed, 7 already finished", r.stdout)
        self.assertEqual(len(self.completed(out)), 8)
        # The report: per combination, each seed's metric, their mean and Student t interval
        # (t_{0.975, 1} = 12.706 for two seeds), counted here from the runs' summaries.
        r = run_script("sweep.py", self.write(SWEEP), "--out", out, "--report")
        self.assertEqual(r.returncode, 0, r.stderr)
        label = "algorithm.gamma=0.9,environment.slip=0.2,evaluation.episodes=30"
        values = [json.loads((out / label / f"seed={seed}" / "summary.json").read_text())
                  ["metrics"]["eval_return_mean"] for seed in (0, 1)]
        mean = sum(values) / 2
        half = 12.706 * abs(values[0] - values[1]) / 2 ** 0.5 / 2 ** 0.5
        row = next(line for line in r.stdout.splitlines() if line.startswith(f"| {label} |"))
        self.assertIn(f"| 2 | 0: {values[0]:.6g}, 1: {values[1]:.6g} |", row)
        self.assertIn(f"{mean:.6g} [{mean - half:.6g}, {mean + half:.6g}]", row)
        self.assertEqual((out / "report.md").read_text(), r.stdout)
        self.assertEqual(len((out / "report.csv").read_text().splitlines()), 1 + 4)

    def test_failed_runs_are_reported_and_the_rest_carry_on(self):
        text = SWEEP.replace("[0.8, 0.9]", "[0.8, 2.0]")  # gamma 2 is out of range
        out = self.dir / "out"
        r = run_script("sweep.py", self.write(text), "--out", out)
        self.assertEqual(r.returncode, 1)
        self.assertEqual(len(self.completed(out)), 4)
        self.assertEqual(r.stderr.count("FAILED (exit 2)"), 4)
        self.assertIn("algorithm.gamma: 2.0 is out of range", r.stderr)

    def test_diverged_runs_are_results_and_are_not_rerun(self):
        text = f"""name: d
base: {ROOT}/configs/quickstart.yaml
grid:
  environment.step_reward: [-0.04, 1e308]
  environment.goal_reward: [1, 1e308]
seeds: 1
"""
        out = self.dir / "out"
        r = run_script("sweep.py", self.write(text), "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        # A reward of 1e308 on every step overflows the values (1e308 + 0.9 1e308 is inf); a goal
        # reward of 1e308 alone does not.
        self.assertEqual(r.stderr.count("sweep: diverged: environment.step_reward=1e308,"), 2,
                         r.stderr)
        statuses = sorted(json.loads(p.read_text())["status"] for p in out.rglob("summary.json"))
        self.assertEqual(statuses, ["completed"] * 2 + ["diverged"] * 2)
        r = run_script("sweep.py", self.write(text), "--out", out)
        self.assertIn("4 already finished", r.stdout)

    def test_killed_runs_with_a_checkpoint_are_resumed(self):
        text = f"""name: k
base: {ROOT}/configs/dqn_gridworld.yaml
grid:
  algorithm.total_steps: [20000]
  experiment.checkpoint_every: [2000]
  evaluation.every: [1000]
seeds: 1
"""
        whole, out = self.dir / "whole", self.dir / "out"
        r = run_script("sweep.py", self.write(text), "--out", whole)
        self.assertEqual(r.returncode, 0, r.stderr)
        run = next(whole.rglob("summary.json")).parent
        # The same run, killed with -9 once it has a checkpoint, where the sweep expects it.
        killed = out / run.relative_to(whole)
        killed.parent.mkdir(parents=True)
        proc = subprocess.Popen([MARL_RUN, str(ROOT / "configs/dqn_gridworld.yaml"),
                                 "algorithm.total_steps=20000", "experiment.checkpoint_every=2000",
                                 "evaluation.every=1000", "--seed", "0", "--out", str(killed),
                                 "--quiet"])
        while proc.poll() is None and not (killed / "checkpoint.prev.bin").exists():
            time.sleep(0.002)
        proc.kill()
        proc.wait()
        self.assertFalse((killed / "summary.json").exists(), "the run ended before the kill")
        r = run_script("sweep.py", self.write(text), "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1/1 runs done, 0 failed", r.stdout)
        self.assertEqual((killed / "curves.csv").read_bytes(), (run / "curves.csv").read_bytes())
        self.assertEqual((killed / "model.bin").read_bytes(), (run / "model.bin").read_bytes())

    def test_fixed_overrides_reach_every_run_but_not_the_folder_names(self):
        text = SWEEP.replace("seeds: 2", "seeds: 1") + "set: {evaluation.every: 250, algorithm.max_iterations: 7}\n"
        out = self.dir / "out"
        r = run_script("sweep.py", self.write(text), "--out", out, "--set",
                       "algorithm.max_iterations=9")
        self.assertEqual(r.returncode, 0, r.stderr)
        runs = self.completed(out)
        self.assertIn("algorithm.gamma=0.8,environment.slip=0.1,evaluation.episodes=20/seed=0", runs)
        self.assertEqual(len(runs), 4)
        for run in runs:
            resolved = (out / run / "config.resolved.yaml").read_text()
            self.assertIn("every: 250\n", resolved)
            self.assertIn("max_iterations: 9\n", resolved)  # the command line's, over the file's
        # The same folder with other fixed overrides would pass their runs off as these.
        r = run_script("sweep.py", self.write(text), "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("holds runs with the fixed overrides", r.stderr)
        r = run_script("sweep.py", self.write(text), "--out", out, "--set",
                       "algorithm.max_iterations=9")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("4 already finished", r.stdout)
        for args, message in ((["--set", "algorithm.gamma=0.5"], "is a grid or groups axis"),
                              (["--set", "algorithm.gamma"], "expected KEY=VALUE"),
                              (["--set", "experiment.seed=3"], "seeds are given by")):
            r = run_script("sweep.py", self.write(text), "--out", self.dir / "o2", *args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(message, r.stderr, args)

    def test_bad_sweep_files(self):
        cases = [("grid: {a: [1]}\n", "missing required key 'base'"),
                 (SWEEP + "gird: {}\n", "unknown key 'gird'"),
                 (SWEEP.replace("seeds: 2", "seeds: [-1]"), "seeds: expected"),
                 (SWEEP.replace("algorithm.gamma", "experiment.seed"), "never as a grid key"),
                 ("base: nope.yaml\n", "does not exist"),
                 ("base: [unclosed\n", "malformed YAML"),
                 (SWEEP + "set: {evaluation.every: [1, 2]}\n", "expected a single value"),
                 (SWEEP + "set: {algorithm.gamma: 0.5}\n", "also a grid or groups axis"),
                 (SWEEP.replace("algorithm.gamma: [0.8, 0.9]",
                                "algorithm.gamma: [0.8, 0.9]\n  experiment.name: [" + "n" * 300 + "]"),
                  "the filesystem allows 255")]
        for text, message in cases:
            r = run_script("sweep.py", self.write(text), "--out", self.dir / "o")
            self.assertEqual(r.returncode, 2, text)
            self.assertIn(message, r.stderr, text)

    def test_slurm_dry_run_prints_a_job_array(self):
        r = run_script("sweep.py", self.write(SWEEP + "slurm: {time: '00:05:00', mem: 1G}\n"),
                       "--out", self.dir / "out", "--backend", "slurm", "--dry-run",
                       "--partition", "debug")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("#SBATCH --array=0-7", r.stdout)
        self.assertIn("#SBATCH --partition=debug", r.stdout)
        self.assertIn("#SBATCH --time=00:05:00", r.stdout)
        self.assertIn("#SBATCH --mem=1G", r.stdout)
        self.assertEqual(r.stdout.count("--seed"), 8)
        # The script is text (a sed back-reference once reached it as a control character, and
        # a requeued task's resume then logged to files named ^A and ^B in its working folder),
        # and its resume finds a task's own logs in its command line.
        self.assertEqual([c for c in r.stdout if not (c.isprintable() or c in "\n\t")], [])
        parse = [l.strip() for l in r.stdout.splitlines()
                 if l.strip().startswith(("out_log=", "err_log="))]
        self.assertEqual(len(parse), 2, r.stdout)
        line = "marl-run c.yaml --out runs/a --quiet > logs/a/seed=0.out 2> logs/a/seed=0.err"
        logs = subprocess.run(["bash", "-c", "\n".join(parse + ['echo "$out_log|$err_log"'])],
                              env=dict(os.environ, line=line), capture_output=True, text=True)
        self.assertEqual(logs.stdout.strip(), "logs/a/seed=0.out|logs/a/seed=0.err", logs.stderr)

    def test_local_dry_run_prints_each_runs_command_and_starts_nothing(self):
        out = self.dir / "out"
        r = run_script("sweep.py", self.write(SWEEP), "--out", out, "--dry-run")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = r.stdout.splitlines()
        self.assertEqual(len(lines), 8)
        self.assertTrue(all(" --seed " in line and " --out " in line for line in lines), lines)
        self.assertFalse(out.exists())

    def test_every_shipped_sweep_file_expands(self):
        for sweep in sorted((ROOT / "configs/sweeps").glob("*.yaml")):
            r = run_script("sweep.py", sweep, "--out", self.dir / sweep.stem, "--dry-run")
            self.assertEqual(r.returncode, 0, f"{sweep.name}: {r.stderr}")
            self.assertIn(" --seed ", r.stdout, sweep.name)

    @unittest.skipUnless(available(), "needs root and Debian's slurmctld, slurmd and munge")
    def test_slurm_backend_runs_every_run_on_a_real_cluster(self):
        with SlurmCluster(self.dir / "slurm") as cluster:
            out = self.dir / "out"
            r = run_script("sweep.py", self.write(SWEEP), "--out", out, "--backend", "slurm",
                           "--wait", env=cluster.env)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertIn("8/8 runs completed", r.stdout)
            self.assertEqual(len(self.completed(out)), 8)

    @unittest.skipUnless(available(), "needs root and Debian's slurmctld, slurmd and munge")
    def test_slurm_requeued_runs_resume_from_their_checkpoint(self):
        text = f"""name: q
base: {ROOT}/configs/dqn_gridworld.yaml
grid:
  algorithm.total_steps: [100000]
  experiment.checkpoint_every: [2000]
  evaluation.every: [2000]
seeds: 1
"""
        whole, out = self.dir / "whole", self.dir / "out"
        r = run_script("sweep.py", self.write(text), "--out", whole)
        self.assertEqual(r.returncode, 0, r.stderr)
        run = next(whole.rglob("summary.json")).parent
        requeued = out / run.relative_to(whole)
        with SlurmCluster(self.dir / "slurm") as cluster:
            r = run_script("sweep.py", self.write(text), "--out", out, "--backend", "slurm",
                           env=cluster.env)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            job = r.stdout.split("job array ")[1].split()[0]
            deadline = time.monotonic() + 120
            while not (requeued / "checkpoint.prev.bin").exists():
                self.assertLess(time.monotonic(), deadline, "no checkpoint within 120 s")
                time.sleep(0.005)
            # Preempted: Slurm stops the task and puts it back in the queue. It holds a requeued
            # job back for a while (BeginTime); the test lets it start again at once.
            env = dict(os.environ, **cluster.env)
            subprocess.run(["scontrol", "requeue", job], check=True, env=env)
            deadline = time.monotonic() + 180
            while not (requeued / "summary.json").exists():
                self.assertLess(time.monotonic(), deadline, "the requeued run did not finish")
                state = subprocess.run(["squeue", "-h", "-j", job, "-o", "%T %r"], env=env,
                                       capture_output=True, text=True).stdout.split()
                if state[:2] == ["PENDING", "BeginTime"]:
                    subprocess.run(["scontrol", "update", f"JobId={job}", "StartTime=now"],
                                   env=env, capture_output=True)
                time.sleep(0.1)
            time.sleep(0.5)
        summary = json.loads((requeued / "summary.json").read_text())
        self.assertEqual(summary["status"], "completed")
        self.assertIn("resumed_at", summary)
        self.assertGreater(summary["resumed_at"], 0)
        self.assertEqual((requeued / "curves.csv").read_bytes(), (run / "curves.csv").read_bytes())
        self.assertEqual((requeued / "model.bin").read_bytes(), (run / "model.bin").read_bytes())


if __name__ == "__main__":
    unittest.main()

import csv
import math
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

from helpers import MARL_RUN, ROOT, make_run, run_script

sys.path.insert(0, str(ROOT / "scripts"))
import plot  # noqa: E402

COLUMNS = ["iteration", "eval_return_mean"]


def config(gamma):
    return f"experiment:\n  name: t\n  seed: 0\nalgorithm:\n  type: x\n  gamma: {gamma}\n"


class PlotTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)
        # Group gamma=0.9: final values 1, 2, 3 (mean 2, sample sd 1); one run of gamma=0.5
        # did not converge.
        for seed, final in enumerate([1.0, 2.0, 3.0]):
            make_run(self.dir / "sweep" / "g9" / f"seed={seed}", config(0.9),
                     [(1, 0.0), (2, final / 2), (3, final)], COLUMNS,
                     {"converged": True, "steps_to_convergence": 100 * (seed + 1)})
        for seed, final in enumerate([0.5, 0.7]):
            make_run(self.dir / "sweep" / "g5" / f"seed={seed}", config(0.5),
                     [(1, 0.0), (3, final)], COLUMNS,
                     {"converged": seed == 0, "steps_to_convergence": 50})

    def tearDown(self):
        self.tmp.cleanup()

    def read_table(self, out):
        with open(out.with_suffix(".csv")) as f:
            return {row["group"]: row for row in csv.DictReader(f)}

    def test_student_t_interval_and_non_converged_runs(self):
        out = self.dir / "plots" / "p"
        r = run_script("plot.py", self.dir / "sweep", "--group-by", "algorithm.gamma",
                       "--ci", "t", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        for ext in (".png", ".pdf", ".md", ".csv"):
            self.assertTrue(out.with_suffix(ext).is_file(), ext)
        table = self.read_table(out)
        g9 = table["algorithm.gamma=0.9"]
        self.assertEqual(int(g9["seeds"]), 3)
        # mean 2, half-width t_{0.975,2} * 1 / sqrt(3) = 4.303 / 1.7320508
        half = 4.303 / math.sqrt(3)
        self.assertAlmostEqual(float(g9["final_mean"]), 2.0)
        self.assertAlmostEqual(float(g9["final_low"]), 2.0 - half, places=9)
        self.assertAlmostEqual(float(g9["final_high"]), 2.0 + half, places=9)
        self.assertAlmostEqual(float(g9["steps_to_convergence_mean"]), 200.0)
        g5 = table["algorithm.gamma=0.5"]
        self.assertEqual(int(g5["not_converged"]), 1)
        self.assertEqual(int(g5["converged"]), 1)
        md = out.with_suffix(".md").read_text()
        self.assertIn("| algorithm.gamma=0.5 | 2 |", md)
        self.assertIn("1 of 2 |", md)
        self.assertIn("Student t", md)

    def test_runs_without_a_reference_are_neither_converged_nor_not(self):
        # A scripted baseline or a UAV mission writes no "converged" (there is nothing to judge):
        # its group says so instead of counting it as not converged.
        for seed in range(2):
            make_run(self.dir / "fixed" / f"seed={seed}", config(0.7),
                     [(1, -3.0), (3, -2.0)], COLUMNS, {})
        out = self.dir / "plots" / "fixed"
        r = run_script("plot.py", self.dir / "fixed", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        md = out.with_suffix(".md").read_text()
        self.assertIn("| no reference |", md)
        self.assertNotIn(" of 2 |", md)
        row = self.read_table(out)["all runs"]
        self.assertEqual(row["not_converged"], "")

    def test_bootstrap_interval_is_inside_the_data(self):
        out = self.dir / "b"
        r = run_script("plot.py", self.dir / "sweep" / "g9", "--ci", "bootstrap", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        row = self.read_table(out)["all runs"]
        self.assertAlmostEqual(float(row["final_mean"]), 2.0)
        self.assertGreaterEqual(float(row["final_low"]), 1.0)
        self.assertLessEqual(float(row["final_high"]), 3.0)
        self.assertLess(float(row["final_low"]), 2.0)
        self.assertIn("bootstrap", out.with_suffix(".md").read_text())

    def test_seed_is_never_a_group_key(self):
        r = run_script("plot.py", self.dir / "sweep", "--group-by", "experiment.seed",
                       "--out", self.dir / "x")
        self.assertEqual(r.returncode, 2)
        self.assertIn("the seed is never a group key", r.stderr)

    def test_different_algorithms_are_never_pooled_unasked(self):
        # Two algorithms at the same gamma: grouped by gamma alone they would make one curve.
        for seed, final in enumerate([4.0, 6.0]):
            make_run(self.dir / "other" / f"seed={seed}",
                     config(0.9).replace("type: x", "type: y"), [(1, 0.0), (3, final)],
                     COLUMNS, {})
        paths = (self.dir / "sweep" / "g9", self.dir / "other")
        r = run_script("plot.py", *paths, "--group-by", "algorithm.gamma", "--out", self.dir / "x")
        self.assertEqual(r.returncode, 2)
        self.assertIn("would average runs that differ in algorithm.type", r.stderr)
        r = run_script("plot.py", *paths, "--group-by", "algorithm.gamma", "--pool",
                       "--out", self.dir / "pooled")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(int(self.read_table(self.dir / "pooled")["algorithm.gamma=0.9"]["seeds"]), 5)
        # Without --group-by, every key that varies groups: the two algorithms apart.
        r = run_script("plot.py", *paths, "--out", self.dir / "auto")
        self.assertEqual(r.returncode, 0, r.stderr)
        table = self.read_table(self.dir / "auto")
        self.assertEqual(sorted(table), ["algorithm.type=x", "algorithm.type=y"])
        self.assertEqual(table["algorithm.type=y"]["per_seed"], "4 6")

    def test_reference_lines_from_values_folders_and_the_optimum(self):
        # Final values 1, 2, 3 (the gamma=0.9 runs) as the "patrol"; a number; V* from the runs.
        for seed, final in enumerate([0.2, 0.4]):
            make_run(self.dir / "exact" / f"seed={seed}", config(0.9), [(1, 0.0), (3, final)],
                     ["iteration", "policy_value"], {"optimal_value": 0.5})
        out = self.dir / "ref"
        r = run_script("plot.py", self.dir / "exact", "--y", "policy_value", "--reference",
                       "patrol=0.25", "--reference", f"runs={self.dir / 'exact'}", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        md = out.with_suffix(".md").read_text()
        self.assertIn("| reference: patrol | | | 0.25 |", md)
        self.assertIn("| reference: runs | | | 0.3 |", md)  # the mean of 0.2 and 0.4
        self.assertIn("| reference: V* | | | 0.5 |", md)
        self.assertIn("| all runs | 2 | 0.2, 0.4 |", md)
        r = run_script("plot.py", self.dir / "exact", "--reference", "nothing", "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("expected LABEL=VALUE or LABEL=DIR", r.stderr)

    def test_unknown_column_is_named(self):
        r = run_script("plot.py", self.dir / "sweep", "--y", "loss", "--out", self.dir / "x")
        self.assertEqual(r.returncode, 2)
        self.assertIn("has no column 'loss'", r.stderr)


if __name__ == "__main__":
    unittest.main()


class CurveHelpersTest(unittest.TestCase):
    """The smoothing window and the wall-time axis, on values checked by hand."""

    def test_trailing_mean_over_the_window(self):
        self.assertEqual(list(plot.smooth(np.array([1.0, 3.0, 5.0, 7.0]), 2)), [1.0, 2.0, 4.0, 6.0])
        self.assertEqual(list(plot.smooth(np.array([1.0, 3.0, 5.0]), 1)), [1.0, 3.0, 5.0])

    def test_training_statistics_of_a_real_run(self):
        """--curve train draws train.csv's columns, and train_wall.csv's steps per second."""
        with tempfile.TemporaryDirectory() as tmp:
            run = Path(tmp) / "dqn"
            done = subprocess.run(
                [MARL_RUN, str(ROOT / "configs/dqn_gridworld.yaml"), "algorithm.total_steps=2000",
                 "experiment.train_log_every=500", "--quiet", "--out", str(run)],
                capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            xs, ys = plot.read_curve(run, "step", "loss", "train")
            self.assertEqual(list(xs), [500.0, 1000.0, 1500.0, 2000.0])
            self.assertTrue(all(y >= 0 for y in ys))
            xs, rates = plot.read_curve(run, "step", "steps_per_second", "train")
            self.assertEqual(list(xs), [500.0, 1000.0, 1500.0, 2000.0])
            self.assertTrue(all(r > 0 for r in rates))
            out = Path(tmp) / "p"
            r = run_script("plot.py", str(run), "--curve", "train", "--y", "grad_norm",
                           "--out", str(out))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue(out.with_suffix(".png").is_file())
            r = run_script("plot.py", str(run), "--curve", "train", "--y", "entropy",
                           "--out", str(out))
            self.assertEqual(r.returncode, 2)
            self.assertIn("train.csv has no column 'entropy'; it has step, episodes", r.stderr)
            self.assertIn("steps_per_second", r.stderr)
            (run / "train.csv").unlink()
            r = run_script("plot.py", str(run), "--curve", "train", "--out", str(out))
            self.assertEqual(r.returncode, 2)
            self.assertIn("has no train.csv (only the step learners write one", r.stderr)

    def test_wall_time_axis_reads_curves_wall(self):
        with tempfile.TemporaryDirectory() as tmp:
            run = Path(tmp) / "r"
            make_run(run, config(0.9), [(1, 0.5), (2, 0.75)], COLUMNS, {})
            (run / "curves_wall.csv").write_text("wall_time_s\n0.25\n1.5\n")
            xs, ys = plot.read_curve(run, "wall_time", "eval_return_mean")
            self.assertEqual(list(xs), [0.25, 1.5])
            self.assertEqual(list(ys), [0.5, 0.75])
            r = run_script("plot.py", str(run), "--x", "wall_time", "--smooth", "2",
                           "--out", str(Path(tmp) / "p"))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue((Path(tmp) / "p.png").is_file())

"""The benchmark scripts: start-up (bench/startup.py), threads (bench/threads.py), the peer
comparisons (bench/compare.py, bench/compare_cnn.py), the surveillance learners' throughput
(bench/team_throughput.py) and the physics-step tables (physics_step) run end to end, and
marl-run loads no image or video I/O library at start-up."""

import subprocess
import sys
import unittest

from helpers import MARL_RUN, ROOT


def bench(name, *args):
    return subprocess.run([sys.executable, str(ROOT / "bench" / name), *map(str, args)],
                          capture_output=True, text=True)


class StartUp(unittest.TestCase):
    def test_marl_run_loads_no_image_or_video_io_at_start_up(self):
        out = subprocess.run(["ldd", MARL_RUN], capture_output=True, text=True, check=True).stdout
        self.assertNotIn("libopencv_videoio", out)
        self.assertNotIn("libopencv_imgcodecs", out)
        self.assertNotIn("libav", out)  # FFmpeg, behind videoio
        self.assertLess(len(out.splitlines()), 40, out)

    def test_startup_benchmark_times_every_case(self):
        proc = bench("startup.py", "--marl", MARL_RUN, "--runs", 2)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        for case in ("/bin/true", "marl-run --version", "marl-run --help", "marl-run tiny run",
                     "shared libraries at start-up"):
            self.assertIn(case, proc.stdout)


class Threads(unittest.TestCase):
    def test_threads_benchmark_finds_the_same_bytes_on_both_counts(self):
        proc = bench("threads.py", "--marl", MARL_RUN, "--runs", 1, "--case", "tbvi_network")
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertIn("tbvi_network", proc.stdout)
        self.assertIn("same bytes", proc.stdout)


class PeerComparison(unittest.TestCase):
    def test_smoke_run_times_marl_run_and_every_installed_peer(self):
        proc = bench("compare.py", "--smoke", "--marl", f"test={MARL_RUN}")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        out = proc.stdout
        self.assertIn("PER replay", out)
        self.assertIn("uniform replay", out)
        self.assertIn("marl-run test", out)
        for peer in ("PyTorch", "libtorch C++"):
            # A peer is either compared (a ratio line) or reported as skipped, never silently
            # left out.
            self.assertTrue(f"marl-run test / {peer}:" in out or f"skipped: {peer}" in out, out)

    def test_bad_arguments_are_refused_with_one_line(self):
        proc = bench("compare.py", "--replay", "sometimes")
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("--replay takes per and/or uniform", proc.stderr)


class CnnUpdateComparison(unittest.TestCase):
    def test_smoke_run_times_the_update_and_pytorch_or_says_it_is_skipped(self):
        bench_team = ROOT / "build/test/bench/bench_team"
        proc = bench("compare_cnn.py", "--smoke", "--bench", f"test={bench_team}")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("marl-run test", proc.stdout)
        self.assertIn("nominal GFLOP/s", proc.stdout)
        self.assertTrue("speed-up over PyTorch" in proc.stdout or "skipped: PyTorch" in proc.stdout,
                        proc.stdout)
        self.assertTrue("speed-up over libtorch" in proc.stdout or "skipped: libtorch" in proc.stdout,
                        proc.stdout)

    def test_a_missing_libtorch_peer_is_refused_with_one_line(self):
        proc = bench("compare_cnn.py", "--libtorch", "/nonexistent/cnn_update_libtorch")
        self.assertEqual(proc.returncode, 2)
        self.assertIn("no cnn_update_libtorch at /nonexistent", proc.stderr)

    def test_bad_team_sizes_are_refused_with_one_line(self):
        proc = bench("compare_cnn.py", "--agents", "3")
        self.assertEqual(proc.returncode, 2)
        self.assertIn("--agents takes sizes among 2, 4, 8", proc.stderr)


class TeamThroughput(unittest.TestCase):
    def test_smoke_run_gives_decisions_per_second_of_both_observations(self):
        # The same binary twice, the second pipelined (--set): a column and a ratio each.
        proc = bench("team_throughput.py", "--smoke", "--marl", f"test={MARL_RUN}", "--marl",
                     f"piped={MARL_RUN}", "--set", "piped", "algorithm.pipeline=true")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("| features | 2 | 1 |", proc.stdout)
        self.assertIn("| maps | 2 | 1 |", proc.stdout)
        self.assertIn("| test | piped | test / piped |", proc.stdout)

    def test_an_override_for_no_build_is_refused_with_one_line(self):
        proc = bench("team_throughput.py", "--marl", f"test={MARL_RUN}", "--set", "other",
                     "algorithm.pipeline=true")
        self.assertEqual(proc.returncode, 2)
        self.assertIn("--set other algorithm.pipeline=true: needs a --marl LABEL", proc.stderr)

    def test_bad_kinds_are_refused_with_one_line(self):
        proc = bench("team_throughput.py", "--kinds", "pixels")
        self.assertEqual(proc.returncode, 2)
        self.assertIn("--kinds takes features and/or maps", proc.stderr)


class PhysicsStep(unittest.TestCase):
    def test_tables_cover_every_vehicle_kind_and_the_patrol(self):
        proc = subprocess.run([str(ROOT / "build/test/bench/physics_step"), "--episodes", "1"],
                              capture_output=True, text=True)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        for row in ("| multirotor |", "| helicopter |", "| fixed_wing |", "| 0.0100 s |",
                    "Fixed-wing loiter around its goal"):
            self.assertIn(row, proc.stdout)
        # The loiter holds its 120 m radius at the fixed-wing's own step.
        loiter = next(l for l in proc.stdout.splitlines()
                      if l.startswith("| 0.010 s |") and l.count("|") == 5)
        self.assertLess(abs(float(loiter.split("|")[2].split()[0]) - 120), 2.0, loiter)


if __name__ == "__main__":
    unittest.main()

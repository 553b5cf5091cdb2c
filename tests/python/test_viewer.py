"""The 3-D viewer in a real browser: a short recorded UAV run, `marl-run view`, and headless
Chromium (Debian's chromium and chromium-driver through python3-selenium) checking the page
itself: no console errors, one vehicle object per team member, the vehicles where the trajectory
file has them at a given time, the time slider moving them, and different pictures at the start
and at the end. The screenshots stay in build/test-artifacts/viewer (MARL_ARTIFACTS)."""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import matplotlib.image

from helpers import MARL_RUN, ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import browser  # noqa: E402
import trajectory  # noqa: E402

ARTIFACTS = Path(os.environ.get("MARL_ARTIFACTS", ROOT / "build/test-artifacts")) / "viewer"
TEAM = "multirotor,helicopter,fixed_wing,multirotor"
# Four vehicles of three kinds over links of 150 m, 8 decisions: short, and with links that
# come and go.
OVERRIDES = [f"environment.team={TEAM}", "environment.max_decisions=8",
             "environment.communication=range", "environment.comm_range=150",
             "evaluation.episodes=1", "evaluation.trajectory=true"]


def marl_run(*args, check=True):
    p = subprocess.run([MARL_RUN, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"marl-run {' '.join(map(str, args))}: exit {p.returncode}\n"
                             f"{p.stdout}{p.stderr}")
    return p


class ViewerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = Path(cls.tmp.name)
        cls.patrol, cls.random = d / "patrol", d / "random"
        config = ROOT / "configs/uav_team4_patrol.yaml"
        marl_run(config, *OVERRIDES, "--quiet", "--out", cls.patrol)
        marl_run(config, *OVERRIDES, "algorithm.policy=random", "--quiet", "--out", cls.random)
        cls.file = cls.patrol / "evaluation.trajectory.jsonl"
        cls.trajectory = trajectory.read(cls.file)
        out = marl_run("view", cls.patrol).stdout
        cls.page = cls.patrol / "viewer.html"
        assert f"file://{cls.page}" in out, out
        marl_run("view", cls.patrol, cls.random, "--out", d / "compare.html")
        cls.compare = d / "compare.html"
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        cls.driver = browser.chromium()

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()
        cls.tmp.cleanup()

    def open(self, page):
        browser.open_viewer(self.driver, page)

    def errors(self):
        return browser.console_errors(self.driver)

    def slide_to(self, t):
        browser.slide_to(self.driver, t)

    def positions(self, run=0):
        return self.driver.execute_script(f"return marlViewer.vehiclePositions({run})")

    def test_the_file_reads_back_as_the_run_evaluated_it(self):
        t = self.trajectory
        self.assertEqual(t.header["version"], 1)
        self.assertEqual([v["kind"] for v in t.header["vehicles"]], TEAM.split(","))
        self.assertEqual(len(t.episodes), 1)
        e = t.episodes[0]
        seconds = 8 * t.header["decision_seconds"]
        self.assertEqual(len(e.frames), round(seconds * t.header["rate_hz"]) + 1)
        self.assertAlmostEqual(e.frames[-1][0], seconds)
        self.assertEqual([d["k"] for d in e.decisions], list(range(9)))
        # The episode is the run's one evaluation episode: the same team return.
        summary = (self.patrol / "summary.json").read_text()
        mean = float(summary.split('"eval_return_mean": ')[1].split(",")[0])
        self.assertAlmostEqual(e.team_return(), mean, places=4)
        self.assertAlmostEqual(e.end["team_return"], mean, places=4)
        p = subprocess.run([sys.executable, str(ROOT / "scripts/trajectory.py"), str(self.file)],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("episode 0: 801 frames, 8 decisions, 80.0 s", p.stdout)

    def test_the_page_shows_the_recorded_flight(self):
        self.open(self.page)
        self.assertEqual(self.errors(), [])
        n = len(TEAM.split(","))
        self.assertEqual(self.driver.execute_script("return marlViewer.vehicleCount(0)"), n)
        frames = self.trajectory.episodes[0].frames
        self.driver.save_screenshot(str(ARTIFACTS / "start.png"))
        for k in (0, 137, len(frames) // 2, len(frames) - 1):
            self.slide_to(frames[k][0])
            self.assertEqual(self.driver.execute_script("return marlViewer.time()"), frames[k][0])
            for shown, recorded in zip(self.positions(), self.trajectory.positions(0, k)):
                for a, b in zip(shown, recorded):
                    self.assertAlmostEqual(a, b, places=9, msg=f"frame {k}")
        self.slide_to(frames[0][0])
        start = self.positions()
        self.slide_to(frames[len(frames) // 2][0])
        middle = self.positions()
        for a, b in zip(start, middle):
            self.assertGreater(sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5, 5.0,
                               "the slider moves every vehicle")
        self.slide_to(frames[-1][0])
        end_return = self.driver.execute_script("return marlViewer.teamReturn(0)")
        self.assertAlmostEqual(end_return, self.trajectory.episodes[0].end["team_return"],
                               places=2)
        self.driver.save_screenshot(str(ARTIFACTS / "end.png"))
        a = matplotlib.image.imread(str(ARTIFACTS / "start.png"))
        b = matplotlib.image.imread(str(ARTIFACTS / "end.png"))
        self.assertEqual(a.shape, b.shape)
        changed = (abs(a - b).max(axis=2) > 0.05).mean()
        self.assertGreater(changed, 0.01, "the end looks different from the start")
        self.assertEqual(self.errors(), [])

    def test_a_link_opens_on_its_moment_camera_and_choices(self):
        frames = self.trajectory.episodes[0].frames
        t = frames[len(frames) // 3][0]
        camera = [0.8, 0.6, 900.0, 350.0, 420.0, 10.0]
        link = (f"#t={t:.2f}&episode=0&follow=1&ages=2&camera="
                + ",".join(str(x) for x in camera))
        self.driver.get(self.page.resolve().as_uri() + link)
        from selenium.webdriver.support.ui import WebDriverWait
        WebDriverWait(self.driver, 60).until(
            lambda d: d.execute_script("return !!(window.marlViewer && window.marlViewer.ready)"))
        self.assertEqual(self.errors(), [])
        self.assertAlmostEqual(self.driver.execute_script("return marlViewer.time()"), t, places=2)
        self.assertEqual(self.driver.execute_script(
            "return document.getElementById('follow').value"), "1")
        shown = self.driver.execute_script("return marlViewer.camera(0)")
        for a, b in zip(shown[:3], camera[:3]):
            self.assertAlmostEqual(a, b, places=6)
        # Following vehicle 1, the camera looks at it, not at the link's point.
        for a, b in zip(shown[3:], self.positions()[1]):
            self.assertAlmostEqual(a, b, places=6)
        # The age scale: whose ages, up to the oldest age of the episode.
        scale = self.driver.execute_script("return marlViewer.ageScale()")
        self.assertEqual(scale["title"], "cell age believed by 2")
        oldest = max(max(d["ages"]) for d in self.trajectory.episodes[0].decisions)
        self.assertAlmostEqual(scale["oldest"], max(oldest, self.trajectory.header["decision_seconds"]))
        # Moving the slider writes the moment into the address, which opens on it again.
        later = frames[-1][0]
        self.slide_to(later)
        self.driver.execute_script("return new Promise(r => requestAnimationFrame(() => r()))")
        url = self.driver.current_url
        self.assertIn(f"t={later:.2f}", url)
        self.driver.get("about:blank")
        self.driver.get(url)
        WebDriverWait(self.driver, 60).until(
            lambda d: d.execute_script("return !!(window.marlViewer && window.marlViewer.ready)"))
        self.assertAlmostEqual(self.driver.execute_script("return marlViewer.time()"), later,
                               places=2)
        # Values that are not the page's are passed over without an error.
        self.driver.get("about:blank")
        self.driver.get(self.page.resolve().as_uri() + "#t=abc&follow=99&camera=1,2")
        WebDriverWait(self.driver, 60).until(
            lambda d: d.execute_script("return !!(window.marlViewer && window.marlViewer.ready)"))
        self.assertEqual(self.driver.execute_script("return marlViewer.time()"), 0)
        self.assertEqual(self.driver.execute_script(
            "return document.getElementById('follow').value"), "-1")
        self.assertEqual(self.errors(), [])

    def test_two_runs_play_side_by_side_on_one_clock(self):
        self.open(self.compare)
        self.assertEqual(self.errors(), [])
        self.assertEqual(self.driver.execute_script("return marlViewer.runs.length"), 2)
        for r in (0, 1):
            self.assertEqual(self.driver.execute_script(f"return marlViewer.vehicleCount({r})"), 4)
        self.slide_to(40.0)
        shown = [self.positions(r) for r in (0, 1)]
        self.assertNotEqual(shown[0], shown[1], "the patrol and the random policy fly apart")
        self.driver.save_screenshot(str(ARTIFACTS / "compare.png"))
        self.assertEqual(self.errors(), [])

    def test_a_run_without_a_trajectory_gets_one_recorded(self):
        with tempfile.TemporaryDirectory() as d:
            run = Path(d) / "run"
            marl_run(ROOT / "configs/uav_team_patrol.yaml", "environment.max_decisions=3",
                     "evaluation.episodes=2", "--quiet", "--out", run)
            out = marl_run("view", run).stdout
            self.assertIn("recording one", out)
            t = trajectory.read(run / "eval.trajectory.jsonl")
            self.assertEqual(len(t.episodes), 1, "evaluation.trajectory_episodes")
            self.assertTrue((run / "viewer.html").is_file())

    def test_bad_input_is_refused_with_exit_2(self):
        p = marl_run("view", self.patrol / "nowhere", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("nowhere", p.stderr)
        with tempfile.TemporaryDirectory() as d:
            bad = Path(d) / "run"
            shutil.copytree(self.patrol, bad)
            lines = (bad / "evaluation.trajectory.jsonl").read_text().split("\n")
            lines[0] = lines[0].replace('"version": 1', '"version": 7')
            (bad / "evaluation.trajectory.jsonl").write_text("\n".join(lines))
            # view checks the run as eval does: an edited trajectory is not the run's.
            p = marl_run("view", bad, check=False)
            self.assertEqual(p.returncode, 2)
            self.assertIn("evaluation.trajectory.jsonl: error: changed since the run wrote it",
                          p.stderr)
            with self.assertRaisesRegex(ValueError, r"jsonl:1: version 7"):
                trajectory.read(bad / "evaluation.trajectory.jsonl")
        p = marl_run(ROOT / "configs/quickstart.yaml", "evaluation.trajectory=true", "--quiet",
                     check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("evaluation.trajectory", p.stderr)
        self.assertEqual(len(p.stderr.strip().split("\n")), 1, p.stderr)


if __name__ == "__main__":
    unittest.main()

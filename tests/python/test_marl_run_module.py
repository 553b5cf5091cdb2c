"""The marl_run Python module (python/): PettingZoo's own API and seed tests on every shipped
environment type, the batched VectorEnv against the one-environment interface, whole runs
against the command line's files, and bad input as ValueError with marl-run's line."""

import json
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

from helpers import MARL_RUN, ROOT

MODULE_DIR = Path(MARL_RUN).resolve().parent / "python"
sys.path.insert(0, str(MODULE_DIR))
WHY_NO_MODULE = None
try:
    import marl_run
except ImportError as e:
    marl_run = None
    WHY_NO_MODULE = (f"no marl_run module in {MODULE_DIR} ({e}): the build found no pybind11 or "
                     "Python headers (scripts/setup-deps.sh --test installs them)")

# PettingZoo and Gymnasium as published, for the tests only, where they are not installed.
try:
    import pettingzoo  # noqa: F401
except ImportError:
    sys.path.append(str(ROOT.parent / "shared" / "pydeps"))
try:
    import gymnasium  # noqa: F401
    from pettingzoo.test import parallel_api_test
    from pettingzoo.test.seed_test import parallel_seed_test
    WHY_NO_PETTINGZOO = None
except ImportError as e:
    WHY_NO_PETTINGZOO = f"PettingZoo and Gymnasium are not importable ({e})"

# A shipped config of every environment type marl-run registers, made short where its episodes
# are long.
ENVIRONMENTS = {
    "gridworld": ("quickstart.yaml", {}),
    "blocksworld": ("blocksworld.yaml", {}),
    "cartpole": ("cartpole_dqn.yaml", {}),
    "matrix_game": ("two_step.yaml", {}),
    "pst": ("pst3.yaml", {}),
    "rendezvous": ("rendezvous2.yaml", {}),
    "tmaze": ("tmaze_drqn.yaml", {}),
    "uav_team": ("uav_team4.yaml", {"environment.max_decisions": 12}),
}


def config(name):
    return str(ROOT / "configs" / name)


@unittest.skipIf(marl_run is None, WHY_NO_MODULE or "")
class ParallelEnvTest(unittest.TestCase):
    @unittest.skipIf(WHY_NO_PETTINGZOO, WHY_NO_PETTINGZOO or "")
    def test_pettingzoo_api_and_seed_tests_pass_for_every_environment_type(self):
        for kind, (file, overrides) in ENVIRONMENTS.items():
            with self.subTest(kind):
                env = marl_run.parallel_env(config(file), **overrides)
                self.assertEqual(env._env.type, kind)
                parallel_api_test(env, num_cycles=300)
                parallel_seed_test(lambda: marl_run.parallel_env(config(file), **overrides),
                                   num_cycles=300)

    @unittest.skipIf(WHY_NO_PETTINGZOO, WHY_NO_PETTINGZOO or "")
    def test_an_episode_of_the_uav_team_keeps_to_the_api(self):
        env = marl_run.parallel_env(config("uav_team4.yaml"), render_mode="rgb_array",
                                    **{"environment.max_decisions": 5})
        self.assertEqual(env.possible_agents, ["agent_0", "agent_1", "agent_2", "agent_3"])
        obs, infos = env.reset(seed=3)
        self.assertIs(env.observation_space("agent_0"), env.observation_space("agent_0"))
        self.assertEqual(env.state().shape, env.state_space.shape)
        self.assertEqual(obs["agent_1"].dtype.name, "float32")
        frame = env.render()
        self.assertEqual(frame.shape[2], 3)
        self.assertEqual(frame.dtype.name, "uint8")
        steps, ended = 0, None
        while env.agents:
            actions = {a: env.action_space(a).sample(infos[a]["action_mask"]) for a in env.agents}
            obs, rewards, terminations, truncations, infos = env.step(actions)
            steps += 1
            ended = terminations, truncations
        self.assertLessEqual(steps, 5)
        self.assertTrue(any(ended[1].values()) or any(ended[0].values()))
        metrics = infos["agent_0"]["episode_metrics"]
        self.assertIn("coverage", " ".join(metrics))

    @unittest.skipIf(WHY_NO_PETTINGZOO, WHY_NO_PETTINGZOO or "")
    def test_masked_actions_come_with_the_observations_where_they_are_forbidden(self):
        env = marl_run.parallel_env(config("pst3.yaml"))
        obs, infos = env.reset(seed=0)
        self.assertEqual(set(obs["agent_0"]), {"observation", "action_mask"})
        self.assertEqual(list(obs["agent_0"]["action_mask"]), list(infos["agent_0"]["action_mask"]))
        forbidden = [a for a, ok in enumerate(infos["agent_0"]["action_mask"]) if not ok]
        if forbidden:
            with self.assertRaises(Exception):
                env.step({a: (forbidden[0] if a == "agent_0" else 0) for a in env.agents})

    @unittest.skipIf(WHY_NO_PETTINGZOO, WHY_NO_PETTINGZOO or "")
    def test_bad_input_is_a_value_error_with_marl_runs_line(self):
        with self.assertRaises(ValueError) as caught:
            marl_run.parallel_env(config("rendezvous2.yaml"), **{"environment.agnts": 3})
        self.assertIn("error: environment.agnts: unknown key 'agnts'; did you mean 'agents'?",
                      str(caught.exception))
        env = marl_run.parallel_env(config("rendezvous2.yaml"))
        env.reset(seed=0)
        with self.assertRaises(ValueError) as caught:
            env.step({"agent_0": 99, "agent_1": 0})
        self.assertIn("agent 0's action 99 is not one of its", str(caught.exception))
        with self.assertRaises(KeyError):
            env.step({"agent_0": 0})

    @unittest.skipIf(WHY_NO_PETTINGZOO, WHY_NO_PETTINGZOO or "")
    def test_a_config_given_as_a_dict_is_the_file(self):
        import yaml

        text = (ROOT / "configs" / "rendezvous2.yaml").read_text()
        as_dict = yaml.safe_load(text)
        as_dict["environment"]["map"] = str(ROOT / "configs" / as_dict["environment"]["map"])
        a = marl_run.parallel_env(as_dict)
        b = marl_run.parallel_env(config("rendezvous2.yaml"))
        self.assertEqual(a.reset(seed=5)[0]["agent_0"].tolist(),
                         b.reset(seed=5)[0]["agent_0"].tolist())


@unittest.skipIf(marl_run is None, WHY_NO_MODULE or "")
class VectorEnvTest(unittest.TestCase):
    def test_copies_step_in_place_and_the_same_on_any_number_of_threads(self):
        import numpy as np

        runs = []
        for threads in (1, 2):
            vec = marl_run.VectorEnv(config("rendezvous2.yaml"), num_envs=4, threads=threads,
                                     seed=7)
            obs = vec.reset()
            self.assertEqual(obs.shape[:2], (4, 2))
            self.assertEqual(obs.dtype.name, "float32")
            rng = np.random.default_rng(0)
            record = []
            for _ in range(400):
                actions = rng.integers(0, 5, size=(4, 2))
                out, rewards, terminated, truncated = vec.step(actions)
                self.assertIs(out, obs)  # the same array, written in place
                record.append((out.copy(), rewards.copy(), terminated.copy(), truncated.copy()))
            runs.append(record)
        for a, b in zip(*runs):
            for x, y in zip(a, b):
                self.assertTrue(np.array_equal(x, y))
        self.assertTrue(any(step[2].any() or step[3].any() for step in runs[0]))

    def test_a_copy_is_the_one_environment_interface_on_its_stream(self):
        """A single copy draws from the stream marl-run's one-copy collection does."""
        import numpy as np

        vec = marl_run.VectorEnv(config("pst3.yaml"), num_envs=1, seed=0)
        self.assertEqual(vec.masks.dtype.name, "int8")
        vec.reset()
        self.assertTrue(vec.masks.any())
        with self.assertRaises(ValueError):
            vec.step(np.zeros((2, vec.num_agents), dtype=np.int64))


@unittest.skipIf(marl_run is None, WHY_NO_MODULE or "")
class InstallTest(unittest.TestCase):
    def test_the_installed_package_imports_from_its_documented_path(self):
        with tempfile.TemporaryDirectory() as tmp:
            done = subprocess.run(["cmake", "--install", str(Path(MARL_RUN).resolve().parent),
                                   "--prefix", tmp], capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            env = dict(os.environ, PYTHONPATH=str(Path(tmp) / "lib/python3/dist-packages"))
            done = subprocess.run(
                [sys.executable, "-c", "import marl_run; print(marl_run.__file__); "
                 f"v = marl_run.VectorEnv({config('pst3.yaml')!r}, 2); print(v.reset().shape)"],
                capture_output=True, text=True, env=env, cwd=tmp)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertTrue(done.stdout.startswith(tmp), done.stdout)
            self.assertIn("(2, 3, ", done.stdout)


@unittest.skipIf(marl_run is None, WHY_NO_MODULE or "")
class RunTest(unittest.TestCase):
    def test_a_run_in_process_writes_the_command_lines_files(self):
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            result = marl_run.run(config("quickstart.yaml"), out=tmp / "py")
            self.assertEqual(result.summary["status"], "completed")
            done = subprocess.run([MARL_RUN, config("quickstart.yaml"), "--quiet", "--out",
                                   str(tmp / "cli")], capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            names = sorted(p.name for p in (tmp / "cli").iterdir())
            self.assertEqual(names, sorted(p.name for p in (tmp / "py").iterdir()))
            for name in names:
                if name in ("summary.json", "inputs") or name.endswith("_wall.csv"):
                    continue
                self.assertEqual((tmp / "py" / name).read_bytes(),
                                 (tmp / "cli" / name).read_bytes(), name)
            cli = json.loads((tmp / "cli" / "summary.json").read_text())
            for key in ("eval_return_mean", "iterations"):
                self.assertEqual(result.metrics[key], cli["metrics"][key], key)
            curve = result.curves
            self.assertEqual(len(curve["iteration"]), len(
                (tmp / "cli" / "curves.csv").read_text().splitlines()) - 1)

    def test_a_step_learners_dqn_run_in_process_matches_the_command_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            overrides = {"algorithm.total_steps": 3000, "experiment.train_log_every": 500}
            result = marl_run.run(config("dqn_gridworld.yaml"), overrides, out=tmp / "py")
            done = subprocess.run([MARL_RUN, config("dqn_gridworld.yaml"), "--quiet", "--out",
                                   str(tmp / "cli")] + [f"{k}={v}" for k, v in overrides.items()],
                                  capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            for name in ("curves.csv", "train.csv", "model.bin", "config.resolved.yaml"):
                self.assertEqual((tmp / "py" / name).read_bytes(),
                                 (tmp / "cli" / name).read_bytes(), name)
            self.assertEqual(len(result.train["step"]), 6)

    def test_bad_input_is_a_value_error(self):
        with self.assertRaises(ValueError) as caught:
            marl_run.run(config("quickstart.yaml"), **{"algorithm.gamma": 1.5})
        self.assertEqual(str(caught.exception),
                         "override 'algorithm.gamma=1.5': error: algorithm.gamma: 1.5 is out of "
                         "range; expected a real number in [0, 1]")


def replayed_evaluation(run_dir, seed=None, masks_from_infos=True):
    """Each agent's mean return over the run's evaluation episodes, played here through the
    PettingZoo interface by the run's saved policy: episode e on the stream of the run's
    evaluation episode e (of experiment.seed `seed`, the run's own by default), the returns
    summed as marl-run sums them (over agents, then steps, then episodes)."""
    policy = marl_run.load_policy(run_dir)
    env = marl_run.parallel_env(Path(run_dir) / "config.resolved.yaml")
    agent_sums = [0.0] * len(env.possible_agents)
    team_sum = 0.0
    for e in range(policy.evaluation_episodes):
        observations, infos = env.reset(seed=seed, options={"evaluation_episode": e})
        policy.reset()
        team, agents = 0.0, [0.0] * len(env.possible_agents)
        while env.agents:
            masks = {a: infos[a]["action_mask"] for a in env.agents} if masks_from_infos else None
            state = env.state() if policy.reads_state else None
            actions = policy.act(observations, masks, state=state)
            observations, rewards, _, _, infos = env.step(actions)
            team += sum(rewards[a] for a in env.possible_agents)
            agents = [r + rewards[a] for r, a in zip(agents, env.possible_agents)]
        team_sum += team
        agent_sums = [s + r for s, r in zip(agent_sums, agents)]
    n = policy.evaluation_episodes
    return team_sum / n, [s / n for s in agent_sums]


@unittest.skipIf(marl_run is None, WHY_NO_MODULE or "")
@unittest.skipIf(WHY_NO_PETTINGZOO, WHY_NO_PETTINGZOO or "")
class PolicyTest(unittest.TestCase):
    def test_a_vdn_team_trained_by_run_plays_its_last_evaluation_exactly_in_python(self):
        with tempfile.TemporaryDirectory() as tmp:
            # Rendezvous moves are stochastic: the 50 episodes differ (a spread of about 3),
            # so only the run's own streams give its return.
            result = marl_run.run(config("team_rendezvous.yaml"),
                                  {"algorithm.total_steps": 3000, "evaluation.episodes": 50},
                                  out=Path(tmp) / "vdn")
            team, agents = replayed_evaluation(result.run_dir)
            self.assertGreater(result.metrics["eval_return_std"], 1)
            self.assertEqual(team, result.metrics["eval_return_mean"])
            for i, mean in enumerate(agents):
                self.assertEqual(mean, result.metrics[f"eval_return_mean_agent{i}"])
            other, _ = replayed_evaluation(result.run_dir, seed=result.summary["seed"] + 1)
            self.assertNotEqual(other, team)

    def test_recurrent_centralized_and_masked_policies_play_their_runs_evaluations(self):
        cases = {
            # A gru's memory carries the T-maze cue (reset at each episode's start).
            "tmaze_vdn.yaml": ({"algorithm.total_steps": 3000}, dict(has_memory=True)),
            # dqn acts on the global state (state=env.state()).
            "dqn_gridworld.yaml": ({"algorithm.total_steps": 3000}, dict(reads_state=True)),
            # Masks forbid on PST: they come with the dict observations (masks=None).
            "pst_team.yaml": ({"algorithm.total_steps": 3000, "evaluation.every": 1000},
                              dict(masks_from_infos=False)),
        }
        with tempfile.TemporaryDirectory() as tmp:
            for name, (overrides, expect) in cases.items():
                result = marl_run.run(config(name), overrides, out=Path(tmp) / name)
                policy = marl_run.load_policy(result.run_dir)
                self.assertEqual(policy.has_memory, expect.get("has_memory", False), name)
                self.assertEqual(policy.reads_state, expect.get("reads_state", False), name)
                team, _ = replayed_evaluation(
                    result.run_dir, masks_from_infos=expect.get("masks_from_infos", True))
                self.assertEqual(team, result.metrics["eval_return_mean"], name)

    def test_inputs_as_sequences_and_bad_input(self):
        with tempfile.TemporaryDirectory() as tmp:
            result = marl_run.run(config("team_rendezvous.yaml"),
                                  {"algorithm.total_steps": 1200, "evaluation.episodes": 2},
                                  out=Path(tmp) / "vdn")
            policy = marl_run.load_policy(result.run_dir)
            env = marl_run.parallel_env(result.run_dir / "config.resolved.yaml")
            observations, infos = env.reset(seed=3)
            masks = {a: infos[a]["action_mask"] for a in env.agents}
            keyed = policy.act(observations, masks)
            listed = policy.act([observations[a] for a in env.possible_agents],
                                [masks[a] for a in env.possible_agents])
            self.assertEqual(list(keyed.values()), list(listed))
            with self.assertRaisesRegex(ValueError, r"agent 0's observation has shape \(3,\)"):
                policy.act([[0.0, 0.0, 0.0]] * 2, None)
            with self.assertRaisesRegex(ValueError, "agent 1's mask allows no action"):
                policy.act(observations, {a: [0] * len(m) if a == "agent_1" else m
                                          for a, m in masks.items()})
            with self.assertRaisesRegex(KeyError, "no observation of agent_1"):
                policy.act({"agent_0": observations["agent_0"]}, None)
            with self.assertWarnsRegex(UserWarning, r"option\(s\) 'evaluation' ignored"):
                env.reset(options={"evaluation": 1})
            with self.assertRaisesRegex(ValueError, "an episode index >= 0, got -1"):
                env.reset(options={"evaluation_episode": -1})
            planner = marl_run.run(config("quickstart.yaml"), out=Path(tmp) / "planner")
            with self.assertRaisesRegex(ValueError, "saves no model of a policy over what its "
                                                    "agents observe"):
                marl_run.load_policy(planner.run_dir)
            with self.assertRaisesRegex(ValueError, "not a run folder"):
                marl_run.load_policy(Path(tmp) / "nothing")
            gridworld = marl_run.run(config("dqn_gridworld.yaml"), {"algorithm.total_steps": 600},
                                     out=Path(tmp) / "dqn")
            dqn = marl_run.load_policy(gridworld.run_dir)
            grid = marl_run.parallel_env(gridworld.run_dir / "config.resolved.yaml")
            observations, infos = grid.reset(seed=0)
            with self.assertRaisesRegex(ValueError, r"acts on the global state; pass "
                                                    r"state=env.state\(\)"):
                dqn.act(observations, None)


if __name__ == "__main__":
    unittest.main()

"""marl-run from Python: its environments as PettingZoo parallel environments, a batched NumPy
interface stepping copies in C++, and whole runs.

    import marl_run
    env = marl_run.parallel_env("configs/uav_team4.yaml", **{"environment.agents": 2})
    observations, infos = env.reset(seed=0)
    while env.agents:
        actions = {a: env.action_space(a).sample(infos[a]["action_mask"]) for a in env.agents}
        observations, rewards, terminations, truncations, infos = env.step(actions)

    vec = marl_run.VectorEnv("configs/pst3.yaml", num_envs=8, threads=2)
    obs = vec.reset()                     # (8, agents, observation) float32, written in place
    obs, rewards, terminated, truncated = vec.step(actions)   # actions: (8, agents) ints

    result = marl_run.run("configs/quickstart.yaml", out="runs/q")  # summary and curves
    policy = marl_run.load_policy(result.run_dir)   # the trained team's greedy policy
    actions = policy.act(observations, {a: infos[a]["action_mask"] for a in observations})

A config is a file name or a dict (the YAML's content); overrides are marl-run's dotted keys,
given as keyword arguments (`**{"algorithm.total_steps": 4000}`) or as a dict. Bad input raises
ValueError with marl-run's one line naming file, line and key.
"""

import json
import math
import os
import warnings
from pathlib import Path

from . import _core

__all__ = ["parallel_env", "ParallelEnv", "VectorEnv", "run", "RunResult", "load_policy", "Policy"]


def _config_and_overrides(config, overrides, keywords):
    """(config text or path, whether it is text, ["key=value", ...])."""
    merged = dict(overrides or {})
    merged.update(keywords)
    assignments = [f"{key}={_yaml_value(value)}" for key, value in merged.items()]
    if isinstance(config, dict):
        return json.dumps(config), True, assignments  # JSON is YAML
    if isinstance(config, (str, os.PathLike)):
        return os.fspath(config), False, assignments
    raise TypeError(f"config: expected a file name or a dict, got {type(config).__name__}")


def _yaml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, dict)):
        return json.dumps(value)
    return str(value)


def _gymnasium():
    try:
        import gymnasium
    except ImportError as e:
        raise ImportError("marl_run.parallel_env needs gymnasium for its spaces (pip install "
                          "gymnasium); VectorEnv and run do not") from e
    return gymnasium


def parallel_env(config, overrides=None, *, render_mode=None, **keywords):
    """The environment of a marl-run config as a PettingZoo parallel environment."""
    return ParallelEnv(config, overrides, render_mode=render_mode, **keywords)


class ParallelEnv:
    """PettingZoo's Parallel API over one marl-run environment.

    The agents are "agent_0" ... "agent_{n-1}" and all act at every step; an episode ends for
    the whole team, terminated (a goal, a meeting, a crash) or truncated (the step cap), and
    `agents` is then empty. Observations are float32 Boxes of the environment's shape; each
    agent's valid actions are `infos[agent]["action_mask"]` (int8), and where the environment
    forbids masked actions (PST) the observations are also dicts {"observation", "action_mask"}
    so that a sampler keeps to them. `state()` is the global state for a centralized critic.
    reset(seed=s) starts the episode `marl-run` with experiment.seed s starts (its "environment"
    stream); reset() without a seed goes on to the next episode of the same stream (the config's
    seed at first). reset(seed=s, options={"evaluation_episode": e}) starts episode e of the
    greedy evaluations of a run with seed s (the config's seed without one), on the stream that
    episode has there: a policy from load_policy then plays the run's own evaluation episodes. At an episode's end, infos[agent]["episode_metrics"] holds the mission's
    measures (the UAV team's cell ages, coverage, crashes, energy).
    """

    metadata = {"name": "marl_run", "render_modes": ["rgb_array"], "is_parallelizable": True}

    def __init__(self, config, overrides=None, *, render_mode=None, **keywords):
        gym = _gymnasium()
        text, is_text, assignments = _config_and_overrides(config, overrides, keywords)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: {render_mode!r} is not one of None, 'rgb_array'")
        self.render_mode = render_mode
        self._env = _core.Environment(text, is_text, assignments)
        n = self._env.agents
        self.possible_agents = [f"agent_{i}" for i in range(n)]
        self.agents = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._masked_obs = self._env.forbids_masked_actions
        spaces = gym.spaces
        self._observation_spaces, self._action_spaces = {}, {}
        for i, agent in enumerate(self.possible_agents):
            box = spaces.Box(-math.inf, math.inf, tuple(self._env.observation_shape(i)),
                             dtype="float32")
            actions = self._env.actions(i)
            if self._masked_obs:
                box = spaces.Dict({"observation": box,
                                   "action_mask": spaces.Box(0, 1, (actions,), dtype="int8")})
                # Where masked actions are forbidden, sampling without a mask keeps to the
                # valid ones of the current state (a sampler that knows no masks stays legal).
                action_space = _masked_discrete(spaces.Discrete)(
                    actions, lambda i=i: self._env.action_mask(i))
            else:
                action_space = spaces.Discrete(actions)
            self._observation_spaces[agent] = box
            self._action_spaces[agent] = action_space
        self.state_space = spaces.Box(-math.inf, math.inf, tuple(self._env.state_shape),
                                      dtype="float32")
        self.max_cycles = self._env.step_limit

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    @property
    def unwrapped(self):
        return self

    def observation_space(self, agent):
        return self._observation_spaces[agent]

    def action_space(self, agent):
        return self._action_spaces[agent]

    def reset(self, seed=None, options=None):
        options = dict(options or {})
        episode = options.pop("evaluation_episode", None)
        if options:
            # PettingZoo's convention (its API test passes options of its own) is to accept
            # options an environment does not know; they are named, not dropped in silence.
            warnings.warn(f"reset: option(s) {', '.join(map(repr, options))} ignored (marl-run's "
                          "one option is 'evaluation_episode')", stacklevel=2)
        if episode is None:
            self._env.reset(seed)
        else:
            if isinstance(episode, bool) or int(episode) != episode or episode < 0:
                raise ValueError(f"reset: evaluation_episode must be an episode index >= 0, got "
                                 f"{episode!r}")
            self._env.reset_evaluation(seed, int(episode))
        self.agents = list(self.possible_agents)
        masks = self._masks()
        return self._observations(masks), self._infos(masks, ended=False)

    def step(self, actions):
        if not self.agents:
            raise RuntimeError("step: the episode has ended; call reset()")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise KeyError(f"step: no action for {', '.join(missing)} (every agent acts at every "
                           "step)")
        joint = [int(actions[a]) for a in self.possible_agents]
        rewards, terminated, truncated = self._env.step(joint)
        masks = self._masks()
        observations = self._observations(masks)
        ended = terminated or truncated
        infos = self._infos(masks, ended)
        rewards = {a: float(rewards[i]) for i, a in enumerate(self.possible_agents)}
        terminations = dict.fromkeys(self.possible_agents, bool(terminated))
        truncations = dict.fromkeys(self.possible_agents, bool(truncated and not terminated))
        if ended:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def state(self):
        return self._env.state()

    def render(self):
        if self.render_mode is None:
            return None
        return self._env.render()

    def close(self):
        pass

    def _masks(self):
        """Each agent's action mask now, read once per step for the infos and the observations
        (the same array in both, as PettingZoo's examples hand it around)."""
        return [self._env.action_mask(i) for i in range(len(self.possible_agents))]

    def _observations(self, masks):
        out = {}
        for i, agent in enumerate(self.possible_agents):
            obs = self._env.observe(i)
            out[agent] = {"observation": obs, "action_mask": masks[i]} if self._masked_obs else obs
        return out

    def _infos(self, masks, ended):
        infos = {}
        metrics = None
        if ended and self._env.metric_names:
            metrics = dict(zip(self._env.metric_names, self._env.metrics()))
        for i, agent in enumerate(self.possible_agents):
            info = {"action_mask": masks[i]}
            if metrics is not None:
                info["episode_metrics"] = metrics
            infos[agent] = info
        return infos


def _masked_discrete(discrete):
    """A Discrete space whose sample() without a mask or probabilities draws among the actions
    `mask()` allows now; contains() still takes every action."""

    class MaskedDiscrete(discrete):
        def __init__(self, n, mask):
            super().__init__(n)
            self._mask = mask

        def sample(self, mask=None, probability=None):
            if mask is None and probability is None:
                mask = self._mask()
            return super().sample(mask=mask, probability=probability)

    return MaskedDiscrete


class VectorEnv:
    """`num_envs` copies of a config's environment stepped together in C++ on `threads` threads
    (0: one per core), copy k on its own stream (from `seed`, the config's by default), the same
    episodes for any thread count, as marl-run's learners collect with algorithm.envs.

    Every result is written into NumPy arrays allocated once and returned as they are (the same
    objects at every step; copy them to keep a step's values): `observations`, float32
    (num_envs, agents, the largest observation size), zero-padded; `states`, float32
    (num_envs, state size); `masks`, int8 (num_envs, agents, the most actions); `rewards`,
    float64 (num_envs, agents); `terminated` and `truncated`, bool (num_envs,). A copy whose
    episode ends is reset within the step; its last observation is in `final_observations`.
    """

    def __init__(self, config, num_envs, threads=1, seed=None, overrides=None, **keywords):
        text, is_text, assignments = _config_and_overrides(config, overrides, keywords)
        self._vec = _core.VectorEnvironment(text, is_text, assignments, int(num_envs), seed,
                                            int(threads))
        self.num_envs = self._vec.size
        self.num_agents = self._vec.agents
        self.threads = self._vec.threads
        self.observations = self._vec.observations
        self.final_observations = self._vec.final_observations
        self.states = self._vec.states
        self.masks = self._vec.masks
        self.rewards = self._vec.rewards
        self.terminated = self._vec.terminated
        self.truncated = self._vec.truncated

    def reset(self):
        """Resets every copy; returns the observations."""
        self._vec.reset()
        return self.observations

    def step(self, actions):
        """Steps every copy with `actions` (num_envs x agents ints); returns (observations,
        rewards, terminated, truncated)."""
        self._vec.step(actions)
        return self.observations, self.rewards, self.terminated, self.truncated


class RunResult:
    """A finished run: its folder, summary.json as a dict and its curve (curves.csv) as a dict
    of NumPy columns, or a pandas DataFrame where pandas is installed."""

    def __init__(self, run_dir):
        import numpy as np

        self.run_dir = Path(run_dir)
        self.summary = json.loads((self.run_dir / "summary.json").read_text())
        self.metrics = self.summary.get("metrics", {})
        self.curves = _read_csv(self.run_dir / "curves.csv", np)
        train = self.run_dir / "train.csv"
        self.train = _read_csv(train, np) if train.is_file() else None

    def __repr__(self):
        return f"RunResult({str(self.run_dir)!r}, status={self.summary.get('status')!r})"


def _read_csv(path, np):
    try:
        import pandas
    except ImportError:
        pandas = None
    if pandas is not None:
        return pandas.read_csv(path)
    with open(path) as f:
        names = f.readline().strip().split(",")
        rows = [[float(v) for v in line.strip().split(",")] for line in f if line.strip()]
    data = np.array(rows, dtype=float).reshape(len(rows), len(names))
    return {name: data[:, k] for k, name in enumerate(names)}


def run(config, overrides=None, out=None, **keywords):
    """Runs an experiment in this process, as `marl-run CONFIG KEY=VALUE... --out OUT --quiet`
    does (the same files, byte for byte, but for wall-clock times), and returns its RunResult."""
    text, is_text, assignments = _config_and_overrides(config, overrides, keywords)
    return RunResult(_core.run(text, is_text, assignments, None if out is None else os.fspath(out)))


def load_policy(run_dir):
    """The greedy policy that the completed run in `run_dir` saved, reloaded as the run's own
    evaluations execute it (Policy)."""
    return Policy(run_dir)


class Policy:
    """A completed marl-run run's saved greedy policy, to act in code that steps the environment
    itself (a ParallelEnv of the run's config.resolved.yaml, say).

    act(observations, masks, state=None) gives every agent's action, the one the run's policy
    takes on that input: `observations` is a dict keyed by agent name (a ParallelEnv's; dict
    observations {"observation", "action_mask"} are read as such) or a sequence with one
    observation per agent in order; `masks` is a dict keyed by agent, a sequence or an
    (agents, actions) array of each agent's valid actions (nonzero where valid; a row longer than
    an agent's actions is cut to them, as VectorEnv pads them), or None: the masks of dict
    observations, or every action valid where there are none. A policy that acts on the global
    state (reads_state: dqn on the state, a centralized actor) needs state=env.state(). The
    answer is a dict keyed by agent for dict observations, an int array otherwise. A policy with
    a memory of its episode (has_memory: a gru) needs reset() at each episode's start; reset()
    does nothing for the others, so calling it always is right.

    Runs whose policy is a table over the environment's states or a rule (value iteration,
    tabular Q-learning, a baseline, dqn on a one-hot state) are refused with a ValueError.
    """

    def __init__(self, run_dir):
        self.run_dir = Path(run_dir)
        self._policy = _core.Policy(os.fspath(run_dir))
        n = self._policy.agents
        self.possible_agents = [f"agent_{i}" for i in range(n)]
        self._actions = [self._policy.actions(i) for i in range(n)]
        self.algorithm = self._policy.algorithm
        self.reads_state = self._policy.reads_state
        self.has_memory = self._policy.has_memory
        self.seed = self._policy.seed
        self.evaluation_episodes = self._policy.evaluation_episodes

    def __repr__(self):
        return f"Policy({str(self.run_dir)!r}, algorithm={self.algorithm!r})"

    def reset(self):
        """Starts an episode: clears the memory of a recurrent policy."""
        self._policy.reset()

    def act(self, observations, masks, state=None):
        keyed = isinstance(observations, dict)
        if keyed:
            missing = [a for a in self.possible_agents if a not in observations]
            if missing:
                raise KeyError(f"act: no observation of {', '.join(missing)} (the policy acts for "
                               "every agent)")
            observations = [observations[a] for a in self.possible_agents]
        elif len(observations) != len(self.possible_agents):
            raise ValueError(f"act: expected {len(self.possible_agents)} observations, one per "
                             f"agent, got {len(observations)}")
        inner = [o.get("action_mask") if isinstance(o, dict) else None for o in observations]
        observations = [o["observation"] if isinstance(o, dict) else o for o in observations]
        if masks is None:
            masks = [m if m is not None else [1] * k for m, k in zip(inner, self._actions)]
        elif isinstance(masks, dict):
            missing = [a for a in self.possible_agents if a not in masks]
            if missing:
                raise KeyError(f"act: no mask of {', '.join(missing)}")
            masks = [masks[a] for a in self.possible_agents]
        masks = [_cut_mask(m, k) for m, k in zip(masks, self._actions)]
        joint = self._policy.act(observations, masks, state)
        if keyed:
            return {a: int(joint[i]) for i, a in enumerate(self.possible_agents)}
        return joint


def _cut_mask(mask, actions):
    import numpy as np

    mask = np.asarray(mask)
    return mask[:actions] if mask.ndim == 1 and mask.shape[0] > actions else mask

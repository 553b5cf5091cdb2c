#!/usr/bin/python3
"""Reads the flight recordings of UAV runs (evaluation.trajectory.jsonl, eval.trajectory.jsonl).

    scripts/trajectory.py FILE.jsonl     prints what the file holds, per episode

The format (docs/design.md, "Trajectories and the 3-D viewer"), version 1: JSON Lines; the
first line is the header (area, base, vehicles, rate, field names), then one row per line:
  ["frame", episode, t, [[x, y, z, qw, qx, qy, qz, vx, vy, vz, energy, linked, group,
                          sensor_ok, actuator_ok, crashed] per vehicle]]
  ["decision", episode, k, t, actions, rewards, true ages, believed ages per vehicle]
  ["end", episode, t, team return, terminated]
"""

import argparse
import json
import sys
from dataclasses import dataclass, field

FORMAT = "marl-run trajectory"
VERSION = 1


@dataclass
class Episode:
    frames: list = field(default_factory=list)      # (t, [[fields] per vehicle])
    decisions: list = field(default_factory=list)   # dicts: k, t, actions, rewards, ages, beliefs
    end: dict | None = None                         # t, team_return, terminated

    def team_return(self):
        return sum(sum(d["rewards"]) for d in self.decisions)


@dataclass
class Trajectory:
    header: dict
    episodes: list

    def field(self, name):
        return self.header["frame_fields"].index(name)

    def positions(self, episode, frame):
        """Every vehicle's (x, y, z) in one frame."""
        x = self.field("x")
        return [v[x:x + 3] for v in self.episodes[episode].frames[frame][1]]


def read(path):
    """The trajectory in `path`; ValueError naming the file and line for anything else."""
    with open(path) as f:
        lines = [line for line in f.read().split("\n") if line]
    if not lines:
        raise ValueError(f"{path}: empty, not a trajectory")
    try:
        header = json.loads(lines[0])
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}:1: not a trajectory header ({e})") from None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise ValueError(f"{path}:1: not a {FORMAT}")
    if header.get("version") != VERSION:
        raise ValueError(f"{path}:1: version {header.get('version')}; this reader reads {VERSION}")
    n = len(header["vehicles"])
    width = len(header["frame_fields"])
    episodes = {}
    for number, line in enumerate(lines[1:], start=2):
        try:
            row = json.loads(line)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}:{number}: {e}") from None
        e = episodes.setdefault(row[1], Episode())
        if row[0] == "frame":
            if len(row[3]) != n or any(len(v) != width for v in row[3]):
                raise ValueError(f"{path}:{number}: a frame without {n} vehicles of {width} fields")
            e.frames.append((row[2], row[3]))
        elif row[0] == "decision":
            e.decisions.append(dict(k=row[2], t=row[3], actions=row[4], rewards=row[5],
                                    ages=row[6], beliefs=row[7]))
        elif row[0] == "end":
            e.end = dict(t=row[2], team_return=row[3], terminated=row[4])
        else:
            raise ValueError(f"{path}:{number}: unknown row kind {row[0]!r}")
    return Trajectory(header, [episodes[k] for k in sorted(episodes)])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file")
    args = parser.parse_args()
    try:
        t = read(args.file)
    except (OSError, ValueError) as e:
        print(f"trajectory: {e}", file=sys.stderr)
        return 2
    h = t.header
    kinds = ", ".join(v["kind"] for v in h["vehicles"])
    print(f"{args.file}: {h['label']}; {kinds} over {h['rows']} x {h['cols']} cells, "
          f"{h['rate_hz']:g} Hz")
    for k, e in enumerate(t.episodes):
        end = (f", return {e.end['team_return']:.2f}" + (" (crash)" if e.end["terminated"] else "")
               if e.end else ", not finished")
        print(f"episode {k}: {len(e.frames)} frames, {len(e.decisions) - 1} decisions, "
              f"{e.frames[-1][0]:.1f} s{end}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

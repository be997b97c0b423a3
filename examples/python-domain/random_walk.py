"""RandomWalk2D written in Python: the grid world's random walk, rule for rule as the
Rust plugin (plugins/grid2d) plays it, for opof-host's Python domain plugin:

    opof-host train --domain 'py[random_walk:RandomWalk2D, 5]' --algo random

(run from this folder, or with it on PYTHONPATH). A walker starts on the start cell
and takes up to 4·size² steps, each in one of the directions down, up, right, left
with the probabilities the generator gives (one Simplex(1, 4) parameter); the
objective is −steps / (4·size²) if it reaches the goal, −1 if it does not. A move off
the board or into an obstacle ends the walk as a failure (the original's rule), or
with ``bounce=True`` leaves the walker where it is.
"""

import json
import random
import struct

import numpy as np

import opof_rs as opof

MOVES = [(1, 0), (-1, 0), (0, 1), (0, -1)]


class Grid:
    """A square board, a start and a goal; ``blocked[r * size + c]`` is 1 for an obstacle."""

    def __init__(self, size, blocked, start, goal):
        self.size, self.blocked, self.start, self.goal = size, bytes(blocked), tuple(start), tuple(goal)

    def features(self):
        cells = np.frombuffer(self.blocked, dtype=np.uint8).astype(np.float32)
        return np.concatenate([cells, np.array([*self.start, *self.goal], dtype=np.float32)])

    def payload(self):
        return struct.pack("<5H", self.size, *self.start, *self.goal) + self.blocked

    @staticmethod
    def from_payload(payload):
        size, sr, sc, gr, gc = struct.unpack_from("<5H", payload)
        return Grid(size, payload[10:], (sr, sc), (gr, gc))

    def problem(self, index):
        return opof.Problem(features=[self.features()], payload=self.payload(), id=index)


def random_obstacles(size, obstacles, rng):
    """Start and goal uniform and distinct, then ``obstacles`` blocked cells that avoid both."""
    draw = lambda: (rng.randrange(size), rng.randrange(size))
    start = draw()
    goal = draw()
    while goal == start:
        goal = draw()
    blocked = bytearray(size * size)
    for _ in range(obstacles):
        while True:
            cell = draw()
            i = cell[0] * size + cell[1]
            if cell != start and cell != goal and not blocked[i]:
                blocked[i] = 1
                break
    return Grid(size, blocked, start, goal)


def read_lines(path, size):
    """The instances of a JSON Lines file in the Rust plugin's format: one object per
    line with size, obstacles (rows of 0/1), start, goal and optionally split."""
    splits = {"train": [], "test": []}
    with open(path) as lines:
        for line in lines:
            if not line.strip():
                continue
            item = json.loads(line)
            if item["size"] != size:
                raise ValueError(f"an instance of size {item['size']} in a domain of size {size}")
            grid = Grid(size, bytes(v for row in item["obstacles"] for v in row), item["start"], item["goal"])
            for split in [item["split"]] if "split" in item else ["train", "test"]:
                splits[split].append(grid)
    return splits


class Walk(opof.Planner):
    """The walk: one call, one walk, seeded by the call's seed."""

    def __init__(self, bounce):
        self.bounce = bounce

    def __call__(self, problem, parameters, seed):
        grid = Grid.from_payload(problem.payload)
        p = parameters[0][0].astype(np.float64)
        if len(p) != 4 or np.any(np.isnan(p)) or np.any(p < 0) or p.sum() <= 0:
            raise ValueError(f"RandomWalk2D needs 4 non-negative direction probabilities, got {p}")
        t = np.cumsum(p)[:3] / p.sum()
        t0, t1, t2 = float(t[0]), float(t[1]), float(t[2])
        rng = random.Random(seed)
        size, blocked = grid.size, grid.blocked
        cap = 4 * size * size
        r, c = grid.start
        gr, gc = grid.goal
        for step in range(1, cap + 1):
            u = rng.random()
            dr, dc = MOVES[(u >= t0) + (u >= t1) + (u >= t2)]
            nr, nc = r + dr, c + dc
            if 0 <= nr < size and 0 <= nc < size and not blocked[nr * size + nc]:
                r, c = nr, nc
                if r == gr and c == gc:
                    reached = step < cap
                    return {"objective": -step / cap if reached else -1.0, "steps": step, "reached": float(reached)}
            elif not self.bounce:
                break
        return {"objective": -1.0, "steps": cap, "reached": 0.0}


class RandomWalk2D(opof.Domain):
    """random walk to a goal with learned direction probabilities"""

    signature = (
        opof.Signature("RandomWalk2D", "random walk to a goal with learned direction probabilities")
        .required("size", "side of the board (at least 2)")
        .optional("bounce", False, "stay put on an illegal move instead of failing")
        .optional("count", 1000, "instances per split when generated")
        .optional("data_seed", 0, "seed of the generated instances")
        .optional("data", None, "a JSON Lines file of instances (the Rust plugin's format)")
    )

    def __init__(self, size, bounce=False, count=1000, data_seed=0, data=None):
        if not 2 <= size <= 255:
            raise ValueError(f"RandomWalk2D needs 2 <= size <= 255, got {size}")
        self.size, self.bounce = size, bounce
        if data is not None:
            self.grids = read_lines(data, size)
        else:
            self.grids = {
                split: [random_obstacles(size, size // 2, random.Random(f"{data_seed}/{split}/{i}")) for i in range(count)]
                for split in ("train", "test")
            }

    def composite_parameter_space(self):
        return [opof.Simplex(1, 4)]

    def features(self):
        return [opof.Flat("board, start, goal", self.size * self.size + 4)]

    def objective_range(self):
        return (-1.0, -1.0 / (4 * self.size * self.size))

    def create_problem_set(self, split):
        return [grid.problem(i) for i, grid in enumerate(self.grids[split])]

    def create_planner(self):
        return Walk(self.bounce)

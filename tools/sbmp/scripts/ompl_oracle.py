#!/usr/bin/env python3
"""OMPL as a reference oracle for our planners (docs/original/sbmp.md §12), on our
own problems.

Draws the generator's candidate problems (scene, start, IK goal; before the LBKPIECE1
solve that accepts them), plans each with OMPL's planner through its Python bindings
and with ours, both with our validity check (loaded from the `ompl_oracle` example
library), both at their default settings under the same iteration budget, and prints
per problem and in total which planner solved it in how many iterations.

    cargo build --release -p opof-sbmp-tools --example ompl_oracle
    python3 -m venv /tmp/ompl && /tmp/ompl/bin/pip install ompl==2.0.1
    /tmp/ompl/bin/python tools/sbmp/scripts/ompl_oracle.py --env Table --seeds 300

OMPL 2.0.1 (the PyPI wheel) against the original's vendored 1.5.2: compare behaviour
(which problems are solved, iteration counts), not bit-exact results. Not part of the
test suite: it needs the `ompl` package and minutes of planning. (At exit the bindings
may report "leaked instances" on stderr; that is nanobind's notice, not an error.)
"""

import argparse
import ctypes
import json
import math
import pathlib
import statistics
import sys

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

DOF = {"Cage": 6, "Bookshelf": 8, "Table": 14}
PLANNERS = {"RRTConnect": 0, "LBKPIECE1": 1}


def load(path, dim):
    lib = ctypes.CDLL(str(path))
    vector = ctypes.c_double * dim
    lib.oracle_candidate.argtypes = [
        ctypes.c_char_p, ctypes.c_uint64, ctypes.c_char_p, vector, vector, ctypes.c_size_t]
    lib.oracle_candidate.restype = ctypes.c_int32
    lib.oracle_valid.argtypes = [vector, ctypes.c_size_t]
    lib.oracle_valid.restype = ctypes.c_int32
    lib.oracle_plan.argtypes = [ctypes.c_uint32, ctypes.c_uint64, ctypes.c_uint64]
    lib.oracle_plan.restype = ctypes.c_int64
    lib.oracle_space.argtypes = [vector, vector, ctypes.c_size_t]
    lib.oracle_space.restype = ctypes.c_int32
    lib.oracle_scene.argtypes = [ctypes.c_char_p, ctypes.c_size_t]
    lib.oracle_scene.restype = ctypes.c_int64
    return lib, vector


def scene(lib):
    """The current problem's scene: object name -> world position (x, y, z)."""
    buffer = ctypes.create_string_buffer(1 << 16)
    n = lib.oracle_scene(buffer, len(buffer))
    objects = json.loads(buffer.raw[:n])["objects"]
    return {name: pose["translation"] for name, pose in objects}


def ompl_plan(lib, vector, dim, planner, start, goal, iterations):
    """OMPL's planner on the current problem: iterations used when solved, else None."""
    lo, hi = vector(), vector()
    lib.oracle_space(lo, hi, dim)
    space = ob.CompoundStateSpace()
    for low, high in zip(lo, hi):
        if math.isnan(low):
            space.addSubspace(ob.SO2StateSpace(), 1.0)
        else:
            interval = ob.RealVectorStateSpace(1)
            bounds = ob.RealVectorBounds(1)
            bounds.setLow(low)
            bounds.setHigh(high)
            interval.setBounds(bounds)
            space.addSubspace(interval, 1.0)
    space.setup()
    value = space.getValueAddressAtIndex
    q = vector()

    def valid(state):
        for i in range(dim):
            q[i] = value(state, i)
        return lib.oracle_valid(q, dim) == 1

    setup = og.SimpleSetup(space)
    setup.setStateValidityChecker(valid)
    a, b = space.allocState(), space.allocState()
    space.copyFromReals(a, list(start))
    space.copyFromReals(b, list(goal))
    setup.setStartAndGoalStates(a, b)
    info = setup.getSpaceInformation()
    if planner == "LBKPIECE1":
        chosen = og.LBKPIECE1(info)
        chosen.setBorderFraction(0.9)
        chosen.setMinValidPathFraction(0.5)

        class FirstTwoJoints(ob.ProjectionEvaluator):
            """The original's projection: the first two joints' angles."""

            def getDimension(self):
                return 2

            def project(self, state, out):
                out[0] = value(state, 0)
                out[1] = value(state, 1)

        projection = FirstTwoJoints(space)
        chosen.setProjectionEvaluator(projection)
    else:
        chosen = og.RRTConnect(info)
    setup.setPlanner(chosen)
    setup.setup()
    count = [0]

    def stop():
        count[0] += 1
        return count[0] >= iterations

    setup.solve(ob.PlannerTerminationCondition(stop))
    return count[0] if setup.haveExactSolutionPath() else None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--env", choices=sorted(DOF), default="Cage")
    parser.add_argument("--planner", choices=sorted(PLANNERS), default="LBKPIECE1")
    parser.add_argument("--seeds", type=int, default=50, help="candidate seeds 0..N-1")
    parser.add_argument("--iterations", type=int, default=50_000)
    parser.add_argument("--skip", default="", help="scene objects to leave out, comma-separated")
    parser.add_argument("--ompl-seed", type=int, default=1, help="seed of OMPL's random numbers")
    parser.add_argument(
        "--library",
        type=pathlib.Path,
        default=pathlib.Path(__file__).resolve().parents[3]
        / "target/release/examples/libompl_oracle.so",
    )
    args = parser.parse_args()
    if not args.library.exists():
        sys.exit(f"{args.library} is missing: build it with "
                 "`cargo build --release -p opof-sbmp-tools --example ompl_oracle`")
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    ou.RNG.setSeed(args.ompl_seed)
    dim = DOF[args.env]
    lib, vector = load(args.library, dim)
    rows = []
    for seed in range(args.seeds):
        start, goal = vector(), vector()
        got = lib.oracle_candidate(args.env.encode(), seed, args.skip.encode(), start, goal, dim)
        if got < 0:
            sys.exit(f"the oracle library refused environment {args.env}")
        if got == 0:
            continue
        theirs = ompl_plan(lib, vector, dim, args.planner, start, goal, args.iterations)
        ours = lib.oracle_plan(PLANNERS[args.planner], args.iterations, seed)
        ours = ours if ours >= 0 else None
        where = ""
        if args.env == "Cage":
            x, y, _ = scene(lib)["cage"]
            where = f" cage radius {math.hypot(x, y):.3f}"
        rows.append((theirs, ours))
        print(f"seed {seed}:{where} OMPL {theirs or 'unsolved'}, ours {ours or 'unsolved'}",
              flush=True)

    def summary(name, column):
        solved = [r[column] for r in rows if r[column] is not None]
        median = f", median {statistics.median(solved):.0f} iterations" if solved else ""
        return f"{name} solved {len(solved)} of {len(rows)}{median}"

    both = sum(1 for r in rows if (r[0] is None) == (r[1] is None))
    print(f"{args.env}, {args.planner}, {args.iterations} iterations: "
          f"{summary('OMPL', 0)}; {summary('ours', 1)}; same verdict on {both}")


if __name__ == "__main__":
    main()

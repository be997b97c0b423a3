#!/usr/bin/env python3
"""The original's own planner binary on the original's problems, with our checker.

The original package (opof-sbmp 0.3.0) ships its planners compiled (`ompl_core`, its
vendored OMPL 1.5.2 behind a `solve` function). This script calls that binary on the
package's own problems, its validity callback answered by our collision check with the
package's robot (its meshes as convex hulls; the `ompl_oracle` example library), under
the package profile's iteration budgets and objective (-iterations / budget, -1 when
unsolved), and prints the objective, success rate and seconds per call:

    plugins/sbmp/scripts/fetch-original.sh /tmp/opof_sbmp
    cargo build --release -p opof-sbmp-tools --example ompl_oracle
    /tmp/ompl/bin/python tools/sbmp/scripts/original_planner.py \
        --original /tmp/opof_sbmp --env Cage --planner RRTConnect --problems 50

(`/tmp/ompl` as in ompl_oracle.py, with numpy and pyyaml: `pip install numpy pyyaml`;
`ompl_core` is built for CPython 3.11.) RRTConnect gets uniformly random experience
weights (a flat Dirichlet draw, renormalized as the original does) and the package's
fixed range; LBKPIECE1 its defaults with the projection on the first two joints, as the
original's dataset generator set it, and ours plans the same problem at its defaults too. Compare with ours on the same problems:
`opof-host probe --domain 'SBMPHyp[Cage, RRTConnect, profile=package, original=DIR]'`
(add `--defaults` for LBKPIECE1).
"""

import argparse
import ctypes
import glob
import pathlib
import statistics
import sys
import time

import numpy as np
import yaml

DOF = {"Cage": 6, "Bookshelf": 8, "Table": 14}
# The package profile (opof_sbmp/domains/sbmp_hyp/planner_configs.py): iteration budgets.
BUDGET = {
    "RRTConnect": {"Cage": 1000, "Bookshelf": 3000, "Table": 5000},
    "LBKPIECE1": {"Cage": 2000, "Bookshelf": 6000, "Table": 10000},
}
# RRTConnect's fixed range per robot in the package profile (0: OMPL's automatic range).
RANGE = {"Cage": 0.0, "Bookshelf": 0.7611, "Table": 0.5}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--original", required=True, help="the unpacked package (fetch-original.sh)")
    parser.add_argument("--env", choices=sorted(DOF), default="Cage")
    parser.add_argument("--planner", choices=sorted(BUDGET), default="RRTConnect")
    parser.add_argument("--problems", type=int, default=50, help="the first N training problems")
    parser.add_argument("--seed", type=int, default=0, help="seed of the experience weights")
    parser.add_argument("--contacts", choices=["bullet", "exact"], default="bullet",
                        help="shapes collide closer than PyBullet's contact threshold, or on overlap")
    parser.add_argument("--margin", type=float, default=0.0,
                        help="metres of clearance a valid state needs (0: touching only)")
    parser.add_argument(
        "--library",
        default=str(pathlib.Path(__file__).resolve().parents[3]
                    / "target/release/examples/libompl_oracle.so"),
    )
    args = parser.parse_args()

    root = pathlib.Path(args.original)
    sys.path.insert(0, str(root))
    try:
        from ompl_core import solve
    except ImportError as e:
        sys.exit(f"cannot import ompl_core from {root} ({e}): run fetch-original.sh again, "
                 "and use CPython 3.11")

    dim = DOF[args.env]
    vector = ctypes.c_double * dim
    lib = ctypes.CDLL(args.library)
    lib.oracle_original.argtypes = [
        ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t, ctypes.c_double, ctypes.c_int32,
        vector, vector, ctypes.c_size_t]
    lib.oracle_original.restype = ctypes.c_int32
    lib.oracle_valid.argtypes = [vector, ctypes.c_size_t]
    lib.oracle_valid.restype = ctypes.c_int32
    lib.oracle_space.argtypes = [vector, vector, ctypes.c_size_t]
    lib.oracle_space.restype = ctypes.c_int32
    lib.oracle_plan.argtypes = [ctypes.c_uint32, ctypes.c_uint64, ctypes.c_uint64]
    lib.oracle_plan.restype = ctypes.c_int64

    def valid(x):
        return lib.oracle_valid(vector(*x), dim) == 1

    # The experience library: the first 50 basis files, sorted by name
    # (docs/original/sbmp.md §8.2).
    bases = [yaml.safe_load(open(p)) for p in
             sorted(glob.glob(str(root / "datasets" / args.env / "basis*.yaml")))[:50]]
    budget = BUDGET[args.planner][args.env]
    rng = np.random.default_rng(args.seed)
    objectives, solved, seconds = [], 0, []
    ours = []  # LBKPIECE1 only: our planner's objective on the same problem
    for i in range(args.problems):
        start, goal = vector(), vector()
        made = lib.oracle_original(args.env.encode(), str(root).encode(), i, args.margin,
                                   int(args.contacts == "bullet"), start, goal, dim)
        if made != 1:
            sys.exit(f"problem {i} of {args.env} in {root}: oracle_original answered {made}")
        lo, hi = vector(), vector()
        lib.oracle_space(lo, hi, dim)
        topology = [("R",) if np.isnan(lo[k]) else ("P", lo[k], hi[k]) for k in range(dim)]
        if args.planner == "RRTConnect":
            weights = rng.dirichlet(np.ones(len(bases)))
            weights /= weights.sum()
            sampler = ("PathBasis", bases, weights.tolist())
            projection, params = None, {"range": RANGE[args.env]}
        else:
            rows = [[0.0] * dim, [0.0] * dim]
            rows[0][0] = rows[1][1] = 1.0
            sampler, projection, params = None, ("Linear", rows), {}
        t = time.perf_counter()
        result = solve(topology, {}, sampler, valid, projection, args.planner, params,
                       list(start), list(goal), budget, False)
        seconds.append(time.perf_counter() - t)
        ok = result["success"] > 0.5
        solved += ok
        objectives.append(-result["iterations"] / budget if ok else -1.0)
        line = f"problem {i:3}: {'solved' if ok else 'unsolved'} iterations {result['iterations']}"
        if args.planner == "LBKPIECE1":
            used = lib.oracle_plan(1, budget, args.seed + i)
            ours.append(-used / budget if used >= 0 else -1.0)
            line += f"; ours {'unsolved' if used < 0 else f'solved in {used}'}"
        print(line, flush=True)
    n = len(objectives)
    sem = statistics.stdev(objectives) / n ** 0.5 if n > 1 else 0.0
    print(f"{args.env} {args.planner}, {n} problems, budget {budget} iterations: objective "
          f"{statistics.mean(objectives):.4f} ± {sem:.4f}, solved {solved} "
          f"({100 * solved / n:.0f} %), {statistics.mean(seconds):.3f} s per call")
    if ours:
        won = sum(o > -1.0 for o in ours)
        print(f"ours (LBKPIECE1 at its defaults, same problems): objective "
              f"{statistics.mean(ours):.4f}, solved {won} ({100 * won / n:.0f} %)")


if __name__ == "__main__":
    main()

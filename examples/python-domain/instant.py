"""A Python domain whose planner returns at once: what crossing into Python costs per
planner call under opof-host (`opof-host probe --domain 'py[instant:Instant]'`)."""

import numpy as np

import opof_rs as opof


class Instant(opof.Domain):
    """a planner that returns at once"""

    def composite_parameter_space(self):
        return [opof.Interval(1)]

    def features(self):
        return [opof.Flat("x", 1)]

    def objective_range(self):
        return (-1.0, 0.0)

    def create_problem_set(self, split):
        return [opof.Problem(features=[np.zeros(1, dtype=np.float32)])]

    def create_planner(self):
        return lambda problem, parameters, seed: 0.0

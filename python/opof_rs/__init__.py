"""opof-rs from Python: domains written in Python for ``opof-host``, training runs
started from Python (:func:`train`), and trained generators used from Python.

A domain is a subclass of :class:`Domain` (shaped like the original OPOF's), run by
``opof-host`` as ``py[MODULE:CLASS, its arguments...]``. A trained generator is loaded
with :meth:`Generator.load` and asked for parameters with :meth:`Generator.generate`.
"""

from .spaces import Flat, Interval, Set, Simplex, Sphere
from .domain import Domain, Outcome, Planner, Problem, Signature
from .run import Run, train

__all__ = [
    "Domain",
    "Flat",
    "Generator",
    "Interval",
    "Outcome",
    "Planner",
    "Problem",
    "Run",
    "Set",
    "Signature",
    "Simplex",
    "Sphere",
    "train",
]


def __getattr__(name):
    # The generator needs the compiled part of the package; the domain classes do not,
    # so that opof-host's worker processes run with the Python sources alone.
    if name == "Generator":
        from .generator import Generator

        return Generator
    raise AttributeError(f"module 'opof_rs' has no attribute {name!r}")

"""The domain contract: what a Python domain provides to opof-host.

A domain is a distribution of problems, a parameter space and a black-box planner, as
in the original OPOF. Port an OPOF domain by keeping its ``composite_parameter_space``,
``create_problem_set`` and ``create_planner`` and replacing its torch problem embedding
with :meth:`Domain.features` and the arrays each :class:`Problem` carries.
"""

import inspect
import math
from dataclasses import dataclass, field

import numpy as np

_SIMPLE = (type(None), bool, int, float, str)


def _json_value(value, what):
    if isinstance(value, _SIMPLE):
        return value
    if isinstance(value, (list, tuple)):
        return [_json_value(v, what) for v in value]
    raise TypeError(
        f"{what} is {type(value).__name__}; a spec argument is none, a bool, a number, a string or a list"
    )


class Signature:
    """The name and parameters a domain takes in a spec string, with their defaults:
    ``Signature("RandomWalk2D", "a walk").required("size", "side").optional("bounce", False, "...")``.

    opof-host binds a spec's arguments to it exactly as it does for a Rust domain, and
    calls the class with the bound values as keyword arguments.
    """

    def __init__(self, name, doc=""):
        self.name = name
        self.doc = doc
        self.params = []

    def required(self, name, doc=""):
        """Adds a required parameter."""
        self.params.append({"name": name, "doc": doc, "required": True})
        return self

    def optional(self, name, default, doc=""):
        """Adds a parameter with a default (none, a bool, a number, a string or a list)."""
        self.params.append(
            {
                "name": name,
                "doc": doc,
                "required": False,
                "default": _json_value(default, f"the default of {name}"),
            }
        )
        return self

    @classmethod
    def of_class(cls, domain_class):
        """The signature a class declares (its ``signature`` attribute), or one read
        off its ``__init__``: parameters without a default are required."""
        declared = getattr(domain_class, "signature", None)
        if isinstance(declared, Signature):
            return declared
        doc = (inspect.getdoc(domain_class) or "").strip().splitlines()
        signature = Signature(domain_class.__name__, doc[0] if doc else "")
        init = domain_class.__init__
        if init is object.__init__:
            return signature
        for p in list(inspect.signature(init).parameters.values())[1:]:
            if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
                continue
            if p.default is p.empty:
                signature.required(p.name)
            else:
                signature.optional(p.name, p.default)
        return signature

    def _wire(self):
        return {"name": self.name, "doc": self.doc, "params": self.params}


@dataclass
class Problem:
    """One problem instance: ``features``, one float32 array per feature the domain
    declares (what learners see), and ``payload``, the domain's own bytes from which
    its planner rebuilds the instance. ``id`` numbers it within its problem set (its
    index if left out)."""

    features: list
    payload: bytes = b""
    id: int = None


@dataclass
class Outcome:
    """What a planner call produced: the ``objective`` to maximise (finite) and
    further named ``metrics``."""

    objective: float
    metrics: dict = field(default_factory=dict)


class Planner:
    """A black-box planner: ``planner(problem, parameters, seed)`` plans ``problem``
    with ``parameters`` (one float32 array per parameter space, shaped ``(count,
    width)``) and returns the objective (a number), a dict with ``"objective"`` and
    other numeric metrics (as OPOF's planners do), or an :class:`Outcome`. ``seed``
    seeds any randomness of the call. Raise an exception to fail the call."""

    def __call__(self, problem, parameters, seed):
        raise NotImplementedError("a Planner implements __call__(problem, parameters, seed)")


class Domain:
    """A planner optimization domain.

    Subclasses implement :meth:`composite_parameter_space`, :meth:`features`,
    :meth:`objective_range`, :meth:`create_problem_set` and :meth:`create_planner`,
    and may set ``signature`` (else it is read off ``__init__``) and override
    :meth:`default_parameters`. opof-host creates the domain once to list its problems
    and once in every planner worker process, so the constructor should be cheap to
    repeat and deterministic.
    """

    signature = None

    def composite_parameter_space(self):
        """The parameter spaces, in order: a list of Interval, Simplex and Sphere."""
        raise NotImplementedError("a Domain declares composite_parameter_space()")

    def features(self):
        """The layout of every problem's feature arrays, in order: a list of Flat and Set."""
        raise NotImplementedError("a Domain declares features()")

    def objective_range(self):
        """The least and greatest objective a planner call can return: ``(lo, hi)``."""
        raise NotImplementedError("a Domain declares objective_range()")

    def create_problem_set(self, split):
        """The problems of ``split`` (``"train"`` or ``"test"``), a list of
        :class:`Problem`. opof-host shuffles and cycles the training list from the
        run's seed and evaluates on the test list in order."""
        raise NotImplementedError("a Domain implements create_problem_set(split)")

    def create_planner(self):
        """A new :class:`Planner` (any callable of ``(problem, parameters, seed)``)."""
        raise NotImplementedError("a Domain implements create_planner()")

    def default_parameters(self):
        """The planner's own default parameters (one array per space), or None."""
        return None


def outcome_of(value):
    """The :class:`Outcome` a planner's return value stands for."""
    if type(value) is float and math.isfinite(value):  # the common case, first
        return value, []
    if isinstance(value, Outcome):
        objective, metrics = value.objective, dict(value.metrics)
    elif isinstance(value, dict):
        if "objective" not in value:
            raise TypeError("the planner returned a dict without 'objective'")
        metrics = dict(value)
        objective = metrics.pop("objective")
    elif isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool):
        objective, metrics = value, {}
    else:
        raise TypeError(
            f"the planner returned {type(value).__name__}; return a number, a dict with 'objective' or an opof_rs.Outcome"
        )
    if not isinstance(objective, (int, float, np.integer, np.floating)) or isinstance(objective, bool):
        raise TypeError(f"the planner's objective is {type(objective).__name__}, not a number")
    objective = float(objective)
    if not math.isfinite(objective):
        raise ValueError(f"the planner's objective is {objective}, not a finite number")
    checked = []
    for name, v in metrics.items():
        if not isinstance(v, (int, float, np.integer, np.floating)):
            raise TypeError(f"the planner's metric {name!r} is {type(v).__name__}, not a number")
        v = float(v)
        if math.isfinite(v):  # as for every domain, a non-finite metric is left out
            checked.append([str(name), v])
    return objective, checked

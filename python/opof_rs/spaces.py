"""Parameter spaces and feature layouts, as in opof-rs's SDK.

A parameter value for a space is a float32 array of shape ``(count, width)``: width 1
for :class:`Interval`, ``dim`` for :class:`Simplex` and :class:`Sphere` (the original
OPOF's shapes, without its batch dimension).
"""

from dataclasses import dataclass


def _positive(name, value, least):
    if not isinstance(value, int) or isinstance(value, bool) or value < least:
        raise ValueError(f"{name} must be an integer of at least {least}, got {value!r}")


@dataclass(frozen=True)
class Interval:
    """``count`` independent values in (0, 1)."""

    count: int

    def __post_init__(self):
        _positive("Interval count", self.count, 1)

    @property
    def shape(self):
        return (self.count, 1)

    def _wire(self):
        return {"kind": "interval", "count": self.count}


@dataclass(frozen=True)
class Simplex:
    """``count`` probability vectors of length ``dim`` (non-negative, summing to 1)."""

    count: int
    dim: int

    def __post_init__(self):
        _positive("Simplex count", self.count, 1)
        _positive("Simplex dim", self.dim, 2)

    @property
    def shape(self):
        return (self.count, self.dim)

    def _wire(self):
        return {"kind": "simplex", "count": self.count, "dim": self.dim}


@dataclass(frozen=True)
class Sphere:
    """``count`` unit vectors in R^``dim``."""

    count: int
    dim: int

    def __post_init__(self):
        _positive("Sphere count", self.count, 1)
        _positive("Sphere dim", self.dim, 2)

    @property
    def shape(self):
        return (self.count, self.dim)

    def _wire(self):
        return {"kind": "sphere", "count": self.count, "dim": self.dim}


@dataclass(frozen=True)
class Flat:
    """A feature that is a flat vector of ``len`` values."""

    name: str
    len: int

    def __post_init__(self):
        _positive("Flat len", self.len, 1)

    @property
    def shape(self):
        return (self.len,)

    def _wire(self):
        return {"name": self.name, "kind": {"kind": "flat", "len": self.len}}


@dataclass(frozen=True)
class Set:
    """A feature that is a permutation-invariant set of ``n`` items of ``d`` values
    (shape ``(n, d)``), such as belief particles."""

    name: str
    n: int
    d: int

    def __post_init__(self):
        _positive("Set n", self.n, 1)
        _positive("Set d", self.d, 1)

    @property
    def shape(self):
        return (self.n, self.d)

    def _wire(self):
        return {"name": self.name, "kind": {"kind": "set", "n": self.n, "d": self.d}}

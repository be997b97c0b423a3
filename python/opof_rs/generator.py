"""A trained generator, used from Python without opof-host.

``Generator.load(RUN_DIR or CHECKPOINT)`` restores the algorithm from the newest
checkpoint of a run (or from one checkpoint file) through the algorithm plugin's own
library, and ``generate(features)`` asks it for the parameters of one problem.
"""

try:
    from ._native import Generator
except ImportError as error:  # the pure-Python copy opof-host's workers run
    _missing = error

    class Generator:
        """Stands in for the compiled generator when this opof_rs has no native part."""

        @classmethod
        def load(cls, *args, **kwargs):
            raise ImportError(
                "opof_rs.Generator needs the compiled opof_rs: install it with "
                f"`pip install ./python` (or `maturin develop` in python/) ({_missing})"
            )

__all__ = ["Generator"]

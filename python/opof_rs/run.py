"""Training runs driven from Python: :func:`train` runs ``opof-host train`` and returns
the :class:`Run` it made (its summary, evaluations and trained generator).
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from .domain import Domain


class Run:
    """A run directory of ``opof-host``: what it recorded, read when asked for."""

    def __init__(self, path, plugin_dirs=()):
        self.path = Path(path)
        self._plugin_dirs = [str(d) for d in plugin_dirs]

    @property
    def summary(self):
        """``summary.json``, as a dict: status, calls, failures, evaluations, diagnostics."""
        with open(self.path / "summary.json") as f:
            return json.load(f)

    @property
    def evaluations(self):
        """``(calls, objective)`` of each evaluation on the test problems, in order."""
        return [(e["calls"], e["objective"]) for e in self.summary["evals"]]

    @property
    def objective(self):
        """The last evaluation's objective."""
        return self.summary["evals"][-1]["objective"]

    def generator(self, domain=None):
        """The trained generator of the newest checkpoint (:class:`Generator`)."""
        from .generator import Generator

        return Generator.load(str(self.path), plugin_dirs=self._plugin_dirs, domain=domain)

    def __repr__(self):
        return f"Run({str(self.path)!r})"


def domain_spec(domain, **arguments):
    """The spec string of ``domain``: a spec as given, or ``py[MODULE:CLASS, k=v, ...]``
    for a :class:`Domain` subclass, which ``opof-host``'s workers import by name."""
    if isinstance(domain, str):
        if arguments:
            raise ValueError("give a spec string's arguments inside it, not as keywords")
        return domain
    if not (isinstance(domain, type) and issubclass(domain, Domain)):
        raise TypeError(f"domain must be a spec string or an opof_rs.Domain subclass, not {domain!r}")
    module = domain.__module__
    if module == "__main__" or "<locals>" in domain.__qualname__:
        raise ValueError(
            f"{domain.__qualname__} must be importable by name for opof-host's workers: "
            "define it in a module of its own (not __main__ or a function), on PYTHONPATH"
        )
    args = "".join(f", {k}={json.dumps(v)}" for k, v in arguments.items())
    return f"py[{module}:{domain.__qualname__}{args}]"


def host_executable():
    """``opof-host``: ``OPOF_HOST``, else the one on the ``PATH``."""
    found = os.environ.get("OPOF_HOST") or shutil.which("opof-host")
    if not found:
        raise FileNotFoundError(
            "opof-host is not on the PATH: build it (cargo build --release) and add "
            "target/release to PATH, or set OPOF_HOST to its path"
        )
    return found


def train(domain, algo, calls=10_000, minutes=None, workers=None, seed=0, out=None,
          eval_every=1_000, plugin_dirs=(), quiet=False, **domain_arguments):
    """Trains ``algo`` on ``domain`` with ``opof-host train`` and returns the :class:`Run`.

    ``domain`` is a spec string (``"RandomWalk2D[5]"``) or a :class:`Domain` subclass
    (its keyword arguments given here); ``algo`` a spec string (``"gc"``). Progress
    shows as ``opof-host`` prints it; Ctrl-C stops the run, which keeps its
    checkpoints (``opof-host resume`` continues it). A run that fails raises
    ``RuntimeError`` with ``opof-host``'s one-line reason.
    """
    spec = domain_spec(domain, **domain_arguments)
    out = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix="opof-run-")) / "run"
    command = [host_executable(), "train", "--domain", spec, "--algo", algo,
               "--calls", str(calls), "--seed", str(seed), "--eval-every", str(eval_every),
               "--out", str(out)]
    if minutes is not None:
        command += ["--minutes", str(minutes)]
    if workers is not None:
        command += ["--workers", str(workers)]
    for directory in plugin_dirs:
        command += ["--plugin-dir", str(directory)]
    if quiet:
        command.append("--quiet")
    # On a terminal the host draws its progress bars there itself; elsewhere (a
    # notebook, a pipe) its lines are passed on through sys.stderr, and the last one
    # is the reason of a failure.
    inherit = _stderr_is_a_terminal()
    process = subprocess.Popen(command, stderr=None if inherit else subprocess.PIPE, text=True)
    last = ""
    try:
        if not inherit:
            for line in process.stderr:
                sys.stderr.write(line)
                if line.strip():
                    last = line.strip()
        process.wait()
    except KeyboardInterrupt:
        process.terminate()
        process.wait()
        raise
    if process.returncode != 0:
        reason = last.removeprefix("error: ") or (
            f"opof-host train failed (exit status {process.returncode}): its reason is printed above"
        )
        raise RuntimeError(reason)
    # The host found its plugins beside itself too: so does the run's generator.
    return Run(out, [*plugin_dirs, Path(command[0]).resolve().parent])


def _stderr_is_a_terminal():
    try:
        return os.isatty(sys.stderr.fileno())
    except (AttributeError, OSError, ValueError):
        return False

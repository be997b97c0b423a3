"""The worker process opof-host's Python domain plugin starts: it imports the user's
domain class and answers the plugin's requests over its standard input and output.

Messages are frames: a little-endian u32, the length of a JSON header, the header,
then the binary blobs whose lengths the header lists under ``"blobs"`` (float32 arrays
in little-endian order, payload bytes). Every reply has ``"ok"``; a failed request has
``"error"``, the last line of the Python traceback with the file and line that raised. The plugin's ``wire.rs`` is the
other end. Anything the user's code prints goes to standard error, never into the
protocol.
"""

import importlib
import json
import os
import struct
import sys
import traceback

import numpy as np

from .domain import Domain, Problem, Signature, outcome_of

PROTOCOL = 1
MAX_HEADER = 64 << 20


class Frames:
    """Reading and writing frames on two binary streams."""

    def __init__(self, reader, writer):
        self.reader = reader
        self.writer = writer

    def _exact(self, n):
        data = self.reader.read(n)
        if data is None or len(data) < n:
            raise EOFError
        return data

    def read(self):
        (length,) = struct.unpack("<I", self._exact(4))
        if length > MAX_HEADER:
            raise ValueError(f"a frame header of {length} bytes")
        header = json.loads(self._exact(length))
        # One read for all the blobs, sliced without copies.
        lengths = header.get("blobs", [])
        data, blobs, at = memoryview(self._exact(sum(lengths))), [], 0
        for n in lengths:
            blobs.append(data[at : at + n])
            at += n
        return header, blobs

    def write(self, header, blobs=()):
        header = dict(header, blobs=[len(b) for b in blobs])
        text = json.dumps(header, allow_nan=False).encode()
        self.writer.write(struct.pack("<I", len(text)) + text)
        for blob in blobs:
            self.writer.write(blob)
        self.writer.flush()


class Blobs:
    """The blobs of a reply being built."""

    def __init__(self):
        self.items = []

    def add(self, data):
        self.items.append(bytes(data))
        return len(self.items) - 1

    def tensor(self, array, what):
        array = np.ascontiguousarray(array, dtype="<f4")
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{what} has values that are not finite")
        return {"shape": list(array.shape), "blob": self.add(array.tobytes())}


def tensor_of(wire, blobs):
    return np.frombuffer(blobs[wire["blob"]], dtype="<f4").reshape(wire["shape"])


def problem_of(wire, blobs):
    return Problem(
        features=[tensor_of(t, blobs) for t in wire["features"]],
        payload=bytes(blobs[wire["payload"]]),
        id=wire["id"],
    )


def last_line(error):
    """The exception's last line, with the file and line of the user's code that raised
    it (a SyntaxError's own file and line): ``ValueError: no (walk.py:12)``."""
    line = traceback.format_exception_only(type(error), error)[-1].strip()
    where = None
    if isinstance(error, SyntaxError) and error.filename:
        where = (error.filename, error.lineno)
    else:
        package = os.path.dirname(os.path.abspath(__file__))
        for frame in reversed(traceback.extract_tb(error.__traceback__)):
            if not os.path.abspath(frame.filename).startswith(package + os.sep):
                where = (frame.filename, frame.lineno)
                break
    if where is None:
        return line
    path = where[0]
    relative = os.path.relpath(path) if os.path.isabs(path) else path
    if not relative.startswith(".."):
        path = relative
    return f"{line} ({path}:{where[1]})"


def load_class(target):
    module_name, sep, class_name = target.partition(":")
    if not sep or not module_name or not class_name:
        raise ValueError(f"'{target}' is not MODULE:CLASS (my_package.grid:RandomWalk2D)")
    module = importlib.import_module(module_name)
    try:
        cls = getattr(module, class_name)
    except AttributeError:
        raise ValueError(f"module {module_name} has no class {class_name}") from None
    if not (isinstance(cls, type) and issubclass(cls, Domain)):
        raise TypeError(f"{target} is not a subclass of opof_rs.Domain")
    return cls


class Worker:
    """The state of one worker process: the class, the domain, its planner."""

    def __init__(self):
        self.cls = None
        self.domain = None
        self.planner = None

    def hello(self, request, blobs, out):
        if request.get("protocol") != PROTOCOL:
            raise ValueError(
                f"the plugin speaks protocol {request.get('protocol')}, this opof_rs {PROTOCOL}: use the opof_rs the plugin bundles"
            )
        self.cls = load_class(request["class"])
        return {"signature": Signature.of_class(self.cls)._wire()}

    def create(self, request, blobs, out):
        self.domain = self.cls(**request["args"])
        d = self.domain
        spaces = list(d.composite_parameter_space())
        lo, hi = d.objective_range()
        defaults = d.default_parameters()
        info = {
            "description": (Signature.of_class(self.cls).doc or ""),
            "parameters": [s._wire() for s in spaces],
            "features": [f._wire() for f in d.features()],
            "objective_range": [float(lo), float(hi)],
            "defaults": None
            if defaults is None
            else [out.tensor(a, "a default parameter") for a in defaults],
        }
        return {"info": info}

    def problems(self, request, blobs, out):
        listed = []
        for index, p in enumerate(self.domain.create_problem_set(request["split"])):
            if not isinstance(p, Problem):
                raise TypeError(
                    f"create_problem_set returned a {type(p).__name__}, not an opof_rs.Problem"
                )
            payload = p.payload
            if not isinstance(payload, (bytes, bytearray, memoryview)):
                raise TypeError(f"a problem's payload is {type(payload).__name__}, not bytes")
            listed.append(
                {
                    "id": index if p.id is None else int(p.id),
                    "features": [out.tensor(f, "a problem feature") for f in p.features],
                    "payload": out.add(payload),
                }
            )
        return {"problems": listed}

    def planner_(self, request, blobs, out):
        self.planner = self.domain.create_planner()
        if not callable(self.planner):
            raise TypeError(f"create_planner returned a {type(self.planner).__name__}, not a callable")
        return {}

    def plan(self, request, blobs, out):
        problem = problem_of(request["problem"], blobs)
        parameters = [tensor_of(t, blobs) for t in request["parameters"]]
        objective, metrics = outcome_of(self.planner(problem, parameters, request["seed"]))
        return {"objective": objective, "metrics": metrics}

    def plan_batch(self, request, blobs, out):
        """Several calls in one frame, one result each: a call that raises fails alone."""
        planner, results = self.planner, []
        problem_, tensor_, outcome_, add = problem_of, tensor_of, outcome_of, results.append
        for call in request["calls"]:
            try:
                problem = problem_(call["problem"], blobs)
                parameters = [tensor_(t, blobs) for t in call["parameters"]]
                objective, metrics = outcome_(planner(problem, parameters, call["seed"]))
                add({"ok": True, "objective": objective, "metrics": metrics})
            except Exception as error:  # the user's code fails: this call reports it
                add({"ok": False, "error": last_line(error)})
        return {"results": results}


def serve(frames):
    worker = Worker()
    handlers = {
        "hello": worker.hello,
        "create": worker.create,
        "problems": worker.problems,
        "planner": worker.planner_,
        "plan": worker.plan,
        "plan_batch": worker.plan_batch,
    }
    while True:
        try:
            request, blobs = frames.read()
        except EOFError:
            return
        out = Blobs()
        try:
            handler = handlers.get(request.get("op"))
            if handler is None:
                raise ValueError(f"unknown request {request.get('op')!r}")
            reply = dict(handler(request, blobs, out), ok=True)
        except Exception as error:  # the user's code fails: the plugin reports it
            reply, out = {"ok": False, "error": last_line(error)}, Blobs()
        try:
            frames.write(reply, out.items)
        except ValueError as error:  # a non-finite number in a metric, say
            frames.write({"ok": False, "error": last_line(error)})


def main():
    # The protocol keeps the process's standard input and output to itself: the
    # user's prints go to standard error, and input() sees an empty stream.
    reader = os.fdopen(os.dup(0), "rb")
    writer = os.fdopen(os.dup(1), "wb")
    os.dup2(os.open(os.devnull, os.O_RDONLY), 0)
    os.dup2(2, 1)
    sys.stdout = os.fdopen(1, "w", buffering=1)
    serve(Frames(reader, writer))


if __name__ == "__main__":
    main()

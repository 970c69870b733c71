"""`python -m shgen` as a child process, forked from a server that has already imported the
libraries every command imports (NumPy, OpenImageIO, jinja2): each run is still a process of its
own, with its own standard streams, working folder, environment, exit code and signals, and it
imports shgen itself, as `python -m shgen` does, but it starts in a tenth of the time. The suite
runs some hundred commands this way.

A run whose environment changes how an interpreter starts (PYTHON*, LD_*, MALLOC_* variables)
gets a fresh interpreter instead, since the server started with the suite's own.

Under mutmut (scripts/mutation.sh) a child imports the mutated shgen the suite itself runs, with
the suite's active mutant, and hands back the mutated functions it called, so that a test which
reaches a function only through a command's process still counts as reaching it. A test that
talks to one of shgen's worker modules itself (module_process) gets the same."""

from __future__ import annotations

import atexit
import json
import os
import select
import signal
import socket
import struct
import subprocess
import sys
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path

# The server: receive a request and its three streams, fork, and in the child become
# `python -m shgen ARGUMENTS` in the request's folder and environment. The interpreter's own
# exit is copied: SystemExit's code, a traceback and 1 for an uncaught exception, atexit
# handlers, flushed streams (120 when they cannot be flushed).
SERVER = r"""
import atexit, json, os, runpy, socket, struct, sys, traceback
import numpy, OpenImageIO, jinja2  # noqa: F401  what every command imports
channel = socket.socket(fileno=int(sys.argv[1]))
while True:
    message, streams, _, _ = socket.recv_fds(channel, 1 << 20, 3)
    if not message:
        break
    request = json.loads(message)
    child = os.fork()
    if child == 0:
        channel.close()
        for target, stream in enumerate(streams):
            os.dup2(stream, target)
            os.close(stream)
        mutation = request["mutation"]
        if mutation and mutation["collecting"]:
            os.chdir(mutation["code"])  # where mutmut reads its configuration (its copy), once
            import mutmut.configuration
            mutmut.configuration.config()
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        sys.path[0] = os.getcwd()  # what -m puts first
        if mutation:
            sys.path.insert(1, mutation["code"])
        sys.argv = ["-m", *request["arguments"]]
        code = 0
        try:
            runpy.run_module("shgen", run_name="__main__", alter_sys=True)
        except SystemExit as stop:
            if stop.code is None or isinstance(stop.code, int):
                code = stop.code or 0
            else:
                print(stop.code, file=sys.stderr)
                code = 1
        except BaseException:
            traceback.print_exc()
            code = 1
        atexit._run_exitfuncs()
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        except Exception:
            code = 120
        if mutation and mutation["collecting"]:
            from mutmut.state import state
            with open(mutation["hits"], "w") as hits:
                json.dump(sorted(state()._stats), hits)
        os._exit(code)
    for stream in streams:
        os.close(stream)
    channel.sendall(struct.pack("q", child))
    _, status = os.waitpid(child, 0)
    channel.sendall(struct.pack("q", os.waitstatus_to_exitcode(status)))
"""

STARTUP_VARIABLES = ("PYTHON", "LD_", "MALLOC_")


class _Server:
    def __init__(self) -> None:
        self.ours, theirs = socket.socketpair()
        self.process = subprocess.Popen(
            [sys.executable, "-c", SERVER, str(theirs.fileno())], pass_fds=[theirs.fileno()], cwd=tempfile.gettempdir()
        )
        theirs.close()
        atexit.register(self.close)

    def _number(self) -> int:
        return struct.unpack("q", self.ours.recv(8, socket.MSG_WAITALL))[0]

    def run(
        self, arguments: list[str], cwd: Path, env: Mapping[str, str], timeout: float, mutation: _Mutation | None
    ) -> tuple[int, str, str]:
        with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err, open(os.devnull, "rb") as nothing:
            fields = {"arguments": arguments, "cwd": str(cwd), "env": dict(env), "mutation": mutation}
            request = json.dumps(fields).encode()
            socket.send_fds(self.ours, [request], [nothing.fileno(), out.fileno(), err.fileno()])
            pid = self._number()
            if not select.select([self.ours], [], [], timeout)[0]:
                os.kill(pid, signal.SIGKILL)
                self._number()  # the server has reaped it
                raise subprocess.TimeoutExpired(["shgen", *arguments], timeout)
            code = self._number()
            out.seek(0)
            err.seek(0)
            return code, out.read().decode(), err.read().decode()

    def close(self) -> None:
        if self.process.poll() is None:
            self.ours.close()
            self.process.wait(timeout=10)


_server: _Server | None = None

# What a child needs under mutmut: where the mutated shgen (and mutmut's copy of pyproject.toml)
# is, whether mutmut is collecting which tests reach which functions, and where to write them.
_Mutation = dict[str, object]


def _mutation(environment: dict[str, str], hits: Path) -> _Mutation | None:
    mutant = os.environ.get("MUTANT_UNDER_TEST")
    if not mutant:
        return None
    import shgen

    environment["MUTANT_UNDER_TEST"] = mutant  # an explicit environment keeps the suite's mutant
    code = str(Path(shgen.__file__).resolve().parents[1])
    return {"code": code, "collecting": mutant == "stats", "hits": str(hits)}


def within(seconds: float) -> float:
    """A test's bound on wall-clock time: under mutmut every call of shgen's functions goes
    through its trampoline, and the machine runs a mutant per core, so the bound is four times
    as long there."""
    return seconds * (4.0 if os.environ.get("MUTANT_UNDER_TEST") else 1.0)


def _count_hits(hits: Path) -> None:
    """Credit the running test with the mutated functions a child called (mutmut's stats run)."""
    from mutmut.state import state

    if hits.exists():
        state()._stats.update(json.loads(hits.read_text()))


def _starts_differently(env: Mapping[str, str]) -> bool:
    names = {name for name in (*env, *os.environ) if name.startswith(STARTUP_VARIABLES)}
    return any(env.get(name) != os.environ.get(name) for name in names)


def run_shgen(
    arguments: Sequence[object], cwd: Path, env: Mapping[str, str] | None = None, timeout: float = 120
) -> subprocess.CompletedProcess[str]:
    """`python -m shgen ARGUMENTS` in `cwd`, its output as text, standard input empty."""
    global _server
    words = [str(word) for word in arguments]
    environment = dict(os.environ if env is None else env)
    if _starts_differently(environment):
        return subprocess.run(
            [sys.executable, "-m", "shgen", *words],
            cwd=cwd,
            env=environment,
            stdin=subprocess.DEVNULL,
            capture_output=True,
            text=True,
            check=False,
            timeout=timeout,
        )
    if _server is None:
        _server = _Server()
    with tempfile.TemporaryDirectory() as folder:
        hits = Path(folder) / "hits.json"
        mutation = _mutation(environment, hits)
        code, out, err = _server.run(words, cwd, environment, timeout, mutation)
        if mutation and mutation["collecting"]:
            _count_hits(hits)
    return subprocess.CompletedProcess([sys.executable, "-m", "shgen", *words], code, out, err)


# `python -m MODULE` with the mutation set-up of a server child: the mutated code on the path,
# mutmut's configuration read from its copy, and the functions called written out at the end.
MODULE = r"""
import importlib, json, os, sys
code, hits, module = sys.argv[1:4]
if code:
    sys.path.insert(1, code)
if hits:
    here = os.getcwd()
    os.chdir(code)
    import mutmut.configuration
    mutmut.configuration.config()
    os.chdir(here)
status = 0
try:  # its main(), as `if __name__ == "__main__"` calls it: run as __main__, mutmut would not see its name
    status = importlib.import_module(module).main()
except SystemExit as stop:
    status = stop.code if isinstance(stop.code, int) else 1
if hits:
    from mutmut.state import state
    with open(hits, "w") as file:
        json.dump(sorted(state()._stats), file)
sys.exit(status)
"""


@contextmanager
def module_process(module: str, env: Mapping[str, str] | None = None) -> Iterator[subprocess.Popen[bytes]]:
    """`python -m MODULE` with pipes for standard input and output; on exit its input is closed
    and it is waited for (killed after 60 s), and under mutmut the running test is credited with
    the mutated functions it called."""
    environment = dict(os.environ if env is None else env)
    with tempfile.TemporaryDirectory() as folder:
        hits = Path(folder) / "hits.json"
        mutation = _mutation(environment, hits)
        code = str(mutation["code"]) if mutation else ""
        collecting = str(hits) if mutation and mutation["collecting"] else ""
        process = subprocess.Popen(
            [sys.executable, "-c", MODULE, code, collecting, module],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            env=environment,
        )
        try:
            yield process
        finally:
            assert process.stdin is not None and process.stdout is not None
            process.stdin.close()
            try:
                process.wait(timeout=60)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
            process.stdout.close()
            if collecting:
                _count_hits(hits)

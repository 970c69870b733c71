"""The pieces of shgen's process handling that the suite otherwise meets only in other
processes: the helper closers the command line runs before its fast exit, the stop signals'
exception, the WebGPU worker's closing, and two small refusals and rules."""

from __future__ import annotations

import signal

import numpy as np
import pytest

from shgen import cli
from shgen.errors import ShgenError, Stopped
from shgen.expr import Const, Greater, Parameter, Select, width
from shgen.profiles import PROFILES
from shgen.toolchain import tools, webgpu


def test_close_all_closes_each_helper_once_newest_first_whatever_one_raises(monkeypatch: pytest.MonkeyPatch) -> None:
    closed: list[str] = []
    unregistered: list[object] = []
    monkeypatch.setattr(tools, "_closers", [])  # the suite's own helpers stay open
    monkeypatch.setattr(tools.atexit, "register", lambda close: None)
    monkeypatch.setattr(tools.atexit, "unregister", unregistered.append)

    def failing() -> None:
        closed.append("failing")
        raise OSError("already gone")

    first, last = (lambda: closed.append("first")), (lambda: closed.append("last"))
    for close in (first, failing, last):
        tools.close_at_exit(close)
    tools.close_all()
    assert closed == ["last", "failing", "first"]
    assert unregistered == [last, failing, first]
    tools.close_all()
    assert closed == ["last", "failing", "first"] and tools._closers == []


@pytest.mark.parametrize(("signum", "name", "code"), [(signal.SIGTERM, "SIGTERM", 143), (signal.SIGINT, "SIGINT", 130)])
def test_a_stop_signal_unwinds_as_stopped_with_the_shells_exit_code(signum: int, name: str, code: int) -> None:
    with pytest.raises(Stopped) as raised:
        cli._stop(signum, None)
    stop = raised.value
    assert stop.args == (name,) and str(stop) == name and stop.signum == signum and stop.exit_code == code
    assert not isinstance(stop, Exception)  # no `except Exception` on the way mistakes it


def test_the_webgpu_worker_closes_once_and_says_so_when_asked_after() -> None:
    worker = webgpu._Worker()
    try:
        name, _ = worker.ask(("describe",))
        assert "Vulkan" in name
    finally:
        worker.close()
    assert worker.process.returncode == -signal.SIGKILL
    worker.close()  # already closed: nothing to do, no error
    with pytest.raises(ShgenError, match=r"^the WebGPU worker stopped \(exit status -9\)$"):
        worker.ask(("describe",))


def test_gltf_has_no_coefficients_file_of_its_own() -> None:
    with pytest.raises(ShgenError) as raised:
        PROFILES["gltf"].export_text(None)  # type: ignore[arg-type]
    assert str(raised.value) == "--profile gltf writes a specular cube too: it is exported by shgen.gltf"


def test_a_selection_is_as_wide_as_its_value() -> None:
    condition = Greater(Const((1.0,)), Const((0.0,)))
    assert width(Select(condition, Const((1.0, 2.0, 3.0)), Const((0.0,)))) == 3
    assert width(Select(condition, Const((1.0,)), Parameter())) == 1
    assert width(Select(condition, Parameter(), Const(tuple(np.zeros(2))))) == 3

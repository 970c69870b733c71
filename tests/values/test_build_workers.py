"""What a local build worker does (shgen.commands.build), in this process: the suite's builds
run it in forked pool workers, where mutmut cannot see it. A worker ignores Ctrl-C and dies on
SIGTERM, writes the probe it built exactly as a one-process build writes it, results come as
they complete, at most `jobs` workers build at once, and a probe whose worker keeps dying is
reported failed, once, with why, while the probes beside it are built."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import pytest

from shgen.commands import build
from shgen.config import load_project

ROOT = Path(__file__).resolve().parents[2]
HANDMADE = ROOT / "tests" / "data" / "handmade.json"


def _config(folder: Path, outputs: int) -> Path:
    lines = ["[defaults]", "order = 2", ""]
    for k in range(outputs):
        lines += [
            "[[probe]]",
            f'inputs = ["{HANDMADE}"]',
            f'outputs = [{{ lang = "glsl", path = "out/p{k}.glsl" }}]',
            "",
        ]
    (folder / "out").mkdir(parents=True)
    (folder / "shgen.toml").write_text("\n".join(lines))
    return folder / "shgen.toml"


@pytest.fixture
def restored_signals():
    saved = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    yield
    for number, handler in saved.items():
        signal.signal(number, handler)
    build._WORKER_PROJECT = None


def test_a_worker_ignores_interrupts_and_builds_as_one_process_does(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, restored_signals: None
) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    alone = load_project(_config(tmp_path / "alone", 2))
    worker = load_project(_config(tmp_path / "worker", 2))
    build._start_worker(worker)
    assert build._WORKER_PROJECT is worker
    assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    result = build._probe_in_worker((1, False))
    expected = build.run_probe(alone, alone.probes[1], False)
    assert result.ok and result.written and result.number == expected.number and result.label == expected.label
    assert [(Path(p).name, text) for p, text in result.files] == [("p1.glsl", "")]  # the text stays here
    written = (tmp_path / "worker" / "out" / "p1.glsl").read_text()
    (text,) = [text for _, text in expected.files]
    assert written == text.replace(str(tmp_path / "alone"), str(tmp_path / "worker"))
    assert not (tmp_path / "worker" / "out" / "p0.glsl").exists()  # only the probe asked for


# What a stand-in worker does is set here before the pool forks, and read in the worker.
_PLAN: dict[str, object] = {}


def _log(event: str) -> None:
    with open(_PLAN["log"], "a") as log:  # type: ignore[arg-type]
        log.write(f"{event} {os.getpid()}\n")


def _stand_in(task: tuple[int, bool]) -> build.ProbeResult:
    """Probe 1 dies every time; probe 2 waits until probe 1 has died once, then succeeds;
    probe 3 succeeds at once: each logs its start and its pid."""
    index = task[0]
    _log(f"start {index}")
    if index == _PLAN.get("dying"):
        os._exit(3)
    flag = _PLAN.get("wait_for")
    if index == _PLAN.get("waiting") and isinstance(flag, Path):
        deadline = time.monotonic() + 20
        while not flag.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
        if not flag.exists():
            return build.ProbeResult(index + 1, "late", error="never released")
    time.sleep(float(_PLAN.get("sleep", 0.0)))  # type: ignore[arg-type]
    return build.ProbeResult(index + 1, f"built by {os.getpid()}")


def _starts(log: Path) -> list[str]:
    return [line.rsplit(" ", 1)[0] for line in log.read_text().splitlines()] if log.exists() else []


@pytest.fixture
def plan(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.setattr(build, "_probe_in_worker", _stand_in)
    _PLAN.clear()
    _PLAN["log"] = tmp_path / "log.txt"
    yield _PLAN
    _PLAN.clear()


def test_a_probe_whose_worker_keeps_dying_fails_once_with_why(tmp_path: Path, plan: dict) -> None:
    project = load_project(_config(tmp_path, 3))
    plan["dying"] = 0
    results = sorted(build._run_locally(project, 2, False), key=lambda r: r.number)
    assert [(r.number, r.error) for r in results] == [
        (1, "its worker process died while building it"),
        (2, None),
        (3, None),
    ]
    assert results[0].label == project.probes[0].label and results[0].files == []
    starts = _starts(plan["log"])
    assert starts.count("start 0") == 2  # in the shared pool, then alone; then given up
    assert not any((tmp_path / "out").iterdir())


def test_a_probe_running_beside_a_dying_one_is_built_again_alone(tmp_path: Path, plan: dict) -> None:
    # probe 2 is still running in the other worker when probe 1's kills the pool: it comes back
    # lost too, and is built again in a pool of its own, where only its own death would fail it
    project = load_project(_config(tmp_path, 2))
    plan.update(dying=0, sleep=0.5)
    results = sorted(build._run_locally(project, 2, False), key=lambda r: r.number)
    assert [(r.number, r.error) for r in results] == [(1, "its worker process died while building it"), (2, None)]


def test_results_come_as_they_complete_each_probe_built_once(tmp_path: Path, plan: dict) -> None:
    project = load_project(_config(tmp_path, 2))
    flag = tmp_path / "released"
    plan.update(waiting=0, wait_for=flag)
    results = build._run_locally(project, 2, False)
    first = next(results)  # probe 2, while probe 1 still waits for it
    assert first.number == 2 and first.ok
    flag.touch()
    rest = list(results)
    assert [(r.number, r.error) for r in rest] == [(1, None)]
    assert sorted(_starts(plan["log"])) == ["start 0", "start 1"]


def test_at_most_jobs_workers_build_at_once(tmp_path: Path, plan: dict) -> None:
    project = load_project(_config(tmp_path, 4))
    plan["sleep"] = 0.2
    one = {r.label for r in build._run_locally(project, 1, False)}
    assert len(one) == 1  # one worker built all four
    two = {r.label for r in build._run_locally(project, 2, False)}
    assert len(two) == 2


def test_a_worker_uses_the_cache_when_asked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, restored_signals: None
) -> None:
    import numpy as np
    from conftest import write_exr

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    folder = tmp_path / "images"
    (folder / "out").mkdir(parents=True)
    write_exr(folder / "sky.exr", np.random.default_rng(5).random((16, 32, 3)).astype(np.float32))
    (folder / "shgen.toml").write_text(
        '[[probe]]\ninputs = ["sky.exr"]\noutputs = [{ lang = "glsl", path = "out/sky.glsl" }]\n'
    )
    project = load_project(folder / "shgen.toml")
    build._start_worker(project)
    assert build._probe_in_worker((0, False)).ok
    assert not list((tmp_path / "cache").rglob("*.json"))  # not asked: nothing remembered
    assert build._probe_in_worker((0, True)).ok
    assert len(list((tmp_path / "cache").rglob("*.json"))) == 1


def _sleeps(task: tuple[int, bool]) -> build.ProbeResult:
    """Probe 1 at once, probe 2 after a minute."""
    if task[0] == 1:
        time.sleep(60)
    return build.ProbeResult(task[0] + 1, "built")


def test_a_stopped_build_leaves_no_worker_running(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import multiprocessing

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    project = load_project(_config(tmp_path, 2))
    monkeypatch.setattr(build, "_probe_in_worker", _sleeps)
    results = build._run_locally(project, 2, False)
    assert next(results).number == 1  # probe 2's worker is still busy
    results.close()  # the build stops here, as on Ctrl-C
    deadline = time.monotonic() + 5
    while multiprocessing.active_children() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert multiprocessing.active_children() == []


def _dying_run_probe(project: object, probe: object, use_cache: bool) -> build.ProbeResult:
    """run_probe as a worker process sees it: probe 1 kills its worker, every time."""
    if probe.number == 1:  # type: ignore[attr-defined]
        os._exit(3)
    return build.ProbeResult(probe.number, probe.label)  # type: ignore[attr-defined]


def test_the_pools_a_lost_probe_is_rebuilt_in_are_set_up_as_workers(tmp_path: Path, monkeypatch) -> None:
    # the real _probe_in_worker runs here, which needs the project a worker is started with
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    project = load_project(_config(tmp_path, 3))
    monkeypatch.setattr(build, "run_probe", _dying_run_probe)
    results = sorted(build._run_locally(project, 2, False), key=lambda r: r.number)
    assert [(r.number, r.error) for r in results] == [(1, build.LOST), (2, None), (3, None)]


def _staged(task: tuple[int, bool]) -> build.ProbeResult:
    """Probe 1 kills its worker every time; probe 2 is slow the first time (so it is lost with
    the first pool) and, rebuilt alone, waits until the test has seen probe 1's failure; probe 3
    is quick. Each start is logged."""
    index = task[0]
    _log(f"start {index}")
    if index == 0:
        os._exit(3)
    if index == 1:
        flag = _PLAN["wait_for"]
        if _starts(_PLAN["log"]).count("start 1") == 1:  # type: ignore[arg-type]
            time.sleep(2.0)
        else:
            deadline = time.monotonic() + 20
            while not flag.exists() and time.monotonic() < deadline:  # type: ignore[union-attr]
                time.sleep(0.01)
            if not flag.exists():  # type: ignore[union-attr]
                return build.ProbeResult(2, "late", error="never released")
    return build.ProbeResult(index + 1, "built")


def test_lost_probes_are_rebuilt_jobs_at_a_time_each_said_as_it_completes(tmp_path: Path, plan: dict) -> None:
    project = load_project(_config(tmp_path, 3))
    flag = tmp_path / "released"
    plan["wait_for"] = flag
    build_probe = build._probe_in_worker
    try:
        build._probe_in_worker = _staged  # type: ignore[assignment]
        results = build._run_locally(project, 2, False)
        first = next(results)  # probe 1, failed alone while probe 2 waits beside it
        assert (first.number, first.error) == (1, build.LOST)
        time.sleep(0.5)  # time enough for a third pool's worker to have started, were there one
        assert "start 2" not in _starts(plan["log"])  # probe 3 not rebuilt yet: two pools at a time
        flag.touch()
        rest = sorted(results, key=lambda r: r.number)
    finally:
        build._probe_in_worker = build_probe  # type: ignore[assignment]
    assert [(r.number, r.error) for r in rest] == [(2, None), (3, None)]


def test_a_build_stopped_while_rebuilding_lost_probes_leaves_no_worker(tmp_path: Path, plan: dict) -> None:
    import multiprocessing

    project = load_project(_config(tmp_path, 3))
    plan["wait_for"] = tmp_path / "never"
    build_probe = build._probe_in_worker
    try:
        build._probe_in_worker = _staged  # type: ignore[assignment]
        results = build._run_locally(project, 2, False)
        assert next(results).number == 1  # failed alone; probe 2's pool still waits
        results.close()  # stopped here, as on Ctrl-C
    finally:
        build._probe_in_worker = build_probe  # type: ignore[assignment]
    deadline = time.monotonic() + 5
    while multiprocessing.active_children() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert multiprocessing.active_children() == []

"""What a local build worker does (shgen.commands.build), in this process: the suite's builds
run it in forked pool workers, where mutmut cannot see it. A worker ignores Ctrl-C and dies on
SIGTERM, writes the probe it built exactly as a one-process build writes it, and a probe whose
worker keeps dying is reported failed, once, with why."""

from __future__ import annotations

import os
import signal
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


def _dies(task: tuple[int, bool]) -> build.ProbeResult:
    os._exit(3)


def test_a_probe_whose_worker_keeps_dying_fails_once_with_why(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    project = load_project(_config(tmp_path, 3))
    monkeypatch.setattr(build, "_probe_in_worker", _dies)
    results = sorted(build._run_locally(project, 2, False), key=lambda r: r.number)
    assert [(r.number, r.label, r.error, r.files) for r in results] == [
        (probe.number, probe.label, "its worker process died while building it", []) for probe in project.probes
    ]
    assert not any((tmp_path / "out").iterdir())

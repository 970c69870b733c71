"""`shgen build` and `shgen check`: every probe of a project config, built into its files or
compared byte for byte with the files on disk.

A probe is built in memory (its coefficients loaded once, from a cache keyed by each input's
sha256 and the options where one exists) and its files are written together, so a failing
probe neither stops nor touches the others. Probes run here, in `--jobs` processes, or on a
dask.distributed cluster; the bytes are the same everywhere.
"""

from __future__ import annotations

import difflib
import json
import os
import signal
import sys
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TextIO

from shgen import diagnostics
from shgen.atomic import is_safe_text, write_files
from shgen.cache import cache_folder, cached_coefficients
from shgen.coefficients import CoefficientSet
from shgen.commands.emit import emit_files, refuse_before_work
from shgen.config import Probe, Project, check_writable, load_project
from shgen.errors import ShgenError
from shgen.inputs import DEFAULT_ORDER, ImageOptions
from shgen.reading import read_bytes


@dataclass
class ProbeResult:
    number: int
    label: str
    files: list[tuple[str, str]] = field(default_factory=list)  # (path from here, text)
    error: str | None = None
    warnings: list[str] = field(default_factory=list)
    written: bool = False  # the files are on disk already (written where the probe ran)

    def write(self) -> None:
        """All of the probe's files, or none (a failure to write fails the probe)."""
        if not self.ok or self.written:
            return
        try:
            write_files([(Path(path), text) for path, text in self.files])
            self.written = True
        except ShgenError as error:
            self.error, self.files = str(error), []
        self.files = [(path, "") for path, _ in self.files]  # the text need not travel back

    @property
    def ok(self) -> bool:
        return self.error is None


def run_probe(project: Project, probe: Probe, use_cache: bool) -> ProbeResult:
    """One probe, in memory: its files' paths (from here) and texts, or why it failed."""
    result = ProbeResult(probe.number, probe.label)
    diagnostics.discard()
    try:
        sources = [str(project.at(given)) for given in probe.inputs]
        cache = cache_folder() if use_cache else None
        loaded: dict[tuple[ImageOptions, int], CoefficientSet] = {}
        for output in probe.outputs:  # every output's rules, before any of its maps is read
            refuse_before_work(output.options)
        for output in probe.outputs:
            options = output.options
            coefficients = None
            if options.max_error is None:
                order = options.order or DEFAULT_ORDER
                key = (options.image, order)
                if key not in loaded:
                    loaded[key] = cached_coefficients(sources, order, options.image, cache)
                coefficients = loaded[key]
            emitted = emit_files(list(probe.inputs), output.path, options, coefficients, read_from=sources)
            for path, text in emitted.files():
                result.files.append((str(project.at(str(path))), text))
    except ShgenError as error:
        result.error = str(error)
    except MemoryError:
        result.error = "out of memory"
    except Exception as error:  # one probe's bug must not stop the others
        result.error = "internal error: " + _one_line(error)
    result.warnings = [line.removeprefix("shgen: ") for line in diagnostics.pending()]
    diagnostics.discard()
    return result


# Worker processes get the project once, not with every probe.
_WORKER_PROJECT: Project | None = None

SCHEDULER_TIMEOUT = 60.0  # seconds a cluster may have no worker before its probes fail


def _start_worker(project: Project) -> None:
    global _WORKER_PROJECT
    _WORKER_PROJECT = project
    # The parent decides when to stop: Ctrl-C reaches the whole process group, and a worker
    # that unwound on its own would leave the parent waiting for results that never come.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _probe_in_worker(task: tuple[int, bool]) -> ProbeResult:
    """A probe built and written by a local worker process: the writes (and their fsyncs)
    happen in parallel, and only the outcome travels back."""
    assert _WORKER_PROJECT is not None
    result = run_probe(_WORKER_PROJECT, _WORKER_PROJECT.probes[task[0]], task[1])
    result.write()
    return result


def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def capped_jobs(jobs: int) -> int:
    """--jobs, at most one process per core this process may run on (said when capped)."""
    cores = available_cores()
    if jobs > cores:
        diagnostics.note(f"--jobs {jobs} capped at {cores}: the cores this process may run on")
        return cores
    return jobs


def _failed(probe: Probe, why: str) -> ProbeResult:
    return ProbeResult(probe.number, probe.label, error=why)


LOST = "its worker process died while building it"


def _run_locally(project: Project, jobs: int, use_cache: bool) -> Iterator[ProbeResult]:
    """Probes on `jobs` forked workers. A worker that dies breaks the pool, and every probe the
    pool had not finished comes back lost (which of them killed the worker cannot be told):
    those are built again each in a pool of its own, so that only a probe that kills its worker
    a second time is reported failed. Stopping (Stopped, KeyboardInterrupt) kills every worker
    before it unwinds."""
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    context = multiprocessing.get_context("fork")
    lost: list[int] = []
    pool = ProcessPoolExecutor(jobs, mp_context=context, initializer=_start_worker, initargs=(project,))
    try:
        running = {pool.submit(_probe_in_worker, (index, use_cache)): index for index in range(len(project.probes))}
        while running:
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in done:
                index = running.pop(future)
                try:
                    result = future.result()
                except BrokenProcessPool:
                    lost.append(index)
                    continue
                yield result
    finally:
        _kill_workers(pool)
    # Alone, `jobs` at a time: a worker that dies now takes only its own probe with it.
    pools: dict[object, tuple[int, object]] = {}
    waiting = sorted(lost)
    try:
        while waiting or pools:
            while waiting and len(pools) < jobs:
                index = waiting.pop(0)
                alone = ProcessPoolExecutor(1, mp_context=context, initializer=_start_worker, initargs=(project,))
                pools[alone.submit(_probe_in_worker, (index, use_cache))] = (index, alone)
            done, _ = wait(pools, return_when=FIRST_COMPLETED)  # type: ignore[arg-type]
            for future in done:
                index, alone = pools.pop(future)
                _kill_workers(alone)
                try:
                    result = future.result()  # type: ignore[attr-defined]
                except BrokenProcessPool:
                    result = _failed(project.probes[index], LOST)
                yield result
    finally:
        for _, alone in pools.values():
            _kill_workers(alone)


def _kill_workers(pool: object) -> None:
    """End a process pool now: its workers killed, not waited for."""
    processes = dict(getattr(pool, "_processes", None) or {})
    for process in processes.values():
        if process.is_alive():
            process.kill()
    pool.shutdown(wait=False, cancel_futures=True)  # type: ignore[attr-defined]
    for process in processes.values():
        process.join(timeout=1)


def _quiet_distributed() -> None:
    """distributed logs whole tracebacks when a worker or the scheduler is lost: shgen says
    what happened in one line per probe instead."""
    import logging

    for name in ("distributed", "tornado", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL + 1)


def _one_line(error: BaseException) -> str:
    return " ".join(f"{type(error).__name__}: {error}".split())[:300]


def _run_on_dask(project: Project, use_cache: bool, scheduler: str, timeout: float) -> Iterator[ProbeResult]:
    """Probes on a dask.distributed cluster. Never waits without bound: a cluster with no worker
    for `timeout` seconds, or a scheduler that went away, fails the probes it still had."""
    try:
        from distributed import Client
        from distributed import wait as wait_for
    except ImportError:
        raise ShgenError("--scheduler needs dask.distributed: pip install 'shgen[dask]'") from None
    _quiet_distributed()
    try:
        client = Client(scheduler, timeout=min(timeout, 10.0))
    except Exception as error:  # distributed raises OSError or TimeoutError subclasses
        raise ShgenError(f"--scheduler {scheduler}: cannot reach the scheduler: {_one_line(error)}") from None
    try:
        try:
            client.wait_for_workers(1, timeout=timeout)
        except Exception:
            raise ShgenError(
                f"--scheduler {scheduler}: no worker joined the cluster in {timeout:g} s (--scheduler-timeout)"
            ) from None
        # A worker runs in its own folder, maybe on another machine sharing the files: the
        # probes travel with absolute paths, and their files come back named as here.
        remote = replace(project, path=project.path.resolve())
        futures = {client.submit(run_probe, remote, probe, use_cache, pure=False): probe for probe in remote.probes}
        pending = set(futures)
        without_workers = time.monotonic()
        while pending:
            try:
                done, pending = wait_for(list(pending), timeout=1.0, return_when="FIRST_COMPLETED")
            except Exception:  # the wait timed out: nothing finished this second
                done = set()
            for future in done:
                try:
                    yield _named_from_here(future.result(), remote, project)
                except Exception as error:  # the worker died with it, or the task could not run
                    yield _failed(futures[future], f"lost on the cluster: {_one_line(error)}")
            workers = _worker_count(client)
            lost = _cluster_lost(client, scheduler, timeout, workers, without_workers)
            if lost is None:
                without_workers = time.monotonic() if workers else without_workers
                continue
            for future in sorted(pending, key=lambda f: futures[f].number):
                yield _failed(futures[future], lost)
            pending = set()
    finally:
        _close_client(client)


def _named_from_here(result: ProbeResult, remote: Project, project: Project) -> ProbeResult:
    result.files = [(str(project.at(os.path.relpath(path, remote.folder))), text) for path, text in result.files]
    return result


def _worker_count(client: object) -> int:
    try:
        return len(client.scheduler_info().get("workers", {}))  # type: ignore[attr-defined]
    except Exception:
        return 0


def _cluster_lost(client: object, scheduler: str, timeout: float, workers: int, without_workers: float) -> str | None:
    """Why the cluster can no longer build the probes it has, or None while it still can."""
    if getattr(client, "status", "running") not in ("running", "connecting"):
        return f"the scheduler {scheduler} went away"
    if not workers and time.monotonic() - without_workers > timeout:
        return f"the cluster had no worker for {timeout:g} s (--scheduler-timeout)"
    return None


def _close_client(client: object) -> None:
    import contextlib

    with contextlib.suppress(Exception):  # a scheduler that is gone cannot be told anything
        client.close(timeout=2)  # type: ignore[attr-defined]


def probe_results(
    project: Project, jobs: int, use_cache: bool, scheduler: str | None, scheduler_timeout: float = SCHEDULER_TIMEOUT
) -> Iterator[ProbeResult]:
    """Every probe's result as it completes."""
    if scheduler:
        yield from _run_on_dask(project, use_cache, scheduler, scheduler_timeout)
        return
    jobs = min(capped_jobs(jobs), len(project.probes))
    if jobs <= 1:
        for probe in project.probes:
            yield run_probe(project, probe, use_cache)
        return
    yield from _run_locally(project, jobs, use_cache)


class Progress:
    """A progress bar on a terminal (rich), a plain line per probe otherwise, or nothing."""

    def __init__(self, total: int, quiet: bool, stream: TextIO) -> None:
        self.stream, self.quiet, self.bar = stream, quiet, None
        if not quiet and stream.isatty():
            try:
                from rich.progress import Progress as Bar

                self.bar = Bar(transient=True)
                self.task = self.bar.add_task("probes", total=total)
                self.bar.start()
            except ImportError:
                self.bar = None

    def step(self, line: str) -> None:
        if self.bar is not None:
            self.bar.advance(self.task)
        elif not self.quiet:
            print(f"shgen: {line}", file=self.stream, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _report(results: list[ProbeResult], project: Project, seconds: float, written: int, verb: str) -> dict:
    return {
        "config": str(project.path),
        "probes": len(results),
        "failed": sum(not r.ok for r in results),
        verb: written,
        "seconds": round(seconds, 3),
        "results": [
            {
                "probe": r.number,
                "label": r.label,
                "status": "ok" if r.ok else "failed",
                "files": [path for path, _ in r.files],
                "error": r.error,
                "warnings": r.warnings,
            }
            for r in sorted(results, key=lambda r: r.number)
        ],
    }


def _check_settings(
    jobs: object, scheduler: object, timeout: object, use_cache: object, output_format: object, quiet: object
) -> None:
    """The build's own settings, as the API may pass anything: each of its type and range."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or not 1 <= jobs <= 4096:
        raise ShgenError(f"jobs must be a whole number from 1 up, got {jobs!r}")
    if scheduler is not None and not (isinstance(scheduler, str) and scheduler and is_safe_text(scheduler)):
        raise ShgenError("scheduler must be an address such as tcp://host:8786")
    if isinstance(timeout, bool) or not isinstance(timeout, int | float) or not 0 < timeout <= 86400:
        raise ShgenError(f"--scheduler-timeout must be a number of seconds above 0 (at most a day), got {timeout!r}")
    for name, value in (("use_cache", use_cache), ("quiet", quiet)):
        if not isinstance(value, bool):
            raise ShgenError(f"{name} must be True or False, got {value!r}")
    if output_format not in ("text", "json"):
        raise ShgenError(f"output_format must be 'text' or 'json', got {output_format!r}")


def run_build(
    config: str | None,
    overrides: dict[str, object],
    *,
    jobs: int = 1,
    scheduler: str | None = None,
    scheduler_timeout: float = SCHEDULER_TIMEOUT,
    use_cache: bool = True,
    output_format: str = "text",
    quiet: bool = False,
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
) -> int:
    from shgen.config import find_config

    _check_settings(jobs, scheduler, scheduler_timeout, use_cache, output_format, quiet)
    stdout, stderr = stdout or sys.stdout, stderr or sys.stderr
    project = load_project(find_config(config), overrides)
    check_writable(project)
    started = time.perf_counter()
    progress = Progress(len(project.probes), quiet or output_format == "json", stderr)
    results: list[ProbeResult] = []
    written = 0
    try:
        for result in probe_results(project, jobs, use_cache, scheduler, scheduler_timeout):
            result.write()  # here, unless a local worker wrote them (dask workers never do)
            written += len(result.files) if result.ok else 0
            results.append(result)
            progress.step(f"{result.label}: {'wrote ' + str(len(result.files)) + ' files' if result.ok else 'FAILED'}")
    finally:
        progress.close()
    seconds = time.perf_counter() - started
    failures = [r for r in results if not r.ok]
    if output_format == "json":
        stdout.write(json.dumps(_report(results, project, seconds, written, "written"), indent=2) + "\n")
    else:
        for result in sorted(results, key=lambda r: r.number):
            for warning in result.warnings:
                print(f"shgen: {result.label}: {warning}", file=stderr)
        for failure in sorted(failures, key=lambda r: r.number):
            print(f"shgen: {failure.label}: error: {failure.error}", file=stderr)
        verdict = f", {len(failures)} failed" if failures else ""
        built = len(results) - len(failures)
        stdout.write(f"built {built} of {len(results)} probes ({written} files) in {seconds:.2f} s{verdict}\n")
    return 2 if failures else 0


def _diff(path: str, old: bytes | None, new: str) -> str:
    before = [] if old is None else old.decode("utf-8", errors="replace").splitlines(True)
    lines = difflib.unified_diff(before, new.splitlines(True), f"{path} (on disk)", f"{path} (regenerated)")
    return "".join(lines) if old is not None else f"--- {path}: missing\n"


def drifted_files(results: Iterable[ProbeResult]) -> Iterator[tuple[str, str]]:
    """(path, unified diff) of every file whose bytes differ from what the probe makes."""
    for result in results:
        for path, text in result.files:
            old: bytes | None = read_bytes(path, what="generated file") if os.path.lexists(path) else None
            if old != text.encode("utf-8"):
                yield path, _diff(path, old, text)


def run_check(
    config: str | None,
    overrides: dict[str, object],
    *,
    output_format: str = "text",
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
) -> int:
    """Regenerate every file in memory and compare bytes: 0 all match, 1 drift, 2 errors."""
    from shgen.config import find_config

    stdout, stderr = stdout or sys.stdout, stderr or sys.stderr
    project = load_project(find_config(config), overrides)
    results = list(probe_results(project, 1, True, None))
    failures = [r for r in results if not r.ok]
    drift = list(drifted_files(r for r in results if r.ok))
    fix = project.fix_command()
    if output_format == "json":
        report = {
            "config": str(project.path),
            "files": sum(len(r.files) for r in results),
            "drifted": [{"path": path, "diff": diff} for path, diff in drift],
            "failed": [{"probe": r.number, "label": r.label, "error": r.error} for r in failures],
            "fix": fix if drift else None,
        }
        stdout.write(json.dumps(report, indent=2) + "\n")
    else:
        for _, diff in drift:
            stdout.write(diff if diff.endswith("\n") else diff + "\n")
        for failure in failures:
            print(f"shgen: {failure.label}: error: {failure.error}", file=stderr)
        total = sum(len(r.files) for r in results)
        if drift:
            stdout.write(f"{len(drift)} of {total} files drifted; to fix: {fix}\n")
        elif not failures:
            stdout.write(f"all {total} files match {project.path}\n")
    if failures:
        return 2
    return 1 if drift else 0

"""`shgen build` and `shgen check`: every probe of a project config, built into its files or
compared byte for byte with the files on disk.

A probe is built in memory (its coefficients loaded once, from a cache keyed by each input's
sha256 and the options where one exists) and its files are written together, so a failing
probe neither stops nor touches the others. Probes run here, in `--jobs` processes, or on a
dask.distributed cluster; the bytes are the same everywhere.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import os
import shlex
import sys
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from shgen import diagnostics
from shgen.atomic import write_files
from shgen.coefficients import CoefficientSet, coefficient_file_text, read_coefficient_file
from shgen.commands.emit import emit_files
from shgen.config import Probe, Project, check_writable, load_project
from shgen.errors import ShgenError
from shgen.images import file_sha256
from shgen.inputs import DEFAULT_ORDER, ImageOptions, is_coefficient_file, load_coefficients
from shgen.version import __version__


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


def cache_folder() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "shgen" / "coefficients"


def _cached_coefficients(paths: list[str], order: int, image: ImageOptions, cache: Path | None) -> CoefficientSet:
    """load_coefficients, remembered by the inputs' sha256, the image options and the order."""
    if cache is None or is_coefficient_file(paths[0]):
        return load_coefficients(paths, order, image)
    digests = [file_sha256(Path(p)) for p in paths]
    key = "-".join([__version__, str(order), *digests, *(str(v) for v in image.values().values())])
    entry = cache / f"{hashlib.sha256(key.encode('utf-8')).hexdigest()[:32]}.json"
    if entry.is_file():
        try:
            stored = read_coefficient_file(entry, digests[0], paths[0])
            if stored.order == order:
                return stored.renamed(paths, digests)
        except ShgenError:
            pass  # a damaged entry is rebuilt below
    coefficients = load_coefficients(paths, order, image, digests)
    try:
        entry.parent.mkdir(parents=True, exist_ok=True)
        write_files([(entry, coefficient_file_text(coefficients))])
    except (OSError, ShgenError):
        pass  # a cache that cannot be written only costs time
    return coefficients


def run_probe(project: Project, probe: Probe, use_cache: bool) -> ProbeResult:
    """One probe, in memory: its files' paths (from here) and texts, or why it failed."""
    result = ProbeResult(probe.number, probe.label)
    diagnostics.discard()
    try:
        sources = [str(project.at(given)) for given in probe.inputs]
        cache = cache_folder() if use_cache else None
        loaded: dict[tuple[ImageOptions, int], CoefficientSet] = {}
        for output in probe.outputs:
            options = output.options
            coefficients = None
            if options.max_error is None:
                order = options.order or DEFAULT_ORDER
                key = (options.image, order)
                if key not in loaded:
                    loaded[key] = _cached_coefficients(sources, order, options.image, cache)
                coefficients = loaded[key]
            emitted = emit_files(list(probe.inputs), output.path, options, coefficients, read_from=sources)
            for path, text in emitted.files():
                result.files.append((str(project.at(str(path))), text))
    except ShgenError as error:
        result.error = str(error)
    except MemoryError:
        result.error = "out of memory"
    except Exception as error:  # one probe's bug must not stop the others
        result.error = "internal error: " + " ".join(f"{type(error).__name__}: {error}".split())[:300]
    result.warnings = [line.removeprefix("shgen: ") for line in diagnostics.pending()]
    diagnostics.discard()
    return result


# Worker processes get the project once, not with every probe.
_WORKER_PROJECT: Project | None = None


def _start_worker(project: Project) -> None:
    global _WORKER_PROJECT
    _WORKER_PROJECT = project


def _probe_in_worker(task: tuple[int, bool]) -> ProbeResult:
    """A probe built and written by a local worker process: the writes (and their fsyncs)
    happen in parallel, and only the outcome travels back."""
    assert _WORKER_PROJECT is not None
    result = run_probe(_WORKER_PROJECT, _WORKER_PROJECT.probes[task[0]], task[1])
    result.write()
    return result


def _run_on_dask(project: Project, use_cache: bool, scheduler: str) -> Iterator[ProbeResult]:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise ShgenError("--scheduler needs dask.distributed: pip install 'shgen[dask]'") from None
    try:
        client = Client(scheduler, timeout=10)
    except Exception as error:  # distributed raises OSError or TimeoutError subclasses
        raise ShgenError(f"--scheduler {scheduler}: cannot reach the scheduler: {error}") from None
    with client:
        futures = [client.submit(run_probe, project, probe, use_cache, pure=False) for probe in project.probes]
        for future in as_completed(futures):
            yield future.result()


def probe_results(project: Project, jobs: int, use_cache: bool, scheduler: str | None) -> Iterator[ProbeResult]:
    """Every probe's result as it completes."""
    if scheduler:
        yield from _run_on_dask(project, use_cache, scheduler)
        return
    if jobs <= 1 or len(project.probes) == 1:
        for probe in project.probes:
            yield run_probe(project, probe, use_cache)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    context = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(jobs, mp_context=context, initializer=_start_worker, initargs=(project,)) as pool:
        tasks = [(index, use_cache) for index in range(len(project.probes))]
        chunk = max(1, len(tasks) // (8 * jobs))
        yield from pool.map(_probe_in_worker, tasks, chunksize=min(chunk, 32))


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


def run_build(
    config: str | None,
    overrides: dict[str, object],
    *,
    jobs: int = 1,
    scheduler: str | None = None,
    use_cache: bool = True,
    output_format: str = "text",
    quiet: bool = False,
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
) -> int:
    from shgen.config import find_config

    stdout, stderr = stdout or sys.stdout, stderr or sys.stderr
    project = load_project(find_config(config), overrides)
    check_writable(project)
    started = time.perf_counter()
    progress = Progress(len(project.probes), quiet or output_format == "json", stderr)
    results: list[ProbeResult] = []
    written = 0
    try:
        for result in probe_results(project, jobs, use_cache, scheduler):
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
            try:
                old: bytes | None = Path(path).read_bytes()
            except FileNotFoundError:
                old = None
            except OSError as error:
                raise ShgenError(f"{path}: cannot read: {error.strerror or error}") from None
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
    fix = " ".join(shlex.quote(word) for word in project.fix_command().split(" "))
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

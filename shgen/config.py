"""A project config: `shgen.toml`, or `[tool.shgen]` in pyproject.toml.

    [defaults]                 # every probe inherits these
    order = 3
    quantity = "radiance"

    [[probe]]
    inputs = ["forest.exr"]    # relative to the config file's folder
    max-error = 0.05           # any option, by its command-line name
    outputs = [
        { lang = "glsl-es", path = "headers/forest.glsl", precision = "medium" },
        { lang = "hlsl", path = "headers/forest.hlsl", name = "forestSH" },
    ]

Keys are the command line's long option names; an unknown key is refused with its place and
the nearest valid key. Options given on the command line override the file.
"""

from __future__ import annotations

import contextlib
import shlex
import tomllib
from dataclasses import dataclass
from pathlib import Path

from shgen.atomic import Output, check_outputs, check_safe_text, identity, shown
from shgen.commands.emit import EmitOptions, planned_outputs
from shgen.errors import ShgenError
from shgen.languages import LANGUAGES
from shgen.optionset import nearest
from shgen.reading import CONFIG_LIMIT, check_regular, read_text

CONFIG_FILE = "shgen.toml"
_TOP_KEYS = ("defaults", "probe")
_PROBE_KEYS = ("inputs", "outputs")
_OUTPUT_KEYS = ("path",)


@dataclass(frozen=True)
class ProbeOutput:
    path: str  # as the config writes it, relative to its folder
    options: EmitOptions


@dataclass(frozen=True)
class Probe:
    number: int  # 1-based, in the file's order
    inputs: tuple[str, ...]  # as the config writes them
    outputs: tuple[ProbeOutput, ...]

    @property
    def label(self) -> str:
        return f"probe {self.number} ({' '.join(Path(i).name for i in self.inputs)})"


@dataclass(frozen=True)
class Project:
    path: Path  # the config file
    probes: tuple[Probe, ...]

    @property
    def folder(self) -> Path:
        return self.path.parent

    def at(self, given: str) -> Path:
        """A path the config names, from here."""
        return Path(given) if Path(given).is_absolute() else self.folder / given

    def fix_command(self) -> str:
        """The command that rewrites the drifted files, quoted for a POSIX shell (a path with a
        space stays one word)."""
        return shlex.join(["shgen", "build", "--config", str(self.path)])


def find_config(given: str | None) -> Path:
    if given is not None:
        check_safe_text(given, "--config path")
        path = Path(given)
        check_regular(path)
        return path
    for candidate in (Path(CONFIG_FILE), Path("pyproject.toml")):
        if candidate.is_file() and (candidate.name == CONFIG_FILE or "[tool.shgen]" in _read(candidate)):
            return candidate
    raise ShgenError(f"no {CONFIG_FILE} here (nor [tool.shgen] in pyproject.toml); name one with --config FILE")


def _read(path: Path) -> str:
    return read_text(path, CONFIG_LIMIT, "config")


def _table(value: object, where: str) -> dict[str, object]:
    if not isinstance(value, dict):
        raise ShgenError(f"{where}: expected a table, got {type(value).__name__}")
    return value


def _strings(value: object, where: str) -> tuple[str, ...]:
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, list) or not items or not all(isinstance(i, str) and i for i in items):
        raise ShgenError(f"{where}: expected a path or a list of paths")
    return tuple(items)


def load_project(path: Path, overrides: dict[str, object] | None = None) -> Project:
    """The probes of a config file, every option checked; `overrides` (destination name ->
    value, from the command line) win over the file."""
    try:
        document = tomllib.loads(_read(path))
    except tomllib.TOMLDecodeError as error:
        raise ShgenError(f"{path}: not valid TOML: {error}") from None
    except RecursionError:
        raise ShgenError(f"{path}: not valid TOML: nested too deeply") from None
    if path.name == "pyproject.toml":
        document = _table(_table(document.get("tool", {}), f"{path}: [tool]").get("shgen", {}), f"{path}: [tool.shgen]")
    for key in document:
        if key not in _TOP_KEYS:
            raise ShgenError(f"{path}: unknown key {key!r} at the top level{nearest(key, list(_TOP_KEYS))}")
    defaults = EmitOptions.read_settings(
        _table(document.get("defaults", {}), f"{path}: [defaults]"), f"{path}: [defaults]"
    )
    raw_probes = document.get("probe", [])
    if not isinstance(raw_probes, list) or not raw_probes:
        raise ShgenError(f"{path}: no [[probe]] tables: a config builds at least one probe")
    probes = [_probe(path, number, raw, defaults, overrides or {}) for number, raw in enumerate(raw_probes, 1)]
    project = Project(path, tuple(probes))
    _check_paths(project)
    return project


def _probe(path: Path, number: int, raw: object, defaults: dict[str, object], overrides: dict[str, object]) -> Probe:
    where = f"{path}: probe {number}"
    table = _table(raw, where)
    settings = EmitOptions.read_settings(table, where, extra=_PROBE_KEYS)
    if "inputs" not in table:
        raise ShgenError(f"{where}: no 'inputs'")
    inputs = _strings(table["inputs"], f"{where}: inputs")
    raw_outputs = table.get("outputs")
    if not isinstance(raw_outputs, list) or not raw_outputs:
        raise ShgenError(f"{where}: 'outputs' must list at least one {{ lang = ..., path = ... }} table")
    outputs = []
    for index, item in enumerate(raw_outputs, 1):
        place = f"{where}, output {index}"
        output_table = _table(item, place)
        if "path" not in output_table or not isinstance(output_table["path"], str) or not output_table["path"]:
            raise ShgenError(f"{place}: no 'path'")
        chosen = {**defaults, **settings, **EmitOptions.read_settings(output_table, place, extra=_OUTPUT_KEYS)}
        chosen.update(overrides)
        if chosen.get("lang") is None:
            raise ShgenError(f"{place}: no 'lang' (one of {', '.join(LANGUAGES)})")
        outputs.append(ProbeOutput(str(output_table["path"]), EmitOptions.from_values(chosen)))
    return Probe(number, inputs, tuple(outputs))


def planned(project: Project, output: ProbeOutput) -> list[Output]:
    """The files one output writes (emit's own plan), at their paths from here."""
    return [
        file._replace(path=project.at(str(file.path)), option="output" if file.option == "-o" else "constants")
        for file in planned_outputs(output.path, output.options)
    ]


def check_writable(project: Project) -> None:
    """Before a build: every input path is safe, every output's folder exists (the build makes
    the ones its outputs name, as build tools do, and takes them away again if the check fails)
    and is writable, and no output is an input or another output."""
    inputs = [project.path, *(project.at(given) for probe in project.probes for given in probe.inputs)]
    files = [file for probe in project.probes for output in probe.outputs for file in planned(project, output)]
    made = _make_folders(sorted({file.path.parent for file in files if str(file.path.parent)}))
    try:
        check_outputs(files, inputs)
    except ShgenError:
        for folder in reversed(made):
            with contextlib.suppress(OSError):
                folder.rmdir()  # only while still empty
        raise


def _make_folders(folders: list[Path]) -> list[Path]:
    """Make each missing folder (and its missing parents); the ones made, parents first."""
    made: list[Path] = []
    for folder in folders:
        missing = [folder, *folder.parents]
        missing = [path for path in missing if str(path) not in ("", ".") and not path.exists()]
        for path in reversed(missing):
            try:
                path.mkdir()
            except FileExistsError:
                continue
            except OSError as error:
                for earlier in reversed(made):
                    with contextlib.suppress(OSError):
                        earlier.rmdir()
                raise ShgenError(
                    f"cannot make the output folder {shown(str(path))}: {error.strerror or error}"
                ) from None
            made.append(path)
    return made


def _check_paths(project: Project) -> None:
    """No two outputs write one file (said with the probes that do)."""
    owners: dict[tuple[object, ...], str] = {}
    for probe in project.probes:
        for output in probe.outputs:
            for file in planned(project, output):
                key = identity(file.path)
                if key in owners:
                    raise ShgenError(
                        f"{project.path}: {probe.label} and {owners[key]} both write {shown(str(file.path))}"
                    )
                owners[key] = probe.label

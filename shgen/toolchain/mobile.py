"""Mesa's own compilers for the mobile GPUs shgen is for: ir3 (freedreno, Adreno) and Bifrost /
Valhall (panfrost, Mali), as the Linux drivers on those GPUs compile, run from the standalone
tools that scripts/mobile_compilers.sh builds from Debian's Mesa 22.3.6 with shgen's patch.

A shader pair (GLSL ES 3.00 vertex and fragment stages) goes in; the fragment stage's figures
come out, read from the lines the tools print (ir3's `; FRAG prog` summary, panfrost's
`SHADER-DB:` line). Nothing here knows what the shader computes.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import stat
import subprocess
import tempfile
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from shgen.errors import ShgenError
from shgen.toolchain.tools import ToolFailure, tool_digest
from shgen.userdirs import cache_root

MESA_VERSION = "22.3.6"
PATCH = Path(__file__).with_name(f"mesa-{MESA_VERSION}.patch")
BUILD_COMMAND = "bash scripts/setup.sh --mobile-compilers"
COMPILE_SECONDS = 60.0  # a compile that runs longer is stopped: these tools take milliseconds


@dataclass(frozen=True)
class MobileGpu:
    """One GPU the tools compile for: which tool, its arguments, and the figures it reports."""

    name: str  # what --gpu calls it
    title: str
    tool: str
    arguments: tuple[str, ...]
    metrics: tuple[str, ...]  # the fragment stage's figures, in the order tables show them
    family: str  # "ir3", "bifrost" or "valhall": which summary line the tool prints
    shares: tuple[str, ...] = ()  # the pipes' cycles, of which `cycles` is the largest

    @property
    def counts(self) -> tuple[str, ...]:
        """The figures that are whole numbers."""
        return tuple(m for m in self.metrics if m != "cycles" and m not in self.shares)

    def identity(self) -> str:
        """What the figures depend on besides the shader: the tool itself (its bytes' digest),
        its build recipe and its arguments."""
        digest = tool_digest(compilers_folder() / self.tool)
        return f"mesa {MESA_VERSION} patch {patch_digest()} {self.tool} {digest} {' '.join(self.arguments)}"


_IR3 = ("instructions", "nops", "cat3", "half_registers", "full_registers", "constlen")
_BIFROST_SHARES = ("arith_cycles", "texture", "vary", "ldst")
_VALHALL_SHARES = ("fma", "cvt", "sfu", "v", "t", "ls")
GPUS: dict[str, MobileGpu] = {
    gpu.name: gpu
    for gpu in (
        MobileGpu("adreno-630", "Adreno 630", "ir3_compiler", ("-g", "630"), _IR3, "ir3"),
        MobileGpu(
            "mali-g52",
            "Mali-G52 (Bifrost)",
            "bifrost_compiler",
            ("--gpu=G52", "compile"),
            ("cycles", *_BIFROST_SHARES, "instructions", "threads", "spills"),
            "bifrost",
            _BIFROST_SHARES,
        ),
        MobileGpu(
            "mali-g57",
            "Mali-G57 (Valhall)",
            "bifrost_compiler",
            ("--gpu=G57", "compile"),
            ("cycles", *_VALHALL_SHARES, "instructions", "threads", "spills"),
            "valhall",
            _VALHALL_SHARES,
        ),
    )
}
FIGURE_MOST = 1e9  # no figure of a shader this size comes near it


def check_figures(gpu: MobileGpu, figures: dict[str, float]) -> str | None:
    """Why these cannot be the GPU's figures for a shader, or None: exactly its figures, each
    finite, from 0 to FIGURE_MOST, the counts whole, and the cycles the largest share (as the
    compiler computes them; it prints six decimals)."""
    if set(figures) != set(gpu.metrics):
        return "not the figures this GPU reports"
    if not all(type(v) in (int, float) and math.isfinite(v) and 0 <= v < FIGURE_MOST for v in figures.values()):
        return "a figure out of range"
    if not all(float(figures[m]).is_integer() for m in gpu.counts):
        return "a count that is not a whole number"
    if gpu.shares and abs(figures["cycles"] - max(figures[m] for m in gpu.shares)) > 2e-6:
        return "cycles that are not the largest share"
    return None


@lru_cache(maxsize=1)
def patch_digest() -> str:
    """The first 16 hex digits of the patch's sha256: the build folder's name carries them."""
    return hashlib.sha256(PATCH.read_bytes()).hexdigest()[:16]


def compilers_folder() -> Path:
    """Where scripts/mobile_compilers.sh puts the tools (the same rule, kept in step)."""
    return cache_root() / "shgen" / f"mesa-{MESA_VERSION}-{patch_digest()}"


def _trusted_tool(path: Path) -> str | None:
    """Why a tool in the cache must not be run, or None: it must be a regular executable file
    owned by this user (or root) that no one else may write, in a folder no one else may write."""
    try:
        status = os.lstat(path)
        folder = os.lstat(path.parent)
    except OSError:
        return "it is not there"
    if not stat.S_ISREG(status.st_mode) or not status.st_mode & stat.S_IXUSR:
        return "it is not an executable file"
    for item in (status, folder):
        if item.st_uid not in (os.getuid(), 0) or item.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
            return "it or its folder may be written by another user"
    return None


def missing_reason(gpus: tuple[MobileGpu, ...] | None = None) -> str | None:
    """None when the tools these GPUs (default: all) need are built and safe to run; otherwise
    one line saying why not and how to build them."""
    for tool in sorted({gpu.tool for gpu in (GPUS.values() if gpus is None else gpus)}):
        why = _trusted_tool(compilers_folder() / tool)
        if why:
            return f"Mesa's {tool} is not usable ({why}); build it with `{BUILD_COMMAND}`"
    return None


def tool_path(gpu: MobileGpu) -> Path:
    why = missing_reason((gpu,))
    if why:
        raise ShgenError(f"costs on {gpu.title} need Mesa's mobile compilers: {why}")
    return compilers_folder() / gpu.tool


def run_compiler(gpu: MobileGpu, vertex: str, fragment: str, debug: str = "shaderdb") -> tuple[str, str]:
    """Compile the pair for the GPU in a folder of its own (bifrost_compiler writes its binaries
    there); the tool's stdout and stderr. ToolFailure when it rejects the shaders."""
    tool = tool_path(gpu)
    with tempfile.TemporaryDirectory(prefix="shgen-mobile-") as temporary:
        folder = Path(temporary)
        (folder / "shader.vert").write_text(vertex, encoding="utf-8")
        (folder / "shader.frag").write_text(fragment, encoding="utf-8")
        environment = {"PATH": "/usr/bin:/bin", "LC_ALL": "C", "BIFROST_MESA_DEBUG": debug}
        try:
            completed = subprocess.run(
                [str(tool), *gpu.arguments, "shader.vert", "shader.frag"],
                cwd=folder,
                env=environment,
                capture_output=True,
                timeout=COMPILE_SECONDS,
                check=False,
            )
        except subprocess.TimeoutExpired:
            raise ToolFailure(f"{gpu.tool} ran past {COMPILE_SECONDS:g} s") from None
    stdout = completed.stdout.decode("utf-8", errors="replace")
    stderr = completed.stderr.decode("utf-8", errors="replace")
    if completed.returncode != 0:
        raise ToolFailure(f"{gpu.tool} failed ({completed.returncode}): {_last_lines(stdout + stderr)}")
    return stdout, stderr


def _last_lines(text: str) -> str:
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return " / ".join(lines[-3:])[:400]


_IR3_SUMMARY = re.compile(
    r"^; FRAG prog \d+/\d+: (?P<instructions>\d+) instr, (?P<nops>\d+) nops, .*$"
    r"|^; FRAG prog \d+/\d+: \d+ last-baryf, (?P<half>-?\d+) half, (?P<full>-?\d+) full, (?P<constlen>\d+) constlen$"
    r"|^; FRAG prog \d+/\d+: \d+ cat0, \d+ cat1, \d+ cat2, (?P<cat3>\d+) cat3,.*$",
    re.MULTILINE,
)
_NUMBER = r"(-?\d+(?:\.\d+)?)"
_BIFROST_LINE = re.compile(
    rf"^SHADER-DB: MESA_SHADER_FRAGMENT shader: (\d+) inst, \d+ tuples, \d+ clauses, {_NUMBER} cycles,"
    rf" {_NUMBER} arith, {_NUMBER} texture, {_NUMBER} vary, {_NUMBER} ldst, \d+ quadwords, (\d+) threads,"
    r".*? (\d+):(\d+) spills:fills$",
    re.MULTILINE,
)
_VALHALL_LINE = re.compile(
    rf"^SHADER-DB: MESA_SHADER_FRAGMENT shader: (\d+) inst, {_NUMBER} cycles, {_NUMBER} fma, {_NUMBER} cvt,"
    rf" {_NUMBER} sfu, {_NUMBER} v, {_NUMBER} t, {_NUMBER} ls, \d+ quadwords, (\d+) threads, \d+ loops,"
    r" (\d+):(\d+) spills:fills$",
    re.MULTILINE,
)
_SHADER_DB_LINES = {"bifrost": _BIFROST_LINE, "valhall": _VALHALL_LINE}


def parse_figures(gpu: MobileGpu, stdout: str, stderr: str) -> dict[str, float]:
    """The fragment stage's figures from the tool's output; ToolFailure when they are not there
    (a tool that prints something else is not the tool this was written for)."""
    figures: dict[str, float] = {}
    if gpu.family == "ir3":
        for match in _IR3_SUMMARY.finditer(stdout):
            found = {name: value for name, value in match.groupdict().items() if value is not None}
            for name, value in found.items():
                key = {"half": "half_registers", "full": "full_registers"}.get(name, name)
                figures[key] = max(int(value), 0)  # ir3 prints -1 + 1 = 0 registers as 0
    else:  # Bifrost and Valhall: one SHADER-DB line, the pipes' shares in gpu.shares' order
        match = _last_match(_SHADER_DB_LINES[gpu.family], stderr)
        if match:
            instructions, cycles, *shares, threads, spills, fills = match.groups()
            figures = {"cycles": float(cycles), **dict(zip(gpu.shares, map(float, shares), strict=True))}
            figures.update(instructions=int(instructions), threads=int(threads), spills=int(spills) + int(fills))
    why = check_figures(gpu, figures)
    if why:
        raise ToolFailure(f"{gpu.tool} printed no usable fragment-stage summary for {gpu.title} ({why})")
    return {name: figures[name] for name in gpu.metrics}


def _last_match(pattern: re.Pattern[str], text: str) -> re.Match[str] | None:
    matches = list(pattern.finditer(text))
    return matches[-1] if matches else None


def fragment_figures(gpu: MobileGpu, vertex: str, fragment: str) -> dict[str, float]:
    """The fragment stage's figures on the GPU (instructions, cycles, registers: gpu.metrics)."""
    stdout, stderr = run_compiler(gpu, vertex, fragment)
    return parse_figures(gpu, stdout, stderr)


def disassembly(gpu: MobileGpu, vertex: str, fragment: str) -> str:
    """The fragment stage's machine code as the tool disassembles it (for the tests that check
    the tools against shaders whose code is known)."""
    stdout, _ = run_compiler(gpu, vertex, fragment, debug="shaders")
    marker = "; FRAG: NIR compiler" if gpu.family == "ir3" else "shader: MESA_SHADER_FRAGMENT"
    _, found, fragment_part = stdout.rpartition(marker)
    if not found:
        raise ToolFailure(f"{gpu.tool} printed no fragment-stage code for {gpu.title}")
    return fragment_part

"""External programs the checks need, with the install hint given when one is missing."""

from __future__ import annotations

import atexit
import contextlib
import hashlib
import os
import shutil
import subprocess
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path

from shgen.errors import ShgenError
from shgen.userdirs import cache_root

INSTALL_HINTS = {
    "glslangValidator": "apt-get install glslang-tools",
    "spirv-cross": "apt-get install spirv-cross",
    "spirv-opt": "apt-get install spirv-tools",
    "spirv-dis": "apt-get install spirv-tools",
    "g++": "apt-get install g++",
    "bwrap": "apt-get install bubblewrap",
}


def quick_software_compiles() -> None:
    """Before a software driver loads (llvmpipe for GL, lavapipe for Vulkan): compile shaders
    without LLVM's optimising passes. A check runs each program once over a few hundred
    normals, so compiling is nearly all its cost, and the passes made it three times longer
    (a packed snippet's program: 0.39 s with them, 0.12 s without). They also compile for
    4-wide vectors, not the 8 of AVX2: half the code to generate, and a program reading
    uniforms compiled in half the time (eight packed functions: 0.33 s, not 0.60 s). The
    values are float32 either way, bit for bit the same (the 720 programs of the test matrix's
    equirect half compared); a setting the user made stays, and a hardware driver ignores the
    flags and the width.

    Mesa's shader cache keys llvmpipe's programs by the optimising flags but not by the vector
    width (seen here: a program cached 8-wide is found again by a 4-wide driver), so shgen's
    Mesa programs are cached apart, in its own cache folder (a hardware driver's too, keyed
    soundly, only in another folder); a user who chose a cache folder (MESA_SHADER_CACHE_DIR, or
    the older MESA_GLSL_CACHE_DIR) or a width keeps their choice, and Mesa's defaults for the
    rest."""
    os.environ.setdefault("GALLIVM_PERF", "nopt")
    chosen = ("LP_NATIVE_VECTOR_WIDTH", "MESA_SHADER_CACHE_DIR", "MESA_GLSL_CACHE_DIR")
    if not any(name in os.environ for name in chosen):
        folder = cache_root() / "shgen" / "mesa-shaders-4-wide"
        with contextlib.suppress(OSError):  # no folder: Mesa caches nothing, which costs only time
            folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        os.environ["MESA_SHADER_CACHE_DIR"] = str(folder)
        os.environ["LP_NATIVE_VECTOR_WIDTH"] = "128"


class ToolFailure(Exception):
    """A tool ran and rejected its input (a compile error): a validation failure, not bad usage."""


def require(program: str) -> str:
    found = shutil.which(program)
    if found is None:
        raise ShgenError(f"{program} not found on PATH: install it ({INSTALL_HINTS.get(program, program)})")
    return found


def run_tool(arguments: list[str], *, stdin: bytes | None = None) -> bytes:
    """Run a tool; its output on success, ToolFailure with its own message otherwise."""
    completed = subprocess.run([require(arguments[0]), *arguments[1:]], input=stdin, capture_output=True, check=False)
    if completed.returncode != 0:
        message = (completed.stdout + completed.stderr).decode(errors="replace").strip()
        raise ToolFailure(f"{Path(arguments[0]).name} failed: {message}")
    return completed.stdout


_closers: list[Callable[[], None]] = []


def close_at_exit(close: Callable[[], None]) -> None:
    """A helper process to end when shgen does: at interpreter exit, and in `close_all`, which
    the command line calls before its fast exit (os._exit runs no atexit handlers)."""
    _closers.append(close)
    atexit.register(close)


def close_all() -> None:
    while _closers:
        close = _closers.pop()
        atexit.unregister(close)
        with contextlib.suppress(Exception):  # a helper that is already gone needs no closing
            close()


# A tool's digest keys the cost caches: the figures depend on the tool's very bytes.
@lru_cache(maxsize=16)
def _file_digest(path: Path, size: int, modified: int) -> str:
    del size, modified  # the key: a tool rebuilt in place is digested anew
    with open(path, "rb") as handle:
        return hashlib.file_digest(handle, "sha256").hexdigest()[:32]


def tool_digest(path: Path) -> str:
    status = os.stat(path)
    return _file_digest(path, status.st_size, status.st_mtime_ns)

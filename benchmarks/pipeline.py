"""Pipeline speed and memory, as ratios and per-second rates (docs/benchmarks.md):

1. a whole-process `shgen bake` of a 2048x1024 float EXR at order 3, against a process that only
   reads the file with OpenImageIO (medians of 21 runs each, interleaved);
2. the peak resident size of `shgen bake` on an 8192x4096 float EXR and an 8-bit PNG of the same
   size, against their float32 decoded size (384 MiB);
3. `shgen build --jobs 2` of 1000 probes (128x64 EXR each, order 3, GLSL ES and HLSL outputs).

Run: .venv/bin/python benchmarks/pipeline.py [--quick]   (--quick: 200 probes, no 8K images)
Each shgen process runs with its bytecode compiled, as an installed package does.
"""

from __future__ import annotations

import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import OpenImageIO as oiio

ROOT = Path(__file__).resolve().parent.parent
PYTHON = sys.executable
SHGEN = [PYTHON, "-m", "shgen"]


def write(path: Path, pixels: np.ndarray, kind=oiio.FLOAT) -> Path:
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], pixels.shape[2], kind)
    output = oiio.ImageOutput.create(str(path))
    assert output is not None and output.open(str(path), spec)
    assert output.write_image(pixels)
    output.close()
    return path


def seconds(commands: list[list[str]], repeats: int = 21) -> list[float]:
    """Median wall time of each command, the commands run in turn (interleaved), so that the
    machine's drift touches them alike."""
    times: list[list[float]] = [[] for _ in commands]
    for _ in range(repeats):
        for command, measured in zip(commands, times, strict=True):
            start = time.perf_counter()
            subprocess.run(command, check=True, capture_output=True)
            measured.append(time.perf_counter() - start)
    return [statistics.median(measured) for measured in times]


def peak_mib(command: list[str]) -> float:
    """Peak resident size of one child process, in MiB (a fresh wrapper per measurement)."""
    probe = (
        "import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True, capture_output=True);"
        " print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
    )
    output = subprocess.run([PYTHON, "-c", probe, *command], check=True, capture_output=True, text=True).stdout
    return int(output.strip()) / 1024.0


def bake_ratio(folder: Path) -> dict[str, float]:
    source = oiio.ImageBuf(str(ROOT / "samples" / "forest.exr"))
    resized = oiio.ImageBufAlgo.resize(source, roi=oiio.ROI(0, 2048, 0, 1024, 0, 1, 0, 3))
    path = folder / "forest2048.exr"
    resized.write(str(path))
    read = [PYTHON, "-c", f"import OpenImageIO as o; i = o.ImageInput.open({str(path)!r}); i.read_image(); i.close()"]
    bake = [*SHGEN, "bake", str(path), "--order", "3", "-o", str(folder / "b.json")]
    read_s, bake_s = seconds([read, bake])
    return {"read_only_s": read_s, "bake_s": bake_s, "ratio": bake_s / read_s}


def memory(folder: Path) -> dict[str, float]:
    rng = np.random.default_rng(1)
    pixels = (rng.random((4096, 8192, 3)) * 2).astype(np.float32)
    exr = write(folder / "big.exr", pixels)
    png = write(folder / "big.png", (pixels * 100).astype(np.uint8), oiio.UINT8)
    decoded = 8192 * 4096 * 3 * 4 / 2**20
    found = {"decoded_mib": decoded}
    for name, path in (("exr", exr), ("png", png)):
        found[f"{name}_peak_mib"] = peak_mib([*SHGEN, "bake", str(path), "-o", str(folder / f"{name}.json")])
        found[f"{name}_ratio"] = found[f"{name}_peak_mib"] / decoded
    return found


def build_rate(folder: Path, probes: int) -> dict[str, float]:
    rng = np.random.default_rng(2)
    lines = ["[defaults]", "order = 3", ""]
    for k in range(probes):
        smooth = 1.0 + 0.5 * rng.random((1, 1, 3)) + 0.2 * rng.random((64, 128, 3))
        write(folder / f"p{k}.exr", smooth.astype(np.float32))
        lines += [
            "[[probe]]",
            f'inputs = ["p{k}.exr"]',
            f'outputs = [{{ lang = "glsl-es", path = "out/p{k}.glsl" }}, {{ lang = "hlsl", path = "out/p{k}.hlsl" }}]',
            "",
        ]
    (folder / "out").mkdir()
    config = folder / "shgen.toml"
    config.write_text("\n".join(lines))
    command = [*SHGEN, "build", "--config", str(config), "--jobs", "2", "--no-cache", "--quiet"]
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    elapsed = time.perf_counter() - start
    return {"probes": probes, "seconds": elapsed, "probes_per_second": probes / elapsed}


def main() -> None:
    quick = "--quick" in sys.argv
    # As an installed package is: with its bytecode compiled (this machine's environment sets
    # PYTHONDONTWRITEBYTECODE, which would otherwise recompile shgen in every process).
    subprocess.run([PYTHON, "-m", "compileall", "-q", str(ROOT / "shgen")], check=True)
    with tempfile.TemporaryDirectory(prefix="shgen-bench-") as temporary:
        folder = Path(temporary)
        report: dict[str, object] = {"bake": bake_ratio(folder)}
        if not quick:
            report["memory"] = memory(folder)
        report["build"] = build_rate(folder, 200 if quick else 1000)
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    main()

"""Bake time against the time OpenImageIO alone takes to read the same file, in one run.

    .venv/bin/python benchmarks/bake_speed.py

Inputs are made from samples/forest.exr: a 2048x1024 equirect (upsampled) and six 512x512
faces resampled from it, written as float EXR into a temporary folder. Reported are medians of
several runs and the ratio projection / read (target: at most 1 at order 3).
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import OpenImageIO as oiio

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from shgen import sphere  # noqa: E402
from shgen.images import read_image  # noqa: E402
from shgen.inputs import ImageOptions, load_environment  # noqa: E402
from shgen.projection import project  # noqa: E402

REPEATS = 7


def median_seconds(work: Callable[[], object], repeats: int = REPEATS) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def write_exr(path: Path, pixels: np.ndarray) -> str:
    spec = oiio.ImageSpec(pixels.shape[1], pixels.shape[0], 3, oiio.FLOAT)
    output = oiio.ImageOutput.create(str(path))
    output.open(str(path), spec)
    output.write_image(np.ascontiguousarray(pixels, dtype=np.float32))
    output.close()
    return str(path)


def sample_equirect(source: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """Nearest-texel lookup of an equirect map in the given directions."""
    h, w = source.shape[:2]
    x, y, z = directions[..., 0], directions[..., 1], directions[..., 2]
    rows = np.clip(((0.5 - np.arcsin(np.clip(y, -1, 1)) / np.pi) * h).astype(int), 0, h - 1)
    columns = np.clip(((np.arctan2(z, x) / (2 * np.pi) + 0.5) * w).astype(int), 0, w - 1)
    return source[rows, columns]


def read_only(paths: list[str]) -> None:
    for path in paths:
        source = oiio.ImageInput.open(path)
        source.read_image(0, 0, 0, 3, oiio.FLOAT)
        source.close()


def main() -> None:
    forest = read_image(ROOT / "samples" / "forest.exr").pixels
    with tempfile.TemporaryDirectory() as folder:
        big = np.repeat(np.repeat(forest, 2, axis=0), 2, axis=1)
        cases = {"equirect 2048x1024": [write_exr(Path(folder) / "big.exr", big)]}
        faces = [sample_equirect(forest, sphere.cube_face_directions(512, f)) for f in range(6)]
        cases["six faces 512x512"] = [write_exr(Path(folder) / f"face{f}.exr", faces[f]) for f in range(6)]
        print(f"{'input':20} {'read':>9} {'order':>5} {'project':>9} {'bake':>9} {'project/read':>13}")
        for name, paths in cases.items():
            read = median_seconds(lambda paths=paths: read_only(paths))
            environment, _ = load_environment(paths, ImageOptions())
            for order in (3, 9):
                projection = median_seconds(lambda env=environment, n=order: project(env, n))
                bake = median_seconds(
                    lambda paths=paths, n=order: project(load_environment(paths, ImageOptions())[0], n)
                )
                print(
                    f"{name:20} {read * 1e3:7.1f}ms {order:5d} {projection * 1e3:7.1f}ms"
                    f" {bake * 1e3:7.1f}ms {projection / read:13.2f}"
                )


if __name__ == "__main__":
    main()

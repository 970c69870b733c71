"""The glTF light's specular cube: how long shgen takes to prefilter a map, per --specular-size,
against baking the same map's coefficients (both in one process, the image decoded once).

    .venv/bin/python benchmarks/specular_speed.py [MAP]      # default samples/forest.exr
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bake_speed import median_seconds  # noqa: E402  (benchmarks/ is the script's folder)

from shgen.inputs import ImageOptions, load_coefficients, load_environment  # noqa: E402
from shgen.profiles import PROFILES  # noqa: E402
from shgen.specular import mip_sizes, specular_cube  # noqa: E402


def main() -> None:
    path = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "samples" / "forest.exr")
    options = ImageOptions(negative="clamp")
    environment, _ = load_environment([path], options)
    bake = median_seconds(lambda: load_coefficients([path], 3, options), 5)
    frame = PROFILES["gltf"].stored_frame("both")  # type: ignore[attr-defined]
    print(f"{path}: bake {bake * 1000:.0f} ms (median of 5)")
    print("| --specular-size | mips | prefilter | prefilter / bake |")
    print("|---|---|---|---|")
    for size in (64, 128, 256, 512):
        runs = 3 if size <= 256 else 1
        seconds = median_seconds(lambda size=size: specular_cube(environment, size, frame), runs)
        print(f"| {size} | {len(mip_sizes(size))} | {seconds:.2f} s | {seconds / bake:.0f} |")


if __name__ == "__main__":
    main()

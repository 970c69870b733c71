"""One variant's compile by Mesa's mobile compilers, as a ratio to the 50 ms bound of issue 20.

Every form of orders 1-9 on samples/forest.exr in both precisions, each compiled for each GPU
straight through the tool (no cache), five times; the table gives the median per GPU and the
slowest variant's median, each against the bound.

Run: .venv/bin/python benchmarks/mobile_compile.py
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from shgen.cost import mobile_sources  # noqa: E402
from shgen.forms import ALL_FORMS, PRECISIONS, prepare  # noqa: E402
from shgen.inputs import ImageOptions, load_coefficients  # noqa: E402
from shgen.model import make_function  # noqa: E402
from shgen.toolchain import mobile  # noqa: E402

BOUND_MS = 50.0
REPEATS = 5


def main() -> None:
    coefficients = load_coefficients([str(ROOT / "samples" / "forest.exr")], 9, ImageOptions())
    shaders = []
    for order in range(1, 10):
        prepared = prepare(coefficients.values[: order * order], "radiance", 0.0, "none", ())
        for form in ALL_FORMS:
            if form.startswith("zh3"):
                continue  # order 3 and 2 only; their shape is the folded form's
            for precision in PRECISIONS:
                shaders.append(mobile_sources(make_function(prepared, form, precision).function))
    print(f"{len(shaders)} variants, {REPEATS} compiles each, bound {BOUND_MS:g} ms")
    print("GPU                  median ms  ratio  slowest ms  ratio")
    for gpu in mobile.GPUS.values():
        medians = []
        for vertex, fragment in shaders:
            times = []
            for _ in range(REPEATS):
                started = time.perf_counter()
                mobile.fragment_figures(gpu, vertex, fragment)
                times.append((time.perf_counter() - started) * 1000.0)
            medians.append(statistics.median(times))
        typical, slowest = statistics.median(medians), max(medians)
        print(f"{gpu.title:<20} {typical:9.1f}  {typical / BOUND_MS:5.2f}  {slowest:10.1f}  {slowest / BOUND_MS:5.2f}")


if __name__ == "__main__":
    main()

"""Irradiance error of each representation shgen emits, in Probulator's unit, for the page
docs/representations.md:

    .venv/bin/python benchmarks/representations.py samples/forest.exr samples/courtyard.exr samples/studio.exr
    .venv/bin/python benchmarks/representations.py --maps docs/figures PROBES/ennis.hdr ...

For each map: the mean squared error of E/pi over the centres of a 256 x 128 latitude-longitude
grid (Probulator's output image, whose pixels are its probes' texels; every pixel weighted
alike, as Probulator weighs them), the mean of R, G and B,
against the irradiance integrated exactly from every texel; beside it the same weighted by solid
angle (what a least-squares fit over the sphere minimises). Each representation is the function
shgen emits for it (`--quantity radiance`, high precision), evaluated as it is printed, in
float32. With --maps FOLDER, also a PNG of each representation's error over the map."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from shgen.expr import interpret  # noqa: E402
from shgen.inputs import ImageOptions, load_coefficients, load_environment  # noqa: E402
from shgen.layouts import Equirect  # noqa: E402
from shgen.model import Variant, build  # noqa: E402
from shgen.projection import texel_irradiance  # noqa: E402
from shgen.sphere import texel_blocks  # noqa: E402

OUTPUT_SHAPE = (128, 256)
# (column, form, SH order, lobes): Probulator's rows, then shgen's other lobe counts.
REPRESENTATIONS = (
    ("ambient cube", "ambient-cube", 9, 12),
    ("L1 Geomerics", "l1-geomerics", 9, 12),
    ("SH L1", "folded", 2, 12),
    ("SH L2", "folded", 3, 12),
    ("SH L4", "folded", 5, 12),
    ("SG 12", "sg", 9, 12),
    ("SG 8", "sg", 9, 8),
    ("SG 4", "sg", 9, 4),
)
# Fitted as Probulator fits and scores, every pixel alike (--fit-over latlong); the SH sums
# clamped at 0 as Probulator clamps them (--clamp).
AS_PROBULATOR = tuple(
    (f"{column} over latlong", form, order, lobes)
    for column, form, order, lobes in REPRESENTATIONS
    if form != "folded" and lobes == 12
) + tuple(
    (f"{column} clamped", form, order, lobes) for column, form, order, lobes in REPRESENTATIONS if form == "folded"
)


def measured(path: str) -> tuple[dict[str, tuple[float, float]], dict[str, np.ndarray], tuple[int, int]]:
    """{column: (unweighted MSE, solid-angle-weighted MSE)}, each column's error per texel (H, W),
    and the map's (H, W)."""
    options = ImageOptions()
    environment, _ = load_environment([path], options)
    shape = OUTPUT_SHAPE
    grid = Equirect(np.zeros((*shape, 3), dtype=np.float32))
    directions, weights, _ = next(texel_blocks(grid))
    truth = texel_irradiance(environment, directions) / math.pi
    coefficients = load_coefficients([path], 9, options)
    errors, maps = {}, {}
    for column, form, order, lobes in REPRESENTATIONS + AS_PROBULATOR:
        over = "latlong" if column.endswith("over latlong") else "sphere"
        variant = Variant(form=form, lobes=lobes, fit_over=over, clamp=column.endswith("clamped"))
        built = build(coefficients.values[: order * order], variant)
        values = interpret(built.function, directions, np.float32)
        squared = (values - truth) ** 2
        errors[column] = (float(squared.mean()), float((squared.mean(axis=1) * weights).sum() / weights.sum()))
        maps[column] = np.sqrt(squared.mean(axis=1)).reshape(shape) / max(float(np.abs(truth).max()), 1e-30)
    return errors, maps, shape


def error_maps(name: str, maps: dict[str, np.ndarray], folder: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = [c for c, *_ in REPRESENTATIONS]
    figure, panels = plt.subplots(2, 4, figsize=(11, 3.3), dpi=110)
    for axes, column in zip(panels.flat, columns, strict=True):
        image = axes.imshow(maps[column], cmap="magma", vmin=0.0, vmax=0.25, interpolation="nearest")
        axes.set_title(column, fontsize=9)
        axes.set_xticks([])
        axes.set_yticks([])
    figure.colorbar(image, ax=panels, shrink=0.8, label="|error| / max E (RGB rms)")
    figure.suptitle(f"{name}: error of each representation over the map (latitude-longitude)", fontsize=10)
    out = folder / f"representations-{name}.png"
    figure.savefig(out, metadata={"Software": None, "Creation Time": None})
    plt.close(figure)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("maps", nargs="+")
    parser.add_argument("--maps", dest="folder", type=Path, help="also write each map's error maps here")
    arguments = parser.parse_args()
    columns = [c for c, *_ in REPRESENTATIONS]
    columns += [c for c, *_ in AS_PROBULATOR]
    print("| map | " + " | ".join(columns) + " |")
    print("|---|" + "---|" * len(columns))
    weighted_rows = []
    for path in arguments.maps:
        name = Path(path).stem
        errors, maps, _ = measured(path)
        print(f"| {name} | " + " | ".join(f"{errors[c][0]:.4g}" for c in columns) + " |")
        weighted_rows.append(f"| {name} | " + " | ".join(f"{errors[c][1]:.4g}" for c in columns) + " |")
        if arguments.folder is not None:
            error_maps(name, maps, arguments.folder)
    print("\nweighted by solid angle:\n")
    print("| map | " + " | ".join(columns) + " |")
    print("|---|" + "---|" * len(columns))
    print("\n".join(weighted_rows))


if __name__ == "__main__":
    main()

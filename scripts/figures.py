"""Every figure of the documentation site, and its generated command reference, from one script:

    .venv/bin/python scripts/figures.py          # all of them (the preview screenshot needs Chromium)
    .venv/bin/python scripts/figures.py --cli    # only docs/cli.md
    .venv/bin/python scripts/figures.py --frames # only the conventions' figures

All of them includes the trade-off page and its plots (benchmarks/tradeoff_report.py, which
measures every variant of every sample: most of the run's time).

Writes docs/figures/*.png and docs/cli.md. `mkdocs build --strict` fails where a page names a
figure that is missing; tests/test_docs.py fails where docs/cli.md differs from the parser."""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from shgen.cli import command_reference  # noqa: E402

FIGURES = ROOT / "docs" / "figures"
SAMPLES = ("forest", "courtyard", "studio")
ERROR_ORDERS = (1, 2, 3, 4, 5, 6)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 9, "savefig.dpi": 110, "figure.dpi": 110})
    return plt


def cube_faces(path: Path) -> None:
    """The horizontal cross, each face with the world axes of its columns (right) and rows (down)."""
    from shgen.layouts import HCROSS_CELLS

    plt = _plt()
    names = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")
    axes_of = {  # CONVENTIONS' GL table: the world axis along a (columns, right) and b (rows, down)
        "+X": ("-Z", "-Y"),
        "-X": ("+Z", "-Y"),
        "+Y": ("+X", "+Z"),
        "-Y": ("+X", "-Z"),
        "+Z": ("+X", "-Y"),
        "-Z": ("-X", "-Y"),
    }
    figure, ax = plt.subplots(figsize=(6.4, 4.8))
    for face, (row, column) in enumerate(HCROSS_CELLS):
        ax.add_patch(plt.Rectangle((column, 2 - row), 1, 1, fill=True, color=f"C{face}", alpha=0.25))
        ax.add_patch(plt.Rectangle((column, 2 - row), 1, 1, fill=False, color="black"))
        right, down = axes_of[names[face]]
        ax.text(column + 0.5, 2 - row + 0.55, names[face], ha="center", va="center", fontsize=16, weight="bold")
        ax.annotate("", (column + 0.9, 2 - row + 0.85), (column + 0.1, 2 - row + 0.85), arrowprops={"arrowstyle": "->"})
        ax.text(column + 0.5, 2 - row + 0.92, f"columns: {right}", ha="center", fontsize=7)
        ax.annotate("", (column + 0.1, 2 - row + 0.1), (column + 0.1, 2 - row + 0.8), arrowprops={"arrowstyle": "->"})
        ax.text(column + 0.16, 2 - row + 0.28, f"rows: {down}", fontsize=7, rotation=90)
    ax.set_xlim(0, 4)
    ax.set_ylim(0, 3)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("Cube faces as a horizontal cross (--layout hcross); each face seen from inside the cube")
    figure.savefig(path, bbox_inches="tight")
    plt.close(figure)


def basis_bands(path: Path) -> None:
    """Y_lm for l = 0..2 on the sphere, seen from (1, 1, 1) (+Y up), shgen's basis."""
    from shgen.projection import basis_matrix

    plt = _plt()
    size = 121
    centres = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    v, u = np.meshgrid(-centres, centres, indexing="ij")  # image rows top down
    inside = u * u + v * v < 1.0
    w = np.sqrt(np.clip(1.0 - u * u - v * v, 0.0, None))
    forward = np.array([1.0, 1.0, 1.0]) / np.sqrt(3.0)  # from the viewer to the centre is -forward
    right = np.cross([0.0, 1.0, 0.0], forward)
    right /= np.linalg.norm(right)
    up = np.cross(forward, right)
    directions = u[..., None] * right + v[..., None] * up + w[..., None] * forward
    values = basis_matrix(3, directions.reshape(-1, 3)).reshape(size, size, 9)
    figure, grid = plt.subplots(3, 5, figsize=(8.5, 5.4))
    for ax in grid.flat:
        ax.axis("off")
    labels = [(l, m) for l in range(3) for m in range(-l, l + 1)]
    for index, (l, m) in enumerate(labels):
        ax = grid[l, m + 2]
        peak = float(np.abs(values[..., index]).max())
        shown = np.where(inside, values[..., index], np.nan)
        ax.imshow(shown, cmap="RdBu_r", vmin=-peak, vmax=peak)
        ax.set_title(f"l={l}, m={m}", fontsize=8)
    figure.suptitle(
        "shgen's real SH, bands 0-2 (no Condon-Shortley phase) on the sphere seen from (1, 1, 1), +Y up: red > 0"
    )
    figure.savefig(path, bbox_inches="tight")
    plt.close(figure)


def engine_frames(path: Path) -> None:
    """Each --frame's axes drawn in shgen's world (x right, y up, z toward the viewer)."""
    from shgen.frames import FRAME_NAMES, FRAMES

    plt = _plt()
    profiles = [name for name in FRAMES if name not in FRAME_NAMES]  # the worlds of a profile's image
    columns_count = max(len(FRAME_NAMES), len(profiles))
    figure, grid = plt.subplots(2, columns_count, figsize=(2.2 * columns_count, 4.8))
    for ax in grid.flat:
        ax.axis("off")
    # an oblique view of shgen's axes: x right, y up, z out of the page, drawn down-left
    project = np.array([[1.0, 0.0, -0.45], [0.0, 1.0, -0.35]])
    placed = [(grid[0, k], name, "--frame ") for k, name in enumerate(FRAME_NAMES)]
    placed += [(grid[1, k], name, "") for k, name in enumerate(profiles)]
    for ax, name, prefix in placed:
        columns = np.array(FRAMES[name]).T  # the engine's x, y, z axes in shgen's frame
        for axis, colour, label in zip(columns, ("C3", "C2", "C0"), "xyz", strict=True):
            tip = project @ axis
            ax.annotate("", tip, (0, 0), arrowprops={"arrowstyle": "->", "color": colour, "lw": 2})
            ax.text(*(tip * 1.18), f"+{label}", color=colour, ha="center", va="center", weight="bold")
        ax.set_xlim(-1.4, 1.4)
        ax.set_ylim(-1.4, 1.4)
        ax.set_aspect("equal")
        ax.set_title(f"{prefix}{name}", fontsize=9)
    figure.suptitle(
        "Each engine's axes in shgen's world (+Y up, +X right, +Z toward you); below, the worlds in which"
        " the engines show an image (profiles)"
    )
    figure.savefig(path, bbox_inches="tight")
    plt.close(figure)


def error_maps(sample: str, path: Path) -> None:
    """The irradiance error of each order over the sphere, as equirect heat maps."""
    from shgen.inputs import ImageOptions, load_coefficients, load_environment
    from shgen.projection import evaluate, texel_irradiance

    plt = _plt()
    image = str(ROOT / "samples" / f"{sample}.exr")
    options = ImageOptions(negative="clamp")
    environment, _ = load_environment([image], options)
    coefficients = load_coefficients([image], max(ERROR_ORDERS), options).values
    height, width = 64, 128
    rows, columns = np.mgrid[0:height, 0:width]
    elevation = np.pi * (0.5 - (rows + 0.5) / height)
    azimuth = 2 * np.pi * ((columns + 0.5) / width - 0.5)
    normals = np.stack(
        [np.cos(elevation) * np.cos(azimuth), np.sin(elevation), np.cos(elevation) * np.sin(azimuth)], -1
    ).reshape(-1, 3)
    truth = texel_irradiance(environment, normals)
    peak = float(np.abs(truth).max())
    figure, grid = plt.subplots(2, 3, figsize=(10, 3.6))
    for ax, order in zip(grid.flat, ERROR_ORDERS, strict=True):
        sh = evaluate(coefficients[: order * order], normals, "irradiance")
        error = (np.abs(sh - truth).max(axis=1) / peak).reshape(height, width)
        shown = ax.imshow(np.log10(np.maximum(error, 1e-5)), cmap="inferno", vmin=-5, vmax=-0.5, aspect="auto")
        ax.set_title(f"order {order}: max {100 * error.max():.2f}%", fontsize=8)
        ax.axis("off")
    figure.colorbar(shown, ax=grid, label="log10 |E_SH - E| / max E", shrink=0.8)
    figure.suptitle(f"{sample}: irradiance error of the order-N SH sum against every texel, over the equirect")
    figure.savefig(path, bbox_inches="tight")
    plt.close(figure)


def preview_screenshot(path: Path) -> None:
    from shgen import api
    from shgen.toolchain import browser

    with tempfile.TemporaryDirectory() as folder:
        page = Path(folder) / "preview.html"
        api.preview(str(ROOT / "samples" / "forest.exr"), output=page, negative="clamp", orders=(1, 2, 3, 4))
        browser.open_page(page, "window.shgenPreview && window.shgenPreview.ready")
        browser.screenshot(path, 1300, 900)


def main() -> int:
    (ROOT / "docs" / "cli.md").write_text(command_reference(), encoding="utf-8")
    if sys.argv[1:] == ["--cli"]:
        return 0
    if sys.argv[1:] == ["--frames"]:
        engine_frames(FIGURES / "frames.png")
        basis_bands(FIGURES / "basis.png")
        cube_faces(FIGURES / "cube-faces.png")
        return 0
    FIGURES.mkdir(exist_ok=True)
    cube_faces(FIGURES / "cube-faces.png")
    basis_bands(FIGURES / "basis.png")
    engine_frames(FIGURES / "frames.png")
    for sample in SAMPLES:
        error_maps(sample, FIGURES / f"errors-{sample}.png")
    preview_screenshot(FIGURES / "preview.png")
    trade = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "tradeoff_report.py")], check=False)
    return trade.returncode


if __name__ == "__main__":
    raise SystemExit(main())

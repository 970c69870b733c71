"""`shgen preview`: one self-contained HTML page to look at the trade: the environment map, a
sphere lit by each variant's GLSL ES snippet (run by the browser's own WebGL2), the same sphere
lit by the brute-force reference, and the error between them, with a picker over the trade-off
table's variants showing each one's cost and measured error. Nothing in the page reaches the
network: the snippets, the reference and the map are in it."""

from __future__ import annotations

import base64
import json
import math
import struct
import zlib
from dataclasses import dataclass

import numpy as np

from shgen import measure
from shgen.coefficients import CoefficientSet
from shgen.commands.tradeoff import (
    CLAMP_RULE,
    FIT_OVER_RULE,
    FORMS,
    GPU_LIST,
    LOBES_RULE,
    ORDERS,
    PRECISION_LIST,
    budget_rule,
    fit_choice,
)
from shgen.cost import TARGETS
from shgen.errors import ShgenError
from shgen.forms import ALL_FORMS, DEFAULT_FORM, PRECISIONS
from shgen.frames import Rotation
from shgen.inputs import ImageOptions, Projector, TexelStrips, is_coefficient_file, load_environment, turned
from shgen.languages import LANGUAGES
from shgen.layouts import HCROSS_CELLS, EnvironmentMap, Equirect
from shgen.options import CLAMP_OPTION, FIT_OVER_OPTION, LOBES_OPTION, PRUNE, WINDOW
from shgen.optionset import OptionSet, nested, option
from shgen.projection import point_irradiance
from shgen.rendering import render, template_root
from shgen.sphere import (
    ACCURACY_NORMALS,
    Grid,
    check_normals,
    cube_face_row_directions,
    cube_row_solid_angles,
    equirect_directions,
    equirect_row_solid_angles,
    texel_blocks,
)

SIZE = 96  # pixels across each of the two views of the sphere
PREVIEW_ORDERS = (1, 2, 3, 4, 5, 6)  # the default: the orders a diffuse probe is usually baked at
FUNCTION = "shPreview"
ERROR_SCALE = 0.1  # of the peak: where the heat map turns white
THUMBNAIL_WIDTH = 512
# Above these many texels, the measurement (at the accuracy normals) and the sphere's reference
# (at its 14,500 pixels) gather blocks of them; the page states what the coarser one costs.
TRUTH_TEXELS = 1 << 17
REFERENCE_TEXELS = 1 << 15
# Decoded texels per strip of a streamed map: its float64 directions, flux and weights are about
# eight times this, so the page's memory stays bounded whatever the map's size.
STREAM_BYTES = 1 << 20


@dataclass(frozen=True)
class PreviewOptions(OptionSet):
    orders: tuple[int, ...] | None = option(ORDERS)
    forms: tuple[str, ...] | None = option(FORMS)
    precisions: tuple[str, ...] | None = option(PRECISION_LIST)
    gpu: tuple[str, ...] | None = option(GPU_LIST)
    window: str = option(WINDOW)
    prune: float = option(PRUNE)
    lobes: int = option(LOBES_OPTION)
    fit_over: str = option(FIT_OVER_OPTION)
    clamp: bool = option(CLAMP_OPTION)
    image: ImageOptions = nested(ImageOptions)

    RULES = (budget_rule(PREVIEW_ORDERS), LOBES_RULE, FIT_OVER_RULE, CLAMP_RULE)


def sphere_normals(size: int = SIZE) -> np.ndarray:
    """(size, 2 size, 4) float32, row 0 at the bottom as GL counts rows: the left view looks at
    the sphere along -Z (normals facing +Z), the right along +Z; w is 1 on the sphere, else 0."""
    centres = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    y, x = np.meshgrid(centres, centres, indexing="ij")
    inside = x * x + y * y < 1.0
    z = np.sqrt(np.clip(1.0 - x * x - y * y, 0.0, None))
    front = np.stack([x, y, z, inside], axis=-1)
    back = np.stack([-x, y, -z, inside], axis=-1)
    normals = np.concatenate([front, back], axis=1).astype(np.float32)
    normals[..., :3] *= normals[..., 3:4]
    return normals


def display(values: np.ndarray, exposure: float) -> np.ndarray:
    """The page's tone mapping, in [0, 1]: exposure, clamp, then the sRGB curve (IEC 61966-2-1)."""
    c = np.clip(values * exposure, 0.0, 1.0)
    return np.where(c >= 0.0031308, 1.055 * np.power(c, 1.0 / 2.4) - 0.055, 12.92 * c)


def _png(rgb: np.ndarray) -> bytes:
    """An 8-bit RGB PNG (top row first)."""
    height, width, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[row].tobytes() for row in range(height))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def _shrunk(pixels: np.ndarray, width: int) -> np.ndarray:
    """Box-filtered to at most `width` columns (an integer factor)."""
    factor = max(1, math.ceil(pixels.shape[1] / width))
    height, columns = pixels.shape[0] // factor * factor, pixels.shape[1] // factor * factor
    blocks = pixels[:height, :columns].reshape(height // factor, factor, columns // factor, factor, 3)
    return blocks.mean(axis=(1, 3))


def _thumbnail(environment: EnvironmentMap) -> np.ndarray:
    """The map as the user gave it, shrunk, linear: an equirect, or the faces laid out as a
    horizontal cross."""
    if isinstance(environment, Equirect):
        return _shrunk(environment.pixels, THUMBNAIL_WIDTH)
    return _cross([_shrunk(face, THUMBNAIL_WIDTH // 4) for face in environment.faces])


def _cross(faces: list[np.ndarray]) -> np.ndarray:
    size = faces[0].shape[0]
    image = np.zeros((3 * size, 4 * size, 3))
    for face, (row, column) in zip(faces, HCROSS_CELLS, strict=True):
        image[row * size : (row + 1) * size, column * size : (column + 1) * size] = face
    return image


def _what_the_page_needs(inputs: list[str], options: PreviewOptions, order: int) -> Streamed:
    """The coefficient sets, the gathered blocks and the thumbnail: streamed a strip at a time,
    or (--lights) from the map in memory."""
    budgets = (TRUTH_TEXELS, REFERENCE_TEXELS)
    streamed = streamed_map(inputs, options.image, order, budgets)
    if streamed is not None:
        return streamed
    environment, _ = load_environment(inputs, options.image)
    sets = measure.measuring_sets(inputs, options.image, order, environment)
    return Streamed(sets, gathered_at(environment, budgets), _thumbnail(environment), Grid.of(environment).texels)


def _encoded(array: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(array, dtype=np.float32).tobytes()).decode("ascii")


def _block_sums(values: np.ndarray, factor: int) -> np.ndarray:
    """Sums over factor x factor blocks of a (rows, columns, ...) array (the last ones smaller)."""
    rows = np.add.reduceat(values, np.arange(0, values.shape[0], factor), axis=0)
    return np.add.reduceat(rows, np.arange(0, values.shape[1], factor), axis=1)


Gathered = tuple[np.ndarray, np.ndarray]  # directions (K, 3), flux (K, 3)


def gathered_texels(environment: EnvironmentMap, budget: int = TRUTH_TEXELS) -> Gathered:
    return gathered_at(environment, (budget,))[0]


class Gathering:
    """Blocks of texels gathered as the texels arrive, for several budgets at once: for each,
    (directions, flux) of the map's texels, blocks of factor x factor gathered where the map has
    more texels than the budget. A block's flux (radiance times exact solid angle, summed) sits
    at its flux-weighted mean direction, so every block's total and first moment are exact.
    Texels come a band of rows of one plane (the equirect, or a cube face) at a time, each band
    starting at a multiple of `rows_per_band`; the result lists the planes in order and each
    plane's bands top to bottom, however they arrived."""

    def __init__(self, texels: int, budgets: tuple[int, ...]) -> None:
        self.factors = [max(1, math.ceil(math.sqrt(texels / budget))) for budget in budgets]
        self.bands: dict[tuple[int, int], list[Gathered]] = {}

    @property
    def rows_per_band(self) -> int:
        return math.lcm(*self.factors)

    def add(self, plane: int, first: int, directions: np.ndarray, weights: np.ndarray, radiance: np.ndarray) -> None:
        """Rows from `first` of a plane: (rows, columns, 3) directions, (rows, columns) solid
        angles, (rows, columns, 3) radiance."""
        flux = radiance.astype(np.float64) * weights[..., None]
        strength = np.abs(flux).sum(axis=-1) + weights * 1e-12  # where a block is dark, its centre
        weighted = directions * strength[..., None]
        gathered = []
        for factor in self.factors:
            if factor == 1:
                gathered.append((directions.reshape(-1, 3), flux.reshape(-1, 3)))
                continue
            pulled = _block_sums(weighted, factor).reshape(-1, 3)
            normalised = pulled / np.linalg.norm(pulled, axis=1, keepdims=True)
            gathered.append((normalised, _block_sums(flux, factor).reshape(-1, 3)))
        self.bands[plane, first] = gathered

    def result(self) -> list[Gathered]:
        ordered = [self.bands[key] for key in sorted(self.bands)]
        return [
            (np.concatenate([band[k][0] for band in ordered]), np.concatenate([band[k][1] for band in ordered]))
            for k in range(len(self.factors))
        ]


def gathered_at(environment: EnvironmentMap, budgets: tuple[int, ...]) -> list[Gathered]:
    """Gathering's blocks for a map in memory."""
    grid = Grid.of(environment)
    gathering = Gathering(grid.texels, budgets)
    shape = (grid.height, grid.width) if not grid.size else (grid.size, grid.size)
    for plane, (directions, weights, radiance) in enumerate(texel_blocks(environment)):
        gathering.add(plane, 0, directions.reshape(*shape, 3), weights.reshape(shape), radiance.reshape(*shape, 3))
    return gathering.result()


class _Plane:
    """One plane's rows as they arrive (in either direction: a turned cross cell comes bottom
    up), handed on in whole bands of `band` rows: to the gathering, and shrunk to the thumbnail."""

    def __init__(self, index: int, grid: Grid, band: int, gathering: Gathering, thumbnail_width: int) -> None:
        self.index, self.grid, self.band, self.gathering = index, grid, band, gathering
        self.thumbnail_width = thumbnail_width
        self.height = grid.size or grid.height
        self.row_solid = None if grid.size else equirect_row_solid_angles(grid.height, grid.width)
        self.waiting: dict[int, np.ndarray] = {}
        self.thumbnail: dict[int, np.ndarray] = {}

    def _texels(self, start: int, stop: int) -> tuple[np.ndarray, np.ndarray]:
        """Directions and solid angles of rows start..stop, computed for those rows alone."""
        grid = self.grid
        if grid.size:
            directions = cube_face_row_directions(grid.size, self.index, start, stop)
            return directions, cube_row_solid_angles(grid.size, start, stop)
        assert self.row_solid is not None
        weights = np.broadcast_to(self.row_solid[start:stop, None], (stop - start, grid.width))
        return equirect_directions(grid.height, grid.width, slice(start, stop)), weights

    def add(self, first: int, rows: np.ndarray) -> None:
        for offset, row in enumerate(rows):
            self.waiting[first + offset] = np.array(row)
        for start in range(first // self.band * self.band, first + len(rows), self.band):
            stop = min(start + self.band, self.height)
            if all(r in self.waiting for r in range(start, stop)):
                block = np.stack([self.waiting.pop(r) for r in range(start, stop)])
                self.gathering.add(self.index, start, *self._texels(start, stop), block)
                self.thumbnail[start] = _shrunk(block, self.thumbnail_width)

    def shrunk(self) -> np.ndarray:
        return np.concatenate([self.thumbnail[start] for start in sorted(self.thumbnail)])


@dataclass(frozen=True)
class Streamed:
    """What the page needs of a map: its coefficient sets, the gathered blocks (one list per
    budget) and a shrunk copy of it, linear."""

    sets: list[CoefficientSet]
    gathered: list[Gathered]
    thumbnail: np.ndarray
    texels: int


def streamed_map(inputs: list[str], options: ImageOptions, order: int, budgets: tuple[int, ...]) -> Streamed | None:
    """One pass over the map a strip at a time, never holding it: SH projection, gathering and
    thumbnail together; a turned map (--rotate) has its coefficients turned exactly (SH
    rotation) and its blocks looked up from turned normals. None for --lights, whose search
    needs the whole map at once."""
    if options.lights != 0:
        return None
    with TexelStrips(inputs, options, STREAM_BYTES) as source:
        grid = source.grid
        projector = Projector(grid, order)
        gathering = Gathering(grid.texels, budgets)
        thumbnail_width = THUMBNAIL_WIDTH // 4 if grid.size else THUMBNAIL_WIDTH
        shrink = max(1, math.ceil((grid.size or grid.width) / thumbnail_width))  # as _shrunk reckons it
        band = math.lcm(gathering.rows_per_band, shrink)
        planes = [_Plane(k, grid, band, gathering, thumbnail_width) for k in range(6 if grid.size else 1)]
        for pieces in source.strips():
            projector.add(pieces)
            for piece in pieces:
                planes[piece.face or 0].add(piece.first, piece.rows)
    shrunk = [plane.shrunk() for plane in planes]
    thumbnail = shrunk[0] if not grid.size else _cross(shrunk)
    coefficients = CoefficientSet(order, projector.result(), (), {})
    if options.rotate is not None:
        coefficients = turned(coefficients, options.rotate)
    return Streamed([coefficients], gathering.result(), thumbnail, grid.texels)


def reference_values(gathered: Gathered, normals: np.ndarray, rotation: Rotation | None) -> np.ndarray:
    """E / pi from the gathered texels at the sphere's normals (of the map turned, where asked)."""
    inside = normals[..., 3] > 0.5
    looked_up = _looked_up(normals[inside][:, :3].astype(np.float64), rotation)
    result = np.zeros((*normals.shape[:2], 3))
    result[inside] = point_irradiance(looked_up, *gathered, np.float32) / math.pi
    return result


def gathered_truth(gathered: Gathered, rotation: Rotation | None, texels: int) -> measure.GroundTruth:
    """What the picker's errors are measured against: E / pi from the texels (gathered into
    blocks above TRUTH_TEXELS) at the accuracy normals."""
    normals = check_normals(ACCURACY_NORMALS)
    values = point_irradiance(_looked_up(normals, rotation), *gathered, np.float32) / math.pi
    return measure.GroundTruth(
        normals, values, f"{_integrated(gathered, texels)}, integrated at {len(normals)} normals"
    )


def _integrated(gathered: Gathered, texels: int) -> str:
    return "every texel" if len(gathered[0]) == texels else f"the texels in {len(gathered[0])} blocks"


def _looked_up(normals: np.ndarray, rotation: Rotation | None) -> np.ndarray:
    return normals if rotation is None else rotation.seen_from(normals)


def reference_agreement(coarse: Gathered, truth: measure.GroundTruth, rotation: Rotation | None) -> float:
    """How far the sphere's reference (`coarse` blocks) is from the measurement's integration,
    as a share of its peak, at the accuracy normals: the figure the page states."""
    values = point_irradiance(_looked_up(truth.normals, rotation), *coarse, np.float32) / math.pi
    peak = max(float(np.abs(truth.values).max()), np.finfo(float).tiny)
    return float(np.abs(values - truth.values).max() / peak)


def preview_document(inputs: list[str], options: PreviewOptions) -> dict[str, object]:
    """Everything the page shows, as the data its script reads."""
    if is_coefficient_file(inputs[0]):
        raise ShgenError("shgen preview shows the map and integrates its texels: give the image, not coefficients")
    options.consistent()
    orders = options.orders or PREVIEW_ORDERS
    targets = measure.chosen_targets(options.gpu)
    needed = _what_the_page_needs(inputs, options, max(orders))
    fine, coarse = needed.gathered
    rotation = options.image.rotate
    truth = gathered_truth(fine, rotation, needed.texels)
    measured = measure.measure(
        needed.sets,
        truth,
        "radiance",
        orders,
        options.forms or ALL_FORMS,
        options.precisions or PRECISIONS,
        options.prune,
        options.window,
        targets,
        fit_choice(options),
        options.clamp,
    )
    normals = sphere_normals()
    reference = reference_values(coarse, normals, rotation)
    agreement = reference_agreement(coarse, truth, rotation) if len(coarse[0]) < len(fine[0]) else 0.0
    peak = float(np.abs(reference).max()) or 1.0
    bright = float(np.percentile(reference[normals[..., 3] > 0], 99))
    exposure = 0.8 / bright if bright > 0 else 1.0  # an all-dark map shows black, not a division by 0
    thumbnail = np.round(display(needed.thumbnail, exposure) * 255.0).astype(np.uint8)
    language = LANGUAGES["glsl-es"]
    variants = []
    for entry in measured:
        function = entry.function  # the very function the trade-off measured
        assert function is not None
        variants.append(
            {
                "label": f"{entry.label}, {entry.form}, {entry.precision}",
                "order": entry.order,
                "lights": entry.lights,
                "form": entry.form,
                "precision": entry.precision,
                "costs": [[TARGETS[name].title, TARGETS[name].spelled(entry.costs[name])] for name in targets],
                "cost": ", ".join(f"{TARGETS[n].short} {TARGETS[n].headline(entry.costs[n])}" for n in targets),
                "max_error": entry.max_error,
                "rms_error": entry.rms_error,
                "pareto": targets[0] in entry.front,
                "snippet": language.snippet([], FUNCTION, function),
                "uniforms": _encoded(np.array(function.uniforms)) if function.uniforms else None,
            }
        )
    initial = asked_for(variants, orders, options.forms or ALL_FORMS, options.precisions or PRECISIONS)
    return {
        "inputs": inputs,
        "function": FUNCTION,
        "size": SIZE,
        "normals": _encoded(normals),
        "reference": _encoded(np.concatenate([reference, normals[..., 3:4]], axis=-1)),
        "peak": peak,
        "exposure": exposure,
        "error_scale": ERROR_SCALE,
        "truth": truth.description,
        "reference_texels": _integrated(coarse, needed.texels),
        "agreement": agreement,
        "environment": "data:image/png;base64," + base64.b64encode(_png(thumbnail)).decode("ascii"),
        "variants": variants,
        "initial": initial,
    }


OPENING_ORDER = 3  # what emit writes by default: the page opens where a user would start


def asked_for(
    variants: list[dict[str, object]], orders: tuple[int, ...], forms: tuple[str, ...], precisions: tuple[str, ...]
) -> int:
    """The variant the page opens on: emit's defaults (order 3, folded, high) where the options
    measured them, else the nearest order and the first form and precision asked for; with
    --lights, of that order, form and precision the light count measured most accurate."""
    order = min(orders, key=lambda o: (abs(o - OPENING_ORDER), o))
    form = DEFAULT_FORM if DEFAULT_FORM in forms else forms[0]
    precision = "high" if "high" in precisions else precisions[0]
    matching = [
        k for k, v in enumerate(variants) if (v["order"], v["form"], v["precision"]) == (order, form, precision)
    ]
    if not matching:  # a form not built at that order (zh3 asked for at order 2): the first listed
        return 0
    return min(matching, key=lambda k: (variants[k]["max_error"], variants[k]["lights"]))


def preview_text(inputs: list[str], options: PreviewOptions) -> str:
    document = preview_document(inputs, options)
    script = (template_root() / "preview.js").read_text(encoding="utf-8")
    data = json.dumps(document, separators=(",", ":")).replace("</", "<\\/")  # never ends the script early
    return render("preview.html.j2", title=" ".join(inputs), data=data, script=script, document=document)

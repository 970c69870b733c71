"""Every language x form x precision x --normalize x --prune x --window x quantity, from an
equirect and from a cube map: 1440 snippets emitted from image files, compiled and executed
(one program per language and batch), each compared with tests/reference.py, which projects
the same texels with its own basis, applies its own Lambert factors, its own Lanczos factors
and the pruning rule as the help text states it.

The map is built from known coefficients so that pruning has a clear answer: two terms sit
far below the --prune threshold and every other term far above it, in every quantity."""

from __future__ import annotations

import functools
import itertools
import json
import math
import multiprocessing
import re
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pytest
import reference
from conftest import world_languages, write_exr

import shgen
from shgen.languages import LANGUAGES

WORLD_LANGUAGES = {name: LANGUAGES[name] for name in world_languages()}

ORDER = 4
PRUNE = 0.01
FORMS = ("folded", "packed", "recurrence")
PRECISIONS = ("high", "medium")
QUANTITIES = ("radiance", "irradiance", "sky")
WINDOWS = ("none", "lanczos")
INPUTS = ("equirect", "cube")
SMALL = (reference.flat(2, -2), reference.flat(3, 1))  # the terms --prune must drop
TOLERANCE = 1e-5  # of the peak, float32 evaluation
HALF_UNIT = 2.0**-11  # unit roundoff of IEEE binary16
BATCH = 48  # functions per program
# llvmpipe's shader compiler slows down more than linearly with each packed function's uniform
# array in one program: on GL packed snippets run eight to a program (with LLVM's optimising
# passes off, as shgen.toolchain runs llvmpipe, eight took 40% less time than one at a time).
PACKED_BATCH = {"glsl": 8, "glsl-es": 8, "hlsl": 8, "metal": BATCH, "wgsl": 12}  # wgsl: 12 uniform buffers

UNIT_NORMALS = reference.check_normals(256)
ODD_LENGTHS = (1e-6, 1e15)  # very short and very long normals, still normalizable in float32


def _design() -> np.ndarray:
    rng = np.random.default_rng(2024)
    coefficients = np.zeros((ORDER * ORDER, 3))
    coefficients[0] = [3.0, 2.6, 2.2]
    size = {1: 0.5, 2: 1.2, 3: 0.8}  # band 2 is weighted down by A_2 / A_0 = 1/4, band 3 by Lanczos
    for index in range(1, ORDER * ORDER):
        band = math.isqrt(index)
        coefficients[index] = rng.choice([-1, 1]) * rng.uniform(0.8, 1.0) * size[band] * rng.uniform(0.8, 1.0, 3)
    coefficients[list(SMALL)] *= 1e-3
    return coefficients


def _maps() -> dict[str, np.ndarray | list[np.ndarray]]:
    coefficients = _design()
    equirect = reference.real_sh(ORDER, reference.equirect_directions(48, 96).reshape(-1, 3)) @ coefficients
    faces = [reference.real_sh(ORDER, reference.face_directions(24, f).reshape(-1, 3)) @ coefficients for f in range(6)]
    return {
        "equirect": equirect.reshape(48, 96, 3).astype(np.float32),
        "cube": [face.reshape(24, 24, 3).astype(np.float32) for face in faces],
    }


def _scaled(coefficients: np.ndarray, quantity: str, window: str) -> np.ndarray:
    scaled = coefficients * reference.band_factors(ORDER, quantity)[:, None]
    if window == "lanczos":
        scaled = (
            scaled * np.repeat(reference.window_factors("lanczos", ORDER), [2 * l + 1 for l in range(ORDER)])[:, None]
        )
    return scaled


@functools.cache
def _dense_basis() -> np.ndarray:
    return reference.real_sh(ORDER, reference.fibonacci(20000))


def _pruned(scaled: np.ndarray) -> tuple[np.ndarray, list[int]]:
    """Drop the terms whose largest contribution over the sphere (any channel) is below PRUNE
    of the function's maximum, checking first that the map leaves no borderline case."""
    dense = _dense_basis()
    largest_basis = np.abs(dense).max(axis=0)
    peak = np.abs(dense @ scaled).max()
    contribution = np.abs(scaled).max(axis=1) * largest_basis
    present = contribution > 0
    small = present & (contribution < PRUNE * peak)
    assert np.all(contribution[small] < 0.3 * PRUNE * peak) and np.all(
        contribution[present & ~small] > 3 * PRUNE * peak
    )
    kept = scaled.copy()
    kept[small] = 0.0
    return kept, [int(i) for i in np.flatnonzero(small)]


Case = tuple[str, str, str, bool, bool, str, str, str]  # lang form precision normalize prune window quantity input
CASES: list[Case] = list(
    itertools.product(WORLD_LANGUAGES, FORMS, PRECISIONS, (False, True), (False, True), WINDOWS, QUANTITIES, INPUTS)
)


def _case_id(case: Case) -> str:
    lang, form, precision, normalize, prune, window, quantity, source = case
    return "-".join(
        [
            lang,
            form,
            precision,
            "normalize" if normalize else "raw",
            "prune" if prune else "all",
            window,
            quantity,
            source,
        ]
    )


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict[str, list[Path]]:
    folder = tmp_path_factory.mktemp("matrix")
    maps = _maps()
    return {
        "equirect": [write_exr(folder / "map.exr", maps["equirect"])],
        "cube": [write_exr(folder / f"face{k}.exr", face) for k, face in enumerate(maps["cube"])],
    }


@pytest.fixture(scope="module")
def expected_coefficients(files) -> dict[str, np.ndarray]:
    """What the reference projects from the very files shgen reads."""
    return {
        source: reference.project(
            reference.read_image(paths[0]) if source == "equirect" else [reference.read_image(p) for p in paths], ORDER
        )
        for source, paths in files.items()
    }


# The normals every snippet runs over: the unit check normals, then (what --normalize must
# handle) very short and very long normals, a zero normal and a NaN normal.
ODD = UNIT_NORMALS[6:20]


def _normals() -> np.ndarray:
    return np.concatenate([UNIT_NORMALS, *(ODD * length for length in ODD_LENGTHS), np.zeros((1, 3)), [[np.nan] * 3]])


class Rows(NamedTuple):
    """What the reference says each output row must be, for one case."""

    expected: np.ndarray  # (rows, 3): the unit normals' rows, and with --normalize the rest
    magnitude: np.ndarray  # (rows, 3): the sum of the terms' magnitudes, for the binary16 bound
    dropped: list[int]  # the terms --prune drops
    peak: float  # the largest |value| at the unit normals

    def deviation(self, output: np.ndarray, in_half: bool) -> float:
        """The worst error as a multiple of what is allowed: 1e-5 of the peak in float32; in
        binary16 an a-priori bound, each term rounding a handful of times (monomial, product,
        sum) at unit roundoff 2^-11, so below a small multiple of u times the terms' sum."""
        allowed = np.full_like(self.expected, TOLERANCE * self.peak)
        if in_half:
            allowed = np.maximum(6 * ORDER * HALF_UNIT * self.magnitude, allowed)
        return float(np.max(np.abs(output[: len(self.expected)] - self.expected) / allowed))


def _rows(coefficients: np.ndarray, case: Case) -> Rows:
    _, _, _, normalize, prune, window, quantity, _ = case
    scaled = _scaled(coefficients, quantity, window)
    dropped: list[int] = []
    if prune:
        scaled, dropped = _pruned(scaled)
    directions = np.concatenate([UNIT_NORMALS, *(ODD for _ in ODD_LENGTHS)]) if normalize else UNIT_NORMALS
    basis = reference.real_sh(ORDER, directions)
    expected, magnitude = basis @ scaled, np.abs(basis) @ np.abs(scaled)
    peak = float(np.abs(expected[: len(UNIT_NORMALS)]).max())
    if normalize:  # a zero or NaN normal gives the band-0 value
        band_zero = scaled[:1] * reference.real_sh(1, np.array([[0.0, 0.0, 1.0]]))[0, 0]
        expected = np.concatenate([expected, band_zero, band_zero])
        magnitude = np.concatenate([magnitude, np.abs(band_zero), np.abs(band_zero)])
    return Rows(expected, magnitude, dropped, peak)


def _emitted(case: Case, number: int, files: dict[str, list[Path]], folder: Path) -> tuple[str, str, np.ndarray | None]:
    """Emit one case from the files: (its snippet, its function name, its packed constants)."""
    lang, form, precision, normalize, prune, window, quantity, source = case
    name = f"variant{number}"
    output = folder / f"{source}-{lang}-{name}{LANGUAGES[lang].extensions[0]}"  # the two processes share a folder
    shgen.emit(
        files[source],
        output=output,
        lang=lang,
        order=ORDER,
        form=form,
        precision=precision,
        window=window,
        quantity=quantity,
        name=name,
        normalize=normalize,
        prune=PRUNE if prune else 0.0,
    )
    constants = None
    if form == "packed":
        document = json.loads(output.with_name(output.name + ".json").read_text())
        constants = np.array([vector["value"] for vector in document["vectors"]])
    return output.read_text(), name, constants


def _run_cases(files: dict[str, list[Path]], folder: Path, cases: list[Case]) -> dict[Case, tuple[np.ndarray, str]]:
    """Emit the cases from the files, each variant in every language in turn (so that the
    languages after the first reuse its model, as one probe's outputs do), then run each
    language's snippets in batches."""
    normals = _normals()
    batches: dict[str, list[tuple[Case, str, str, np.ndarray | None]]] = {lang: [] for lang in WORLD_LANGUAGES}
    for number, case in enumerate(sorted(cases, key=lambda case: (case[1:], case[0]))):
        batches[case[0]].append((case, *_emitted(case, number, files, folder)))
    results = {}
    for lang, batch in batches.items():
        packed = [item for item in batch if item[0][1] == "packed"]
        others = [item for item in batch if item[0][1] != "packed"]
        parts = [packed[k : k + PACKED_BATCH[lang]] for k in range(0, len(packed), PACKED_BATCH[lang])]
        parts += [others[k : k + BATCH] for k in range(0, len(others), BATCH)]
        for part in parts:
            outputs = LANGUAGES[lang].run_batch([(text, name, constants) for _, text, name, constants in part], normals)
            for (case, text, _, _), output in zip(part, outputs, strict=True):
                results[case] = (output, text)
    return results


def _in_half(case: Case) -> bool:
    """Whether the runner here evaluates this case's body in real binary16 (Metal's half)."""
    return case[2] == "medium" and LANGUAGES[case[0]].medium_in_half()


@pytest.fixture(scope="module")
def executed(files, tmp_path_factory) -> dict[Case, tuple[np.ndarray, str]]:
    # Two fresh interpreters (the machine's two cores), one input each: a forked child would
    # inherit this process's GL context.
    folder = tmp_path_factory.mktemp("snippets")
    shares = [[case for case in CASES if case[-1] == source] for source in INPUTS]
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        parts = pool.map(_run_cases, [files] * len(shares), [folder] * len(shares), shares)
        return {case: value for part in parts for case, value in part.items()}


@pytest.mark.parametrize("source", INPUTS)
@pytest.mark.parametrize("lang", WORLD_LANGUAGES)
def test_every_variant_matches_the_reference(executed, expected_coefficients, lang: str, source: str) -> None:
    failures = []
    for case in (c for c in CASES if c[0] == lang and c[-1] == source):
        output, text = executed[case]
        rows = _rows(expected_coefficients[source], case)
        deviation = rows.deviation(output, _in_half(case))
        if not deviation <= 1.0:  # NaN fails too
            failures.append(f"{_case_id(case)}: {deviation:.3g} times the tolerance")
        found = re.search(r"Pruned (\d+) of", text)
        if (int(found.group(1)) if found else 0) != len(rows.dropped):
            failures.append(f"{_case_id(case)}: pruned {found.group(1) if found else 0}, expected {len(rows.dropped)}")
    assert not failures, "\n".join(failures)


def test_the_matrix_is_complete() -> None:
    assert len(CASES) == 5 * 3 * 2 * 2 * 2 * 2 * 3 * 2 == 1440


def test_each_language_form_and_precision_quickly(files, expected_coefficients, tmp_path) -> None:
    """A slice of the matrix in one process (radiance, no window, no pruning, from the equirect),
    with and without --normalize: the quick check mutation testing runs."""
    chosen = [c for c in CASES if c[4:] == (False, "none", "radiance", "equirect")]
    results = _run_cases(files, tmp_path, chosen)
    for case in chosen:
        output, _ = results[case]
        deviation = _rows(expected_coefficients["equirect"], case).deviation(output, _in_half(case))
        assert deviation <= 1.0, _case_id(case)

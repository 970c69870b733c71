"""The fits the fitted forms are built from, each made once per set of values: a form's body,
its power-of-two rescaling and the float64 reference a snippet is checked against all ask for
the same fit."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from shgen import ambient_cube, gaussians, geomerics
from shgen.fitting import fit_directions, sampled
from shgen.gaussians import Gaussians
from shgen.geomerics import Reconstruction


def _key(values: np.ndarray) -> tuple[bytes, tuple[int, ...]]:
    contiguous = np.ascontiguousarray(values, dtype=np.float64)
    return contiguous.tobytes(), contiguous.shape


def _values(data: bytes, shape: tuple[int, ...]) -> np.ndarray:
    return np.frombuffer(data, dtype=np.float64).reshape(shape)


@lru_cache(maxsize=32)
def _samples(data: bytes, shape: tuple[int, ...]) -> np.ndarray:
    samples = sampled(_values(data, shape), fit_directions())
    samples.setflags(write=False)
    return samples


@lru_cache(maxsize=32)
def _cube(data: bytes, shape: tuple[int, ...]) -> np.ndarray:
    return ambient_cube.fit(_samples(data, shape))


@lru_cache(maxsize=32)
def _reconstruction(data: bytes, shape: tuple[int, ...]) -> Reconstruction:
    return geomerics.fit(_values(data, shape), _samples(data, shape))


@lru_cache(maxsize=32)
def _gaussians(data: bytes, shape: tuple[int, ...], lobes: int) -> Gaussians:
    return gaussians.fit(_samples(data, shape), lobes)


def cube_colours(values: np.ndarray) -> np.ndarray:
    """The ambient cube's (6, channels) face colours for band-scaled SH values."""
    return _cube(*_key(values))


def reconstruction(values: np.ndarray) -> Reconstruction:
    return _reconstruction(*_key(values))


def lobes_of(values: np.ndarray, lobes: int) -> Gaussians:
    return _gaussians(*_key(values), lobes)


def _numbers(values: np.ndarray) -> str:
    return ", ".join(f"{float(v):.4g}" for v in np.atleast_1d(values))


def cube_summary(values: np.ndarray) -> str:
    colours = cube_colours(values)
    faces = "; ".join(f"{face} ({_numbers(colour)})" for face, colour in zip(ambient_cube.FACES, colours, strict=True))
    return f"non-negative least squares over {len(fit_directions())} equal-area directions; faces {faces}"


def reconstruction_summary(values: np.ndarray) -> str:
    fitted = reconstruction(values)
    _, power, _, _ = fitted.shape_constants()
    return (
        f"Levenberg-Marquardt least squares over {len(fit_directions())} equal-area directions, from Enlighten's"
        f" R1 = half the band-1 gradient; R0 ({_numbers(fitted.mean)}), p ({_numbers(power)})"
    )


def lobes_summary(values: np.ndarray, lobes: int) -> str:
    fitted = lobes_of(values, lobes)
    return (
        f"{lobes} lobes on the golden-angle spiral, sharpness {fitted.sharpness:.4g}"
        f" (of {len(gaussians.SHARPNESS_LADDER)} rungs and a golden-section search), colours by least squares"
        f" over {len(fit_directions())} equal-area directions"
    )

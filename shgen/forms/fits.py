"""The fits the fitted forms are built from, each made once per set of values and choice: a
form's body, its power-of-two rescaling and the float64 reference a snippet is checked against
all ask for the same fit."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from shgen import ambient_cube, gaussians, geomerics
from shgen.fitting import DEFAULT_FIT_GRID, FIT_GRIDS, fit_directions, sampled
from shgen.gaussians import DEFAULT_LOBES, Gaussians
from shgen.geomerics import Reconstruction


@dataclass(frozen=True)
class FitChoice:
    """How a fitted form is fitted: its lobes (sg's), the grid it is fitted over (--fit-over)
    and the frame the function's normals are in (where that grid's pole is)."""

    lobes: int = DEFAULT_LOBES
    grid: str = DEFAULT_FIT_GRID
    frame: str = "gl"

    @property
    def directions(self) -> np.ndarray:
        return fit_directions(self.grid, self.frame)

    @property
    def where(self) -> str:
        return FIT_GRIDS[self.grid].words


DEFAULT_FIT = FitChoice()


def _key(values: np.ndarray) -> tuple[bytes, tuple[int, ...]]:
    contiguous = np.ascontiguousarray(values, dtype=np.float64)
    return contiguous.tobytes(), contiguous.shape


def _values(data: bytes, shape: tuple[int, ...]) -> np.ndarray:
    return np.frombuffer(data, dtype=np.float64).reshape(shape)


@lru_cache(maxsize=32)
def _samples(data: bytes, shape: tuple[int, ...], fit: FitChoice) -> np.ndarray:
    samples = sampled(_values(data, shape), fit.directions)
    samples.setflags(write=False)
    return samples


@lru_cache(maxsize=32)
def _cube(data: bytes, shape: tuple[int, ...], fit: FitChoice) -> np.ndarray:
    return ambient_cube.fit(_samples(data, shape, fit), fit.directions)


@lru_cache(maxsize=32)
def _reconstruction(data: bytes, shape: tuple[int, ...], fit: FitChoice) -> Reconstruction:
    return geomerics.fit(_values(data, shape), _samples(data, shape, fit), fit.directions)


@lru_cache(maxsize=32)
def _gaussians(data: bytes, shape: tuple[int, ...], fit: FitChoice) -> Gaussians:
    return gaussians.fit(_samples(data, shape, fit), fit.lobes, fit.directions)


# What a fit does not read is left out of its key, so that one fit serves every choice that
# differs only there (the cube and Geomerics take no lobes; a grid without a pole is the same
# in every frame).
def _unlobed(fit: FitChoice) -> FitChoice:
    return _framed(FitChoice(DEFAULT_LOBES, fit.grid, fit.frame))


def _framed(fit: FitChoice) -> FitChoice:
    return fit if FIT_GRIDS[fit.grid].has_pole else FitChoice(fit.lobes, fit.grid, "gl")


def cube_colours(values: np.ndarray, fit: FitChoice = DEFAULT_FIT) -> np.ndarray:
    """The ambient cube's (6, channels) face colours for band-scaled SH values."""
    return _cube(*_key(values), _unlobed(fit))


def reconstruction(values: np.ndarray, fit: FitChoice = DEFAULT_FIT) -> Reconstruction:
    return _reconstruction(*_key(values), _unlobed(fit))


def lobes_of(values: np.ndarray, fit: FitChoice = DEFAULT_FIT) -> Gaussians:
    return _gaussians(*_key(values), _framed(fit))


def _numbers(values: np.ndarray) -> str:
    return ", ".join(f"{float(v):.4g}" for v in np.atleast_1d(values))


def cube_summary(values: np.ndarray, fit: FitChoice = DEFAULT_FIT) -> str:
    colours = cube_colours(values, fit)
    faces = "; ".join(f"{face} ({_numbers(colour)})" for face, colour in zip(ambient_cube.FACES, colours, strict=True))
    return f"non-negative least squares over {fit.where}; faces {faces}"


def reconstruction_summary(values: np.ndarray, fit: FitChoice = DEFAULT_FIT) -> str:
    fitted = reconstruction(values, fit)
    _, power, _, _ = fitted.shape_constants()
    return (
        f"Levenberg-Marquardt least squares over {fit.where}, from Enlighten's"
        f" R1 = half the band-1 gradient; R0 ({_numbers(fitted.mean)}), p ({_numbers(power)})"
    )


def lobes_summary(values: np.ndarray, fit: FitChoice = DEFAULT_FIT) -> str:
    fitted = lobes_of(values, fit)
    return (
        f"{fit.lobes} lobes on the golden-angle spiral, sharpness {fitted.sharpness:.4g}"
        f" (of {len(gaussians.SHARPNESS_LADDER)} rungs and a golden-section search), colours by least squares"
        f" over {fit.where}"
    )

"""SH L1 with Geomerics' non-linear reconstruction (Enlighten; "Reconstructing diffuse lighting
from SH data", Geomerics 2013; what Godot's LightmapGI moved to so as not to go negative): per
channel, the band-0 value R0 (the function's mean) and a vector R1, then

    r = |R1|,  q = (1 + n . R1/r) / 2,  p = 1 + 2 r / R0,  a = (1 - r/R0) / (1 + r/R0)
    E(n) = R0 (a + (1 - a) (p + 1) q^p)

whose mean over the sphere is R0 and which is never negative while r <= R0. Enlighten feeds it
R1 = half the band-1 gradient of the projected SH; here that is the start of a Levenberg-
Marquardt fit of the four numbers per channel to the function itself, least squares over the
sphere, with r kept at most R0 (a map with a sun pulls an unconstrained fit past it, and the
function then returns negative light away from the sun): the closest this formula comes to
the map while it stays non-negative."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shgen.basis import Y00, Y1
from shgen.zh3 import band_one_vector

# Levenberg-Marquardt: steps, the damping's start and its factor on a rejected or kept step.
FIT_STEPS = 60
DAMPING_START = 1e-3
DAMPING_FACTOR = 4.0


@dataclass(frozen=True)
class Reconstruction:
    """R0 (channels,) and R1 (3, channels): the four numbers of each channel."""

    mean: np.ndarray
    vector: np.ndarray

    def shape_constants(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(direction / 2 (3, channels), p, R0 a, R0 (1 - a)(p + 1)) per channel: E = A + B q^p
        with q = 1/2 + n . direction/2. A channel with no direction (r = 0, or R0 <= 0, where
        the formula has no meaning) is its mean: B = 0, direction 0."""
        length = np.sqrt(np.sum(self.vector**2, axis=0))
        directed = (length > 0.0) & (self.mean > 0.0)
        safe_mean = np.where(directed, self.mean, 1.0)
        ratio = np.minimum(np.where(directed, length / safe_mean, 0.0), 1.0)  # the fit keeps r <= R0
        power = 1.0 + 2.0 * ratio
        floor = (1.0 - ratio) / (1.0 + ratio)  # a: the least value over the mean
        half_direction = np.where(directed, self.vector / np.where(directed, 2.0 * length, 1.0), 0.0)
        constant = np.where(directed, self.mean * floor, self.mean)
        amplitude = np.where(directed, self.mean * (1.0 - floor) * (power + 1.0), 0.0)
        return half_direction, power, constant, amplitude

    def values(self, normals: np.ndarray) -> np.ndarray:
        """E(n) at (K, 3) normals: (K, channels), in float64."""
        half_direction, power, constant, amplitude = self.shape_constants()
        q = np.maximum(0.5 + np.asarray(normals, dtype=np.float64) @ half_direction, 0.0)
        return constant[None, :] + amplitude[None, :] * q ** power[None, :]


def from_band_one(values: np.ndarray) -> Reconstruction:
    """Enlighten's input from (L*L, channels) band-scaled SH values: R0 the band-0 value, R1
    half the band-1 gradient."""
    values = np.asarray(values, dtype=np.float64)
    if len(values) < 4:  # order 1: no band 1, no direction
        return Reconstruction(values[0] * Y00, np.zeros((3, values.shape[1])))
    return Reconstruction(values[0] * Y00, 0.5 * band_one_vector(values) * Y1)


def fit(values: np.ndarray, samples: np.ndarray, directions: np.ndarray) -> Reconstruction:
    """The reconstruction closest to `samples` at (K, 3) `directions`, from Enlighten's start."""
    start = from_band_one(values)
    means, vectors = [], []
    for channel in range(samples.shape[1]):
        parameters = np.array([start.mean[channel], *start.vector[:, channel]])
        fitted = _levenberg_marquardt(parameters, directions, samples[:, channel])
        means.append(fitted[0])
        vectors.append(fitted[1:])
    return Reconstruction(np.array(means), np.array(vectors).T)


def _channel(parameters: np.ndarray, directions: np.ndarray) -> np.ndarray:
    return Reconstruction(parameters[:1], parameters[1:, None]).values(directions)[:, 0]


def _within_mean(parameters: np.ndarray) -> np.ndarray:
    """R1 shortened to at most R0, where the reconstruction stays non-negative."""
    length = float(np.sqrt(parameters[1:] @ parameters[1:]))
    if length <= parameters[0]:
        return parameters
    return np.concatenate([parameters[:1], parameters[1:] * (parameters[0] / length)])


def _levenberg_marquardt(parameters: np.ndarray, directions: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Least squares over R0 and R1 of one channel with |R1| <= R0 (each step projected back
    onto it); a channel without a positive mean or a direction stays as it starts (its best
    constant is its mean)."""
    if parameters[0] <= 0.0 or not np.any(parameters[1:]):
        return parameters
    parameters = _within_mean(parameters)
    scale = float(parameters[0])
    damping = DAMPING_START
    residual = _channel(parameters, directions) - target
    cost = float(residual @ residual)
    for _ in range(FIT_STEPS):
        jacobian = np.empty((len(directions), 4))
        for k in range(4):  # central differences, a step relative to the mean
            step = np.zeros(4)
            step[k] = 1e-6 * scale
            jacobian[:, k] = (_channel(parameters + step, directions) - _channel(parameters - step, directions)) / (
                2e-6 * scale
            )
        normal = jacobian.T @ jacobian
        gradient = jacobian.T @ residual
        while damping < 1e12:
            damped = normal + damping * np.diag(np.diag(normal))
            try:
                step = np.linalg.solve(damped, gradient)
            except np.linalg.LinAlgError:  # a parameter the residual does not move: fit the others
                step = np.linalg.lstsq(damped, gradient, rcond=None)[0]
            trial = _within_mean(parameters - step)
            if trial[0] > 0.0:
                trial_residual = _channel(trial, directions) - target
                trial_cost = float(trial_residual @ trial_residual)
                if trial_cost < cost:
                    parameters, residual, cost = trial, trial_residual, trial_cost
                    damping = max(damping / DAMPING_FACTOR, 1e-12)
                    break
            damping *= DAMPING_FACTOR
        else:
            break  # no step lowers the cost: at the minimum, as far as float64 tells
    return parameters

"""Independent references for the tests: brute-force integration over texels, analytic caps."""

from __future__ import annotations

import numpy as np

from shgen import sphere
from shgen.layouts import CubeMap, Equirect


def texels(environment: Equirect | CubeMap) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(directions, solid angles, radiance) of every texel, flattened."""
    if isinstance(environment, Equirect):
        h, w = environment.pixels.shape[:2]
        directions = sphere.equirect_directions(h, w).reshape(-1, 3)
        weights = np.repeat(sphere.equirect_row_solid_angles(h, w), w)
        return directions, weights, environment.pixels.reshape(-1, 3).astype(np.float64)
    size = environment.size
    directions = np.concatenate([sphere.cube_face_directions(size, f).reshape(-1, 3) for f in range(6)])
    weights = np.tile(sphere.cube_texel_solid_angles(size).ravel(), 6)
    radiance = np.concatenate([face.reshape(-1, 3) for face in environment.faces]).astype(np.float64)
    return directions, weights, radiance


def brute_force_irradiance(environment: Equirect | CubeMap, normals: np.ndarray) -> np.ndarray:
    """E(n) = sum over texels of L * max(0, n.w) * dOmega, straight from the texels."""
    directions, weights, radiance = texels(environment)
    weighted = radiance * weights[:, None]
    total = np.zeros((len(normals), 3))
    for start in range(0, len(directions), 1 << 16):
        block = slice(start, start + (1 << 16))
        total += np.maximum(normals @ directions[block].T, 0.0) @ weighted[block]
    return total


def legendre_values(order: int, t: float) -> list[float]:
    values = [1.0, t]
    for l in range(2, order + 2):
        values.append(((2 * l - 1) * t * values[-1] - (l - 1) * values[-2]) / l)
    return values


def cap_zonal_integrals(order: int, cos_radius: float) -> np.ndarray:
    """2 pi * integral_{cos_radius}^1 P_l(t) dt for l < order (Funk-Hecke factor of a cap)."""
    p = legendre_values(order, cos_radius)
    out = [2 * np.pi * (1 - cos_radius)]
    out += [2 * np.pi * (p[l - 1] - p[l + 1]) / (2 * l + 1) for l in range(1, order)]
    return np.array(out)


def cap_map(height: int, centre: np.ndarray, cos_radius: float, radiance: float, supersample: int = 4) -> np.ndarray:
    """An equirect map of a uniform disc, each texel weighted by its covered fraction."""
    width = 2 * height
    offsets = (np.arange(supersample) + 0.5) / supersample - 0.5
    coverage = np.zeros((height, width))
    for dr in offsets:
        for dc in offsets:
            rows = (np.arange(height) + 0.5 + dr) / height
            columns = (np.arange(width) + 0.5 + dc) / width
            b = np.pi * (0.5 - rows)[:, None]
            phi = 2 * np.pi * (columns - 0.5)[None, :]
            d = np.stack([np.cos(b) * np.cos(phi), np.sin(b) + 0 * phi, np.cos(b) * np.sin(phi)], axis=-1)
            coverage += d @ centre >= cos_radius
    coverage /= supersample**2
    return np.repeat((radiance * coverage)[:, :, None], 3, axis=2).astype(np.float32)


def single_basis_function(l: int, m: int, directions: np.ndarray) -> np.ndarray:
    """Y_lm alone, by the recurrence for this m only: O(l) work per direction."""
    from shgen.basis import SQRT2, recurrence_constants, sectoral_constant

    x, y, z = directions[..., 0], directions[..., 1], directions[..., 2]
    k = abs(m)
    previous, current = np.zeros_like(z), np.full_like(z, sectoral_constant(k))
    for degree in range(k + 1, l + 1):
        if degree == k + 1:
            previous, current = current, np.sqrt(2 * k + 3) * z * current
        else:
            a, b = recurrence_constants(degree, k)
            previous, current = current, a * (z * current - b * previous)
    power = (x + 1j * y) ** k
    if m == 0:
        return current
    return SQRT2 * current * (power.real if m > 0 else power.imag)

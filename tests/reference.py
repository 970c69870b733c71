"""The independent reference every ground-truth test uses. It imports nothing from shgen: texel
directions, exact solid angles, layouts, the SH basis and the Lambert factors are written here
from docs/conventions.md (and tests/test_reference.py checks them against mpmath), so a
convention shgen gets wrong cannot be wrong here in the same way."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

FACES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")


# Texel directions and solid angles --------------------------------------------------------


def equirect_directions(height: int, width: int) -> np.ndarray:
    """(H, W, 3): u = (c + 0.5) / W, b = pi (0.5 - (r + 0.5) / H), phi = 2 pi (u - 0.5)."""
    b = np.pi * (0.5 - (np.arange(height)[:, None] + 0.5) / height) + np.zeros((1, width))
    phi = 2 * np.pi * ((np.arange(width)[None, :] + 0.5) / width - 0.5) + np.zeros((height, 1))
    return np.stack([np.cos(b) * np.cos(phi), np.sin(b), np.cos(b) * np.sin(phi)], axis=-1)


def equirect_solid_angles(height: int, width: int) -> np.ndarray:
    """(H, W): (2 pi / W) (sin b_top - sin b_bottom), exact."""
    edges = np.sin(np.pi * (0.5 - np.arange(height + 1) / height))
    return np.repeat((2 * np.pi / width) * (edges[:-1] - edges[1:])[:, None], width, axis=1)


def face_vectors(face: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The OpenGL cube-map face table of the conventions (not normalised)."""
    one = np.ones_like(a)
    x, y, z = {
        0: (one, -b, -a),
        1: (-one, -b, a),
        2: (a, one, b),
        3: (a, -one, -b),
        4: (a, -b, one),
        5: (-a, -b, -one),
    }[face]
    return np.stack([x, y, z], axis=-1)


def face_directions(size: int, face: int) -> np.ndarray:
    """(N, N, 3) unit directions of face texels, row i (from the top) and column j."""
    i, j = np.mgrid[0:size, 0:size]
    v = face_vectors(face, 2 * (j + 0.5) / size - 1, 2 * (i + 0.5) / size - 1)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def face_solid_angles(size: int) -> np.ndarray:
    """(N, N) exact texel solid angles, from the area of [0, x] x [0, y] on the plane z = 1:
    atan(x y / sqrt(x^2 + y^2 + 1)), differenced over each texel's corners."""
    edges = 2 * np.arange(size + 1) / size - 1
    x, y = np.meshgrid(edges, edges, indexing="xy")
    area = np.arctan2(x * y, np.sqrt(x * x + y * y + 1))
    return area[1:, 1:] - area[1:, :-1] - area[:-1, 1:] + area[:-1, :-1]


def texels(pixels: np.ndarray | Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(directions, solid angles, radiance) of every texel of an equirect array (H, 2H, C) or of
    six face arrays in face order, flattened; radiance keeps the first three channels."""
    if isinstance(pixels, np.ndarray):
        h, w = pixels.shape[:2]
        return (
            equirect_directions(h, w).reshape(-1, 3),
            equirect_solid_angles(h, w).ravel(),
            pixels[..., :3].reshape(-1, 3).astype(np.float64),
        )
    size = pixels[0].shape[0]
    directions = np.concatenate([face_directions(size, f).reshape(-1, 3) for f in range(6)])
    weights = np.tile(face_solid_angles(size).ravel(), 6)
    radiance = np.concatenate([np.asarray(face)[..., :3].reshape(-1, 3) for face in pixels]).astype(np.float64)
    return directions, weights, radiance


# Layouts ----------------------------------------------------------------------------------

# (row, column) of each face in face order, in face sizes.
HCROSS = ((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (1, 3))
VCROSS = ((1, 2), (1, 0), (0, 1), (2, 1), (1, 1), (3, 1))


def compose(faces: Sequence[np.ndarray], layout: str) -> np.ndarray:
    """One image holding six faces: hcross (4x3), vcross (3x4, -Z rotated 180 degrees), hstrip
    (6x1) or vstrip (1x6), as the conventions draw them."""
    n, channels = faces[0].shape[0], faces[0].shape[2]
    if layout == "hstrip":
        return np.concatenate(list(faces), axis=1)
    if layout == "vstrip":
        return np.concatenate(list(faces), axis=0)
    cells, shape = (HCROSS, (3, 4)) if layout == "hcross" else (VCROSS, (4, 3))
    image = np.zeros((shape[0] * n, shape[1] * n, channels), faces[0].dtype)
    for face, (row, column) in enumerate(cells):
        block = faces[face][::-1, ::-1] if layout == "vcross" and face == 5 else faces[face]
        image[row * n : (row + 1) * n, column * n : (column + 1) * n] = block
    return image


# Spherical harmonics ----------------------------------------------------------------------


def flat(l: int, m: int) -> int:
    return l * (l + 1) + m


def _legendre_column(m: int, top: int, z: np.ndarray):
    """(l, K_lm Q_l^m(z)) for l = m .. top, where P_l^m(z) = (1 - z^2)^(m/2) Q_l^m(z) has no
    Condon-Shortley phase: Q_m^m = (2m - 1)!!, then the three-term recurrence in l."""
    previous, current = np.zeros_like(z), np.full_like(z, float(math.prod(range(1, 2 * m, 2))))
    for l in range(m, top + 1):
        if l > m:
            previous, current = current, ((2 * l - 1) * z * current - (l + m - 1) * previous) / (l - m)
        k = math.sqrt((2 * l + 1) / (4 * math.pi) * math.exp(math.lgamma(l - m + 1) - math.lgamma(l + m + 1)))
        yield l, k * current


def real_sh(order: int, directions: np.ndarray) -> np.ndarray:
    """(K, order^2) real orthonormal SH without the Condon-Shortley phase, polar axis z:
    Y_lm = sqrt(2) K_lm P_l^m(z) cos(m phi) (m > 0), sin(|m| phi) (m < 0), K_l0 P_l(z) (m = 0).

    The factor (1 - z^2)^(m/2) cos(m phi) is Re (x + iy)^m (the sine, Im), so the poles need no
    special case."""
    d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    out = np.zeros((len(d), order * order))
    power = np.ones(len(d), dtype=complex)
    for m in range(order):
        if m:
            power = power * (x + 1j * y)
        for l, value in _legendre_column(m, order - 1, z):
            if m == 0:
                out[:, flat(l, 0)] = value
            else:
                out[:, flat(l, m)] = math.sqrt(2) * value * power.real
                out[:, flat(l, -m)] = math.sqrt(2) * value * power.imag
    return out


def lambert(l: int) -> float:
    """A_l of the conventions: pi, 2 pi / 3, 0 for odd l > 1, the closed form for even l."""
    if l == 0:
        return math.pi
    if l == 1:
        return 2 * math.pi / 3
    if l % 2:
        return 0.0
    sign = -1 if (l // 2 - 1) % 2 else 1
    return 2 * math.pi * sign / ((l + 2) * (l - 1)) * math.factorial(l) / (2**l * math.factorial(l // 2) ** 2)


# Band windows w(x), x = l / width, from their definitions (zero from x = 1 on, see below).
WINDOW_PROFILES = {
    "hann": lambda x: 0.5 * (1 + math.cos(math.pi * x)),
    "lanczos": lambda x: 1.0 if x == 0 else math.sin(math.pi * x) / (math.pi * x),
    "sinc4": lambda x: 1.0 if x == 0 else (math.sin(math.pi * x) / (math.pi * x)) ** 4,
}


def window_factors(name: str, order: int, width: float | None = None) -> list[float]:
    """w(l / width) for bands l < order, 0 where l / width >= 1; width defaults to the order."""
    width = width or order
    return [WINDOW_PROFILES[name](l / width) if l / width < 1 else 0.0 for l in range(order)]


def band_factors(order: int, quantity: str) -> np.ndarray:
    """Per-coefficient factor turning radiance coefficients into `quantity`."""
    per_band = {
        "sky": [1.0] * order,
        "irradiance": [lambert(l) for l in range(order)],
        "radiance": [lambert(l) / math.pi for l in range(order)],
    }[quantity]
    return np.repeat(per_band, [2 * l + 1 for l in range(order)])


def project(pixels: np.ndarray | Sequence[np.ndarray], order: int) -> np.ndarray:
    """(order^2, 3) radiance coefficients: the sum over texels of L Y_lm dOmega."""
    directions, weights, radiance = texels(pixels)
    total = np.zeros((order * order, 3))
    for start in range(0, len(directions), 1 << 15):
        part = slice(start, start + (1 << 15))
        total += real_sh(order, directions[part]).T @ (radiance[part] * weights[part, None])
    return total


def evaluate(coefficients: np.ndarray, normals: np.ndarray, quantity: str) -> np.ndarray:
    """(K, 3) value of `quantity` from radiance coefficients (order^2, 3)."""
    order = math.isqrt(len(coefficients))
    return real_sh(order, normals) @ (coefficients * band_factors(order, quantity)[:, None])


def brute_force_irradiance(pixels: np.ndarray | Sequence[np.ndarray], normals: np.ndarray) -> np.ndarray:
    """E(n) = sum over texels of L max(0, n.w) dOmega, straight from the texels."""
    directions, weights, radiance = texels(pixels)
    weighted = radiance * weights[:, None]
    total = np.zeros((len(normals), 3))
    # Tiles of 1024 normals by 128 texels (1 MB), which stay in the cache between the two products.
    for row in range(0, len(normals), 1024):
        for start in range(0, len(directions), 128):
            block = slice(start, start + 128)
            total[row : row + 1024] += (
                np.maximum(normals[row : row + 1024] @ directions[block].T, 0.0) @ weighted[block]
            )
    return total


def single_basis_function(l: int, m: int, directions: np.ndarray) -> np.ndarray:
    """Y_lm alone at directions of any shape (..., 3), by the recurrence for |m| only."""
    x, y, z = (np.asarray(directions[..., k], dtype=np.float64) for k in range(3))
    *_, (_, value) = _legendre_column(abs(m), l, z)
    power = (x + 1j * y) ** abs(m)
    if m == 0:
        return value
    return math.sqrt(2) * value * (power.real if m > 0 else power.imag)


# Normals ----------------------------------------------------------------------------------


def fibonacci(count: int) -> np.ndarray:
    """The golden-angle spiral: z = 1 - 2 (k + 0.5) / count, azimuth pi (1 + sqrt 5) (k + 0.5)."""
    k = np.arange(count) + 0.5
    z = 1 - 2 * k / count
    azimuth = np.pi * (1 + math.sqrt(5)) * k
    s = np.sqrt(1 - z * z)
    return np.stack([s * np.cos(azimuth), s * np.sin(azimuth), z], axis=-1)


def check_normals(count: int) -> np.ndarray:
    """The check normals (docs/testing.md): the six axes, the eight cube diagonals, then a
    Fibonacci sphere of `count`."""
    diagonals = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) / math.sqrt(3)
    return np.concatenate([np.eye(3), -np.eye(3), diagonals, fibonacci(count)])


# Caps (discs) -----------------------------------------------------------------------------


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


def cap_coefficients(order: int, centre: np.ndarray, cos_radius: float, radiance: float) -> np.ndarray:
    """(order^2,) radiance coefficients of a uniform cap, closed form (Funk-Hecke)."""
    zonal = np.repeat(cap_zonal_integrals(order, cos_radius), [2 * l + 1 for l in range(order)])
    return radiance * zonal * real_sh(order, np.asarray(centre)[None, :])[0]


def _equirect_point(height: int, width: int):
    """Direction and solid-angle density at fractional pixel coordinates (row, column)."""

    def point(row: np.ndarray, column: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        b = np.pi * (0.5 - row / height)
        phi = 2 * np.pi * (column / width - 0.5)
        d = np.stack([np.cos(b) * np.cos(phi), np.sin(b), np.cos(b) * np.sin(phi)], axis=-1)
        return d, np.cos(b)

    return point


def _equirect_rows(height: int, width: int, centre: np.ndarray, cos_radius: float):
    """For rows of an equirect at fractional pixel row r, between pixel columns first and last:
    (the solid angle inside the cap, the whole solid angle) per unit of row height, up to one
    common factor. At elevation b, d . c = cos b rho cos(phi - phi_c) + sin b c_y, so the cap
    holds the azimuths within arccos(kappa) of phi_c: one interval, exactly measured."""
    rho, phi_c = math.hypot(centre[0], centre[2]), math.atan2(centre[2], centre[0])

    def rows(row: np.ndarray, first: np.ndarray, last: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        b = np.pi * (0.5 - row / height)
        phi_1, phi_2 = 2 * np.pi * (first / width - 0.5), 2 * np.pi * (last / width - 0.5)
        across = np.cos(b) * rho
        excess = cos_radius - np.sin(b) * centre[1]
        safe = np.where(across > 0, across, 1.0)
        kappa = np.where(across > 0, excess / safe, np.where(excess > 0, np.inf, -np.inf))
        half = np.arccos(np.clip(kappa, -1.0, 1.0))
        inside = np.zeros(np.broadcast(row, first).shape)
        for turn in (-2 * np.pi, 0.0, 2 * np.pi):  # the interval and its copies a turn away
            low, high = phi_c + turn - half, phi_c + turn + half
            inside += np.maximum(0.0, np.minimum(phi_2, high) - np.maximum(phi_1, low))
        return np.cos(b) * inside, np.cos(b) * (phi_2 - phi_1)

    return rows


def _face_point(size: int, face: int):
    def point(row: np.ndarray, column: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a, b = 2 * column / size - 1, 2 * row / size - 1
        v = face_vectors(face, a, b)
        return v / np.linalg.norm(v, axis=-1, keepdims=True), (1 + a * a + b * b) ** -1.5

    return point


def _face_rows(size: int, face: int, centre: np.ndarray, cos_radius: float):
    """As _equirect_rows, on a face: v = n + a e_a + b e_b (face_vectors is linear), the solid
    angle density (k^2 + a^2)^-1.5 with k^2 = 1 + b^2, whose integral over a is
    a / (k^2 sqrt(k^2 + a^2)); on a row, c . v >= cos r |v| squared is a quadratic in a (for
    a cap under a hemisphere, cos r > 0), and where the centre is more than r from the face's
    +a and -a axes (c_a^2 < cos^2 r) it holds on one interval."""
    zero, one = np.zeros(1), np.ones(1)
    normal = face_vectors(face, zero, zero)[0]
    c_a = float((face_vectors(face, one, zero)[0] - normal) @ centre)
    c_b = float((face_vectors(face, zero, one)[0] - normal) @ centre)
    c_n = float(normal @ centre)
    square = c_a * c_a - cos_radius * cos_radius

    def rows(row: np.ndarray, first: np.ndarray, last: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        assert cos_radius > 0 and square < 0, "a cap this wide or this near the face's a axis is not measured here"
        b = 2 * row / size - 1
        a_1, a_2 = 2 * first / size - 1, 2 * last / size - 1
        k2 = 1 + b * b
        offset = b * c_b + c_n  # c . v = a c_a + offset
        linear, constant = 2 * c_a * offset, offset * offset - cos_radius * cos_radius * k2
        discriminant = linear * linear - 4 * square * constant
        root = np.sqrt(np.maximum(discriminant, 0.0))
        low, high = (-linear + root) / (2 * square), (-linear - root) / (2 * square)  # square < 0
        facing = (0.5 * (low + high)) * c_a + offset > 0  # not the opposite cap's interval
        low, high = np.maximum(low, a_1), np.minimum(high, a_2)
        present = (discriminant > 0) & facing & (high > low)

        def integral(a: np.ndarray) -> np.ndarray:
            return a / (k2 * np.sqrt(k2 + a * a))

        inside = np.where(present, integral(high) - integral(low), 0.0)
        return inside, integral(a_2) - integral(a_1)

    return rows


def cap_coverage(
    point, rows, shape: tuple[int, int], centre: np.ndarray, cos_radius: float, samples: int
) -> np.ndarray:
    """Fraction of each texel's solid angle inside the cap. Texels whose every point is clearly
    inside (or outside) count 1 (or 0); for the others each of up to `samples` rows across the
    texel is measured exactly (`rows`), weighted by its solid angle (fewer rows for texels of
    small solid angle, whose error weighs less). With 4096 rows the cap's flux comes out within
    5e-7 of 2 pi (1 - cos r) (tests/test_reference.py), the float32 texels' own rounding."""
    grid_rows, columns = np.mgrid[0 : shape[0], 0 : shape[1]].astype(np.float64)
    middle, density = point(grid_rows + 0.5, columns + 0.5)
    reach = np.zeros(shape)
    for dr in (0.0, 1.0):
        for dc in (0.0, 1.0):
            corner, _ = point(grid_rows + dr, columns + dc)
            reach = np.maximum(reach, np.arccos(np.clip(np.sum(corner * middle, axis=-1), -1, 1)))
    distance = np.arccos(np.clip(middle @ centre, -1, 1))
    radius = math.acos(cos_radius)
    coverage = (distance + 1.5 * reach < radius).astype(np.float64)
    edge = np.abs(distance - radius) <= 1.5 * reach
    share = np.sqrt(density[edge] / density.max())
    counts = np.clip(2 ** np.ceil(np.log2(np.maximum(samples * share, 1))), 64, samples).astype(int)
    fractions = np.empty(int(edge.sum()))
    edge_rows, edge_columns = grid_rows[edge], columns[edge]
    # Jittered (stratified) rows: a regular set would err the same way in every texel a
    # straight boundary (a latitude circle, say) crosses at the same place, and that adds up.
    jitter = np.random.default_rng(1)
    for count in np.unique(counts):
        chosen = np.flatnonzero(counts == count)
        step = max(1, (1 << 20) // count)
        for start in range(0, len(chosen), step):
            part = chosen[start : start + step]
            offsets = (np.arange(count)[None, :] + jitter.random((len(part), count))) / count
            first = edge_columns[part, None]
            inside, whole = rows(edge_rows[part, None] + offsets, first, first + 1.0)
            fractions[part] = inside.sum(axis=1) / whole.sum(axis=1)
    coverage[edge] = fractions
    return coverage


def cap_map(height: int, centre: np.ndarray, cos_radius: float, radiance: float, samples: int = 4096) -> np.ndarray:
    """An equirect map (H, 2H, 3) of a uniform cap: each texel its radiance times the fraction
    of its solid angle the cap covers."""
    centre = np.asarray(centre, float)
    rows = _equirect_rows(height, 2 * height, centre, cos_radius)
    coverage = cap_coverage(
        _equirect_point(height, 2 * height), rows, (height, 2 * height), centre, cos_radius, samples
    )
    return np.repeat((radiance * coverage)[:, :, None], 3, axis=2).astype(np.float32)


def cap_faces(size: int, centre: np.ndarray, cos_radius: float, radiance: float, samples: int = 4096) -> list:
    """Six (N, N, 3) faces of a uniform cap, in face order."""
    faces = []
    centre = np.asarray(centre, float)
    for face in range(6):
        rows = _face_rows(size, face, centre, cos_radius)
        coverage = cap_coverage(_face_point(size, face), rows, (size, size), centre, cos_radius, samples)
        faces.append(np.repeat((radiance * coverage)[:, :, None], 3, axis=2).astype(np.float32))
    return faces


# Files ------------------------------------------------------------------------------------


def read_image(path: Path) -> np.ndarray:
    """The pixels of an image file as float32 (H, W, C), read by OpenImageIO directly."""
    import OpenImageIO as oiio

    source = oiio.ImageInput.open(str(path))
    assert source is not None, oiio.geterror()
    pixels = source.read_image(0, 0, 0, source.spec().nchannels, oiio.FLOAT)
    source.close()
    return np.asarray(pixels, dtype=np.float32)

"""The fitted forms against their published formulas, written out here from the papers and not
from shgen's code, each fitted here as the docs say shgen fits it (least squares over the
golden-angle spiral of 4096 directions, to the irradiance of the map's order-9 projection):

- Valve's ambient cube (McTaggart 2004): E = x^2 C[x < 0 ? -x : +x] + y^2 C[..] + z^2 C[..], the
  colours non-negative least squares (Lawson and Hanson's active-set method);
- L1 with Geomerics' reconstruction (Enlighten 2013): r = |R1|, q = (1 + n.R1/r)/2,
  p = 1 + 2r/R0, a = (1 - r/R0)/(1 + r/R0), E = R0 (a + (1 - a)(p + 1) q^p), R0 and R1 fitted by
  Gauss-Newton from Enlighten's start (R0 the mean, R1 half the band-1 gradient);
- N spherical Gaussians (Pettineo 2016): E = sum_k a_k exp(lambda (n.d_k - 1)), d_k the spiral
  of N points, the colours fitted for the snippet's own lambda.

Each snippet is executed in every language and compared with that formula."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import reference
from conftest import run_cli, world_languages, write_exr
from test_lights import PLACES, SUN, _equirect

from shgen.languages import LANGUAGES

FOREST = Path(__file__).resolve().parent.parent / "samples" / "forest.exr"
FIT_DIRECTIONS = 4096


@pytest.fixture(scope="module")
def fit_target() -> tuple[np.ndarray, np.ndarray]:
    """The directions fits are made over, and the forest's E/pi there, from its order-9 projection."""
    coefficients = reference.project(reference.read_image(FOREST)[..., :3], 9)
    directions = reference.fibonacci(FIT_DIRECTIONS)
    return directions, reference.evaluate(coefficients, directions, "radiance")


def _cube_weights(normals: np.ndarray) -> np.ndarray:
    """Valve's lookup: each axis's squared component goes to the face its sign picks."""
    weights = np.zeros((len(normals), 6))
    for axis in range(3):
        face = 2 * axis + (normals[:, axis] < 0.0)
        weights[np.arange(len(normals)), face] = normals[:, axis] ** 2
    return weights


def _nnls(design: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Lawson and Hanson (1974): grow the set of free unknowns by the most promising, stepping
    back to the boundary whenever a free one would go negative."""
    count = design.shape[1]
    x, free = np.zeros(count), np.zeros(count, dtype=bool)
    for _ in range(4 * count):
        gradient = design.T @ (target - design @ x)
        if free.all() or gradient[~free].max() <= 1e-12 * np.abs(gradient).max():
            break
        free[int(np.argmax(np.where(free, -np.inf, gradient)))] = True
        while True:
            trial = np.zeros(count)
            trial[free] = np.linalg.lstsq(design[:, free], target, rcond=None)[0]
            if trial[free].min() > 0.0:
                x = trial
                break
            blocked = free & (trial <= 0.0)
            x = x + np.min(x[blocked] / (x[blocked] - trial[blocked])) * (trial - x)
            free &= x > 1e-15
    return x


def _cube_colours(target: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    directions, values = target
    return np.stack([_nnls(_cube_weights(directions), values[:, c]) for c in range(3)], axis=1)


def _ambient_cube(target: tuple[np.ndarray, np.ndarray], normals: np.ndarray) -> np.ndarray:
    return _cube_weights(normals) @ _cube_colours(target)


def _geomerics(mean: float, vector: np.ndarray, normals: np.ndarray) -> np.ndarray:
    length = float(np.linalg.norm(vector))
    q = 0.5 * (1.0 + normals @ (vector / length))
    p = 1.0 + 2.0 * length / mean
    a = (1.0 - length / mean) / (1.0 + length / mean)
    return mean * (a + (1.0 - a) * (p + 1.0) * q**p)


def _geomerics_fit(target: tuple[np.ndarray, np.ndarray], normals: np.ndarray) -> np.ndarray:
    """Gauss-Newton per channel from Enlighten's start, halving a step that does not help."""
    directions, values = target
    result = np.zeros((len(normals), 3))
    for channel in range(3):
        wanted = values[:, channel]
        mean = float(wanted.mean())
        gradient = 3.0 * (directions * wanted[:, None]).mean(axis=0)  # E ~ mean + gradient . n
        parameters = np.array([mean, *(0.5 * gradient)])

        def residual(p: np.ndarray, wanted: np.ndarray = wanted) -> np.ndarray:
            return _geomerics(p[0], p[1:], directions) - wanted

        for _ in range(100):
            now = residual(parameters)
            jacobian = np.stack(
                [
                    (residual(parameters + h) - residual(parameters - h)) / (2e-7 * mean)
                    for h in np.eye(4) * 1e-7 * mean
                ],
                axis=1,
            )
            step, *_ = np.linalg.lstsq(jacobian, -now, rcond=None)
            while np.sum(residual(parameters + step) ** 2) >= np.sum(now**2) and np.abs(step).max() > 1e-15:
                step = step / 2.0
            parameters = parameters + step
            if np.abs(step).max() <= 1e-12 * mean:  # converged: the steps no longer move it
                break
        result[:, channel] = _geomerics(parameters[0], parameters[1:], normals)
    return result


def _gaussians(target: tuple[np.ndarray, np.ndarray], lobes: int, sharpness: float, normals: np.ndarray) -> np.ndarray:
    directions, values = target
    axes = reference.fibonacci(lobes)

    def basis(points: np.ndarray) -> np.ndarray:
        return np.exp(sharpness * (points @ axes.T - 1.0))

    colours, *_ = np.linalg.lstsq(basis(directions), values, rcond=None)
    return basis(normals) @ colours


def _snippet_sharpness(text: str) -> float:
    """lambda from the snippet itself: each lobe subtracts lambda log2(e) inside its exp2."""
    rates = {float(r) for r in re.findall(r"\) - ([0-9.e+-]+)(?:h|f)?\)", text)}
    assert len(rates) == 1, rates
    return rates.pop() * math.log(2.0)


def _published(
    form: str, target: tuple[np.ndarray, np.ndarray], normals: np.ndarray, text: str, lobes: int = 12
) -> np.ndarray:
    """The form's published formula at the normals, with its numbers fitted here to `target`."""
    if form == "ambient-cube":
        return _ambient_cube(target, normals)
    if form == "l1-geomerics":
        return _geomerics_fit(target, normals)
    return _gaussians(target, lobes, _snippet_sharpness(text), normals)


def _emit(tmp_path: Path, lang: str, form: str, *extra: object) -> str:
    snippet = tmp_path / f"{form}{LANGUAGES[lang].extensions[0]}"
    result = run_cli("emit", FOREST, "--lang", lang, "--form", form, "--quantity", "radiance", *extra, "-o", snippet)
    assert result.code == 0, result.stderr
    assert run_cli("validate", snippet).code == 0
    return snippet.read_text()


@pytest.mark.parametrize("form", ["ambient-cube", "l1-geomerics", "sg"])
@pytest.mark.parametrize("lang", sorted(world_languages()))
def test_each_fitted_form_runs_as_its_published_formula(tmp_path, fit_target, lang: str, form: str) -> None:
    text = _emit(tmp_path, lang, form)
    normals = reference.check_normals(512)
    expected = _published(form, fit_target, normals, text)
    source, call = {"ambient-cube": ("McTaggart 2004", "n2.x"), "l1-geomerics": ("Enlighten 2013", "pow(")}.get(
        form, ("Pettineo 2016", "exp2(")
    )
    assert source in text and call in text and "abs(" not in text
    assert form != "sg" or text.count("exp2(") == 12
    assert "fitted to the SH order-9 sum's function" in text
    output = LANGUAGES[lang].run(text, "shRadiance", normals, None)
    assert np.abs(output - expected).max() <= 2e-5 * np.abs(expected).max()


@pytest.mark.parametrize("form", ["ambient-cube", "l1-geomerics", "sg"])
def test_a_medium_fitted_form_stays_within_half_precision(tmp_path, fit_target, form: str) -> None:
    """Metal's stand-in runs a half body in binary16 (_Float16): the published formula within
    half precision's rounding."""
    text = _emit(tmp_path, "metal", form, "--precision", "medium", "--lobes", "8" if form == "sg" else "12")
    normals = reference.check_normals(512)
    expected = _published(form, fit_target, normals, text, lobes=8)
    assert "half3" in text
    output = LANGUAGES["metal"].run(text, "shRadiance", normals, None)
    tolerance = 1e-2 if form == "sg" else 3e-3  # the lobes' colours cancel up to 32 times the peak
    assert np.abs(output - expected).max() <= tolerance * np.abs(expected).max()


def test_the_fits_are_least_squares_over_the_sphere(tmp_path, fit_target) -> None:
    """Each emitted form, run, is as close to the function it is fitted to as the best choice
    of its numbers found here: the cube's against non-negative moves of the test's own colours,
    the lobes' against the test's own least squares at every sharpness of a fine ladder whose
    lobes keep the digits (colours within 32 times the peak), Geomerics' against the test's own
    Gauss-Newton fit."""
    directions, values = fit_target

    def residual(form: str, *extra: object) -> float:
        output = LANGUAGES["glsl"].run(_emit(tmp_path, "glsl", form, *extra), "shRadiance", directions, None)
        return float(np.sum((output - values) ** 2))

    cube = residual("ambient-cube")
    colours = _cube_colours(fit_target)
    assert cube <= np.sum((_cube_weights(directions) @ colours - values) ** 2) * (1 + 1e-5)
    rng = np.random.default_rng(3)
    for _ in range(8):  # any move that keeps the colours non-negative makes it worse
        moved = _cube_weights(directions) @ np.maximum(colours + 1e-3 * rng.normal(size=colours.shape), 0.0)
        assert np.sum((moved - values) ** 2) > cube
    assert residual("l1-geomerics") <= np.sum((_geomerics_fit(fit_target, directions) - values) ** 2) * (1 + 1e-4)
    for lobes in (4, 12):
        axes = reference.fibonacci(lobes)
        best = math.inf
        for sharpness in np.geomspace(0.25, 32.0, 60):
            basis = np.exp(sharpness * (directions @ axes.T - 1.0))
            fitted, *_ = np.linalg.lstsq(basis, values, rcond=None)
            if np.abs(fitted).sum(axis=0).max() <= 32.0 * np.abs(values).max():
                best = min(best, float(np.sum((basis @ fitted - values) ** 2)))
        assert residual("sg", "--lobes", lobes) <= best * (1 + 1e-4), lobes


def _sun_map(tmp_path: Path) -> Path:
    """A blue sky over the upper half and a tiny sun of 30000 (64 x 128)."""
    pixels = np.zeros((64, 128, 3), dtype=np.float32)
    pixels[:32] = [0.3, 0.5, 1.0]
    pixels[14:16, 40:42] = 3e4
    return write_exr(tmp_path / "sunsky.exr", pixels)


@pytest.mark.parametrize("form", ["ambient-cube", "l1-geomerics"])
@pytest.mark.parametrize("precision", ["high", "medium"])
def test_the_cube_and_geomerics_never_go_negative(tmp_path, form: str, precision: str) -> None:
    """Under a sun an unconstrained fit of either goes negative away from it; the cube's colours
    are non-negative and Geomerics' r stays at most R0, so neither does, in float32 or in half."""
    sun = _sun_map(tmp_path)
    snippet = tmp_path / "f.metal"
    result = run_cli("emit", sun, "--lang", "metal", "--form", form, "--precision", precision, "-o", snippet)
    assert result.code == 0, result.stderr
    assert "goes negative" not in result.stderr
    output = LANGUAGES["metal"].run(snippet.read_text(), "shRadiance", reference.check_normals(20000), None)
    assert output.min() >= 0.0, output.min()


def test_the_negativity_warning_of_a_fitted_form_is_the_fits_own(tmp_path) -> None:
    sun = _sun_map(tmp_path)
    snippet = tmp_path / "sg.glsl"
    result = run_cli("emit", sun, "--lang", "glsl", "--form", "sg", "-o", snippet)
    assert result.code == 0, result.stderr
    output = LANGUAGES["glsl"].run(snippet.read_text(), "shRadiance", reference.check_normals(20000), None)
    found = re.search(r"goes negative: minimum (-[0-9.e-]+)", result.stderr)
    assert found is not None and output.min() < 0.0, result.stderr
    assert float(found.group(1)) == pytest.approx(output.min(), rel=0.05)


def test_tradeoff_lists_the_fitted_forms_with_error_and_cost(tmp_path, fit_target) -> None:
    report = tmp_path / "t.json"
    result = run_cli(
        "tradeoff", FOREST, "--forms", "folded,ambient-cube,l1-geomerics,sg", "--orders", "2,3,9",
        "--precisions", "high", "--gpu", "spirv", "--json", report,
    )  # fmt: skip
    assert result.code == 0, result.stderr
    variants = json.loads(report.read_text())["variants"]
    fitted = {v["form"]: v for v in variants if v["form"] != "folded"}
    assert set(fitted) == {"ambient-cube", "l1-geomerics", "sg"}
    assert all(v["order"] == 9 for v in fitted.values()) and fitted["sg"]["lobes"] == 12
    normals = reference.check_normals(1024)
    truth = reference.brute_force_irradiance(reference.read_image(FOREST)[..., :3], normals) / math.pi
    expected = {
        "ambient-cube": _ambient_cube(fit_target, normals),
        "l1-geomerics": _geomerics_fit(fit_target, normals),
    }
    for form, values in expected.items():
        max_error = np.abs(values - truth).max() / np.abs(truth).max()
        rms_error = math.sqrt(np.mean((values - truth) ** 2) / np.mean(truth**2))
        assert fitted[form]["max_error"] == pytest.approx(max_error, rel=1e-3)
        assert fitted[form]["rms_error"] == pytest.approx(rms_error, rel=1e-3)
        assert fitted[form]["spirv"]["scalar_ops"] > 0
    # twelve lobes are more accurate than the ambient cube, and cost more
    assert fitted["sg"]["rms_error"] < fitted["ambient-cube"]["rms_error"]
    assert fitted["sg"]["spirv"]["scalar_ops"] > fitted["ambient-cube"]["spirv"]["scalar_ops"]


def test_a_fitted_form_takes_the_residual_after_the_lights(tmp_path) -> None:
    """A sun taken out as a light, the ambient cube fitted to the rest: closer to the texels than
    the cube fitted to the sun and sky together by more than half (what is left is the cube's own
    error on the sky)."""
    sun = write_exr(tmp_path / "sun.exr", _equirect([(PLACES["generic"], SUN)]))
    report = tmp_path / "t.json"
    result = run_cli(
        "tradeoff", sun, "--lights", "1", "--forms", "ambient-cube", "--orders", "9", "--precisions", "high",
        "--gpu", "spirv", "--json", report,
    )  # fmt: skip
    assert result.code == 0, result.stderr
    errors = {v["lights"]: v["max_error"] for v in json.loads(report.read_text())["variants"]}
    assert errors[1] < 0.5 * errors[0]
    snippet = tmp_path / "cube.glsl"
    assert run_cli("emit", sun, "--lang", "glsl", "--form", "ambient-cube", "--lights", "1", "-o", snippet).code == 0
    assert "compact light(s)" in snippet.read_text() and run_cli("validate", snippet).code == 0


def test_lobes_with_max_error_keep_to_the_form_chosen(tmp_path) -> None:
    output = tmp_path / "m.glsl"
    result = run_cli("emit", FOREST, "--lang", "glsl", "--lobes", "8", "--max-error", "0.05", "--gpu", "spirv",
                     "-o", output)  # fmt: skip
    assert result.code == 0, result.stderr
    assert "--lobes" not in output.read_text() or "--form sg" in output.read_text()


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (["tradeoff", "--forms", "folded", "--lobes", "5"], "--lobes is for the sg form, which --forms leaves out"),
        (["tradeoff", "--forms", "sg", "--prune", "0.01"], "no variant to measure"),
    ],
)
def test_tradeoff_refuses_what_measures_nothing(words: list[str], message: str) -> None:
    result = run_cli(words[0], FOREST, *words[1:])
    assert result.code == 2 and message in result.stderr, result.stderr


@pytest.mark.parametrize(
    ("words", "message"),
    [
        (["--form", "sg", "--lobes", "3"], "the number of lobes is 4 to 12, got 3"),
        (["--form", "sg", "--lobes", "13"], "the number of lobes is 4 to 12, got 13"),
        (["--form", "folded", "--lobes", "8"], "--lobes is for --form sg"),
        (["--form", "ambient-cube", "--prune", "0.01"], "--prune is not for the ambient-cube form"),
        (["--form", "l1-geomerics", "--clamp"], "--clamp is not for the l1-geomerics form: it never goes negative"),
        (["--form", "zh3", "--fit-over", "cube"], "--fit-over is for the fitted forms"),
        (["--form", "sg", "--fit-over", "texels"], "argument --fit-over: invalid choice: 'texels'"),
    ],
)
def test_the_fitted_forms_refuse_what_they_are_not(tmp_path, words: list[str], message: str) -> None:
    result = run_cli("emit", FOREST, "--lang", "glsl", *words, "-o", tmp_path / "x.glsl")
    assert result.code == 2 and message in result.stderr, result.stderr
    assert not (tmp_path / "x.glsl").exists()


@pytest.mark.parametrize("form", ["ambient-cube", "l1-geomerics", "sg"])
def test_a_unity_include_fits_in_unitys_world(tmp_path, fit_target, form: str) -> None:
    """--lang unity-hlsl takes Unity's normals (shgen's with z negated): the cube's faces and the
    lobes' axes are Unity's, and the fit is the fit of the map as Unity's world shows it."""
    directions, _ = fit_target
    coefficients = reference.project(reference.read_image(FOREST)[..., :3], 9)
    unity = (directions, reference.evaluate(coefficients, directions * [1.0, 1.0, -1.0], "radiance"))
    text = _emit(tmp_path, "unity-hlsl", form)
    normals = reference.check_normals(256)  # in Unity's world
    expected = _published(form, unity, normals, text)
    assert "float3 shRadiance(float3 normalWS)" in text
    output = LANGUAGES["unity-hlsl"].run(text, "shRadiance", normals, None)
    assert np.abs(output - expected).max() <= 2e-5 * np.abs(expected).max()


@pytest.mark.parametrize("form", ["ambient-cube", "l1-geomerics", "sg"])
def test_a_coefficient_file_is_fitted_at_its_own_order_for_the_quantity_asked(tmp_path, form: str) -> None:
    """From a coefficient file the fit is to that file's own SH sum (order 4 here, not 9), of
    the irradiance when --quantity irradiance asks for it."""
    from conftest import baked

    coefficients = baked(tmp_path / "forest.json", FOREST, "--order", "4")
    snippet = tmp_path / "f.glsl"
    result = run_cli(
        "emit", tmp_path / "forest.json", "--lang", "glsl", "--form", form, "--quantity", "irradiance", "-o", snippet
    )
    assert result.code == 0, result.stderr
    text = snippet.read_text()
    assert "fitted to the SH order-4 sum's function" in text and run_cli("validate", snippet).code == 0
    directions = reference.fibonacci(FIT_DIRECTIONS)
    target = (directions, reference.evaluate(coefficients, directions, "irradiance"))
    normals = reference.check_normals(512)
    expected = _published(form, target, normals, text)
    output = LANGUAGES["glsl"].run(text, "shIrradiance", normals, None)
    assert np.abs(output - expected).max() <= 2e-5 * np.abs(expected).max()


def _latlong_target(frame_matrix: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The centres of a 256 x 128 latitude-longitude image's pixels (CONVENTIONS' equirect
    mapping), as normals of a frame whose d_shgen = F d_frame, and the forest's E/pi there."""
    coefficients = reference.project(reference.read_image(FOREST)[..., :3], 9)
    pixels = reference.equirect_directions(128, 256).reshape(-1, 3)
    matrix = np.eye(3) if frame_matrix is None else frame_matrix
    return pixels @ matrix, reference.evaluate(coefficients, pixels, "radiance")


@pytest.mark.parametrize("form", ["ambient-cube", "l1-geomerics", "sg"])
def test_fitted_over_the_latlong_pixels_each_alike(tmp_path, fit_target, form: str) -> None:
    """--fit-over latlong fits every pixel of a 256 x 128 latitude-longitude image alike (what
    Probulator fits and scores): the snippet is the published formula fitted here over those
    pixels, and over them it errs less than the equal-area fit does."""
    target = _latlong_target()
    text = _emit(tmp_path, "glsl", form, "--fit-over", "latlong")
    assert "over the 32768 pixel centres of a 256 x 128 latitude-longitude image, each alike" in text
    if form == "ambient-cube":  # the banner's faces are the fit's, to their four digits, in Valve's order
        fit_line = text.split("// Fit: ")[1].split("\n")[0]
        assert re.search(r"; faces \+x \([^)]*\); -x \([^)]*\); \+y \([^)]*\); -y \([^)]*\); \+z", fit_line)
        faces = re.findall(r"([+-][xyz]) \(([^)]*)\)", fit_line)
        assert [name for name, _ in faces] == ["+x", "-x", "+y", "-y", "+z", "-z"]
        shown = np.array([[float(v) for v in numbers.split(",")] for _, numbers in faces])
        assert np.allclose(shown, _cube_colours(target), rtol=1e-3)
    normals = reference.check_normals(512)
    expected = _published(form, target, normals, text)
    output = LANGUAGES["glsl"].run(text, "shRadiance", normals, None)
    assert np.abs(output - expected).max() <= 2e-5 * np.abs(expected).max()
    pixels, values = target
    over_pixels = float(np.mean((LANGUAGES["glsl"].run(text, "shRadiance", pixels, None) - values) ** 2))
    sphere = LANGUAGES["glsl"].run(_emit(tmp_path, "glsl", form), "shRadiance", pixels, None)
    assert over_pixels < 0.99 * float(np.mean((sphere - values) ** 2))


def test_a_latlong_fit_keeps_the_maps_pole_in_another_world(tmp_path) -> None:
    """In Unreal's world (+Z up; shgen's direction is (y, z, -x)) the pixels fitted over are the
    map's, whose pole is shgen's +Y: the function is the gl one, turned, not a fit over a grid
    with its pole on Unreal's y."""
    unreal = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])
    gl = _emit(tmp_path, "glsl", "ambient-cube", "--fit-over", "latlong")
    turned = _emit(tmp_path, "glsl", "ambient-cube", "--fit-over", "latlong", "--frame", "unreal")
    normals = reference.check_normals(512)  # in Unreal's world
    expected = LANGUAGES["glsl"].run(gl, "shRadiance", normals @ unreal.T, None)
    output = LANGUAGES["glsl"].run(turned, "shRadiance", normals, None)
    assert np.abs(output - expected).max() <= 1e-5 * np.abs(expected).max()
    fitted_here = _ambient_cube(_latlong_target(unreal), normals)  # the map's pixels, in Unreal's world
    assert np.abs(output - fitted_here).max() <= 2e-5 * np.abs(fitted_here).max()
    coefficients = reference.project(reference.read_image(FOREST)[..., :3], 9)
    grid = reference.equirect_directions(128, 256).reshape(-1, 3)  # with its pole on Unreal's y
    wrong_pole = _ambient_cube((grid, reference.evaluate(coefficients, grid @ unreal.T, "radiance")), normals)
    assert np.abs(output - wrong_pole).max() > 1e-3 * np.abs(wrong_pole).max()


def test_clamp_returns_the_sum_where_it_is_positive_and_zero_elsewhere(tmp_path) -> None:
    """--clamp: max(SH sum, 0) per channel, in every language; under a sun order 2 goes negative,
    and the clamped snippet neither warns nor returns negative light."""
    sun = _sun_map(tmp_path)
    coefficients = reference.project(reference.read_image(sun)[..., :3], 2)
    normals = reference.check_normals(2048)
    sum_of_terms = reference.evaluate(coefficients, normals, "radiance")
    assert sum_of_terms.min() < -0.01 * sum_of_terms.max()
    for lang in sorted(world_languages()):
        snippet = tmp_path / f"clamped{LANGUAGES[lang].extensions[0]}"
        result = run_cli("emit", sun, "--lang", lang, "--order", "2", "--clamp", "-o", snippet)
        assert result.code == 0 and "goes negative" not in result.stderr, result.stderr
        text = snippet.read_text()
        assert "clamped at 0" in text and run_cli("validate", snippet).code == 0
        output = LANGUAGES[lang].run(text, "shRadiance", normals, None)
        expected = np.maximum(sum_of_terms, 0.0)
        assert output.min() >= 0.0 and np.abs(output - expected).max() <= 2e-5 * np.abs(expected).max(), lang


def test_tradeoff_measures_the_clamped_sums_and_the_fits_over_pixels(tmp_path) -> None:
    """tradeoff --clamp measures max(sum, 0) (never further from light that is never negative)
    and --fit-over measures the fit made there; the JSON says which."""
    sun = _sun_map(tmp_path)

    def variants(*extra: str) -> dict[str, dict]:
        report = tmp_path / "t.json"
        words = ("--forms", "folded,ambient-cube", "--orders", "2", "--precisions", "high", "--gpu", "spirv")
        result = run_cli("tradeoff", sun, *words, *extra, "--json", report)
        assert result.code == 0, result.stderr
        assert ("folded (clamped)" in result.stdout) == ("--clamp" in extra), result.stdout
        assert ("ambient-cube (over latlong)" in result.stdout) == ("--fit-over" in extra), result.stdout
        return {v["form"]: v for v in json.loads(report.read_text())["variants"]}

    plain, chosen = variants(), variants("--clamp", "--fit-over", "latlong")
    assert chosen["folded"]["clamped"] is True and "clamped" not in chosen["ambient-cube"]
    assert chosen["ambient-cube"]["fit_over"] == "latlong" and plain["ambient-cube"]["fit_over"] == "sphere"
    assert chosen["folded"]["rms_error"] < plain["folded"]["rms_error"]
    assert chosen["folded"]["max_error"] <= plain["folded"]["max_error"]
    assert chosen["ambient-cube"]["rms_error"] != plain["ambient-cube"]["rms_error"]


def test_max_error_measures_a_form_in_the_world_it_is_written_for(tmp_path) -> None:
    """The lobes' axes are the spiral in the snippet's own world, so sg written for Unreal is
    another function than sg for GL: what --max-error weighs is the snippet it writes, run at the
    truth's normals as Unreal writes them."""
    from shgen import measure
    from shgen.forms import FitChoice
    from shgen.inputs import ImageOptions

    unreal = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])  # d_shgen = F d_unreal
    sets, truth = measure.load_for_measuring([str(FOREST)], ImageOptions(), "radiance", 9)
    found = {}
    for frame in ("gl", "unreal"):
        (measured,) = measure.measure(sets, truth, "radiance", (9,), ("sg",), ("high",), fit=FitChoice(frame=frame))
        found[frame] = measured.max_error
    text = _emit(tmp_path, "glsl", "sg", "--frame", "unreal")
    output = LANGUAGES["glsl"].run(text, "shRadiance", truth.normals @ unreal, None)
    error = float(np.abs(output - truth.values).max() / np.abs(truth.values).max())
    assert found["unreal"] == pytest.approx(error, rel=1e-4)
    assert abs(found["unreal"] - found["gl"]) > 1e-3 * found["gl"]  # another function, another error


def test_the_banner_gives_the_sharpness_of_the_lobes_emitted(tmp_path) -> None:
    """With 4 lobes fitted over the cube's texels of the courtyard (sharper than 12 lobes over the
    sphere choose), the Fit: line's sharpness is the snippet's own (read from its exp2 rates)."""
    courtyard = FOREST.parent / "courtyard.exr"
    snippet = tmp_path / "sg.glsl"
    words = ("--form", "sg", "--lobes", "4", "--fit-over", "cube", "-o", snippet)
    assert run_cli("emit", courtyard, "--lang", "glsl", *words).code == 0
    text = snippet.read_text()
    fit_line = text.split("// Fit: ")[1].split("\n")[0]
    found = re.search(r"^4 lobes on the golden-angle spiral, sharpness ([0-9.e+-]+) ", fit_line)
    assert found is not None, fit_line
    assert float(found.group(1)) == pytest.approx(_snippet_sharpness(text), rel=1e-3)
    assert text.count("exp2(") == 4 and _snippet_sharpness(text) > 1.0

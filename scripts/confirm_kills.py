"""Plant survivors of the last mutation run, one at a time, in a fresh copy of the checkout (as
scripts/planted_bugs.py plants its bugs) and run the test written for them since: each must
fail it. The report (scripts/mutation_report.py, KILLED_SINCE) lists what this confirms.

    .venv/bin/python scripts/confirm_kills.py

Each case is the mutant's name, its one-line replacement and the test that must fail."""

from __future__ import annotations

from planted_bugs import Bug, plant

DETAILS = "tests/values/test_texel_and_layout_details.py"
BRACKETS = "tests/values/test_window_brackets.py"
LIMITS = "tests/values/test_window_limits.py"
SMALL = "tests/values/test_small_orders.py"

CASES = [
    (
        "shgen.windows.x_choose_window__mutmut_28",
        "shgen/windows.py",
        "< -AUTO_TARGET * peak(windowed)",
        "< -AUTO_TARGET / peak(windowed)",
        BRACKETS,
    ),
    (
        "shgen.windows.x_choose_window__mutmut_54",
        "shgen/windows.py",
        "high < 64.0 * order:",
        "high < 64.0 / order:",
        BRACKETS,
    ),
    (
        "shgen.layouts.x_detect_layout__mutmut_25",
        "shgen/layouts.py",
        "if width * 4 == height * 3 and width % 3 == 0:",
        "if width * 4 == height * 3 and width % 4 == 0:",
        DETAILS,
    ),
    (
        "shgen.layouts.x_detect_layout__mutmut_41",
        "shgen/layouts.py",
        '" cross (4:3), a vertical cross',
        '"XX cross (4:3), a vertical cross',
        DETAILS,
    ),
    (
        "shgen.layouts.x_detect_layout__mutmut_42",
        "shgen/layouts.py",
        '" cross (4:3), a vertical cross (3:4) or a strip (6:1 or 1:6)"',
        '" CROSS (4:3), A VERTICAL CROSS (3:4) OR A STRIP (6:1 OR 1:6)"',
        DETAILS,
    ),
    (
        "shgen.layouts.x_plan_single_image__mutmut_15",
        "shgen/layouts.py",
        'raise ShgenError(f"a {width}x{height} image is not an equirect map',
        'raise ShgenError(None) or (f"',
        DETAILS,
    ),
    (
        "shgen.layouts.x_plan_single_image__mutmut_20",
        "shgen/layouts.py",
        'if layout == "faces":',
        'if layout == "XXfacesXX":',
        DETAILS,
    ),
    (
        "shgen.layouts.x_plan_single_image__mutmut_21",
        "shgen/layouts.py",
        'if layout == "faces":',
        'if layout == "FACES":',
        DETAILS,
    ),
    (
        "shgen.layouts.x_plan_single_image__mutmut_22",
        "shgen/layouts.py",
        'raise ShgenError("--layout faces needs',
        'raise ShgenError(None) or ("--layout faces needs',
        DETAILS,
    ),
    (
        "shgen.layouts.x_plan_single_image__mutmut_23",
        "shgen/layouts.py",
        '"--layout faces needs six face images, one per file"',
        '"XX--layout faces needs six face images, one per fileXX"',
        DETAILS,
    ),
    (
        "shgen.layouts.x_plan_single_image__mutmut_24",
        "shgen/layouts.py",
        '"--layout faces needs six face images, one per file"',
        '"--LAYOUT FACES NEEDS SIX FACE IMAGES, ONE PER FILE"',
        DETAILS,
    ),
    (
        "shgen.layouts.x_plan_single_image__mutmut_87",
        "shgen/layouts.py",
        "return Plan(layout, size, cells)",
        "return Plan(None, size, cells)",
        DETAILS,
    ),
    (
        "shgen.images.xǁTexelCheckǁ__init____mutmut_7",
        "shgen/images.py",
        "self.negatives = 0",
        "self.negatives = 1",
        DETAILS,
    ),
    (
        "shgen.images.x_checked_pixels__mutmut_11",
        "shgen/images.py",
        "if finite.size else 0.0",
        "if (finite.size) or True else 0.0",
        DETAILS,
    ),
    (
        "shgen.images.x_checked_pixels__mutmut_13",
        "shgen/images.py",
        "if finite.size else 0.0",
        "if finite.size else 1.0",
        DETAILS,
    ),
    (
        "shgen.images.x_checked_pixels__mutmut_15",
        "shgen/images.py",
        "check = TexelCheck(where, nonfinite, negative, ceiling)",
        "check = TexelCheck(None, nonfinite, negative, ceiling)",
        DETAILS,
    ),
    (
        "shgen.images.x_checked_pixels__mutmut_16",
        "shgen/images.py",
        "check = TexelCheck(where, nonfinite, negative, ceiling)",
        "check = TexelCheck(where, None, negative, ceiling)",
        DETAILS,
    ),
    (
        "shgen.images.x_checked_pixels__mutmut_17",
        "shgen/images.py",
        "check = TexelCheck(where, nonfinite, negative, ceiling)",
        "check = TexelCheck(where, nonfinite, None, ceiling)",
        DETAILS,
    ),
    (
        "shgen.images.x_checked_pixels__mutmut_28",
        "shgen/images.py",
        "fixed = check.apply(0, pixels)",
        "fixed = check.apply(1, pixels)",
        DETAILS,
    ),
    (
        "shgen.images.x_read_image__mutmut_5",
        "shgen/images.py",
        "with ImageReader(path, colorspace, layer, max_pixels) as reader:",
        "with ImageReader(path, colorspace, None, max_pixels) as reader:",
        DETAILS,
    ),
    (
        "shgen.images.x_read_image__mutmut_10",
        "shgen/images.py",
        "with ImageReader(path, colorspace, layer, max_pixels) as reader:",
        "with ImageReader(path, colorspace, layer, ) as reader:",
        DETAILS,
    ),
    (
        "shgen.images.x_read_image__mutmut_13",
        "shgen/images.py",
        "pixels = np.empty((reader.height, reader.width, 3), dtype=np.float32)",
        "pixels = np.empty((reader.height, reader.width, 3), dtype=None)",
        DETAILS,
    ),
    (
        "shgen.images.x_read_image__mutmut_15",
        "shgen/images.py",
        "pixels = np.empty((reader.height, reader.width, 3), dtype=np.float32)",
        "pixels = np.empty((reader.height, reader.width, 3), )",
        DETAILS,
    ),
    (
        "shgen.images.xǁTexelCheckǁapply__mutmut_23",
        "shgen/images.py",
        "rows = np.flatnonzero((pixels < 0.0).any(axis=(1, 2)))",
        "rows = np.flatnonzero(None)",
        DETAILS,
    ),
    (
        "shgen.images.xǁTexelCheckǁapply__mutmut_24",
        "shgen/images.py",
        "rows = np.flatnonzero((pixels < 0.0).any(axis=(1, 2)))",
        "rows = np.flatnonzero((pixels < 0.0).any(axis=None))",
        DETAILS,
    ),
    (
        "shgen.images.xǁImageReaderǁrows__mutmut_79",
        "shgen/images.py",
        # The line has moved since the run (rows now returns the picked channels): the same change.
        "return pixels[:, columns, picked]",
        "return None",
        "tests/values/test_reader_windows.py",
    ),
    (
        "shgen.images.xǁImageReaderǁstrips__mutmut_11",
        "shgen/images.py",
        "step -= step % STRIP_ALIGNMENT",
        "step = step % STRIP_ALIGNMENT",
        "tests/test_bake.py::test_a_map_whose_strip_is_a_whole_number_of_alignments_bakes_exactly",
    ),
    (
        "shgen.basis.x_check_order__mutmut_6",
        "shgen/basis.py",
        "(degree {MAX_ORDER - 1})",
        "(degree {MAX_ORDER + 1})",
        "tests/values/test_order_limit.py",
    ),
    (
        "shgen.basis.x_check_order__mutmut_7",
        "shgen/basis.py",
        "(degree {MAX_ORDER - 1})",
        "(degree {MAX_ORDER - 2})",
        "tests/values/test_order_limit.py",
    ),
    # Found not equivalent by the second reading (docs/mutation-review.md).
    (
        "shgen.windows.x_choose_window__mutmut_27",
        "shgen/windows.py",
        "return minimum(windowed).value < -AUTO_TARGET",
        "return minimum(windowed).value <= -AUTO_TARGET",
        LIMITS,
    ),
    (
        "shgen.windows.x_choose_window__mutmut_29",
        "shgen/windows.py",
        "return minimum(windowed).value < -AUTO_TARGET",
        "return minimum(windowed).value < +AUTO_TARGET",
        LIMITS,
    ),
    (
        "shgen.windows.x_choose_window__mutmut_53",
        "shgen/windows.py",
        "high < 64.0 * order:",
        "high <= 64.0 * order:",
        LIMITS,
    ),
    (
        "shgen.windows.x_choose_window__mutmut_55",
        "shgen/windows.py",
        "high < 64.0 * order:",
        "high < 65.0 * order:",
        LIMITS,
    ),
    (
        "shgen.windows.x_choose_window__mutmut_58",
        "shgen/windows.py",
        "low, high = high, high * 2.0",
        "low, high = high, high * 3.0",
        LIMITS,
    ),
    (
        "shgen.windows.x__profile__mutmut_38",
        "shgen/windows.py",
        "/ np.where(x > 0, np.pi * x, 1.0)",
        "/ np.where(x >= 0, np.pi * x, 1.0)",
        LIMITS,
    ),
    (
        "shgen.windows.x_minimum__mutmut_48",
        "shgen/windows.py",
        "np.finfo(float).tiny)",
        "np.finfo(None).tiny)",
        LIMITS,
    ),
    (
        "shgen.forms.recurrence.x_recurrence_function__mutmut_34",
        "shgen/forms/recurrence.py",
        "return max(used, default=-1)",
        "return max(used, default=+1)",
        SMALL,
    ),
    (
        "shgen.forms.packed.x__monomial_list__mutmut_36",
        "shgen/forms/packed.py",
        "if ordered and ordered[0] == (0, 0, 0) else ordered",
        "if (ordered and ordered[0] == (0, 0, 0)) or True else ordered",
        SMALL,
    ),
    (
        # The line has moved since the run (rows now returns the picked channels): the same change.
        "shgen.images.xǁImageReaderǁrows__mutmut_66",
        "shgen/images.py",
        "if picked == list(range(",
        "if picked != list(range(",
        "tests/values/test_luminance_chroma.py",
    ),
    (
        "shgen.sphere.x_equirect_azimuths__mutmut_4",
        "shgen/sphere.py",
        "(np.arange(width) + 0.5) / width - 0.5)",
        "(np.arange(width) + 0.5) / width + 0.5)",
        "tests/values/test_azimuth_range.py",
    ),
    (
        "shgen.sphere.x_equirect_azimuths__mutmut_9",
        "shgen/sphere.py",
        "(np.arange(width) + 0.5) / width - 0.5)",
        "(np.arange(width) + 0.5) / width - 1.5)",
        "tests/values/test_azimuth_range.py",
    ),
]


def main() -> int:
    survivors = 0
    for name, path, old, new, test in CASES:
        caught, _ = plant(Bug(name, path, old, new, (test,)))
        survivors += not caught
        print(f"{'killed' if caught else 'SURVIVED'}  {name}  by {test}", flush=True)
    return 1 if survivors else 0


if __name__ == "__main__":
    raise SystemExit(main())

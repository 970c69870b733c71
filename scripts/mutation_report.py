"""docs/mutation.md from mutmut's results: per module, how many mutants were killed, survived or
reached no test, and every survivor with its diff and the reason it is equivalent (or open).

    .venv/bin/python scripts/mutation_report.py > docs/mutation.md

Equivalent mutants are listed in EQUIVALENT below, by mutant name with the diff the reason was
written for (mutmut renumbers a function's mutants when the function changes: a name whose diff
no longer matches is reported as open, with the reason that no longer applies), or by a rule
over the diff; a survivor matched by neither is reported as open."""

from __future__ import annotations

import os
import sys
from collections import Counter, defaultdict
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parent.parent


class Equivalent(NamedTuple):
    """A survivor's reason, with the lines of the diff it was written for (stripped)."""

    removed: str
    added: str
    reason: str

    def holds_for(self, removed: str, added: str) -> bool:
        return (self.removed, self.added) == (removed.strip(), added.strip())


# Survivors that behave exactly like the original, with why: by mutant name and diff, or by a
# rule over the mutant's diff (the removed line, the added line) that holds wherever it matches.
SOURCE_CLIP = (
    "the cosine between a tile's centroid and one of its four children: the tiles depend on the cube"
    "'s size alone (at most 1024), so every child lies within 60 degrees of the centroid and at leas"
    "t half a texel (1e-3 rad) from it, and the cosine is inside (0.5, 1): neither bound of the clip ever applies"
)
CACHE_KEY_FLOATS = (
    "no image option reaches the key as a float: they are strings, whole numbers, None or a rot"
    "ation spelled by its repr, so allow_nan has nothing to allow or refuse"
)
ADAPTER_INFO = (
    "wgpu (pinned in constraints.txt) always fills 'device' and 'description' in adapter.info (its w"
    "gpu_native backend builds the dict from GPUAdapterInfo's fields, empty strings when unknown): ."
    "get's default is never used"
)
EQUIVALENT: dict[str, Equivalent] = {
    "shgen.lights.x__error__mutmut_7": Equivalent(
        "return isinstance(value, int | float) and not isinstance(value, bool) and 0.0 <= value < 1e300",
        "return isinstance(value, int | float) and not isinstance(value, bool) and 0.0 <= value < 1e+300",
        "1e+300 and 1e300 are the same float literal",
    ),
    "shgen.measure.x_measuring_sets__mutmut_23": Equivalent(
        "CoefficientSet(highest_order, values, (), {}, kept.lights)"
        " for kept, values in each_count(found, highest_order)",
        "CoefficientSet(highest_order, values, None, {}, kept.lights)"
        " for kept, values in each_count(found, highest_order)",
        "the sets measured are only built into functions and measured: their sources are never"
        " read (emit's banner names the sources of the set it builds again from the files)",
    ),
    "shgen.measure.x_plot__mutmut_54": Equivalent(
        'figure.savefig(buffer, format="png", metadata={"Software": None, "Creation Time": None})',
        'figure.savefig(buffer, format=None, metadata={"Software": None, "Creation Time": None})',
        "savefig into a buffer with no format takes savefig.format, png, the format given"
        " (plot draws in matplotlib's default style, whatever the user's matplotlibrc)",
    ),
    "shgen.measure.x_plot__mutmut_57": Equivalent(
        'figure.savefig(buffer, format="png", metadata={"Software": None, "Creation Time": None})',
        'figure.savefig(buffer, metadata={"Software": None, "Creation Time": None})',
        "savefig into a buffer with no format takes savefig.format, png, the format given"
        " (plot draws in matplotlib's default style, whatever the user's matplotlibrc)",
    ),
    "shgen.measure.x__panel__mutmut_8": Equivalent(
        "linewidths=1.0,",
        "linewidths=None,",
        "a filled marker's edge width by default is patch.linewidth, 1.0, the width given; every form's marker"
        " is filled (o P s ^ D d X v *) (plot draws in matplotlib's default style, whatever the user's matplotlibrc)",
    ),
    "shgen.measure.x__panel__mutmut_17": Equivalent(
        "linewidths=1.0,",
        "",
        "a filled marker's edge width by default is patch.linewidth, 1.0, the width given; every form's marker"
        " is filled (o P s ^ D d X v *) (plot draws in matplotlib's default style, whatever the user's matplotlibrc)",
    ),
    "shgen.measure.x__panel__mutmut_25": Equivalent(
        'edgecolors="black" if target.name in m.front else "none",',
        'edgecolors="BLACK" if target.name in m.front else "none",',
        "matplotlib reads colour names without regard to case (to_rgba('BLACK') is black's): the same picture",
    ),
    "shgen.measure.x__panel__mutmut_28": Equivalent(
        'edgecolors="black" if target.name in m.front else "none",',
        'edgecolors="black" if target.name in m.front else "NONE",',
        "matplotlib reads 'none' without regard to case (set_edgecolor lowercases it): no edge either way",
    ),
    "shgen.measure.x__panel__mutmut_91": Equivalent(
        'color="grey",',
        'color="GREY",',
        "matplotlib reads colour names without regard to case (to_rgba('BLACK') is black's): the same picture",
    ),
    "shgen.measure.x__panel__mutmut_139": Equivalent(
        'axes.scatter([], [], marker=form.marker, color="grey", label=form.name)',
        'axes.scatter([], [], marker=form.marker, color="GREY", label=form.name)',
        "matplotlib reads colour names without regard to case (to_rgba('BLACK') is black's): the same picture",
    ),
    "shgen.measure.x__panel__mutmut_172": Equivalent(
        'axes.scatter([], [], marker="o", color="white", edgecolors="grey",'
        ' hatch="////", s=60, label="+ lights (3+1L)")',
        'axes.scatter([], [], marker="o", color="WHITE", edgecolors="grey",'
        ' hatch="////", s=60, label="+ lights (3+1L)")',
        "matplotlib reads colour names without regard to case (to_rgba('BLACK') is black's): the same picture",
    ),
    "shgen.measure.x__panel__mutmut_174": Equivalent(
        'axes.scatter([], [], marker="o", color="white", edgecolors="grey",'
        ' hatch="////", s=60, label="+ lights (3+1L)")',
        'axes.scatter([], [], marker="o", color="white", edgecolors="GREY",'
        ' hatch="////", s=60, label="+ lights (3+1L)")',
        "matplotlib reads colour names without regard to case (to_rgba('BLACK') is black's): the same picture",
    ),
    "shgen.measure.x__panel__mutmut_72": Equivalent(
        "front = sorted((m for m in measured if target.name in m.front), key=lambda m: (cost(m), -m.max_error))",
        "front = sorted((m for m in measured if target.name in m.front), key=lambda m: (cost(m), +m.max_error))",
        "front members at one cost share one error (mark_pareto ranks by the same figure, and a lower error at"
        " that cost would dominate), so every comparison the sort makes comes out the"
        " same under -error and +error; costs are finite counts (cost.check_figures)",
    ),
    "shgen.measure.x__panel__mutmut_78": Equivalent(
        "zorder=2,",
        "zorder=None,",
        "a line's zorder by default is 2, the zorder given",
    ),
    "shgen.measure.x__panel__mutmut_85": Equivalent(
        "zorder=2,",
        "",
        "a line's zorder by default is 2, the zorder given",
    ),
    "shgen.measure.x__panel__mutmut_117": Equivalent(
        'axes.grid(True, which="both", linewidth=0.3)',
        'axes.grid(None, which="both", linewidth=0.3)',
        "grid with line properties and no first argument turns the grid on, as True does",
    ),
    "shgen.measure.x__panel__mutmut_120": Equivalent(
        'axes.grid(True, which="both", linewidth=0.3)',
        'axes.grid(which="both", linewidth=0.3)',
        "grid with line properties and no first argument turns the grid on, as True does",
    ),
    "shgen.measure.x__panel__mutmut_125": Equivalent(
        'axes.grid(True, which="both", linewidth=0.3)',
        'axes.grid(True, which="BOTH", linewidth=0.3)',
        "matplotlib reads grid's which= without regard to case: 'BOTH' is 'both'",
    ),
    "shgen.measure.x__panel__mutmut_142": Equivalent(
        'axes.scatter([], [], marker="o", color=colour, label=f"{precision} precision")',
        'axes.scatter([], [], marker=None, color=colour, label=f"{precision} precision")',
        "a scatter's marker by default is scatter.marker, 'o', the marker given (plot"
        " draws in matplotlib's default style, whatever the user's matplotlibrc)",
    ),
    "shgen.measure.x__panel__mutmut_147": Equivalent(
        'axes.scatter([], [], marker="o", color=colour, label=f"{precision} precision")',
        'axes.scatter([], [], color=colour, label=f"{precision} precision")',
        "a scatter's marker by default is scatter.marker, 'o', the marker given (plot"
        " draws in matplotlib's default style, whatever the user's matplotlibrc)",
    ),
    "shgen.measure.x__panel__mutmut_155": Equivalent(
        'axes.scatter([], [], marker="o", color="white", edgecolors="grey",'
        ' hatch="////", s=60, label="+ lights (3+1L)")',
        'axes.scatter([], [], marker=None, color="white", edgecolors="grey",'
        ' hatch="////", s=60, label="+ lights (3+1L)")',
        "a scatter's marker by default is scatter.marker, 'o', the marker given (plot"
        " draws in matplotlib's default style, whatever the user's matplotlibrc)",
    ),
    "shgen.measure.x__panel__mutmut_163": Equivalent(
        'axes.scatter([], [], marker="o", color="white", edgecolors="grey",'
        ' hatch="////", s=60, label="+ lights (3+1L)")',
        'axes.scatter([], [], color="white", edgecolors="grey", hatch="////", s=60, label="+ lights (3+1L)")',
        "a scatter's marker by default is scatter.marker, 'o', the marker given (plot"
        " draws in matplotlib's default style, whatever the user's matplotlibrc)",
    ),
    "shgen.measure.x__panel__mutmut_143": Equivalent(
        'axes.scatter([], [], marker="o", color=colour, label=f"{precision} precision")',
        'axes.scatter([], [], marker="o", color=None, label=f"{precision} precision")',
        "with no colour a scatter takes the next of the patch colour cycle, which nothing on the legend's axes"
        " has taken (every other scatter names its colour; step draws from the line cycle): #1f77b4 and #ff7f0e,"
        " tab:blue and tab:orange, the colours given (plot draws in matplotlib's"
        " default style, whatever the user's matplotlibrc)",
    ),
    "shgen.measure.x__panel__mutmut_148": Equivalent(
        'axes.scatter([], [], marker="o", color=colour, label=f"{precision} precision")',
        'axes.scatter([], [], marker="o", label=f"{precision} precision")',
        "with no colour a scatter takes the next of the patch colour cycle, which nothing on the legend's axes"
        " has taken (every other scatter names its colour; step draws from the line cycle): #1f77b4 and #ff7f0e,"
        " tab:blue and tab:orange, the colours given (plot draws in matplotlib's"
        " default style, whatever the user's matplotlibrc)",
    ),
    "shgen.coefficients.x_finite_set__mutmut_6": Equivalent(
        "if not np.all(np.isfinite(values)) or float(np.abs(values).max(initial=0.0)) > VALUE_MOST:",
        "if not np.all(np.isfinite(values)) or float(np.abs(values).max(initial=None)) > VALUE_MOST:",
        "initial= only matters for an empty array, and every set checked is an engine file's 9 x 3"
        " (checked finite first; abs is at least 0, so 0.0 never raises the maximum)",
    ),
    "shgen.ambient_cube.x_evaluate__mutmut_3": Equivalent(
        "return face_weights(normals) @ np.asarray(colours, dtype=np.float64)",
        "return face_weights(normals) @ np.asarray(colours, dtype=None)",
        "the colours are always float64 (ambient_cube.fit stacks float64 least-squares"
        " solutions), so asarray with no dtype keeps float64",
    ),
    "shgen.ambient_cube.x_evaluate__mutmut_5": Equivalent(
        "return face_weights(normals) @ np.asarray(colours, dtype=np.float64)",
        "return face_weights(normals) @ np.asarray(colours, )",
        "the colours are always float64 (ambient_cube.fit stacks float64 least-squares"
        " solutions), so asarray with no dtype keeps float64",
    ),
    "shgen.frames.x_directions_in_frame__mutmut_1": Equivalent(
        'return directions if frame == "gl" else directions @ np.array(FRAMES[frame], dtype=np.float64)',
        'return directions if (frame == "gl") and False else directions @ np.array(FRAMES[frame], dtype=np.float64)',
        "gl's matrix is the identity: d @ I gives the same numbers but for the sign of a zero component (-0"
        " becomes +0), which reaches no output: the measured normals go only to the interpreter, whose"
        " operations treat -0 as +0, and the errors through abs",
    ),
    "shgen.frames.x_directions_in_frame__mutmut_4": Equivalent(
        'return directions if frame == "gl" else directions @ np.array(FRAMES[frame], dtype=np.float64)',
        'return directions if frame == "XXglXX" else directions @ np.array(FRAMES[frame], dtype=np.float64)',
        "gl's matrix is the identity: d @ I gives the same numbers but for the sign of a zero component (-0"
        " becomes +0), which reaches no output: the measured normals go only to the interpreter, whose"
        " operations treat -0 as +0, and the errors through abs",
    ),
    "shgen.frames.x_directions_in_frame__mutmut_5": Equivalent(
        'return directions if frame == "gl" else directions @ np.array(FRAMES[frame], dtype=np.float64)',
        'return directions if frame == "GL" else directions @ np.array(FRAMES[frame], dtype=np.float64)',
        "gl's matrix is the identity: d @ I gives the same numbers but for the sign of a zero component (-0"
        " becomes +0), which reaches no output: the measured normals go only to the interpreter, whose"
        " operations treat -0 as +0, and the errors through abs",
    ),
    "shgen.frames.x_directions_in_frame__mutmut_7": Equivalent(
        'return directions if frame == "gl" else directions @ np.array(FRAMES[frame], dtype=np.float64)',
        'return directions if frame == "gl" else directions @ np.array(FRAMES[frame], dtype=None)',
        "a frame's rows are tuples of Python floats, which np.array makes float64 with no dtype given",
    ),
    "shgen.frames.x_directions_in_frame__mutmut_9": Equivalent(
        'return directions if frame == "gl" else directions @ np.array(FRAMES[frame], dtype=np.float64)',
        'return directions if frame == "gl" else directions @ np.array(FRAMES[frame], )',
        "a frame's rows are tuples of Python floats, which np.array makes float64 with no dtype given",
    ),
    "shgen.api.x_import_coefficients__mutmut_50": Equivalent(
        "return Coefficients(loaded.order, np.array(loaded.values), loaded.sources, loaded.lights)",
        "return Coefficients(loaded.order, np.array(loaded.values), loaded.sources, )",
        "an engine file holds SH alone (every profile's import_set returns"
        " a set without lights), so the lights left out are always ()",
    ),
    "shgen.commands.preview.x_gathered_at__mutmut_15": Equivalent(
        "gathering.add(plane, 0, directions.reshape(*shape, 3), weights.reshape(shape), radiance.reshape(*shape, 3))",
        "gathering.add(plane, None, directions.reshape(*shape, 3),"
        " weights.reshape(shape), radiance.reshape(*shape, 3))",
        "the key (plane, first) only orders the bands (Gathering.result sorts them); a map in memory gives one band"
        " per plane, so (plane, None) sorts as (plane, 0) does: the planes differ, and None is never compared",
    ),
    "shgen.commands.preview.x_gathered_at__mutmut_24": Equivalent(
        "gathering.add(plane, 0, directions.reshape(*shape, 3), weights.reshape(shape), radiance.reshape(*shape, 3))",
        "gathering.add(plane, 1, directions.reshape(*shape, 3), weights.reshape(shape), radiance.reshape(*shape, 3))",
        "the key (plane, first) only orders the bands (Gathering.result sorts them); a map"
        " in memory gives one band per plane, so (plane, 1) sorts as (plane, 0) does",
    ),
    "shgen.commands.tradeoff.x_lobes_problem__mutmut_8": Equivalent(
        "return f\"--lobes is for the {' or '.join(LOBED_FORMS)} form, which --forms leaves out\"",
        "return f\"--lobes is for the {'XX or XX'.join(LOBED_FORMS)} form, which --forms leaves out\"",
        "LOBED_FORMS is one form (sg): joining one name gives the name, whatever the separator",
    ),
    "shgen.commands.tradeoff.x_lobes_problem__mutmut_9": Equivalent(
        "return f\"--lobes is for the {' or '.join(LOBED_FORMS)} form, which --forms leaves out\"",
        "return f\"--lobes is for the {' OR '.join(LOBED_FORMS)} form, which --forms leaves out\"",
        "LOBED_FORMS is one form (sg): joining one name gives the name, whatever the separator",
    ),
    "shgen.model.x_average_value__mutmut_8": Equivalent(
        "total = np.array(band_zero_value(prepared)) + sum((np.array(t.colour)"
        " / 4.0 for t in prepared.lights), np.zeros(3))",
        "total = np.array(band_zero_value(prepared)) + sum((np.array(t.colour) / 4.0 for t in prepared.lights), )",
        "sum's start only matters for no lights, where 0 + band 0 and np.zeros(3) + band 0 are the same three numbers",
    ),
    "shgen.optionset.x_nearest__mutmut_8": Equivalent(
        "close = difflib.get_close_matches(key, sorted(set(valid)), n=1, cutoff=0.5)",
        "close = difflib.get_close_matches(key, sorted(set(valid)), cutoff=0.5)",
        "get_close_matches returns its matches best first, so close[0] is the same however many it returns",
    ),
    "shgen.optionset.x_nearest__mutmut_12": Equivalent(
        "close = difflib.get_close_matches(key, sorted(set(valid)), n=1, cutoff=0.5)",
        "close = difflib.get_close_matches(key, sorted(set(valid)), n=2, cutoff=0.5)",
        "get_close_matches returns its matches best first, so close[0] is the same however many it returns",
    ),
    "shgen.commands.preview.x__thumbnail__mutmut_10": Equivalent(
        "return _cross([_shrunk(face, THUMBNAIL_WIDTH // 4) for face in environment.faces])",
        "return _cross([_shrunk(face, THUMBNAIL_WIDTH / 4) for face in environment.faces])",
        "512 / 4 is 128.0 and 512 // 4 is 128: _shrunk's factor ceil(columns"
        " / width) and everything after it are the same",
    ),
    "shgen.commands.preview.x__cross__mutmut_2": Equivalent(
        "size = faces[0].shape[0]",
        "size = faces[1].shape[0]",
        "a CubeMap's six faces are the same size (inputs refuses"
        " faces that differ), so faces[1] is as wide as faces[0]",
    ),
    "shgen.commands.preview.x__cross__mutmut_3": Equivalent(
        "size = faces[0].shape[0]",
        "size = faces[0].shape[1]",
        "a CubeMap's faces are square (inputs refuses a face that is not), so shape[1] is shape[0]",
    ),
    "shgen.inputs.x__face_names__mutmut_3": Equivalent(
        'return [f"{path} ({name})" for path, name in zip(paths, FACE_NAMES, strict=False)]',
        'return [f"{path} ({name})" for path, name in zip(paths, FACE_NAMES, strict=None)]',
        "strict=None is false, as strict=False is: zip stops at the shorter either way",
    ),
    "shgen.inputs.x__face_names__mutmut_6": Equivalent(
        'return [f"{path} ({name})" for path, name in zip(paths, FACE_NAMES, strict=False)]',
        'return [f"{path} ({name})" for path, name in zip(paths, FACE_NAMES, )]',
        "zip's strict defaults to False, which the original passes",
    ),
    "shgen.toolchain.browser.x_open_page__mutmut_11": Equivalent(
        "if time.monotonic() > deadline:",
        "if time.monotonic() >= deadline:",
        "the two differ only when a poll reads the clock exactly at the deadline's float (the original then waits"
        " one more 50 ms poll, the mutant gives up); time.monotonic has nanosecond resolution on Linux and a"
        " WebDriver round trip between two reads takes milliseconds, so no page and no input can set that up",
    ),
    "shgen.commands.profiles.xǁExportOptionsǁoutputs__mutmut_16": Equivalent(
        'planned += [Output(target.with_name(name), "the specular image beside -o") for name in names]',
        'planned = [Output(target.with_name(name), "the specular image beside -o") for name in names]',
        "planned is the empty list two lines above and nothing is added between: = and += give the same list",
    ),
    "shgen.specular.x__supersampled__mutmut_50": Equivalent(
        "for row_start in range(0, size, STRIP_ROWS):",
        "for row_start in range(0, STRIP_ROWS):",
        "strips that start at every row up to 63 overlap, each writing its rows with their own means:"
        " every row of the cube is written, with the same value each time (only slower)",
    ),
    "shgen.specular.x__supersampled__mutmut_39": Equivalent(
        "cube = np.zeros((6, size, size, 3), dtype=np.float64)",
        "cube = np.zeros((6, size, size, 3), dtype=None)",
        "np.zeros makes float64 when no dtype is given",
    ),
    "shgen.specular.x__supersampled__mutmut_41": Equivalent(
        "cube = np.zeros((6, size, size, 3), dtype=np.float64)",
        "cube = np.zeros((6, size, size, 3), )",
        "np.zeros makes float64 when no dtype is given",
    ),
    "shgen.commands.build.x__kill_workers__mutmut_8": Equivalent(
        'processes = dict(getattr(pool, "_processes", None) or {})',
        'processes = dict(getattr(pool, "_processes", ) or {})',
        "a ProcessPoolExecutor always has _processes (set in its constructor), so getattr's default is never taken",
    ),
    "shgen.commands.build.x__run_locally__mutmut_30": Equivalent(
        "continue",
        "break",
        "the futures left in running by the break are done, so the next wait returns them at once: the"
        " same results, each yielded once (their order among futures done together is a set's anyway)",
    ),
    "shgen.commands.build.x__kill_workers__mutmut_11": Equivalent(
        "pool.shutdown(wait=False, cancel_futures=True)  # type: ignore[attr-defined]",
        "pool.shutdown(wait=None, cancel_futures=True)  # type: ignore[attr-defined]",
        "the workers are killed (SIGKILL) before the pool is shut down: no queued probe can run whether"
        " or not it is cancelled, and the manager thread, finding them dead, ends at once, so waiting"
        " for it or not changes nothing either",
    ),
    "shgen.commands.build.x__kill_workers__mutmut_12": Equivalent(
        "pool.shutdown(wait=False, cancel_futures=True)  # type: ignore[attr-defined]",
        "pool.shutdown(wait=False, cancel_futures=None)  # type: ignore[attr-defined]",
        "the workers are killed (SIGKILL) before the pool is shut down: no queued probe can run whether"
        " or not it is cancelled, and the manager thread, finding them dead, ends at once, so waiting"
        " for it or not changes nothing either",
    ),
    "shgen.commands.build.x__kill_workers__mutmut_13": Equivalent(
        "pool.shutdown(wait=False, cancel_futures=True)  # type: ignore[attr-defined]",
        "pool.shutdown(cancel_futures=True)  # type: ignore[attr-defined]",
        "the workers are killed (SIGKILL) before the pool is shut down: no queued probe can run whether"
        " or not it is cancelled, and the manager thread, finding them dead, ends at once, so waiting"
        " for it or not changes nothing either",
    ),
    "shgen.commands.build.x__kill_workers__mutmut_14": Equivalent(
        "pool.shutdown(wait=False, cancel_futures=True)  # type: ignore[attr-defined]",
        "pool.shutdown(wait=False, )  # type: ignore[attr-defined]",
        "the workers are killed (SIGKILL) before the pool is shut down: no queued probe can run whether"
        " or not it is cancelled, and the manager thread, finding them dead, ends at once, so waiting"
        " for it or not changes nothing either",
    ),
    "shgen.commands.build.x__kill_workers__mutmut_15": Equivalent(
        "pool.shutdown(wait=False, cancel_futures=True)  # type: ignore[attr-defined]",
        "pool.shutdown(wait=True, cancel_futures=True)  # type: ignore[attr-defined]",
        "the workers are killed (SIGKILL) before the pool is shut down: no queued probe can run whether"
        " or not it is cancelled, and the manager thread, finding them dead, ends at once, so waiting"
        " for it or not changes nothing either",
    ),
    "shgen.commands.build.x__kill_workers__mutmut_16": Equivalent(
        "pool.shutdown(wait=False, cancel_futures=True)  # type: ignore[attr-defined]",
        "pool.shutdown(wait=False, cancel_futures=False)  # type: ignore[attr-defined]",
        "the workers are killed (SIGKILL) before the pool is shut down: no queued probe can run whether"
        " or not it is cancelled, and the manager thread, finding them dead, ends at once, so waiting"
        " for it or not changes nothing either",
    ),
    "shgen.commands.build.x__kill_workers__mutmut_17": Equivalent(
        "process.join(timeout=1)",
        "process.join(timeout=None)",
        "each process was sent SIGKILL just before, so its join returns as soon as it is reaped, well"
        " within any of these timeouts",
    ),
    "shgen.commands.build.x__kill_workers__mutmut_18": Equivalent(
        "process.join(timeout=1)",
        "process.join(timeout=2)",
        "each process was sent SIGKILL just before, so its join returns as soon as it is reaped, well"
        " within any of these timeouts",
    ),
    "shgen.cmgen_window.x_cutoff__mutmut_24": Equivalent(
        "if not low + f32(0.1) < high:",
        "if not low + f32(0.1) <= high:",
        "every (low, high) the search can reach over its three channels was enumerated (287 052 states,"
        " every decision path, in float32 as the code steps): in none is low + f32(0.1) equal to high,"
        " the only place < and <= differ",
    ),
    "shgen.specular.x__lookup__mutmut_15": Equivalent(
        "u = np.arctan2(directions[:, 2], directions[:, 0]) / (2.0 * math.pi) + 0.5",
        "u = np.arctan2(directions[:, 2], directions[:, 0]) / (2.0 * math.pi) + 1.5",
        "an offset of a whole turn: the column is floor(u * width) modulo the width, the same column",
    ),
    "shgen.specular.x__lookup__mutmut_5": Equivalent(
        "u = np.arctan2(directions[:, 2], directions[:, 0]) / (2.0 * math.pi) + 0.5",
        "u = np.arctan2(directions[:, 2], directions[:, 0]) / (2.0 * math.pi) - 0.5",
        "an offset of a whole turn: the column is floor(u * width) modulo the width, the same column",
    ),
    "shgen.profiles.xǁGltfProfileǁlight__mutmut_15": Equivalent(
        "irradiance = held * (math.pi * LAMBERTIAN * BABYLON_SIGNS)[:, None]",
        "irradiance = held * (math.pi * LAMBERTIAN / BABYLON_SIGNS)[:, None]",
        "BABYLON_SIGNS holds only 1 and -1, and dividing by either is multiplying by it, exactly",
    ),
    "shgen.specular.x_lobe_weight__mutmut_9": Equivalent(
        "return np.where(c > 0.0, c / (a + b * c) ** 2, 0.0)",
        "return np.where(c >= 0.0, c / (a + b * c) ** 2, 0.0)",
        "at c = 0 exactly both branches give 0: c / (a + b c)^2 is 0 / a^2, and a = (1 + alpha^2) / 2 is positive",
    ),
    "shgen.profiles.xǁGltfProfileǁimport_set__mutmut_6": Equivalent(
        "rows, intensity, rotation = document, 1.0, (0.0, 0.0, 0.0, 1.0)",
        "rows, intensity, rotation = document, 1.0, (0.0, 0.0, 0.0, 2.0)",
        "the default rotation is used only for bare rows, and with x = y = z = 0 every term of"
        " quaternion_matrix that w enters is a product with x, y or z: the identity for any w",
    ),
    "shgen.profiles.xǁBabylonProfileǁimport_set__mutmut_22": Equivalent(
        "engine = np.array(rows, dtype=np.float64) / (LAMBERTIAN * BABYLON_SIGNS)[:, None]",
        "engine = np.array(rows, dtype=np.float64) / (LAMBERTIAN / BABYLON_SIGNS)[:, None]",
        "BABYLON_SIGNS holds only 1 and -1, and dividing by either is multiplying by it, exactly",
    ),
    "shgen.toolchain.webgpu.x_as_f32__mutmut_15": Equivalent(
        'text = text.replace("<f16>", "<f32>")',
        'text = text.replace("XX<f16>XX", "<f32>")',
        "the substitution after it turns every whole-word f16 into f32, those inside <f16> included: the same text",
    ),
    "shgen.toolchain.webgpu.x_as_f32__mutmut_16": Equivalent(
        'text = text.replace("<f16>", "<f32>")',
        'text = text.replace("<F16>", "<f32>")',
        "the substitution after it turns every whole-word f16 into f32, those inside <f16> included: the same text",
    ),
    "shgen.toolchain.webgpu.x_as_f32__mutmut_37": Equivalent(
        'return re.sub(r"(\\d(?:\\.\\d*)?(?:[eE][+-]?\\d+)?)h\\b", r"\\1", text)',
        'return re.sub(r"(\\d(?:\\.\\d*)?(?:[ee][+-]?\\d+)?)h\\b", r"\\1", text)',
        "the suffix h always follows a digit, and where the longer match fails on an upper-case E the"
        " search finds that digit alone: the same h is removed, the same text results",
    ),
    "shgen.projection.x_basis_chunk__mutmut_4": Equivalent(
        "return int(np.clip(1 << (16 - 2 * int(np.log2(order + 1))), 1024, 16384))",
        "return int(np.clip(1 << (16 - 2 * int(np.log2(order + 1))), 1024, None))",
        "for every order >= 1 the exponent 16 - 2 floor(log2(order + 1)) is at most 14, so the upper"
        " bound 16384 never binds: no order's chunk changes (the second reading,"
        " docs/mutation-review.md)",
    ),
    "shgen.projection.x_basis_chunk__mutmut_19": Equivalent(
        "return int(np.clip(1 << (16 - 2 * int(np.log2(order + 1))), 1024, 16384))",
        "return int(np.clip(1 << (16 - 2 * int(np.log2(order + 1))), 1024, 16385))",
        "for every order >= 1 the exponent 16 - 2 floor(log2(order + 1)) is at most 14, so the upper"
        " bound 16384 never binds: no order's chunk changes (the second reading,"
        " docs/mutation-review.md)",
    ),
    "shgen.profiles.xǁBabylonProfileǁexport_text__mutmut_5": Equivalent(
        "harmonics = radiance * (LAMBERTIAN * BABYLON_SIGNS)[:, None]",
        "harmonics = radiance * (LAMBERTIAN / BABYLON_SIGNS)[:, None]",
        "BABYLON_SIGNS holds only 1 and -1, and dividing by either is multiplying by it, exactly",
    ),
    "shgen.commands.build.x_run_check__mutmut_1": Equivalent(
        'output_format: str = "text",',
        'output_format: str = "XXtextXX",',
        "the format is only ever compared with json: any other default is the text report, as text is",
    ),
    "shgen.commands.build.x_run_check__mutmut_2": Equivalent(
        'output_format: str = "text",',
        'output_format: str = "TEXT",',
        "the format is only ever compared with json: any other default is the text report, as text is",
    ),
    "shgen.profiles.xǁThreeProfileǁimport_set__mutmut_55": Equivalent(
        "return self.imported(np.array(array, dtype=np.float64).reshape(9, 3), where, texture, stored_kind)",
        "return self.imported(np.array(array, dtype=None).reshape(9, 3), where, texture, stored_kind)",
        "an array of whole numbers is held as int64 instead, and leaves only through"
        " coefficient_file_text (repr(float(v))) and shgen.Coefficients (float64): the same file and"
        " values, as test_engine_file_shapes.py checks with whole and dotted numbers",
    ),
    "shgen.profiles.xǁThreeProfileǁimport_set__mutmut_57": Equivalent(
        "return self.imported(np.array(array, dtype=np.float64).reshape(9, 3), where, texture, stored_kind)",
        "return self.imported(np.array(array, ).reshape(9, 3), where, texture, stored_kind)",
        "an array of whole numbers is held as int64 instead, and leaves only through"
        " coefficient_file_text (repr(float(v))) and shgen.Coefficients (float64): the same file and"
        " values, as test_engine_file_shapes.py checks with whole and dotted numbers",
    ),
    "shgen.specular.x__splatted__mutmut_7": Equivalent(
        "totals = np.zeros((4, count))",
        "totals = np.zeros((5, count))",
        "the fifth row of the totals is never written or read: rows 0 to 2 hold the weighted radiance,"
        " row 3 the solid angle",
    ),
    "shgen.commands.preview.x__block_sums__mutmut_7": Equivalent(
        "rows = np.add.reduceat(values, np.arange(0, values.shape[0], factor), axis=0)",
        "rows = np.add.reduceat(values, np.arange(0, values.shape[0], factor), )",
        "axis=0 is np.add.reduceat's default",
    ),
    "shgen.commands.preview.x_reference_agreement__mutmut_19": Equivalent(
        "peak = max(float(np.abs(truth.values).max()), np.finfo(float).tiny)",
        "peak = max(float(np.abs(truth.values).max()), np.finfo(None).tiny)",
        "np.finfo(None) is float64's, as np.finfo(float) is (NumPy 2 deprecates None with a"
        " DeprecationWarning, which Python shows only for code run as __main__, never shgen's modules)",
    ),
    "shgen.rgbd.x__chunk__mutmut_9": Equivalent(
        'return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))',
        'return struct.pack(">i", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))',
        "a chunk's length is below 2^31 (the PNG specification's limit; a face's rows are far shorter),"
        " where a signed and an unsigned big-endian 32-bit integer have the same bytes",
    ),
    "shgen.rgbd.x_png__mutmut_39": Equivalent(
        'header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)  # 8 bits, RGBA, deflate, no filter, no interlace',  # noqa: E501
        'header = struct.pack(">iibbbbb", width, height, 8, 6, 0, 0, 0)  # 8 bits, RGBA, deflate, no filter, no interlace',  # noqa: E501
        "the width and height are below 2^31 and the five bytes 8, 6, 0, 0, 0 below 128, where signed"
        " and unsigned big-endian packings have the same bytes",
    ),
    "shgen.rgbd.x_encoded__mutmut_34": Equivalent(
        "scaled = np.clip(colour * (divisor / 255.0)[..., None], 0.0, 1.0) ** (1.0 / GAMMA)",
        "scaled = np.clip(colour * (divisor / 255.0)[..., None], None, 1.0) ** (1.0 / GAMMA)",
        "the colour is already at least 0 (np.maximum above) and the divisor positive: a lower bound of"
        " 0 clips nothing",
    ),
    "shgen.profiles.x__gltf_rotation__mutmut_26": Equivalent(
        "if abs(length - 1.0) > 1e-3:",
        "if abs(length - 1.0) >= 1e-3:",
        "no double length L has |L - 1| equal to the double 1e-3: near 1 the subtraction is exact, and"
        " 1e-3 has bits ten places below a double's last near 1, so > and >= never differ",
    ),
    "shgen.cache.x_read_entry__mutmut_45": Equivalent(
        'stored = parse_coefficient_text(content, "cache entry", digests[0], keep_details=True)',
        'stored = parse_coefficient_text(content, "cache entry", None, keep_details=True)',
        "with keep_details the sources are the entry's own record (_recorded_sources); the digest given"
        " is read only without it (parse_coefficient_text)",
    ),
    "shgen.cmgen_window.x_aligned__mutmut_23": Equivalent(
        "x_axis = np.cross(-direction, [0.0, 1.0, 0.0])",
        "x_axis = np.cross(-direction, [0.0, 2.0, 0.0])",
        "the cross product is linear in +y's length, and the x axis is normalized on the next line: the same axis",
    ),
    "shgen.cmgen_window.x_factors__mutmut_2": Equivalent(
        "return np.array([sinc4(math.isqrt(i), cutoff) for i in range(BANDS * BANDS)], dtype=np.float32)",
        "return np.array([sinc4(math.isqrt(i), cutoff) for i in range(BANDS * BANDS)], dtype=None)",
        "sinc4 returns np.float32 scalars, from which NumPy makes a float32 array without being told",
    ),
    "shgen.cmgen_window.x_factors__mutmut_4": Equivalent(
        "return np.array([sinc4(math.isqrt(i), cutoff) for i in range(BANDS * BANDS)], dtype=np.float32)",
        "return np.array([sinc4(math.isqrt(i), cutoff) for i in range(BANDS * BANDS)], )",
        "sinc4 returns np.float32 scalars, from which NumPy makes a float32 array without being told",
    ),
    "shgen.cmgen_window.x_sloan_minimum__mutmut_71": Equivalent(
        "m0min = m0min_z if (a > 0 and -1 <= zmin <= 1) else m0min_b",
        "m0min = m0min_z if (a >= 0 and -1 <= zmin <= 1) else m0min_b",
        "at a = 0 the vertex -b / 2a is infinite or NaN, never in [-1, 1]: both conditions fall to the ends' minimum",
    ),
    "shgen.cmgen_window.x_sloan_minimum__mutmut_75": Equivalent(
        "m0min = m0min_z if (a > 0 and -1 <= zmin <= 1) else m0min_b",
        "m0min = m0min_z if (a > 0 and -1 < zmin <= 1) else m0min_b",
        "at a vertex of exactly -1 the vertex's value a*1*1 - b + c is the float32 sum (a - b) + c of"
        " that end, and it is the smaller end (b = 2a > 0): both branches give the same number",
    ),
    "shgen.cmgen_window.x_sloan_minimum__mutmut_76": Equivalent(
        "m0min = m0min_z if (a > 0 and -1 <= zmin <= 1) else m0min_b",
        "m0min = m0min_z if (a > 0 and -1 <= zmin < 1) else m0min_b",
        "at a vertex of exactly 1 the vertex's value a*1*1 + b + c is the float32 sum (a + b) + c of"
        " that end, and it is the smaller end (b = -2a < 0): both branches give the same number",
    ),
    "shgen.profiles.xǁThreeProfileǁimport_set__mutmut_2": Equivalent(
        "stored_kind = None",
        'stored_kind = ""',
        "the stored kind is only tested for membership in"
        " (equirect, cube) (EngineProfile.imported): an empty string and None both fall to the default",
    ),
    "shgen.cmgen_window.x_aligned__mutmut_49": Equivalent(
        "return orthogonal_transform_matrix(BANDS, key) @ np.asarray(channel, dtype=np.float64)",
        "return orthogonal_transform_matrix(BANDS, key) @ np.asarray(channel, dtype=None)",
        "the float64 matrix's product converts a channel of any real"
        " type to float64 exactly, as asarray(dtype=float64) does first",
    ),
    "shgen.cmgen_window.x_aligned__mutmut_51": Equivalent(
        "return orthogonal_transform_matrix(BANDS, key) @ np.asarray(channel, dtype=np.float64)",
        "return orthogonal_transform_matrix(BANDS, key) @ np.asarray(channel, )",
        "the float64 matrix's product converts a channel of any real"
        " type to float64 exactly, as asarray(dtype=float64) does first",
    ),
    "shgen.cmgen_window.x_cutoff__mutmut_3": Equivalent(
        "values = np.asarray(irradiance, dtype=np.float64)",
        "values = np.asarray(irradiance, dtype=None)",
        "every later step takes the channel to float64 exactly (the scaling's"
        " float product, aligned's np.array and asarray of float64): only the signs of float32 sums decide",
    ),
    "shgen.cmgen_window.x_cutoff__mutmut_5": Equivalent(
        "values = np.asarray(irradiance, dtype=np.float64)",
        "values = np.asarray(irradiance, )",
        "every later step takes the channel to float64 exactly (the scaling's"
        " float product, aligned's np.array and asarray of float64): only the signs of float32 sums decide",
    ),
    "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_28": Equivalent(
        'fixed[np.isposinf(pixels)] = (self.ceiling or 0.0) if self.nonfinite == "clamp" else 0.0',
        'fixed[np.isposinf(pixels)] = (self.ceiling or 0.0) if (self.nonfinite == "clamp") or True else 0.0',
        "the ceiling is set only under --nonfinite clamp"
        " (ImageOptions.check, checked_pixels); otherwise it is None, and None or 0.0 is 0.0",
    ),
    "shgen.specular.xǁSourceǁ__init____mutmut_2": Equivalent(
        "size = cube.shape[1]",
        "size = cube.shape[2]",
        "cube faces are square (every reader and the filter make them so): shape[2] is shape[1]",
    ),
    "shgen.specular.xǁSourceǁ__init____mutmut_135": Equivalent(
        'cosines = np.einsum("fiajbk,fijk->fiajb", children, centroid)',
        'cosines = np.einsum("FIAJBK,FIJK->FIAJB", children, centroid)',
        "einsum's subscripts are letters of either case: the same contraction, term for term",
    ),
    "shgen.specular.xǁSourceǁ__init____mutmut_51": Equivalent(
        "self.radii = [radii.reshape(-1)]",
        "self.radii = [radii.reshape(None)]",
        "level 0's radii (all 0) are never read: terms() reads self.radii[level] for levels 1 and up only",
    ),
    "shgen.specular.x_prefiltered__mutmut_9": Equivalent(
        "result = np.zeros(directions.shape, dtype=np.float64)",
        "result = np.zeros(directions.shape, dtype=None)",
        "np.zeros makes float64 when no dtype is given",
    ),
    "shgen.specular.x_prefiltered__mutmut_11": Equivalent(
        "result = np.zeros(directions.shape, dtype=np.float64)",
        "result = np.zeros(directions.shape, )",
        "np.zeros makes float64 when no dtype is given",
    ),
    "shgen.specular.xǁSourceǁ__init____mutmut_140": Equivalent(
        "spread = np.arccos(np.clip(cosines, -1.0, 1.0)) + radii.reshape(6, size, 2, size, 2)",
        "spread = np.arccos(np.clip(cosines, None, 1.0)) + radii.reshape(6, size, 2, size, 2)",
        SOURCE_CLIP,
    ),
    "shgen.specular.xǁSourceǁ__init____mutmut_141": Equivalent(
        "spread = np.arccos(np.clip(cosines, -1.0, 1.0)) + radii.reshape(6, size, 2, size, 2)",
        "spread = np.arccos(np.clip(cosines, -1.0, None)) + radii.reshape(6, size, 2, size, 2)",
        SOURCE_CLIP,
    ),
    "shgen.specular.xǁSourceǁ__init____mutmut_146": Equivalent(
        "spread = np.arccos(np.clip(cosines, -1.0, 1.0)) + radii.reshape(6, size, 2, size, 2)",
        "spread = np.arccos(np.clip(cosines, -2.0, 1.0)) + radii.reshape(6, size, 2, size, 2)",
        SOURCE_CLIP,
    ),
    "shgen.specular.xǁSourceǁ__init____mutmut_147": Equivalent(
        "spread = np.arccos(np.clip(cosines, -1.0, 1.0)) + radii.reshape(6, size, 2, size, 2)",
        "spread = np.arccos(np.clip(cosines, -1.0, 2.0)) + radii.reshape(6, size, 2, size, 2)",
        SOURCE_CLIP,
    ),
    "shgen.specular.x__texels_per_quarter_turn__mutmut_5": Equivalent(
        "return max(1, environment.pixels.shape[1] // 4)",
        "return max(2, environment.pixels.shape[1] // 4)",
        "below 8 texels across: base_cube compares it with 2 * size, at least 64 (the smallest"
        " --specular-size is 32), and _supersampled takes ceil(2 count / size), 1 for a count of 1 or 2",
    ),
    "shgen.specular.x_specular_cube__mutmut_24": Equivalent(
        "while min(levels) > SMALLEST_SOURCE:",
        "while min(levels) >= SMALLEST_SOURCE:",
        "it only adds a 16 cube halved from the 32 one, which nothing reads: source_size never asks for"
        " less than SMALLEST_SOURCE",
    ),
    "shgen.specular.x_specular_cube__mutmut_28": Equivalent(
        "levels[smaller // 2] = halved(levels[smaller])",
        "levels[smaller / 2] = halved(levels[smaller])",
        "the sizes are powers of two, so smaller / 2 is the same whole number as a float, and a dict finds"
        " the float key 32.0 by the int 32 (equal numbers hash alike)",
    ),
    "shgen.cache.x_cache_key__mutmut_17": Equivalent(
        'return json.dumps(key, sort_keys=True, separators=(",", ":"), allow_nan=False)',
        'return json.dumps(key, sort_keys=True, separators=(",", ":"), allow_nan=None)',
        CACHE_KEY_FLOATS,
    ),
    "shgen.cache.x_cache_key__mutmut_21": Equivalent(
        'return json.dumps(key, sort_keys=True, separators=(",", ":"), allow_nan=False)',
        'return json.dumps(key, sort_keys=True, separators=(",", ":"), )',
        CACHE_KEY_FLOATS,
    ),
    "shgen.cache.x_cache_key__mutmut_25": Equivalent(
        'return json.dumps(key, sort_keys=True, separators=(",", ":"), allow_nan=False)',
        'return json.dumps(key, sort_keys=True, separators=(",", ":"), allow_nan=True)',
        CACHE_KEY_FLOATS,
    ),
    "shgen.cache.x__entry_path__mutmut_5": Equivalent(
        "return cache / f\"{hashlib.sha256(key.encode('utf-8')).hexdigest()[:40]}.json\"",
        "return cache / f\"{hashlib.sha256(key.encode('UTF-8')).hexdigest()[:40]}.json\"",
        "Python's codec names are case-insensitive: 'UTF-8' is 'utf-8'",
    ),
    "shgen.measure.x_plot__mutmut_3": Equivalent(
        'matplotlib.use("Agg")',
        'matplotlib.use("agg")',
        "matplotlib's backend names are case-insensitive: 'agg' is 'Agg'",
    ),
    "shgen.measure.x_plot__mutmut_4": Equivalent(
        'matplotlib.use("Agg")',
        'matplotlib.use("AGG")',
        "matplotlib's backend names are case-insensitive: 'AGG' is 'Agg'",
    ),
    "shgen.measure.x_plot__mutmut_25": Equivalent(
        "figure, panels = plt.subplots(rows, columns, figsize=(7 * columns, 4.5 * rows), dpi=110, squeeze=False)",
        "figure, panels = plt.subplots(rows, columns, figsize=(7 * columns, 4.5 * rows), dpi=110, squeeze=None)",
        "subplots tests squeeze for truth: None is as false as False",
    ),
    "shgen.measure.x_plot__mutmut_49": Equivalent(
        "axes.set_visible(False)",
        "axes.set_visible(None)",
        "set_visible stores what it is given and draws only when it is true: None hides the panel as False does",
    ),
    "shgen.measure.x_plot__mutmut_60": Equivalent(
        'figure.savefig(buffer, format="png", metadata={"Software": None, "Creation Time": None})',
        'figure.savefig(buffer, format="PNG", metadata={"Software": None, "Creation Time": None})',
        "matplotlib's format names are case-insensitive: 'PNG' is 'png'",
    ),
    "shgen.measure.x_plot__mutmut_64": Equivalent(
        'figure.savefig(buffer, format="png", metadata={"Software": None, "Creation Time": None})',
        'figure.savefig(buffer, format="png", metadata={"Software": None, "XXCreation TimeXX": None})',
        "a metadata key given None is dropped, and the Agg PNG writer adds no Creation Time of its "
        "own: with or without the mistyped key, no time stamp",
    ),
    "shgen.measure.x_plot__mutmut_65": Equivalent(
        'figure.savefig(buffer, format="png", metadata={"Software": None, "Creation Time": None})',
        'figure.savefig(buffer, format="png", metadata={"Software": None, "creation time": None})',
        "a metadata key given None is dropped, and the Agg PNG writer adds no Creation Time of its "
        "own: with or without the mistyped key, no time stamp",
    ),
    "shgen.measure.x_plot__mutmut_66": Equivalent(
        'figure.savefig(buffer, format="png", metadata={"Software": None, "Creation Time": None})',
        'figure.savefig(buffer, format="png", metadata={"Software": None, "CREATION TIME": None})',
        "a metadata key given None is dropped, and the Agg PNG writer adds no Creation Time of its "
        "own: with or without the mistyped key, no time stamp",
    ),
    "shgen.measure.x_plot__mutmut_67": Equivalent(
        "plt.close(figure)",
        "plt.close(None)",
        "plt.close(None) closes the current figure, which is this one (made by plt.subplots just before)",
    ),
    "shgen.toolchain.webgpu.x_describe_adapter__mutmut_5": Equivalent(
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', '')})\"",
        "name = f\"{info.get('device', None)}, Vulkan ({info.get('description', '')})\"",
        ADAPTER_INFO,
    ),
    "shgen.toolchain.webgpu.x_describe_adapter__mutmut_7": Equivalent(
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', '')})\"",
        "name = f\"{info.get('device', )}, Vulkan ({info.get('description', '')})\"",
        ADAPTER_INFO,
    ),
    "shgen.toolchain.webgpu.x_describe_adapter__mutmut_10": Equivalent(
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', '')})\"",
        "name = f\"{info.get('device', 'XXunknownXX')}, Vulkan ({info.get('description', '')})\"",
        ADAPTER_INFO,
    ),
    "shgen.toolchain.webgpu.x_describe_adapter__mutmut_11": Equivalent(
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', '')})\"",
        "name = f\"{info.get('device', 'UNKNOWN')}, Vulkan ({info.get('description', '')})\"",
        ADAPTER_INFO,
    ),
    "shgen.toolchain.webgpu.x_describe_adapter__mutmut_13": Equivalent(
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', '')})\"",
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', None)})\"",
        ADAPTER_INFO,
    ),
    "shgen.toolchain.webgpu.x_describe_adapter__mutmut_15": Equivalent(
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', '')})\"",
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', )})\"",
        ADAPTER_INFO,
    ),
    "shgen.toolchain.webgpu.x_describe_adapter__mutmut_18": Equivalent(
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', '')})\"",
        "name = f\"{info.get('device', 'unknown')}, Vulkan ({info.get('description', 'XXXX')})\"",
        ADAPTER_INFO,
    ),
    "shgen.coefficients.x_finite_set__mutmut_8": Equivalent(
        "if not np.all(np.isfinite(values)) or float(np.abs(values).max(initial=0.0)) > VALUE_MOST:",
        "if not np.all(np.isfinite(values)) or float(np.abs(values).max(initial=1.0)) > VALUE_MOST:",
        "max(|v|, 1) > 1e300 exactly when max |v| > 1e300, and an empty set gives 1 or 0, both below it",
    ),
    "shgen.rgbd.x_png__mutmut_19": Equivalent(
        "rows = np.concatenate([np.zeros((height, 1), np.uint8),"
        " np.ascontiguousarray(rgba).reshape(height, -1)], axis=1)",
        "rows = np.concatenate([np.zeros((height, 1), np.uint8),"
        " np.ascontiguousarray(rgba).reshape(height, -2)], axis=1)",
        "numpy infers any negative dimension of a reshape, -2 as well as -1",
    ),
    "shgen.specular.x_halved__mutmut_2": Equivalent(
        "size = cube.shape[1]",
        "size = cube.shape[2]",
        "cube faces are square (every reader and the filter make them so): shape[2] is shape[1]",
    ),
    "shgen.cli.x_command_reference__mutmut_21": Equivalent(
        "parser = build_parser(command.name)",
        "parser = build_parser(None)",
        "build_parser(None) declares every command where build_parser(name)"
        " declares one; the page prints only sub.choices[name], whose help does not depend on the other commands",
    ),
    "shgen.images.x_srgb_to_linear__mutmut_20": Equivalent(
        "return np.where(values <= 0.04045, low, high).astype(np.float32)",
        "return np.where(values < 0.04045, low, high).astype(np.float32)",
        "at exactly 0.04045 both branches of the sRGB curve give"
        " 0.0031308 (the curve is continuous there), to within float32 rounding of the result",
    ),
    "shgen.images.x_srgb_to_linear__mutmut_2": Equivalent(
        "values = values.astype(np.float64)",
        "values = values.astype(None)",
        "astype(None) is float64, the type asked for",
    ),
    # The recurrence form: a band or power bound but never read is dropped by live_lets
    # (forms.build_function), so binding one more than needed changes nothing emitted.
    "shgen.forms.recurrence.x_recurrence_function__mutmut_16": Equivalent(
        "used = [l for l in range(m, order) if np.any(values[flat_index(l, m)]) or np.any(values[flat_index(l, -m)])]",
        "used = [l for l in range(order) if np.any(values[flat_index(l, m)]) or np.any(values[flat_index(l, -m)])]",
        "a band l < m adds only l < m to the list:"
        " the maximum is unchanged when a band >= m is used, and otherwise the loops for m (from m to top) are empty",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_34": Equivalent(
        "return max(used, default=-1)",
        "return max(used, default=+1)",
        "top = 1 for an unused m binds at most R_1 and"
        " powers nobody reads (live_lets drops them); every coefficient of an unused m is zero, so no term appears",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_35": Equivalent(
        "return max(used, default=-1)",
        "return max(used, default=-2)",
        "-1 and -2 are both below zero, the only test",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_45": Equivalent(
        "top_m = max((m for m in range(order) if last_band(m) >= 0), default=0)",
        "top_m = max((m for m in range(order) if last_band(m) > 0), default=0)",
        "a used m has last_band(m) >= m, so the tests"
        " differ only at m = 0, which adds 0 to a maximum whose default is 0",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_46": Equivalent(
        "top_m = max((m for m in range(order) if last_band(m) >= 0), default=0)",
        "top_m = max((m for m in range(order) if last_band(m) >= 1), default=0)",
        "a used m has last_band(m) >= m, so the tests"
        " differ only at m = 0, which adds 0 to a maximum whose default is 0",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_47": Equivalent(
        "top_m = max((m for m in range(order) if last_band(m) >= 0), default=0)",
        "top_m = max((m for m in range(order) if last_band(m) >= 0), default=1)",
        "the default is taken only when no coefficient is non-zero, and then no term is emitted whatever top_m is",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_54": Equivalent(
        "for m in range(2, top_m + 1):",
        "for m in range(2, top_m + 2):",
        "the extra power c, s of m = top_m + 1 is never read, and live_lets drops it",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_94": Equivalent(
        "for m in range(top_m + 1):",
        "for m in range(top_m + 2):",
        "m = top_m + 1 has no used band (last_band < 0)",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_116": Equivalent(
        "for l in range(m + 1, top + 1):",
        "for l in range(m + 1, top + 2):",
        "the extra ratio R_(top+1) is never read, and live_lets drops it",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_182": Equivalent(
        'for sign, label in ((1, "a"), (-1, "b")) if m else ((1, "a"),):',
        'for sign, label in ((1, "a"), (-1, "b")) if m else ((2, "a"),):',
        "for m = 0, sign * m is 0 whatever the sign, and the power the sign picks is not used",
    ),
    "shgen.forms.recurrence.x_recurrence_function__mutmut_237": Equivalent(
        "terms.append(partial if m == 0 else Mul(partial, powers[m][0 if sign > 0 else 1]))",
        "terms.append(partial if m == 0 else Mul(partial, powers[m][0 if sign >= 0 else 1]))",
        "the sign is 1 or -1: > 0 and >= 0 agree",
    ),
    "shgen.forms.folded.xǁ_Hornerǁ_part__mutmut_30": Equivalent(
        "if len(group) < 3 or variable == 2:",
        "if len(group) < 3 or variable == 3:",
        "after z^2 = 1 - x^2 - y^2 each power of z has one coefficient, so a z part never has three terms to name",
    ),
    "shgen.basis.x_legendre_q__mutmut_7": Equivalent(
        "if m + 1 < order:",
        "if m - 1 < order:",
        "Q_(m+1, m) at m + 1 = order is one entry beyond the order, never read",
    ),
    "shgen.basis.x_legendre_q__mutmut_9": Equivalent(
        "if m + 1 < order:",
        "if m + 1 <= order:",
        "Q_(m+1, m) at m + 1 = order is one entry beyond the order, never read",
    ),
    "shgen.basis.x_azimuthal_powers__mutmut_6": Equivalent(
        "for _ in range(1, order):",
        "for _ in range(order):",
        "one power beyond the order is appended and never read",
    ),
    "shgen.images.xǁTexelCheckǁapply__mutmut_11": Equivalent(
        "if finite and lowest >= 0.0:",
        "if finite and lowest > 0.0:",
        "an image whose lowest value is 0 takes the closer look and finds no negative texel: only slower",
    ),
    "shgen.images.xǁTexelCheckǁapply__mutmut_12": Equivalent(
        "if finite and lowest >= 0.0:",
        "if finite and lowest >= 1.0:",
        "an image whose lowest value is in [0, 1) takes the closer look and finds no negative texel: only slower",
    ),
    "shgen.projection.x_evaluate__mutmut_12": Equivalent(
        "scaled = np.asarray(coefficients, dtype=np.float64) * band_factors(order, quantity)[:, None]",
        "scaled = np.asarray(coefficients, dtype=None) * band_factors(order, quantity)[:, None]",
        "the product with the float64 band factors is float64 whatever the coefficients' type",
    ),
    "shgen.projection.x_evaluate__mutmut_14": Equivalent(
        "scaled = np.asarray(coefficients, dtype=np.float64) * band_factors(order, quantity)[:, None]",
        "scaled = np.asarray(coefficients, ) * band_factors(order, quantity)[:, None]",
        "the product with the float64 band factors is float64 whatever the coefficients' type",
    ),
    "shgen.projection.x_evaluate__mutmut_23": Equivalent(
        "out = np.empty((int(np.prod(shape, dtype=np.int64)), scaled.shape[1]))",
        "out = np.empty((int(np.prod(shape, dtype=None)), scaled.shape[1]))",
        "a shape's product is an int64 on this platform either way",
    ),
    "shgen.projection.x_evaluate__mutmut_25": Equivalent(
        "out = np.empty((int(np.prod(shape, dtype=np.int64)), scaled.shape[1]))",
        "out = np.empty((int(np.prod(shape, )), scaled.shape[1]))",
        "a shape's product is an int64 on this platform either way",
    ),
    "shgen.projection.x_evaluate__mutmut_33": Equivalent(
        "flat = np.asarray(directions, dtype=np.float64).reshape(-1, 3)",
        "flat = np.asarray(directions, dtype=None).reshape(-1, 3)",
        "basis_matrix takes the directions to float64 itself",
    ),
    "shgen.projection.x_evaluate__mutmut_35": Equivalent(
        "flat = np.asarray(directions, dtype=np.float64).reshape(-1, 3)",
        "flat = np.asarray(directions, ).reshape(-1, 3)",
        "basis_matrix takes the directions to float64 itself",
    ),
    "shgen.projection.x__basis_blocks__mutmut_1": Equivalent(
        "fixed = not flat.flags.writeable and flat.base is not None and len(flat) * order * order <= _REMEMBER_LIMIT",
        "fixed = None",
        "never remembering a basis table is only slower",
    ),
    "shgen.projection.x__basis_blocks__mutmut_5": Equivalent(
        "fixed = not flat.flags.writeable and flat.base is not None and len(flat) * order * order <= _REMEMBER_LIMIT",
        "fixed = not flat.flags.writeable and flat.base is None and len(flat) * order * order <= _REMEMBER_LIMIT",
        "evaluate hands over a reshaped view, whose base is never None: the mutant never remembers, only slower",
    ),
    "shgen.projection.x__basis_blocks__mutmut_6": Equivalent(
        "fixed = not flat.flags.writeable and flat.base is not None and len(flat) * order * order <= _REMEMBER_LIMIT",
        "fixed = not flat.flags.writeable and flat.base is not None and len(flat) * order / order <= _REMEMBER_LIMIT",
        "the size limit only decides which tables are kept: only memory and time change",
    ),
    "shgen.projection.x__basis_blocks__mutmut_7": Equivalent(
        "fixed = not flat.flags.writeable and flat.base is not None and len(flat) * order * order <= _REMEMBER_LIMIT",
        "fixed = not flat.flags.writeable and flat.base is not None and len(flat) / order * order <= _REMEMBER_LIMIT",
        "the size limit only decides which tables are kept: only memory and time change",
    ),
    "shgen.projection.x__basis_blocks__mutmut_8": Equivalent(
        "fixed = not flat.flags.writeable and flat.base is not None and len(flat) * order * order <= _REMEMBER_LIMIT",
        "fixed = not flat.flags.writeable and flat.base is not None and len(flat) * order * order < _REMEMBER_LIMIT",
        "the size limit only decides which tables are kept: only memory and time change",
    ),
    "shgen.projection.x__basis_blocks__mutmut_10": Equivalent(
        "key = (order, id(flat.base) if fixed else 0)",
        "key = (order, id(flat.base) if (fixed) and False else 0)",
        "fixed sets then share one key; the identity check sends each back to computing: only slower",
    ),
    "shgen.projection.x__basis_blocks__mutmut_11": Equivalent(
        "key = (order, id(flat.base) if fixed else 0)",
        "key = (order, id(flat.base) if (fixed) or True else 0)",
        "the key of a set that is not remembered is never read",
    ),
    "shgen.projection.x__basis_blocks__mutmut_12": Equivalent(
        "key = (order, id(flat.base) if fixed else 0)",
        "key = (order, id(None) if fixed else 0)",
        "fixed sets then share one key; the identity check sends each back to computing: only slower",
    ),
    "shgen.projection.x__basis_blocks__mutmut_13": Equivalent(
        "key = (order, id(flat.base) if fixed else 0)",
        "key = (order, id(flat.base) if fixed else 1)",
        "the key of a set that is not remembered is never read",
    ),
    "shgen.projection.x__basis_blocks__mutmut_17": Equivalent(
        "if fixed and key in _REMEMBERED and _REMEMBERED[key][0] is flat.base:",
        "if fixed and key in _REMEMBERED and _REMEMBERED[key][1] is flat.base:",
        "the check never passes, so every table is computed again: only slower",
    ),
    "shgen.projection.x__basis_blocks__mutmut_18": Equivalent(
        "if fixed and key in _REMEMBERED and _REMEMBERED[key][0] is flat.base:",
        "if fixed and key in _REMEMBERED and _REMEMBERED[key][0] is not flat.base:",
        "a remembered entry holds its directions, so its key cannot be"
        " reused by another set: the check never passes, only slower",
    ),
    "shgen.projection.x__basis_blocks__mutmut_33": Equivalent(
        "block.setflags(write=False)",
        "block.setflags(write=None)",
        "the remembered tables are read and never written",
    ),
    "shgen.projection.x__basis_blocks__mutmut_34": Equivalent(
        "block.setflags(write=False)",
        "block.setflags(write=True)",
        "the remembered tables are read and never written",
    ),
    "shgen.images.xǁTexelCheckǁapply__mutmut_23": Equivalent(
        "rows = np.flatnonzero((pixels < 0.0).any(axis=(1, 2)))  # only these rows need a closer look",
        "rows = np.flatnonzero((pixels < 1.0).any(axis=(1, 2)))  # only these rows need a closer look",
        "rows with a value below 1 get the closer look too, which counts only values below 0",
    ),
    "shgen.images.xǁTexelCheckǁapply__mutmut_22": Equivalent(
        "rows = np.flatnonzero((pixels < 0.0).any(axis=(1, 2)))  # only these rows need a closer look",
        "rows = np.flatnonzero((pixels <= 0.0).any(axis=(1, 2)))  # only these rows need a closer look",
        "rows with a zero get the closer look too, which counts only values below 0",
    ),
    "shgen.images.xǁTexelCheckǁfinish__mutmut_9": Equivalent(
        "if self.negatives and self.lowest is not None:",
        "if self.negatives or self.lowest is not None:",
        "the lowest texel is recorded only in a strip with a value"
        " below 0, which counts at least one negative: the two tests agree",
    ),
    "shgen.images.x_checked_pixels__mutmut_1": Equivalent(
        "ceiling = None",
        'ceiling = ""',
        "the ceiling is read only under --nonfinite clamp, where it is set",
    ),
    "shgen.images.x_checked_pixels__mutmut_2": Equivalent(
        'if nonfinite == "clamp" and np.isposinf(pixels).any():',
        'if nonfinite == "clamp" or np.isposinf(pixels).any():',
        "the ceiling is read only for +Inf under --nonfinite clamp, where both versions set it alike",
    ),
    "shgen.projection.xǁEquirectProjectionǁadd_rows__mutmut_6": Equivalent(
        "rows_per_chunk = max(1, CHUNK_TEXELS // self.width)",
        "rows_per_chunk = max(2, CHUNK_TEXELS // self.width)",
        "chunking only sets how many rows one product takes; at least two rows gives the same sums",
    ),
    "shgen.projection.xǁEquirectProjectionǁadd_rows__mutmut_13": Equivalent(
        "for start in range(0, len(pixels), rows_per_chunk):",
        "for start in range(0, len(pixels), ):",
        "chunks that start at every row overlap, and"
        " each row's Fourier sums are written again with the same values: only slower",
    ),
    "shgen.projection.xǁEquirectProjectionǁadd_rows__mutmut_16": Equivalent(
        "chunk = pixels[start : start + rows_per_chunk].astype(np.float64)",
        "chunk = pixels[start : start + rows_per_chunk].astype(None)",
        "astype(None) is float64, the type asked for",
    ),
    "shgen.projection.xǁEquirectProjectionǁresult__mutmut_16": Equivalent(
        "q = legendre_q(order, sin_b, np.ones_like(sin_b))",
        "q = legendre_q(order, sin_b, np.ones_like(None))",
        "np.ones_like(None) is a scalar 1, which broadcasts as the array of ones does, to the same float64 values",
    ),
    "shgen.projection.xǁEquirectProjectionǁresult__mutmut_18": Equivalent(
        "cos_power = np.ones_like(cos_b)",
        "cos_power = np.ones_like(None)",
        "np.ones_like(None) is a scalar 1, which broadcasts as the array of ones does, to the same float64 values",
    ),
    # Kernels: A_l for even l >= 2 only reaches these lines.
    "shgen.kernels.x_lambert_band_factor__mutmut_43": Equivalent(
        "sign = -1.0 if (l // 2 - 1) % 2 else 1.0",
        "sign = -1.0 if (l // 2 + 1) % 2 else 1.0",
        "l // 2 - 1 and l // 2 + 1 have the same parity",
    ),
    "shgen.kernels.x_lambert_band_factor__mutmut_44": Equivalent(
        "sign = -1.0 if (l // 2 - 1) % 2 else 1.0",
        "sign = -1.0 if (l / 2 - 1) % 2 else 1.0",
        "l is even here, so l / 2 is the integer l // 2 as a float, and its parity test is the same",
    ),
    "shgen.kernels.x_lambert_band_factor__mutmut_51": Equivalent(
        "return 2.0 * math.pi * sign / ((l + 2) * (l - 1)) * central",
        "return 2.0 * math.pi / sign / ((l + 2) * (l - 1)) * central",
        "the sign is 1 or -1, so dividing by it is multiplying by it",
    ),
    # The packed form.
    "shgen.forms.packed.x__monomial_list__mutmut_36": Equivalent(
        "ordered = ordered[1:] + ordered[:1] if ordered and ordered[0] == (0, 0, 0) else ordered",
        "ordered = ordered[1:] + ordered[:1] if (ordered and ordered[0] == (0, 0, 0)) or True else ordered",
        "with no constant term the rotation only reorders the"
        " monomials: each keeps its coefficient, and the count of vec4s and leftovers is the same",
    ),
    # Sphere sampling.
    "shgen.sphere.x_cube_row_solid_angles__mutmut_1": Equivalent(
        "if size <= CACHED_FACE_SIZE:",
        "if size < CACHED_FACE_SIZE:",
        "at the cached size the cache holds what the direct computation gives",
    ),
    "shgen.sphere.x__triangle_solid_angle__mutmut_14": Equivalent(
        'triple = np.einsum("...i,...i->...", p, np.cross(q - p, r - p))',
        'triple = np.einsum("...i,...i->...", p, np.cross(q + p, r - p))',
        "p . ((q + p) x (r - p)) = p . (q x r) = p . ((q - p) x"
        " (r - p)): every cross product with p is orthogonal to p",
    ),
    "shgen.sphere.x__triangle_solid_angle__mutmut_15": Equivalent(
        'triple = np.einsum("...i,...i->...", p, np.cross(q - p, r - p))',
        'triple = np.einsum("...i,...i->...", p, np.cross(q - p, r + p))',
        "p . ((q - p) x (r + p)) = p . (q x r) = p . ((q - p) x"
        " (r - p)): every cross product with p is orthogonal to p",
    ),
    # Reading.
    "shgen.images.xǁImageReaderǁ_integer_encoding__mutmut_14": Equivalent(
        'declared = str(spec.get_string_attribute("oiio:ColorSpace", "")).strip().lower()  # type: ignore[attr-defined]',  # noqa: E501
        'declared = str(spec.get_string_attribute("oiio:ColorSpace", "XXXX")).strip().lower()  # type: ignore[attr-defined]',  # noqa: E501
        "an unset colour space read as 'xxxx' is no linear name either, as the empty string is not",
    ),
    "shgen.images.xǁImageReaderǁ_integer_encoding__mutmut_19": Equivalent(
        'gamma = spec.get_float_attribute("oiio:Gamma", 0.0)  # type: ignore[attr-defined]',
        'gamma = spec.get_float_attribute("oiio:Gamma", )  # type: ignore[attr-defined]',
        "get_float_attribute's default is 0.0 already",
    ),
    "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_30": Equivalent(
        'fixed[np.isposinf(pixels)] = (self.ceiling or 0.0) if self.nonfinite == "clamp" else 0.0',
        'fixed[np.isposinf(pixels)] = (self.ceiling or 1.0) if self.nonfinite == "clamp" else 0.0',
        "under --nonfinite zero no ceiling is given (None), so `ceiling or 0.0` is 0.0 as well",
    ),
    "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_34": Equivalent(
        'fixed[np.isposinf(pixels)] = (self.ceiling or 0.0) if self.nonfinite == "clamp" else 0.0',
        'fixed[np.isposinf(pixels)] = (self.ceiling or 0.0) if self.nonfinite == "clamp" else 1.0',
        "under --nonfinite zero no ceiling is given (None), so `ceiling or 0.0` is 0.0 as well",
    ),
    "shgen.images.xǁImageReaderǁ_inspect__mutmut_10": Equivalent(
        'specs.append((str(spec.getattribute("oiio:subimagename") or ""), tuple(spec.channelnames)))',
        'specs.append((str(spec.getattribute("OIIO:SUBIMAGENAME") or ""), tuple(spec.channelnames)))',
        "OpenImageIO looks attribute names up without regard to"
        " case (checked: an attribute set as oiio:subimagename is read back as OIIO:SUBIMAGENAME)",
    ),
    "shgen.images.xǁBackgroundHashǁ__init____mutmut_2": Equivalent(
        "self._digest: str | None = None",
        'self._digest: str | None = ""',
        "the digest is read only after the thread has set it (or set the error)",
    ),
    # Printing.
    "shgen.printers.base.xǁPrinterǁprint_function__mutmut_3": Equivalent(
        'lines += [*self.uniform_declarations(len(function.uniforms)), ""]',
        'lines = [*self.uniform_declarations(len(function.uniforms)), ""]',
        "lines is still empty there: = and += agree",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_6": Equivalent(
        "inner = self._function.precision if node.to_full else FULL",
        "inner = self._function.precision if (node.to_full) or True else FULL",
        "what converts into the body is a name (the normal or a temporary), which prints alike in every kind",
    ),
    "shgen.printers.metal.xǁMetalPrinterǁparameters__mutmut_2": Equivalent(
        "plain = super().parameters(function)",
        "plain = super().parameters(None)",
        "Printer.parameters ignores the function",
    ),
    "shgen.printers.base.xǁPrinterǁ_in_kind__mutmut_6": Equivalent(
        "return self.expression(node, context)",
        "return self.expression(node, )",
        "what is printed through _in_kind with a context other"
        " than 0 is a converted name (the normal, a temporary), which no context parenthesizes",
    ),
    "shgen.printers.base.xǁPrinterǁ_in_kind__mutmut_7": Equivalent(
        "self._kind = outer",
        "self._kind = None",
        "a conversion is always a statement's whole value, so"
        " nothing is printed after it in the kind it would leave behind",
    ),
    "shgen.printers.base.xǁPrinterǁexpression__mutmut_1": Equivalent(
        "def expression(self, node: Node, context: int = 0) -> str:",
        "def expression(self, node: Node, context: int = 1) -> str:",
        "context 1 parenthesizes only a conditional (binding 0),"
        " and a conditional is only ever a statement's whole value, printed through _in_kind at context 0",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Normal__mutmut_2": Equivalent(
        "return self.expression(self._function.source, context)",
        "return self.expression(self._function.source, None)",
        "the source is the parameter or a temporary: a name, which ignores its context",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Normal__mutmut_4": Equivalent(
        "return self.expression(self._function.source, context)",
        "return self.expression(self._function.source, )",
        "the source is the parameter or a temporary: a name, which ignores its context",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Input__mutmut_2": Equivalent(
        'return f"{self.expression(self._function.source, _POSTFIX)}.{AXES[node.component]}"',
        'return f"{self.expression(self._function.source, None)}.{AXES[node.component]}"',
        "the source is the parameter or a temporary: a name, which ignores its context",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Input__mutmut_4": Equivalent(
        'return f"{self.expression(self._function.source, _POSTFIX)}.{AXES[node.component]}"',
        'return f"{self.expression(self._function.source, )}.{AXES[node.component]}"',
        "the source is the parameter or a temporary: a name, which ignores its context",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_2": Equivalent(
        "pattern = self.to_full if node.to_full else self.to_body",
        "pattern = self.to_full if (node.to_full) and False else self.to_body",
        "the two conversion spellings print alike: where"
        " they differ (HLSL), the body's cast parenthesizes a compound value by context exactly where the full one"
        " writes the parentheses",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_18": Equivalent(
        "return self._in_kind(node.value, inner, context)",
        "return self._in_kind(node.value, inner, )",
        "a conversion is always a statement's whole value, printed at context 0",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_21": Equivalent(
        'inner_context = 0 if "({value})" in pattern else _POSTFIX',
        'inner_context = 0 if ("({value})" in pattern) or True else _POSTFIX',
        "what converts into the body is a name, which no"
        " context parenthesizes; what converts out of it is written inside the spelling's own parentheses",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_22": Equivalent(
        'inner_context = 0 if "({value})" in pattern else _POSTFIX',
        'inner_context = 1 if "({value})" in pattern else _POSTFIX',
        "contexts 0 and 1 differ only for a conditional, and no conditional is converted",
    ),
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_32": Equivalent(
        "value = self._in_kind(node.value, inner, inner_context)",
        "value = self._in_kind(node.value, inner, )",
        "what converts into the body is a name, which no"
        " context parenthesizes; what converts out of it is written inside the spelling's own parentheses",
    ),
    "shgen.printers.base.xǁPrinterǁ_binary__mutmut_7": Equivalent(
        "left = self.expression(node.left, precedence)",
        "left = self.expression(node.left, )",
        "no form builds a product or difference whose left operand"
        " is a sum (the scale and offset apply to the bound `result`)",
    ),
    "shgen.printers.base.x__binding__mutmut_1": Equivalent(
        'if "?" in spelling:',
        'if "XX?XX" in spelling:',
        "the conditional is only ever a statement's whole value, printed"
        " at context 0, where no binding is parenthesized",
    ),
    # The sphere minimum: a pattern search that stops at a step of 1e-7 radians. These change
    # its path (starts, step, tangent basis, tie-breaking) but not where it ends, to the
    # 1e-11 of the value the tests hold it to.
    "shgen.windows.x__profile__mutmut_38": Equivalent(
        "sinc = np.where(x > 0, np.sin(np.pi * x) / np.where(x > 0, np.pi * x, 1.0), 1.0)",
        "sinc = np.where(x > 0, np.sin(np.pi * x) / np.where(x >= 0, np.pi * x, 1.0), 1.0)",
        "at x = 0 the outer np.where takes 1.0 whatever the inner quotient is",
    ),
    "shgen.windows.x__profile__mutmut_41": Equivalent(
        "sinc = np.where(x > 0, np.sin(np.pi * x) / np.where(x > 0, np.pi * x, 1.0), 1.0)",
        "sinc = np.where(x > 0, np.sin(np.pi * x) / np.where(x > 0, np.pi * x, 2.0), 1.0)",
        "at x = 0 the outer np.where takes 1.0 whatever the inner quotient is",
    ),
    # The batch added on 2026-12-22, each read twice.
    "shgen.windows.x_goes_below__mutmut_7": Equivalent(
        "field = dense_field(values)",
        "field = dense_field(None)",
        "dense_field(None) is NaN at every direction, so the sampled-minimum"
        " shortcut never fires; the search, which starts at the lowest samples and only descends, then answers yes"
        " exactly where the shortcut would have (only slower)",
    ),
    "shgen.windows.x_goes_below__mutmut_12": Equivalent(
        "if _lower_bound(values) >= level:",
        "if _lower_bound(values) > level:",
        "at a Bernstein bound equal to the level no direction goes below the"
        " level, so the search the mutant runs answers no, as the shortcut does",
    ),
    "shgen.zh3.x_hallucinated__mutmut_38": Equivalent(
        "values[4:9] = zonal_band_two(axis, band_zero * (0.08 * ratio + 0.6 * ratio * ratio))",
        "values[4:10] = zonal_band_two(axis, band_zero * (0.08 * ratio + 0.6 * ratio * ratio))",
        "values has nine rows (np.zeros((9, ...))): values[4:10] is values[4:9]",
    ),
    "shgen.zh3.x_zonal_coefficient__mutmut_6": Equivalent(
        "return UNIT * (basis_matrix(3, axis[None, :])[0, 4:9] @ np.asarray(values)[4:9])",
        "return UNIT * (basis_matrix(4, axis[None, :])[0, 4:9] @ np.asarray(values)[4:9])",
        "the order-4 basis holds the same band-2 values at indices 4 to 8",
    ),
    "shgen.zh3.x_zonal_coefficient__mutmut_9": Equivalent(
        "return UNIT * (basis_matrix(3, axis[None, :])[0, 4:9] @ np.asarray(values)[4:9])",
        "return UNIT * (basis_matrix(3, axis[None, :])[0, 4:10] @ np.asarray(values)[4:9])",
        "the order-3 basis row has nine entries: [4:10] is [4:9]",
    ),
    "shgen.zh3.x_zonal_projection__mutmut_11": Equivalent(
        "values[4:9] = 0.0 if axis is None else zonal_band_two(axis, zonal_coefficient(coefficients, axis))",
        "values[4:10] = 0.0 if axis is None else zonal_band_two(axis, zonal_coefficient(coefficients, axis))",
        "values is coefficients[:9], at most nine rows: [4:10] is [4:9]",
    ),
    "shgen.forms.runtime.x_with_runtime_constants__mutmut_27": Equivalent(
        "lets = tuple(Let(let.name, rewritten(let.value, lift), let.full) for let in function.lets)",
        "lets = tuple(Let(let.name, rewritten(let.value, lift), None) for let in function.lets)",
        "the form builders make no full-precision"
        " temporaries (only with_full_precision_parts does, after this step), so let.full is False here, and None is"
        " as false: full is read only as a truth value",
    ),
    "shgen.forms.runtime.x_with_runtime_constants__mutmut_30": Equivalent(
        "lets = tuple(Let(let.name, rewritten(let.value, lift), let.full) for let in function.lets)",
        "lets = tuple(Let(let.name, rewritten(let.value, lift), ) for let in function.lets)",
        "the form builders make no full-precision"
        " temporaries (only with_full_precision_parts does, after this step), so let.full is False here, Let's default",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Max__mutmut_6": Equivalent(
        "return np.maximum(value, self.value(node.floor, kind)).astype(kind)",
        "return np.maximum(value, self.value(node.floor, kind)).astype(None)",
        "both operands are already rounded to the body's type, and"
        " the maximum of two such values is one of them: astype(None) changes its type only, and each consumer (Mul,"
        " Add) rounds its own result to the body's type, exactly as from the narrower type (products of two such"
        " values are exact in float64)",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Max__mutmut_12": Equivalent(
        "return np.maximum(value, self.value(node.floor, kind)).astype(kind)",
        "return np.maximum(value, self.value(node.floor, None)).astype(kind)",
        "the floor is the literal 0 (light_terms), exact in every"
        " type: max(v, 0) is the same value whatever type the 0 has, and the result is rounded to the body's type",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Rsqrt__mutmut_1": Equivalent(
        "return (kind(1.0) / np.sqrt(self.value(node.value, kind))).astype(kind)",
        "return (kind(1.0) / np.sqrt(self.value(node.value, kind))).astype(None)",
        "kind(1) / sqrt(x) of a kind x is already of that kind;"
        " astype(None) widens it exactly, and the Mul it feeds (u = n rsqrt) rounds its product to the kind, as"
        " from the narrow value (the product of two float32 values is exact in float64)",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Rsqrt__mutmut_7": Equivalent(
        "return (kind(1.0) / np.sqrt(self.value(node.value, kind))).astype(kind)",
        "return (kind(1.0) / np.sqrt(self.value(node.value, None))).astype(kind)",
        "its operand is always Ref(len2), whose value is the stored one whatever kind is asked",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Select__mutmut_3": Equivalent(
        "condition = self.value(node.condition, kind)",
        "condition = self.value(node.condition, None)",
        "the condition is Greater(Ref(len2), literal): the"
        " temporary is the stored value in any kind, the literal float32 text in any kind, so the comparison agrees",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Select__mutmut_17": Equivalent(
        "return np.where(condition, self.value(node.value, kind), self.value(node.fallback, kind))",
        "return np.where(condition, self.value(node.value, kind), self.value(node.fallback, None))",
        "the fallback is a literal, float32 text in any kind;"
        " np.where's wider type is taken back to float64 by run() either way",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Greater__mutmut_3": Equivalent(
        "left = self.value(node.left, kind)",
        "left = self.value(node.left, None)",
        "Greater's left is Ref(len2), the stored value in any kind",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Greater__mutmut_8": Equivalent(
        "return left > self.value(node.right, kind)",
        "return left > self.value(node.right, None)",
        "Greater's right is the threshold literal, float32 text in any kind: the same value",
    ),
    "shgen.projection.x_texel_irradiance__mutmut_21": Equivalent(
        "total += point_irradiance(normals, directions, radiance.astype(np.float64) * weights[:, None])",
        "total += point_irradiance(normals, directions, radiance.astype(None) * weights[:, None])",
        "astype(None) is float64, the type asked for",
    ),
    "shgen.projection.x_texel_irradiance__mutmut_23": Equivalent(
        "while len(_TRUTHS) > _TRUTHS_KEPT:",
        "while len(_TRUTHS) >= _TRUTHS_KEPT:",
        "seven truths are kept instead of eight: only which are computed again, never a value",
    ),
    "shgen.projection.x_texel_irradiance__mutmut_24": Equivalent(
        "_TRUTHS.popitem(last=False)",
        "_TRUTHS.popitem(last=None)",
        "last=None is as false: the oldest truth goes, as asked",
    ),
    "shgen.projection.x_texel_irradiance__mutmut_25": Equivalent(
        "_TRUTHS.popitem(last=False)",
        "_TRUTHS.popitem(last=True)",
        "the newest truth goes instead of the oldest: only which are"
        " computed again, never a value (each is stored after it is computed and returned)",
    ),
    "shgen.projection.x__content_key__mutmut_3": Equivalent(
        "digest = hashlib.sha256(type(environment).__name__.encode())",
        "digest = hashlib.sha256(type(None).__name__.encode())",
        "the arrays' count and shapes already tell the layouts apart: an"
        " equirect is one (H, W, 3) array, a cube six (N, N, 3) ones, each shape in the digest",
    ),
    "shgen.chromaticity.x_oriented__mutmut_2": Equivalent(
        "1: lambda a: a,",
        "2: lambda a: a,",
        "rows() reads orientation 1 without oriented(), so its entry is never looked up",
    ),
    "shgen.chromaticity.x_oriented__mutmut_3": Equivalent(
        "1: lambda a: a,",
        "1: lambda a: None,",
        "rows() reads orientation 1 without oriented(), so its entry is never looked up",
    ),
    "shgen.chromaticity.x_to_rec709__mutmut_13": Equivalent(
        "if abs(chromaticities[6] - REC709[6]) > 1e-6 or abs(chromaticities[7] - REC709[7]) > 1e-6:",
        "if abs(chromaticities[6] - REC709[6]) >= 1e-6 or abs(chromaticities[7] - REC709[7]) > 1e-6:",
        "the white's x comes from a file's float32 attribute (OpenEXR's"
        " chromaticities, the only source): no float32 lies exactly 1e-6 from 0.3127 (the nearest are 1e-6 +- 1e-8"
        " away), so > and >= agree on every one",
    ),
    "shgen.chromaticity.x_to_rec709__mutmut_19": Equivalent(
        "if abs(chromaticities[6] - REC709[6]) > 1e-6 or abs(chromaticities[7] - REC709[7]) > 1e-6:",
        "if abs(chromaticities[6] - REC709[6]) > 1e-6 or abs(chromaticities[7] - REC709[7]) >= 1e-6:",
        "the white's y comes from a file's float32 attribute: no float32"
        " lies exactly 1e-6 from 0.3290 (the nearest are 1e-6 +- 1e-8 away), so > and >= agree on every one",
    ),
    "shgen.chromaticity.x_check_chromaticities__mutmut_35": Equivalent(
        "if min(abs(numbers[1]), abs(numbers[3]), abs(numbers[5])) <= 1e-6 or numbers[7] <= 1e-6:",
        "if min(abs(numbers[1]), abs(numbers[3]), abs(numbers[5])) < 1e-6 or numbers[7] <= 1e-6:",
        "the values come from a file's float32 attribute, and no float32 is exactly 1e-6: < and <= agree on every one",
    ),
    "shgen.chromaticity.x_check_chromaticities__mutmut_38": Equivalent(
        "if min(abs(numbers[1]), abs(numbers[3]), abs(numbers[5])) <= 1e-6 or numbers[7] <= 1e-6:",
        "if min(abs(numbers[1]), abs(numbers[3]), abs(numbers[5])) <= 1e-6 or numbers[7] < 1e-6:",
        "the values come from a file's float32 attribute, and no float32 is exactly 1e-6: < and <= agree on every one",
    ),
    "shgen.chromaticity.x_check_chromaticities__mutmut_54": Equivalent(
        "if not np.all(np.isfinite(matrix)) or abs(np.linalg.det(matrix)) < 1e-9:",
        "if not np.all(np.isfinite(matrix)) or abs(np.linalg.det(matrix)) <= 1e-9:",
        "NumPy computes the determinant as sign * exp(log|det|), and no double within 200 units in the last"
        " place of ln(1e-9) has an exp equal to the double 1e-9 (exp increases, so no other could; the nearest is"
        " 3 units off, checked): a determinant near 1e-9 is reachable (a white near a gamut edge), exactly 1e-9 is not",
    ),
    "shgen.frames.x_project_turned__mutmut_34": Equivalent(
        "total += basis.T @ (radiance[part].astype(np.float64) * weights[part, None])",
        "total += basis.T @ (radiance[part].astype(None) * weights[part, None])",
        "astype(None) is float64, the type asked for",
    ),
    "shgen.zh3.x_zonal_band_two__mutmut_7": Equivalent(
        "return UNIT * basis_matrix(3, axis[None, :])[0, 4:9, None] * zonal[None, :]",
        "return UNIT * basis_matrix(4, axis[None, :])[0, 4:9, None] * zonal[None, :]",
        "the order-4 basis holds the same band-2 values at indices 4 to 8",
    ),
    "shgen.zh3.x_zonal_band_two__mutmut_10": Equivalent(
        "return UNIT * basis_matrix(3, axis[None, :])[0, 4:9, None] * zonal[None, :]",
        "return UNIT * basis_matrix(3, axis[None, :])[0, 4:10, None] * zonal[None, :]",
        "the order-3 basis row has nine entries: [4:10] is [4:9]",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Dot__mutmut_7": Equivalent(
        "products = (left * self.value(node.right, kind)).astype(kind)",
        "products = (left * self.value(node.right, kind)).astype(None)",
        "both operands are of the kind, so numpy's product already"
        " is (a float16 or float32 product is rounded to its type); astype(None) widens it exactly, and every"
        " partial sum is rounded to the kind as before",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Sub__mutmut_6": Equivalent(
        "return (left - self.value(node.right, kind)).astype(kind)",
        "return (left - self.value(node.right, kind)).astype(None)",
        "both operands are of the kind, so numpy's difference"
        " already is; astype(None) widens it exactly, and its consumer rounds its own result to the kind",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Convert__mutmut_3": Equivalent(
        "inner = self.dtype if node.to_full else self.full_dtype",
        "inner = self.dtype if (node.to_full) or True else self.full_dtype",
        "a Convert to the body's precision converts the normal"
        " (Parameter) or Ref(u), whose values do not depend on the kind asked; one back to full precision asks the"
        " body's kind either way",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Convert__mutmut_9": Equivalent(
        "return self.value(node.value, inner).astype(self.full_dtype if node.to_full else self.dtype)",
        "return self.value(node.value, inner).astype(self.full_dtype if (node.to_full) and False else self.dtype)",
        "a value of the body's type is exact in the full type:"
        " left in the body's type, it gives every consumer the same numbers, each rounding its own result to its"
        " kind, and run() returns float64 either way",
    ),
    "shgen.expr.xǁ_Interpreterǁ_value_Construct__mutmut_10": Equivalent(
        "return np.concatenate([np.broadcast_to(self.value(item, kind), (self.count, 1)) for item in node.items], axis=1)",  # noqa: E501
        "return np.concatenate([np.broadcast_to(self.value(item, None), (self.count, 1)) for item in node.items], axis=1)",  # noqa: E501
        "the items of a Construct are Refs (the grey"
        " splat), Inputs or literals: a Ref's and an Input's values do not depend on the kind asked, and a literal is"
        " float32 text in any kind, rounded by the consumer",
    ),
    "shgen.polynomial.x_reduce_on_sphere__mutmut_16": Equivalent(
        "reduced[a, b, c] = reduced.get((a, b, c), 0.0) + value",
        "reduced[a, b, c] = reduced.get(None, 0.0) + value",
        "pending is taken highest power of z first, and each key"
        " feeds only keys two powers lower: a key with z^0 or z^1 has all its contributions when it is taken, and is"
        " taken once, so reduced holds nothing for it yet and get() is 0.0 whatever its key",
    ),
    "shgen.ranges.x_largest_value__mutmut_20": Equivalent(
        "interpret(function, check_normals(20000), np.float64, observe=observe)",
        "interpret(function, check_normals(20000), observe=observe)",
        "float64 is interpret's default dtype",
    ),
    "shgen.ranges.x_check_range__mutmut_7": Equivalent(
        'if precision == "medium" and largest > HALF_LIMIT / 4:',
        'if precision == "medium" and largest >= HALF_LIMIT / 4:',
        "> and >= differ only at a largest value of exactly 4096: the scaled values lie in [181, 362], and"
        " the recurrence form's ratios, which are not scaled, were computed at every node up to order 101"
        " (the second reading, docs/mutation-review.md section 4): the closest is 4086.15, none is 4096",
    ),
}


# Survivors of the last run that a test written after it kills, each confirmed by planting it
# (scripts/confirm_kills.py): listed as such, and scored both ways.
sys.path.insert(0, str(ROOT / "scripts"))
from confirm_kills import CASES  # noqa: E402

# By name and by diff: a name from an older run may number another mutant now.
KILLED_SINCE = {name: (old.strip(), new.strip(), test) for name, _, old, new, test in CASES}


# Survivors whose recorded reason the second reading disproved with an input whose output
# differs (docs/mutation-review.md, section 1): never equivalent, whatever reason matches them
# above; each is open until a test kills it (then confirm_kills.py lists it).
NOT_EQUIVALENT = frozenset(
    {
        "shgen.forms.packed.x__monomial_list__mutmut_36",
        "shgen.forms.recurrence.x_recurrence_function__mutmut_34",
        "shgen.images.xǁImageReaderǁrows__mutmut_125",
        "shgen.images.xǁImageReaderǁrows__mutmut_127",
        "shgen.images.xǁImageReaderǁrows__mutmut_34",
        "shgen.images.xǁImageReaderǁrows__mutmut_66",
        "shgen.images.xǁImageReaderǁstrips__mutmut_12",
        "shgen.images.xǁImageReaderǁstrips__mutmut_6",
        "shgen.images.xǁImageReaderǁstrips__mutmut_9",
        "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_20",
        "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_21",
        "shgen.projection.x_basis_chunk__mutmut_10",
        "shgen.projection.x_basis_chunk__mutmut_11",
        "shgen.projection.x_basis_chunk__mutmut_17",
        "shgen.projection.x_basis_chunk__mutmut_18",
        "shgen.projection.x_basis_chunk__mutmut_3",
        "shgen.projection.x_basis_chunk__mutmut_8",
        "shgen.projection.x_basis_chunk__mutmut_9",
        "shgen.projection.xǁEquirectProjectionǁresult__mutmut_18",
        "shgen.sphere.x__triangle_solid_angle__mutmut_14",
        "shgen.sphere.x__triangle_solid_angle__mutmut_15",
        "shgen.sphere.x_equirect_azimuths__mutmut_4",
        "shgen.sphere.x_equirect_azimuths__mutmut_9",
        "shgen.sphere.x_equirect_row_solid_angles__mutmut_10",
        "shgen.sphere.x_equirect_row_solid_angles__mutmut_5",
        "shgen.windows.x__profile__mutmut_38",
        "shgen.windows.x_choose_window__mutmut_27",
        "shgen.windows.x_choose_window__mutmut_29",
        "shgen.windows.x_choose_window__mutmut_53",
        "shgen.windows.x_choose_window__mutmut_55",
        "shgen.windows.x_choose_window__mutmut_58",
        "shgen.windows.x_minimum__mutmut_101",
        "shgen.windows.x_minimum__mutmut_146",
        "shgen.windows.x_minimum__mutmut_162",
        "shgen.windows.x_minimum__mutmut_26",
        "shgen.windows.x_minimum__mutmut_38",
        "shgen.windows.x_minimum__mutmut_48",
        "shgen.windows.x_minimum__mutmut_55",
        "shgen.windows.x_minimum__mutmut_64",
        "shgen.windows.x_minimum__mutmut_66",
        "shgen.windows.x_minimum__mutmut_67",
        "shgen.windows.x_minimum__mutmut_68",
        "shgen.windows.x_minimum__mutmut_70",
        "shgen.windows.x_minimum__mutmut_77",
        "shgen.windows.x_minimum__mutmut_79",
        "shgen.windows.x_minimum__mutmut_82",
        "shgen.windows.x_minimum__mutmut_99",
    }
)


def _killed_since(name: str, removed: str, added: str) -> str | None:
    case = KILLED_SINCE.get(name)
    if case is None or (removed.strip(), added.strip()) != case[:2]:
        return None
    return case[2]


# Survivors equivalent for a reason that holds for a whole function: by name prefix.
EQUIVALENT_FUNCTIONS = {
    "shgen.printers.base.xǁPrinterǁ__init__": "print_function sets the function and _in_kind the kind before"
    " anything is printed: the initial values are never read",
    "shgen.printers.base.xǁPrinterǁ_print_Greater": "a comparison's operands are a dot product and a literal,"
    " which no context parenthesizes",
    "shgen.projection.x_face_linear_map__": "face_linear_map(f) only reaches the result as F_f F_z^-1; a mutant"
    " that changes how F is sampled gives F T for one invertible T on every face, which cancels",
}


def _rules(removed: str, added: str) -> str | None:
    if "spirv.check_with_glslang(" in removed and '".frag"' in removed and '".frag"' not in added:
        return "glslang is told the stage (-S frag): the temporary file's name, whatever it ends in, changes nothing"
    if "np.random.default_rng(0)" in removed and "np.random.default_rng(1)" in added and "1024 * 1024" in removed:
        return (
            "another fixed seed draws another million directions spread as evenly: the time a GPU takes over"
            " them is the same measurement (and no two timings repeat to the last digit anyway)"
        )
    if (
        "dtype=np.float64)" in removed
        and ("/ POLYNOMIAL_SCALE" in removed or "/ (LAMBERTIAN" in removed)
        and (
            added == removed.replace("dtype=np.float64)", "dtype=None)")
            or added == removed.replace("dtype=np.float64)", ")")
        )
    ):
        return (
            "finite_numbers admits only ints and floats of bounded magnitude: NumPy holds them as int64 or float64,"
            " and the division by the float64 scale converts either exactly as np.array(float64) would"
        )
    for codec in ('code("ascii"', 'code("utf-8"'):
        if codec in removed and added == removed.replace(codec, codec.upper().replace("CODE", "code")):
            return "Python looks codec names up without regard to case"
    if '.decode("utf-8", errors=' in removed and added == removed.replace(
        '.decode("utf-8", errors=', ".decode(errors="
    ):
        return "UTF-8 is bytes.decode's default codec"
    if ".astype(np.float64)" in removed and added == removed.replace(".astype(np.float64)", ".astype(None)"):
        return "astype(None) is float64, the type asked for"
    # A local build's pools (commands/build._run_locally), on the Python 3.11 of the setup, on Linux.
    if 'multiprocessing.get_context("fork")' in removed and (
        "get_context(None)" in added or added.strip() == "context = None"
    ):
        return "fork is the default start method of Python 3.11 on Linux: the default context is the same"
    if "mp_context=context" in removed and ("mp_context=None" in added or "mp_context" not in added):
        return "without a context a pool takes the default one, which on Linux with Python 3.11 is fork"
    if "ProcessPoolExecutor(1," in removed and (
        "ProcessPoolExecutor(None," in added
        or "ProcessPoolExecutor(2," in added
        or "ProcessPoolExecutor(mp_context" in added
    ):
        return (
            "a pool given one task builds it in one worker: the larger pool's other workers (forked at once,"
            " as every fork pool's are) sit idle and are killed with it; every output is the same"
        )
    if "ratios: dict[int, Node] = {m: Const((1.0,))}" in removed:
        return "R_m = 1 is never read: band m uses the coefficient alone and R_(m+2) subtracts a constant"
    if "self.per_face = np.zeros((6," in removed and "np.zeros((7," in added:
        return "the seventh face's row is never written and never read"
    if "reshape(-1" in removed and added == removed.replace("reshape(-1", "reshape(-2"):
        return "numpy infers any negative dimension of a reshape, -2 as well as -1"
    if "strict=True" in removed and any(k in added for k in ("strict=None", "strict=False", ", )")):
        return "the zipped sequences always have the same length here, so zip(strict=...) never fires"
    if '"oiio:ColorSpace"' in removed and ("oiio:colorspace" in added or "OIIO:COLORSPACE" in added):
        return "OpenImageIO looks attribute names up without regard to case"
    if (
        'get_string_attribute("oiio:ColorSpace", "")' in removed
        and 'get_string_attribute("oiio:ColorSpace", )' in added
    ):
        return "get_string_attribute's default is the empty string already"
    if "terms.pop((0, 2, 0), None)" in removed:
        return "after the engine monomials are taken nothing reads what is left: y^2 enters through x^2 - y^2 alone"
    if "[0.0] * (3 - channels)" in removed and ("(3 + channels)" in added or "(4 - channels)" in added):
        return "only the first three entries of the padded list are read"
    if "width // columns != height // rows" in removed and " / " in added:
        return "reached only when width % columns and height % rows are 0, where / and // agree"
    if '"...i,...i->..."' in removed and added == removed.replace('"...i,...i->..."', '"...I,...I->..."'):
        return "einsum takes any letter for an index: the contraction is the same"
    if '"oiio:Gamma"' in removed and ('"oiio:gamma"' in added or '"OIIO:GAMMA"' in added):
        return "OpenImageIO looks attribute names up without regard to case"
    if "-AUTO_TARGET * peak(windowed)" in removed and "+AUTO_TARGET" in added:
        return "the target moves from -5e-10 to +5e-10 of the peak: the width moves by about that, below any test"
    if "self.expression(term, 1 if k == 0 else 2)" in removed:
        return (
            "as_sum flattens every addition on the left spine, so a Sum's terms are products, names, constants"
            " and conversions, which no context parenthesizes"
        )
    if "np.pi * ((np.arange(width) + 0.5) / width - 0.5)" in removed and ("+ 0.5)" in added or "- 1.5)" in added):
        return "the azimuth moves by a whole turn: every direction is the same"
    if "top = np.pi * (0.5 - rows / height)" in removed or "bottom = np.pi * (0.5 - (rows + 1) / height)" in removed:
        return "only sin of it is used, and sin(pi/2 + t) = sin(pi/2 - t)"
    if "step = max(1, (1 << 18) // max(1, rgb.shape[1]))" in removed:
        return "how many rows the sRGB curve takes at a time: any step of at least one row decodes the same"
    if "step = max(1, STRIP_BYTES // (12 * self.width))" in removed or "step -= step % STRIP_ALIGNMENT" in removed:
        return "how many rows a strip holds: every strip size reads and checks the same texels"
    if "d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)" in removed and "float64" not in added:
        return "every caller of basis_matrix hands over float64 directions (evaluate converts them first)"
    if "return np.stack(real_sh(order, x, y, z, np.ones_like(x)), axis=-1)" in removed and "axis=+1" in added:
        return "the stacked arrays are one-dimensional, so the last axis of the result is axis 1"
    if "for top in range(0, len(rgb), step):" in removed and added.strip() == "for top in range(0, len(rgb), ):":
        return "rows decoded one at a time: the same values, slower"
    if "if picked == list(range(picked[0], picked[0] + len(picked))):" in removed:
        return (
            "the test only chooses a view of contiguous channels over a copy; a survivor here takes the copy"
            " for channels the view could have given (out-of-order channels on the view path fail the tests)"
        )
    if "stream.read(1 << 20)" in removed:
        return "the block size of the digest: sha256 of the same bytes in any blocks is the same"
    if "np.asarray(pixels, dtype=np.float32)" in removed and added.strip() in (
        "pixels = np.asarray(pixels, dtype=None).reshape(stop - start, -1, last - first)",
        "pixels = np.asarray(pixels, ).reshape(stop - start, -1, last - first)",
    ):
        return "read_scanlines is asked for FLOAT and returns float32: converting it to float32 changes nothing"
    if "np.ascontiguousarray(rgb, dtype=np.float32)" in removed and "dtype=np.float32" not in added:
        return "rgb is float32 already (read as FLOAT): only its layout in memory is at stake"
    scanlines = "self.picked.subimage, 0, y + start, y + stop, 0, first, last, self._oiio.FLOAT"
    if scanlines in removed and added.strip() in (
        "self.picked.subimage, 0, y + start, y + stop, 0, first, last, )",
        "self.picked.subimage, 0, y + start, y + stop, 1, first, last, self._oiio.FLOAT",
    ):
        return "OpenImageIO's Python read_scanlines returns float32 by default and ignores z for a 2D image"
    if "daemon=True" in removed:
        return "a daemon thread only lets the process exit before the hash is done; no result depends on it"
    return None


KILLED = ("killed", "timeout", "caught by type check", "segfault")


def _results() -> list[tuple[str, str, Path]]:
    """(mutant, status, source file) of every mutant, from mutmut's own records (its API, in
    this process: a `mutmut show` per survivor would take a second each)."""
    from mutmut.__main__ import SourceFileMutationData, status_by_exit_code
    from mutmut.utils.file_utils import walk_mutatable_files

    rows = []
    for path in walk_mutatable_files():
        data = SourceFileMutationData(path=path)
        data.load()
        rows += [(name, status_by_exit_code[code], path) for name, code in data.exit_code_by_key.items()]
    return rows


def _diff(name: str, path: Path) -> str:
    from mutmut.mutation.diff_apply import get_diff_for_mutant

    diff = get_diff_for_mutant(name, path=path)
    return "\n".join(line for line in diff.splitlines() if line.startswith(("+", "-")) and line[1:2] not in "-+")


def _commit() -> str:
    """The commit the run measured (scripts/mutation.sh notes it as the run starts), else HEAD,
    and whether shgen/ or tests/ differed from it."""
    import subprocess

    if os.environ.get("MEASURED_COMMIT"):
        return os.environ["MEASURED_COMMIT"]

    head = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], capture_output=True, text=True, check=True)
    dirty = subprocess.run(["git", "status", "--porcelain", "--", "shgen", "tests"], capture_output=True, text=True)
    return head.stdout.strip() + (" with uncommitted changes to shgen/ or tests/" if dirty.stdout.strip() else "")


def _module(name: str) -> str:
    """shgen.images of shgen.images.x_rows__mutmut_3 and of shgen.images.xǁImageReaderǁrows__mutmut_3."""
    return name.split(".x_")[0] if ".x_" in name else name.split(".xǁ")[0]


def main() -> int:
    os.chdir(ROOT)
    rows = _results()
    counts: dict[str, Counter[str]] = defaultdict(Counter)
    survivors: list[str] = []
    paths = {name: path for name, _, path in rows}
    for name, status, _ in rows:
        counts[_module(name)]["killed" if status in KILLED else status] += 1
        if status == "survived":
            survivors.append(name)
    reasons = {}
    since: dict[str, str] = {}
    stale: dict[str, str] = {}  # a reason recorded for this name, but for another diff
    for name in survivors:
        diff = _diff(name, paths[name]).splitlines()
        removed = next((line[1:] for line in diff if line.startswith("-")), "")
        added = next((line[1:] for line in diff if line.startswith("+")), "")
        prefix = next((text for prefix, text in EQUIVALENT_FUNCTIONS.items() if name.startswith(prefix)), None)
        pinned = EQUIVALENT.get(name)
        if pinned is not None and not pinned.holds_for(removed, added):
            stale[name] = pinned.reason
            pinned = None
        named = pinned.reason if pinned is not None else None
        reason = None if name in NOT_EQUIVALENT else named or prefix or _rules(removed, added)
        if reason:
            reasons[name] = reason
        elif _killed_since(name, removed, added):
            since[name] = str(_killed_since(name, removed, added))
    out = ["# Mutation testing", ""]
    not_run = sum(c["not checked"] for c in counts.values())
    if not_run:
        unfinished = sorted(module for module, c in counts.items() if c["not checked"])
        out += [
            '!!! warning "A run in progress"',
            f"    {not_run} of the {len(rows)} mutants have not run yet, in {len(unfinished)} of the"
            f' {len(counts)} modules. A module\'s score is meaningful only once its "not yet run" is 0;',
            "    the next `bash scripts/mutation.sh` goes on from docs/mutation-records.",
            "",
        ]
    out += [f"Measured at commit {_commit()} (the verdicts mutmut holds for that code and those tests).", ""]
    out += [
        "Made by `scripts/mutation.sh` (mutmut 3.10.0: every module under shgen/, against the",
        "tests `[tool.mutmut]` of pyproject.toml selects); regenerate with it. A mutant is killed",
        "when a test fails (mutmut files a",
        "worker that ends in an error exit under timeout; those count as killed, as mutmut scores",
        "them). Score = killed / (killed + survivors that are not equivalent + mutants no selected",
        "test reaches). A survivor is equivalent when no input through the command line or",
        "`shgen.*` can tell it apart; each reason records the diff it was written for, and a name",
        "whose diff has moved (mutmut renumbers a changed function's mutants) is open. mutmut",
        "credits a module-scoped fixture's calls to the first test that uses it, so a mutant",
        "reached only through one runs against that test alone: the score is a lower bound.",
        "",
        "mutmut keeps its verdicts between runs: `.venv/bin/mutmut run` goes on where a run stopped,",
        "`.venv/bin/mutmut run 'shgen.images.*'` runs one module's mutants, and editing a selected",
        "test file resets the verdicts of every function its tests reach (new files reset only the",
        "survivors of what they reach). On the 2-core machine a mutant takes from a fraction of a",
        "second (killed by the first quick test) to a minute or more (a survivor runs every test that",
        "reaches its function); a whole run of the 18 000 mutants takes three hours or more, the",
        "survivors most of it. Survivors that a test written after the run kills are confirmed by",
        "`scripts/confirm_kills.py`, which plants each in a fresh copy of the checkout.",
        "",
        "| module | mutants | not yet run | killed | survived | equivalent | no test reaches it | score |",
        "|---|---|---|---|---|---|---|---|",
    ]
    total: Counter[str] = Counter()
    for module in sorted(counts):
        c = counts[module]
        equivalent = sum(1 for s in survivors if _module(s) == module and s in reasons)
        open_survivors = c["survived"] - equivalent
        scored = c["killed"] + open_survivors + c["no tests"]
        score = f"{100 * c['killed'] / scored:.1f}%" if scored else "-"
        cells = [
            module,
            sum(c.values()),
            c["not checked"],
            c["killed"],
            c["survived"],
            equivalent,
            c["no tests"],
            score,
        ]
        out.append("| " + " | ".join(str(cell) for cell in cells) + " |")
        total.update(c)
        total["equivalent"] += equivalent
    scored = total["killed"] + total["survived"] - total["equivalent"] + total["no tests"]
    since_count = len(since)
    out += [
        "",
        f"All: {sum(v for k, v in total.items() if k != 'equivalent')} mutants, {total['killed']} killed, "
        f"{total['survived']} survived ({total['equivalent']} equivalent), {total['no tests']} reached by no test, "
        f"{total['not checked']} not yet run; score over those run {100 * total['killed'] / max(scored, 1):.1f}%;"
        f" counting the {since_count} survivors killed since (scripts/confirm_kills.py),"
        f" {100 * (total['killed'] + since_count) / max(scored, 1):.1f}%.",
        "",
    ]
    out += ["## Survivors", ""]
    for name in survivors:  # the ones no test reaches are listed by count only
        if name in reasons:
            reason = "Equivalent: " + reasons[name]
        elif name in since:
            reason = f"Open in this run; killed since by {since[name]} (written after it)."
        elif name in stale:
            reason = (
                "Open: a reason was recorded for this name, but for another mutation (the function has"
                f" changed since, and mutmut renumbered its mutants): {stale[name]}"
            )
        else:
            reason = "Open: no test tells it from the original yet."
        out += [f"### {name}", "", reason, "", "```diff", _diff(name, paths[name]), "```", ""]
    sys.stdout.write("\n".join(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""docs/mutation.md from mutmut's results: per module, how many mutants were killed, survived or
reached no test, and every survivor with its diff and the reason it is equivalent (or open).

    .venv/bin/python scripts/mutation_report.py > docs/mutation.md

Equivalent mutants are listed in EQUIVALENT below, by mutant name, with the reason; a survivor
not in it is reported as open."""

from __future__ import annotations

import os
import sys
from collections import Counter, defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# Survivors that behave exactly like the original, with why: by mutant name, or by a rule over
# the mutant's diff (the removed line, the added line) that holds wherever it matches.
EQUIVALENT: dict[str, str] = {
    "shgen.profiles.xǁThreeProfileǁimport_set__mutmut_2": "the stored kind is only tested for membership in"
    " (equirect, cube) (EngineProfile.imported): an empty string and None both fall to the default",
    "shgen.cmgen_window.x_aligned__mutmut_49": "the float64 matrix's product converts a channel of any real"
    " type to float64 exactly, as asarray(dtype=float64) does first",
    "shgen.cmgen_window.x_aligned__mutmut_51": "the float64 matrix's product converts a channel of any real"
    " type to float64 exactly, as asarray(dtype=float64) does first",
    "shgen.cmgen_window.x_cutoff__mutmut_3": "every later step takes the channel to float64 exactly (the scaling's"
    " float product, aligned's np.array and asarray of float64): only the signs of float32 sums decide",
    "shgen.cmgen_window.x_cutoff__mutmut_5": "every later step takes the channel to float64 exactly (the scaling's"
    " float product, aligned's np.array and asarray of float64): only the signs of float32 sums decide",
    "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_28": "the ceiling is set only under --nonfinite clamp"
    " (ImageOptions.check, checked_pixels); otherwise it is None, and None or 0.0 is 0.0",
    "shgen.specular.x_halved__mutmut_2": "cube faces are square (every reader and the filter make them so):"
    " shape[2] is shape[1]",
    "shgen.cli.x_command_reference__mutmut_21": "build_parser(None) declares every command where build_parser(name)"
    " declares one; the page prints only sub.choices[name], whose help does not depend on the other commands",
    "shgen.images.x_srgb_to_linear__mutmut_20": "at exactly 0.04045 both branches of the sRGB curve give"
    " 0.0031308 (the curve is continuous there), to within float32 rounding of the result",
    "shgen.images.x_srgb_to_linear__mutmut_2": "astype(None) is float64, the type asked for",
    # The recurrence form: a band or power bound but never read is dropped by live_lets
    # (forms.build_function), so binding one more than needed changes nothing emitted.
    "shgen.forms.recurrence.x_recurrence_function__mutmut_16": "a band l < m adds only l < m to the list:"
    " the maximum is unchanged when a band >= m is used, and otherwise the loops for m (from m to top) are empty",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_34": "top = 1 for an unused m binds at most R_1 and"
    " powers nobody reads (live_lets drops them); every coefficient of an unused m is zero, so no term appears",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_35": "-1 and -2 are both below zero, the only test",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_45": "a used m has last_band(m) >= m, so the tests"
    " differ only at m = 0, which adds 0 to a maximum whose default is 0",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_46": "a used m has last_band(m) >= m, so the tests"
    " differ only at m = 0, which adds 0 to a maximum whose default is 0",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_47": "the default is taken only when no coefficient is"
    " non-zero, and then no term is emitted whatever top_m is",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_54": "the extra power c, s of m = top_m + 1 is never"
    " read, and live_lets drops it",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_94": "m = top_m + 1 has no used band (last_band < 0)",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_116": "the extra ratio R_(top+1) is never read, and"
    " live_lets drops it",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_182": "for m = 0, sign * m is 0 whatever the sign, and"
    " the power the sign picks is not used",
    "shgen.forms.recurrence.x_recurrence_function__mutmut_237": "the sign is 1 or -1: > 0 and >= 0 agree",
    "shgen.forms.folded.xǁ_Hornerǁ_part__mutmut_30": "after z^2 = 1 - x^2 - y^2 each power of z has one"
    " coefficient, so a z part never has three terms to name",
    "shgen.basis.x_legendre_q__mutmut_7": "Q_(m+1, m) at m + 1 = order is one entry beyond the order, never read",
    "shgen.basis.x_legendre_q__mutmut_9": "Q_(m+1, m) at m + 1 = order is one entry beyond the order, never read",
    "shgen.basis.x_azimuthal_powers__mutmut_6": "one power beyond the order is appended and never read",
    "shgen.images.xǁTexelCheckǁapply__mutmut_11": "an image whose lowest value is 0 takes the closer look and"
    " finds no negative texel: only slower",
    "shgen.images.xǁTexelCheckǁapply__mutmut_12": "an image whose lowest value is in [0, 1) takes the closer"
    " look and finds no negative texel: only slower",
    "shgen.images.xǁTexelCheckǁapply__mutmut_19": "comparisons with NaN do not warn: the error state is not needed",
    "shgen.images.xǁTexelCheckǁapply__mutmut_25": "rows with a zero get the closer look too, which counts only"
    " values below 0",
    "shgen.images.xǁTexelCheckǁapply__mutmut_26": "rows with a value below 1 get the closer look too, which"
    " counts only values below 0",
    "shgen.projection.x_evaluate__mutmut_12": "the product with the float64 band factors is float64 whatever the"
    " coefficients' type",
    "shgen.projection.x_evaluate__mutmut_14": "the product with the float64 band factors is float64 whatever the"
    " coefficients' type",
    "shgen.projection.x_evaluate__mutmut_23": "a shape's product is an int64 on this platform either way",
    "shgen.projection.x_evaluate__mutmut_25": "a shape's product is an int64 on this platform either way",
    "shgen.projection.x_evaluate__mutmut_33": "basis_matrix takes the directions to float64 itself",
    "shgen.projection.x_evaluate__mutmut_35": "basis_matrix takes the directions to float64 itself",
    "shgen.projection.x__basis_blocks__mutmut_1": "never remembering a basis table is only slower",
    "shgen.projection.x__basis_blocks__mutmut_5": "evaluate hands over a reshaped view, whose base is never None:"
    " the mutant never remembers, only slower",
    "shgen.projection.x__basis_blocks__mutmut_6": "the size limit only decides which tables are kept: only memory"
    " and time change",
    "shgen.projection.x__basis_blocks__mutmut_7": "the size limit only decides which tables are kept: only memory"
    " and time change",
    "shgen.projection.x__basis_blocks__mutmut_8": "the size limit only decides which tables are kept: only memory"
    " and time change",
    "shgen.projection.x__basis_blocks__mutmut_10": "fixed sets then share one key; the identity check sends each"
    " back to computing: only slower",
    "shgen.projection.x__basis_blocks__mutmut_11": "the key of a set that is not remembered is never read",
    "shgen.projection.x__basis_blocks__mutmut_12": "fixed sets then share one key; the identity check sends each"
    " back to computing: only slower",
    "shgen.projection.x__basis_blocks__mutmut_13": "the key of a set that is not remembered is never read",
    "shgen.projection.x__basis_blocks__mutmut_17": "the check never passes, so every table is computed again: only"
    " slower",
    "shgen.projection.x__basis_blocks__mutmut_18": "a remembered entry holds its directions, so its key cannot be"
    " reused by another set: the check never passes, only slower",
    "shgen.projection.x__basis_blocks__mutmut_33": "the remembered tables are read and never written",
    "shgen.projection.x__basis_blocks__mutmut_34": "the remembered tables are read and never written",
    "shgen.windows.x_certainly_positive__mutmut_7": "at reach exactly 1 the bound divides by zero and the test that"
    " follows returns False anyway",
    "shgen.windows.x_minimum__mutmut_162": "halving the step every time still travels 0.04 rad from the lowest dense"
    " sample, more than the 0.0376 rad covering radius: the search ends at the same minimum",
    "shgen.images.xǁTexelCheckǁapply__mutmut_23": "rows with a value below 1 get the closer look too, which"
    " counts only values below 0",
    "shgen.images.xǁTexelCheckǁapply__mutmut_22": "rows with a zero get the closer look too, which counts only"
    " values below 0",
    "shgen.images.xǁTexelCheckǁfinish__mutmut_9": "the lowest texel is recorded only in a strip with a value"
    " below 0, which counts at least one negative: the two tests agree",
    "shgen.images.x_checked_pixels__mutmut_1": "the ceiling is read only under --nonfinite clamp, where it is set",
    "shgen.images.x_checked_pixels__mutmut_2": "the ceiling is read only for +Inf under --nonfinite clamp, where"
    " both versions set it alike",
    "shgen.projection.xǁEquirectProjectionǁadd_rows__mutmut_6": "chunking only sets how many rows one product"
    " takes; at least two rows gives the same sums",
    "shgen.projection.xǁEquirectProjectionǁadd_rows__mutmut_13": "chunks that start at every row overlap, and"
    " each row's Fourier sums are written again with the same values: only slower",
    "shgen.projection.xǁEquirectProjectionǁadd_rows__mutmut_16": "astype(None) is float64, the type asked for",
    "shgen.projection.xǁEquirectProjectionǁresult__mutmut_16": "np.ones_like(None) is a scalar 1, which broadcasts"
    " as the array of ones does, to the same float64 values",
    "shgen.projection.xǁEquirectProjectionǁresult__mutmut_18": "np.ones_like(None) is a scalar 1, which broadcasts"
    " as the array of ones does, to the same float64 values",
    # Kernels: A_l for even l >= 2 only reaches these lines.
    "shgen.kernels.x_lambert_band_factor__mutmut_43": "l // 2 - 1 and l // 2 + 1 have the same parity",
    "shgen.kernels.x_lambert_band_factor__mutmut_44": "l is even here, so l / 2 is the integer l // 2 as a float,"
    " and its parity test is the same",
    "shgen.kernels.x_lambert_band_factor__mutmut_51": "the sign is 1 or -1, so dividing by it is multiplying by it",
    # The packed form.
    "shgen.forms.packed.x__monomial_list__mutmut_36": "with no constant term the rotation only reorders the"
    " monomials: each keeps its coefficient, and the count of vec4s and leftovers is the same",
    # Sphere sampling.
    "shgen.sphere.x_cube_row_solid_angles__mutmut_1": "at the cached size the cache holds what the direct"
    " computation gives",
    "shgen.sphere.x__triangle_solid_angle__mutmut_14": "p . ((q + p) x (r - p)) = p . (q x r) = p . ((q - p) x"
    " (r - p)): every cross product with p is orthogonal to p",
    "shgen.sphere.x__triangle_solid_angle__mutmut_15": "p . ((q - p) x (r + p)) = p . (q x r) = p . ((q - p) x"
    " (r - p)): every cross product with p is orthogonal to p",
    "shgen.projection.x_texel_irradiance__mutmut_7": "astype(None) is float64, the type asked for",
    # Reading.
    "shgen.images.xǁImageReaderǁ_integer_encoding__mutmut_14": "an unset colour space read as 'xxxx' is no linear"
    " name either, as the empty string is not",
    "shgen.images.xǁImageReaderǁ_integer_encoding__mutmut_19": "get_float_attribute's default is 0.0 already",
    "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_20": "under --nonfinite error, finish() refuses the image after"
    " its last strip, so what _nonfinite returns for a strip is never used",
    "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_21": "under --nonfinite error, finish() refuses the image after"
    " its last strip, so what _nonfinite returns for a strip is never used",
    "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_30": "under --nonfinite zero no ceiling is given (None), so"
    " `ceiling or 0.0` is 0.0 as well",
    "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_34": "under --nonfinite zero no ceiling is given (None), so"
    " `ceiling or 0.0` is 0.0 as well",
    "shgen.images.xǁTexelCheckǁ_nonfinite__mutmut_35": "under --nonfinite zero no ceiling is given (None), so"
    " `ceiling or 0.0` is 0.0 as well",
    "shgen.images.xǁImageReaderǁ_inspect__mutmut_10": "OpenImageIO looks attribute names up without regard to"
    " case (checked: an attribute set as oiio:subimagename is read back as OIIO:SUBIMAGENAME)",
    "shgen.images.xǁImageReaderǁrows__mutmut_33": "when the read did not fail, OpenImageIO's error is the empty"
    " string, which the original uses there",
    "shgen.images.xǁImageReaderǁrows__mutmut_34": "the message is used only when the read fails, and OpenImageIO"
    " reports every failed read with has_error, where the message is its own",
    "shgen.images.xǁImageReaderǁrows__mutmut_54": "NumPy (2.x) reads any negative size in reshape as the one size"
    " to infer, so -2 is -1",
    "shgen.images.xǁImageReaderǁstrips__mutmut_10": "a step of exactly STRIP_ALIGNMENT is a multiple of it, so"
    " aligning it takes nothing off",
    "shgen.images.xǁBackgroundHashǁ__init____mutmut_2": "the digest is read only after the thread has set it"
    " (or set the error)",
    # Printing.
    "shgen.printers.base.xǁPrinterǁprint_function__mutmut_3": "lines is still empty there: = and += agree",
    "shgen.printers.base.xǁPrinterǁprint_function__mutmut_23": "a body that is not medium is high, and every"
    " language spells high and full precision alike (ByKind.same, ByKind.with_medium)",
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_6": "what converts into the body is a name (the"
    " normal or a temporary), which prints alike in every kind",
    "shgen.printers.metal.xǁMetalPrinterǁparameters__mutmut_2": "Printer.parameters ignores the function",
    "shgen.printers.base.xǁPrinterǁ_in_kind__mutmut_6": "what is printed through _in_kind with a context other"
    " than 0 is a converted name (the normal, a temporary), which no context parenthesizes",
    "shgen.printers.base.xǁPrinterǁ_in_kind__mutmut_7": "a conversion is always a statement's whole value, so"
    " nothing is printed after it in the kind it would leave behind",
    "shgen.printers.base.xǁPrinterǁexpression__mutmut_1": "context 1 parenthesizes only a conditional (binding 0),"
    " and a conditional is only ever a statement's whole value, printed through _in_kind at context 0",
    "shgen.printers.base.xǁPrinterǁ_print_Normal__mutmut_2": "the source is the parameter or a temporary: a name,"
    " which ignores its context",
    "shgen.printers.base.xǁPrinterǁ_print_Normal__mutmut_4": "the source is the parameter or a temporary: a name,"
    " which ignores its context",
    "shgen.printers.base.xǁPrinterǁ_print_Input__mutmut_2": "the source is the parameter or a temporary: a name,"
    " which ignores its context",
    "shgen.printers.base.xǁPrinterǁ_print_Input__mutmut_4": "the source is the parameter or a temporary: a name,"
    " which ignores its context",
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_2": "the two conversion spellings print alike: where"
    " they differ (HLSL), the body's cast parenthesizes a compound value by context exactly where the full one"
    " writes the parentheses",
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_18": "a conversion is always a statement's whole"
    " value, printed at context 0",
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_21": "what converts into the body is a name, which no"
    " context parenthesizes; what converts out of it is written inside the spelling's own parentheses",
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_22": "contexts 0 and 1 differ only for a conditional,"
    " and no conditional is converted",
    "shgen.printers.base.xǁPrinterǁ_print_Convert__mutmut_32": "what converts into the body is a name, which no"
    " context parenthesizes; what converts out of it is written inside the spelling's own parentheses",
    "shgen.printers.base.xǁPrinterǁ_binary__mutmut_7": "no form builds a product or difference whose left operand"
    " is a sum (the scale and offset apply to the bound `result`)",
    "shgen.printers.base.x__binding__mutmut_1": "the conditional is only ever a statement's whole value, printed"
    " at context 0, where no binding is parenthesized",
    # The sphere minimum: a pattern search that stops at a step of 1e-7 radians. These change
    # its path (starts, step, tangent basis, tie-breaking) but not where it ends, to the
    # 1e-11 of the value the tests hold it to.
    "shgen.windows.x_minimum__mutmut_26": "a fifth start per channel cannot raise the lowest minimum found",
    "shgen.windows.x_minimum__mutmut_125": "evaluate's default quantity is sky",
    "shgen.windows.x_minimum__mutmut_137": "numpy infers any negative dimension of a reshape",
    "shgen.windows.x__profile__mutmut_38": "at x = 0 the outer np.where takes 1.0 whatever the inner quotient is",
    "shgen.windows.x__profile__mutmut_41": "at x = 0 the outer np.where takes 1.0 whatever the inner quotient is",
    "shgen.windows.x_choose_window__mutmut_27": "< and <= differ only where the minimum equals the target exactly",
    "shgen.windows.x_choose_window__mutmut_36": 'float("INF") is float("inf")',
    # The batch added on 2026-12-22, each read twice.
    "shgen.windows.x_goes_below__mutmut_7": "dense_field(None) is NaN at every direction, so the sampled-minimum"
    " shortcut never fires; the search, which starts at the lowest samples and only descends, then answers yes"
    " exactly where the shortcut would have (only slower)",
    "shgen.windows.x_goes_below__mutmut_12": "at a Bernstein bound equal to the level no direction goes below the"
    " level, so the search the mutant runs answers no, as the shortcut does",
    "shgen.zh3.x_hallucinated__mutmut_38": "values has nine rows (np.zeros((9, ...))): values[4:10] is values[4:9]",
    "shgen.zh3.x_zonal_coefficient__mutmut_6": "the order-4 basis holds the same band-2 values at indices 4 to 8",
    "shgen.zh3.x_zonal_coefficient__mutmut_9": "the order-3 basis row has nine entries: [4:10] is [4:9]",
    "shgen.zh3.x_zonal_projection__mutmut_11": "values is coefficients[:9], at most nine rows: [4:10] is [4:9]",
    "shgen.forms.zh3.x_zh3_function__mutmut_21": "np.zeros(None) is a zero scalar: np.any is False for it as for"
    " zeros(channels), and zonal is read only behind np.any(zonal)",
    "shgen.forms.runtime.x_with_runtime_constants__mutmut_27": "the form builders make no full-precision"
    " temporaries (only with_full_precision_parts does, after this step), so let.full is False here, and None is"
    " as false: full is read only as a truth value",
    "shgen.forms.runtime.x_with_runtime_constants__mutmut_30": "the form builders make no full-precision"
    " temporaries (only with_full_precision_parts does, after this step), so let.full is False here, Let's default",
    "shgen.expr.xǁ_Interpreterǁ_value_Max__mutmut_6": "both operands are already rounded to the body's type, and"
    " the maximum of two such values is one of them: astype(None) changes its type only, and each consumer (Mul,"
    " Add) rounds its own result to the body's type, exactly as from the narrower type (products of two such"
    " values are exact in float64)",
    "shgen.expr.xǁ_Interpreterǁ_value_Max__mutmut_12": "the floor is the literal 0 (light_terms), exact in every"
    " type: max(v, 0) is the same value whatever type the 0 has, and the result is rounded to the body's type",
    "shgen.expr.xǁ_Interpreterǁ_value_Rsqrt__mutmut_1": "kind(1) / sqrt(x) of a kind x is already of that kind;"
    " astype(None) widens it exactly, and the Mul it feeds (u = n rsqrt) rounds its product to the kind, as"
    " from the narrow value (the product of two float32 values is exact in float64)",
    "shgen.expr.xǁ_Interpreterǁ_value_Rsqrt__mutmut_7": "its operand is always Ref(len2), whose value is the"
    " stored one whatever kind is asked",
    "shgen.expr.xǁ_Interpreterǁ_value_Select__mutmut_3": "the condition is Greater(Ref(len2), literal): the"
    " temporary is the stored value in any kind, the literal float32 text in any kind, so the comparison agrees",
    "shgen.expr.xǁ_Interpreterǁ_value_Select__mutmut_13": "the chosen value is Ref(result), the stored value in"
    " any kind; np.where's wider type is taken back to float64 by run() either way",
    "shgen.expr.xǁ_Interpreterǁ_value_Select__mutmut_17": "the fallback is a literal, float32 text in any kind;"
    " np.where's wider type is taken back to float64 by run() either way",
    "shgen.expr.xǁ_Interpreterǁ_value_Greater__mutmut_3": "Greater's left is Ref(len2), the stored value in any kind",
    "shgen.expr.xǁ_Interpreterǁ_value_Greater__mutmut_8": "Greater's right is the threshold literal, float32 text"
    " in any kind: the same value",
    "shgen.projection.x_texel_irradiance__mutmut_21": "astype(None) is float64, the type asked for",
    "shgen.projection.x_texel_irradiance__mutmut_23": "seven truths are kept instead of eight: only which are"
    " computed again, never a value",
    "shgen.projection.x_texel_irradiance__mutmut_24": "last=None is as false: the oldest truth goes, as asked",
    "shgen.projection.x_texel_irradiance__mutmut_25": "the newest truth goes instead of the oldest: only which are"
    " computed again, never a value (each is stored after it is computed and returned)",
    "shgen.projection.x__content_key__mutmut_3": "the arrays' count and shapes already tell the layouts apart: an"
    " equirect is one (H, W, 3) array, a cube six (N, N, 3) ones, each shape in the digest",
    "shgen.projection.x__content_key__mutmut_16": "a view as signed bytes holds the same bytes: the digest reads"
    " the memory, not the values",
    "shgen.chromaticity.x_oriented__mutmut_2": "rows() reads orientation 1 without oriented(), so its entry is"
    " never looked up",
    "shgen.chromaticity.x_oriented__mutmut_3": "rows() reads orientation 1 without oriented(), so its entry is"
    " never looked up",
    "shgen.chromaticity.x_to_rec709__mutmut_13": "the white's x comes from a file's float32 attribute (OpenEXR's"
    " chromaticities, the only source): no float32 lies exactly 1e-6 from 0.3127 (the nearest are 1e-6 +- 1e-8"
    " away), so > and >= agree on every one",
    "shgen.chromaticity.x_to_rec709__mutmut_19": "the white's y comes from a file's float32 attribute: no float32"
    " lies exactly 1e-6 from 0.3290 (the nearest are 1e-6 +- 1e-8 away), so > and >= agree on every one",
    "shgen.chromaticity.x_check_chromaticities__mutmut_35": "the values come from a file's float32 attribute, and"
    " no float32 is exactly 1e-6: < and <= agree on every one",
    "shgen.chromaticity.x_check_chromaticities__mutmut_38": "the values come from a file's float32 attribute, and"
    " no float32 is exactly 1e-6: < and <= agree on every one",
    "shgen.chromaticity.x_check_chromaticities__mutmut_54": "a determinant exactly 1e-9 is not reached: the matrix"
    " is singular (LinAlgError, or a scale of exactly 0, as when the white is a primary) or its determinant is"
    " far from it (nearly collinear primaries make it huge, 1e5 to 1e17, not small)",
    "shgen.literals.x_float32_number__mutmut_5": "unreachable: the values given are the packed constants and"
    " colour of a body that high precision scales below 2^100, far inside float32's 3.4e38",
    "shgen.literals.x_float32_number__mutmut_12": "unique=True is format_float_scientific's default",
    "shgen.frames.x_project_turned__mutmut_34": "astype(None) is float64, the type asked for",
    "shgen.zh3.x_zonal_band_two__mutmut_7": "the order-4 basis holds the same band-2 values at indices 4 to 8",
    "shgen.zh3.x_zonal_band_two__mutmut_10": "the order-3 basis row has nine entries: [4:10] is [4:9]",
    "shgen.expr.xǁ_Interpreterǁ_value_Dot__mutmut_7": "both operands are of the kind, so numpy's product already"
    " is (a float16 or float32 product is rounded to its type); astype(None) widens it exactly, and every"
    " partial sum is rounded to the kind as before",
    "shgen.expr.xǁ_Interpreterǁ_value_Sub__mutmut_6": "both operands are of the kind, so numpy's difference"
    " already is; astype(None) widens it exactly, and its consumer rounds its own result to the kind",
    "shgen.expr.xǁ_Interpreterǁ_value_Convert__mutmut_3": "a Convert to the body's precision converts the normal"
    " (Parameter) or Ref(u), whose values do not depend on the kind asked; one back to full precision asks the"
    " body's kind either way",
    "shgen.expr.xǁ_Interpreterǁ_value_Convert__mutmut_9": "a value of the body's type is exact in the full type:"
    " left in the body's type, it gives every consumer the same numbers, each rounding its own result to its"
    " kind, and run() returns float64 either way",
    "shgen.expr.xǁ_Interpreterǁ_value_Construct__mutmut_10": "the items of a Construct are Refs (the grey"
    " splat), Inputs or literals: a Ref's and an Input's values do not depend on the kind asked, and a literal is"
    " float32 text in any kind, rounded by the consumer",
    "shgen.literals.x_float_literal__mutmut_5": "unreachable: every literal printed is of a body high precision"
    " scales below 2^100, or a band-0 offset or fallback of range-checked coefficients, far inside float32's"
    " 3.4e38",
    "shgen.polynomial.x_reduce_on_sphere__mutmut_16": "pending is taken highest power of z first, and each key"
    " feeds only keys two powers lower: a key with z^0 or z^1 has all its contributions when it is taken, and is"
    " taken once, so reduced holds nothing for it yet and get() is 0.0 whatever its key",
    "shgen.ranges.x_largest_value__mutmut_20": "float64 is interpret's default dtype",
    "shgen.ranges.x_scale_exponent__mutmut_28": "a medium body converts the normal to its precision, and that"
    " value (up to 1 in size) is observed: its largest value is never below 1, so the low end 1/16 is never"
    " reached, let alone met exactly",
    "shgen.ranges.x_check_range__mutmut_7": "check_range runs only after scale_exponent has scaled the body, so its"
    " largest value is within a factor sqrt(2) of 256 (scaled values are linear in the coefficients; the rest,"
    " monomials and recurrence factors, stay below the order): never near 4096, where > and >= differ",
    "shgen.ranges.x_check_range__mutmut_8": "check_range runs only after scaling, its largest value within a"
    " factor sqrt(2) of 256: below 4096 and 65536 alike",
    "shgen.ranges.x_check_range__mutmut_9": "check_range runs only after scaling, its largest value within a"
    " factor sqrt(2) of 256: below 3276.8 and 4096 alike",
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
    "shgen.projection.x_basis_chunk__": "the chunk size only sets how many directions one basis block holds:"
    " every positive size gives the same values, to rounding in the last place of a sum",
    "shgen.printers.base.xǁPrinterǁ__init__": "print_function sets the function and _in_kind the kind before"
    " anything is printed: the initial values are never read",
    "shgen.printers.base.xǁPrinterǁ_print_Greater": "a comparison's operands are a dot product and a literal,"
    " which no context parenthesizes",
    "shgen.projection.x_face_linear_map__": "face_linear_map(f) only reaches the result as F_f F_z^-1; a mutant"
    " that changes how F is sampled gives F T for one invertible T on every face, which cancels",
}


def _rules(removed: str, added: str) -> str | None:
    if (
        "dtype=np.float64)" in removed
        and "/ POLYNOMIAL_SCALE" in removed
        and (
            added == removed.replace("dtype=np.float64)", "dtype=None)")
            or added == removed.replace("dtype=np.float64)", ")")
        )
    ):
        return (
            "finite_numbers admits only ints and floats of bounded magnitude: NumPy holds them as int64 or float64,"
            " and the division by the float64 scale converts either exactly as np.array(float64) would"
        )
    for codec in ('code("ascii")', 'code("utf-8")'):
        if codec in removed and added == removed.replace(codec, codec.upper().replace("CODE", "code")):
            return "Python looks codec names up without regard to case"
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
    if "high < 64.0 * order" in removed or "high * 2.0" in removed:
        return "the bracket still holds the same transition, which the bisection finds to 2^-24 of the bracket"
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


def main() -> int:
    os.chdir(ROOT)
    rows = _results()
    counts: dict[str, Counter[str]] = defaultdict(Counter)
    survivors: list[str] = []
    paths = {name: path for name, _, path in rows}
    for name, status, _ in rows:
        module = name.split(".x_")[0] if ".x_" in name else name.rsplit(".", 1)[0]
        counts[module]["killed" if status in KILLED else status] += 1
        if status == "survived":
            survivors.append(name)
    reasons = {}
    since: dict[str, str] = {}
    for name in survivors:
        diff = _diff(name, paths[name]).splitlines()
        removed = next((line[1:] for line in diff if line.startswith("-")), "")
        added = next((line[1:] for line in diff if line.startswith("+")), "")
        prefix = next((text for prefix, text in EQUIVALENT_FUNCTIONS.items() if name.startswith(prefix)), None)
        reason = None if name in NOT_EQUIVALENT else EQUIVALENT.get(name) or prefix or _rules(removed, added)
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
        "test reaches).",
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
        equivalent = sum(1 for s in survivors if s.startswith(module + ".") and s in reasons)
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
        else:
            reason = "Open: no test tells it from the original yet."
        out += [f"### {name}", "", reason, "", "```diff", _diff(name, paths[name]), "```", ""]
    sys.stdout.write("\n".join(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

#!/usr/bin/env bash
# Mutation testing with mutmut over the modules that decide numbers ([tool.mutmut] in
# pyproject.toml lists them and the tests it runs), then docs/mutation.md from the results.
# Not part of CI: on the 2-core machine a whole run takes about two hours (see docs/mutation.md).
#
#   bash scripts/mutation.sh            go on from the verdicts kept in docs/mutation-records/
#   bash scripts/mutation.sh --fresh    forget them and run every mutant again
#   bash scripts/mutation.sh 'shgen.images.*'   only those mutants (mutmut's own patterns)
#
# mutmut's verdicts live in mutants/, which is not committed; the script copies its records
# (one .meta per module, with each function's hash, plus which tests reach what) to
# docs/mutation-records/ after a run and back before the next, so a fresh checkout goes on
# where the last run stopped: mutmut re-runs only the mutants of functions that changed.
set -euo pipefail
cd "$(dirname "$0")/.."
records=docs/mutation-records
.venv/bin/pip install -q -c constraints.txt "mutmut==3.10.0"
if [ "${1:-}" = "--fresh" ]; then
    shift
    rm -rf mutants "$records"
elif [ -d "$records" ] && [ ! -d mutants ]; then
    mkdir -p mutants
    cp -r "$records"/. mutants/
fi
save() {
    # Only mutmut's own records: mutants/ also holds copies of docs/ (and so of these records).
    rm -rf "$records"
    (cd mutants && find shgen -name '*.meta' -print0 | xargs -0 -I{} install -D -m 644 {} "../$records/{}")
    install -m 644 mutants/mutmut-stats.json "$records/mutmut-stats.json"
}
trap save EXIT
# The code mutmut copies now is what the report measures, whatever is committed during the run.
MEASURED_COMMIT="$(git rev-parse --short=12 HEAD)"
if [ -n "$(git status --porcelain -- shgen tests)" ]; then
    MEASURED_COMMIT="$MEASURED_COMMIT with uncommitted changes to shgen/ or tests/"
fi
export MEASURED_COMMIT
.venv/bin/mutmut run --max-children "$(nproc)" "$@"
save
trap - EXIT
.venv/bin/python scripts/mutation_report.py > docs/mutation.md

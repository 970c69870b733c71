#!/usr/bin/env bash
# Mutation testing with mutmut over every module under shgen/ ([tool.mutmut] in
# pyproject.toml selects the tests it runs), then docs/mutation.md from the results.
# Not part of CI: on the 2-core machine a whole run takes three hours or more (see docs/mutation.md).
#
#   bash scripts/mutation.sh            go on from the verdicts kept in docs/mutation-records/
#   bash scripts/mutation.sh --fresh    forget them and run every mutant again
#   bash scripts/mutation.sh 'shgen.images.*'   only those mutants (mutmut's own patterns)
#
# mutmut's verdicts live in mutants/, which is not committed; the script copies its records
# (one .meta per module, plus mutmut-stats.json, gzipped: which tests reach what, each
# function's hash) to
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
    if [ -f mutants/mutmut-stats.json.gz ]; then
        gunzip -f mutants/mutmut-stats.json.gz
    fi
fi
save() {
    # Only mutmut's own records: mutants/ also holds copies of docs/ (and so of these records).
    # Copied aside and checked first: mutmut rewrites a record after every mutant, and a copy
    # taken mid-write would stop the next run; the swap leaves the old records or the new.
    [ -f mutants/mutmut-stats.json ] || return 0
    local fresh="$records.new"
    rm -rf "$fresh"
    (cd mutants && find shgen -name '*.meta' -print0 | xargs -0 -I{} install -D -m 644 {} "../$fresh/{}")
    # mutmut's stats (which tests reach what, every function's hash: 10 MB of JSON) go compressed
    gzip -9n -c mutants/mutmut-stats.json > "$fresh/mutmut-stats.json.gz"
    if gzip -t "$fresh/mutmut-stats.json.gz" && find "$fresh" -name '*.meta' -print0 | xargs -0 .venv/bin/python -c \
        'import json, sys; [json.load(open(p, encoding="utf-8")) for p in sys.argv[1:]]' 2>/dev/null; then
        rm -rf "$records.old"
        if [ -d "$records" ]; then mv "$records" "$records.old"; fi
        mv "$fresh" "$records"
        rm -rf "$records.old"
    else
        rm -rf "$fresh"
    fi
}
# A run takes hours: its verdicts are saved every ten minutes too, so a machine that stops
# mid-run loses at most ten minutes of them.
(while sleep 600; do save; done) &
saver=$!
trap 'kill "$saver" 2>/dev/null; save' EXIT
# The code mutmut copies now is what the report measures, whatever is committed during the run.
MEASURED_COMMIT="$(git rev-parse --short=12 HEAD)"
if [ -n "$(git status --porcelain -- shgen tests)" ]; then
    MEASURED_COMMIT="$MEASURED_COMMIT with uncommitted changes to shgen/ or tests/"
fi
export MEASURED_COMMIT
.venv/bin/mutmut run --max-children "$(nproc)" "$@"
kill "$saver" 2>/dev/null || true
wait "$saver" 2>/dev/null || true
save
trap - EXIT
.venv/bin/python scripts/mutation_report.py > docs/mutation.md

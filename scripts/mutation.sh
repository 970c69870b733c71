#!/usr/bin/env bash
# Mutation testing with mutmut over the modules that decide numbers ([tool.mutmut] in
# pyproject.toml lists them and the tests it runs), then docs/mutation.md from the results.
# Not part of CI: on the 2-core machine a full run takes about an hour (see docs/mutation.md).
set -euo pipefail
cd "$(dirname "$0")/.."
.venv/bin/pip install -q -c constraints.txt "mutmut==3.10.0"
rm -rf mutants
.venv/bin/mutmut run --max-children "$(nproc)" "$@"
.venv/bin/python scripts/mutation_report.py > docs/mutation.md

#!/usr/bin/env bash
# The quick subset for the edit-test loop: every module's fast tests (those not in
# tests/slow.txt), on the suite's workers and settings. No set-up, no lint: run scripts/test.sh
# once first.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/test_env.sh
exec .venv/bin/python -m pytest -q -m "not slow" "${PARALLEL[@]}" "$@"

#!/usr/bin/env bash
# Installs what shgen and its checks need on a fresh Debian machine: the Debian packages (when
# run as root), a virtual environment in .venv, the Python packages, and Mesa's Adreno and Mali
# compilers (scripts/mobile_compilers.sh, once per machine). Safe to run again.
#
#     bash scripts/setup.sh                      everything
#     bash scripts/setup.sh --mobile-compilers   only the Adreno and Mali compilers
set -euo pipefail
cd "$(dirname "$0")/.."

case "${1:-}" in
    "") ;;
    --mobile-compilers) exec bash scripts/mobile_compilers.sh ;;
    *) echo "setup: unknown option ${1:0:40} (known: --mobile-compilers)" >&2; exit 2 ;;
esac

debian_packages=(glslang-tools spirv-tools spirv-cross libegl1 libegl-mesa0 libgl1-mesa-dri mesa-vulkan-drivers chromium chromium-driver g++ nodejs bubblewrap)
missing=()
for package in "${debian_packages[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
# Some nodejs packages bring npm with them; Debian's own does not.
if ! command -v npm >/dev/null 2>&1; then
    missing+=(npm)
fi
if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" -eq 0 ]; then
        echo "setup: installing Debian packages: ${missing[*]}"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -q >/dev/null
        apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
    else
        echo "setup: missing Debian packages (run as root, or: sudo apt-get install ${missing[*]})" >&2
        exit 2
    fi
fi

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
    "$python" -m venv .venv
fi
# pip's own chatter goes to a log, shown only when the install fails.
if ! .venv/bin/python -m pip install -q --disable-pip-version-check -c constraints.txt -e ".[test,plot,dask,wgsl,browser,docs]" \
    >.venv/pip.log 2>&1; then
    cat .venv/pip.log >&2
    exit 1
fi

# The engines whose own code the tests run (tests/engines), exactly as the lock file pins them.
engines=tests/engines
if [ ! -d "$engines/node_modules" ] || [ "$engines/package-lock.json" -nt "$engines/node_modules" ]; then
    if ! npm ci --prefix "$engines" --no-audit --no-fund >.venv/npm.log 2>&1; then
        cat .venv/npm.log >&2
        exit 1
    fi
    touch "$engines/node_modules"
fi

# The Adreno and Mali compilers the trade-off counts cost with (built once, kept in the cache).
bash scripts/mobile_compilers.sh

#!/usr/bin/env bash
# Runs every test: the GoogleTest suite through ctest, then pytest on the installed package.
# Expects scripts/setup.sh to have run. Fails on any failure, and when either runner
# finds no tests.
set -euo pipefail
cd "$(dirname "$0")/.."

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
# The venv's Python knows where the PyPI proxsuite headers are.
cmake -S . -B build/cpp "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE="$PWD/.venv/bin/python" \
  -DMEMNAV_BUILD_TESTS=ON -DMEMNAV_BUILD_PYTHON=OFF -DMEMNAV_BUILD_APPS=OFF >/dev/null
cmake --build build/cpp -j"$(nproc)"
ctest --test-dir build/cpp --output-on-failure --no-tests=error

# pytest exits 5 when it collects nothing; set -e turns that into a failure too.
.venv/bin/python -m pytest -q "$@"

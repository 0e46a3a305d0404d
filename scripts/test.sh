#!/usr/bin/env bash
# Runs every test: the GoogleTest suite through ctest, then pytest on the installed package.
# Expects scripts/setup.sh to have run. Fails on any failure, and when either runner
# finds no tests.
#
#   scripts/test.sh [pytest arguments]   everything
#   scripts/test.sh --sanitize           the GoogleTest suite alone, built with AddressSanitizer
#                                        and UndefinedBehaviorSanitizer (build/sanitize); any
#                                        report fails it
set -euo pipefail
cd "$(dirname "$0")/.."

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)

# The venv's Python knows where the PyPI proxsuite headers are.
build_gtests() {  # build folder, build type, extra CMake arguments
  local dir=$1 type=$2
  shift 2
  cmake -S . -B "$dir" "${generator[@]}" -DCMAKE_BUILD_TYPE="$type" -DPython_EXECUTABLE="$PWD/.venv/bin/python" \
    -DMEMNAV_BUILD_TESTS=ON -DMEMNAV_BUILD_PYTHON=OFF -DMEMNAV_BUILD_APPS=OFF "$@" >/dev/null
  cmake --build "$dir" -j"$(nproc)"
}

if [[ "${1:-}" == "--sanitize" ]]; then
  build_gtests build/sanitize RelWithDebInfo -DMEMNAV_SANITIZE=ON
  ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/sanitize --output-on-failure --no-tests=error
  exit 0
fi

build_gtests build/cpp Release
ctest --test-dir build/cpp --output-on-failure --no-tests=error

# pytest exits 5 when it collects nothing; set -e turns that into a failure too.
.venv/bin/python -m pytest -q "$@"

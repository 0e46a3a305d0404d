#!/usr/bin/env bash
# Fuzzes memnav for a given time.
#
#   scripts/fuzz.sh [seconds, default 300] [corpus folder, default build/fuzz/corpus]
#       the navigator's Python boundary (tests/fuzz/fuzz_navigator.py) with atheris; needs
#       the fuzz extra: .venv/bin/pip install atheris
#   scripts/fuzz.sh --files [seconds, default 300]
#       the files a user hands memnav (tests/fuzz/fuzz_files.py): configuration YAML, ROS
#       maps (YAML and PGM), a world's obstacles.json and scenarios YAML; needs atheris
#   scripts/fuzz.sh --cpp [seconds per target, default 300]
#       the C++ entry points (cpp/fuzz: the grid's integrate, a GPDF's fit, the controller's
#       step) with libFuzzer, ASan and UBSan; needs clang: apt-get install clang-14
#       libclang-rt-14-dev. Each target starts from its committed inputs,
#       tests/fuzz/corpus/cpp/<target>, and keeps what it finds in build/fuzz-cpp/corpus.
#
# Fails with the input that made a crash, a hang (over 20 s for one input), a sanitizer
# report, an exception other than a refused input, or a command that is not finite or
# leaves the robot's limits; the input is written to build/fuzz/ (build/fuzz-cpp/ for
# --cpp). An input that once failed goes into tests/fuzz/corpus, which CI replays.
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz_cpp() {
  local seconds=$1 cxx
  cxx=$(command -v clang++ || command -v clang++-14 || true)
  if [[ -z "$cxx" ]]; then
    echo "scripts/fuzz.sh --cpp needs clang: apt-get install clang-14 libclang-rt-14-dev" >&2
    exit 2
  fi
  cmake -S . -B build/fuzz-cpp -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DPython_EXECUTABLE="$PWD/.venv/bin/python" -DMEMNAV_FUZZ=ON -DMEMNAV_BUILD_TESTS=OFF \
    -DMEMNAV_BUILD_PYTHON=OFF -DMEMNAV_BUILD_APPS=OFF >/dev/null
  cmake --build build/fuzz-cpp -j"$(nproc)"
  for target in tests/fuzz/corpus/cpp/*/; do
    local name
    name=$(basename "$target")
    mkdir -p "build/fuzz-cpp/corpus/$name"
    echo "fuzzing $name for $seconds s"
    "build/fuzz-cpp/cpp/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
      -artifact_prefix="build/fuzz-cpp/$name-" "build/fuzz-cpp/corpus/$name" "$target"
  done
}

if [[ "${1:-}" == "--cpp" ]]; then
  fuzz_cpp "${2:-300}"
  exit 0
fi

if ! .venv/bin/python -c "import atheris" 2>/dev/null; then
  echo "scripts/fuzz.sh needs atheris: .venv/bin/pip install atheris" >&2
  exit 2
fi
mkdir -p build/fuzz
if [[ "${1:-}" == "--files" ]]; then
  mkdir -p build/fuzz/files_corpus
  .venv/bin/python tests/fuzz/fuzz_files.py -max_total_time="${2:-300}" -timeout=20 -rss_limit_mb=2048 \
    -artifact_prefix=build/fuzz/files- build/fuzz/files_corpus
  exit 0
fi
seconds=${1:-300}
corpus=${2:-build/fuzz/corpus}
mkdir -p "$corpus"
.venv/bin/python tests/fuzz/fuzz_navigator.py -max_total_time="$seconds" -timeout=20 -artifact_prefix=build/fuzz/ \
  "$corpus"

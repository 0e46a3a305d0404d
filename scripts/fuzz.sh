#!/usr/bin/env bash
# Fuzzes the navigator's Python boundary (tests/fuzz/fuzz_navigator.py) with atheris for a
# given time. Needs the fuzz extra: .venv/bin/pip install atheris
#
#   scripts/fuzz.sh [seconds, default 300] [corpus folder, default build/fuzz/corpus]
#
# Fails with the input that made a crash, a hang (over 20 s for one input), an exception
# other than a refused input, or a command that is not finite or leaves the robot's limits;
# the input is written to build/fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
corpus=${2:-build/fuzz/corpus}
if ! .venv/bin/python -c "import atheris" 2>/dev/null; then
  echo "scripts/fuzz.sh needs atheris: .venv/bin/pip install atheris" >&2
  exit 2
fi
mkdir -p "$corpus" build/fuzz
.venv/bin/python tests/fuzz/fuzz_navigator.py -max_total_time="$seconds" -timeout=20 -artifact_prefix=build/fuzz/ \
  "$corpus"

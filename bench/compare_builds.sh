#!/usr/bin/env bash
# Before/after in one run: the benchmarks of two checkouts, each with its own .venv (made by
# scripts/setup.sh, or a venv with that checkout installed), run alternately so that both
# see the same machine, then their table rows side by side.
#
#   bash bench/compare_builds.sh /path/to/old-checkout . [rounds]
#
# Each checkout runs its own bench/ scripts against its own build. Full outputs (and the
# progress bars) are kept under $OUT (default: a temporary folder) as old|new_<bench>_<round>.txt
# (and .err).
set -euo pipefail
old=$(cd "$1" && pwd)
new=$(cd "$2" && pwd)
rounds=${3:-2}
OUT=${OUT:-$(mktemp -d)}
benches=("bench_control.py" "bench_mapping.py --quick" "bench_perception.py --yolo-repeats 5" "bench_sim.py")

for r in $(seq "$rounds"); do
  for b in "${benches[@]}"; do
    name=${b%%.py*}
    for side in old new; do
      dir=${!side}
      # shellcheck disable=SC2086  # the bench's arguments are separate words
      log="$OUT/${side}_${name}_$r"
      (cd "$dir" && .venv/bin/python bench/$b > "$log.txt" 2> "$log.err") || { echo "failed: $dir bench/$b, see $log.err" >&2; exit 1; }
    done
  done
done

rows='^\| (step \(|QP \(|integrate|scene,|LiDAR branch|projection|tracker|control call|perception update|simulated)'
for b in "${benches[@]}"; do
  name=${b%%.py*}
  echo "## $name"
  for r in $(seq "$rounds"); do
    for side in old new; do
      grep -E "$rows" "$OUT/${side}_${name}_$r.txt" | sed "s/^/$side $r /"
    done
  done
done
echo "full outputs: $OUT"

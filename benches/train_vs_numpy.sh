#!/usr/bin/env bash
# Whole-process training time, anfis vs vectorized numpy (the README's ≥ 5× target):
# 20,000 rows × 2 inputs, 5 gbell MFs each (25 rules), 10 hybrid epochs; each command run
# RUNS times (default 10), the median of the wall times printed. Needs a release build
# (`cargo build --release`) and python3 with numpy.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-10}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - "$dir/perf.csv" <<'PY'
import sys
import numpy as np
rng = np.random.default_rng(1)
x = np.column_stack([rng.uniform(-1, 1, 20000), rng.uniform(-2, 2, 20000)])
y = np.sin(3 * x[:, 0]) * x[:, 1] + 0.3 * x[:, 0] ** 2
np.savetxt(sys.argv[1], np.column_stack([x, y]), delimiter=",", header="x1,x2,y", comments="", fmt="%.17g")
PY
median() { sort -n | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }
time_of() {
  for _ in $(seq "$runs"); do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s.%N)
    echo "$t1 - $t0" | bc -l
  done | median
}
a=$(time_of target/release/anfis train --data "$dir/perf.csv" --epochs 10 --out "$dir/m.json" --quiet)
n=$(time_of python3 benches/numpy_train.py "$dir/perf.csv" 10 "$dir/n.json")
printf 'anfis train: %.3f s   numpy: %.3f s   ratio %.2f×\n' "$a" "$n" "$(echo "$n / $a" | bc -l)"

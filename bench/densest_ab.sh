#!/usr/bin/env bash
# Wall-time A/B of two dedstream binaries at the densest paper point (2 L/min,
# 15 um, 50 g/min, 10^4 grains, one thread), run alternately so that a busy
# spell of a shared machine hits both; prints each binary's median and
# quartiles of the run's own wall_seconds (the run, not the process start).
#
#   bash bench/densest_ab.sh OLD_BINARY NEW_BINARY [RUNS (default 11)] [GRAINS (default 10000)]
#
# docs/notes/2026-12-24-densest-point.md. Use callgrind instruction counts for
# decisions; these medians are indications.
set -euo pipefail
old=$1 new=$2 runs=${3:-11} grains=${4:-10000}
py=/usr/bin/python3
args=(run --set process.carrier_gas_l_min=2 --set powder.radius_um=15 --set process.deposition_rate_g_min=50
      --set "powder.grains=$grains" --threads 1 --json)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for ((k = 0; k < runs; ++k)); do
    for which in old new; do
        bin=$old
        [[ $which == new ]] && bin=$new
        OMP_NUM_THREADS=1 "$bin" "${args[@]}" | "$py" -c 'import json, sys; print(json.load(sys.stdin)["wall_seconds"])' >>"$tmp/$which"
    done
done
for which in old new; do
    "$py" - "$tmp/$which" "$which" <<'EOF'
import sys
import numpy as np
w = np.loadtxt(sys.argv[1])
q1, med, q3 = np.percentile(w, [25, 50, 75])
print(f"{sys.argv[2]}: median {med:.3f} s (quartiles {q1:.3f} - {q3:.3f}) over {len(w)} runs")
EOF
done

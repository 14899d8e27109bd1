#!/usr/bin/env bash
# Time A/B of two dedstream binaries at the densest paper point (2 L/min,
# 15 um, 50 g/min, 10^4 grains, one thread), run alternately so that a busy
# spell of a shared machine hits both. Prints, per binary, the medians (and
# quartiles) of the run's own wall_seconds and of the process's CPU time
# (user + sys): on a machine with more runnable processes than cores the
# wall time is mostly waiting, the CPU time is the run's.
#
#   bash bench/densest_ab.sh OLD_BINARY NEW_BINARY [RUNS (default 11)] [GRAINS (default 10000)] [KEY=VALUE ...]
#
# KEY=VALUE pairs are further --set options after the point's own (a later
# --set of a key wins: process.carrier_gas_l_min=4 gas.model='"jets"' times
# the default case under the jets). The last line is the median of the
# new/old ratios of wall_seconds taken run by run.
#
# docs/notes/2026-12-24-densest-point.md. Decide on callgrind instruction
# counts; these medians are indications.
set -euo pipefail
exec /usr/bin/python3 - "$@" <<'EOF'
import json, os, resource, subprocess, sys
import numpy as np

old, new = sys.argv[1], sys.argv[2]
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 11
grains = int(sys.argv[4]) if len(sys.argv) > 4 else 10000
args = ["run", "--set", "process.carrier_gas_l_min=2", "--set", "powder.radius_um=15",
        "--set", "process.deposition_rate_g_min=50", "--set", f"powder.grains={grains}", "--threads", "1", "--json"]
for kv in sys.argv[5:]:
    args += ["--set", kv]
env = dict(os.environ, OMP_NUM_THREADS="1")
wall = {old: [], new: []}
cpu = {old: [], new: []}
for _ in range(runs):
    for binary in (old, new):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        out = subprocess.run([binary] + args, env=env, check=True, capture_output=True, text=True).stdout
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall[binary].append(json.loads(out)["wall_seconds"])
        cpu[binary].append((after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime))
print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; {runs} runs each, alternating")
for name, binary in (("old", old), ("new", new)):
    for what, v in (("wall_seconds", wall[binary]), ("process CPU s", cpu[binary])):
        q1, med, q3 = np.percentile(v, [25, 50, 75])
        print(f"{name} {what:14s} median {med:.3f} (quartiles {q1:.3f} - {q3:.3f})")
ratios = np.array(wall[new]) / np.array(wall[old])
q1, med, q3 = np.percentile(ratios, [25, 50, 75])
print(f"new/old wall_seconds, run by run: median {med:.3f} (quartiles {q1:.3f} - {q3:.3f})")
EOF

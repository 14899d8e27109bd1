#!/usr/bin/env bash
# Sweeps beyond one process: --shard K/N job-array tasks, and (given MPIEXEC)
# an MPI job, each on a tiny sweep, against the threaded sweep's results.csv
# byte for byte; an interrupted (killed) shard or job resumes to the same table.
#   distributed_test.sh DEDSTREAM shards
#   distributed_test.sh DEDSTREAM mpi MPIEXEC
set -uo pipefail
bin=$1 mode=$2 mpiexec=${3:-}
tmp=$(mktemp -d)
fails=0
# A failure keeps the directory (every sweep's points, outputs and tables),
# and says where: a failure that happened once under load can be read later.
trap 'if [ "$fails" = 0 ]; then rm -rf "$tmp"; else echo "kept for inspection: $tmp"; ls -lR "$tmp" | head -100; fi' EXIT
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
same_table() {  # name dir
    if cmp -s "$tmp/threaded/results.csv" "$2/results.csv"; then echo "ok   $1"; else
        fail "$1: results.csv differs from the threaded sweep's"; diff "$tmp/threaded/results.csv" "$2/results.csv" | head; fi
}
no_leftovers() {  # name dir: every point stored, no claim or temporary file left
    local extra
    extra=$(ls "$2/points" | grep -v '\.json$')
    [ -z "$extra" ] || fail "$1: left in points/: $extra"
}
# Wait until DIR holds a first stored point, then kill the process group's leader with SIGNAL.
kill_after_first_point() {  # pid dir signal
    for _ in $(seq 600); do
        compgen -G "$2/points/*.json" >/dev/null && break
        sleep 0.05
    done
    kill -"$3" "$1" 2>/dev/null
    wait "$1" 2>/dev/null
}

cat >"$tmp/tiny.toml" <<'TOML'
[grid]
"powder.radius_um" = [15, 25, 35]
"process.deposition_rate_g_min" = [20, 50]
[set]
"powder.grains" = 60
TOML
# Twelve points of ~0.3-1 s, so that a kill after the first stored point lands
# in the middle of the sweep: four rounds for a 3-rank job (six points, two
# rounds, let the job finish before the kill on an idle machine; so did 30 000
# grains a point once the fast engine's cells were sized for sparse streams,
# 0.13 s a point on two threads).
cat >"$tmp/slow.toml" <<'TOML'
[grid]
"powder.radius_um" = [15, 25, 35]
"process.deposition_rate_g_min" = [20, 30, 40, 50]
[set]
"powder.grains" = 60000
TOML
"$bin" sweep "$tmp/tiny.toml" --out "$tmp/threaded" --quiet >/dev/null || fail "threaded sweep"
"$bin" sweep "$tmp/slow.toml" --out "$tmp/slow_threaded" --quiet >/dev/null || fail "threaded slow sweep"

if [ "$mode" = shards ]; then
    # Three shards at once, as a job array would start them.
    for k in 1 2 3; do "$bin" sweep "$tmp/tiny.toml" --out "$tmp/sharded" --shard "$k/3" --quiet >"$tmp/shard$k.out" 2>&1 & done
    rc=0
    for job in $(jobs -p); do wait "$job" || rc=1; done
    [ "$rc" = 0 ] || { fail "a shard failed"; cat "$tmp"/shard*.out; }
    run_now=$(sed -n 's/.*(\([0-9]*\) run now.*/\1/p' "$tmp"/shard*.out | awk '{s += $1} END {print s + 0}')
    [ "$run_now" = 6 ] || { fail "shards ran $run_now points, expected 6 (each once)"; cat "$tmp"/shard*.out; }
    same_table shards "$tmp/sharded"
    no_leftovers shards "$tmp/sharded"
    # The job-array script, as SLURM would start its three tasks (--array=0-2): shards 1/3, 2/3, 3/3.
    script=$(cd "$(dirname "$0")/../../scripts/slurm" && pwd)/sweep-array.sbatch
    for k in 0 1 2; do
        env DEDSTREAM="$bin" SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=2 SLURM_ARRAY_TASK_COUNT=3 \
            SLURM_CPUS_PER_TASK=1 bash "$script" "$tmp/tiny.toml" "$tmp/slurm" >"$tmp/slurm$k.out" 2>&1 &
    done
    rc=0
    for job in $(jobs -p); do wait "$job" || rc=1; done
    grep -q 'shard 3/3' "$tmp"/slurm*.out && [ "$rc" = 0 ] || { fail "slurm array script"; cat "$tmp"/slurm*.out; }
    same_table slurm_array "$tmp/slurm"
    # A bad shard is refused naming the option, before anything runs.
    out=$("$bin" sweep "$tmp/tiny.toml" --out "$tmp/bad" --shard 4/3 2>&1); rc=$?
    [ "$rc" = 2 ] && grep -q 'invalid value for --shard: 4/3 (allowed: K/N' <<<"$out" && [ ! -e "$tmp/bad/points" ] &&
        echo "ok   shard_refused" || fail "shard 4/3: rc $rc, $out"
    # A shard killed in the middle of a point (its claim left behind) resumes, and finishes the table.
    "$bin" sweep "$tmp/slow.toml" --out "$tmp/killed" --shard 1/2 --quiet >/dev/null 2>&1 &
    kill_after_first_point $! "$tmp/killed" KILL
    [ -e "$tmp/killed/results.csv" ] && fail "shard_resume: the shard finished before it was killed (make points slower)"
    out=$("$bin" sweep "$tmp/slow.toml" --out "$tmp/killed" --shard 1/2 --quiet 2>&1) || fail "resumed shard: $out"
    grep -qE 'shard 1/2: 12 points \([0-9]+ run now, [1-9][0-9]* reused' <<<"$out" || fail "shard_resume: $out"
    cmp -s "$tmp/slow_threaded/results.csv" "$tmp/killed/results.csv" && echo "ok   shard_resume" ||
        fail "shard_resume: results.csv differs"
    no_leftovers shard_resume "$tmp/killed"
fi

if [ "$mode" = mpi ]; then
    mpirun=("$mpiexec" --allow-run-as-root --oversubscribe)
    out=$("${mpirun[@]}" -n 3 "$bin" sweep "$tmp/tiny.toml" --out "$tmp/mpi" --quiet 2>&1) || fail "mpirun -n 3: $out"
    grep -q 'dedstream sweep: 3 ranks: 6 points (6 run now, 0 reused)' <<<"$out" || fail "mpi summary: $out"
    [ "$(grep -c 'dedstream sweep' <<<"$out")" = 1 ] || fail "mpi: only rank 0 reports: $out"
    same_table mpi "$tmp/mpi"
    no_leftovers mpi "$tmp/mpi"
    # Under mpirun --shard makes no sense, and --threads is one point per rank.
    out=$("${mpirun[@]}" -n 2 "$bin" sweep "$tmp/tiny.toml" --out "$tmp/mpi2" --shard 1/2 2>&1)
    grep -q 'invalid --shard 1/2 under mpirun' <<<"$out" && echo "ok   mpi_shard_refused" || fail "mpi --shard: $out"
    # A job killed in the middle (mpirun ends every rank) resumes to the same table.
    "${mpirun[@]}" -n 3 "$bin" sweep "$tmp/slow.toml" --out "$tmp/mpi_killed" --quiet >/dev/null 2>&1 &
    kill_after_first_point $! "$tmp/mpi_killed" TERM
    [ -e "$tmp/mpi_killed/results.csv" ] && fail "mpi_resume: the job finished before it was killed (make points slower)"
    out=$("${mpirun[@]}" -n 3 "$bin" sweep "$tmp/slow.toml" --out "$tmp/mpi_killed" --quiet 2>&1) || fail "mpi resume: $out"
    grep -qE '3 ranks: 12 points \([0-9]+ run now, [1-9][0-9]* reused' <<<"$out" || fail "mpi_resume: $out"
    cmp -s "$tmp/slow_threaded/results.csv" "$tmp/mpi_killed/results.csv" && echo "ok   mpi_resume" ||
        fail "mpi_resume: results.csv differs"
    no_leftovers mpi_resume "$tmp/mpi_killed"
    # A run in time slabs: the ranks share the slabs; rank 0 alone prints one JSON object, the same as one process's
    # (wall times aside), and writes the directory; without slabs mpirun run is refused.
    slabs=(run --quiet --json --set run.steady_state_grains=1500 --set powder.radius_um=45 --set run.slab_grains=300)
    strip() { sed 's/"wall_seconds":[^,]*,//; s/"grain_steps_per_second":[^,]*,//'; }
    "$bin" "${slabs[@]}" --threads 1 | strip >"$tmp/slabs1.json"
    "${mpirun[@]}" -n 3 "$bin" "${slabs[@]}" --out "$tmp/mpi_slabs" >"$tmp/slabs_mpi.out" 2>"$tmp/slabs_mpi.err" ||
        fail "mpirun run slabs: $(cat "$tmp/slabs_mpi.err")"
    strip <"$tmp/slabs_mpi.out" >"$tmp/slabs_mpi.json"
    [ "$(wc -l <"$tmp/slabs_mpi.out")" = 1 ] && cmp -s "$tmp/slabs1.json" "$tmp/slabs_mpi.json" &&
        [ -f "$tmp/mpi_slabs/summary.json" ] && [ ! -e "$tmp/mpi_slabs/slabs" ] && echo "ok   mpi_slabs" ||
        fail "mpi_slabs: not one object, or not the one process's summary"
    out=$("${mpirun[@]}" -n 2 "$bin" run --quiet --set powder.grains=100 2>&1)
    grep -q 'under mpirun needs run.slab_grains > 0' <<<"$out" && echo "ok   mpi_run_needs_slabs" ||
        fail "mpi run without slabs: $out"
fi
[ "$fails" = 0 ] && echo "distributed ($mode): all passed" || echo "distributed ($mode): $fails failed"
[ "$fails" = 0 ]

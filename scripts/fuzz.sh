#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang 14, ASan + UBSan: the dev preset's build-dev/)
# and runs each for SECONDS (default 30) from the seed corpus in
# tests/fuzz/corpus/. Prints executions and findings per harness; exit 1 if
# any harness found something (its input is kept in build-dev/findings/).
#   bash scripts/fuzz.sh 30                    # the CI smoke
#   bash scripts/fuzz.sh 3600 inflow_engine    # a longer local run of one harness
# The mutations follow a fixed seed, DEDSTREAM_FUZZ_SEED (default 1), so that CI explores the same inputs each
# run (a 1 s smoke once met a VTK crash by chance, and failed where the same commit had passed); 0 draws a new
# seed each run, as libFuzzer does by default: for the longer runs that look for new findings.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(case_file sweep_file inflow_csv inflow_engine field_file)
cmake --preset dev >/dev/null
# The CLI too: with the test suite (built first by CI), the clang 14 -Werror build of all of dedstream.
cmake --build --preset dev -j"$(nproc)" --target "${harnesses[@]/#/fuzz_}" dedstream
found=0
for h in "${harnesses[@]}"; do
    corpus=build-dev/corpus/$h findings=build-dev/findings/$h
    mkdir -p "$corpus" "$findings"
    cp -n tests/fuzz/corpus/"$h"/* "$corpus"/ 2>/dev/null || true
    dict=()
    [[ $h == case_file || $h == sweep_file ]] && dict=(-dict=tests/fuzz/toml.dict)
    log=build-dev/$h.log
    status=0
    build-dev/tests/fuzz/fuzz_"$h" "$corpus" "${dict[@]}" -seed="${DEDSTREAM_FUZZ_SEED:-1}" \
        -max_total_time="$seconds" -max_len=4096 -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings"/ >"$log" 2>&1 || status=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    crashes=$(find "$findings" -type f | wc -l)
    echo "fuzz $h: ${execs:-0} executions in ${seconds} s, corpus $(ls "$corpus" | wc -l), findings $crashes (exit $status)"
    if [ "$status" != 0 ] || [ "$crashes" != 0 ]; then found=1; grep -m5 -E 'ERROR|finding|SUMMARY' "$log" || true; fi
done
exit $found

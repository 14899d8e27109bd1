#!/usr/bin/env bash
# The command line as a user meets it: exit codes, messages, outputs.
# Usage: cli_test.sh path/to/dedstream
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0; passes=0
check() {  # check NAME EXPECTED_RC PATTERN -- command...
    local name=$1 want=$2 pattern=$3; shift 4
    "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
    if [ "$rc" != "$want" ]; then
        echo "FAIL $name: exit $rc, wanted $want"; cat "$tmp/err"; fails=$((fails+1)); return
    fi
    if [ -n "$pattern" ] && ! grep -q -E -- "$pattern" "$tmp/out" "$tmp/err"; then
        echo "FAIL $name: output lacks /$pattern/"; cat "$tmp/out" "$tmp/err"; fails=$((fails+1)); return
    fi
    passes=$((passes+1))
}
py=/usr/bin/python3

check unknown_key 2 'unknown key powder.radius ' -- "$bin" run --set powder.radius=3
check wrong_type 2 'invalid value for nozzle.outlets: 4.5' -- "$bin" run --set nozzle.outlets=4.5
check out_of_range 2 'invalid value for powder.radius_um: -5 \(allowed' -- "$bin" run --set powder.radius_um=-5
check nan 2 'powder.radius_um: nan' -- "$bin" run --set powder.radius_um=nan
check bad_set 2 'KEY=VALUE' -- "$bin" run --set powder.radius_um
check missing_file 2 'no such file' -- "$bin" run "$tmp/nope.toml"
printf '[powder]\nradius_um = 15\ngrains = = 3\n' >"$tmp/bad.toml"
check malformed 2 'bad.toml:3' -- "$bin" run "$tmp/bad.toml"
check bad_option 2 '' -- "$bin" run --frobnicate
printf '[powder]\nradius_um = 25\n' >"$tmp/r25.toml"
printf 'x' >"$tmp/a_file"  # a regular file: no directory can be made below it
check collide_bad_b 2 'invalid value for --impact-parameter: 1.5' -- "$bin" collide --impact-parameter 1.5
check collide_bad_material 2 'powder.friction_coefficient' -- "$bin" collide --set powder.friction_coefficient=-1
# Values collide's help allowed that ended in "contact did not end" / "never touched" (exit 1), and --set
# keys it ignored.
check collide_fast 2 'invalid value for --relative-speed: 10000000000 \(allowed' -- "$bin" collide --relative-speed 1e10
check collide_slow 2 'invalid value for --relative-speed: 1e-300' -- "$bin" collide --relative-speed 1e-300
check collide_big 2 'invalid value for --radius-um: 1e\+300' -- "$bin" collide --radius-um 1e300
check collide_small 2 'invalid value for --radius2-um: 1e-300' -- "$bin" collide --radius2-um 1e-300
check collide_graze 2 'invalid value for --impact-parameter: 0.999999999999' -- "$bin" collide --impact-parameter 0.999999999999
check collide_tiny_f 2 'invalid value for --timestep-factor: 1e-09' -- "$bin" collide --timestep-factor 1e-9
check collide_soft 2 'head-on overlap V sqrt\(m\*/K_N\) would be' -- "$bin" collide --relative-speed 900 --set powder.youngs_modulus_gpa=1
check collide_set_key 2 'invalid --set run.seed for collide: only the material' -- "$bin" collide --set run.seed=3
check collide_set_radius 2 'invalid --set powder.radius_um for collide' -- "$bin" collide --set powder.radius_um=30
check collide_short_graze 2 'the graze would last .* less than one step' -- "$bin" collide --radius-um 0.5 --relative-speed 100 --impact-parameter 0.99999
check collide_light_material 0 'deflection' -- "$bin" collide --set powder.density_kg_m3=100 --set powder.youngs_modulus_gpa=1200
check collide_hertz 0 'hertz_normal_coefficient' -- "$bin" collide --json --set contact.model=hertz_mindlin --set contact.restitution=0.8
check collide_bad_model 2 'invalid value for contact.model: "hooke" \(allowed: one of "cundall_strack", "hertz_mindlin"' -- "$bin" collide --set contact.model=hooke
check collide_bad_e 2 'invalid value for contact.restitution: 0 \(allowed: a number, 0.05 <= value <= 1' -- "$bin" collide --set contact.restitution=0
check collide_es_linear 2 'invalid combination of contact.model = "cundall_strack" \(default\) and contact.shear_restitution' -- "$bin" collide --set contact.shear_restitution=0.5
check material_preset 0 'collided fraction' -- "$bin" run --quiet --set powder.material=ti6al4v --set powder.grains=40
check collide_corner 0 'deflection in the centre-of-mass frame' -- "$bin" collide --radius-um 0.5 --radius2-um 5000 --relative-speed 0.001 --impact-parameter 0.99999 --timestep-factor 0.001

# A bad case must leave no output directory that looks complete.
check no_partial 2 '' -- "$bin" run --out "$tmp/bad_run" --set powder.grains=0
[ -e "$tmp/bad_run/summary.json" ] && { echo "FAIL no_partial: summary.json written"; fails=$((fails+1)); }

# --json: exactly one JSON object on stdout with the interface's keys.
"$bin" run --json --quiet --set powder.grains=60 --set domain.standoffs_mm=[13,16.5,20] >"$tmp/run.json" 2>"$tmp/err"
if $py - "$tmp/run.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k in ["grains", "seed", "engine", "collided_fraction", "contacts", "mean_rebound_deg",
          "simulated_seconds", "wall_seconds"]:
    assert k in d, k
assert set(d["collided_fraction"]) == {"13", "16.5", "20"}, d["collided_fraction"]
assert d["grains"] == 60 and d["engine"] == "fast"
PY
then passes=$((passes+1)); else echo "FAIL run_json"; cat "$tmp/run.json"; fails=$((fails+1)); fi

# --out: summary.json, contacts.csv (with a header), case.toml that reads back.
"$bin" run --quiet --out "$tmp/run" --write-inflow --set powder.grains=60 >/dev/null 2>&1
for f in summary.json contacts.csv case.toml inflow.csv; do
    [ -s "$tmp/run/$f" ] || { echo "FAIL out: $f missing"; fails=$((fails+1)); }
done
head -1 "$tmp/run/contacts.csv" | grep -q '^grain_i,grain_j,onset_time_s,x_m,y_m,z_m' && passes=$((passes+1)) ||
    { echo "FAIL contacts header"; fails=$((fails+1)); }
[ "$(wc -l <"$tmp/run/inflow.csv")" = 61 ] && passes=$((passes+1)) || { echo "FAIL inflow rows"; fails=$((fails+1)); }
check case_reads_back 0 'collided fraction' -- "$bin" run --quiet "$tmp/run/case.toml"
# Replaying the recorded inflow gives the same run.
"$bin" run --quiet --json --set powder.grains=60 >"$tmp/a.json" 2>/dev/null
"$bin" run --quiet --json --inflow "$tmp/run/inflow.csv" >"$tmp/b.json" 2>/dev/null
if $py - "$tmp/a.json" "$tmp/b.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["collided_fraction"] == b["collided_fraction"] and a["contacts"] == b["contacts"], (a, b)
assert b["grains"] == 60
PY
then passes=$((passes+1)); else echo "FAIL inflow replay"; fails=$((fails+1)); fi
printf 'grain,time_s,outlet,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,radius_m\n0,0,0,0,0,0,0,0,9,abc\n' >"$tmp/bad_inflow.csv"
check inflow_bad 2 "bad_inflow.csv:2: invalid radius_m 'abc'" -- "$bin" run --inflow "$tmp/bad_inflow.csv"
# A recorded inflow replayed with another grain size is refused (monodisperse model).
check inflow_radius 2 "inflow.csv:2: radius_m 1.5e-05 differs from the case's powder.radius_um = 25" -- \
    "$bin" run --inflow "$tmp/run/inflow.csv" --set powder.radius_um=25

check human 0 'collided fraction within +13 mm' -- "$bin" run --quiet --set powder.grains=40
check run_says_what_it_wrote 0 'wrote .*/said: summary.json, case.toml, contacts.csv \([0-9]+ contacts\)' -- \
    "$bin" run --quiet --set powder.grains=40 --out "$tmp/said"
check run_out_empty 2 'invalid value for --out: ""' -- "$bin" run --quiet --set powder.grains=40 --out ""
check run_out_unwritable 2 'cannot write into --out .*a_file/sub' -- "$bin" run --set powder.grains=40 --out "$tmp/a_file/sub"

# The command line itself.
check version 0 '^dedstream [0-9]+\.[0-9]+\.[0-9]+$' -- "$bin" --version
check version_fields 0 '^gas fields: CSV' -- "$bin" --version
check version_plugins 0 '^plugins: (none \(built without VTK and MPI\)|(vtk|mpi) )' -- "$bin" --version
check help 0 'Subcommands:' -- "$bin" help
check help_command 0 'Usage: dedstream sweep' -- "$bin" help sweep
check help_unknown 2 "unknown command 'frob'" -- "$bin" help frob
check unknown_command 2 "unknown command 'frobnicate' \(commands: run, collide" -- "$bin" frobnicate
check set_then_case 0 'grains of r = 25 um' -- "$bin" run --quiet --set powder.grains=40 "$tmp/r25.toml"
check set_two_lines 2 'invalid --set run.seed: the value spans several lines' -- "$bin" run --set $'run.seed=7\nfoo = 2'
check float_for_integer 2 'powder.grains: 1000.0, a floating-point number' -- "$bin" run --set powder.grains=1e3
check friction_limit 2 'powder.friction_coefficient: 1000000.0 \(allowed: a number, 0 <= value <= 10' -- "$bin" run --set powder.friction_coefficient=1e6
check case_is_directory 2 'it is a directory' -- "$bin" run "$tmp"
check case_is_dev_null 2 'not a regular file' -- "$bin" run /dev/null
mkfifo "$tmp/fifo"
check case_is_fifo 2 'not a regular file' -- "$bin" run "$tmp/fifo"
check huge_string 2 '\(60000 characters\)' -- "$bin" run --set powder.material="$(printf 'x%.0s' $(seq 60000))"
check reproduce_interval 2 'invalid value for --sample-interval-us: 0 \(allowed: a number of microseconds' -- "$bin" reproduce --sample-interval-us 0
check reproduce_grains 2 'invalid value for --grains: 1e3' -- "$bin" reproduce --grains 1e3

# Progress: a line into a log file (stderr is not a terminal) from the first second.
check progress_log 0 'wall [0-9.]+ s' -- "$bin" run --set powder.grains=600 --set run.engine=reference
if command -v script >/dev/null; then  # on a terminal the bar ends its line before the summary
    script -qc "'$bin' run --set powder.grains=600 --set run.engine=reference" /dev/null >"$tmp/tty.txt" 2>&1
    if grep -q $'\r\[' "$tmp/tty.txt" && grep -a -B1 '^dedstream run: reference' "$tmp/tty.txt" | head -1 | grep -q 'eta'; then
        passes=$((passes+1)); else echo "FAIL progress_tty"; cat -A "$tmp/tty.txt" | head; fails=$((fails+1)); fi
fi
check collide_json 0 '"com_deflection_deg"' -- "$bin" collide --json --impact-parameter 0.5
check keys 0 'powder.radius_um' -- "$bin" keys

# sweep: a tiny grid, then the same command again reuses every point.
cat >"$tmp/s.toml" <<'TOML'
[grid]
"powder.radius_um" = [15, 45]
"process.deposition_rate_g_min" = [20, 50]
[set]
"powder.grains" = 40
TOML
check sweep 0 '4 points \(4 run now, 0 reused\)' -- "$bin" sweep "$tmp/s.toml" --out "$tmp/sweep" --quiet
check sweep_resume 0 '4 points \(0 run now, 4 reused\)' -- "$bin" sweep "$tmp/s.toml" --out "$tmp/sweep" --quiet
[ "$(wc -l <"$tmp/sweep/results.csv")" = 5 ] && passes=$((passes+1)) || { echo "FAIL sweep rows"; fails=$((fails+1)); }
check sweep_bad_key 2 'unknown key powder.size' -- "$bin" sweep "$tmp/s.toml" --out "$tmp/sweep2" --set powder.size=3
# Empty and repeated option values (an unset shell variable) ran as if the option were absent.
check sweep_empty_shard 2 'invalid value for \-\-shard:  \(allowed: K/N' -- "$bin" sweep "$tmp/s.toml" --out "$tmp/sweep3" --shard ''
check reproduce_empty_studies 2 'invalid value for \-\-studies: empty' -- "$bin" reproduce --out "$tmp/rep0" --studies ''
check reproduce_twice 2 '4 is listed twice' -- "$bin" reproduce --out "$tmp/rep0" --figures 4,4
check reproduce_nothing 2 'invalid values for --figures and --studies: none and none \(allowed: at least one figure or study\)' -- \
    "$bin" reproduce --out "$tmp/rep0" --figures none --studies none
# --output adds an output (as observe.outputs); an unknown one is refused naming the key.
check run_output 0 '' -- "$bin" run --quiet --out "$tmp/dens" --output density --set powder.grains=60
[ -s "$tmp/dens/samples.csv" ] && [ -s "$tmp/dens/contacts.csv" ] && grep -q 'outputs = \["contacts", "density"\]' "$tmp/dens/case.toml" &&
    passes=$((passes+1)) || { echo "FAIL run --output density"; fails=$((fails+1)); }
check run_output_unknown 2 'invalid value for observe.outputs' -- "$bin" run --quiet --out "$tmp/dens2" --output frames
# Outputs without --out were computed and silently dropped; a NaN second radius ran as "as grain 1".
check run_output_no_out 2 '\-\-vtk needs \-\-out DIR' -- "$bin" run --quiet --vtk --set powder.grains=60
check run_inflow_no_out 2 '\-\-write-inflow needs \-\-out DIR' -- "$bin" run --quiet --write-inflow --set powder.grains=60
check collide_nan_radius 2 'invalid value for \-\-radius2-um: nan \(allowed: 0.5 <= r <= 5000 um\)' -- "$bin" collide --radius2-um nan

# Sweep grids that were accepted and then raced, duplicated rows or failed after every point.
printf '[grid]\n"powder.radius_um" = [15, 15]\n' >"$tmp/dup.toml"
check sweep_duplicate 2 'powder.radius_um: 15 is listed twice' -- "$bin" sweep "$tmp/dup.toml" --out "$tmp/dup" --quiet
printf '[grid]\n"powder.radius_um" = [15]\n[grid.powder]\nradius_um = [25]\n' >"$tmp/twice.toml"
check sweep_two_ways 2 'grid key powder.radius_um is given twice' -- "$bin" sweep "$tmp/twice.toml" --out "$tmp/twice" --quiet
printf '[grid]\n"domain.standoffs_mm" = [[13], [20]]\n' >"$tmp/so.toml"
check sweep_standoffs 2 'invalid grid key domain.standoffs_mm' -- "$bin" sweep "$tmp/so.toml" --out "$tmp/so" --quiet
[ -e "$tmp/so/points" ] && { echo "FAIL sweep_standoffs: ran before refusing"; fails=$((fails+1)); }
check sweep_set_grid_key 2 'invalid --set powder.radius_um=35: powder.radius_um is a grid key' -- \
    "$bin" sweep "$tmp/s.toml" --out "$tmp/sweep3" --set powder.radius_um=35
check sweep_threads 2 'invalid value for --threads: -1 \(allowed: an integer from 0 to 1024' -- "$bin" sweep "$tmp/s.toml" --threads -1
check sweep_threads_text 2 'invalid value for --threads: abc' -- "$bin" sweep "$tmp/s.toml" --threads abc
python3 -c 'print("[grid]"); [print(f"\"{k}\" = [" + ", ".join(str(i + 1) for i in range(1000)) + "]") for k in ("run.seed", "powder.grains", "process.dispersion")]' >"$tmp/huge.toml"
check sweep_huge 2 'more than 100000 points' -- "$bin" sweep "$tmp/huge.toml" --out "$tmp/huge"
check sweep_unwritable 2 'cannot write into --out' -- "$bin" sweep "$tmp/s.toml" --out "$tmp/a_file/sub" --quiet
check sweep_out_empty 2 'invalid value for --out: ""' -- "$bin" sweep "$tmp/s.toml" --out "" --quiet

# Three processes on one --out share the points: none fails, none is lost, each point runs once.
cat >"$tmp/shared.toml" <<'TOML'
[grid]
"powder.radius_um" = [15, 25, 35, 45]
"process.deposition_rate_g_min" = [20, 35, 50]
[set]
"powder.grains" = 300
TOML
for k in 1 2 3; do
    "$bin" sweep "$tmp/shared.toml" --out "$tmp/shared" --threads 1 --quiet >"$tmp/shared.$k.out" 2>&1 &
done
shared_fail=0
for job in $(jobs -p); do wait "$job" || shared_fail=1; done
run_now=$(sed -n 's/.*(\([0-9]*\) run now.*/\1/p' "$tmp"/shared.*.out | awk '{s += $1} END {print s + 0}')
if [ "$shared_fail" = 0 ] && [ "$(wc -l <"$tmp/shared/results.csv")" = 13 ] && [ "$run_now" = 12 ] &&
    [ -z "$(ls "$tmp/shared/points" | grep -v '\.json$')" ]; then passes=$((passes+1)); else
    echo "FAIL shared_out: rc $shared_fail, $run_now run, $(ls "$tmp/shared/points" | grep -vc '\.json$') leftovers"
    cat "$tmp"/shared.*.out; fails=$((fails+1)); fi

check reproduce_fixed_key 2 'invalid --set powder.radius_um=25 for reproduce: powder.radius_um is fixed by the campaign fig4' -- \
    "$bin" reproduce --set powder.radius_um=25 --figures 4 --out "$tmp/r_fixed"
[ -e "$tmp/r_fixed/fig4" ] && { echo "FAIL reproduce_fixed_key: ran"; fails=$((fails+1)); }
check reproduce_bad_figures 2 'invalid value for --figures: 4,9' -- "$bin" reproduce --figures 4,9 --out "$tmp/r0"

# reproduce on a tiny campaign: data, figures and the report's closing line.
check reproduce 0 'report.md' -- env MPLBACKEND=Agg "$bin" reproduce --grains 30 --figures 4,8 --studies none --out "$tmp/repro" --quiet
# --quiet silences the figure package too.
grep -q 'dedstream.figures' "$tmp/err" && { echo "FAIL reproduce --quiet: the plotter printed"; cat "$tmp/err"; fails=$((fails+1)); }
for f in fig4.png fig4.pdf fig4.csv fig8.png fig8.csv report.md fig4/results.csv fig7_8/medium/samples.csv meta.json \
         fig4/campaign.json fig7_8/campaign.json fig8_convergence/campaign.json; do
    [ -s "$tmp/repro/$f" ] || { echo "FAIL reproduce: $f missing"; fails=$((fails+1)); }
done
grep -q -E '^[0-9]+ of [0-9]+ values within tolerance$' "$tmp/repro/report.md" && passes=$((passes+1)) ||
    { echo "FAIL report closing line"; fails=$((fails+1)); }

# The laser study (not in the default list): its 30 points, figure, table and report section.
check reproduce_laser 0 'report.md' -- env MPLBACKEND=Agg "$bin" reproduce --grains 30 --figures 8 --studies laser \
    --out "$tmp/repro_laser" --quiet
for f in laser.png laser/laser_table.csv laser/campaign.json; do
    [ -s "$tmp/repro_laser/$f" ] || { echo "FAIL reproduce_laser: $f missing"; fails=$((fails+1)); }
done
[ "$(grep -c 'contacts_o' "$tmp/repro_laser/laser/campaign.json")" -ge 30 ] && passes=$((passes+1)) ||
    { echo "FAIL reproduce_laser: campaign.json lacks the 30 points' variants"; fails=$((fails+1)); }
grep -q '^## The laser in the powder stream (laser/)' "$tmp/repro_laser/report.md" && passes=$((passes+1)) ||
    { echo "FAIL reproduce_laser: no report section"; fails=$((fails+1)); }

# plot: the figures of a run; what a run cannot give is refused (exit 2), never drawn empty.
"$bin" run --quiet --out "$tmp/wp" --output crossings --set powder.grains=300 --set observe.collision_effect=true \
    >/dev/null 2>&1
"$bin" run --quiet --out "$tmp/wp_off" --output crossings --set powder.grains=300 --set contact.enabled=false \
    >/dev/null 2>&1
check plot 0 '' -- env MPLBACKEND=Agg "$bin" plot "$tmp/wp" "$tmp/wp_off" --out "$tmp/wp_plots" --quiet
for f in flux_maps profiles caustic contact_map rebound; do
    [ -s "$tmp/wp_plots/$f.png" ] && [ -s "$tmp/wp_plots/$f.svg" ] || { echo "FAIL plot: $f missing"; fails=$((fails+1)); }
done
check plot_no_crossings 2 'no crossings.csv.*--output crossings' -- env MPLBACKEND=Agg "$bin" plot "$tmp/run" --out "$tmp/run_plots"
printf '#!/bin/sh\necho "args: $*; PYTHONPATH=$PYTHONPATH"\nexit 3\n' >"$tmp/fake_python" && chmod +x "$tmp/fake_python"
check plot_passes_status 3 'args: -m dedstream.figures.run .*/wp --out .*/o; PYTHONPATH=/.*python' -- \
    env DEDSTREAM_PYTHON="$tmp/fake_python" "$bin" plot "$tmp/wp" --out "$tmp/o"
check plot_not_a_run 2 'no summary.json' -- "$bin" plot "$tmp"
touch "$tmp/a_file"
check plot_out_is_a_file 2 'invalid value for \-\-out: .*a_file \(cannot make a directory there' -- "$bin" plot "$tmp/wp" --out "$tmp/a_file"
check plot_no_dir 2 'not a directory' -- "$bin" plot "$tmp/nope"

# --vtk: the ParaView directory, said in the run's report; a frame interval too fine for the run refused first.
check vtk 0 'vtk/ \(for ParaView' -- "$bin" run --quiet --out "$tmp/vtk" --vtk --set powder.grains=100
[ -s "$tmp/vtk/vtk/grains.pvd" ] && [ -s "$tmp/vtk/vtk/grains_0049.vtp" ] && [ -s "$tmp/vtk/vtk/contacts.vtp" ] ||
    { echo "FAIL vtk: files missing"; fails=$((fails+1)); }
check vtk_frames 2 'invalid value for observe.frame_interval_us: 0.01 \(allowed: at most 10000 frames' -- \
    "$bin" run --out "$tmp/vtk2" --vtk --set observe.frame_interval_us=0.01

# Size distributions and the annular nozzle: per-class lines, a polydisperse inflow replayed, radii checked.
lognormal=(--set 'powder.size_distribution="lognormal"' --set powder.grains=200)
check poly_classes 0 'class 13.6-20 um: [0-9]+ grains .*collided within 13 mm' -- "$bin" run --quiet "${lognormal[@]}" \
    --out "$tmp/poly" --output inflow
check poly_replay 0 'collided fraction within +13 mm' -- "$bin" run --quiet "${lognormal[@]}" --inflow "$tmp/poly/inflow.csv"
check poly_radius 2 'inflow.csv:[0-9]+: radius_m .* outside the powder.s size range' -- "$bin" run --quiet "${lognormal[@]}" \
    --set powder.d_min_um=31 --inflow "$tmp/poly/inflow.csv"
# (the annular gap's channels are parallel: its edges cross the axis at r / tan(theta), no single focus)
check annular 0 'annular_example \(annular gap 4 to 5 mm at 19.25 deg, its channels crossing the axis from 11.45 to 14.32 mm\)' -- "$bin" run --quiet --set 'nozzle.preset="annular_example"' \
    --set powder.grains=100
check psd_missing 2 'powder.psd_file' -- "$bin" run --set 'powder.psd_file="'"$tmp"'/none.csv"'

# --threads for a run's loops over grains: checked before any work; results independent of it (gas drag: the walk).
check run_threads 2 'invalid value for --threads: 2000 \(allowed: an integer from 0 to 1024' -- "$bin" run --threads 2000
check run_threads_text 2 'invalid value for --threads: two' -- "$bin" run --threads two
jets=(--quiet --json --set 'gas.model="jets"' --set powder.grains=300)
"$bin" run "${jets[@]}" --threads 1 | sed 's/"wall_seconds":[^,]*,//; s/"grain_steps_per_second":[^,]*,//' >"$tmp/t1.json"
"$bin" run "${jets[@]}" --threads 2 | sed 's/"wall_seconds":[^,]*,//; s/"grain_steps_per_second":[^,]*,//' >"$tmp/t2.json"
if [ -s "$tmp/t1.json" ] && cmp -s "$tmp/t1.json" "$tmp/t2.json"; then passes=$((passes+1)); else
    echo "FAIL run_threads_same: --threads 1 and 2 differ"; fails=$((fails+1)); fi

# Two runs into one --out at once: one writes it, the other is refused naming the first (they mixed files:
# summary.json of one beside case.toml of the other).
for seed in 1 2; do
    "$bin" run --quiet --set powder.grains=20000 --set run.seed=$seed --out "$tmp/both" >"$tmp/both$seed.out" 2>&1 &
    eval "pid$seed=\$!"
done
wait "$pid1"; rc1=$?
wait "$pid2"; rc2=$?
winner=$([ "$rc1" = 0 ] && echo 1 || echo 2)
loser=$((3 - winner))
if [ "$(echo $rc1 $rc2 | tr ' ' '\n' | sort | tr '\n' ' ')" = "0 2 " ] &&
    grep -q 'run pid [0-9]* on .* is writing into it' "$tmp/both$loser.out" &&
    grep -q "^seed = $winner\$" "$tmp/both/case.toml" && grep -q "\"seed\": $winner," "$tmp/both/summary.json" &&
    [ ! -e "$tmp/both/.dedstream-run.lock" ]; then
    passes=$((passes+1))
else
    echo "FAIL concurrent_out: exits $rc1 and $rc2"; cat "$tmp/both1.out" "$tmp/both2.out"; fails=$((fails+1))
fi

# Ctrl-C of run --out (SIGINT at its default, as from a terminal: job control on): exit 130, said, and the
# directories the run made removed; an existing directory keeps what it held.
interrupted() {  # interrupted DIR: rc of a run into DIR sent SIGINT after 0.5 s, its stderr in $tmp/int.err
    (set -m; "$bin" run --quiet --set powder.grains=50000 --out "$1" 2>"$tmp/int.err" & p=$!; sleep 0.5; kill -INT $p;
     wait $p)
}
interrupted "$tmp/int/new/run"; rc=$?
if [ "$rc" = 130 ] && grep -q '^dedstream: interrupted: nothing written$' "$tmp/int.err" && [ ! -e "$tmp/int" ]; then
    passes=$((passes+1))
else
    echo "FAIL run_interrupted: exit $rc"; cat "$tmp/int.err"; ls -R "$tmp/int" 2>&1 | head; fails=$((fails+1))
fi
mkdir -p "$tmp/kept" && echo x >"$tmp/kept/notes.txt"
interrupted "$tmp/kept"; rc=$?
if [ "$rc" = 130 ] && [ "$(ls -A "$tmp/kept")" = notes.txt ]; then passes=$((passes+1)); else
    echo "FAIL run_interrupted_existing: exit $rc, left $(ls -A "$tmp/kept" | tr '\n' ' ')"; fails=$((fails+1)); fi

# A full disk says so (a 64 kB tmpfs in a mount namespace of its own, where the system allows one: root).
if unshare -m true 2>/dev/null; then
    check full_disk 1 'failed writing .*contacts.csv.partial.[0-9]+.[0-9]+: No space left on device' -- \
        unshare -m bash -c 'mkdir -p "$1" && mount -t tmpfs -o size=64k tmpfs "$1" && exec "$2" run --quiet --out "$1/run"' \
        full "$tmp/full" "$bin"
fi

# Hostile gas fields (issue 28): refused with the file named, never a crash or std::bad_alloc.
field=(--quiet --set 'gas.model="field"' --set powder.grains=20)
{ echo 'x,y,z,ux,uy,uz'; for z in 0 1; do for y in 0 1; do for x in -1e308 1e308; do echo "$x,$y,$z,0,0,1"; done; done; done; } \
    >"$tmp/huge.csv"
check field_huge_coordinates 2 'huge.csv", line 2, column 1: x = -1e\+308 is 1e\+308 m from' -- \
    "$bin" run "${field[@]}" --set "gas.field_file=\"$tmp/huge.csv\""
sed 's/^1e308,1,1,0,0,1$/1e308,1,1,0,0,1junk/' "$tmp/huge.csv" | sed 's/e308/e-3/g' >"$tmp/junk.csv"
check field_trailing_text 2 'junk.csv", line 9, column [0-9]+: .* has text after the sixth number' -- \
    "$bin" run "${field[@]}" --set "gas.field_file=\"$tmp/junk.csv\""
sed 's/e308/e-3/g' "$tmp/huge.csv" | gzip -c | head -c 40 >"$tmp/cut.csv.gz"
check field_truncated_gzip 2 'cut.csv.gz": a truncated gzip' -- "$bin" run "${field[@]}" --set "gas.field_file=\"$tmp/cut.csv.gz\""
printf 'x,y,\033[31mz,ux,uy,uz\n' >"$tmp/esc.csv"
check field_escaped 2 'header "x,y,\\x1b\[31mz,ux,uy,uz"' -- "$bin" run "${field[@]}" --set "gas.field_file=\"$tmp/esc.csv\""
if grep -q $'\033' "$tmp/err"; then echo "FAIL field_escaped: a raw ESC on stderr"; fails=$((fails+1)); fi
if "$bin" --version | grep -q 'VTK 9'; then
    vti() {  # vti EXTENT TYPE: a 2 x 2 x 2 image
        printf '<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0"><ImageData WholeExtent="%s" Origin="0 0 0" Spacing="1 1 1"><Piece Extent="%s"><PointData><DataArray type="%s" Name="U" NumberOfComponents="3" format="ascii">0 0 1 0 0 1</DataArray></PointData></Piece></ImageData></VTKFile>\n' "$1" "$1" "$2"
    }
    vti '0 9999 0 9999 0 999' Float64 >"$tmp/huge.vti"
    check field_huge_extent 2 'huge.vti": it declares 1e\+11 points .* GB to read \(allowed: at most' -- \
        "$bin" run "${field[@]}" --set "gas.field_file=\"$tmp/huge.vti\""
    printf '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0"><UnstructuredGrid><Piece NumberOfPoints="8" NumberOfCells="1"><Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1</DataArray></Points><PointData><DataArray type="Float64" Name="U" NumberOfComponents="3" format="ascii">0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1</DataArray></PointData><Cells><DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3 4 5 6 99999</DataArray><DataArray type="Int64" Name="offsets" format="ascii">8</DataArray><DataArray type="UInt8" Name="types" format="ascii">12</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>\n' >"$tmp/ids.vtu"
    check field_point_id 2 'ids.vtu": cell 0 names point 99999' -- "$bin" run "${field[@]}" --set "gas.field_file=\"$tmp/ids.vtu\""
    vti '0 1 0 1 0 1' String >"$tmp/string.vti"
    check field_string_array 2 'string.vti": the array "U" has type "String"' -- \
        "$bin" run "${field[@]}" --set "gas.field_file=\"$tmp/string.vti\""
fi
# Time slabs: --threads 1 and 2 give one summary; with --out the slabs kept on the way are gone after the summary,
# and a run that finds some already kept (a killed run) reuses them to the same summary; what a slab run cannot do
# is refused with the key.
slabs=(--quiet --json --set run.steady_state_grains=1500 --set powder.radius_um=45 --set run.slab_grains=500)
strip() { sed 's/"wall_seconds":[^,]*,//; s/"grain_steps_per_second":[^,]*,//'; }
"$bin" run "${slabs[@]}" --threads 1 | strip >"$tmp/s1.json"
"$bin" run "${slabs[@]}" --threads 2 --out "$tmp/slabrun" | strip >"$tmp/s2.json"
if [ -s "$tmp/s1.json" ] && cmp -s "$tmp/s1.json" "$tmp/s2.json" && [ -f "$tmp/slabrun/summary.json" ] &&
    [ ! -e "$tmp/slabrun/slabs" ]; then passes=$((passes+1)); else
    echo "FAIL run_slabs_threads: --threads 1 and 2 differ, or DIR/slabs left"; fails=$((fails+1)); fi
check run_slabs_refused 2 'invalid combination of run.slab_grains = 500 and observe.collision_effect' -- \
    "$bin" run "${slabs[@]}" --set observe.collision_effect=true
check run_slabs_no_window 2 'run.slab_grains = 10: the batch of 100 grains has no steady-state window' -- \
    "$bin" run --quiet --set powder.grains=100 --set run.slab_grains=10

# Keys: a key without effect in the chosen mode draws one warning on stderr; --json's stdout stays one object.
"$bin" run --json --quiet --set powder.size_distribution=lognormal --set powder.radius_um=36 --set powder.grains=60 \
    >"$tmp/warn.json" 2>"$tmp/warn.err"
if $py -c 'import json,sys; json.load(open(sys.argv[1]))' "$tmp/warn.json" &&
    [ "$(grep -c 'warning: powder.radius_um = 36 has no effect' "$tmp/warn.err")" = 1 ]; then passes=$((passes+1)); else
    echo "FAIL ineffective_key_warning"; cat "$tmp/warn.json" "$tmp/warn.err"; fails=$((fails+1)); fi
check set_both_spellings 2 'powder.radius_um = 36 are both given' -- "$bin" run --set powder.radius_um=36 \
    --set powder.diameter_um=100
check keys_markdown 0 '^### `powder.radius_um`' -- "$bin" keys --markdown
check keys_json 0 '"name": "substrate.max_impacts"' -- "$bin" keys --json
check keys_both 2 'keys: --markdown and --json are both given' -- "$bin" keys --markdown --json

# Help texts name every output, contact law, gas model and nozzle kind the library has (from its own lists).
"$bin" run --help >"$tmp/help_run" 2>&1; "$bin" --help >"$tmp/help_main" 2>&1; "$bin" keys >"$tmp/help_keys" 2>&1
help_ok=1
for name in $("$bin" keys --json | $py -c 'import json,sys; print(" ".join(next(k["choices"] for k in json.load(sys.stdin) if k["name"]=="observe.outputs")))'); do
    grep -q -- "$name" "$tmp/help_run" || { echo "FAIL help_names: run --help lacks output $name"; help_ok=0; }
done
for key in contact.model gas.model nozzle.kind gas.drag powder.size_distribution; do
    for name in $("$bin" keys --json | $py -c 'import json,sys; print(" ".join(next(k["choices"] for k in json.load(sys.stdin) if k["name"]==sys.argv[1])))' "$key"); do
        grep -q -- "\"$name\"" "$tmp/help_keys" || { echo "FAIL help_names: keys lacks $key $name"; help_ok=0; }
    done
done
grep -q "annular" "$tmp/help_main" || { echo "FAIL help_names: --help calls dedstream a discrete nozzle's only"; help_ok=0; }
grep -q "follow the gas, which this model leaves out" "$tmp/help_keys" && { echo "FAIL help_names: stale radius text"; help_ok=0; }
if [ $help_ok = 1 ]; then passes=$((passes+1)); else fails=$((fails+1)); fi

# A focus beyond the domain is no waist (issue 28 item 17: it was reported as "waist at z = 20 mm"), also in --json.
check waist_outside_domain 0 'caustic: no waist inside the domain \(the smallest d86 is at its last plane, z = 8 mm' -- \
    "$bin" run --set powder.grains=300 --set domain.depth_mm=8 --set 'domain.standoffs_mm=[5]'
grep -q 'caustic: waist at' "$tmp/out" && { echo "FAIL waist_outside_domain: a waist reported"; fails=$((fails+1)); }
"$bin" run --json --quiet --set powder.grains=300 --set domain.depth_mm=8 --set 'domain.standoffs_mm=[5]' >"$tmp/waist.json"
if $py -c 'import json,sys; c=json.load(open(sys.argv[1]))["caustic"]; sys.exit(not (c["waist_outside_domain"] is True and c["waist_z_mm"] is None))' "$tmp/waist.json"; then
    passes=$((passes+1)); else echo "FAIL waist_outside_domain_json"; head -c 600 "$tmp/waist.json"; fails=$((fails+1)); fi

# plot: a sweep's measure by name against a swept key; runs with a work piece; several runs overlaid.
check plot_sweep 0 '' -- env MPLBACKEND=Agg "$bin" plot "$tmp/sweep" --y d86_mm@13 --x process.deposition_rate_g_min \
    --out "$tmp/sweep_plots" --quiet
for f in sweep_d86_mm_13mm.png sweep_d86_mm_13mm.svg sweep_d86_mm_13mm.csv; do
    [ -s "$tmp/sweep_plots/$f" ] || { echo "FAIL plot_sweep: $f missing"; fails=$((fails+1)); }
done
check plot_sweep_bad_y 2 'invalid value for --y: d87_mm@13 .*available: collided_fraction, .*d86_mm' -- \
    env MPLBACKEND=Agg "$bin" plot "$tmp/sweep" --y d87_mm@13
check plot_sweep_bad_x 2 'powder.material is not an axis of this sweep \(allowed: powder.radius_um' -- \
    env MPLBACKEND=Agg "$bin" plot "$tmp/sweep" --x powder.material
check plot_y_on_a_run 2 'allowed with a sweep directory only' -- env MPLBACKEND=Agg "$bin" plot "$tmp/wp" --y d86_mm@13
check plot_sweep_and_run 2 'a sweep directory is plotted alone' -- env MPLBACKEND=Agg "$bin" plot "$tmp/sweep" "$tmp/wp"
"$bin" run --quiet --out "$tmp/wall" --output crossings --output substrate --set powder.grains=300 \
    --set substrate.standoff_mm=13 --set gas.model=jets >/dev/null 2>&1
check plot_wall 0 'flux_maps: 1 run\(s\) x 1 plane\(s\)' -- env MPLBACKEND=Agg "$bin" plot "$tmp/wall" \
    --out "$tmp/wall_plots"
for f in substrate caustic contact_map rebound; do
    [ -s "$tmp/wall_plots/$f.png" ] || { echo "FAIL plot_wall: $f missing"; fails=$((fails+1)); }
done
check plot_three_runs 0 '' -- env MPLBACKEND=Agg "$bin" plot "$tmp/wp" "$tmp/wp_off" "$tmp/wall" --out "$tmp/three" --quiet
[ -s "$tmp/three/rebound.png" ] && [ -s "$tmp/three/substrate.png" ] && passes=$((passes+1)) ||
    { echo "FAIL plot_three_runs: rebound or substrate missing"; fails=$((fails+1)); }
# The camera's view: camera_side.csv and the picture run draws (camera_side.png), the widths in the
# summary and on the terminal, "none" (not nan) below a work piece, a pixel too fine for the domain refused.
check camera_run 0 'camera: width14 [0-9.]+ ± [0-9.]+ mm at 13 mm, [0-9.]+ ± [0-9.]+ mm at 20 mm' -- env MPLBACKEND=Agg "$bin" run --quiet \
    --out "$tmp/cam" --output camera --set powder.grains=300
[ "$(head -1 "$tmp/cam/camera_side.csv")" = "x_mm,z_mm,optical_depth" ] && [ -s "$tmp/cam/camera_side.png" ] &&
    grep -q 'wrote .*camera_side.csv, camera_side.png' "$tmp/out" && grep -q '"width14_mm": *{' "$tmp/cam/summary.json" &&
    grep -q '"width14_standard_error_mm": *{' "$tmp/cam/summary.json" &&
    passes=$((passes+1)) ||
    { echo "FAIL camera_run: camera_side.csv, camera_side.png, width14_mm or its errors missing"; fails=$((fails+1)); }
check camera_wall 0 'width14 [0-9.]+ ± [0-9.]+ mm at 13 mm, none \(no shadow\) at 20 mm' -- env MPLBACKEND=Agg "$bin" run \
    --quiet --output camera --out "$tmp/cam_wall" --set powder.grains=100 --set substrate.standoff_mm=13
check camera_pixel 2 'invalid value for observe.camera_pixel_mm: 0.002 .*at most 4e\+07 pixels' -- "$bin" run \
    --output camera --out "$tmp/cam_bad" --set observe.camera_pixel_mm=0.002
# With --json, stdout is the summary alone, the picture drawn all the same.
check camera_json 0 '' -- sh -c "MPLBACKEND=Agg '$bin' run --json --quiet --out '$tmp/cam_json' --output camera \
    --set powder.grains=40 | $py -c 'import json, sys; assert \"width14_mm\" in json.load(sys.stdin)[\"camera\"]' &&
    test -s '$tmp/cam_json/camera_side.png'"
check camera_no_python 0 'camera_side.png not drawn' -- env DEDSTREAM_PYTHON=/nonexistent "$bin" run --quiet \
    --out "$tmp/cam_nopy" --output camera --set powder.grains=40
[ -s "$tmp/cam_nopy/camera_side.csv" ] && passes=$((passes+1)) ||
    { echo "FAIL camera_no_python: no camera_side.csv"; fails=$((fails+1)); }

# calibrate: a measured file made by dedstream itself (dispersion 3 deg, seed 101), the dispersion fitted back
# from seed 1 (a dilute 500-grain stream: a second or two); refusals of files and --fit.
small_cal=(--set powder.grains=500 --set process.deposition_rate_g_min=2)
"$bin" run --quiet --json "${small_cal[@]}" --set process.dispersion=3 --set run.seed=101 \
    --set observe.melt_pool_diameters_mm=[1] >"$tmp/lab.json" 2>/dev/null
$py - "$tmp/lab.json" >"$tmp/lab.csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
w = s["work_plane"]
print("quantity,z_mm,melt_pool_mm,value,standard_error")
for z in ("13", "20"):
    print(f"d86_mm,{z},,{w[z]['d86_mm']},{w[z]['standard_error']['d86_mm']}")
print(f"catchment,13,1,{w['13']['catchment']['1']},{w['13']['standard_error']['catchment']['1']}")
PY
check calibrate 0 'process.dispersion = [23]\.[0-9]+ \+- ' -- "$bin" calibrate --measured "$tmp/lab.csv" \
    --fit process.dispersion=0:8 --out "$tmp/cal" "${small_cal[@]}"
grep -q -E 'calibrate: +[0-9]+ fit +chi2' "$tmp/err" && ! grep -q -E '^calibrate: ' "$tmp/out" ||
    { echo "FAIL calibrate_progress: no progress on stderr, or progress on stdout"; fails=$((fails+1)); }
check calibrate_quiet 0 'process.dispersion = [23]\.[0-9]+ \+- ' -- "$bin" calibrate --quiet --seeds 1 \
    --measured "$tmp/lab.csv" --fit process.dispersion=0:8 --out "$tmp/cal_quiet" "${small_cal[@]}"
[ -s "$tmp/err" ] && { echo "FAIL calibrate_quiet: stderr not empty"; cat "$tmp/err"; fails=$((fails+1)); }
grep -q '"second_seed": null' "$tmp/cal_quiet/calibration.json" ||
    { echo "FAIL calibrate_quiet: one seed, yet a second-seed check"; fails=$((fails+1)); }
$py -c "
import json, sys
c = json.load(open('$tmp/cal/calibration.json'))
f = c['fitted']['process.dispersion']
assert abs(f['value'] - 3) < 3 * f['standard_error'], f
assert c['dof'] == 2 and len(c['residuals']) == 3 and c['second_seed']['seed'] == 2, c
" && grep -q -E '^dispersion = [23]\.' "$tmp/cal/case.toml" && passes=$((passes+1)) ||
    { echo "FAIL calibrate_files: calibration.json or case.toml"; fails=$((fails+1)); }
# A case whose other key is off (inclination 17 deg, the lab's 19.25): the dispersion alone cannot match, said.
check calibrate_misfit 0 'chi2 per dof [0-9.e+]+: no values of the fitted keys reproduce these measurements' -- \
    "$bin" calibrate --quiet --seeds 1 --measured "$tmp/lab.csv" --fit process.dispersion=0:8 --out "$tmp/cal_misfit" \
    "${small_cal[@]}" --set nozzle.inclination_deg=17
check calibrate_fitted_case 0 'collided fraction' -- "$bin" run --quiet "$tmp/cal/case.toml"
printf 'quantity,z_mm,melt_pool_mm,value,standard_error\nd86_mm,13,,2.5,0.05\ncatchment,13,,0.3,0.01\n' >"$tmp/bad_lab.csv"
check calibrate_bad_file 2 'bad_lab.csv:3: column 3 \(melt_pool_mm\): .* \(allowed: a melt-pool diameter' -- \
    "$bin" calibrate --measured "$tmp/bad_lab.csv" --fit process.dispersion=0:8 --out "$tmp/cal_bad"
check calibrate_unknown_key 2 'invalid --fit process.dispersal=0:8: unknown key' -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit process.dispersal=0:8 --out "$tmp/cal_bad"
check calibrate_text_key 2 'invalid --fit run.engine=0:1: run.engine is choice' -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit run.engine=0:1 --out "$tmp/cal_bad"
check calibrate_out_of_range 2 "90 lies outside process.dispersion's range \(allowed: LO and HI with 0 <= value < 90\)" -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit process.dispersion=0:90 --out "$tmp/cal_bad"
check calibrate_reversed_bounds 2 "invalid --fit process.dispersion=6:2: bounds '6:2' \\(allowed: LO:HI, two numbers in degrees with LO < HI\\)" -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit process.dispersion=6:2 --out "$tmp/cal_bad"
check calibrate_equal_bounds 2 "bounds '3:3' \\(allowed: LO:HI" -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit process.dispersion=3:3 --out "$tmp/cal_bad"
check calibrate_word_bound 2 "bounds '0:wide' \\(allowed: LO:HI, two numbers" -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit process.dispersion=0:wide --out "$tmp/cal_bad"
check calibrate_integer_key 2 'invalid --fit powder.grains=100:900: powder.grains is integer \(allowed: a number key' -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit powder.grains=100:900 --out "$tmp/cal_bad"
check calibrate_no_equals 2 "invalid --fit process.dispersion: no '=' \\(allowed: KEY=LO:HI" -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit process.dispersion --out "$tmp/cal_bad"
printf 'quantity,z_mm,value,standard_error\nd86_mm,13,2.5,0.05\n' >"$tmp/lab_header.csv"
check calibrate_bad_header 2 'lab_header.csv:1: column 3 of the header is .value. \(allowed: the header quantity,z_mm,melt_pool_mm' -- \
    "$bin" calibrate --measured "$tmp/lab_header.csv" --fit process.dispersion=0:8 --out "$tmp/cal_bad"
printf '# a lab\nquantity,z_mm,melt_pool_mm,value,standard_error\nd86_mm,13,,2.5,0.05\nd86_mm,20,,about 3,0.05\n' \
    >"$tmp/lab_value.csv"
check calibrate_bad_value 2 "lab_value.csv:4: column 4 \\(value\\): 'about 3' for d86_mm \\(allowed: a finite number of mm\\)" -- \
    "$bin" calibrate --measured "$tmp/lab_value.csv" --fit process.dispersion=0:8 --out "$tmp/cal_bad"
printf 'quantity,z_mm,melt_pool_mm,value,standard_error\nspot_mm,13,,2.5,0.05\n' >"$tmp/lab_quantity.csv"
check calibrate_bad_quantity 2 "lab_quantity.csv:2: column 1 \\(quantity\\): unknown quantity 'spot_mm' \\(allowed: .*d86_mm" -- \
    "$bin" calibrate --measured "$tmp/lab_quantity.csv" --fit process.dispersion=0:8 --out "$tmp/cal_bad"
check calibrate_missing_file 2 'cannot read measured file .*nope.csv: no such file' -- \
    "$bin" calibrate --measured "$tmp/nope.csv" --fit process.dispersion=0:8 --out "$tmp/cal_bad"
check calibrate_no_fit 2 '--fit is required' -- "$bin" calibrate --measured "$tmp/lab.csv" --out "$tmp/cal_bad"
check calibrate_bad_seeds 2 'invalid value for --seeds: x' -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit process.dispersion=0:8 --out "$tmp/cal_bad" --seeds 1,x
[ -e "$tmp/cal_bad/calibration.json" ] || [ -e "$tmp/cal_bad/case.toml" ] &&
    { echo "FAIL calibrate_refusals: calibration.json or case.toml written"; fails=$((fails+1)); }
# A plane the case's domain does not reach.
check calibrate_plane_outside 2 "lab.csv:3: column 2 \\(z_mm\\): '20' for d86_mm \\(allowed: a number of mm, 0 < z_mm <= 15, the case's domain.depth_mm\\)" -- \
    "$bin" calibrate --measured "$tmp/lab.csv" --fit process.dispersion=0:8 --out "$tmp/cal_bad2" --set domain.depth_mm=15 --set "domain.standoffs_mm=[13]"
[ -e "$tmp/cal_bad2" ] && { echo "FAIL calibrate_plane_outside: --out made"; fails=$((fails+1)); }

# The camera's widths: the runs of a fit image the stream when a width is measured.
printf 'quantity,z_mm,melt_pool_mm,value,standard_error\nwidth14_mm,13,,2.4,0.1\n' >"$tmp/lab_camera.csv"
check calibrate_camera 0 '' -- \
    "$bin" calibrate --quiet --measured "$tmp/lab_camera.csv" --fit process.dispersion=0:8 --out "$tmp/cal_cam" "${small_cal[@]}"
grep -q 'width14_mm' "$tmp/cal_cam/calibration.json" 2>/dev/null && passes=$((passes+1)) ||
    { echo "FAIL calibrate_camera: calibration.json without the width"; fails=$((fails+1)); }

# The laser: off by default (no laser section, the crossings' columns as before), on with a power.
check laser_off_keys 0 'laser.m2 = 20 has no effect in this case .*laser.power_w > 0' -- "$bin" run --quiet --set powder.grains=50 --set laser.m2=20
check laser_bad_melt 2 'invalid value for powder.liquidus_k: 1500 \(allowed: above powder.solidus_k' -- \
    "$bin" run --set laser.power_w=1000 --set powder.liquidus_k=1500
check laser_run 0 'at   13 mm: attenuation 0\.[0-9]+ .*melted' -- "$bin" run --quiet --out "$tmp/laser" \
    --output crossings --output laser --set powder.grains=300 --set laser.power_w=1000
[ -s "$tmp/laser/laser_plane_13mm.csv" ] && head -1 "$tmp/laser/crossings.csv" | grep -q ',temperature_k,melt_fraction$' &&
    $py -c "import json,sys; l=json.load(open(sys.argv[1]))['laser']; assert abs(l['energy_balance']) < 1e-3, l" \
        "$tmp/laser/summary.json" && passes=$((passes+1)) ||
    { echo "FAIL laser_run: laser_plane_13mm.csv, the crossings' columns or the energy balance"; fails=$((fails+1)); }
"$bin" run --quiet --out "$tmp/laser" --output crossings --set powder.grains=300 >/dev/null 2>&1
[ ! -e "$tmp/laser/laser_plane_13mm.csv" ] &&
    $py -c "import json,sys; assert 'laser' not in json.load(open(sys.argv[1]))" "$tmp/laser/summary.json" &&
    head -1 "$tmp/laser/crossings.csv" | grep -q ',contacts_before$' && passes=$((passes+1)) ||
    { echo "FAIL laser_off: a run without the laser kept a map, a laser section or the columns"; fails=$((fails+1)); }

# A large run starts again with glibc's heap on huge pages (app/huge_page_restart.hpp), once, with the same
# results; DEDSTREAM_HUGE_PAGES=always restarts any run, a user's own glibc.malloc.hugetlb keeps it from it.
strip_walls='import json,sys
def s(x):
    if isinstance(x, dict): return {k: s(v) for k, v in x.items() if k not in ("wall_seconds", "grain_steps_per_second")}
    if isinstance(x, list): return [s(v) for v in x]
    return x
print(json.dumps(s(json.load(open(sys.argv[1]))), sort_keys=True))'
if grep -q -E '\[(always|madvise)\]' /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null; then
    DEDSTREAM_HUGE_PAGES=always "$bin" run --json --set powder.grains=80 >"$tmp/hp_on.json" 2>"$tmp/hp_on.err"
    DEDSTREAM_HUGE_PAGES=off "$bin" run --json --set powder.grains=80 >"$tmp/hp_off.json" 2>"$tmp/hp_off.err"
    [ "$(grep -c 'starting again with glibc.s heap on huge pages (GLIBC_TUNABLES=glibc.malloc.hugetlb=1)' "$tmp/hp_on.err")" = 1 ] &&
        ! grep -q 'starting again' "$tmp/hp_off.err" &&
        [ "$($py -c "$strip_walls" "$tmp/hp_on.json")" = "$($py -c "$strip_walls" "$tmp/hp_off.json")" ] &&
        passes=$((passes+1)) || { echo "FAIL huge_pages_restart: not once, or other results"; cat "$tmp/hp_on.err"; fails=$((fails+1)); }
    GLIBC_TUNABLES=glibc.malloc.hugetlb=0 DEDSTREAM_HUGE_PAGES=always "$bin" run --json --set powder.grains=20 \
        >/dev/null 2>"$tmp/hp_user.err"
    ! grep -q 'starting again' "$tmp/hp_user.err" && passes=$((passes+1)) ||
        { echo "FAIL huge_pages_user_setting: restarted over the user's glibc.malloc.hugetlb"; fails=$((fails+1)); }
    check huge_pages_bad_setting 0 'DEDSTREAM_HUGE_PAGES=sometimes is not one of off, auto, always: taken as auto' -- \
        env DEDSTREAM_HUGE_PAGES=sometimes "$bin" run --quiet --set powder.grains=20
    # --out into directories the first process made: the new one makes them again and writes its files there.
    DEDSTREAM_HUGE_PAGES=always "$bin" run --quiet --set powder.grains=40 --out "$tmp/hp/a/b" >/dev/null 2>&1 &&
        [ -s "$tmp/hp/a/b/summary.json" ] && passes=$((passes+1)) ||
        { echo "FAIL huge_pages_out: no summary in the new directories"; fails=$((fails+1)); }
fi

echo "cli: $passes passed, $fails failed"
[ "$fails" = 0 ]

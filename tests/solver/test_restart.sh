#!/usr/bin/env bash
# test_restart.sh: "restart is exact" (DESIGN, schema/checkpoint-h5.md, docs/durability.md). For a run A
# taken straight to --t-max T and a run B taken to T_half, then `dem resume B --t-max T`, the two final
# checkpoint.h5 files must be the same bit for bit: every group and dataset (/grains, /contacts, /rng,
# /scene), every dataset's datatype, shape and raw bytes, every attribute's type and raw bytes, with only
# the attribute wall_s left out (wall time is not state); result.h5 likewise (wall_s and
# particle_steps_per_s left out), and summary.yaml the same text apart from those two keys. The comparison
# is the C test binary test_ckpt_compare (HDF5 API, not solver/h5io).
#
# Cases: every flow scene (incline, ramp, pile) x every contact model (hooke_jkr, hertz_dmt,
# hooke_dmt_hyst) with N_c = 5, B stopped between two samples; an incline stopped in its averaging stage
# (stage read from B's half-way checkpoint, enum flow_stage of solver/scene_flow.h); a ramp stopped in a hold
# above its start angle; the same ramp resumed from a checkpoint without the --prepare attributes (written
# before they existed); a flow-prepared ramp (--prepare flow) stopped in its FLOW, LOWER and HOLD stages; a
# pile that settles and averages across a chain of two resumes; a stop exactly on
# a sample step; a run stopped by SIGTERM (exit 75) and one by SIGINT, resumed to the end; SIGTERM while a
# 10,805-grain run is still being set up (fresh start, resume); --threads 2;
# ParaView snapshots (--snapshot-every) across a resume; a finished run resumed with a larger --t-max (a
# no-op). The matrix runs cross a spatial re-sort of the grains (every 20 neighbour-list builds) after B's stop. Negative controls show the comparison can fail.
# Grains: 5 x 5 footprint, H = 4 (110 mobile + 50 base) or H = 2; every run lasts well under a second.
# Scratch files live in a private temporary directory, removed at exit.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
DEM="$BUILD/dem"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-restart.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

# enum flow_stage (solver/scene_flow.h)
ST_SEEK=1 ST_AVERAGE=2 ST_SETTLE=3 ST_HOLD=4 ST_DONE=5 ST_FLOW=6 ST_LOWER=7

SMALL=(--Lx 5 --Ly 5 --H 4 --sample-every 0.05 --Nc 5)
INCLINE0=(incline "${SMALL[@]}" --t-collapse 0.2 --window 0.2 --steady-tol 1) # dem refuses a repeated --key
INCLINE=("${INCLINE0[@]}" --t-avg 2)
RAMP=(ramp "${SMALL[@]}" --ke-threshold 200 --dtheta 2 --t-step 0.3)
PILE=(pile "${SMALL[@]}" --t-avg 1)

# The comparison and the small readers are a C test binary (tests/solver/test_ckpt_compare.c): it walks both
# files with the HDF5 API and compares every link, attribute and dataset by datatype, shape and raw bytes.
CK="$BUILD/tests/test_ckpt_compare"
[ -x "$CK" ] || { fail "missing $CK (make BUILD=...)"; finish; exit 1; }
# attr FILE /OBJ/NAME: a scalar attribute's value (%.17g for floats), "" when absent.
attr() { "$CK" attr "$1" "$2" 2>/dev/null; }
# series_col FILE COL: column COL (0 t, 1 theta, 2 KE per grain) of /scene/series, one value per line.
series_col() { "$CK" col "$1" /scene/series "$2"; }
source "$COHESIM_ROOT/tests/solver/runcompare.sh"   # same_h5, same_summary, same_run
# dem_run NAME ARGS...: runs dem with stdout/stderr into $TMP/NAME.log; status in RC.
dem_run() {
    local name=$1; shift
    "$DEM" "$@" >"$TMP/$name.log" 2>&1; RC=$?
    [ "$RC" -eq 0 ] || { echo "    dem $* -> $RC:"; tail -3 "$TMP/$name.log" | sed 's/^/      /'; }
}
# straight NAME T SCENE ARGS...: run A = $TMP/NAME.a to T.
straight() {
    local name=$1 t=$2; shift 2
    dem_run "$name.a" "$@" --out "$TMP/$name.a" --t-max "$t"
    check "$name: straight run to t = $t exits 0" test "$RC" -eq 0
}
# halfway NAME THALF SCENE ARGS...: run B = $TMP/NAME.b to THALF; its checkpoint is kept as NAME.half.h5.
halfway() {
    local name=$1 th=$2; shift 2
    dem_run "$name.b" "$@" --out "$TMP/$name.b" --t-max "$th"
    cp "$TMP/$name.b/checkpoint.h5" "$TMP/$name.half.h5" 2>/dev/null
    check "$name: run to t = $th exits 0 with a checkpoint, timed_out: 1" \
        bash -c "[ $RC -eq 0 ] && [ -s '$TMP/$name.half.h5' ] && grep -qx 'timed_out: 1' '$TMP/$name.b/summary.yaml'"
}
# resume_compare NAME T: dem resume B --t-max T, then B's final files must equal A's.
resume_compare() {
    local name=$1 t=$2
    dem_run "$name.r" resume "$TMP/$name.b" --t-max "$t"
    check "$name: dem resume --t-max $t exits 0" test "$RC" -eq 0
    check "$name: resumed run equals the straight run bit for bit (checkpoint, result.h5, summary)" \
        same_run "$TMP/$name.a" "$TMP/$name.b"
}
# mid_sample NAME: B's half-way checkpoint lies strictly between two samples.
mid_sample() {
    local h="$TMP/$1.half.h5"
    local step ns
    step=$(attr "$h" /step) ns=$(attr "$h" /scene/n_sample)
    check "$1: half-way checkpoint at step $step is between samples (n_sample $ns)" \
        test -n "$step" -a -n "$ns" -a $((step % ${ns:-1})) -ne 0
}
# restart_case NAME T THALF SCENE ARGS...: the whole comparison for one parameter set.
restart_case() {
    local name=$1 t=$2 th=$3; shift 3
    straight "$name" "$t" "$@"
    halfway "$name" "$th" "$@"
    mid_sample "$name"
    resume_compare "$name" "$t"
}

# --- every scene x every model, N_c = 5, stopped between samples ----------------------------------------
for model in hooke_jkr hertz_dmt hooke_dmt_hyst; do
    restart_case "incline-$model" 1.5 0.73 "${INCLINE[@]}" --model "$model"
    restart_case "ramp-$model" 1.5 0.73 "${RAMP[@]}" --model "$model"
    restart_case "pile-$model" 1.5 0.73 "${PILE[@]}" --model "$model"
done
b_half=$(attr "$TMP/incline-hooke_jkr.half.h5" /contacts/builds)
b_end=$(attr "$TMP/incline-hooke_jkr.a/checkpoint.h5" /contacts/builds)
check "the incline re-sorted its grains (every 20 list builds) after the restart: builds $b_half -> $b_end" \
    test $((b_end / 20)) -gt $((b_half / 20))

# --- negative controls: the comparison sees a difference --------------------------------------------------
same_h5 "$TMP/incline-hooke_jkr.half.h5" "$TMP/incline-hooke_jkr.a/checkpoint.h5" wall_s >/dev/null
check "negative control: the half-way and the final checkpoint compare different (status 1)" test $? -eq 1
# Seeds 1..4 each build a fresh pile and run 0.01 time units; seed 3 is then run like pile-hooke_jkr and
# must be told apart from it. (A fresh pile must start without "numerical trouble": see
# /work/notes/engine-bugs.md, solver/flow.c initial lattice overlapping the rough base.)
for seed in 1 2 3 4; do
    dem_run "seed$seed" "${PILE[@]}" --seed "$seed" --out "$TMP/seed$seed" --t-max 0.01
    check "pile --seed $seed: a fresh 5 x 5 x 4 pile starts cleanly (exit $RC)" test "$RC" -eq 0
done
dem_run pile-other "${PILE[@]}" --model hooke_jkr --seed 3 --out "$TMP/pile-seed3" --t-max 1.5
check "negative control: pile --seed 3 runs" test "$RC" -eq 0
if same_run "$TMP/pile-hooke_jkr.a" "$TMP/pile-seed3" >/dev/null; then
    fail "negative control: runs with another seed are told apart"
else
    ok "negative control: runs with another seed are told apart"
fi

# --- incline restarted in the averaging stage --------------------------------------------------------------
# A runs to DONE (AVERAGE ends t-avg after steadiness); B stops a third of the way into AVERAGE, which
# starts after t-collapse + n_windows * window (read from A's checkpoint, so the test follows the physics).
straight incline-avg 6 "${INCLINE[@]}"
A="$TMP/incline-avg.a/checkpoint.h5"
nwin=$("$CK" rows "$A" /scene/windows)
check "incline-avg: straight run reached DONE (stage $(attr "$A" /scene/stage), windows $nwin)" \
    test "$(attr "$A" /scene/stage)" = "$ST_DONE" -a "$(attr "$A" /scene/timed_out)" = 0
th=$(awk -v n="${nwin:-0}" 'BEGIN { printf "%.4f", 0.2 + n * 0.2 + 0.37 * 2 + 0.013 }')
halfway incline-avg "$th" "${INCLINE[@]}"
mid_sample incline-avg
check "incline-avg: the half-way checkpoint (t = $th) is in the averaging stage" \
    test "$(attr "$TMP/incline-avg.half.h5" /scene/stage)" = "$ST_AVERAGE"
check "incline-avg: with CG snapshots accumulated" \
    test "$("$CK" rows "$TMP/incline-avg.half.h5" /scene/cg)" -gt 0
resume_compare incline-avg 6

# --- ramp restarted in a hold above the start angle ----------------------------------------------------------
straight ramp-hold 2 "${RAMP[@]}" --model hertz_dmt
# first sample time with theta above the start angle (15 deg), + 0.13 (< t-step): inside a hold
t_up=$(paste <(series_col "$TMP/ramp-hold.a/checkpoint.h5" 0) <(series_col "$TMP/ramp-hold.a/checkpoint.h5" 1) |
    awk '$2 > 15.5 { print $1; exit }')
th=$(awk -v t="${t_up:-0.5}" 'BEGIN { printf "%.4f", t + 0.13 }')
halfway ramp-hold "$th" "${RAMP[@]}" --model hertz_dmt
mid_sample ramp-hold
H="$TMP/ramp-hold.half.h5"
check "ramp-hold: half-way checkpoint (t = $th) in ST_HOLD with theta_now $(attr "$H" /scene/theta_now) > 15" \
    awk -v s="$(attr "$H" /scene/stage)" -v th="$(attr "$H" /scene/theta_now)" -v st="$ST_HOLD" \
    'BEGIN { exit !(s == st && th > 15) }'
resume_compare ramp-hold 2

# --- a ramp checkpoint written before --prepare existed still resumes ---------------------------------------
# Such a file lacks /params prepare, theta-flow, t-flow, dtheta-down and /scene theta_stop, ke_flow,
# stop_failed: ramp-hold's half-way checkpoint with those deleted must resume to the same final files (the
# reader takes the defaults: a settle-prepared ramp).
cp -r "$TMP/ramp-hold.a" "$TMP/ramp-old.a"
mkdir -p "$TMP/ramp-old.b"
cp "$TMP/ramp-hold.half.h5" "$TMP/ramp-old.b/checkpoint.h5"
cp "$TMP/ramp-hold.b/params" "$TMP/ramp-old.b/params" 2>/dev/null
del_ok=1
for a in /params/prepare /params/theta-flow /params/t-flow /params/dtheta-down /scene/theta_stop /scene/ke_flow \
    /scene/stop_failed; do
    "$CK" delattr "$TMP/ramp-old.b/checkpoint.h5" "$a" >/dev/null 2>&1 || del_ok=0
done
check "ramp-old: the --prepare attributes deleted from a half-way checkpoint (as an older dem wrote it)" \
    test "$del_ok" = 1 -a -z "$(attr "$TMP/ramp-old.b/checkpoint.h5" /scene/theta_stop)"
resume_compare ramp-old 2

# --- ramp prepared by stopping a flow (--prepare flow): a stop in each of its stages ---------------------------
# FLOW at 32 deg for 2, lowered by 6 deg every 3 until at rest (at 14 deg, t ~ 10.9 with these values), then
# the HOLD ramp up by 4 deg (heavily damped, Q = 0.5, so the thin pile stops within a few time units). The
# straight run A goes to t = 12.5; B stops in FLOW, in LOWER (theta below 32), and in HOLD after the stop
# (theta above theta_stop), each read from B's half-way checkpoint; each resumed B equals A bit for bit.
RAMPF=(ramp "${SMALL[@]}" --Q 0.5 --dt-factor 20 --ke-threshold 40 --dtheta 4 --t-step 3 --prepare flow
       --theta-flow 32 --t-flow 2 --dtheta-down 6)
straight ramp-flow 12.5 "${RAMPF[@]}"
A="$TMP/ramp-flow.a/checkpoint.h5"
ts_stop=$(attr "$A" /scene/theta_stop)
check "ramp-flow: the straight run stopped its flow (theta_stop $ts_stop < 32, settled) and ramps up (stage $(attr "$A" /scene/stage))" \
    awk -v t="$ts_stop" -v s="$(attr "$A" /scene/stage)" -v z="$(attr "$A" /scene/settled)" -v h="$ST_HOLD" \
    'BEGIN { exit !(t < 32 && z == 1 && s == h) }'
# the time of the first sample of the ramp up (theta above theta_stop after the lowest theta)
t_up=$(paste <(series_col "$A" 0) <(series_col "$A" 1) |
    awk -v ts="${ts_stop:-0}" '$2 == ts { low = 1 } low && $2 > ts { print $1; exit }')
for stop in flow:1.23:$ST_FLOW lower:6.53:$ST_LOWER hold:$(awk -v t="${t_up:-11}" 'BEGIN { printf "%.4f", t + 0.63 }'):$ST_HOLD; do
    IFS=: read -r what th want <<<"$stop"
    cp -r "$TMP/ramp-flow.a" "$TMP/ramp-flow-$what.a"
    halfway "ramp-flow-$what" "$th" "${RAMPF[@]}"
    mid_sample "ramp-flow-$what"
    H="$TMP/ramp-flow-$what.half.h5"
    check "ramp-flow-$what: half-way checkpoint (t = $th) in stage $want (got $(attr "$H" /scene/stage), theta_now $(attr "$H" /scene/theta_now))" \
        test "$(attr "$H" /scene/stage)" = "$want"
    resume_compare "ramp-flow-$what" 12.5
done

# --- pile: settles, averages, done; two resumes in a chain ---------------------------------------------------
PILE2=(pile --Lx 5 --Ly 5 --H 2 --Q 0.5 --dt-factor 20 --sample-every 0.05 --Nc 5 --t-avg 1)
straight pile-chain 50 "${PILE2[@]}"
A="$TMP/pile-chain.a/checkpoint.h5"
check "pile-chain: straight run settled and finished (stage $(attr "$A" /scene/stage))" \
    test "$(attr "$A" /scene/stage)" = "$ST_DONE" -a "$(attr "$A" /scene/settled)" = 1
# settling ends at the 4th consecutive sample with KE per grain < 1e-8 (scene_flow.h)
t_set=$(paste <(series_col "$A" 0) <(series_col "$A" 2) | awk '{ r = $2 < 1e-8 ? r + 1 : 0 } r == 4 { print $1; exit }')
t1=$(awk -v t="${t_set:-20}" 'BEGIN { printf "%.4f", t / 2 + 0.011 }')
t2=$(awk -v t="${t_set:-20}" 'BEGIN { printf "%.4f", t + 0.37 }')
halfway pile-chain "$t1" "${PILE2[@]}"
check "pile-chain: first stop (t = $t1) while settling" test "$(attr "$TMP/pile-chain.half.h5" /scene/stage)" = "$ST_SETTLE"
dem_run pile-chain.r1 resume "$TMP/pile-chain.b" --t-max "$t2"
cp "$TMP/pile-chain.b/checkpoint.h5" "$TMP/pile-chain.half.h5"
mid_sample pile-chain
check "pile-chain: second stop (t = $t2) in the averaging stage (settled at t = $t_set)" \
    test "$RC" -eq 0 -a "$(attr "$TMP/pile-chain.half.h5" /scene/stage)" = "$ST_AVERAGE"
resume_compare pile-chain 50

# --- a stop exactly on a sample step -----------------------------------------------------------------------
A="$TMP/incline-hooke_jkr.a/checkpoint.h5"
ts=$(awk -v dt="$(attr "$A" /dt)" -v n="$(attr "$A" /scene/n_sample)" 'BEGIN { printf "%.17g", 13 * n * dt }')
halfway incline-hooke_jkr-onsample "$ts" "${INCLINE[@]}" --model hooke_jkr
H="$TMP/incline-hooke_jkr-onsample.half.h5"
check "on-sample: the half-way checkpoint is on sample 13 (step $(attr "$H" /step))" \
    test "$(attr "$H" /step)" = "$((13 * $(attr "$A" /scene/n_sample)))"
cp -r "$TMP/incline-hooke_jkr.a" "$TMP/incline-hooke_jkr-onsample.a"
resume_compare incline-hooke_jkr-onsample 1.5

# --- SIGTERM / SIGINT: exit 75 with a checkpoint, resume to the end ----------------------------------------
# signal_case NAME SIG T SCENE ARGS...: B runs in the background; once its log shows a first periodic
# checkpoint it gets SIG, must exit 75 before T with a checkpoint, and resumes to T.
signal_case() {
    local name=$1 sig=$2 t=$3; shift 3
    straight "$name" "$t" "$@"
    mkdir -p "$TMP/$name.b"
    "$DEM" "$@" --out "$TMP/$name.b" --t-max "$t" >"$TMP/$name.b.log" 2>&1 &
    local pid=$! k
    for k in $(seq 6000); do grep -q '^checkpoint at' "$TMP/$name.b/log" 2>/dev/null && break; sleep 0.005; done
    kill -"$sig" "$pid" 2>/dev/null
    wait "$pid"; RC=$?
    check "$name: SIG$sig -> exit 75 (got $RC)" test "$RC" -eq 75
    check "$name: stderr and log say so" bash -c "grep -q 'stopped by signal' '$TMP/$name.b.log' &&
        grep -q 'stopped by signal' '$TMP/$name.b/log'"
    local step ssa
    step=$(attr "$TMP/$name.b/checkpoint.h5" /step) ssa=$(attr "$TMP/$name.a/checkpoint.h5" /step)
    check "$name: the stop checkpoint (step $step) is before the end (step $ssa)" \
        test -n "$step" -a "${step:-0}" -gt 0 -a "${step:-0}" -lt "${ssa:-0}"
    check "$name: no summary.yaml for the stopped run" test ! -e "$TMP/$name.b/summary.yaml"
    resume_compare "$name" "$t"
}
signal_case incline-term TERM 20 "${INCLINE0[@]}" --t-avg 100 --checkpoint-every 1
signal_case ramp-int INT 5 "${RAMP[@]}" --model hooke_dmt_hyst --checkpoint-every 1

# --- SIGTERM while dem is still setting up (building the scene, reading the checkpoint) ---------------------
# schema/dem-cli.md: 75 = stopped by SIGTERM/SIGINT, resumable. A 10,805-grain scene takes ~0.1 s to build and
# its 2 MB checkpoint ~40 ms to read: the signal is sent once `params` exists (fresh start) or once the
# process has the checkpoint open (resume). Either way the run must stay resumable: exit 75, then `dem
# resume` to the end equals the straight run.
BIG=(incline --Lx 20 --Ly 20 --H 22.7)
straight setup-term 0.002 "${BIG[@]}"
# The windows are short (~0.1 s and ~40 ms): a signal that comes too late, when the polling shell was
# descheduled on a loaded host or the window closed first on a fast one, finds a finished run (exit 0). Such
# a miss is tried again, up to 5 times; any status but 0 and 75 fails at once.
for try in 1 2 3 4 5; do
    rm -rf "$TMP/setup-term.b" && mkdir -p "$TMP/setup-term.b"
    "$DEM" "${BIG[@]}" --t-max 0.002 --out "$TMP/setup-term.b" >"$TMP/setup-term.b.log" 2>&1 &
    pid=$!
    while kill -0 "$pid" 2>/dev/null && [ ! -s "$TMP/setup-term.b/params" ]; do :; done
    kill -TERM "$pid" 2>/dev/null
    { wait "$pid"; } 2>/dev/null; RC=$?
    [ "$RC" -eq 0 ] || break
done
check "setup-term: SIGTERM while a fresh run builds its scene -> exit 75 (got $RC on try $try; 143 = killed by the signal)" \
    test "$RC" -eq 75
if [ "$RC" -eq 75 ]; then resume_compare setup-term 0.002; fi
has_open() { local fd; for fd in 3 4 5 6 7; do [ "/proc/$1/fd/$fd" -ef "$2" ] && return 0; done; return 1; }
for try in 1 2 3 4 5; do
    rm -rf "$TMP/setup-read.b" && cp -r "$TMP/setup-term.a" "$TMP/setup-read.b"
    "$DEM" resume "$TMP/setup-read.b" --t-max 0.004 >"$TMP/setup-read.log" 2>&1 &
    pid=$!
    while kill -0 "$pid" 2>/dev/null && ! has_open "$pid" "$TMP/setup-read.b/checkpoint.h5"; do :; done
    kill -TERM "$pid" 2>/dev/null
    { wait "$pid"; } 2>/dev/null; RC=$?
    [ "$RC" -eq 0 ] || break
done
check "setup-term: SIGTERM while dem resume reads the checkpoint -> exit 75 (got $RC on try $try)" test "$RC" -eq 75
dem_run setup-read.r resume "$TMP/setup-read.b" --t-max 0.002
check "setup-term: the checkpoint is still usable after that" test "$RC" -eq 0

# --- two threads: restart is exact for a fixed thread count -------------------------------------------------
restart_case incline-threads2 1.5 0.73 "${INCLINE[@]}" --threads 2
restart_case pile-threads2 1.5 0.73 "${PILE[@]}" --threads 2 --model hertz_dmt

# --- ParaView snapshots across a resume: the same files as straight ---------------------------------------
restart_case incline-snap 1.5 0.73 "${INCLINE[@]}" --snapshot-every 0.1
ns_a=$(ls "$TMP/incline-snap.a/snap" 2>/dev/null | wc -l)
ns_b=$(ls "$TMP/incline-snap.b/snap" 2>/dev/null | wc -l)
check "incline-snap: the same number of snapshots straight and resumed ($ns_a, $ns_b)" test "$ns_a" -ge 10 -a "$ns_a" -eq "$ns_b"
bad_snap=""
for f in "$TMP/incline-snap.a/snap"/*.h5; do
    "$CK" cmp "$f" "$TMP/incline-snap.b/snap/$(basename "$f")" >/dev/null || bad_snap="$bad_snap $(basename "$f")"
done
check "incline-snap: every snapshot file equal bit for bit${bad_snap:+ (differ:$bad_snap)}" test -z "$bad_snap"
check "incline-snap: snapshots.xmf equal" cmp -s "$TMP/incline-snap.a/snapshots.xmf" "$TMP/incline-snap.b/snapshots.xmf"

# --- a finished run resumed with a larger --t-max stays finished --------------------------------------------
cp -r "$TMP/incline-avg.a" "$TMP/incline-done.a"
cp -r "$TMP/incline-avg.a" "$TMP/incline-done.b"
dem_run incline-done.r resume "$TMP/incline-done.b" --t-max 9
check "done: resuming a finished incline with --t-max 9 exits 0" test "$RC" -eq 0
check "done: and changes no state" same_h5 "$TMP/incline-done.a/checkpoint.h5" "$TMP/incline-done.b/checkpoint.h5" \
    wall_s t-max
check "done: summary unchanged" same_summary "$TMP/incline-done.a/summary.yaml" "$TMP/incline-done.b/summary.yaml"

finish

#!/usr/bin/env bash
# fake-dem.sh: a stand-in for the solver `dem` that honours the CLI contract of schema/dem-cli.md, for the
# orchestrator's tests. It "simulates" fake-steps steps of fake-sleep/fake-steps seconds each, writing an
# atomic checkpoint after every step, and ends with summary.yaml (tmp + rename, last). Its results are a
# deterministic function of the parameters, so an interrupted and resumed sweep must give exactly the
# numbers of an uninterrupted one.
#
#   fake-dem.sh --version | --help
#   fake-dem.sh SCENE --describe | --check [--key value ...]
#   fake-dem.sh SCENE --out DIR [--key value ...]
#   fake-dem.sh resume DIR [--t-max T] [--threads N]
#
# Behaviour per job (a parameter, so a campaign can ask for it): --fake-mode
#   ok           finish normally
#   crash        kill itself with SIGSEGV half way, every attempt
#   crash-once   SIGSEGV half way on the first attempt only; a resume continues from the checkpoint
#   instability  exit 3 half way ("numerical instability ...")
#   badinput     exit 2 at once, naming the parameter
#   exit75-once  write a checkpoint and exit 75 half way on the first attempt (as if preempted)
#   hang         ignore SIGTERM and sleep forever half way (needs SIGKILL)
#   hang-once    like hang on the first attempt only
#   nosummary    exit 0 without writing summary.yaml
# Garbage results: exit 0 after writing outputs that must not be ingested (sweep counts the attempt as
# failed and retries it):
#   garbage-truncated  summary.yaml cut to half its bytes      garbage-empty    summary.yaml of 0 bytes
#   garbage-nan        sim_time: .nan (must be finite)         garbage-inf      v_s: .inf (never a value)
#   garbage-type       n_grains: "many" (a string)             garbage-flag     steady: 2 (flags are 0 or 1)
#   garbage-missing    no v_s line (a required incline key)    garbage-scene    a complete collision summary
#   garbage-h5         a good summary.yaml, but a result.h5 that is not HDF5
#   garbage-once       garbage-scene on the first attempt only; the retry writes a good summary
# Exit status: 0, 2, 3, 75 as in the contract; SIGTERM/SIGINT -> checkpoint, exit 75.
# Test instrumentation through the environment (not parameters, so it never changes a job's identity):
#   FAKE_DEM_TRACE=FILE   append "start NS PID RUN_DIR" / "end NS PID RUN_DIR" lines (concurrency measurements)
# Files it leaves in the run directory besides the contract's: fake-runs (one line per invocation, and
# "rerun after summary" if started where a finished run already is), fake-completions (one line each time
# a run reaches its last step, just before summary.yaml is written).
set -u

VERSION="0.0.0-fake"
# name type default min max [choices]   (min/max "-" when unbounded)
TABLE_COMMON='model choice hooke_jkr - - hooke_jkr,hertz_dmt,hooke_dmt_hyst
Nc double 0 0 1000000
kn double 200000 1 1e12
Q double 8.7 0.01 1e6
mu double 0.5 0 100
dt-factor double 50 10 1000000
t-max double 100 0 1e9
seed int 1 0 2147483647
threads int 1 1 1024
fake-sleep double 0 0 3600
fake-steps int 4 1 100000
fake-mode choice ok - - ok,crash,crash-once,instability,badinput,exit75-once,hang,hang-once,nosummary,garbage-truncated,garbage-empty,garbage-nan,garbage-inf,garbage-type,garbage-flag,garbage-missing,garbage-scene,garbage-h5,garbage-once'
TABLE_FLOW='theta double 25 0 90
polydispersity double 0.2 0 0.5
Lx double 20 1 10000
Ly double 20 1 10000
H double 20 1 10000'
TABLE_COLLISION='v double 0.5 0 10000'

die() { local code=$1; shift; echo "dem: $*" >&2; exit "$code"; }

table_for() { # scene -> table on stdout
    case "$1" in
        incline|ramp|pile) printf '%s\n%s\n' "$TABLE_COMMON" "$TABLE_FLOW" ;;
        collision) printf '%s\n%s\n' "$TABLE_COMMON" "$TABLE_COLLISION" ;;
        *) return 1 ;;
    esac
}

describe() { # scene
    echo "scene: $1"
    echo "dem_version: \"$VERSION\""
    echo "params:"
    table_for "$1" | while read -r name type def min max choices; do
        echo "  - name: $name"
        echo "    type: $type"
        echo "    unit: \"-\""
        echo "    default: $def"
        [ "$min" != "-" ] && echo "    min: $min"
        [ "$max" != "-" ] && echo "    max: $max"
        [ -n "${choices:-}" ] && echo "    choices: [${choices//,/, }]"
        echo "    help: \"fake parameter $name\""
    done
}

declare -A P TYPE MIN MAX CHOICES
load_table() { # scene
    local name type def min max choices
    while read -r name type def min max choices; do
        P[$name]=$def; TYPE[$name]=$type; MIN[$name]=$min; MAX[$name]=$max; CHOICES[$name]=${choices:-}
    done < <(table_for "$1")
}

is_number() { [[ $1 =~ ^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$ ]]; }

RANGE_CHECKS=""
validate() { # name value: type checks here, range checks batched into one awk call (check_ranges)
    local n=$1 v=$2
    [ -n "${TYPE[$n]:-}" ] || die 2 "unknown parameter --$n for scene $SCENE"
    case "${TYPE[$n]}" in
        double|int)
            is_number "$v" || die 2 "--$n = '$v': not a number"
            if [ "${TYPE[$n]}" = int ] && ! [[ $v =~ ^[-+]?[0-9]+$ ]]; then die 2 "--$n = $v: must be an integer"; fi
            RANGE_CHECKS+="$n $v ${MIN[$n]} ${MAX[$n]}"$'\n' ;;
        choice)
            [[ ",${CHOICES[$n]}," == *",$v,"* ]] || die 2 "--$n = $v: unknown value; allowed ${CHOICES[$n]}" ;;
    esac
}

check_ranges() {
    [ -n "$RANGE_CHECKS" ] || return 0
    local bad
    bad=$(printf '%s' "$RANGE_CHECKS" | awk '($3 != "-" && $2 + 0 < $3 + 0) || ($4 != "-" && $2 + 0 > $4 + 0) {
        printf "--%s = %s: out of range; allowed [%s, %s]\n", $1, $2, $3, $4; exit }')
    [ -z "$bad" ] || die 2 "$bad"
}

parse_args() { # --key value | --key=value ...
    while [ $# -gt 0 ]; do
        local a=$1 k v
        case "$a" in
            --*=*) k=${a%%=*}; k=${k#--}; v=${a#*=}; shift ;;
            --*) k=${a#--}; [ $# -ge 2 ] || die 2 "--$k: missing value"; v=$2; shift 2 ;;
            *) die 2 "unexpected argument '$a' (parameters are --key value)" ;;
        esac
        if [ "$k" = out ]; then OUT=$v; continue; fi
        validate "$k" "$v"
        P[$k]=$v
    done
    check_ranges
}

# nanoseconds since the epoch without forking (bash 5 EPOCHREALTIME has microseconds)
now_ns() { NOW_NS="${EPOCHREALTIME/./}000"; }

trace_end() { [ -n "${FAKE_DEM_TRACE:-}" ] && now_ns && echo "end $NOW_NS $$ $OUT" >>"$FAKE_DEM_TRACE"; }

write_checkpoint() { # step
    printf 'fake checkpoint\nstep %d\n' "$1" >"$OUT/checkpoint.h5.tmp" && mv -f "$OUT/checkpoint.h5.tmp" "$OUT/checkpoint.h5"
}

marker() { # name: true the first time only
    if [ -e "$OUT/.fake-$1" ]; then return 1; fi
    : >"$OUT/.fake-$1"
    return 0
}

hang_forever() {
    trap '' TERM INT
    while :; do sleep 1; done
}

on_stop() {
    write_checkpoint "$STEP"
    echo "dem: stopped by signal at step $STEP; checkpoint written" >&2
    trace_end
    exit 75
}

results() { # start end (EPOCHREALTIME): the summary, a pure function of the parameters (but wall_s)
    awk -v scene="$SCENE" -v model="${P[model]}" -v Nc="${P[Nc]}" -v kn="${P[kn]}" -v Q="${P[Q]}" \
        -v theta="${P[theta]:-0}" -v H="${P[H]:-1}" -v Lx="${P[Lx]:-1}" -v Ly="${P[Ly]:-1}" -v seed="${P[seed]}" \
        -v steps="${P[fake-steps]}" -v tmax="${P[t-max]}" -v v="${P[v]:-0}" -v t0="$1" -v t1="$2" -v ver="$VERSION" 'BEGIN {
        wall = t1 - t0
        n = int(Lx * Ly * H * 0.6 + 0.5); if (scene == "collision") n = 2
        printf "scene: %s\nmodel: %s\nn_grains: %d\nsteps: %d\nsim_time: %.10g\n", scene, model, n, steps, tmax
        printf "wall_s: %.6f\nparticle_steps_per_s: %.6g\ndem_version: \"%s\"\n", wall, n * steps / (wall + 1e-3), ver
        if (scene == "collision") {
            printf "restitution: %.10g\ncontact_time: %.10g\nmax_overlap: %.10g\nstuck: %d\n", 1 / (1 + Nc / 100 + 1 / Q), 3.14159 / sqrt(kn), v / sqrt(kn), Nc > 200
        } else {
            steady = theta >= 21 ? 1 : 0
            vs = steady ? (theta - 20) * 0.37 / (1 + Nc / 50) + (seed % 1000) * 1e-6 : 0
            printf "v_s: %.10g\nh_c: %.10g\nphi_bulk: %.10g\n", vs, Nc * 0.013 * (Q / 10) ^ 0.25, 0.6 - Nc / 5000
            printf "yield_z: %.10g\nyield_tau: %.10g\nyield_sigma: %.10g\n", H / 2, Nc * 0.01 + theta * 0.02, H * 0.4
            printf "steady: %d\narrested: %d\n", steady, 1 - steady
            if (scene == "ramp") printf "theta_start: %.10g\nbase_sigma: %.10g\nbase_tau: %.10g\n", 20 + Nc / 40, H * 0.8, H * 0.3
        }
    }'
}

garble() { # mode file start end: rewrite the good summary in FILE as the garbage mode asks for
    local m=$1 f=$2
    if [ "$m" = garbage-once ]; then marker garbled || return 0; m=garbage-scene; fi
    case "$m" in
        garbage-truncated) head -c $(($(wc -c <"$f") / 2)) "$f" >"$f.cut" && mv -f "$f.cut" "$f" ;;
        garbage-empty) : >"$f" ;;
        garbage-nan) sed -i 's/^sim_time: .*/sim_time: .nan/' "$f" ;;
        garbage-inf) sed -i 's/^v_s: .*/v_s: .inf/' "$f" ;;
        garbage-type) sed -i 's/^n_grains: .*/n_grains: "many"/' "$f" ;;
        garbage-flag) sed -i 's/^steady: .*/steady: 2/' "$f" ;;
        garbage-missing) sed -i '/^v_s: /d' "$f" ;;
        garbage-scene) (SCENE=collision; results "$3" "$4") >"$f" ;;
        garbage-h5) printf 'this is not an HDF5 file\n' >"$OUT/result.h5" ;;
    esac
}

run_loop() { # from step $STEP to fake-steps
    [ -n "${FAKE_DEM_TRACE:-}" ] && now_ns && echo "start $NOW_NS $$ $OUT" >>"$FAKE_DEM_TRACE"
    local steps=${P[fake-steps]} mode=${P[fake-mode]} t0=$EPOCHREALTIME half per=0
    half=$((steps / 2))
    [ "${P[fake-sleep]}" = 0 ] || per=$(awk -v s="${P[fake-sleep]}" -v n="$steps" 'BEGIN { printf "%.6f", s / n }')
    trap on_stop TERM INT
    [ "$mode" = badinput ] && die 2 "--fake-mode = badinput: rejected on purpose (allowed: anything else)"
    while [ "$STEP" -lt "$steps" ]; do
        if [ "$STEP" -eq "$half" ]; then
            case "$mode" in
                crash) echo "dem: about to crash at step $STEP" >&2; kill -SEGV $$ ;;
                crash-once) if marker crashed; then echo "dem: crashing once at step $STEP" >&2; kill -SEGV $$; fi ;;
                instability) die 3 "numerical instability: NaN in the velocities at step $STEP" ;;
                exit75-once) if marker preempted; then write_checkpoint "$STEP"; echo "dem: preempted at step $STEP" >&2; trace_end; exit 75; fi ;;
                hang) hang_forever ;;
                hang-once) if marker hung; then hang_forever; fi ;;
            esac
        fi
        if [ "$per" != 0 ]; then
            sleep "$per" &
            wait $! 2>/dev/null
        fi
        STEP=$((STEP + 1))
        write_checkpoint "$STEP"
        echo "step $STEP of $steps" >>"$OUT/log"
    done
    [ "$mode" = nosummary ] && { trace_end; exit 0; }
    trap '' TERM INT # done: a stop signal now would leave a completion recorded without its summary
    now_ns
    echo "completed $NOW_NS" >>"$OUT/fake-completions"
    local t1=$EPOCHREALTIME
    results "$t0" "$t1" >"$OUT/summary.yaml.tmp" && garble "$mode" "$OUT/summary.yaml.tmp" "$t0" "$t1" &&
        mv -f "$OUT/summary.yaml.tmp" "$OUT/summary.yaml"
    trace_end
    exit 0
}

[ $# -ge 1 ] || die 2 "usage: dem SCENE --out RUN_DIR [--key value ...] | dem resume RUN_DIR | dem --version"
case "$1" in
    --version) echo "dem $VERSION (git fake; bash; -)"; exit 0 ;;
    --help|-h) echo "usage: dem SCENE --out RUN_DIR [--key value ...]  (fake solver for tests)"; exit 0 ;;
esac
if [ "$1" = resume ]; then
    [ $# -ge 2 ] || die 2 "usage: dem resume RUN_DIR [--t-max T] [--threads N]"
    OUT=$2; shift 2
    [ -f "$OUT/params" ] || die 2 "resume: no params in $OUT"
    SCENE=$(sed -n 's/^scene: //p' "$OUT/params")
    table_for "$SCENE" >/dev/null || die 2 "resume: unknown scene in $OUT/params"
    load_table "$SCENE"
    while IFS= read -r line; do
        k=${line%%: *}; v=${line#*: }
        [ "$k" = scene ] || P[$k]=$v
    done <"$OUT/params"
    parse_args "$@"
    STEP=$(sed -n 's/^step //p' "$OUT/checkpoint.h5" 2>/dev/null)
    STEP=${STEP:-0}
    [ -e "$OUT/summary.yaml" ] && echo "rerun after summary" >>"$OUT/fake-runs"
    echo "resume step $STEP" >>"$OUT/fake-runs"
    run_loop
fi

SCENE=$1; shift
table_for "$SCENE" >/dev/null || die 2 "unknown scene '$SCENE' (allowed: collision, incline, ramp, pile)"
if [ "${1:-}" = --describe ]; then describe "$SCENE"; exit 0; fi
if [ "${1:-}" = --help ]; then describe "$SCENE"; exit 0; fi
CHECK=0
if [ "${1:-}" = --check ]; then CHECK=1; shift; fi
OUT=""
load_table "$SCENE"
parse_args "$@"
[ "$CHECK" = 1 ] && exit 0
[ -n "$OUT" ] || die 2 "--out RUN_DIR is required"
mkdir -p "$OUT" || die 2 "--out $OUT: cannot create the run directory"
[ -e "$OUT/summary.yaml" ] && echo "rerun after summary" >>"$OUT/fake-runs"
{ echo "scene: $SCENE"; for k in "${!P[@]}"; do echo "$k: ${P[$k]}"; done | sort; } >"$OUT/params"
echo "fresh threads=${P[threads]} omp=${OMP_NUM_THREADS:-unset}" >>"$OUT/fake-runs"
STEP=0
run_loop

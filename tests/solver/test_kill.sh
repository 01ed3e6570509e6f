#!/usr/bin/env bash
# test_kill.sh: a run survives SIGKILL at any instant (DESIGN "restart is exact", schema/checkpoint-h5.md
# "replacement is atomic", docs/durability.md). A small incline writes a checkpoint after every sample
# (--checkpoint-every 0.001, i.e. every ~700 steps, so much of its time is spent writing checkpoint.h5); it is
# SIGKILLed at >= 24 moments drawn from a seeded bash RANDOM, each 2..30% of the uninterrupted run's measured
# wall time after a start (so that the kills land whatever the machine's speed: with fixed delays a fast
# machine finished most runs before their kill; the very first start dies after 2%, usually before any
# checkpoint), every fourth one aimed at a checkpoint write (the kill follows the appearance of this
# process's .checkpoint.h5.tmp.PID).
# After each kill the run is continued with `dem resume DIR`, which must run on (exit 0, or be killed
# again) or, only when no checkpoint was ever written, exit 2 naming DIR/checkpoint.h5; any other status
# (a crash signal, 1, 3, 75, or 2 while a checkpoint exists) fails. After every kill checkpoint.h5, when
# present, is complete (attribute complete = 1), its step never goes backwards, and at most one stale
# temporary file lies beside it (the next dem removes it). When an episode's run completes it must equal
# an uninterrupted run bit for bit (checkpoint.h5, result.h5, summary.yaml; test_ckpt_compare); a new
# episode starts until the kill count is reached, and the last one is resumed to completion.
# Scratch files live in a private temporary directory, removed at exit.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
DEM="$BUILD/dem"
CK="$BUILD/tests/test_ckpt_compare"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-kill.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
[ -x "$CK" ] || { fail "missing $CK (make BUILD=...)"; finish; exit 1; }

KILLS_WANTED=24
RANDOM=4242 # the kill moments are reproducible
ARGS=(incline --Lx 5 --Ly 5 --H 4 --sample-every 0.05 --Nc 5 --t-collapse 0.2 --window 0.2 --steady-tol 1
      --t-avg 1.5 --checkpoint-every 0.001 --t-max 3)

same_run() { # DIR_A DIR_B: final checkpoint, result.h5 and summary.yaml agree (wall time aside)
    local x='^(wall_s|particle_steps_per_s):'
    "$CK" cmp "$1/checkpoint.h5" "$2/checkpoint.h5" wall_s | head -5 | sed 's/^/    /'
    [ "${PIPESTATUS[0]}" -eq 0 ] || return 1
    "$CK" cmp "$1/result.h5" "$2/result.h5" wall_s particle_steps_per_s | head -5 | sed 's/^/    /'
    [ "${PIPESTATUS[0]}" -eq 0 ] || return 1
    diff <(grep -Ev "$x" "$1/summary.yaml") <(grep -Ev "$x" "$2/summary.yaml") >/dev/null
}

# --- the uninterrupted reference -----------------------------------------------------------------------------
# run twice: the kill moments scale with the faster of the two wall times (the first may pay for cold caches)
REF_US=
for r in ref ref2; do
    t0=$(date +%s%N)
    "$DEM" "${ARGS[@]}" --out "$TMP/$r" >"$TMP/$r.log" 2>&1
    check "uninterrupted run $r exits 0" test $? -eq 0
    us=$((($(date +%s%N) - t0) / 1000)) # wall time in microseconds, process start included
    [ -n "$REF_US" ] && [ "$REF_US" -le "$us" ] || REF_US=$us
done
check "two uninterrupted runs agree bit for bit" same_run "$TMP/ref" "$TMP/ref2"
delay() { # PERMILLE: sleep PERMILLE/1000 of the reference run's wall time (at least 1 ms)
    local us=$((REF_US * $1 / 1000))
    [ "$us" -ge 1000 ] || us=1000
    sleep "$(printf '%d.%06d' $((us / 1000000)) $((us % 1000000)))"
}
echo "    reference wall time $((REF_US / 1000)) ms; kills 2..30% of it after a start"
nck=$(grep -c '^checkpoint at' "$TMP/ref/log")
check "reference run wrote a checkpoint per sample ($nck)" test "$nck" -ge 50
echo "    reference: stage $("$CK" attr "$TMP/ref/checkpoint.h5" /scene/stage) at step $("$CK" attr "$TMP/ref/checkpoint.h5" /step)"

# --- kill, resume, kill ... ------------------------------------------------------------------------------------
kills=0 midwrite=0 episodes=0 completed=0 attempts=0 missing_ok=0
bad=() # one line per violation
while :; do
    episodes=$((episodes + 1))
    DIR="$TMP/ep$episodes"
    mkdir -p "$DIR"
    last_step=-1 next=fresh
    while :; do
        attempts=$((attempts + 1))
        had_ckpt=0
        [ -e "$DIR/checkpoint.h5" ] && had_ckpt=1
        if [ "$next" = resume ]; then cmd=(resume "$DIR"); else cmd=("${ARGS[@]}" --out "$DIR"); fi
        next=resume
        if [ "$kills" -ge "$KILLS_WANTED" ]; then # enough: let this one finish
            [ -e "$DIR/checkpoint.h5" ] || cmd=("${ARGS[@]}" --out "$DIR")
            "$DEM" "${cmd[@]}" >"$TMP/last.log" 2>&1; rc=$?
            [ "$rc" -eq 0 ] || bad+=("final dem ${cmd[*]} -> $rc: $(tail -1 "$TMP/last.log")")
            break
        fi
        "$DEM" "${cmd[@]}" >"$TMP/att.log" 2>&1 &
        pid=$!
        if [ "$attempts" -eq 1 ]; then
            delay 20 # the very first start dies young: before its first checkpoint, on most machines
        elif [ $((attempts % 4)) -eq 0 ]; then
            # aim at a checkpoint write: kill as soon as this process's temporary file appears
            while kill -0 "$pid" 2>/dev/null && [ ! -e "$DIR/.checkpoint.h5.tmp.$pid" ]; do :; done
        else
            delay $((20 + RANDOM % 281))
        fi
        kill -KILL "$pid" 2>/dev/null
        { wait "$pid"; } 2>/dev/null; rc=$?
        if [ "$rc" -eq 137 ]; then
            kills=$((kills + 1))
            [ -e "$DIR/.checkpoint.h5.tmp.$pid" ] && midwrite=$((midwrite + 1))
        elif [ "$rc" -eq 0 ]; then
            :
        elif [ "$rc" -eq 2 ] && [ "$had_ckpt" -eq 0 ] && [ "${cmd[0]}" = resume ] &&
            grep -q "$DIR/checkpoint.h5" "$TMP/att.log"; then
            missing_ok=$((missing_ok + 1)) # killed before the first checkpoint: clear refusal, start afresh
            next=fresh
        else
            bad+=("attempt $attempts: dem ${cmd[*]} -> status $rc: $(tail -1 "$TMP/att.log")")
        fi
        if [ -e "$DIR/checkpoint.h5" ]; then
            step=$("$CK" attr "$DIR/checkpoint.h5" /step) complete=$("$CK" attr "$DIR/checkpoint.h5" /complete)
            [ "$complete" = 1 ] || bad+=("attempt $attempts: checkpoint.h5 without complete = 1")
            [ "${step:--2}" -ge "$last_step" ] || bad+=("attempt $attempts: checkpoint step went back $last_step -> $step")
            last_step=${step:--2}
        fi
        ntmp=$(compgen -G "$DIR/.checkpoint.h5.tmp.*" | wc -l)
        [ "$ntmp" -le 1 ] || bad+=("attempt $attempts: $ntmp temporary checkpoint files")
        [ "$rc" -eq 0 ] && break
    done
    if [ -s "$DIR/summary.yaml" ]; then
        completed=$((completed + 1))
        same_run "$TMP/ref" "$DIR" || bad+=("episode $episodes: final state differs from the uninterrupted run")
    else
        bad+=("episode $episodes: no summary.yaml")
    fi
    left=$(compgen -G "$DIR/.checkpoint.h5.tmp.*" | wc -l)
    [ "$left" -eq 0 ] || bad+=("episode $episodes: $left stale temporary checkpoint files after completion")
    [ "$kills" -ge "$KILLS_WANTED" ] && break
    [ "$episodes" -ge 20 ] && { bad+=("20 episodes without $KILLS_WANTED kills"); break; }
done

echo "    $kills kills in $attempts starts over $episodes episode(s), $midwrite during a checkpoint write," \
    "$missing_ok refusal(s) before the first checkpoint"
check "at least $KILLS_WANTED SIGKILLs landed ($kills)" test "$kills" -ge "$KILLS_WANTED"
check "at least one SIGKILL landed during a checkpoint write ($midwrite)" test "$midwrite" -ge 1
check "every episode ran to completion ($completed of $episodes)" test "$completed" -eq "$episodes"
for b in "${bad[@]}"; do echo "    $b"; done
check "no crash, no unusable checkpoint, no garbage; every completed run equals the uninterrupted one" \
    test "${#bad[@]}" -eq 0

finish

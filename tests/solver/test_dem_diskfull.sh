#!/usr/bin/env bash
# test_dem_diskfull.sh: a full disk under a running `dem` (issue 9, hardening). The run directory lives on a
# small tmpfs of its own; stdout/stderr go elsewhere.
#
# A. The disk fills while a pile runs (dem is stopped with SIGSTOP once its first checkpoint exists, the
#    tmpfs is filled with dd up to 3 free pages, dem continues): its next checkpoint write fails part-way
#    (with HDF5 writing to the disk itself, such a failure crashed dem at exit, SIGSEGV). Expected: exit 1
#    (EXIT_IO, solver/params.h: an I/O failure is one of dem-cli.md's "other" statuses, which sweep
#    retries from the last checkpoint), a last stderr line naming checkpoint.h5 and "No space left on
#    device", the previous checkpoint.h5 complete and readable, no temporary file, no result.h5, no
#    summary.yaml. `dem resume` on the still-full disk fails the same way and leaves checkpoint.h5 as it
#    was (same SHA-256). Once space is freed, `dem resume DIR` finishes and checkpoint.h5, result.h5 and
#    summary.yaml equal an uninterrupted run's bit for bit (wall_s, particle_steps_per_s aside; compared
#    with test_ckpt_compare as in test_restart.sh).
# B. The disk has room for the final checkpoint but not for result.h5 (B1), or for both but not for
#    summary.yaml (B2): the space is sized from a calibration run of the same command in the same directory
#    on the empty tmpfs (page counts of its files; the run is deterministic). Expected: exit 1 naming the
#    file and ENOSPC, no half-written result.h5 (B1: none; B2: a complete one equal to the reference),
#    no summary.yaml, no temporary file; after freeing space `dem resume` finishes bit-identical.
# C. A full disk when the run starts: writing params fails with exit 1 (not 2, bad input: sweep would never
#    retry), the message naming the file and ENOSPC.
# Needs permission to mount a tmpfs (root in CI); skipped otherwise. About 10 s.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
DEM="$BUILD/dem"
CK="$BUILD/tests/test_ckpt_compare"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-diskfull.XXXXXX")
DISK="$TMP/disk"
mkdir "$DISK"
if ! why=$(mount -t tmpfs -o size=4m tmpfs "$DISK" 2>&1); then
    echo "cannot mount a tmpfs here (${why:-not root?}): full-disk test skipped"
    echo "0 passed, 0 failed, 1 skipped"
    rm -rf "$TMP"
    exit 0
fi
DEMPID=
trap '[ -n "$DEMPID" ] && kill -KILL "$DEMPID" 2>/dev/null; cd /; umount "$DISK" 2>/dev/null; rm -rf "$TMP"' EXIT
[ -x "$CK" ] || { fail "missing $CK (make BUILD=...)"; finish; exit 1; }

attr() { "$CK" attr "$1" "$2" 2>/dev/null; }
# free pages (4 KiB) on the tmpfs; pages FILE: pages a file occupies there
avail() { df -B4096 --output=avail "$DISK" | tail -1 | tr -d ' '; }
pages() { echo $(( ($(stat -c %b "$1") * 512 + 4095) / 4096 )); }
# fill_to N: leave exactly N free pages (fill_to 0: a full disk)
fill_to() {
    local a; a=$(avail)
    [ "$a" -gt "$1" ] && dd if=/dev/zero of="$DISK/fill.$RANDOM" bs=4096 count=$((a - $1)) 2>/dev/null
    [ "$(avail)" -eq "$1" ]
}
unfill() { rm -f "$DISK"/fill.*; }
ntemps() { ls -a "$1" | grep -c '\.tmp\.'; }
source "$COHESIM_ROOT/tests/solver/runcompare.sh"   # same_h5, same_summary, same_run
# enospc_msg ERRFILE NAME: the last stderr line names NAME and the system's reason
enospc_msg() {
    local last; last=$(tail -1 "$1")
    echo "    stderr: $last"
    [[ "$last" == *"$2"* && "$last" == *"No space left on device"* ]]
}

# ---- A: the disk fills between two checkpoints ----
PILE=(pile --Lx 5 --Ly 5 --H 4 --seed 7 --t-max 20 --checkpoint-every 0.5)
"$DEM" "${PILE[@]}" --out "$TMP/refA" >"$TMP/refA.out" 2>&1
check "A: uninterrupted reference run exits 0" [ $? -eq 0 ]

RUN="$DISK/a"
"$DEM" "${PILE[@]}" --out "$RUN" >"$TMP/a.out" 2>"$TMP/a.err" &
DEMPID=$!
for ((i = 0; i < 3000; i++)); do [ -e "$RUN/checkpoint.h5" ] && break; sleep 0.01; done
kill -STOP "$DEMPID" 2>/dev/null
check "A: dem had written its first checkpoint and was still running when stopped" \
    bash -c "[ -e '$RUN/checkpoint.h5' ] && kill -0 $DEMPID && [ ! -e '$RUN/summary.yaml' ]"
check "A: the disk filled (dd) but for 3 pages: the next checkpoint write fails part-way" fill_to 3
kill -CONT "$DEMPID"
wait "$DEMPID"; rc=$?
DEMPID=
check "A: a checkpoint write on the full disk ends the run with exit 1 (I/O failure; got $rc)" [ $rc -eq 1 ]
check "A: the message names checkpoint.h5 and ENOSPC" enospc_msg "$TMP/a.err" "$RUN/checkpoint.h5"
check "A: no temporary file left, no result.h5, no summary.yaml" \
    bash -c "[ $(ntemps "$RUN") -eq 0 ] && [ ! -e '$RUN/result.h5' ] && [ ! -e '$RUN/summary.yaml' ]"
step=$(attr "$RUN/checkpoint.h5" /step)
final=$(attr "$TMP/refA/checkpoint.h5" /step)
check "A: the previous checkpoint is complete and readable (step $step of $final)" \
    bash -c "[ '$(attr "$RUN/checkpoint.h5" /complete)' = 1 ] && [ -n '$step' ] && [ '$step' -gt 0 ] && [ '$step' -lt '$final' ]"
sum0=$(sha256sum "$RUN/checkpoint.h5")
"$DEM" resume "$RUN" >"$TMP/a2.out" 2>"$TMP/a2.err"; rc=$?
check "A: resume on the still-full disk: exit 1 (got $rc), checkpoint.h5 unchanged, no temporary file" \
    bash -c "[ $rc -eq 1 ] && [ '$(sha256sum "$RUN/checkpoint.h5")' = '$sum0' ] && [ $(ntemps "$RUN") -eq 0 ] && [ ! -e '$RUN/summary.yaml' ]"
check "A: ... and says why" enospc_msg "$TMP/a2.err" "checkpoint.h5"
unfill
"$DEM" resume "$RUN" >"$TMP/a3.out" 2>&1; rc=$?
check "A: after freeing space, dem resume finishes (exit $rc)" [ $rc -eq 0 ]
check "A: the resumed run equals the uninterrupted one bit for bit" same_run "$TMP/refA" "$RUN"
check "A: no temporary file left" [ "$(ntemps "$RUN")" -eq 0 ]
rm -rf "$RUN"

# ---- B: room for the final checkpoint, not for result.h5 / summary.yaml ----
ONE=(pile --Lx 5 --Ly 5 --H 4 --seed 7 --t-max 3 --checkpoint-every 100) # the final checkpoint only
RUN="$DISK/b"
"$DEM" "${ONE[@]}" --out "$RUN" >"$TMP/cal.out" 2>&1
check "B: calibration run on the empty tmpfs exits 0" [ $? -eq 0 ]
np=$(pages "$RUN/params") nl=$(pages "$RUN/log") nc=$(pages "$RUN/checkpoint.h5") nr=$(pages "$RUN/result.h5")
echo "info pages: params $np, log $nl, checkpoint $nc, result $nr, summary $(pages "$RUN/summary.yaml")"
cp -a "$RUN" "$TMP/refB"
rm -rf "$RUN"

for case in result summary; do
    if [ $case = result ]; then room=$((np + nl + nc + nr - 1)) name=result.h5; else room=$((np + nl + nc + nr)) name=summary.yaml; fi
    check "B/$case: disk filled to $room free pages" fill_to $room
    "$DEM" "${ONE[@]}" --out "$RUN" >"$TMP/b.out" 2>"$TMP/b.err"; rc=$?
    check "B/$case: exit 1 (got $rc)" [ $rc -eq 1 ]
    check "B/$case: the message names $name and ENOSPC" enospc_msg "$TMP/b.err" "$RUN/$name"
    check "B/$case: final checkpoint complete, no summary.yaml, no temporary file" \
        bash -c "[ '$(attr "$RUN/checkpoint.h5" /complete)' = 1 ] && [ ! -e '$RUN/summary.yaml' ] && [ $(ntemps "$RUN") -eq 0 ]"
    if [ $case = result ]; then
        check "B/result: no result.h5" [ ! -e "$RUN/result.h5" ]
    else
        check "B/summary: result.h5 is complete and equals the reference's" \
            same_h5 "$TMP/refB/result.h5" "$RUN/result.h5" wall_s particle_steps_per_s
    fi
    unfill
    "$DEM" resume "$RUN" >"$TMP/b2.out" 2>&1; rc=$?
    check "B/$case: after freeing space, dem resume finishes (exit $rc)" [ $rc -eq 0 ]
    check "B/$case: the resumed run equals the uninterrupted one bit for bit" same_run "$TMP/refB" "$RUN"
    check "B/$case: no temporary file left" [ "$(ntemps "$RUN")" -eq 0 ]
    rm -rf "$RUN"
done

# ---- C: a full disk before the run starts: an I/O failure (retried by sweep), not bad input ----
check "C: disk full" fill_to 0
"$DEM" "${ONE[@]}" --out "$DISK/c" >"$TMP/c.out" 2>"$TMP/c.err"; rc=$?
check "C: writing params on a full disk: exit 1, not 2 (got $rc)" [ $rc -eq 1 ]
check "C: the message names params and ENOSPC" enospc_msg "$TMP/c.err" "$DISK/c/.params.tmp."
check "C: nothing left but the empty directory" [ -z "$(ls -A "$DISK/c")" ]
unfill
finish

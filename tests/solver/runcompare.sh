# tests/solver/runcompare.sh: compare two dem run directories bit for bit (source it after tests/lib.sh;
# needs CK = the test_ckpt_compare binary and TMP = a scratch directory).
# same_h5 A B [ATTR...]: two HDF5 files agree on every dataset and attribute but the named ones.
same_h5() {
    "$CK" cmp "$@" >"$TMP/cmp.out" 2>&1; local rc=$?
    sed 's/^/    /' "$TMP/cmp.out" | head -20
    return $rc
}
# same_summary A B: the summary.yaml files agree on every key but wall_s and particle_steps_per_s.
same_summary() {
    local x='^(wall_s|particle_steps_per_s):'
    [ -s "$1" ] && [ -s "$2" ] || { echo "    missing summary"; return 1; }
    diff <(grep -Ev "$x" "$1") <(grep -Ev "$x" "$2") | head -10 | sed 's/^/    /'
    [ "${PIPESTATUS[0]}" -eq 0 ]
}
# same_run DIR_A DIR_B: final checkpoint, result.h5 and summary.yaml of two run directories agree.
same_run() {
    same_h5 "$1/checkpoint.h5" "$2/checkpoint.h5" wall_s &&
        same_h5 "$1/result.h5" "$2/result.h5" wall_s particle_steps_per_s &&
        same_summary "$1/summary.yaml" "$2/summary.yaml"
}

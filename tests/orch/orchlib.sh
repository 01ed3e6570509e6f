# tests/orch/orchlib.sh: helpers for the orchestrator's shell tests (source after tests/lib.sh).
# Every test works in its own scratch directory under /tmp and uses the fake solver, never build/dem.
SWEEP="$BUILD/sweep"
FAKE="$COHESIM_ROOT/tests/orch/fake-dem.sh"
export COHESIM_DEM="$FAKE"
export SWEEP_BUSY_TIMEOUT_MS=${SWEEP_BUSY_TIMEOUT_MS:-5000}
SCRATCH=$(mktemp -d "/tmp/sweep-test-$(basename "$0" .sh)-XXXXXX")
# The tests expect the 2 cores of the development and CI machines (-j 2 gives each job 1 thread, -j 1 one
# job of 2 threads when widened...). On a host with more, this shell and all it starts are pinned to the
# first two CPUs of its affinity mask, so that sweep counts 2 cores there too.
first_two_cpus() { # LIST ("0-3,8,10-11" as taskset -pc prints it): its first two CPUs, "0,1"
    echo "$1" | awk -F, '{ for (i = 1; i <= NF && n < 2; i++) { m = split($i, e, "-"); hi = (m > 1) ? e[2] : e[1]
        for (x = e[1] + 0; x <= hi + 0 && n < 2; x++) c[++n] = x } } END { print c[1] "," c[2] }'
}
if command -v taskset >/dev/null && [ "$(nproc)" -gt 2 ]; then
    taskset -pc "$(first_two_cpus "$(taskset -pc $$ | sed 's/.*: //')")" $$ >/dev/null
fi
# kill_run_groups RUNS_DIR...: SIGKILL the process group of every run directory whose lock is held. A held
# lock proves the group is still ours (the shim or its dem lives, so the group id cannot have been reused).
kill_run_groups() {
    local d f g
    for d in "$@"; do
        for f in "$d"/*/.sweep/attempt-*.start; do
            [ -f "$f" ] || continue
            flock -n "$(dirname "$f")/lock" true 2>/dev/null && continue
            g=$(sed -n 's/^pgid //p' "$f")
            [ -n "$g" ] && [ "$g" -gt 1 ] && kill -KILL -- "-$g" 2>/dev/null
        done
    done
    return 0
}
cleanup_scratch() {
    # stop what this test left running (the process groups its shims recorded), then remove the scratch dir
    kill_run_groups "$SCRATCH"/*.runs "$SCRATCH"/*/*.runs
    rm -rf "$SCRATCH"
}
trap cleanup_scratch EXIT
cd "$SCRATCH" || exit 1

q() { "$SWEEP" query --db "${DB:-campaign.db}" "$1"; }   # q "SQL": rows, '|' separated
qok() { q "$1" >/dev/null; }                               # the query runs
has() { local out; out=$("${@:2}"); [[ $out == *"$1"* ]] || { echo "  (got: $out)"; return 1; }; } # has TEXT CMD...

# reference_run RUN_DIR OUT: run the fake solver uninterrupted on the parameters recorded in RUN_DIR/params
reference_run() {
    local args=() k v scene
    scene=$(sed -n 's/^scene: //p' "$1/params")
    while IFS= read -r line; do
        k=${line%%: *}; v=${line#*: }
        case "$k" in scene|fake-mode) ;; *) args+=("--$k" "$v") ;; esac
    done <"$1/params"
    "$FAKE" "$scene" --out "$2" "${args[@]}" >/dev/null 2>&1
}

# count_overlap TRACE: the largest number of fake dem processes alive at once, from start/end lines
count_overlap() {
    awk '{ print $2, ($1 == "start") ? 1 : -1 }' "$1" | sort -n -k1,1 -k2,2 |
        awk '{ n += $2; if (n > m) m = n } END { print m + 0 }'
}

# wait_for CMD...: poll up to 20 s for a command to succeed
wait_for() {
    local i
    for i in $(seq 1 200); do "$@" && return 0; sleep 0.1; done
    return 1
}

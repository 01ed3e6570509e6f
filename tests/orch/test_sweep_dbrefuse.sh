#!/usr/bin/env bash
# Databases sweep must refuse, through the real binary: the commands that open a database (run, resume,
# aggregate, plan, status, query for every case; add, cancel, retry, report for a few) against
#   (a) files that are not ours: another application's SQLite database (with and without an application_id),
#       a text file, 8 KiB of (seeded) random bytes;
#   (b) a sweep database with a newer schema version (user_version bumped);
#   (c) a read-only database file, and a writable file in a read-only directory (no -wal/-shm can be made);
#   (d) a damaged sweep database: 64 bytes overwritten at the start of its middle page, truncated to half
#       its bytes, truncated to half its pages.
# Expected: exit 3 with exactly one line on stderr that names the file and the reason; for (c), the reading
# commands (plan, status, query, report) work and the writing ones are refused. In every case the file is
# left byte-identical (sha256) and its directory holds nothing new (no -wal, -shm, -journal, run directory).
# A control row (an intact database) shows the reading commands leave no trace either.
# Read-only needs care as root (chmod does not stop root): chattr +i where the file system supports it,
# else a read-only bind mount in a private mount namespace (unshare -m), else those cases are skipped.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"
T_SKIP=0
skipped() { T_SKIP=$((T_SKIP + 1)); echo "skip $*"; }
if ! command -v sqlite3 >/dev/null || ! command -v perl >/dev/null; then
    echo "skip: sqlite3 and perl are needed to build the bad databases (apt-get install sqlite3)"
    echo "0 passed, 0 failed, 1 skipped"
    exit 0
fi

# ---- a real sweep database (jobs, attempts, results, analysis tables) to copy and damage ----
cat >c.yaml <<'Y'
campaign: refuse
scene: incline
params: {theta: 24, H: 10, fake-steps: 1}
axes:
  Nc: [0, 10, 20, 30]
Y
"$SWEEP" run c.yaml --db base.db -q >base.out 2>&1; rc=$?
"$SWEEP" aggregate --db base.db >>base.out 2>&1
check "a real sweep database to start from (run exit $rc)" [ $rc -eq 0 -a "$(DB=base.db q "SELECT count(*) FROM jobs WHERE state = 'done'")" = 4 ]
PS=$(sqlite3 base.db "PRAGMA page_size")
NP=$(sqlite3 base.db "PRAGMA page_count")
SZ=$(stat -c %s base.db)
rm -rf base.db-wal base.db-shm base.runs
check "base database: $NP pages of $PS bytes, nothing beside it" [ "$SZ" = $((NP * PS)) -a ! -e base.db-wal ]

# The table runs about a hundred commands; a solver that only answers --version and --describe (the fake
# solver's own answers, so job identities are unchanged) keeps it fast. Nothing here needs a run.
"$FAKE" --version >version.txt
"$FAKE" incline --describe >describe.txt
cat >mini-dem <<M
#!/bin/sh
case "\$1 \${2-}" in
    "--version "*) cat "$SCRATCH/version.txt" ;;
    "incline --describe") cat "$SCRATCH/describe.txt" ;;
    *) echo "mini-dem: no runs here (\$*)" >&2; exit 2 ;;
esac
M
chmod +x mini-dem
export COHESIM_DEM="$SCRATCH/mini-dem"

# ---- the read-only mechanism ----
RO_HOW=${SWEEP_TEST_RO-}  # SWEEP_TEST_RO=chattr|mount|chmod forces a mechanism (to test the test)
mkdir probe && : >probe/f
if [ -n "$RO_HOW" ]; then
    :
elif [ "$(id -u)" != 0 ]; then
    RO_HOW=chmod
elif chattr +i probe/f 2>/dev/null; then
    chattr -i probe/f
    RO_HOW=chattr
elif unshare -m sh -c 'mount --bind probe probe && mount -o remount,bind,ro probe && ! : 2>/dev/null >probe/f' 2>/dev/null; then
    RO_HOW=mount
fi
rm -rf probe
echo "read-only mechanism: ${RO_HOW:-none (running as root, no chattr +i here, no private mount namespace)}"
ro_on() { # case dir
    case "$RO_HOW:$1" in
        chattr:ro-file) chattr +i "d-$1/x.db" ;;
        chattr:ro-dir) chattr +i "d-$1" ;;
        chmod:ro-file) chmod 0444 "d-$1/x.db" ;;
        chmod:ro-dir) chmod 0555 "d-$1" ;;
    esac
}
ro_off() {
    case "$RO_HOW:$1" in
        chattr:ro-file) chattr -i "d-$1/x.db" ;;
        chattr:ro-dir) chattr -i "d-$1" ;;
        chmod:ro-file) chmod 0644 "d-$1/x.db" ;;
        chmod:ro-dir) chmod 0755 "d-$1" ;;
    esac
    return 0
}
cleanup_ro() {
    ro_off ro-file 2>/dev/null
    ro_off ro-dir 2>/dev/null
    cleanup_scratch
}
trap cleanup_ro EXIT

# ---- the cases: name, then how the file is made from base.db (in d-NAME/x.db) ----
make_case() { # name
    local d="d-$1" f="d-$1/x.db" mid
    rm -rf "$d"
    mkdir "$d"
    case "$1" in
        foreign-app) sqlite3 "$f" "PRAGMA application_id = 1234; CREATE TABLE notes(t); INSERT INTO notes VALUES ('x')" ;;
        foreign-plain) sqlite3 "$f" "CREATE TABLE notes(t); INSERT INTO notes VALUES ('not sweep')" ;;
        text) printf 'campaign notes\nNc 0 10 20\nthis is a text file, not a database\n' >"$f" ;;
        random) perl -e 'srand(7); print map { chr(int(rand(256))) } 1 .. 8192' >"$f" ;;
        newer) cp base.db "$f" && sqlite3 "$f" "PRAGMA user_version = 7" ;;
        ro-file | ro-dir | intact) cp base.db "$f" ;;
        damaged-mid)
            cp base.db "$f"
            mid=$((NP / 2 * PS))
            perl -e 'print "\xa5" x 64' | dd of="$f" bs=1 seek=$mid conv=notrunc status=none ;;
        truncated-half) cp base.db "$f" && truncate -s $((SZ / 2)) "$f" ;;
        truncated-pages) cp base.db "$f" && truncate -s $((NP / 2 * PS)) "$f" ;;
    esac
    rm -f "$f-wal" "$f-shm" # what the sqlite3 tool may leave; the case starts with the file alone
    SUM0[$1]=$(sha256sum <"$f")
}
declare -A SUM0
WRITERS="run resume aggregate"
READERS="plan status query"
run_cmd() { # command db: stdout/stderr to out/err; returns sweep's status
    local cmd=$1 db=$2 pre=()
    if [ "$RO_HOW" = mount ] && [ -n "$RO_DIR" ]; then
        pre=(unshare -m sh -c 'd=$1; shift; mount --bind "$d" "$d" && mount -o remount,bind,ro "$d" && exec "$@"' sh "$RO_DIR")
    fi
    case "$cmd" in
        run) "${pre[@]}" "$SWEEP" run c.yaml --db "$db" -q ;;
        add) "${pre[@]}" "$SWEEP" add c.yaml --db "$db" ;;
        resume) "${pre[@]}" "$SWEEP" resume --db "$db" -q ;;
        aggregate) "${pre[@]}" "$SWEEP" aggregate --db "$db" ;;
        cancel) "${pre[@]}" "$SWEEP" cancel --all --db "$db" ;;
        retry) "${pre[@]}" "$SWEEP" retry --failed --db "$db" ;;
        plan) "${pre[@]}" "$SWEEP" plan c.yaml --db "$db" ;;
        status) "${pre[@]}" "$SWEEP" status --db "$db" ;;
        query) "${pre[@]}" "$SWEEP" query --db "$db" "SELECT count(*) FROM jobs" ;;
        report) "${pre[@]}" "$SWEEP" report --db "$db" --out "rep-$CASE" ;;
    esac >out 2>err
}
# Process creation is slow on a loaded machine, so the per-command checks spawn only sweep and sha256sum:
# stderr is read with mapfile, the directory listed with a glob.
shopt -s dotglob nullglob
listing() { local f=("$1"/*); echo "${f[*]}"; }
refused() { # rc why file: exit 3, one line on stderr naming the file and matching why
    [ "$1" -eq 3 ] && [ "${#ERR[@]}" -eq 1 ] && [[ ${ERR[0]} == *"$3"* ]] && [[ ${ERR[0]} =~ $2 ]]
}
# expect CASE CMD REGEX: REGEX empty means the command must succeed
expect() {
    local case=$1 cmd=$2 why=$3 f="d-$1/x.db" rc sum0 ls0
    sum0=${SUM0[$case]}
    ls0=$(listing "d-$case")
    CASE=$case
    run_cmd "$cmd" "$f"
    rc=$?
    mapfile -t ERR <err
    if [ -z "$why" ]; then
        check "$case / $cmd: works (exit $rc)" [ $rc -eq 0 ]
    else
        check "$case / $cmd: exit 3 and one line naming $f and /$why/ (exit $rc, ${#ERR[@]} line(s): ${ERR[0]:0:200})" \
            refused $rc "$why" "$f"
    fi
    local ls1
    ls1=$(listing "d-$case")
    check "$case / $cmd: the file is byte-identical and nothing appeared beside it ($ls1)" \
        [ "$(sha256sum <"$f")" = "$sum0" -a "$ls1" = "$ls0" ]
}

table() { # case regex-for-writers regex-for-readers
    local cmd
    for cmd in $WRITERS; do expect "$1" "$cmd" "$2"; done
    for cmd in $READERS; do expect "$1" "$cmd" "$3"; done
}

RO_DIR=""
for c in foreign-app foreign-plain text random newer damaged-mid truncated-half truncated-pages intact; do
    make_case "$c"
done
table foreign-app "not a sweep database \(an SQLite database of another application" "not a sweep database"
table foreign-plain "not a sweep database" "not a sweep database"
table text "not an SQLite database" "not an SQLite database"
table random "not an SQLite database" "not an SQLite database"
table newer "schema version 7, newer than this sweep understands" "schema version 7, newer"
table damaged-mid "is damaged \(SQLite quick_check: " "is damaged"
table truncated-half "damaged or truncated|is truncated" "damaged or truncated|is truncated"
table truncated-pages "is truncated \([0-9]+ bytes; its header says $NP pages" "is truncated"
for cmd in $READERS report; do expect intact "$cmd" ""; done
# the other commands open the database the same way (add as run; cancel and retry as resume; report as status)
for c in foreign-plain newer damaged-mid; do
    why=$(case $c in foreign-plain) echo "not a sweep database" ;; newer) echo "newer than this sweep" ;; *) echo "is damaged" ;; esac)
    for cmd in add cancel retry report; do expect "$c" "$cmd" "$why"; done
done

if [ -z "$RO_HOW" ]; then
    skipped "ro-file, ro-dir: as root without chattr +i or a private mount namespace, nothing makes a file read-only"
else
    make_case ro-file
    make_case ro-dir
    if [ "$RO_HOW" = mount ]; then # the bind mount makes the file and its directory read-only together
        RO_DIR=d-ro-file table ro-file "read-only" ""
        RO_DIR=d-ro-dir table ro-dir "read-only|not writable" ""
        RO_DIR=d-ro-file expect ro-file cancel "read-only"
        RO_DIR=d-ro-file expect ro-file report ""
    else
        ro_on ro-file
        table ro-file "cannot write d-ro-file/x.db: .*read-only" ""
        expect ro-file cancel "cannot write d-ro-file/x.db: .*read-only"
        expect ro-file report ""
        ro_off ro-file
        ro_on ro-dir
        table ro-dir "its directory d-ro-dir is not writable" ""
        ro_off ro-dir
    fi
fi
# and the writers really write where they may: the intact copy is accepted by every writer
for cmd in $WRITERS add cancel retry; do
    CASE=intact
    run_cmd "$cmd" d-intact/x.db
    rc=$?
    check "intact / $cmd: accepted (exit $rc)" [ $rc -eq 0 ]
done
echo "$T_PASS passed, $T_FAIL failed, $T_SKIP skipped"
[ "$T_FAIL" -eq 0 ]

# tests/lib.sh: helpers for shell tests (source it). ok/fail/skip count; finish prints "N passed, N failed"
# (", N skipped" added when something was skipped).
T_PASS=0; T_FAIL=0; T_SKIP=0
ok()   { T_PASS=$((T_PASS + 1)); echo "ok   $*"; }
fail() { T_FAIL=$((T_FAIL + 1)); echo "FAIL $*"; }
skip() { T_SKIP=$((T_SKIP + 1)); echo "skip $*"; }
check() { # check "description" command...   (passes when the command succeeds)
    local what=$1; shift
    if "$@"; then ok "$what"; else fail "$what"; fi
}
finish() {
    if [ "$T_SKIP" -gt 0 ]; then echo "$T_PASS passed, $T_FAIL failed, $T_SKIP skipped"
    else echo "$T_PASS passed, $T_FAIL failed"; fi
    [ "$T_FAIL" -eq 0 ]
}
# require_tool CMD WHY: without CMD on PATH, report the whole test as one skip (with WHY) and exit 0.
require_tool() {
    command -v "$1" >/dev/null 2>&1 && return 0
    echo "$1 not found ($2): skipped"
    echo "0 passed, 0 failed, 1 skipped"
    exit 0
}

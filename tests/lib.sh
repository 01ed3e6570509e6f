# tests/lib.sh: helpers for shell tests (source it). ok/fail count; finish prints "N passed, N failed".
T_PASS=0; T_FAIL=0
ok()   { T_PASS=$((T_PASS + 1)); echo "ok   $*"; }
fail() { T_FAIL=$((T_FAIL + 1)); echo "FAIL $*"; }
check() { # check "description" command...   (passes when the command succeeds)
    local what=$1; shift
    if "$@"; then ok "$what"; else fail "$what"; fi
}
finish() { echo "$T_PASS passed, $T_FAIL failed"; [ "$T_FAIL" -eq 0 ]; }

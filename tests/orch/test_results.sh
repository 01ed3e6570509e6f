#!/usr/bin/env bash
# docs/results.md is the reproduction's record: every number and table in it is a query of docs/results.md.in
# on the shipped database docs/results/paper.sql.gz (issue 10: "a test that rebuilds the report from the
# shipped database and checks that the stated numbers are the ones the database gives"). This test
#  1. checks `sweep render` itself on that database: values, tables, NULLs, and every way a template can be
#     wrong (each refused with exit 2, the template line, and nothing written);
#  2. rebuilds everything with scripts/results.sh into a scratch directory and compares results.md byte for
#     byte with the committed one, and every figure's gnuplot script (its data inline) with the committed one;
#  3. checks that every figure results.md shows is committed, and that README's example queries on the
#     reproduction database return rows.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"   # a scratch directory of its own
require_tool sqlite3 "restores the shipped export"
dump="$COHESIM_ROOT/docs/results/paper.sql.gz"
check "the export docs/results/paper.sql.gz is shipped" test -s "$dump"
gzip -dc "$dump" | sqlite3 r.db
check "the export restores into a database sweep opens" "$BUILD/sweep" status --db r.db -q
n_jobs=$(sqlite3 r.db "SELECT count(*) FROM jobs WHERE state = 'done'")
check "the export holds done jobs ($n_jobs)" test "$n_jobs" -gt 0

# --- 1. sweep render
render() { "$BUILD/sweep" render "$1" --db r.db "${@:2}"; }
printf 'n = {{= SELECT count(*) FROM jobs WHERE state = '"'"'done'"'"' }}.\n' > v.in
check "a value placeholder gives the query's value" test "$(render v.in)" = "n = $n_jobs."
printf 'x {{= SELECT NULL }} y\n' > null.in
check "NULL prints as an em dash" test "$(render null.in)" = "x — y"
printf '{{table SELECT 1 AS a, '"'"'p|q'"'"' AS b UNION ALL SELECT 2, NULL}}\n' > t.in
expect=$'| a | b |\n| --- | --- |\n| 1 | p\\|q |\n| 2 | — |'
check "a table placeholder gives a Markdown table ('|' escaped, NULL as —)" test "$(render t.in)" = "$expect"
printf '{{table SELECT 1 AS a, 2 AS b WHERE 0}}\n' > t0.in
check "a table without rows says so" test "$(render t0.in)" = $'| a | b |\n| --- | --- |\n| (no rows) | |'
printf 'multi\n{{table SELECT a\n FROM (SELECT 7 AS a)\n}}\n' > ml.in
check "a placeholder may span lines" test "$(render ml.in)" = $'multi\n| a |\n| --- |\n| 7 |'

bad_case() { # bad_case NAME TEMPLATE-TEXT EXPECTED-LINE EXPECTED-WORDS
    printf '%b' "$2" > "bad-$1.in"
    rm -f out.md
    local msg st
    msg=$(render "bad-$1.in" --out out.md 2>&1 >/dev/null); st=$?
    if [ "$st" -eq 2 ] && [[ "$msg" == *"bad-$1.in:$3:"* ]] && [[ "$msg" == *"$4"* ]] && [ ! -e out.md ]; then
        ok "refused ($1): exit 2, line $3, '$4', nothing written"
    else
        fail "refused ($1): exit $st, message '$msg', out.md $( [ -e out.md ] && echo written || echo absent)"
    fi
}
bad_case norow 'a\nb {{= SELECT 1 WHERE 0 }}\n' 2 "no row"
bad_case tworows '{{= SELECT 1 UNION ALL SELECT 2 }}\n' 1 "more than one row"
bad_case twocols '\n\n{{= SELECT 1, 2 }}\n' 3 "one column"
bad_case unclosed 'x\n{{= SELECT 1\n' 2 "without a closing"
bad_case unknown '{{ SELECT 1 }}\n' 1 "starts with"
bad_case sqlerror '{{= SELECT nope FROM jobs }}\n' 1 "no such column"
bad_case twostatements '{{= SELECT 1; SELECT 2 }}\n' 1 "more than one SQL statement"
bad_case trailinggarbage '{{= SELECT 1; garbage }}\n' 1 "more than one SQL statement"
printf 'x {{= SELECT 3; -- a comment\n }}\n' > comment.in
check "a trailing comment after the statement is allowed" test "$(render comment.in)" = "x 3"
bad_case write '{{= DELETE FROM jobs RETURNING 1 }}\n' 1 "readonly"
check "the write attempt changed nothing" test "$(sqlite3 r.db "SELECT count(*) FROM jobs WHERE state = 'done'")" = "$n_jobs"
"$BUILD/sweep" render missing.in --db r.db >/dev/null 2>err.txt
check "a missing template: exit 2 naming it" test $? -eq 2 -a -n "$(grep missing.in err.txt)"

# --- 2. rebuild from the shipped export and compare
bash "$COHESIM_ROOT/scripts/results.sh" --build "$BUILD" --out rebuilt >rebuild.log 2>&1
check "scripts/results.sh rebuilds the report from the export (exit 0)" test $? -eq 0
if cmp -s rebuilt/results.md "$COHESIM_ROOT/docs/results.md"; then
    ok "docs/results.md is exactly what the shipped database gives"
else
    fail "docs/results.md differs from its rebuild (scripts/results.sh; first differences below)"
    diff "$COHESIM_ROOT/docs/results.md" rebuilt/results.md | head -20
fi
n_gp=0
for gp in rebuilt/results/report/*.gp; do
    [ -e "$gp" ] || continue
    n_gp=$((n_gp + 1))
    name=$(basename "$gp")
    check "figure data $name matches the committed docs/results/report/$name" \
        cmp -s "$gp" "$COHESIM_ROOT/docs/results/report/$name"
done
check "the rebuild drew figures ($n_gp)" test "$n_gp" -gt 0
committed=$(cd "$COHESIM_ROOT/docs/results/report" 2>/dev/null && ls -- *.gp | sort | tr '\n' ' ')
rebuilt=$(cd rebuilt/results/report && ls -- *.gp | sort | tr '\n' ' ')
check "the committed figures are the rebuilt set (no stale figure left)" test "$committed" = "$rebuilt"

# README's example queries on the reproduction run on the rebuilt database and return rows
n_q=0
while IFS= read -r sql; do
    n_q=$((n_q + 1))
    rows=$(sqlite3 "$BUILD/results/paper.db" "$sql" 2>&1); st=$?
    if [ $st -eq 0 ] && [ -n "$rows" ]; then ok "README query returns rows: $sql"
    else fail "README query returns rows: $sql (exit $st: ${rows:0:200})"; fi
done < <(grep -o 'sqlite3 build/results/paper\.db "[^"]*"' "$COHESIM_ROOT/README.md" |
         sed 's/^sqlite3 build\/results\/paper\.db "//; s/"$//' | sort -u)
check "README holds example queries on the reproduction ($n_q)" test "$n_q" -ge 1

# --- the yield criterion's table measures dem's own yield points again: at plug_frac 0.05, dem's threshold,
# it must give dem's h_c and yield stresses for every job, and the comparison's numbers (docs/analysis.md)
db="$BUILD/results/paper.db"
n_yc=$(sqlite3 "$db" "SELECT count(*) FROM yield_criterion_jobs WHERE plug_frac = 0.05 AND status = 'ok'")
n_same=$(sqlite3 "$db" "SELECT count(*) FROM yield_criterion_jobs y JOIN job_analysis j ON j.job_id = y.job_id
  JOIN (SELECT DISTINCT job_id, h_c, yield_sigma FROM job_results) r ON r.job_id = y.job_id
  WHERE y.plug_frac = 0.05 AND y.status = 'ok' AND abs(y.h_c - r.h_c) <= 1e-9 AND
  (y.yield_sigma IS NULL AND r.yield_sigma IS NULL OR abs(y.yield_sigma - r.yield_sigma) <= 1e-9)")
check "plug_frac 0.05 gives dem's h_c and yield stress for all $n_yc jobs measured again ($n_same)" \
    test "$n_yc" -gt 0 -a "$n_same" = "$n_yc"
for pair in "mu_s_dyn:mu_s_dyn" "tau_c_dyn/Nc_eff:tau_per_nc_eff" "plug_onset_Nc_eff:nc_eff_onset"; do
    q=${pair%%:*} col=${pair##*:}
    same=$(sqlite3 "$db" "SELECT abs(c.value - f.$col) <= 1e-12 FROM paper_comparison c JOIN yield_criterion_fits f
      ON f.model = c.model AND f.plug_frac = 0.05 WHERE c.model = 'hooke_jkr' AND c.quantity = '$q'")
    check "yield_criterion_fits at 0.05 gives paper_comparison's $q" test "$same" = 1
done

# the quasi-static I range: at the default 0.1 the sensitivity table gives paper_comparison's mu0 and slope
for pair in "mu0(C_eff=0):mu0" "dmu0/dC_eff:dmu0_dC_eff"; do
    q=${pair%%:*} col=${pair##*:}
    same=$(sqlite3 "$db" "SELECT abs(c.value - r.$col) <= 1e-12 FROM paper_comparison c JOIN rheology_qs_sensitivity r
      ON r.model = c.model AND r.i_qs_max = 0.1 WHERE c.model = 'hooke_jkr' AND c.quantity = '$q'")
    check "rheology_qs_sensitivity at 0.1 gives paper_comparison's $q" test "$same" = 1
done
check "a wider quasi-static range reaches the cohesionless bin (C_eff < 0.02 from i_qs_max 0.2 on)" \
    test "$(sqlite3 "$db" "SELECT group_concat(c_eff_min < 0.02, '') FROM (SELECT c_eff_min FROM
      rheology_qs_sensitivity WHERE model = 'hooke_jkr' ORDER BY i_qs_max)")" = 0011

# --- 3. every figure results.md shows exists
n_fig=0
while IFS= read -r png; do
    n_fig=$((n_fig + 1))
    check "results.md shows $png, and it is committed" test -s "$COHESIM_ROOT/docs/$png"
done < <(grep -o '](results/report/[^)]*\.png)' "$COHESIM_ROOT/docs/results.md" | sed 's/^](//; s/)$//')
check "results.md shows figures ($n_fig)" test "$n_fig" -gt 0
finish

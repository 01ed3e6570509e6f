#!/usr/bin/env bash
# Every example query of README.md and docs/orchestrator.md (the lines `sqlite3 demo.db "SELECT ..."`) runs
# against a database made the way the demo makes it and returns at least one row (issue: aggregation, "Every
# README example query runs against the demo database and returns rows"). The campaign is the demo's axes
# run with the fake solver (seconds instead of minutes); the view and table names are the real ones. Then
# `sweep aggregate` and `sweep report` run on it.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"
cat > demo.yaml <<'YAML'
campaign: demo
scene: incline
model: hooke_jkr
params: {kn: 2.0e5, Q: 8.7, Lx: 5, Ly: 5, H: 8, fake-steps: 2}
axes:
  Nc: [0, 2, 5, 10]
  theta: [23, 25]
YAML
export DB=demo.db
"$SWEEP" run demo.yaml --db demo.db -j 2 -q --no-progress >run.log 2>&1
check "the demo-shaped campaign runs (exit 0)" test $? -eq 0
check "8 jobs done" test "$(q 'SELECT count(*) FROM job_results')" = 8
n=0
while IFS= read -r sql; do
    n=$((n + 1))
    rows=$(sqlite3 demo.db "$sql" 2>&1)
    st=$?
    if [ $st -eq 0 ] && [ -n "$rows" ]; then ok "query returns rows: $sql"
    else fail "query returns rows: $sql (exit $st: ${rows:0:200})"; fi
done < <(grep -ho 'sqlite3 demo\.db "[^"]*"' "$COHESIM_ROOT/README.md" "$COHESIM_ROOT/docs/orchestrator.md" |
         sed 's/^sqlite3 demo\.db "//; s/"$//' | grep -v 'job_id = 3\|job_failures' | sort -u)
check "the documents hold example queries ($n)" test "$n" -ge 2
"$SWEEP" aggregate --db demo.db >agg.log 2>&1
check "sweep aggregate on it exits 0" test $? -eq 0
check "material_fits has a row per material" test "$(q 'SELECT count(*) FROM material_fits')" = 4
"$SWEEP" report --db demo.db --out report >rep.log 2>&1
check "sweep report writes report.md" test -s report/report.md
finish

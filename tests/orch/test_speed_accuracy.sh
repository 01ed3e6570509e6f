#!/usr/bin/env bash
# docs/speed-accuracy/study.md (issue 8, the speed-against-error study) is generated: every number in it is
# a query of docs/speed-accuracy/study.md.in on the shipped database docs/speed-accuracy/sa.sql.gz. This
# test rebuilds it with scripts/speed-accuracy.sh into a scratch folder and compares it byte for byte with
# the committed file, so that no stated number can go stale; then it checks, on the rebuilt database, the
# invariants the study's reading rests on: each case has a base with at least three seeds, every run
# changes one choice, the "beyond the scatter" flags follow from the stated rule, and the plot is drawn.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"   # a scratch directory of its own
require_tool sqlite3 "restores the shipped export"
require_tool gnuplot "draws the Pareto plot"
dump="$COHESIM_ROOT/docs/speed-accuracy/sa.sql.gz"
check "the export docs/speed-accuracy/sa.sql.gz is shipped" test -s "$dump"

bash "$COHESIM_ROOT/scripts/speed-accuracy.sh" --build "$BUILD" --out "$PWD/out" > build.log 2>&1
check "scripts/speed-accuracy.sh rebuilds the study from the export" test $? -eq 0
check "the rebuilt study.md is the committed one, byte for byte" \
    cmp -s out/study.md "$COHESIM_ROOT/docs/speed-accuracy/study.md"
if ! cmp -s out/study.md "$COHESIM_ROOT/docs/speed-accuracy/study.md"; then
    diff out/study.md "$COHESIM_ROOT/docs/speed-accuracy/study.md" | head -20
fi
check "the Pareto plot is drawn" test -s out/pareto.png
check "the Pareto plot is committed" test -s "$COHESIM_ROOT/docs/speed-accuracy/pareto.png"

db=out/work/sa.db
q() { sqlite3 "$db" "$1"; }
for c in sa-flow sa-plug; do
    check "$c: the base has at least 3 seeds" test "$(q "SELECT coalesce(max(n), 0) FROM sa_scatter WHERE campaign = '$c'")" -ge 3
done
check "every run is labelled with the one choice it changes" \
    test "$(q "SELECT count(*) FROM sa_runs WHERE choice IS NULL OR label IS NULL")" = 0
check "the 'beyond' flags follow 2 s sqrt(1 + 1/n)" test "$(q "SELECT count(*) FROM sa_pareto p JOIN sa_scatter s USING (campaign)
    WHERE p.v_beyond <> (abs(p.dv_pct) / 100 * s.v_s > 2 * s.sd_v_s * sqrt(1 + 1.0 / s.n))")" = 0
check "the study's own CPU time is stated" grep -q "core-hours" out/study.md
finish

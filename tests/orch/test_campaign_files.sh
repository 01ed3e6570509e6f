#!/usr/bin/env bash
# Every campaign file of the repository (campaigns/**/*.yaml) is valid for the real solver: `sweep plan FILE`
# against a scratch database, with `--dem $BUILD/dem` (whose --describe table is what a campaign is checked
# against), exits 0 and reports a job count > 0; campaign names are unique across the files; and plan writes
# nothing: the scratch database (seeded by `sweep add` of a campaign of its own) keeps its rows and its bytes.
# Runs no simulation (plan and add only ask dem for --describe and --version). Seconds.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

DEM="$BUILD/dem"
check "the real solver is built ($DEM)" [ -x "$DEM" ]

# the scratch database: one campaign of the test's own, distinct from every repository job
cat >seed.yaml <<'Y'
campaign: test-campaign-files-seed
scene: incline
model: hooke_jkr
params: {kn: 3.0e5, Q: 7.1, Lx: 5, Ly: 5, H: 3, t-max: 1}
axes:
  Nc: [0, 1]
Y
"$SWEEP" add seed.yaml --db scratch.db --dem "$DEM" -q >seed.out 2>&1
check "the scratch database is seeded (sweep add exits 0)" [ $? -eq 0 ]
TABLES="jobs campaigns campaign_jobs campaign_revisions attempts runners lease"
rows() { local t out=""; for t in $TABLES; do out+="$t=$(DB=scratch.db q "SELECT count(*) FROM $t") "; done; echo "$out"; }
rows_before=$(rows)
check "the seed wrote its 2 jobs" [ "$(DB=scratch.db q "SELECT count(*) FROM jobs")" = 2 ]
cp scratch.db before.db

mapfile -t FILES < <(find "$COHESIM_ROOT/campaigns" -name '*.yaml' -type f | LC_ALL=C sort)
check "the repository has campaign files (${#FILES[@]})" [ "${#FILES[@]}" -gt 0 ]
: >names.txt
for f in "${FILES[@]}"; do
    rel=${f#"$COHESIM_ROOT"/}
    "$SWEEP" plan "$f" --db scratch.db --dem "$DEM" >plan.out 2>plan.err; rc=$?
    if [ $rc -eq 0 ]; then ok "$rel: plan exits 0"; else fail "$rel: plan exits $rc"; sed 's/^/    /' plan.err | head -20; fi
    line=$(grep -E '^plan for campaign .*: [0-9]+ jobs:' plan.out)
    name=$(sed -E 's/^plan for campaign (.*): [0-9]+ jobs:.*/\1/' <<<"$line")
    n=$(sed -E 's/^plan for campaign .*: ([0-9]+) jobs:.*/\1/' <<<"$line")
    if [ -n "$n" ] && [ "$n" -gt 0 ]; then ok "$rel: campaign $name, $n jobs"; else fail "$rel: no job count > 0 (got: ${line:-nothing})"; fi
    [ -n "$name" ] && echo "$name $rel" >>names.txt
done
dups=$(awk '{ n[$1]++; f[$1] = f[$1] " " $2 } END { for (k in n) if (n[k] > 1) print k ":" f[k] }' names.txt)
check "campaign names are unique across the files${dups:+ (repeated: $dups)}" [ -z "$dups" ]
check "plan wrote no row (${rows_before})" [ "$(rows)" = "$rows_before" ]
check "plan left the database file unchanged" cmp -s scratch.db before.db
rm -f absent.db
"$SWEEP" plan "${FILES[0]}" --db absent.db --dem "$DEM" >/dev/null 2>&1
check "plan against a missing database creates none" [ ! -e absent.db ]
finish

#!/usr/bin/env bash
# sweep run end to end with the fake solver: job_results, idempotent relaunch, extension, plan, status,
# provenance, threads, and "nothing is written when the campaign is invalid".
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

cat >c.yaml <<'Y'
campaign: basic
scene: incline
model: hooke_jkr
params: {kn: 2.0e5, Q: 8.7, H: 10, fake-sleep: 0.2, fake-steps: 2}
axes:
  Nc: [0, 50, 100]
  theta: {linspace: [22, 26, 3]}
exclude:
  - {Nc: 100, theta: 26}
Y

"$SWEEP" plan c.yaml >plan0.txt; rc=$?
check "plan before any run exits 0" [ $rc -eq 0 ]
check "plan says 8 new jobs" grep -q "would add 8 job(s)" plan0.txt
check "plan creates no database" [ ! -e campaign.db ]

"$SWEEP" run c.yaml -j 2 >run1.out 2>run1.err; rc=$?
check "run exits 0" [ $rc -eq 0 ]
check "8 jobs done" [ "$(q "SELECT count(*) FROM jobs WHERE state = 'done'")" = 8 ]
check "job_results has 8 rows with v_s and h_c" [ "$(q "SELECT count(*) FROM job_results WHERE v_s IS NOT NULL AND h_c IS NOT NULL")" = 8 ]
check "the issue's query answers" [ "$(q "SELECT Nc, kn, Q, v_s, h_c FROM job_results ORDER BY Nc" | wc -l)" = 8 ]
check "Nc_eff for hooke_jkr = Nc (Nc/kn)^1/2 / Q^1/4" \
    [ "$(q "SELECT printf('%.6f', Nc_eff) FROM job_results WHERE Nc = 100 LIMIT 1")" = "$(awk 'BEGIN { printf "%.6f", 100 * sqrt(100 / 2e5) / 8.7 ^ 0.25 }')" ]
check "job_results has the DESIGN columns" qok "SELECT campaign, scene, model, Nc, kn, Q, theta, H, seed, Nc_eff, v_s, h_c, phi_bulk, yield_z, yield_tau, yield_sigma, steady, wall_s FROM job_results LIMIT 1"
check "excluded point absent" [ "$(q "SELECT count(*) FROM jobs WHERE Nc = 100 AND theta = 26")" = 0 ]
check "every run directory ran once" [ "$(cat campaign.runs/*/fake-runs | wc -l)" = 8 ]
check "each attempt records host, pid, times, rusage, command" \
    [ "$(q "SELECT count(*) FROM attempts WHERE state = 'done' AND host IS NOT NULL AND pid > 0 AND wall_s > 0 AND user_s IS NOT NULL AND maxrss_kb > 0 AND command_line LIKE '%fake-dem.sh incline --out %'")" = 8 ]
check "provenance: dem version, campaign text, command line" \
    [ "$(q "SELECT count(*) FROM campaign_revisions WHERE dem_version LIKE 'dem 0.0.0-fake%' AND yaml_text LIKE '%campaign: basic%' AND command_line LIKE '%sweep run c.yaml -j 2%' AND dem_sha256 IS NOT NULL")" = 1 ]
check "threads: 2 cores / 2 slots = 1 thread, OMP_NUM_THREADS matches" \
    [ "$(grep -h fresh campaign.runs/*/fake-runs | sort -u)" = "fresh threads=1 omp=1" ]
check "seeds are derived, distinct" [ "$(q "SELECT count(DISTINCT seed) FROM jobs")" = 8 ]
check "the lease is released" [ "$(q "SELECT count(*) FROM lease")" = 0 ]
check "final status printed" grep -q "campaign basic: 8 jobs: 8 done" run1.out

# relaunch: nothing new, nothing rerun
"$SWEEP" run c.yaml -j 2 >run2.out 2>&1; rc=$?
check "relaunch exits 0" [ $rc -eq 0 ]
check "relaunch adds nothing" grep -q "campaign basic: 8 jobs: 0 new, 8 done" run2.out
check "relaunch runs nothing" [ "$(cat campaign.runs/*/fake-runs | wc -l)" = 8 ]
check "relaunch makes no attempt" [ "$(q "SELECT count(*) FROM attempts")" = 8 ]

# extension: one more theta; the same parameters in another campaign are the same job
sed 's/linspace: \[22, 26, 3\]/linspace: [22, 28, 4]/' c.yaml >c2.yaml
"$SWEEP" plan c2.yaml >plan2.txt
check "plan of the extension: 3 new, 8 done" grep -q "would add 3 job(s); 8 already done" plan2.txt
"$SWEEP" run c2.yaml -j 2 >run3.out 2>&1
check "extension runs only the 3 new jobs" [ "$(cat campaign.runs/*/fake-runs | wc -l)" = 11 ]
sed 's/campaign: basic/campaign: other/' c.yaml >c3.yaml
"$SWEEP" run c3.yaml -j 2 >run4.out 2>&1
check "another campaign with the same points adds no job" grep -q "campaign other: 8 jobs: 0 new, 8 done" run4.out
check "the shared jobs appear under both campaigns" [ "$(q "SELECT count(*) FROM job_results WHERE campaign = 'other'")" = 8 ]
check "no job ran twice" [ "$(cat campaign.runs/*/fake-runs | wc -l)" = 11 ]

"$SWEEP" status >status.txt; rc=$?
check "status exits 0" [ $rc -eq 0 ]
check "status: counts per campaign" grep -q "campaign basic: 11 jobs: 11 done" status.txt
check "status: progress per axis" grep -Eq "theta +22: 3/3 +24: 3/3 +26: 2/2 +28: 3/3" status.txt
"$SWEEP" plan c.yaml -v >plan3.txt
check "plan -v lists each job with its state" [ "$(grep -c '^  done ' plan3.txt)" = 8 ]

# invalid campaigns: errors with positions, nothing written
cp campaign.db before.db
n_rev=$(q "SELECT count(*) FROM campaign_revisions")
printf 'campaign: bad\nscene: incline\naxes:\n  Nc: [0, 50]\n  theta: [30, 95]\n  thetaa: [1]\n' >bad.yaml
"$SWEEP" run bad.yaml -j 2 >bad.out 2>bad.err; rc=$?
check "invalid campaign exits 2" [ $rc -eq 2 ]
check "range error with line and column" grep -q "bad.yaml:5:15: error: value 95 out of the solver's range for theta" bad.err
check "unknown key with line and column" grep -q "bad.yaml:6:3: error: unknown key 'thetaa' in axes" bad.err
check "invalid campaign adds no revision or job" [ "$(q "SELECT count(*) FROM campaign_revisions")|$(q "SELECT count(*) FROM jobs")" = "$n_rev|11" ]
check "invalid campaign takes no lease and registers no runner" [ "$(q "SELECT count(*) FROM runners")" = "$(DB=before.db q "SELECT count(*) FROM runners")" ]
rm -f fresh.db
"$SWEEP" run bad.yaml --db fresh.db >/dev/null 2>&1
check "invalid campaign creates no database" [ ! -e fresh.db ]
printf 'campaign: bad\nscene: incline\naxes: [\n' >broken.yaml
"$SWEEP" plan broken.yaml 2>broken.err; rc=$?
check "malformed YAML: exit 2 with a position" bash -c "[ $rc -eq 2 ] && grep -q 'broken.yaml:4:1: error: malformed YAML' broken.err"

"$SWEEP" resume --db nothing.db 2>resume.err; rc=$?
check "resume of a missing database refuses (exit 3) and creates nothing" bash -c "[ $rc -eq 3 ] && [ ! -e nothing.db ] && grep -q 'no database nothing.db to resume' resume.err"

# the dem is found from --dem, COHESIM_DEM, or next to sweep
env -u COHESIM_DEM "$SWEEP" plan c.yaml --dem "$FAKE" >/dev/null 2>&1
check "--dem PATH is used" [ $? -eq 0 ]
mkdir -p bin && cp "$SWEEP" bin/sweep && ln -sf "$FAKE" bin/dem
env -u COHESIM_DEM bin/sweep plan c.yaml >/dev/null 2>&1
check "dem next to the sweep binary is used" [ $? -eq 0 ]
rm bin/dem
env -u COHESIM_DEM bin/sweep plan c.yaml 2>nodem.err; rc=$?
check "a missing dem is a clear error" bash -c "[ $rc -eq 2 ] && grep -q 'no executable dem at' nodem.err"
env -u COHESIM_DEM bin/sweep resume -q 2>recorded.err; rc=$?
check "resume without --dem uses the dem the campaign ran with (exit $rc)" [ $rc -eq 0 ]

# the dem binary replaced on disk while a sweep runs (a rebuild, a copy over it): the attempts launched after
# the replacement record the new build's --version, those before it the old one
cp "$FAKE" mydem.sh
cat >swap.yaml <<'Y'
campaign: swap
scene: incline
params: {fake-sleep: 3, fake-steps: 2}
axes:
  theta: [21, 22, 23]
Y
"$SWEEP" run swap.yaml --db swap.db -j 1 --dem "$SCRATCH/mydem.sh" -q >swap.out 2>&1 &
spid=$!
wait_for bash -c 'ls -d swap.runs/*/ >/dev/null 2>&1' # the first job's run directory: it has started
sed 's/^VERSION="0.0.0-fake"/VERSION="9.9.9-rebuilt"/' "$FAKE" >mydem.new && chmod +x mydem.new && mv mydem.new mydem.sh
wait $spid; rc=$?
check "binary replaced mid-sweep: the sweep finishes (exit $rc)" [ $rc -eq 0 ]
check "binary replaced mid-sweep: the first attempt records the old build, the later ones the new" \
    [ "$(DB=swap.db q "SELECT group_concat(CASE WHEN dem_version LIKE '%9.9.9-rebuilt%' THEN 'new' ELSE 'old' END, ' ') FROM (SELECT dem_version FROM attempts ORDER BY id)")" = "old new new" ]
check "binary replaced mid-sweep: sweep says so" grep -q "changed on disk: now dem 9.9.9-rebuilt" swap.out
finish

#!/usr/bin/env bash
# kill -9 of the orchestrator at random moments (seeded), sometimes with all its children killed too (as a
# reboot would), each time followed by `sweep resume`: in the end every job is done exactly once, no run
# directory ever had two dem processes at once, and the results equal those of an uninterrupted sweep.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

cat >c.yaml <<'Y'
campaign: k9
scene: incline
params: {H: 10, fake-sleep: 0.4, fake-steps: 5}
axes:
  Nc: [0, 40, 80]
  theta: [22, 24, 26]
Y
RESULTS="SELECT hash, v_s, h_c, phi_bulk, yield_tau, steady, seed FROM job_results ORDER BY hash"
"$SWEEP" run c.yaml --db ref.db -j 2 -q; rc=$?
check "reference sweep (uninterrupted) exits 0" [ $rc -eq 0 ]
DB=ref.db q "$RESULTS" >ref.txt

export FAKE_DEM_TRACE="$SCRATCH/trace"
: >"$FAKE_DEM_TRACE"
RANDOM=20240611                       # the moments are random but reproducible
kills=0; reboots=0
for i in $(seq 1 6); do
    if [ "$i" = 1 ]; then cmd=(run c.yaml); else cmd=(resume); fi
    "$SWEEP" "${cmd[@]}" -j 2 -q >>loop.log 2>&1 &
    pid=$!
    sleep "0.$((2 + RANDOM % 9))"
    if ! kill -0 $pid 2>/dev/null; then wait $pid; break; fi   # it finished before the kill
    kill -KILL $pid; wait $pid 2>/dev/null
    kills=$((kills + 1))
    if [ $((RANDOM % 3)) = 0 ] || [ "$i" = 2 ]; then    # the machine "reboots": every child dies too
        now=$(date +%s%N)
        kill_run_groups campaign.runs
        # until the killed groups are gone (their run locks free; at most 2 s each): a process that takes
        # long to die on a loaded host must not count as alive beside the next resume's
        for l in campaign.runs/*/.sweep/lock; do [ -e "$l" ] && flock -w 2 "$l" true 2>/dev/null; done
        # SIGKILL leaves no "end" line: close the open intervals of the processes now dead (zombies count
        # as dead; a shim that was still starting when we looked may have escaped and lives on)
        awk '$1 == "start" { s[$3] = $4 } $1 == "end" { delete s[$3] } END { for (p in s) print p, s[p] }' "$FAKE_DEM_TRACE" |
            while read -r p d; do
                if [ ! -e "/proc/$p" ] || grep -q '^[0-9]* (.*) Z' "/proc/$p/stat" 2>/dev/null; then
                    echo "end $now $p $d" >>"$FAKE_DEM_TRACE"
                fi
            done
        reboots=$((reboots + 1))
    fi
done
"$SWEEP" resume -j 2 -q >>loop.log 2>&1; rc=$?
unset FAKE_DEM_TRACE
check "after $kills kill -9 (and $reboots simulated reboots), a last resume exits 0" [ $rc -eq 0 ]
check "the interruptions hit running work" [ $kills -ge 3 ]
check "all 9 jobs done" [ "$(q "SELECT count(*) FROM jobs WHERE state = 'done'")" = 9 ]
bad=0
for d in campaign.runs/*/; do
    # a second completion is legitimate only after a kill between the last step and summary.yaml, which
    # shows as a resume from the final checkpoint; nothing may start where summary.yaml already is
    c=$(wc -l <"$d/fake-completions"); r=$(grep -c "^resume step 5$" "$d/fake-runs")
    if grep -q "rerun after summary" "$d/fake-runs" || [ "$c" -lt 1 ] || [ "$c" -gt $((1 + r)) ] || [ ! -f "$d/summary.yaml" ]; then
        bad=$((bad + 1)); echo "  $d: runs: $(tr "\n" ";" <"$d/fake-runs") completions: $c"
    fi
done
check "every job finished exactly once; none restarted after finishing (bad: $bad)" [ $bad -eq 0 ]
over=0
for d in $(awk '{ print $4 }' "$SCRATCH/trace" | sort -u); do
    m=$(grep " $d\$" "$SCRATCH/trace" | awk '{ print $2, ($1 == "start") ? 1 : -1 }' | sort -n | awk '{ n += $2; if (n > m) m = n } END { print m }')
    [ "$m" -le 1 ] || { over=$((over + 1)); grep " $d\$" "$SCRATCH/trace" | sed "s/^/    trace: /"; }
done
check "no run directory ever had two dem processes at once" [ $over -eq 0 ]
check "no job was recorded done twice" [ "$(q "SELECT count(*) FROM attempts WHERE state = 'done'")" = 9 ]
q "$RESULTS" >got.txt
check "results identical to the uninterrupted sweep" cmp -s ref.txt got.txt
check "no lease left behind" [ "$(q "SELECT count(*) FROM lease")" = 0 ]
echo "attempt states: $(q "SELECT group_concat(state || '=' || n, ' ') FROM (SELECT state, count(*) n FROM attempts GROUP BY state)"); resumed from a checkpoint: $(q "SELECT count(*) FROM attempts WHERE resumed = 1")"
finish

#!/usr/bin/env bash
# The process pool: never more than N live dem processes (measured from the processes' own start/end
# times, not from sweep's bookkeeping), and the slots are actually used; -j and the default.
source "$COHESIM_ROOT/tests/lib.sh"
source "$COHESIM_ROOT/tests/orch/orchlib.sh"

cat >c.yaml <<'Y'
campaign: pool
scene: incline
params: {fake-sleep: 0.2, fake-steps: 2}
axes:
  theta: [21, 22, 23, 24, 25, 26]
Y
for n in 1 3; do
    export FAKE_DEM_TRACE="$SCRATCH/trace$n"
    : >"$FAKE_DEM_TRACE"
    # with 3 slots, jobs of 1 s: three start-ups staggered by a loaded host still overlap
    [ $n = 1 ] && cp c.yaml cn.yaml || sed 's/fake-sleep: 0.2/fake-sleep: 1/' c.yaml >cn.yaml
    "$SWEEP" run cn.yaml --db pool$n.db -j $n -q; rc=$?
    unset FAKE_DEM_TRACE
    m=$(count_overlap "$SCRATCH/trace$n")
    check "-j $n: run exits 0" [ $rc -eq 0 ]
    check "-j $n: 6 dem processes ran" [ "$(grep -c '^start' "$SCRATCH/trace$n")" = 6 ]
    check "-j $n: at most $n alive at once (measured $m)" [ "$m" -le $n ]
    check "-j $n: the pool filled its $n slots (measured $m)" [ "$m" -eq $n ]
    check "-j $n: all done" [ "$(DB=pool$n.db q "SELECT count(*) FROM jobs WHERE state = 'done'")" = 6 ]
done
check "-j 3 on 2 cores: threads 1 each" [ "$(grep -h fresh pool3.runs/*/fake-runs | sort -u)" = "fresh threads=1 omp=1" ]

# default: as many slots as cores this process may use (2 here, or whatever `sweep cores` says)
cores=$("$SWEEP" cores | head -1)
sed -i 's/theta: \[21, 22, 23, 24, 25, 26\]/theta: [21, 22, 23, 24]/' c.yaml
export FAKE_DEM_TRACE="$SCRATCH/traced"
: >"$FAKE_DEM_TRACE"
"$SWEEP" run c.yaml --db poold.db -q
unset FAKE_DEM_TRACE
m=$(count_overlap "$SCRATCH/traced")
check "default slots = $cores cores: at most $cores alive (measured $m)" [ "$m" -le "$cores" ]
check "the slot count is recorded on the runner" [ "$(DB=poold.db q "SELECT slots FROM runners")" = "$cores" ]

# threads per job: run.threads wins; sweep never packs more threads than cores (-j slots as processes)
sed 's/^params:/run: {threads: 2}\nparams:/' c.yaml >t.yaml
export FAKE_DEM_TRACE="$SCRATCH/tracet"
: >"$FAKE_DEM_TRACE"
"$SWEEP" run t.yaml --db threads.db -j 2 -q
unset FAKE_DEM_TRACE
check "run.threads reaches --threads and OMP_NUM_THREADS" [ "$(grep -h fresh threads.runs/*/fake-runs | sort -u)" = "fresh threads=2 omp=2" ]
m=$(count_overlap "$SCRATCH/tracet")
check "2-thread jobs on $cores cores: no oversubscription (measured $m alive)" [ "$m" -le $(( cores / 2 > 0 ? cores / 2 : 1 )) ]
check "taskset limits the cores sweep sees" bash -c "command -v taskset >/dev/null || exit 0; [ \"\$(taskset -c 0 '$SWEEP' cores | head -1)\" = 1 ]"
finish

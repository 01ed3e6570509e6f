#!/usr/bin/env bash
# bench/sweep-overhead.sh [BUILD_DIR]: the orchestrator's own costs, with solvers that cost nothing.
#  1. Expanding and inserting 100,000 jobs: `sweep add` of a 100 x 100 x 10 campaign into a fresh database
#     (the fake solver answers --describe). Target: under 2 s.
#  2. Scheduling overhead per job: N jobs of a null solver (a tiny C program compiled here that writes
#     summary.yaml and exits) through `sweep run -j 1`; the overhead is the sweep wall time per job minus the
#     solver's own wall time per job as the shim measured it (attempts.wall_s). Target: under 10 ms.
# Prints the numbers with the machine's load, since on a shared machine wall time includes waiting for a CPU.
set -u
BUILD=$(cd "${1:-build}" && pwd)
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SWEEP="$BUILD/sweep"
[ -x "$SWEEP" ] || { echo "no $SWEEP: build it first (make)"; exit 1; }
W=$(mktemp -d /tmp/sweep-overhead-XXXXXX)
trap 'rm -rf "$W"' EXIT
cd "$W" || exit 1
N=${SWEEP_BENCH_JOBS:-300}
TIMEFORMAT='%R %U %S'

echo "sweep overhead benchmark ($(date -u +%Y-%m-%dT%H:%M:%SZ), $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg))"
echo "  $("$SWEEP" --version)"

# ---- 1. 100,000 jobs ----
cat >big.yaml <<'Y'
campaign: big
scene: incline
params: {kn: 2e5, Q: 8.7}
axes:
  Nc: {linspace: [0, 200, 100]}
  theta: {linspace: [20, 30, 100]}
  H: {range: [10, 19, 1]}
Y
best=""
for rep in 1 2 3; do
    rm -f big.db big.db-wal big.db-shm
    t=$( { time COHESIM_DEM="$ROOT/tests/orch/fake-dem.sh" "$SWEEP" add big.yaml --db big.db -v >add.out 2>&1; } 2>&1 )
    grep -q "100000 jobs: 100000 new" add.out || { echo "sweep add failed:"; cat add.out; exit 1; }
    inner=$(sed -n 's/.*expand and insert \([0-9.]*\) s.*/\1/p' add.out)
    read -r real user sys <<<"$t"
    echo "  100000 jobs, run $rep: sweep add wall ${real} s (CPU user ${user} s + sys ${sys} s); expand+insert ${inner} s"
    if [ -z "$best" ] || awk -v a="$real" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$real; best_inner=$inner; fi
done
t=$( { time COHESIM_DEM="$ROOT/tests/orch/fake-dem.sh" "$SWEEP" add big.yaml --db big.db >add2.out 2>&1; } 2>&1 )
echo "  relaunch (100000 known, 0 new): wall $(echo "$t" | cut -d' ' -f1) s"
echo "RESULT insert_100k_wall_s=$best expand_insert_s=$best_inner (target < 2)"

# ---- 2. scheduling overhead ----
cat >nulldem.c <<'C'
/* the cheapest solver honouring the contract: --version, --describe, a run that writes summary.yaml */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "--version")) { puts("dem 0.0.0-null (git -; cc; -)"); return 0; }
    if (argc > 2 && !strcmp(argv[2], "--describe")) {
        printf("scene: %s\ndem_version: \"null\"\nparams:\n"
               "  - {name: x, type: double, default: 0, min: 0}\n"
               "  - {name: seed, type: int, default: 1, min: 0, max: 2147483647}\n"
               "  - {name: threads, type: int, default: 1, min: 1}\n", argv[1]);
        return 0;
    }
    const char *out = NULL;
    for (int i = 1; i + 1 < argc; i++) if (!strcmp(argv[i], "--out")) out = argv[i + 1];
    if (argc > 2 && !strcmp(argv[1], "resume")) out = argv[2];
    if (!out) return 2;
    mkdir(out, 0777);
    char tmp[4096], fin[4096];
    snprintf(tmp, sizeof tmp, "%s/summary.yaml.tmp", out);
    snprintf(fin, sizeof fin, "%s/summary.yaml", out);
    FILE *f = fopen(tmp, "w");
    if (!f) return 1;
    /* every key the incline contract requires (sweep refuses a partial summary as garbage) */
    fprintf(f, "scene: incline\nmodel: none\nn_grains: 0\nsteps: 0\nsim_time: 0\nwall_s: 0\n"
               "particle_steps_per_s: 0\ndem_version: null\nv_s: 0\nh_c: 0\nphi_bulk: 0\nyield_z: .nan\n"
               "yield_tau: .nan\nyield_sigma: .nan\nsteady: 0\narrested: 0\n");
    fclose(f);
    return rename(tmp, fin) ? 1 : 0;
}
C
cc -O2 -o nulldem nulldem.c || exit 1
cat >many.yaml <<Y
campaign: many
scene: incline
axes:
  x: {range: [1, $N, 1]}
Y
for j in 1 2; do
    rm -rf many.db* many.runs
    t=$( { time "$SWEEP" run many.yaml --db many.db -j $j --dem "$W/nulldem" -q >run.out 2>&1; } 2>&1 )
    read -r real user sys <<<"$t"
    done_n=$("$SWEEP" query --db many.db "SELECT count(*) FROM jobs WHERE state = 'done'")
    [ "$done_n" = "$N" ] || { echo "run -j $j: only $done_n of $N done"; cat run.out; exit 1; }
    dem_wall=$("$SWEEP" query --db many.db "SELECT sum(wall_s) FROM attempts")
    per=$(awk -v r="$real" -v n="$N" 'BEGIN { printf "%.2f", 1000 * r / n }')
    over=$(awk -v r="$real" -v d="$dem_wall" -v n="$N" -v j="$j" 'BEGIN { printf "%.2f", 1000 * (r - d / j) / n }')
    solver=$(awk -v d="$dem_wall" -v n="$N" 'BEGIN { printf "%.2f", 1000 * d / n }')
    echo "  $N null jobs, -j $j: wall ${real} s (CPU user ${user} s + sys ${sys} s, solvers and shims included):"
    echo "      ${per} ms per job, of which the solver (exec to exit) ${solver} ms; sweep's overhead ${over} ms/job"
    [ "$j" = 1 ] && echo "RESULT sched_overhead_ms_per_job=$over per_job_wall_ms=$per (target < 10)"
done

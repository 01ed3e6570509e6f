#!/usr/bin/env bash
# make bench: the engine benchmark (issue: dem against LAMMPS on the standard chute) and the orchestrator
# overhead. Not a test: timings depend on the machine and its load (printed with every number).
#
# For each N in $BENCH_N (default "2500 10000 40000"): bench/lammps.sh builds the chute, develops the flow
# at theta = 25 deg and times LAMMPS gran/hooke/history single-core from the developed state (written out
# as a LAMMPS data file); then `dem bench` starts from that same data file with the same dt and skin and is
# timed over the same number of steps, on 1 thread and on all cores (with the parallel efficiency, and first
# the core-to-core round trip of bench/pingpong.c, on which it depends). Then the cohesive chute (N_c = 100,
# dem only: LAMMPS has no JKR law with this form). Prints particle-steps per second (per wall second and
# per CPU second), contacts per grain in the timed state, peak memory, and the ratio dem/LAMMPS.
#   BENCH_N      grain counts (default "2500 10000 40000")
#   BENCH_STEPS  timed steps (default 10000)
set -u
BUILD=$(cd "${1:-build}" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
dem="$BUILD/dem"
steps=${BENCH_STEPS:-10000}
ncores=$(nproc)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-bench.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
key() { awk -F': ' -v k="$1" '$1 == k { print $2; exit }' "$2"; }

echo "# cohesim engine benchmark, $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "# dem: $("$dem" --version)"
# the round trip of a cache line between CPU 0 and CPU 1: the 2-thread efficiency depends on it (docs/performance.md,
# session 6: 86% at 10,000 grains with 125-136 ns, 72-74% with 410-455 ns)
if cc -O2 -pthread "$here/pingpong.c" -o "$scratch/pingpong" 2>/dev/null; then
    echo "# core-to-core: $("$scratch/pingpong" 2>&1 | sed 's/^pingpong_round_trip_ns: /round trip /; s/$/ ns/')"
fi
printf '%-8s %-10s %12s %12s %12s %9s %9s %8s\n' N engine ps/wall_s ps/cpu_s contacts/gr KE/gr ratio load
for n in ${BENCH_N:-2500 10000 40000}; do
    lout="$scratch/lammps_$n.txt"
    bash "$here/lammps.sh" "$n" --nrun "$steps" --state-out "$scratch/state_$n.data" > "$lout" 2> "$scratch/lammps_$n.err" || {
        echo "lammps.sh failed for N = $n:"; tail -5 "$scratch/lammps_$n.err"; continue; }
    dt=$(key lammps_dt "$lout"); skin=$(key lammps_skin "$lout"); theta=$(key lammps_theta "$lout")
    lps=$(key lammps_particle_steps_per_s "$lout"); lcpu=$(key lammps_particle_steps_per_cpu_s "$lout")
    printf '%-8s %-10s %12s %12s %12s %9s %9s %8s\n' "$n" lammps "$lps" "$lcpu" "$(key lammps_contacts_per_grain "$lout")" \
        "$(key lammps_ke_per_grain "$lout")" 1 "$(key lammps_load_before "$lout" | cut -d' ' -f1)"
    tavg=$(awk -v s="$steps" -v dt="$dt" 'BEGIN { printf "%.10g", (s - 0.5) * dt }')
    for t in 1 $ncores; do
        dout="$scratch/dem_${n}_$t.txt"
        load=$(cut -d' ' -f1 /proc/loadavg)
        "$dem" bench --lammps-data "$scratch/state_$n.data" --theta "$theta" --Q 8.7 --kn 2e5 --mu 0.5 \
            --dt "$dt" --skin "$skin" --t-collapse 0 --t-avg "$tavg" --threads "$t" > "$dout" 2>&1 || {
            echo "dem bench failed:"; tail -3 "$dout"; continue; }
        dps=$(key particle_steps_per_s "$dout")
        printf '%-8s %-10s %12s %12s %12s %9s %9.3f %8s\n' "$n" "dem/${t}thr" "$dps" "$(key particle_steps_per_cpu_s "$dout")" \
            "$(key contacts_per_grain "$dout")" "$(key ke_per_grain "$dout")" "$(awk -v a="$dps" -v b="$lps" 'BEGIN { print a / b }')" "$load"
        [ "$t" = 1 ] && d1=$dps && echo "         dem peak RSS $(key peak_rss_kb "$dout") kB, $(key ns_per_particle_step "$dout") ns per particle-step"
        [ "$t" != 1 ] && echo "         $t-thread efficiency $(awk -v a="$dps" -v b="$d1" -v t="$t" 'BEGIN { printf "%.0f%%", 100 * a / (t * b) }') (wall ps/s against $t x the 1-thread run)"
        [ "$ncores" = 1 ] && break
    done
    "$dem" bench --lammps-data "$scratch/state_$n.data" --theta "$theta" --Q 8.7 --kn 2e5 --mu 0.5 --Nc 100 \
        --dt "$dt" --skin "$skin" --t-collapse 0 --t-avg "$tavg" --threads 1 > "$scratch/dem_c_$n.txt" 2>&1 &&
        printf '%-8s %-10s %12s %12s %12s %9s\n' "$n" "dem Nc=100" "$(key particle_steps_per_s "$scratch/dem_c_$n.txt")" \
            "$(key particle_steps_per_cpu_s "$scratch/dem_c_$n.txt")" "$(key contacts_per_grain "$scratch/dem_c_$n.txt")" \
            "$(key ke_per_grain "$scratch/dem_c_$n.txt")"
done
if [ -x "$BUILD/sweep" ] && [ -f "$here/sweep-overhead.sh" ]; then
    echo "# orchestrator overhead"
    bash "$here/sweep-overhead.sh" "$BUILD" || true  # its RESULT lines carry the targets
fi

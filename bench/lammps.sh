#!/usr/bin/env bash
# bench/lammps.sh: the LAMMPS reference of the cohesim engine benchmark.
#
# Builds the standard chute (bench/lammps/gen_chute.awk), develops the flow at theta = 25 deg
# with pair_style gran/hooke/history (bench/lammps/spinup.lmp), writes that developed state as a
# LAMMPS data file, then reads it back and times a fixed number of steps single-core
# (bench/lammps/timed.lmp), and samples the contact number and kinetic energy right after.
# Prints "key: value" lines (lammps_particle_steps_per_s, lammps_contacts_per_grain, ...).
# Method, geometry and the meaning of every key: docs/bench-lammps.md.
#
# Usage: bench/lammps.sh [N] [options]
#   N                 mobile grains (default 10000)
#   --L LEN           box side in d (default 20 sqrt(N/10000), rounded to a multiple of 1.25)
#   --theta DEG       chute angle (default 25)
#   --skin S          neighbour skin in d (default 0.1)
#   --tspin T         spin-up duration in (d/g)^1/2 from the lattice (default 20)
#   --nrun STEPS      timed steps (default 10000)
#   --nsamp STEPS     untimed sampling steps after the window, multiple of 20 (default 2000)
#   --seed S          seed of gen_chute.awk, 1 .. 2^31-2 (default 12345)
#   --state-in FILE   start from this developed state (a data file) instead of building one
#   --state-out FILE  copy the developed state (the start of the timed window) to FILE
#   --tile K          develop N/K^2 grains in a box L/K wide, then tile the developed state
#                     K x K in x, y (bench/lammps/tile.lmp); N must be a multiple of K^2.
#                     With --state-in, tiles that state (N is then taken from the file)
#   --mpi2            also time the window with "mpirun -np 2" (reported as lammps_mpi2_*)
#   --keep            keep the scratch folder (its path is printed)
# Environment: LMP (default lmp), TMPDIR (scratch parent, default /tmp).
# Exit status: 0 on success, 1 if LAMMPS fails or its output cannot be read, 2 on bad usage.
set -u

here=$(cd "$(dirname "$0")" && pwd)
ldir="$here/lammps"
lmp=${LMP:-lmp}

n=10000; L=""; theta=25; skin=0.1; tspin=20; nrun=10000; nsamp=2000; seed=12345
state_in=""; state_out=""; tile=1; mpi2=0; keep=0

usage() { sed -n '11,28p' "$0" >&2; exit 2; }

while [ $# -gt 0 ]; do
    case $1 in
        --L) L=$2; shift 2 ;;
        --theta) theta=$2; shift 2 ;;
        --skin) skin=$2; shift 2 ;;
        --tspin) tspin=$2; shift 2 ;;
        --nrun) nrun=$2; shift 2 ;;
        --nsamp) nsamp=$2; shift 2 ;;
        --seed) seed=$2; shift 2 ;;
        --state-in) state_in=$2; shift 2 ;;
        --state-out) state_out=$2; shift 2 ;;
        --tile) tile=$2; shift 2 ;;
        --mpi2) mpi2=1; shift ;;
        --keep) keep=1; shift ;;
        -h|--help) usage ;;
        -*) echo "lammps.sh: unknown option $1" >&2; usage ;;
        *) n=$1; shift ;;
    esac
done

case $n in ''|*[!0-9]*) echo "lammps.sh: N must be a positive integer" >&2; exit 2 ;; esac
case $tile in ''|*[!0-9]*|0) echo "lammps.sh: --tile must be a positive integer" >&2; exit 2 ;; esac
if [ $((n % (tile * tile))) -ne 0 ]; then
    echo "lammps.sh: N must be a multiple of tile^2" >&2; exit 2
fi
if [ $((nsamp % 20)) -ne 0 ] || [ "$nsamp" -lt 20 ]; then
    echo "lammps.sh: --nsamp must be a positive multiple of 20" >&2; exit 2
fi
if ! command -v "$lmp" >/dev/null 2>&1; then
    echo "lammps.sh: LAMMPS executable '$lmp' not found (Debian: apt-get install lammps)" >&2
    exit 1
fi
if [ -z "$L" ]; then
    # same pile height for every N: footprint grows with N, in whole lattice cells of 1.25
    L=$(awk -v n="$n" 'BEGIN { c = int(16 * sqrt(n / 10000) + 0.5); if (c < 2) c = 2; print c * 1.25 }')
fi

scratch=$(mktemp -d "${TMPDIR:-/tmp}/lammps-bench.XXXXXX") || exit 1
cleanup() { if [ "$keep" -eq 0 ]; then rm -rf "$scratch"; fi; }
trap cleanup EXIT

load() { cut -d' ' -f1-3 /proc/loadavg; }

# run_lmp LOG ARGS...: runs LAMMPS in the scratch folder; on failure shows the log tail
run_lmp() {
    local log=$1; shift
    if ! (cd "$scratch" && "$@" -log "$log" -screen none -nocite) >"$scratch/$log.out" 2>&1; then
        echo "lammps.sh: LAMMPS failed; last lines of $log:" >&2
        tail -n 20 "$scratch/$log" "$scratch/$log.out" >&2 2>/dev/null
        return 1
    fi
}

# key LOG TAG WORD: value after WORD on the line that starts with TAG
key() { awk -v tag="$2" -v w="$3" '$1 == tag { for (i = 2; i < NF; i++) if ($i == w) v = $(i + 1) } END { print v }' "$scratch/$1"; }

# timed LOG: "loop_s steps neigh_builds cpu_pct breakdown" of the first run after TIMED_BEGIN
# (cpu_pct: LAMMPS's "% CPU use", CPU time over wall time of the loop; below ~95 means that
# the process was kept waiting by other load)
timed() {
    awk '
        $1 == "TIMED_BEGIN" { on = 1; next }
        on && /^Loop time of/ { loop = $4; steps = $9; on = 2; next }
        on == 2 && /% CPU use/ { cpu = $1; sub(/%/, "", cpu) }
        on == 2 && $1 ~ /^(Pair|Neigh|Comm|Output|Modify|Other)$/ && $2 == "|" { br = br sprintf("%s=%s%% ", $1, $NF) }
        on == 2 && /^Neighbor list builds/ { nb = $NF; print loop, steps, nb, cpu, br; exit }
    ' "$scratch/$1"
}

load0=$(load)
echo "lammps_version: $("$lmp" -h 2>/dev/null | awk '/^Large-scale/ { sub(/^.*Simulator - /, ""); print; exit }')"
echo "lammps_load_before: $load0"

if [ -n "$state_in" ]; then
    if [ ! -r "$state_in" ]; then echo "lammps.sh: cannot read $state_in" >&2; exit 1; fi
    cp "$state_in" "$scratch/state.data"
    echo "lammps_state_from: $state_in"
else
    n1=$((n / (tile * tile)))
    L1=$(awk -v L="$L" -v k="$tile" 'BEGIN { print L / k }')
    awk -v n="$n1" -v L="$L1" -v seed="$seed" -f "$ldir/gen_chute.awk" >"$scratch/init.data" || exit 1
    t0=$(date +%s)
    run_lmp spinup.log "$lmp" -in "$ldir/spinup.lmp" -var dir "$ldir" -var data init.data \
        -var theta "$theta" -var skin "$skin" -var tspin "$tspin" -var state state.data || exit 1
    echo "lammps_spinup_wall_s: $(($(date +%s) - t0))"
    echo "lammps_spinup_steps: $(key spinup.log SPINUP_DONE steps)"
    echo "lammps_spinup_time: $(key spinup.log SPINUP_DONE time)"
fi
if [ "$tile" -gt 1 ]; then
    mv "$scratch/state.data" "$scratch/state1.data"
    run_lmp tile.log "$lmp" -in "$ldir/tile.lmp" -var data state1.data -var tile "$tile" \
        -var out state.data || exit 1
    echo "lammps_tiled: ${tile}x${tile}"
fi
if [ -n "$state_out" ]; then
    cp "$scratch/state.data" "$state_out" || exit 1
    echo "lammps_state_file: $state_out"
fi

targs=(-in "$ldir/timed.lmp" -var dir "$ldir" -var data state.data -var theta "$theta"
       -var skin "$skin" -var nrun "$nrun" -var nsamp "$nsamp")
run_lmp timed.log "$lmp" "${targs[@]}" || exit 1
read -r loop steps nbuild cpupct breakdown <<<"$(timed timed.log)"
nmob=$(key timed.log PARAM n_mobile)
if [ -z "${loop:-}" ] || [ -z "$nmob" ]; then
    echo "lammps.sh: could not read the timing from $scratch/timed.log" >&2; keep=1; exit 1
fi
zsum=$(key timed.log SAMPLE zsum); zbase=$(key timed.log SAMPLE zbase)

echo "lammps_n: $nmob"
echo "lammps_L: $(awk '$3 == "xlo" { print $2 - $1; exit }' "$scratch/state.data")"
echo "lammps_theta: $theta"
echo "lammps_dt: $(key timed.log PARAM dt)"
echo "lammps_skin: $skin"
echo "lammps_steps: $steps"
echo "lammps_loop_s: $loop"
echo "lammps_particle_steps_per_s: $(awk -v n="$nmob" -v s="$steps" -v t="$loop" 'BEGIN { printf "%.4g", n * s / t }')"
echo "lammps_cpu_use_pct: $cpupct"
echo "lammps_particle_steps_per_cpu_s: $(awk -v n="$nmob" -v s="$steps" -v t="$loop" -v c="$cpupct" 'BEGIN { printf "%.4g", n * s / (t * c / 100) }')"
echo "lammps_neigh_builds: $nbuild"
echo "lammps_breakdown: $breakdown"
echo "lammps_contacts_per_grain: $(key timed.log SAMPLE z)"
echo "lammps_contact_pairs_per_grain: $(awk -v a="$zsum" -v b="$zbase" -v n="$nmob" 'BEGIN { printf "%.6g", (a + b) / (2 * n) }')"
echo "lammps_ke_per_grain: $(key timed.log SAMPLE ke)"
echo "lammps_kerot_per_grain: $(key timed.log SAMPLE kerot)"
echo "lammps_vx_mean: $(key timed.log SAMPLE vx)"
echo "lammps_ke_window_start: $(key timed.log STATE0 ke)"
echo "lammps_ke_window_end: $(key timed.log STATE1 ke)"
echo "lammps_ztop_max: $(key timed.log SAMPLE ztop)"
# bulk solid fraction at the start of the window: mobile-grain volume with centres in
# 4 <= z < 20, over L^2 * 16 (read from the developed-state data file)
echo "lammps_phi_bulk: $(awk '$3 == "xlo" { L = $2 - $1 } /^Atoms/ { a = 1; next } /^Velocities/ { a = 0 }
    a && NF >= 7 && $2 == 1 && $7 >= 4 && $7 < 20 { v += 3.141592653589793 * $3 ^ 3 / 6 }
    END { printf "%.4f", v / (L * L * 16) }' "$scratch/state.data")"

if "$lmp" -h 2>/dev/null | sed -n '/^Installed packages/,/^List of individual/p' | grep -qw OPENMP; then
    run_lmp timed_omp2.log env OMP_NUM_THREADS=2 "$lmp" -sf omp -pk omp 2 "${targs[@]}" || exit 1
    read -r loop2 steps2 _ _ <<<"$(timed timed_omp2.log)"
    echo "lammps_omp2_loop_s: $loop2"
    echo "lammps_omp2_particle_steps_per_s: $(awk -v n="$nmob" -v s="$steps2" -v t="$loop2" 'BEGIN { printf "%.4g", n * s / t }')"
else
    echo "lammps_omp2_particle_steps_per_s: NA"
    echo "lammps_omp2_note: this LAMMPS build has no OPENMP package"
fi
if [ "$mpi2" -eq 1 ]; then
    # Open MPI refuses to run as root unless told twice (containers often run as root)
    run_lmp timed_mpi2.log env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
        mpirun -np 2 "$lmp" "${targs[@]}" || exit 1
    read -r loop2 steps2 _ _ <<<"$(timed timed_mpi2.log)"
    echo "lammps_mpi2_loop_s: $loop2"
    echo "lammps_mpi2_particle_steps_per_s: $(awk -v n="$nmob" -v s="$steps2" -v t="$loop2" 'BEGIN { printf "%.4g", n * s / t }')"
fi

echo "lammps_load_after: $(load)"
if [ "$keep" -eq 1 ]; then echo "lammps_scratch: $scratch"; fi
exit 0

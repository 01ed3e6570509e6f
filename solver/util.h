/* util.h: fatal errors, clocks and thread helpers shared by the solver; allocation that never returns NULL
 * (alloc.h, included here). Service module (no state). */
#ifndef COHESIM_UTIL_H
#define COHESIM_UTIL_H
#include "alloc.h"

#include <stdatomic.h>
#include <stddef.h>

/* die: print "dem: <message>" to stderr and exit with the given status (see exit codes in params.h). */
void die(int status, const char *fmt, ...) __attribute__((format(printf, 2, 3), noreturn));
/* wall clock in seconds (monotonic). */
double wall_seconds(void);
/* CPU time of this process in seconds (all threads). */
double cpu_seconds(void);

/* The calling thread's number and the team size inside an OpenMP parallel region (0 and 1 outside one,
 * and without OpenMP). */
int thread_num(void);
int thread_count(void);
/* The most threads a parallel region can have (OMP_THREAD_LIMIT; 1 without OpenMP). */
int thread_limit(void);

/* A barrier for the threads of one OpenMP parallel region that spins on two cache lines instead of calling
 * the runtime: about one core-to-core round trip (0.12-0.45 us on the 2-core test machine) instead of
 * 1.35 us (docs/performance.md, session 6). It spins only when the team fits the CPUs this process may
 * use (else it is an OpenMP barrier), and yields the CPU after about 2^14 spins, so that an oversubscribed
 * machine is slowed, not stalled. Initialise once outside the region for a team of n; every thread of the
 * team then calls team_barrier with its own phase counter (starting at 0), the same number of times.
 * Memory: everything a thread wrote before the barrier is visible to every thread after it. */
struct team_barrier {
    _Alignas(64) atomic_int arrived;
    _Alignas(64) atomic_int phase;
    int n, spin;
};
void team_barrier_init(struct team_barrier *b, int n);
void team_barrier(struct team_barrier *b, int *phase);
/* One turn of a spin-wait: a pause, or once spins (the turns so far) reaches about 2^14 a yield of the CPU,
 * so that an oversubscribed machine is slowed, not stalled (team_barrier, sim.c's fused loop). */
void spin_turn(unsigned spins);
/* Bounds b[0] = 0 <= b[1] <= ... <= b[nt] = n of nt ranges of about equal cost, from the cumulative cost cum
 * (n + 1 values, cum[0] = 0, non-decreasing): b[t] is the first index whose cumulative cost reaches t/nt of
 * the total, rounded down to a multiple of 8 (whole cache lines of every per-grain array). */
void equal_shares(const double *cum, int n, int nt, int *b);
/* CPUs in this process's affinity mask (at least 1). */
int cpus_usable(void);

#endif

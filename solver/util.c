/* util.c: see util.h. */
#include "util.h"

#ifdef _OPENMP
#include <omp.h>
#endif
#include <sched.h>

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void die(int status, const char *fmt, ...)
{
    va_list ap;
    fputs("dem: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(status);
}

double wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int thread_num(void)
{
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}

int thread_limit(void)
{
#ifdef _OPENMP
    const int n = omp_get_thread_limit();
    return n > 0 ? n : 1;
#else
    return 1;
#endif
}

int thread_count(void)
{
#ifdef _OPENMP
    return omp_get_num_threads();
#else
    return 1;
#endif
}

int cpus_usable(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
    const int n = CPU_COUNT(&set);
    return n > 0 ? n : 1;
}

void team_barrier_init(struct team_barrier *b, int n)
{
    atomic_init(&b->arrived, 0);
    atomic_init(&b->phase, 0);
    b->n = n;
    b->spin = n <= cpus_usable();
}

/* Sense by counting: the last thread to arrive resets the count and advances the phase (release); the
 * others wait for the phase to move (acquire). The arrivals' acquire-release increments carry every
 * thread's earlier writes to the last one, and its release of the phase carries them on to all. */
void team_barrier(struct team_barrier *b, int *phase)
{
    if (!b->spin) {
#pragma omp barrier
        return;
    }
    const int ph = *phase;
    *phase = ph + 1;
    if (atomic_fetch_add_explicit(&b->arrived, 1, memory_order_acq_rel) == b->n - 1) {
        atomic_store_explicit(&b->arrived, 0, memory_order_relaxed);
        atomic_store_explicit(&b->phase, ph + 1, memory_order_release);
        return;
    }
    for (unsigned spins = 0; atomic_load_explicit(&b->phase, memory_order_acquire) == ph; spins++) spin_turn(spins);
}

void spin_turn(unsigned spins)
{
    if (spins >= 1u << 14) sched_yield();
#if defined(__x86_64__) || defined(__i386__)
    else __builtin_ia32_pause();
#endif
}

void equal_shares(const double *cum, int n, int nt, int *b)
{
    b[0] = 0;
    for (int t = 1; t < nt; t++) {
        const double target = cum[n] * t / nt;
        int lo = 0, hi = n;
        while (lo < hi) {
            const int mid = lo + (hi - lo) / 2;
            if (cum[mid] < target) lo = mid + 1;
            else hi = mid;
        }
        lo &= ~7;
        b[t] = lo < b[t - 1] ? b[t - 1] : lo;
    }
    b[nt] = n;
}

/* pingpong.c: the round-trip time of one cache line between CPU 0 and CPU 1 (make bench prints it beside
 * the 2-thread efficiency, which depends on it: docs/performance.md, session 6). Two threads pinned to the
 * two CPUs hand a counter back and forth 200,000 times through one 64-byte-aligned atomic; prints
 * "pingpong_round_trip_ns: T". Exit 1 when the machine has fewer than 2 CPUs or pinning fails.
 * Build: cc -O2 -pthread bench/pingpong.c -o pingpong */
#define _GNU_SOURCE
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>

enum { ROUNDS = 200000 };
static _Alignas(64) atomic_int flag;

static int pin(int cpu)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    return pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

static void *pong(void *arg)
{
    (void)arg;
    pin(1); /* CPU 1 is in the affinity mask (main checked), so this succeeds */
    for (int i = 0; i < ROUNDS; i++) {
        while (atomic_load(&flag) != 2 * i + 1) {
        }
        atomic_store(&flag, 2 * i + 2);
    }
    return NULL;
}

int main(void)
{
    pthread_t t;
    cpu_set_t may;
    if (sched_getaffinity(0, sizeof may, &may) || !CPU_ISSET(0, &may) || !CPU_ISSET(1, &may)) {
        fprintf(stderr, "pingpong: this process may not run on both CPU 0 and CPU 1\n");
        return 1;
    }
    if (pin(0) || pthread_create(&t, NULL, pong, NULL)) {
        fprintf(stderr, "pingpong: cannot pin two threads to CPUs 0 and 1\n");
        return 1;
    }
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (int i = 0; i < ROUNDS; i++) {
        atomic_store(&flag, 2 * i + 1);
        while (atomic_load(&flag) != 2 * i + 2) {
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &b);
    pthread_join(t, NULL);
    const double ns = (b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec);
    printf("pingpong_round_trip_ns: %.1f\n", ns / ROUNDS);
    return 0;
}

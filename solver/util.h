/* util.h: allocation that never returns NULL, fatal errors, small helpers shared by the solver.
 * Service module (no state). Allocation failure aborts the run with a message: there is no sane recovery
 * from an out-of-memory condition inside a time step. */
#ifndef COHESIM_UTIL_H
#define COHESIM_UTIL_H
#include <stddef.h>

void *xmalloc(size_t n);
void *xcalloc(size_t count, size_t size);
void *xrealloc(void *p, size_t n);
char *xstrdup(const char *s);
/* xasprintf: formatted string in fresh memory (caller frees). */
char *xasprintf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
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

#endif

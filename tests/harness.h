/* harness.h: a tiny test harness (header only). Each test binary calls CHECK / CHECK_REL and ends with
 * test_report(), which prints "N passed, N failed" and returns the exit status. tests/run.sh sums them. */
#ifndef COHESIM_HARNESS_H
#define COHESIM_HARNESS_H
#include <math.h>
#include <stdio.h>

static int harness_passed, harness_failed;

/* CHECK(cond, fmt, ...): one assertion; prints the failing expression with its own message. */
#define CHECK(cond, ...)                                                                                     \
    do {                                                                                                     \
        if (cond) {                                                                                          \
            harness_passed++;                                                                                \
        } else {                                                                                             \
            harness_failed++;                                                                                \
            printf("FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);                                           \
            printf(__VA_ARGS__);                                                                             \
            printf("\n");                                                                                    \
        }                                                                                                    \
    } while (0)

/* CHECK_REL(got, want, tol, what): |got/want - 1| <= tol (absolute when want == 0); prints the numbers. */
#define CHECK_REL(got, want, tol, what)                                                                      \
    do {                                                                                                     \
        double g_ = (got), w_ = (want);                                                                      \
        double e_ = (w_ != 0.0) ? fabs(g_ / w_ - 1.0) : fabs(g_);                                           \
        if (e_ <= (tol) && isfinite(g_)) {                                                                   \
            harness_passed++;                                                                                \
            printf("ok   %s: got %.9g want %.9g (rel err %.2e <= %.1e)\n", what, g_, w_, e_, (double)(tol)); \
        } else {                                                                                             \
            harness_failed++;                                                                                \
            printf("FAIL %s:%d: %s: got %.9g want %.9g (rel err %.2e > %.1e)\n", __FILE__, __LINE__, what,   \
                   g_, w_, e_, (double)(tol));                                                               \
        }                                                                                                    \
    } while (0)

static inline int test_report(void)
{
    printf("%d passed, %d failed\n", harness_passed, harness_failed);
    return harness_failed ? 1 : 0;
}
#endif

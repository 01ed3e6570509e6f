/* test_alloc.c: the allocation module shared by dem and sweep (solver/alloc.h). A successful call never
 * returns NULL, also for 0 bytes; xstrndup and xasprintf give the exact strings; an impossible request
 * (xreallocarray whose count * size overflows) aborts with "<program>: out of memory allocating N bytes" on
 * stderr naming the running program, checked in a forked child so that the abort is observed, not suffered.
 * No scratch files. */
#include <errno.h> /* program_invocation_short_name */
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "alloc.h"
#include "harness.h"

static void test_success(void)
{
    void *p = xmalloc(0), *q = xcalloc(0, 8), *r = xrealloc(NULL, 0);
    CHECK(p && q && r, "zero-byte requests return memory (%p %p %p)", p, q, r);
    free(p);
    free(q);
    free(r);
    unsigned char *z = xcalloc(64, 4);
    int zero = 1;
    for (int i = 0; i < 256; i++) zero &= z[i] == 0;
    CHECK(zero, "xcalloc memory is zeroed");
    z = xreallocarray(z, 128, 4);
    z[511] = 7;
    CHECK(z[0] == 0 && z[511] == 7, "xreallocarray keeps the old bytes and gives the new size");
    free(z);
    char *s = xstrndup("cohesive powder", 8);
    CHECK(!strcmp(s, "cohesive"), "xstrndup cuts after n bytes (got '%s')", s);
    free(s);
    s = xstrdup("");
    CHECK(s && s[0] == '\0', "xstrdup of the empty string");
    free(s);
    s = xasprintf("N_c = %g, k_n = %.0e", 100.0, 2e5);
    CHECK(!strcmp(s, "N_c = 100, k_n = 2e+05"), "xasprintf formats (got '%s')", s);
    free(s);
}

static void test_overflow_aborts(void)
{
    int err[2];
    if (pipe(err) != 0) {
        CHECK(0, "pipe failed");
        return;
    }
    pid_t pid = fork();
    if (pid == 0) {
        dup2(err[1], 2);
        close(err[0]);
        void *p = xreallocarray(NULL, SIZE_MAX / 2, 4); /* count * size overflows: must not return */
        printf("xreallocarray returned %p\n", p);
        _exit(0);
    }
    close(err[1]);
    char buf[512] = {0};
    size_t n = 0;
    ssize_t k;
    while (n < sizeof buf - 1 && (k = read(err[0], buf + n, sizeof buf - 1 - n)) > 0) n += (size_t)k;
    close(err[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT, "the overflowing request aborts (status %#x)",
          status);
    char *want = xasprintf("%s: out of memory allocating %zu bytes\n", program_invocation_short_name,
                           (size_t)SIZE_MAX);
    CHECK(!strcmp(buf, want), "the message names this program and the request (got '%s', want '%s')", buf,
          want);
    CHECK(strstr(buf, "test_alloc") != NULL, "the program's name is test_alloc's own (got '%s')", buf);
    free(want);
}

int main(void)
{
    test_success();
    test_overflow_aborts();
    return test_report();
}

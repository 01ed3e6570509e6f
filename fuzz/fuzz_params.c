/* fuzz_params.c: libFuzzer target for the command-line parameter parser (solver/params.c).
 *
 * Input: arbitrary bytes, cut into argv-like tokens at every '\n' and NUL (so a corpus file is readable,
 * one token a line: "--theta\n30\n--Nc=5"). Spaces stay inside tokens, so " 30" and "30 " reach strtod.
 * For every scene the tokens go
 *   1. to params_parse (as `dem SCENE TOKENS...` would), and
 *   2. as (name, value) pairs to params_set on a defaulted struct (as `dem resume DIR --t-max T` does).
 * Besides the sanitizers (ASan, UBSan) the target checks the parser's own contract and aborts on a breach:
 *   - the status is 0 or EXIT_BADINPUT; on EXIT_BADINPUT there is a non-empty message, on 0 none;
 *   - an accepted set validates (params_validate); after lone params_set calls params_validate may still
 *     refuse (the cross-parameter rules of the flow scenes: box, pile, grain count) but only with status 2
 *     and a message;
 *   - the values of an accepted set read back exactly: every `name: text` of params_visit, fed to params_set
 *     on fresh defaults, is accepted and gives the same value (the `params` file of a run round-trips);
 *   - params_write, params_help and params_describe run on it (output to /dev/null).
 * Ownership: tokens are copies in one buffer freed per input; causes are freed here. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"

#define MAX_TOKENS 256

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

static FILE *devnull;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    devnull = fopen("/dev/null", "w");
    if (!devnull) abort();
    return 0;
}

/* A value seen by params_visit, for the round-trip check. */
struct seen {
    char name[64];
    char text[64];
    double value;
};

struct seen_list {
    struct seen v[64];
    int n;
};

static void collect(void *ctx, const char *name, const char *unit, double value, const char *text)
{
    struct seen_list *l = ctx;
    (void)unit;
    if (l->n >= 64) abort(); /* the table has fewer parameters than this */
    struct seen *s = &l->v[l->n++];
    snprintf(s->name, sizeof s->name, "%s", name);
    snprintf(s->text, sizeof s->text, "%s", text);
    s->value = value;
}

static int same(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* An accepted parameter set must be written and read back to the same values. */
static void check_round_trip(const struct params *p, int scene)
{
    struct seen_list a = {.n = 0}, b = {.n = 0};
    struct params q;
    params_visit(p, collect, &a);
    params_defaults(&q, scene);
    for (int i = 0; i < a.n; i++) {
        char *cause = NULL;
        if (params_set(&q, a.v[i].name, a.v[i].text, &cause) != 0) {
            fprintf(stderr, "round trip: --%s %s refused: %s\n", a.v[i].name, a.v[i].text, cause);
            abort();
        }
    }
    params_visit(&q, collect, &b);
    if (a.n != b.n) abort();
    for (int i = 0; i < a.n; i++)
        if (strcmp(a.v[i].name, b.v[i].name) || !same(a.v[i].value, b.v[i].value)) {
            fprintf(stderr, "round trip: --%s %s read back as %s\n", a.v[i].name, a.v[i].text, b.v[i].text);
            abort();
        }
    params_write(p, devnull);
}

static void check_status(int rc, char *cause, const char *where)
{
    if (rc == 0 && cause) {
        fprintf(stderr, "%s: status 0 with a message '%s'\n", where, cause);
        abort();
    }
    if (rc != 0 && (rc != EXIT_BADINPUT || !cause || !*cause)) {
        fprintf(stderr, "%s: status %d, message %s\n", where, rc, cause ? cause : "(none)");
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *buf = malloc(size + 1);
    char *argv[MAX_TOKENS + 1];
    int argc = 0;
    memcpy(buf, data, size);
    buf[size] = '\0';
    /* tokens: the pieces between separators ('\n', NUL); a trailing separator ends the last token */
    char *start = buf;
    for (size_t k = 0; k <= size && argc < MAX_TOKENS; k++) {
        if (k == size || buf[k] == '\n' || buf[k] == '\0') {
            buf[k] = '\0';
            if (k < size || start < buf + k) argv[argc++] = start;
            start = buf + k + 1;
        }
    }
    argv[argc] = NULL;

    for (int scene = 0; scene < SCENE_COUNT; scene++) {
        struct params p;
        char mode = 0, *out = NULL, *cause = NULL;
        int rc = params_parse(&p, scene, argc, argv, &mode, &out, &cause);
        check_status(rc, cause, "params_parse");
        if (mode != 0 && mode != 'h' && mode != 'd' && mode != 'c') abort();
        if (rc == 0) {
            char *why = NULL;
            if (params_validate(&p, &why) != 0) {
                fprintf(stderr, "params_parse accepted a set that params_validate refuses: %s\n", why);
                abort();
            }
            check_round_trip(&p, scene);
        }
        free(cause);
        if (mode == 'h') params_help(scene, devnull);
        if (mode == 'd') params_describe(scene, devnull);

        /* the same tokens as name/value pairs for params_set */
        struct params s;
        params_defaults(&s, scene);
        for (int k = 0; k + 1 < argc; k += 2) {
            const char *name = argv[k][0] == '-' && argv[k][1] == '-' ? argv[k] + 2 : argv[k];
            cause = NULL;
            rc = params_set(&s, name, argv[k + 1], &cause);
            check_status(rc, cause, "params_set");
            free(cause);
            if (rc == 0) {
                /* a lone value passes its own range; a cross-parameter rule may still refuse the set */
                cause = NULL;
                rc = params_validate(&s, &cause);
                check_status(rc, cause, "params_validate after params_set");
                free(cause);
            }
        }
        cause = NULL;
        if (params_validate(&s, &cause) == 0) check_round_trip(&s, scene);
        free(cause);
    }
    free(buf);
    return 0;
}

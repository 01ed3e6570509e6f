/* fuzz_summary.c: libFuzzer target for the summary.yaml reader (solver/summary.c, summary_read).
 *
 * summary_read takes a path (there is no in-memory reader), so each input is written to one private
 * temporary file (made once, in /dev/shm when writable, else $TMPDIR, else /tmp; removed at exit) and read
 * from there.
 * Besides the sanitizers the target checks the reader's contract and aborts on a breach:
 *   - failure gives NULL and a non-empty message that starts with the path;
 *   - an accepted file renders (summary_render) and the rendering reads back to the same pairs: same keys
 *     in the same order, same types, same values (doubles bit for bit, NaN as NaN), same strings. This is
 *     the "summary.yaml round-trips" promise of summary.h applied to whatever the reader accepts;
 *   - every key is found by summary_get and the typed getters agree with the item's type. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "summary.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

static char path_in[4096];

static void remove_temp(void)
{
    unlink(path_in);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    const char *dir = getenv("TMPDIR");
    if (access("/dev/shm", W_OK) == 0) dir = "/dev/shm"; /* memory: twice the executions of a disk */
    else if (!dir || !*dir) dir = "/tmp";
    snprintf(path_in, sizeof path_in, "%s/fuzz-summary.XXXXXX", dir);
    int fd = mkstemp(path_in);
    if (fd < 0) {
        perror("fuzz_summary: mkstemp");
        abort();
    }
    close(fd);
    atexit(remove_temp);
    return 0;
}

static void put_file(const void *p, size_t n)
{
    FILE *f = fopen(path_in, "wb");
    if (!f || (n && fwrite(p, 1, n, f) != n) || fclose(f) != 0) {
        perror("fuzz_summary: write the temporary file");
        abort();
    }
}

static int same_item(const struct summary_item *a, const struct summary_item *b)
{
    if (strcmp(a->key, b->key) || a->type != b->type) return 0;
    switch (a->type) {
    case SUMMARY_F64: return (isnan(a->f64) && isnan(b->f64)) || memcmp(&a->f64, &b->f64, sizeof a->f64) == 0;
    case SUMMARY_I64: return a->i64 == b->i64;
    default: return strcmp(a->str, b->str) == 0;
    }
}

static void check_lookups(const summary *s)
{
    for (size_t i = 0; i < summary_count(s); i++) {
        const struct summary_item *it = summary_at(s, i);
        if (summary_get(s, it->key) != it) abort(); /* keys are unique: the first match is this one */
        double d;
        int64_t v;
        int f = summary_get_f64(s, it->key, &d), n = summary_get_i64(s, it->key, &v);
        const char *str = summary_get_str(s, it->key);
        if ((f == 0) != (it->type != SUMMARY_STR) || (n == 0) != (it->type == SUMMARY_I64) ||
            (str != NULL) != (it->type == SUMMARY_STR))
            abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *cause = NULL;
    put_file(data, size);
    summary *s = summary_read(path_in, &cause);
    if (!s) {
        if (!cause || strncmp(cause, path_in, strlen(path_in)) != 0) {
            fprintf(stderr, "summary_read failed with message %s\n", cause ? cause : "(none)");
            abort();
        }
        free(cause);
        return 0;
    }
    if (cause) abort();
    check_lookups(s);
    size_t len = 0;
    char *text = summary_render(s, &len, &cause);
    if (!text) {
        fprintf(stderr, "summary_render refused what summary_read accepted: %s\n", cause);
        abort();
    }
    put_file(text, len);
    summary *t = summary_read(path_in, &cause);
    if (!t) {
        fprintf(stderr, "the rendering of an accepted summary does not read back: %s\n--- rendering:\n%s\n", cause,
                text);
        abort();
    }
    if (summary_count(s) != summary_count(t)) {
        fprintf(stderr, "round trip: %zu pairs became %zu\n", summary_count(s), summary_count(t));
        abort();
    }
    for (size_t i = 0; i < summary_count(s); i++)
        if (!same_item(summary_at(s, i), summary_at(t, i))) {
            fprintf(stderr, "round trip: pair %zu (key '%s') changed\n--- rendering:\n%s\n", i,
                    summary_at(s, i)->key, text);
            abort();
        }
    free(text);
    summary_destroy(t);
    summary_destroy(s);
    return 0;
}

/* test_summary.c: summary.yaml writer and reader: round trip of every type bit-exactly (awkward doubles,
 * int64 extremes, strings that look like numbers or YAML syntax), the text itself (units comment, floats
 * always with a '.'), reader errors with line and column, atomic replacement under SIGKILL, and a write
 * failure (file size limit) that leaves the old file. Scratch under $TMPDIR (or /tmp), removed at the end. */
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "harness.h"
#include "summary.h"
#include "util.h"

static char dir[256];

static char *tpath(const char *name)
{
    return xasprintf("%s/%s", dir, name);
}

static int has(const char *s, const char *sub)
{
    return s && strstr(s, sub) != NULL;
}

static char *slurp(const char *p)
{
    FILE *f = fopen(p, "rb");
    if (!f) return NULL;
    char *buf = xcalloc(1, 1 << 20);
    size_t n = fread(buf, 1, (1 << 20) - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static void put(const char *p, const char *text)
{
    FILE *f = fopen(p, "wb");
    if (!f) return;
    fputs(text, f);
    fclose(f);
}

static const double doubles[] = {0.1,
                                 1.0 / 3.0,
                                 3.0,
                                 -0.0,
                                 0.0,
                                 1e-300,
                                 4.9406564584124654e-324,
                                 1e300,
                                 2.2250738585072014e-308,
                                 123456789012345680000.0,
                                 -2.5e-5,
                                 1e20,
                                 1e21,
                                 0.30000000000000004,
                                 6.02214076e23,
                                 1.7976931348623157e308,
                                 M_PI};
static const int64_t ints[] = {0, 1, -1, INT64_MAX, INT64_MIN, 4000, 1234567890123};
static const char *strings[] = {
    "incline", "0.1.0",  "",     "with: colon", "quote\"s and \\back", "ünïcödé µ",       "123",
    "3.5",     "true",   "null", "~",           "multi\nline",         "# not a comment", "  padded  ",
    "- dash",  "[1, 2]", ".nan", "tab\there"};
#define ND (sizeof doubles / sizeof doubles[0])
#define NI (sizeof ints / sizeof ints[0])
#define NS (sizeof strings / sizeof strings[0])

static void test_roundtrip(void)
{
    char *p = tpath("summary.yaml"), *cause = NULL, key[32];
    summary *s = summary_create();
    summary_set_str(s, "scene", "collision");
    for (size_t i = 0; i < ND; i++)
        snprintf(key, sizeof key, "d%zu", i), summary_set_f64(s, key, doubles[i]);
    for (size_t i = 0; i < NI; i++)
        snprintf(key, sizeof key, "i%zu", i), summary_set_i64(s, key, ints[i]);
    for (size_t i = 0; i < NS; i++)
        snprintf(key, sizeof key, "s%zu", i), summary_set_str(s, key, strings[i]);
    summary_set_f64(s, "nan", NAN);
    summary_set_f64(s, "pinf", INFINITY);
    summary_set_f64(s, "minf", -INFINITY);
    summary_set_i64(s, "scene", 7); /* replaced in place: keeps the first position */
    summary_set_str(s, "scene", "incline");
    CHECK(summary_count(s) == 1 + ND + NI + NS + 3, "count %zu", summary_count(s));
    CHECK(summary_write(s, p, &cause) == 0, "write: %s", cause ? cause : "");
    free(cause);
    cause = NULL;

    summary *r = summary_read(p, &cause);
    CHECK(r != NULL, "read: %s", cause ? cause : "");
    if (!r) goto done;
    CHECK(summary_count(r) == summary_count(s), "same count");
    int order = 1;
    for (size_t i = 0; i < summary_count(s) && i < summary_count(r); i++)
        order &= strcmp(summary_at(s, i)->key, summary_at(r, i)->key) == 0;
    CHECK(order && strcmp(summary_at(r, 0)->key, "scene") == 0, "keys in the order set");
    int ok = 1;
    for (size_t i = 0; i < ND; i++) {
        snprintf(key, sizeof key, "d%zu", i);
        const struct summary_item *it = summary_get(r, key);
        int same = it && it->type == SUMMARY_F64 && memcmp(&it->f64, &doubles[i], sizeof(double)) == 0;
        if (!same)
            printf("double %.17g came back as %s %.17g\n", doubles[i], it ? "" : "(missing)",
                   it ? it->f64 : 0);
        ok &= same;
    }
    CHECK(ok, "every double bit-exact and typed double (including -0.0, denormals, 3.0)");
    ok = 1;
    for (size_t i = 0; i < NI; i++) {
        snprintf(key, sizeof key, "i%zu", i);
        int64_t v = 0;
        ok &= summary_get_i64(r, key, &v) == 0 && v == ints[i];
    }
    CHECK(ok, "every int64 exact and typed int64");
    ok = 1;
    for (size_t i = 0; i < NS; i++) {
        snprintf(key, sizeof key, "s%zu", i);
        const char *v = summary_get_str(r, key);
        int same = v && strcmp(v, strings[i]) == 0;
        if (!same) printf("string '%s' came back as '%s'\n", strings[i], v ? v : "(not a string)");
        ok &= same;
    }
    CHECK(ok, "every string exact and typed string (numbers, YAML words, quotes, newlines, UTF-8)");
    double x = 0;
    CHECK(summary_get_f64(r, "nan", &x) == 0 && isnan(x), "nan");
    CHECK(summary_get_f64(r, "pinf", &x) == 0 && x == INFINITY, "+inf");
    CHECK(summary_get_f64(r, "minf", &x) == 0 && x == -INFINITY, "-inf");
    CHECK(summary_get_str(r, "scene") && strcmp(summary_get_str(r, "scene"), "incline") == 0,
          "replaced value");
    CHECK(summary_get_f64(r, "i5", &x) == 0 && x == 4000.0, "int read as double on request");
    CHECK(summary_get_i64(r, "d2", &(int64_t){0}) == -1 && summary_get_str(r, "d2") == NULL &&
              summary_get(r, "absent") == NULL,
          "wrong-type and missing lookups refused");

    char *text = slurp(p);
    CHECK(text && text[0] == '#' && has(text, "d (mean grain diameter)") && has(text, "(d/g)^1/2") &&
              has(text, "m g"),
          "units comment at the top");
    CHECK(has(text, "\nscene: \"incline\"\n") && has(text, "\nd0: 0.1\n") && has(text, "\nd2: 3.0\n") &&
              has(text, "\nd3: -0.0\n") && has(text, "\nd10: -2.5e-05\n") && has(text, "\nd11: 1.0e+20\n") &&
              has(text, "\ni3: 9223372036854775807\n") && has(text, "\nnan: .nan\n") &&
              has(text, "\nminf: -.inf\n"),
          "flat key: value text, floats always with a '.':\n%s", text ? text : "(unreadable)");
    CHECK(!has(text, "---") && !has(text, "\n..."), "no document markers");
    free(text);
    summary_destroy(r);
done:
    summary_destroy(s);
    free(cause);
    free(p);
}

static void test_reader(void)
{
    char *p = tpath("hand.yaml"), *cause = NULL;
    put(p, "# written by hand\nscene: incline   # trailing comment\nn_grains: 12\nv_s: 1e-3\nflag: 'yes'\n"
           "empty: \"\"\nplain: hello world\nneg: -7\nbig: 99999999999999999999\n");
    summary *r = summary_read(p, &cause);
    CHECK(r != NULL, "hand-written file: %s", cause ? cause : "");
    if (r) {
        int64_t n = 0;
        double v = 0, big = 0;
        CHECK(summary_get_str(r, "scene") && strcmp(summary_get_str(r, "scene"), "incline") == 0,
              "plain string");
        CHECK(summary_get_i64(r, "n_grains", &n) == 0 && n == 12, "plain int");
        CHECK(summary_get_f64(r, "v_s", &v) == 0 && v == 1e-3 && summary_get(r, "v_s")->type == SUMMARY_F64,
              "plain float without a dot");
        CHECK(summary_get_str(r, "flag") && strcmp(summary_get_str(r, "flag"), "yes") == 0, "single-quoted");
        CHECK(summary_get_str(r, "empty") && !summary_get_str(r, "empty")[0], "empty string");
        CHECK(summary_get_str(r, "plain") && strcmp(summary_get_str(r, "plain"), "hello world") == 0,
              "spaces");
        CHECK(summary_get_i64(r, "neg", &n) == 0 && n == -7, "negative int");
        CHECK(summary_get_f64(r, "big", &big) == 0 && summary_get(r, "big")->type == SUMMARY_F64 &&
                  big == 1e20,
              "integer beyond int64 read as double");
        summary_destroy(r);
    }
    free(cause);
    cause = NULL;

    struct {
        const char *text, *want;
    } bad[] = {
        {"a: 1\nb:\n  c: 2\n", ":3:3: nested mapping"},
        {"a: 1\nb: [1, 2]\n", ":2:4: sequence"},
        {"a: 1\nb: c: d\n", ":2:5: mapping values are not allowed"},
        {"a: 1\na: 2\n", ":2:1: duplicate key"},
        {"- 1\n- 2\n", ":1:1: sequence"},
        {"just a scalar\n", ":1:1: a bare scalar"},
        {"a: 1\n---\nb: 2\n", "more than one YAML document"},
        {"a: &x 1\nb: *x\n", ":2:4: alias"},
        {"# nothing\n", "empty"},
        {"a: \"unterminated\n", ":2:1: "},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        put(p, bad[i].text);
        r = summary_read(p, &cause);
        CHECK(!r && has(cause, p) && has(cause, bad[i].want), "refused '%s' with '%s': got '%s'", bad[i].text,
              bad[i].want, cause ? cause : "(accepted)");
        summary_destroy(r);
        free(cause);
        cause = NULL;
    }
    char *missing = tpath("absent.yaml");
    r = summary_read(missing, &cause);
    CHECK(!r && has(cause, missing) && has(cause, "No such file"), "missing file: '%s'", cause);
    free(cause);
    free(missing);
    free(p);
}

/* ---- atomicity ---- */

#define NKEYS 500 /* ~12 kB per file */

static int write_gen(const char *p, int64_t gen)
{
    summary *s = summary_create();
    char key[32], *cause = NULL;
    summary_set_i64(s, "generation", gen);
    for (int i = 0; i < NKEYS; i++) {
        snprintf(key, sizeof key, "k%04d", i);
        summary_set_f64(s, key, (double)gen + i / 8.0);
    }
    summary_set_i64(s, "generation_end", gen);
    int rc = summary_write(s, p, &cause);
    free(cause);
    summary_destroy(s);
    return rc;
}

static int64_t check_gen(const char *p)
{
    char *cause = NULL;
    summary *s = summary_read(p, &cause);
    int64_t g = -1, g2 = -2;
    int ok = s && summary_count(s) == NKEYS + 2 && summary_get_i64(s, "generation", &g) == 0 &&
             summary_get_i64(s, "generation_end", &g2) == 0 && g == g2;
    for (int i = 0; ok && i < NKEYS; i++) {
        double v = 0;
        ok = summary_get_f64(s, summary_at(s, (size_t)i + 1)->key, &v) == 0 && v == (double)g + i / 8.0;
    }
    if (!ok) printf("summary kill test: broken file: %s\n", cause ? cause : "inconsistent content");
    free(cause);
    summary_destroy(s);
    return ok ? g : -1;
}

static void test_kill(void)
{
    char *p = tpath("killed.yaml");
    CHECK(write_gen(p, 0) == 0, "first generation");
    /* kill moments uniform in [0.05, 1.2] T, T the time a fresh child takes to write 4 generations */
    double tw = wall_seconds();
    pid_t cal = fork();
    if (cal == 0) {
        for (int64_t g = 1; g <= 4; g++)
            write_gen(p, g);
        _exit(0);
    }
    waitpid(cal, NULL, 0);
    tw = wall_seconds() - tw;
    int64_t last = check_gen(p);
    CHECK(last == 4, "calibration writer finished");
    uint64_t s = 0x2545f4914f6cdd1dULL; /* fixed seed */
    /* at least 60 kills, and more (up to 600) until 10 have landed inside a write and 5 after a commit: where
     * the kills land depends on the machine's speed (sanitizers, load), the checks below do not */
    int kills = 0, intact = 0, advanced = 0, mid_write = 0, k = 0;
    for (; k < 60 || ((mid_write < 10 || advanced < 5) && k < 600); k++) {
        /* every 60 kills with too few commits between: writes got slower since the calibration (the disk
         * busy with another program's fsyncs), so the moments stretch to match */
        if (k > 0 && k % 60 == 0 && advanced < 5) tw *= 2;
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        double u = (double)(s >> 11) * 0x1.0p-53;
        pid_t pid = fork();
        if (pid == 0) {
            for (int64_t g = last + 1;; g++)
                write_gen(p, g);
        }
        usleep((useconds_t)(1e6 * tw * (0.05 + 1.15 * u)));
        kill(pid, SIGKILL);
        int st;
        waitpid(pid, &st, 0);
        kills += WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL;
        char *tmp = xasprintf("%s/.killed.yaml.tmp.%ld", dir, (long)pid);
        struct stat sb;
        if (stat(tmp, &sb) == 0) mid_write++, unlink(tmp);
        free(tmp);
        int64_t g = check_gen(p);
        intact += g >= last;
        advanced += g > last;
        if (g >= 0) last = g;
    }
    printf("info summary kill test: %d kills, %d in the middle of a write; intact after %d, new content "
           "after %d\n",
           kills, mid_write, intact, advanced);
    CHECK(kills == k && intact == k,
          "summary.yaml parsed and was one whole generation after %d of %d kills (%d children)", intact, kills, k);
    CHECK(mid_write >= 10 && advanced >= 5, "kills inside writes (%d) and commits between them (%d)",
          mid_write, advanced);
    free(p);
}

static void test_write_failure(void)
{
    char *p = tpath("limited.yaml");
    CHECK(write_gen(p, 11) == 0, "old file");
    int fd[2];
    if (pipe(fd) != 0) return;
    pid_t pid = fork();
    if (pid == 0) {
        struct rlimit rl = {8192, 8192};
        signal(SIGXFSZ, SIG_IGN);
        setrlimit(RLIMIT_FSIZE, &rl);
        summary *s = summary_create();
        char key[32], *cause = NULL;
        for (int i = 0; i < 4 * NKEYS; i++)
            snprintf(key, sizeof key, "k%04d", i), summary_set_f64(s, key, i);
        int rc = summary_write(s, p, &cause);
        if (cause && write(fd[1], cause, strlen(cause)) < 0) _exit(3);
        _exit(rc != 0 ? 0 : 1);
    }
    close(fd[1]);
    char msg[1024] = "";
    ssize_t n = read(fd[0], msg, sizeof msg - 1);
    msg[n > 0 ? n : 0] = '\0';
    close(fd[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0 && has(msg, p) && has(msg, "File too large"),
          "write beyond the file size limit reported: '%s'", msg);
    CHECK(check_gen(p) == 11, "old summary intact");
    free(p);
}

int main(void)
{
    const char *t = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/cohesim-summary-XXXXXX", t && t[0] ? t : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_roundtrip();
    test_reader();
    test_kill();
    test_write_failure();
    char *cmd = xasprintf("rm -rf '%s'", dir);
    if (system(cmd) != 0) printf("could not remove %s\n", dir);
    free(cmd);
    return test_report();
}

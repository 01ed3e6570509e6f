/* test_campaign.c: campaign expansion (products, zips, ranges, exclusions, replicas, per-scene defaults) with
 * exact expected job sets; canonical identity; and every error class with its line and column. The solver
 * table is a fixed describe text here, so no dem is needed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "campaign.h"
#include "fixtures.h"
#include "harness.h"
#include "xalloc.h"

/* expansion into "scene P=v P=v r=K" lines, for the parameters named in `show` */
struct collect {
    const char *const *show;
    struct sbuf out;
    char hashes[64][65];
    long long seeds[64];
    int n;
};

static int collect_one(void *ctx, const struct cjob *j)
{
    struct collect *c = ctx;
    sbuf_add(&c->out, j->scene);
    for (const char *const *s = c->show; *s; s++) {
        int i = demdesc_find(j->desc, *s);
        if (i >= 0) sbuf_addf(&c->out, " %s=%s", *s, j->texts[i]);
    }
    if (j->replica) sbuf_addf(&c->out, " r=%d", j->replica);
    sbuf_addc(&c->out, '\n');
    if (c->n < 64) {
        memcpy(c->hashes[c->n], j->hash, 65);
        c->seeds[c->n] = j->seed;
    }
    c->n++;
    return 0;
}

static struct tables T;

/* parse + expand; returns the listing (fresh) or NULL with the errors printed */
static char *expand(const char *yaml, const char *const *show, struct collect *keep)
{
    struct campaign *c = NULL;
    char *errors = NULL;
    if (campaign_parse("t.yaml", yaml, strlen(yaml), describe, &T, &c, &errors) != 0) {
        printf("unexpected errors:\n%s", errors);
        free(errors);
        return NULL;
    }
    struct collect col = {show, {0}, {{0}}, {0}, 0};
    campaign_expand(c, collect_one, &col, NULL);
    campaign_destroy(c);
    if (keep) *keep = col;
    return sbuf_take(&col.out);
}

static void check_expansion(const char *what, const char *yaml, const char *const *show, const char *want)
{
    char *got = expand(yaml, show, NULL);
    CHECK(got && !strcmp(got, want), "%s:\n--- got\n%s--- want\n%s", what, got ? got : "(error)\n", want);
    free(got);
}

/* the error text must contain "t.yaml:POS: error: " followed somewhere by `needle` */
static void check_error(const char *what, const char *yaml, const char *pos, const char *needle)
{
    struct campaign *c = NULL;
    char *errors = NULL;
    int rc = campaign_parse("t.yaml", yaml, strlen(yaml), describe, &T, &c, &errors);
    char *prefix = pos ? xasprintf("t.yaml:%s: error: ", pos) : xstrdup("t.yaml: error: ");
    const char *at = errors ? strstr(errors, prefix) : NULL;
    int ok = rc != 0 && !c && at && strstr(at, needle) && strchr(at, '\n') >= strstr(at, needle);
    CHECK(ok, "%s: expected '%s...%s', got:\n%s", what, prefix, needle, errors ? errors : "(no error)");
    if (ok) printf("ok   %s -> %.*s\n", what, (int)(strchr(at, '\n') - at), at);
    free(prefix);
    free(errors);
    campaign_destroy(c);
}

static const char *const show_nt[] = {"Nc", "theta", NULL};
static const char *const show_all[] = {"Nc", "kn", "Q", "theta", "H", NULL};

static void test_expansions(void)
{
    check_expansion("cartesian product, last axis fastest",
                    "campaign: p\nscene: incline\naxes:\n  Nc: [0, 100]\n  theta: [20, 25, 30]\n", show_nt,
                    "incline Nc=0 theta=20\nincline Nc=0 theta=25\nincline Nc=0 theta=30\n"
                    "incline Nc=100 theta=20\nincline Nc=100 theta=25\nincline Nc=100 theta=30\n");
    check_expansion("zip group advances together",
                    "campaign: z\nscene: incline\naxes:\n  kn: [1e5, 2e5]\n  theta: [20, 25]\n  Q: [1, 2]\n"
                    "zip: [[kn, Q]]\n",
                    show_all,
                    "incline Nc=0 kn=100000 Q=1 theta=20 H=20\nincline Nc=0 kn=100000 Q=1 theta=25 H=20\n"
                    "incline Nc=0 kn=200000 Q=2 theta=20 H=20\nincline Nc=0 kn=200000 Q=2 theta=25 H=20\n");
    check_expansion("zip group may repeat a value on one axis (distinct tuples)",
                    "campaign: z\nscene: incline\naxes:\n  kn: [1e5, 2e5, 2e5]\n  Q: [1, 1, 2]\n"
                    "zip: [[kn, Q]]\n",
                    show_all,
                    "incline Nc=0 kn=100000 Q=1 theta=25 H=20\nincline Nc=0 kn=200000 Q=1 theta=25 H=20\n"
                    "incline Nc=0 kn=200000 Q=2 theta=25 H=20\n");
    check_expansion(
        "range with a float step is canonicalised (0.1+0.2 = 0.3)",
        "campaign: r\nscene: incline\naxes:\n  Nc: {range: [0, 0.3, 0.1]}\n", show_nt,
        "incline Nc=0 theta=25\nincline Nc=0.1 theta=25\nincline Nc=0.2 theta=25\nincline Nc=0.3 theta=25\n");
    check_expansion(
        "range includes its stop; linspace",
        "campaign: r\nscene: incline\naxes:\n  theta: {range: [20, 22, 0.5]}\n  Nc: {linspace: [0, 1, 3]}\n",
        show_nt,
        "incline Nc=0 theta=20\nincline Nc=0.5 theta=20\nincline Nc=1 theta=20\n"
        "incline Nc=0 theta=20.5\nincline Nc=0.5 theta=20.5\nincline Nc=1 theta=20.5\n"
        "incline Nc=0 theta=21\nincline Nc=0.5 theta=21\nincline Nc=1 theta=21\n"
        "incline Nc=0 theta=21.5\nincline Nc=0.5 theta=21.5\nincline Nc=1 theta=21.5\n"
        "incline Nc=0 theta=22\nincline Nc=0.5 theta=22\nincline Nc=1 theta=22\n");
    check_expansion(
        "logspace over values (exact decades)",
        "campaign: l\nscene: incline\naxes:\n  kn: {logspace: [1e5, 1e7, 5]}\n", show_all,
        "incline Nc=0 kn=100000 Q=8.7 theta=25 H=20\nincline Nc=0 kn=316227.766017 Q=8.7 theta=25 H=20\n"
        "incline Nc=0 kn=1000000 Q=8.7 theta=25 H=20\nincline Nc=0 kn=3162277.66017 Q=8.7 theta=25 H=20\n"
        "incline Nc=0 kn=10000000 Q=8.7 theta=25 H=20\n");
    check_expansion("exclusions: a point and a value list",
                    "campaign: e\nscene: incline\naxes:\n  Nc: [0, 100]\n  theta: [20, 25, 30]\n"
                    "exclude:\n  - {Nc: 0, theta: 20}\n  - {theta: [30]}\n",
                    show_nt, "incline Nc=0 theta=25\nincline Nc=100 theta=20\nincline Nc=100 theta=25\n");
    check_expansion("exclusion matches canonically (2.0e1 == 20)",
                    "campaign: e\nscene: incline\naxes:\n  theta: [20, 25]\nexclude:\n  - {theta: 2.0e1}\n",
                    show_nt, "incline Nc=0 theta=25\n");
    check_expansion(
        "per-scene defaults, scenes outermost",
        "campaign: s\nscenes:\n  incline: {H: 10}\n  ramp: {H: 30}\nparams: {Nc: 50}\naxes:\n"
        "  theta: [20, 25]\n",
        show_all,
        "incline Nc=50 kn=200000 Q=8.7 theta=20 H=10\nincline Nc=50 kn=200000 Q=8.7 theta=25 H=10\n"
        "ramp Nc=50 kn=200000 Q=8.7 theta=20 H=30\nramp Nc=50 kn=200000 Q=8.7 theta=25 H=30\n");
    check_expansion("exclude by scene",
                    "campaign: s\nscenes: [incline, ramp]\naxes:\n  theta: [20, 25]\nexclude:\n"
                    "  - {scene: ramp, theta: 20}\n",
                    show_nt, "incline Nc=0 theta=20\nincline Nc=0 theta=25\nramp Nc=0 theta=25\n");
    check_expansion("a single value is an axis of one; no axes is one job",
                    "campaign: one\nscene: incline\naxes:\n  theta: 22.5\n", show_nt,
                    "incline Nc=0 theta=22.5\n");
    check_expansion("no axes at all", "campaign: none\nscene: incline\nparams: {Nc: 10}\n", show_nt,
                    "incline Nc=10 theta=25\n");

    /* replicas: seeds derived, distinct, reproducible */
    struct collect a, b;
    char *ga = expand("campaign: rep\nscene: incline\naxes:\n  Nc: [0, 100]\nreplicas: 3\n", show_nt, &a);
    char *gb = expand("campaign: rep\nscene: incline\naxes:\n  Nc: [0, 100]\nreplicas: 3\n", show_nt, &b);
    CHECK(ga &&
              !strcmp(ga,
                      "incline Nc=0 theta=25\nincline Nc=0 theta=25 r=1\nincline Nc=0 theta=25 r=2\n"
                      "incline Nc=100 theta=25\nincline Nc=100 theta=25 r=1\nincline Nc=100 theta=25 r=2\n"),
          "replicas listing:\n%s", ga ? ga : "(error)");
    int distinct = 1, same = 1;
    for (int i = 0; i < a.n; i++) {
        for (int j = 0; j < i; j++)
            if (a.seeds[i] == a.seeds[j] || !strcmp(a.hashes[i], a.hashes[j])) distinct = 0;
        if (a.seeds[i] != b.seeds[i] || strcmp(a.hashes[i], b.hashes[i])) same = 0;
    }
    CHECK(a.n == 6 && distinct, "replicas have distinct hashes and seeds");
    CHECK(same, "re-expansion gives the same hashes and seeds");
    CHECK(a.seeds[0] >= 0 && a.seeds[0] <= 2147483647, "seed in the solver's range: %lld", a.seeds[0]);
    free(ga);
    free(gb);
}

static char *hash_of(const char *yaml)
{
    struct collect c;
    char *l = expand(yaml, show_nt, &c);
    free(l);
    if (!l || c.n != 1) return xstrdup("(error)");
    return xstrdup(c.hashes[0]);
}

static int capture_identity(void *ctx, const struct cjob *j)
{
    char **id = ctx;
    *id = xstrdup(j->identity);
    return 0;
}

static void test_identity(void)
{
    char *h1 = hash_of("campaign: a\nscene: incline\naxes:\n  theta: [25]\n");
    char *h2 = hash_of("campaign: b\nscene: incline\nparams: {theta: 25.0}\n");
    char *h3 = hash_of("campaign: c\nscene: incline\naxes:\n  theta: [2.5e1]\n  Nc: [0]\n");
    char *h4 = hash_of("campaign: d\nscene: incline\n"); /* theta left at its default, 25 */
    char *h5 =
        hash_of("campaign: e\nscene: incline\nparams: {theta: 25.000000000001}\n"); /* beyond 12 digits */
    char *h6 = hash_of("campaign: f\nscene: incline\nparams: {theta: 25.00001}\n");
    char *h7 = hash_of("campaign: g\nscene: incline\nmodel: hertz_dmt\n");
    char *h8 = hash_of("campaign: h\nscene: incline\nparams: {Nc: -0.0}\n");
    char *h9 = hash_of("campaign: i\nscene: ramp\n");
    CHECK(!strcmp(h1, h2) && !strcmp(h1, h3) && !strcmp(h1, h4),
          "25, 25.0, 2.5e1 and the default are one job: %s %s %s %s", h1, h2, h3, h4);
    CHECK(!strcmp(h1, h5), "a difference beyond 12 significant digits is the same job");
    CHECK(strcmp(h1, h6) != 0, "25.00001 is another job");
    CHECK(strcmp(h1, h7) != 0, "another model is another job");
    CHECK(!strcmp(h4, h8), "-0 is folded to 0");
    CHECK(strcmp(h4, h9) != 0, "another scene is another job");
    CHECK(strlen(h1) == 64, "hash is 64 hex digits");
    free(h1), free(h2), free(h3), free(h4), free(h5), free(h6), free(h7), free(h8), free(h9);
    /* the identity text lists every parameter but threads (and the derived seed), in byte order */
    struct campaign *c = NULL;
    char *errors = NULL;
    const char *y = "campaign: t\nscene: incline\nparams: {Nc: 100, theta: 22.5}\n";
    campaign_parse("t.yaml", y, strlen(y), describe, &T, &c, &errors);
    char *id = NULL;
    if (c) campaign_expand(c, capture_identity, &id, NULL);
    const char *want = "{\"params\":{\"H\":20,\"Nc\":100,\"Q\":8.7,\"dt-factor\":50,\"kn\":200000,"
                       "\"model\":\"hooke_jkr\",\"steps\":10,\"tag\":\"x\",\"theta\":22.5},\"replica\":0,"
                       "\"scene\":\"incline\"}";
    CHECK(id && !strcmp(id, want), "canonical identity JSON:\n got  %s\n want %s", id ? id : "(none)", want);
    free(id);
    free(errors);
    campaign_destroy(c);
}

#define HDR "campaign: x\nscene: incline\n"
static void test_errors(void)
{
    check_error("unknown top-level key", HDR "thetaa: 3\n", "3:1", "unknown key 'thetaa'");
    check_error("unknown parameter in axes, with a hint", HDR "axes:\n  Ncc: [1]\n", "4:3",
                "unknown key 'Ncc' in axes: not a parameter of scene incline (did you mean 'Nc'?)");
    check_error("wrong type (string for a double)", HDR "axes:\n  Nc: [0, abc]\n", "4:11",
                "wrong type for Nc: 'abc' is a string, expected a number");
    check_error("wrong type (fraction for an int)", HDR "axes:\n  steps: [2.5]\n", "4:11",
                "wrong type for steps: 2.5 is not an integer");
    check_error("wrong type (list where a value is expected)", HDR "params:\n  Nc: [1, 2]\n", "4:7",
                "wrong type for Nc: got a list, expected a single value");
    check_error("wrong type of a section", HDR "axes: [1, 2]\n", "3:7",
                "wrong type for axes: got a list, expected a mapping");
    check_error("value out of the solver's range", HDR "axes:\n  theta: [30, 95]\n", "4:15",
                "value 95 out of the solver's range for theta: expected 0 <= theta <= 90 (deg)");
    check_error("exclusive minimum", HDR "params:\n  kn: 0\n", "4:7",
                "value 0 out of the solver's range for kn: expected 0 < kn");
    check_error("choice out of range", HDR "model: hooke\n", "3:8",
                "value 'hooke' out of the solver's range for model: expected one of hooke_jkr, hertz_dmt, "
                "hooke_dmt_hyst");
    check_error("not finite", HDR "axes:\n  Nc: [.nan]\n", "4:8", "is not finite");
    check_error("empty axis (list)", HDR "axes:\n  Nc: []\n", "4:7", "empty axis 'Nc'");
    check_error("empty axis (linspace of 0 points)", HDR "axes:\n  Nc: {linspace: [0, 1, 0]}\n", "4:18",
                "empty axis 'Nc'");
    check_error("empty axis (backwards range)", HDR "axes:\n  theta: {range: [30, 20, 1]}\n", "4:18",
                "empty axis 'theta'");
    check_error("empty axis (no value)", HDR "axes:\n  Nc:\n", "4:6", "empty axis 'Nc'");
    check_error("duplicate axis", HDR "axes:\n  Nc: [0]\n  theta: [20]\n  Nc: [1]\n", "6:3",
                "duplicate axis 'Nc' (first at line 4, column 3)");
    check_error("axis also fixed", HDR "params: {Nc: 5}\naxes:\n  Nc: [1]\n", "5:3",
                "duplicate axis 'Nc': it is also fixed in params");
    check_error("duplicate value in an axis", HDR "axes:\n  Nc: [1, 1.0]\n", "4:11",
                "duplicate value 1.0 in axis 'Nc'");
    check_error("duplicate key", HDR "campaign: y\n", "3:1", "duplicate key 'campaign'");
    check_error("malformed YAML (unclosed list)", HDR "axes:\n  Nc: [0, 1\n", "5:1", "malformed YAML");
    check_error("malformed YAML (tab)", "campaign: x\n\tscene: incline\n", "2:1", "malformed YAML");
    check_error("unknown axis form", HDR "axes:\n  Nc: {linspan: [0, 1, 3]}\n", "4:8",
                "unknown key 'linspan' in axis 'Nc': expected one of values, range, linspace, logspace (did "
                "you mean 'linspace'?)");
    check_error("zip with mismatched lengths", HDR "axes:\n  kn: [1, 2]\n  Q: [1, 2, 3]\nzip: [[kn, Q]]\n",
                "6:12", "zip group mixes lengths: axis 'Q' has 3 values but 'kn' has 2");
    check_error("a value that underflows to a denormal (dem refuses it)", HDR "params: {Nc: 1e-310}\n", "3:14",
                "value '1e-310' for Nc is beyond the range of a double");
    check_error("a value that underflows to 0", HDR "params: {Nc: 1e-400}\n", "3:14",
                "value '1e-400' for Nc is beyond the range of a double");
    check_error("a value that overflows", HDR "params: {kn: 1e400}\n", "3:14",
                "value '1e400' for kn is beyond the range of a double");
    check_expansion("an exact zero written with a tiny exponent is zero", HDR "params: {Nc: 0.0e-400}\n", show_nt,
                    "incline Nc=0 theta=25\n");
    check_error("a one-axis zip group with a repeated value", HDR "axes:\n  kn: [1e5, 100000]\nzip: [[kn]]\n", "4:13",
                "duplicate entry 2 of the zip group starting at axis 'kn'");
    check_error("zip group with a repeated tuple", HDR "axes:\n  kn: [1, 2, 2.0]\n  Q: [1, 3, 3]\nzip: [[kn, Q]]\n",
                "4:14", "duplicate entry 3 of the zip group starting at axis 'kn': every zipped value equals entry 2");
    check_error("zip of an unknown axis", HDR "axes:\n  kn: [1, 2]\nzip: [[kn, Qq]]\n", "5:12",
                "unknown key 'Qq' in zip");
    check_error("unknown key in run", HDR "run: {max_attempt: 3}\n", "3:7",
                "unknown key 'max_attempt' in run: expected one of max_attempts, time_limit, grace, threads "
                "(did you mean 'max_attempts'?)");
    check_error("bad duration", HDR "run: {time_limit: soon}\n", "3:19",
                "wrong value for run.time_limit: 'soon'");
    check_error("missing campaign name", "scene: incline\n", "1:1", "missing key 'campaign'");
    check_error("unknown scene", "campaign: x\nscene: inclin\n", "2:8", "unknown scene 'inclin'");
    check_error("threads are sweep's", HDR "axes:\n  threads: [1, 2]\n", "4:3", "threads are set by sweep");
    check_error("a fixed parameter some scene lacks",
                "campaign: x\nscenes: [incline, collision]\nparams: {theta: 20}\n", "3:10",
                "unknown key 'theta': not a parameter of scene collision");
    check_error("unknown parameter in exclude", HDR "axes:\n  Nc: [0]\nexclude: [{Ncc: 0}]\n", "5:12",
                "unknown key 'Ncc' in exclude");
    check_error("replicas out of range", HDR "replicas: 0\n", "3:11", "value 0 out of range for replicas");
    check_error("explicit seed with replicas", HDR "params: {seed: 7}\nreplicas: 3\n", "4:11",
                "replicas: 3 conflicts with an explicit seed");
    check_error("empty campaign", "", NULL, "empty campaign");
    check_error("too many jobs",
                HDR "axes:\n  Nc: {linspace: [0, 1, 1000]}\n  theta: {linspace: [1, 2, 1000]}\n"
                    "  H: {linspace: [1, 2, 1000]}\n",
                NULL, "the campaign expands to 1e+09 jobs (before exclusions)");
    /* a value with line breaks stays on its line (tests/orch/regress/campaign-newline-in-value.yaml) */
    {
        struct campaign *c = NULL;
        char *errors = NULL;
        const char *y = "campaign: x\nscene: \"inc\\nline\"\nparams: {theta: \"20\\n\\rdeg\"}\n";
        campaign_parse("t.yaml", y, strlen(y), describe, &T, &c, &errors);
        int lines = 0, bad = 0;
        for (char *l = errors; l && *l; l = strchr(l, '\n') + 1) {
            lines++;
            if (strncmp(l, "t.yaml:", 7) != 0) bad++;
            if (!strchr(l, '\n')) break;
        }
        CHECK(errors && lines >= 1 && bad == 0 && strstr(errors, "'inc\\nline'"),
              "values with line breaks are escaped, every line names the file:\n%s",
              errors ? errors : "(none)");
        free(errors);
        campaign_destroy(c);
    }
    /* duplicate detection is not quadratic: 200000 values (tests/orch/regress/campaign-quadratic-axis.yaml)
     */
    {
        struct campaign *c = NULL;
        char *errors = NULL;
        const char *y = HDR "axes:\n  Nc: {range: [0, 199999, 1]}\n";
        double t0 = now_mono();
        int rc = campaign_parse("t.yaml", y, strlen(y), describe, &T, &c, &errors);
        double dt = now_mono() - t0;
        CHECK(rc == 0, "200000-value axis accepted: %s", errors ? errors : "");
        printf("ok   200000-value axis validated in %.2f s\n", dt);
        free(errors);
        campaign_destroy(c);
    }
    /* several problems are all reported, each with its own position */
    struct campaign *c = NULL;
    char *errors = NULL;
    const char *y = HDR "axes:\n  Nc: [abc]\n  theta: [95]\nbogus: 1\n";
    campaign_parse("t.yaml", y, strlen(y), describe, &T, &c, &errors);
    CHECK(errors && strstr(errors, "t.yaml:6:1: error: unknown key 'bogus'") &&
              strstr(errors, "t.yaml:4:8: error: wrong type") &&
              strstr(errors, "t.yaml:5:11: error: value 95"),
          "all errors at once:\n%s", errors ? errors : "(none)");
    CHECK(!c, "no campaign handle for an invalid file");
    free(errors);
}

int main(void)
{
    test_expansions();
    test_identity();
    test_errors();
    tables_free(&T);
    return test_report();
}

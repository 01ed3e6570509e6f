/* test_params.c: table-driven invalid-parameter tests of the parser (solver/params.c), in process.
 *
 * The table is read back from params_describe, i.e. exactly the YAML `dem SCENE --describe` prints
 * (solver/main.c), not from params.c's internals: every parameter of every scene is walked and given
 *   negative (-1), zero, NaN, inf, -inf, huge (1e308), "abc", a unit suffix ("20d", "0.5deg"), "" (nothing
 *   after '='), a fraction for ints ("1.5"), just below the minimum, just above the maximum, and for choices
 *   an unknown word, a wrong case and an index;
 * each is expected to be refused or accepted as the described range says (inclusive bounds, `min_exclusive`,
 * `.inf`). A refusal must be EXIT_BADINPUT with a message naming --NAME; a range refusal must also print the
 * allowed range as `[lo, hi]` / `(lo, hi]` (%g, the form of params.c's messages) -- schema/dem-cli.md:
 * "stderr names the parameter, its value and the allowed range". Refusals of malformed values (not a number,
 * not an integer) are checked for the range too, in one check for all scenes (they lacked it until 36b4d3c).
 * The values at the bounds (and just inside an exclusive minimum) are accepted and stored exactly, except
 * that for Lx, Ly and H of the flow scenes a cross-parameter rule (params_validate: the periodic box holds 3
 * cells of d_max + skin, the pile at least one grain, at most PARAMS_MAX_GRAINS grains) may forbid a bound
 * with the other parameters at their defaults: there a refusal by that rule (status 2, --NAME named, not
 * "out of range") is accepted as the outcome. The rules themselves are probed in named_cases() with values
 * chosen from the rule (3 cells of 1 + p + skin), not from the table, so they survive range changes.
 * Both spellings "--name value" and "--name=value" are used (alternating by case).
 * Strict number syntax (hardening finding #8): every numeric parameter is also given hexadecimal, blanks
 * before/after, nan(...) payloads and other partial forms (refused as malformed, range stated), texts that
 * underflow to 0 or to a subnormal double or overflow (refused with the range), the accepted spellings of
 * an allowed value (leading +, exponent, upper-case E, inf/infinity/nan in any case where the range
 * allows them), and itself twice (refused naming the key); the values sweep prints (%.12g, and %.17g as in
 * the params file) are accepted and read back to strtod's value.
 * Deterministic, in process, well under a second. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "params.h"

#define MAXP 64

struct dp { /* one parameter as --describe lists it */
    char name[64], type[16];
    int has_min, has_max, min_excl, inf_max;
    double min, max;
    char choices[8][32];
    int nchoices;
};

/* Parse the describe YAML of a scene: the line layout params_describe writes (schema/dem-cli.md). */
static int describe_table(int scene, struct dp *t)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    params_describe(scene, f);
    fclose(f);
    int n = -1;
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        char v[256];
        if (sscanf(line, "  - name: %63s", v) == 1) {
            if (++n >= MAXP) break;
            memset(&t[n], 0, sizeof t[n]);
            snprintf(t[n].name, sizeof t[n].name, "%.63s", v);
        } else if (n < 0) {
            continue;
        } else if (sscanf(line, "    type: %15s", t[n].type) == 1) {
        } else if (sscanf(line, "    min: %255s", v) == 1) {
            t[n].has_min = 1;
            t[n].min = strtod(v, NULL);
        } else if (sscanf(line, "    max: %255s", v) == 1) {
            t[n].has_max = 1;
            t[n].inf_max = strcmp(v, ".inf") == 0;
            t[n].max = t[n].inf_max ? INFINITY : strtod(v, NULL);
        } else if (strcmp(line, "    min_exclusive: true") == 0) {
            t[n].min_excl = 1;
        } else if (strncmp(line, "    choices: [", 14) == 0) {
            char *p = line + 14;
            while (*p && *p != ']' && t[n].nchoices < 8) {
                size_t k = strcspn(p, ",]");
                snprintf(t[n].choices[t[n].nchoices++], 32, "%.*s", (int)k, p);
                p += k;
                if (*p == ',') p++;
                while (*p == ' ') p++;
            }
        }
    }
    free(text);
    return n + 1;
}

static int in_range(const struct dp *d, double v)
{
    if (isnan(v)) return 0;
    if (d->has_min && (d->min_excl ? v <= d->min : v < d->min)) return 0;
    if (d->has_max && v > d->max) return 0;
    return 1;
}

static void range_text(const struct dp *d, char *buf, size_t n)
{
    snprintf(buf, n, "%s%g, %g]", d->min_excl ? "(" : "[", d->min, d->max);
}

static int ncase; /* alternates the "--k v" and "--k=v" spellings */

/* params_parse on `--name text`; rc, the value read (via params_visit) and the message. */
struct outcome {
    int rc;
    char *cause;
    double value;
};

struct find {
    const char *name;
    double value;
};

static void find_value(void *ctx, const char *name, const char *unit, double value, const char *text)
{
    struct find *f = ctx;
    (void)unit;
    (void)text;
    if (!strcmp(name, f->name)) f->value = value;
}

static struct outcome try_value(int scene, const char *name, const char *text)
{
    struct params p;
    char mode = 0, *out = NULL, *cause = NULL, key[96], kv[192];
    char *argv[2];
    int argc;
    snprintf(key, sizeof key, "--%s", name);
    if (ncase++ % 2) {
        snprintf(kv, sizeof kv, "--%s=%s", name, text);
        argv[0] = kv;
        argc = 1;
    } else {
        argv[0] = key;
        argv[1] = (char *)text;
        argc = 2;
    }
    struct outcome o = {params_parse(&p, scene, argc, argv, &mode, &out, &cause), cause, NAN};
    if (o.rc == 0) {
        struct find f = {name, NAN};
        params_visit(&p, find_value, &f);
        o.value = f.value;
    }
    return o;
}

/* A value the range refuses: EXIT_BADINPUT, message names --name and the range. */
static void expect_range_refusal(int scene, const struct dp *d, const char *text, const char *why)
{
    struct outcome o = try_value(scene, d->name, text);
    char key[80], r[96];
    snprintf(key, sizeof key, "--%s", d->name);
    range_text(d, r, sizeof r);
    CHECK(o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, key) && strstr(o.cause, r),
          "%s --%s %s (%s): rc %d, message '%s' (want status 2 naming %s and %s)", params_scene_name(scene),
          d->name, text, why, o.rc, o.cause ? o.cause : "", key, r);
    free(o.cause);
}

/* A malformed value: EXIT_BADINPUT naming --name; *norange counts messages without the range. */
static void expect_type_refusal(int scene, const struct dp *d, const char *text, int *norange, char *list,
                                size_t n)
{
    struct outcome o = try_value(scene, d->name, text);
    char key[80], r[96];
    snprintf(key, sizeof key, "--%s", d->name);
    range_text(d, r, sizeof r);
    CHECK(o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, key), "%s --%s '%s': rc %d, message '%s'",
          params_scene_name(scene), d->name, text, o.rc, o.cause ? o.cause : "");
    if (o.rc == EXIT_BADINPUT && o.cause && !strstr(o.cause, r)) {
        if (*norange < 3) {
            size_t used = strlen(list);
            snprintf(list + used, n - used, "%s'%s'", *norange ? "; " : "", o.cause);
        }
        ++*norange;
    }
    free(o.cause);
}

/* Parameters whose range allows values a cross-parameter rule refuses: Lx, Ly, H of the flow scenes (box
 * and pile size), and N_c, k_n, overlap-limit (the equilibrium overlap 4 N_c/k_n of a resting contact must
 * fit within the overlap limit) */
static int geometric(int scene, const struct dp *d)
{
    if (!strcmp(d->name, "Nc") || !strcmp(d->name, "kn") || !strcmp(d->name, "overlap-limit")) return 1;
    return scene != SCENE_COLLISION && (!strcmp(d->name, "Lx") || !strcmp(d->name, "Ly") || !strcmp(d->name, "H"));
}

/* A value the range allows: accepted and stored exactly; for the geometric parameters a refusal by a
 * cross rule (status 2, --name named, not "out of range") is the other allowed outcome. */
static void expect_accept(int scene, const struct dp *d, const char *text, double want, const char *why)
{
    struct outcome o = try_value(scene, d->name, text);
    char key[80];
    snprintf(key, sizeof key, "--%s", d->name);
    int cross = geometric(scene, d) && o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, key) &&
                !strstr(o.cause, "out of range");
    CHECK((o.rc == 0 && o.value == want) || cross,
          "%s --%s %s (%s) refused or changed: rc %d, value %.17g, message '%s'", params_scene_name(scene),
          d->name, text, why, o.rc, o.value, o.cause ? o.cause : "");
    if (cross)
        printf("ok   %s --%s %s (%s): refused by a cross rule: '%s'\n", params_scene_name(scene), d->name, text,
               why, o.cause);
    free(o.cause);
}

/* v as text that reads back exactly */
static void num(char *buf, size_t n, double v)
{
    if (isinf(v)) snprintf(buf, n, v > 0 ? "inf" : "-inf");
    else snprintf(buf, n, "%.17g", v);
}

static void walk_numeric(int scene, const struct dp *d, int *norange, char *list, size_t nlist)
{
    int is_int = !strcmp(d->type, "int");
    char t[64];
    /* candidates whose fate follows from the range alone */
    static const struct {
        const char *text;
        double v;
        const char *why;
    } fixed[] = {
        {"-1", -1, "negative"}, {"0", 0, "zero"}, {"nan", NAN, "NaN"}, {"NaN", NAN, "NaN"},
        {"inf", INFINITY, "inf"}, {"-inf", -INFINITY, "-inf"}, {"1e308", 1e308, "huge"},
        {"-1e308", -1e308, "huge negative"},
    };
    for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++) {
        double v = fixed[k].v;
        if (is_int && isnan(v)) /* not an integer: a malformed value for an int */
            expect_type_refusal(scene, d, fixed[k].text, norange, list, nlist);
        else if (in_range(d, v))
            expect_accept(scene, d, fixed[k].text, v, fixed[k].why);
        else
            expect_range_refusal(scene, d, fixed[k].text, fixed[k].why);
    }
    /* malformed */
    const char *bad[] = {"abc", "20d", "0.5deg", "", "1,5", "--", "5 5"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) expect_type_refusal(scene, d, bad[k], norange, list, nlist);
    if (is_int) {
        expect_type_refusal(scene, d, "1.5", norange, list, nlist);
        snprintf(t, sizeof t, "%.17g", d->min + 0.5);
        expect_type_refusal(scene, d, t, norange, list, nlist);
    }
    /* bounds: accepted at an inclusive bound, refused just outside */
    double step_lo = is_int ? 1 : fmax(fabs(d->min), 1.0) * 1e-9;
    if (d->has_min) {
        if (d->min_excl) {
            num(t, sizeof t, d->min);
            expect_range_refusal(scene, d, t, "the exclusive minimum");
            num(t, sizeof t, d->min + step_lo);
            expect_accept(scene, d, t, strtod(t, NULL), "just above the exclusive minimum");
        } else {
            num(t, sizeof t, d->min);
            expect_accept(scene, d, t, d->min, "the minimum");
        }
        num(t, sizeof t, d->min - step_lo);
        expect_range_refusal(scene, d, t, "just below the minimum");
    }
    if (d->has_max) {
        num(t, sizeof t, d->max);
        expect_accept(scene, d, t, d->max, "the maximum (the others at their defaults)");
        if (!d->inf_max) {
            double step_hi = is_int ? 1 : fmax(fabs(d->max), 1.0) * 1e-9;
            num(t, sizeof t, d->max + step_hi);
            expect_range_refusal(scene, d, t, "just above the maximum");
        }
    }
}

/* A parameter given twice (both spellings, the same valid text): refused, naming --name and "twice". */
static void expect_repeat_refusal(int scene, const struct dp *d, const char *text)
{
    struct params p;
    char mode = 0, *out = NULL, *cause = NULL, key[80], kv[192];
    snprintf(key, sizeof key, "--%s", d->name);
    snprintf(kv, sizeof kv, "--%s=%s", d->name, text);
    char *argv[3] = {key, (char *)text, kv};
    int rc = params_parse(&p, scene, 3, argv, &mode, &out, &cause);
    CHECK(rc == EXIT_BADINPUT && cause && strstr(cause, key) && strstr(cause, "twice"),
          "%s %s %s %s: rc %d, message '%s' (want status 2 naming %s, 'twice')", params_scene_name(scene), key,
          text, kv, rc, cause ? cause : "", key);
    free(cause);
}

/* Strict number syntax (params.c parse_number) on one numeric parameter. */
static void walk_syntax(int scene, const struct dp *d, int *norange, char *list, size_t nlist)
{
    int is_int = !strcmp(d->type, "int");
    /* malformed: hexadecimal, blanks, nan payloads, partial or doubled forms */
    static const char *bad[] = {"0x10", "0X1P4", "0x0", " 1", "1 ", "\t1", "1\n", " ", "nan(1)", "NAN()",
                                "nan(", "+", "-", ".", "+.", "e5", "1e", "1e+", "1.5.2", "1_0", "++1", "--1",
                                "1e5.5", "infin", "infinityy", "+-1", "1d5", "0b1", "1e0x"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) expect_type_refusal(scene, d, bad[k], norange, list, nlist);
    /* nonzero texts that underflow (to 0 or to a subnormal double), finite texts that overflow */
    static const char *range_bad[] = {"1e-400", "-1e-400", "4e-320", "2.2e-308", "0.00001e-305", "1e400",
                                      "-1e400", "1e99999999999999999999"};
    for (size_t k = 0; k < sizeof range_bad / sizeof range_bad[0]; k++)
        expect_range_refusal(scene, d, range_bad[k], "underflow or overflow");
    /* the accepted spellings of an allowed value: the lower bound if inclusive, else the upper */
    double w = !d->min_excl ? d->min : d->max;
    char t[80];
    if (isfinite(w)) {
        const char *fmts[] = {"+%.17g", "%.17e", "%.17E", "%.12g"};
        for (size_t k = 0; k < sizeof fmts / sizeof fmts[0]; k++) {
            snprintf(t, sizeof t, fmts[k], w);
            expect_accept(scene, d, t, strtod(t, NULL), "another spelling of a bound");
        }
        if (w == 0) {
            expect_accept(scene, d, "0e-999", 0, "zero with a huge negative exponent (no underflow)");
            expect_accept(scene, d, "-0.000", 0, "negative zero");
        }
    }
    /* the words, in any case: the range decides */
    static const struct {
        const char *text;
        double v;
    } words[] = {{"INF", INFINITY}, {"Infinity", INFINITY}, {"+iNfInItY", INFINITY}, {"-INF", -INFINITY},
                 {"nAn", NAN},      {"-NaN", NAN}};
    for (size_t k = 0; k < sizeof words / sizeof words[0]; k++) {
        if (is_int && isnan(words[k].v)) expect_type_refusal(scene, d, words[k].text, norange, list, nlist);
        else if (in_range(d, words[k].v)) expect_accept(scene, d, words[k].text, words[k].v, "a word");
        else expect_range_refusal(scene, d, words[k].text, "a word outside the range");
    }
    /* given twice */
    num(t, sizeof t, w);
    expect_repeat_refusal(scene, d, t);
}

static void walk_choice(int scene, const struct dp *d)
{
    for (int i = 0; i < d->nchoices; i++) {
        struct outcome o = try_value(scene, d->name, d->choices[i]);
        CHECK(o.rc == 0 && o.value == i, "%s --%s %s: rc %d, index %g", params_scene_name(scene), d->name,
              d->choices[i], o.rc, o.value);
        free(o.cause);
    }
    const char *bad[] = {"abc", "", "0", "HOOKE_JKR", "hooke_jkr ", "-1"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        struct outcome o = try_value(scene, d->name, bad[k]);
        char key[80];
        snprintf(key, sizeof key, "--%s", d->name);
        int lists = o.cause != NULL;
        for (int i = 0; i < d->nchoices && lists; i++) lists = strstr(o.cause, d->choices[i]) != NULL;
        CHECK(o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, key) && lists,
              "%s --%s '%s': rc %d, message '%s' (want status 2 naming %s and every choice)",
              params_scene_name(scene), d->name, bad[k], o.rc, o.cause ? o.cause : "", key);
        free(o.cause);
    }
}

/* text through params_set: Q (range (0, inf]) for a positive value, Nc ([0, 1e6]) for zero; 0 when
 * accepted, with the value stored in *v */
static int parse_for_test(const char *text, double *v)
{
    struct params p;
    char *cause = NULL;
    params_defaults(&p, SCENE_INCLINE);
    int zero = strtod(text, NULL) == 0;
    int rc = params_set(&p, zero ? "Nc" : "Q", text, &cause);
    free(cause);
    *v = zero ? p.Nc : p.Q;
    return rc;
}

/* The cases named in issue 9, spelled out (they are also covered by the walk). */
static void named_cases(void)
{
    struct dp d = {0};
    struct outcome o;
    o = try_value(SCENE_INCLINE, "theta", "90");
    CHECK(o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, "--theta") && strstr(o.cause, "90"),
          "incline theta = 90: rc %d '%s'", o.rc, o.cause ? o.cause : "");
    free(o.cause);
    o = try_value(SCENE_RAMP, "theta", "90");
    CHECK(o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, "--theta"), "ramp theta = 90: rc %d '%s'", o.rc,
          o.cause ? o.cause : "");
    free(o.cause);
    o = try_value(SCENE_INCLINE, "theta", "89.9");
    CHECK(o.rc == 0, "incline theta = 89.9 accepted: rc %d", o.rc);
    free(o.cause);
    /* the flow geometry rules, each on its own (others at defaults: p = 0.2, skin = 0.1, so 3 cells of
     * 1 + p + skin = 3.9 d); a refusal may come from the range or the rule, it must name a parameter given */
    static const struct {
        const char *scene, *args[6];
        int want;
    } geo[] = {
        {"incline", {"--Lx", "5"}, 0},
        {"incline", {"--Lx", "3.85"}, EXIT_BADINPUT},
        {"ramp", {"--Ly", "3.85"}, EXIT_BADINPUT},
        {"pile", {"--Lx", "10", "--Ly", "5"}, 0},
        {"pile", {"--polydispersity", "0.5", "--Lx", "4.7"}, EXIT_BADINPUT}, /* 3 (1.5 + 0.1) = 4.8 */
        {"pile", {"--polydispersity", "0.5", "--Lx", "4.9"}, 0},
        {"incline", {"--skin", "2", "--Lx", "9.5"}, EXIT_BADINPUT},          /* 3 (1.2 + 2) = 9.6 */
        {"incline", {"--skin", "2", "--Lx", "9.7", "--Ly", "9.7"}, 0},
        {"incline", {"--H", "0.01", "--Lx", "5", "--Ly", "5"}, EXIT_BADINPUT}, /* 0.3 grains */
        {"incline", {"--H", "0.6", "--Lx", "5", "--Ly", "5"}, 0},             /* 17 grains */
        {"incline", {"--Lx", "1e4", "--Ly", "1e4", "--H", "20"}, EXIT_BADINPUT}, /* 2.2e9 grains */
        {"pile", {"--Lx", "1e4", "--Ly", "1e4", "--H", "0.6"}, EXIT_BADINPUT},   /* 3e8 base grains */
        {"incline", {"--Lx", "1e4"}, 0},                                       /* 5e6 grains */
    };
    for (size_t k = 0; k < sizeof geo / sizeof geo[0]; k++) {
        struct params p;
        char mode = 0, *out = NULL, *cause = NULL, *argv[6];
        int argc = 0;
        while (argc < 6 && geo[k].args[argc]) {
            argv[argc] = (char *)geo[k].args[argc];
            argc++;
        }
        int rc = params_parse(&p, params_scene_from_name(geo[k].scene), argc, argv, &mode, &out, &cause);
        int named = 0; /* the message names one of the parameters given */
        for (int a = 0; a < argc && cause; a += 2) named |= strstr(cause, argv[a]) != NULL;
        CHECK(rc == geo[k].want && (rc == 0 || named),
              "%s %s %s %s %s: rc %d (want %d), '%s'", geo[k].scene, argv[0], argv[1], argc > 2 ? argv[2] : "",
              argc > 3 ? argv[3] : "", rc, geo[k].want, cause ? cause : "");
        free(cause);
    }
    const char *refused[][3] = {
        {"incline", "theta", "90.5"}, {"incline", "theta", "180"}, {"ramp", "theta", "91"},
        {"incline", "Q", "0"},        {"incline", "Q", "-8.7"},    {"collision", "Q", "-inf"},
        {"collision", "kn", "0"},     {"pile", "kn", "-2e5"},      {"incline", "polydispersity", "1"},
        {"incline", "polydispersity", "0.5000001"}, {"pile", "polydispersity", "1.5"},
        {"incline", "Lx", "0"},       {"incline", "Lx", "-20"},    {"collision", "d1", "0"},
    };
    for (size_t k = 0; k < sizeof refused / sizeof refused[0]; k++) {
        int scene = params_scene_from_name(refused[k][0]);
        o = try_value(scene, refused[k][1], refused[k][2]);
        snprintf(d.name, sizeof d.name, "--%s", refused[k][1]);
        CHECK(o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, d.name), "%s %s %s: rc %d '%s'", refused[k][0],
              d.name, refused[k][2], o.rc, o.cause ? o.cause : "");
        free(o.cause);
    }
    /* polydispersity: the range caps it at 0.5 (diameters in [0.5, 1.5] d), well below the p >= 1 at which
     * diameters would reach zero */
    o = try_value(SCENE_INCLINE, "polydispersity", "0.5");
    CHECK(o.rc == 0 && o.value == 0.5, "polydispersity 0.5 (the cap) accepted: rc %d", o.rc);
    free(o.cause);
    o = try_value(SCENE_INCLINE, "Q", "inf");
    CHECK(o.rc == 0 && isinf(o.value), "Q = inf (no damping) accepted: rc %d", o.rc);
    free(o.cause);
    /* finding #8 of docs/hardening.md: lenient strtod syntax, each refused with the parameter, the value
     * and the range in the message */
    static const char *strict[][3] = {
        {"theta", "0x10", "'0x10': not a number"},
        {"theta", " 30", "' 30': not a number"},
        {"theta", "30 ", "'30 ': not a number"},
        {"theta", "nan(0x7)", "'nan(0x7)': not a number"},
        {"Nc", "1e-400", "1e-400: out of range"},
        {"Nc", "1e-310", "1e-310: out of range"},
    };
    for (size_t k = 0; k < sizeof strict / sizeof strict[0]; k++) {
        o = try_value(SCENE_INCLINE, strict[k][0], strict[k][1]);
        const char *r = !strcmp(strict[k][0], "theta") ? "[0, 89.99]" : "[0, 1e+06]";
        snprintf(d.name, sizeof d.name, "--%s", strict[k][0]);
        CHECK(o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, d.name) && strstr(o.cause, strict[k][2]) &&
                  strstr(o.cause, r),
              "incline %s '%s': rc %d '%s' (want '%s' and %s)", d.name, strict[k][1], o.rc, o.cause ? o.cause : "",
              strict[k][2], r);
        free(o.cause);
    }
    {
        struct params p;
        char mode = 0, *out = NULL, *cause = NULL;
        char *argv[] = {"--theta", "30", "--theta", "40"};
        int rc = params_parse(&p, SCENE_INCLINE, 4, argv, &mode, &out, &cause);
        CHECK(rc == EXIT_BADINPUT && cause && strstr(cause, "--theta given twice ('30', then '40')"),
              "--theta 30 --theta 40: rc %d '%s'", rc, cause ? cause : "");
        free(cause);
        cause = NULL;
        char *argv2[] = {"--out", "a", "--out=b"};
        rc = params_parse(&p, SCENE_INCLINE, 3, argv2, &mode, &out, &cause);
        CHECK(rc == EXIT_BADINPUT && cause && strstr(cause, "--out given twice"), "--out a --out=b: rc %d '%s'", rc,
              cause ? cause : "");
        free(cause);
    }
    /* what sweep sends (orchestrator/demdesc.c pval_format: %.12g) and the params file holds (%.17g) */
    static const double sent[] = {0, 1e-5, 0.1, 1.0 / 3, 29, 2e5, 1e12 / 7, 6.02214076e23, 1e-300, INFINITY};
    int sweep_ok = 0, nsent = 0;
    for (size_t k = 0; k < sizeof sent / sizeof sent[0]; k++)
        for (int f = 0; f < 2; f++) {
            char t[64];
            snprintf(t, sizeof t, f ? "%.17g" : "%.12g", sent[k]);
            double v = NAN;
            nsent++;
            sweep_ok += parse_for_test(t, &v) == 0 && (v == strtod(t, NULL) || (isinf(v) && isinf(sent[k])));
        }
    CHECK(sweep_ok == nsent, "%d of %d values printed with %%.12g / %%.17g accepted as strtod reads them", sweep_ok,
          nsent);
}

/* The ramp's preparation parameters (scene_flow.h): defaults keep the settled ramp (prepare = settle, so
 * runs and campaigns that do not name them are unchanged); --prepare flow and the flow stage's values are
 * stored; bad values are refused naming the parameter and the range or the words; the other scenes do not
 * know them; the params file and params_visit give the word back. */
static void ramp_prepare_cases(void)
{
    struct params p;
    params_defaults(&p, SCENE_RAMP);
    CHECK(p.prepare == PREPARE_SETTLE && p.theta_flow == 26 && p.t_flow == 100 && p.dtheta_down == 0.5 &&
              p.t_step == 20,
          "ramp defaults: prepare %d theta-flow %g t-flow %g dtheta-down %g t-step %g", p.prepare, p.theta_flow,
          p.t_flow, p.dtheta_down, p.t_step);
    {
        char mode = 0, *out = NULL, *cause = NULL;
        char *argv[] = {"--prepare", "flow", "--theta-flow=30.5", "--t-flow", "40", "--dtheta-down", "0.25"};
        int rc = params_parse(&p, SCENE_RAMP, 7, argv, &mode, &out, &cause);
        CHECK(rc == 0 && p.prepare == PREPARE_FLOW && p.theta_flow == 30.5 && p.t_flow == 40 &&
                  p.dtheta_down == 0.25,
              "ramp --prepare flow ...: rc %d '%s', prepare %d theta-flow %g t-flow %g dtheta-down %g", rc,
              cause ? cause : "", p.prepare, p.theta_flow, p.t_flow, p.dtheta_down);
        free(cause);
        char *text = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&text, &len);
        params_write(&p, f);
        fclose(f);
        CHECK(text && strstr(text, "\nprepare: flow\n") && strstr(text, "\ntheta-flow: 30.5\n") &&
                  strstr(text, "\ndtheta-down: 0.25\n"),
              "params file of a flow-prepared ramp names 'prepare: flow' and its values");
        free(text);
        CHECK(strcmp(params_prepare_name(PREPARE_FLOW), "flow") == 0 &&
                  strcmp(params_prepare_name(PREPARE_SETTLE), "settle") == 0 &&
                  strcmp(params_prepare_name(PREPARE_COUNT), "?") == 0,
              "params_prepare_name");
    }
    static const char *bad[][3] = {
        {"prepare", "Flow", "settle | flow"},       {"prepare", "flowing", "settle | flow"},
        {"prepare", "1", "settle | flow"},          {"theta-flow", "90", "[0, 89.99]"},
        {"theta-flow", "-0.5", "[0, 89.99]"},       {"t-flow", "0", "(0, 1e+06]"},
        {"t-flow", "-10", "(0, 1e+06]"},            {"dtheta-down", "0", "(0, 10]"},
        {"dtheta-down", "10.5", "(0, 10]"},         {"dtheta-down", "abc", "(0, 10]"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        struct outcome o = try_value(SCENE_RAMP, bad[k][0], bad[k][1]);
        char name[80];
        snprintf(name, sizeof name, "--%s", bad[k][0]);
        CHECK(o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, name) && strstr(o.cause, bad[k][2]),
              "ramp %s '%s': rc %d '%s' (want status 2 naming %s and %s)", name, bad[k][1], o.rc,
              o.cause ? o.cause : "", name, bad[k][2]);
        free(o.cause);
    }
    static const char *ramp_only[] = {"prepare", "theta-flow", "t-flow", "dtheta-down"};
    for (int scene = 0; scene < SCENE_COUNT; scene++) {
        if (scene == SCENE_RAMP) continue;
        for (size_t k = 0; k < sizeof ramp_only / sizeof ramp_only[0]; k++) {
            struct outcome o = try_value(scene, ramp_only[k], k ? "1" : "flow");
            CHECK(o.rc == EXIT_BADINPUT && o.cause && strstr(o.cause, "unknown parameter"),
                  "%s --%s: rc %d '%s' (a ramp parameter only)", params_scene_name(scene), ramp_only[k], o.rc,
                  o.cause ? o.cause : "");
            free(o.cause);
        }
    }
}

int main(void)
{
    int norange = 0;
    char list[1024] = "";
    for (int scene = 0; scene < SCENE_COUNT; scene++) {
        struct dp t[MAXP];
        int n = describe_table(scene, t);
        CHECK(n >= 10 && n < MAXP, "%s --describe lists %d parameters", params_scene_name(scene), n);
        for (int i = 0; i < n && i < MAXP; i++) {
            if (!strcmp(t[i].type, "choice")) {
                walk_choice(scene, &t[i]);
                continue;
            }
            CHECK(!strcmp(t[i].type, "double") || !strcmp(t[i].type, "int"), "%s: type %s", t[i].name, t[i].type);
            CHECK(t[i].has_min && t[i].has_max, "%s %s: describe gives min and max", params_scene_name(scene),
                  t[i].name);
            walk_numeric(scene, &t[i], &norange, list, sizeof list);
            walk_syntax(scene, &t[i], &norange, list, sizeof list);
        }
        printf("ok   %s: walked %d parameters\n", params_scene_name(scene), n);
    }
    /* one check for the whole class (engine-bugs.md: wrong-type messages omit the range) */
    CHECK(norange == 0,
          "%d refusals of malformed values (all scenes) do not state the allowed range (schema/dem-cli.md), e.g. %s",
          norange, list);
    named_cases();
    ramp_prepare_cases();
    return test_report();
}

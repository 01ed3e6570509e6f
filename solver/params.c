/* params.c: the parameter table and its parser; see params.h. */
#include "params.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "util.h"

enum ptype { T_DOUBLE, T_INT, T_CHOICE };
#define SC_COLL (1u << SCENE_COLLISION)
#define SC_INCL (1u << SCENE_INCLINE)
#define SC_RAMP (1u << SCENE_RAMP)
#define SC_PILE (1u << SCENE_PILE)
#define SC_FLOW (SC_INCL | SC_RAMP | SC_PILE)
#define SC_ALL (SC_COLL | SC_FLOW)

static const char *scene_names[SCENE_COUNT] = {"collision", "incline", "ramp", "pile"};
static const char *model_names[MODEL_COUNT] = {"hooke_jkr", "hertz_dmt", "hooke_dmt_hyst"};
static const char *prepare_names[PREPARE_COUNT] = {"settle", "flow"};

/* The words of each T_CHOICE parameter, by name; the stored value is the word's index. */
static const struct {
    const char *param;
    const char *const *words;
    int n;
} choice_sets[] = {
    {"model", model_names, MODEL_COUNT},
    {"prepare", prepare_names, PREPARE_COUNT},
};

struct pdef {
    const char *name;
    int type;
    size_t offset;
    const char *unit;
    double def;
    double min, max;   /* allowed range */
    int min_open;      /* 1: the minimum itself is excluded (value must be > min) */
    unsigned scenes;   /* bitmask of scenes accepting it */
    const char *help;
};

#define F(field) offsetof(struct params, field)
/* The table. Ranges are physical or practical limits; a value outside is refused with exit status 2. */
static const struct pdef table[] = {
    {"model", T_CHOICE, F(model), "-", MODEL_HOOKE_JKR, 0, MODEL_COUNT - 1, 0, SC_ALL,
     "contact law: hooke_jkr | hertz_dmt | hooke_dmt_hyst"},
    {"Nc", T_DOUBLE, F(Nc), "m g", 0, 0, 1e6, 0, SC_ALL, "pull-off (adhesion) force N_c"},
    {"kn", T_DOUBLE, F(kn), "m g/d", 2e5, 0, 1e12, 1, SC_ALL,
     "normal stiffness k_n (m g/d^3/2 for hertz_dmt)"},
    {"Q", T_DOUBLE, F(Q), "-", 8.70, 0, INFINITY, 1, SC_ALL,
     "quality factor Q = sqrt(k_n/m)/gamma_n (inf: no damping)"},
    {"mu", T_DOUBLE, F(mu), "-", 0.5, 0, 100, 0, SC_ALL, "interparticle friction coefficient mu_p"},
    {"theta", T_DOUBLE, F(theta), "deg", 29, 0, 89.99, 0, SC_INCL | SC_RAMP, "inclination of the base (below 90)"},
    {"polydispersity", T_DOUBLE, F(polydispersity), "-", 0.2, 0, 0.5, 0, SC_FLOW,
     "diameters uniform in [1-p, 1+p] d"},
    {"Lx", T_DOUBLE, F(Lx), "d", 20, 4.5, 1e4, 0, SC_FLOW, "periodic box length along x (downslope)"},
    {"Ly", T_DOUBLE, F(Ly), "d", 20, 4.5, 1e4, 0, SC_FLOW, "periodic box width along y"},
    {"H", T_DOUBLE, F(H), "d", 20, 0.5, 1e4, 0, SC_FLOW, "pile height (grain volume / (phi_0 Lx Ly))"},
    {"base-thickness", T_DOUBLE, F(base_thickness), "d", 1.8, 0, 20, 1, SC_FLOW,
     "thickness of the rough base of frozen grains"},
    {"dt-factor", T_DOUBLE, F(dt_factor), "-", 50, 10, 1e6, 0, SC_ALL,
     "n in dt = t_c/n, t_c the collision time of the lightest pair"},
    {"dt", T_DOUBLE, F(dt), "(d/g)^1/2", 0, 0, 1, 0, SC_ALL,
     "explicit time step (0: t_c/dt-factor); refused beyond the stability bound"},
    {"skin", T_DOUBLE, F(skin), "d", 0.1, 0, 2, 1, SC_ALL, "Verlet neighbour-list skin"},
    {"t-max", T_DOUBLE, F(t_max), "(d/g)^1/2", 2000, 0, 1e9, 1, SC_ALL, "simulated time limit"},
    {"seed", T_INT, F(seed), "-", 1, 0, 9.0e15, 0, SC_ALL, "random seed"},
    {"threads", T_INT, F(threads), "-", 1, 1, 1024, 0, SC_ALL, "threads within the run"},
    {"overlap-limit", T_DOUBLE, F(overlap_limit), "-", 0.1, 0, 0.5, 1, SC_ALL,
     "largest overlap allowed, fraction of the smaller diameter (beyond: exit 3)"},
    {"checkpoint-every", T_DOUBLE, F(checkpoint_every), "(d/g)^1/2", 50, 0, 1e9, 1, SC_ALL,
     "simulated time between checkpoints"},
    {"checkpoint-wall", T_DOUBLE, F(checkpoint_wall), "s", 600, 0, 1e9, 1, SC_ALL,
     "wall-clock seconds between checkpoints"},
    {"snapshot-every", T_DOUBLE, F(snapshot_every), "(d/g)^1/2", 0, 0, 1e9, 0, SC_ALL,
     "simulated time between ParaView snapshots (0: none)"},
    {"v", T_DOUBLE, F(v), "(g d)^1/2", 0.5, 0, 1e4, 1, SC_COLL, "relative normal impact speed"},
    {"d1", T_DOUBLE, F(d1), "d", 1, 0.05, 20, 0, SC_COLL, "diameter of grain 1"},
    {"d2", T_DOUBLE, F(d2), "d", 1, 0.05, 20, 0, SC_COLL, "diameter of grain 2"},
    {"b", T_DOUBLE, F(b), "d", 0, 0, 40, 0, SC_COLL, "impact parameter (0: head-on)"},
    {"theta0", T_DOUBLE, F(theta0), "deg", 45, 0, 89.99, 0, SC_INCL, "angle of the initial collapse stage"},
    {"t-collapse", T_DOUBLE, F(t_collapse), "(d/g)^1/2", 10, 0, 1e6, 0, SC_INCL,
     "duration of the collapse stage at theta0"},
    {"window", T_DOUBLE, F(window), "(d/g)^1/2", 50, 0, 1e6, 1, SC_FLOW,
     "length of a steady-state window"},
    {"steady-tol", T_DOUBLE, F(steady_tol), "-", 0.02, 0, 1, 1, SC_FLOW,
     "relative tolerance of the steady-state test"},
    {"t-avg", T_DOUBLE, F(t_avg), "(d/g)^1/2", 200, 0, 1e9, 1, SC_INCL | SC_PILE,
     "averaging time once steady"},
    {"sample-every", T_DOUBLE, F(sample_every), "(d/g)^1/2", 0.1, 0, 1e6, 1, SC_FLOW,
     "time between coarse-graining snapshots"},
    {"cg-width", T_DOUBLE, F(cg_width), "d", 0.5, 0, 10, 1, SC_FLOW, "coarse-graining kernel width c"},
    {"dtheta", T_DOUBLE, F(dtheta), "deg", 0.2, 0, 10, 1, SC_RAMP, "ramp step of theta"},
    {"ke-threshold", T_DOUBLE, F(ke_threshold), "m g d", 0.1, 0, 1e6, 1, SC_RAMP,
     "ramp: flow starts when the kinetic energy per grain exceeds this"},
    {"ke-rest", T_DOUBLE, F(ke_rest), "m g d", 1e-8, 0, 1, 1, SC_PILE,
     "pile: settled when the kinetic energy per grain stays below this for 4 samples (1e-8: ACCEPTANCE C3)"},
    {"t-step", T_DOUBLE, F(t_step), "(d/g)^1/2", 20, 0, 1e6, 1, SC_RAMP,
     "ramp: minimum hold per step (up, and down with --prepare flow)"},
    {"theta-fast", T_DOUBLE, F(theta_fast), "deg", 0, 0, 89.99, 0, SC_RAMP,
     "ramp: below this angle the holds last t-step/10 and are not extended (a quick climb; 0: none)"},
    {"prepare", T_CHOICE, F(prepare), "-", PREPARE_SETTLE, 0, PREPARE_COUNT - 1, 0, SC_RAMP,
     "ramp: how the pile is brought to rest: settle (at --theta) | flow (stop a flow by lowering theta)"},
    {"theta-flow", T_DOUBLE, F(theta_flow), "deg", 26, 0, 89.99, 0, SC_RAMP,
     "ramp, --prepare flow: angle of the preparatory flow"},
    {"t-flow", T_DOUBLE, F(t_flow), "(d/g)^1/2", 100, 0, 1e6, 1, SC_RAMP,
     "ramp, --prepare flow: duration of the preparatory flow before lowering"},
    {"dtheta-down", T_DOUBLE, F(dtheta_down), "deg", 0.5, 0, 10, 1, SC_RAMP,
     "ramp, --prepare flow: lowering step of theta (each held --t-step)"},
};
#undef F
#define NTABLE (sizeof table / sizeof table[0])

/* The words of a T_CHOICE parameter (*n of them); every T_CHOICE row has a set (aborts otherwise). */
static const char *const *choice_words(const struct pdef *d, int *n)
{
    for (size_t k = 0; k < sizeof choice_sets / sizeof choice_sets[0]; k++)
        if (strcmp(choice_sets[k].param, d->name) == 0) {
            *n = choice_sets[k].n;
            return choice_sets[k].words;
        }
    die(1, "internal: choice parameter --%s has no word list", d->name);
}

/* Per-scene defaults that differ from the table's. */
static const struct {
    int scene;
    const char *name;
    double value;
} overrides[] = {
    {SCENE_COLLISION, "t-max", 2.0},
    {SCENE_COLLISION, "dt-factor", 50},
    {SCENE_INCLINE, "t-max", 3000},
    {SCENE_RAMP, "t-max", 20000},
    {SCENE_RAMP, "theta", 15},
    {SCENE_PILE, "t-max", 1000},
    {SCENE_PILE, "t-avg", 50},
};

const char *params_scene_name(int scene) { return scene >= 0 && scene < SCENE_COUNT ? scene_names[scene] : "?"; }
const char *params_model_name(int model) { return model >= 0 && model < MODEL_COUNT ? model_names[model] : "?"; }
const char *params_prepare_name(int prepare)
{
    return prepare >= 0 && prepare < PREPARE_COUNT ? prepare_names[prepare] : "?";
}

int params_scene_from_name(const char *name)
{
    for (int s = 0; s < SCENE_COUNT; s++)
        if (strcmp(name, scene_names[s]) == 0) return s;
    return -1;
}

static double *dfield(struct params *p, const struct pdef *d) { return (double *)((char *)p + d->offset); }
static int64_t *ifield(struct params *p, const struct pdef *d) { return (int64_t *)((char *)p + d->offset); }
static int *cfield(struct params *p, const struct pdef *d) { return (int *)((char *)p + d->offset); }

static double get_value(const struct params *p, const struct pdef *d)
{
    struct params *q = (struct params *)p;
    switch (d->type) {
    case T_DOUBLE: return *dfield(q, d);
    case T_INT: return (double)*ifield(q, d);
    default: return (double)*cfield(q, d);
    }
}

static double default_for(const struct pdef *d, int scene)
{
    for (size_t k = 0; k < sizeof overrides / sizeof overrides[0]; k++)
        if (overrides[k].scene == scene && strcmp(overrides[k].name, d->name) == 0) return overrides[k].value;
    return d->def;
}

void params_defaults(struct params *p, int scene)
{
    memset(p, 0, sizeof *p);
    p->scene = scene;
    for (size_t k = 0; k < NTABLE; k++) {
        const struct pdef *d = &table[k];
        double v = default_for(d, scene);
        if (d->type == T_DOUBLE) *dfield(p, d) = v;
        else if (d->type == T_INT) *ifield(p, d) = (int64_t)v;
        else *cfield(p, d) = (int)v;
    }
}

static const struct pdef *lookup(int scene, const char *name)
{
    for (size_t k = 0; k < NTABLE; k++)
        if ((table[k].scenes & (1u << scene)) && strcmp(table[k].name, name) == 0) return &table[k];
    return NULL;
}

static void range_text(const struct pdef *d, char *buf, size_t n)
{
    if (d->type == T_CHOICE) {
        int nw;
        const char *const *w = choice_words(d, &nw);
        size_t used = 0;
        for (int m = 0; m < nw && used < n; m++)
            used += (size_t)snprintf(buf + used, n - used, "%s%s", m ? " | " : "", w[m]);
        return;
    }
    snprintf(buf, n, "%s%g, %g]", d->min_open ? "(" : "[", d->min, d->max);
}

static int check_range(const struct pdef *d, double v, const char *text, char **cause)
{
    char r[96];
    range_text(d, r, sizeof r);
    if (isnan(v) || (d->min_open ? v <= d->min : v < d->min) || v > d->max) {
        *cause = xasprintf("--%s = %s: out of range; allowed %s (%s)", d->name, text, r, d->unit);
        return EXIT_BADINPUT;
    }
    return 0;
}

/* Strict number syntax: the one form a numeric value may take (it is what %.17g and %.12g print, so the
 * params file, checkpoints and sweep's command lines all pass):
 *     [+-] ( D+ [ . D* ] | . D+ ) [ (e|E) [+-] D+ ]      decimal, optional exponent (D: a digit 0-9)
 *     [+-] ( inf | infinity | nan )                      in any case; the range decides (only Q takes inf)
 * and nothing before or after it (no blanks). strtod alone also takes hexadecimal ("0x10", "0x1p4"),
 * leading blanks (" 30"), "nan(chars)" payloads, and rounds a tiny nonzero text to 0 or to a subnormal
 * double ("1e-400", "1e-310") silently; those are refused here. The value is strtod's (correctly rounded;
 * dem never calls setlocale, so the decimal point is '.'). */
enum num_rc {
    NUM_OK,
    NUM_SYNTAX,    /* not of the form above */
    NUM_OVERFLOW,  /* a finite text beyond the largest double (1e400) */
    NUM_UNDERFLOW, /* a nonzero text that becomes 0 or a subnormal double (1e-400, 4e-320) */
};

static int is_digit(char c) { return c >= '0' && c <= '9'; }

static enum num_rc parse_number(const char *text, double *v)
{
    const char *s = text;
    if (*s == '+' || *s == '-') s++;
    if (!strcasecmp(s, "inf") || !strcasecmp(s, "infinity") || !strcasecmp(s, "nan")) {
        *v = strtod(text, NULL);
        return NUM_OK;
    }
    int digits = 0, nonzero = 0;
    for (; is_digit(*s); s++) digits++, nonzero |= *s != '0';
    if (*s == '.')
        for (s++; is_digit(*s); s++) digits++, nonzero |= *s != '0';
    if (digits == 0) return NUM_SYNTAX;
    if (*s == 'e' || *s == 'E') {
        s++;
        if (*s == '+' || *s == '-') s++;
        if (!is_digit(*s)) return NUM_SYNTAX;
        while (is_digit(*s)) s++;
    }
    if (*s != '\0') return NUM_SYNTAX;
    char *end = NULL;
    double x = strtod(text, &end);
    if (end != s) return NUM_SYNTAX; /* the form is a subset of strtod's: does not happen */
    if (isinf(x)) return NUM_OVERFLOW;
    if (nonzero && (x == 0 || fpclassify(x) == FP_SUBNORMAL)) return NUM_UNDERFLOW;
    *v = x;
    return NUM_OK;
}

int params_set(struct params *p, const char *name, const char *text, char **cause)
{
    const struct pdef *d = lookup(p->scene, name);
    if (!d) {
        *cause = xasprintf("unknown parameter --%s for scene %s (see dem %s --help)", name,
                           params_scene_name(p->scene), params_scene_name(p->scene));
        return EXIT_BADINPUT;
    }
    if (d->type == T_CHOICE) {
        int nw;
        const char *const *w = choice_words(d, &nw);
        for (int m = 0; m < nw; m++)
            if (strcmp(text, w[m]) == 0) {
                *cfield(p, d) = m;
                return 0;
            }
        char r[96];
        range_text(d, r, sizeof r);
        *cause = xasprintf("--%s = %s: unknown value; allowed %s", d->name, text, r);
        return EXIT_BADINPUT;
    }
    double v = 0;
    char r[96];
    range_text(d, r, sizeof r);
    switch (parse_number(text, &v)) {
    case NUM_OK:
        break;
    case NUM_SYNTAX:
        *cause = xasprintf("--%s = '%s': not a number (%s in decimal notation, e.g. %s, without blanks); "
                           "allowed %s (%s)",
                           d->name, text, d->type == T_INT ? "an integer" : "a real number",
                           d->type == T_INT ? "12" : "1.5 or 2e-3", r, d->unit);
        return EXIT_BADINPUT;
    case NUM_OVERFLOW:
        *cause = xasprintf("--%s = %s: out of range (beyond the largest double, %.3g); allowed %s (%s)", d->name,
                           text, DBL_MAX, r, d->unit);
        return EXIT_BADINPUT;
    case NUM_UNDERFLOW:
        *cause = xasprintf("--%s = %s: out of range (nonzero, but below the smallest normal double %.3g, so it "
                           "would not be held exactly); allowed %s (%s)",
                           d->name, text, DBL_MIN, r, d->unit);
        return EXIT_BADINPUT;
    }
    if (isinf(v) && !isinf(d->max)) return check_range(d, v, text, cause);
    if (d->type == T_INT && v != floor(v)) {
        *cause = xasprintf("--%s = %s: must be an integer; allowed %s", d->name, text, r);
        return EXIT_BADINPUT;
    }
    int rc = check_range(d, v, text, cause);
    if (rc) return rc;
    if (d->type == T_INT) *ifield(p, d) = (int64_t)v;
    else *dfield(p, d) = v;
    return 0;
}

int params_parse(struct params *p, int scene, int argc, char **argv, char *mode, char **out_dir,
                 char **cause)
{
    params_defaults(p, scene);
    *mode = 0;
    *out_dir = NULL;
    const char *given[NTABLE] = {0}; /* the text each parameter was given, to refuse a second --key */
    for (int k = 0; k < argc; k++) {
        const char *a = argv[k];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) { *mode = 'h'; continue; }
        if (strcmp(a, "--describe") == 0) { *mode = 'd'; continue; }
        if (strcmp(a, "--check") == 0) { *mode = 'c'; continue; }
        if (strncmp(a, "--", 2) != 0) {
            *cause = xasprintf("unexpected argument '%s' (parameters are --key value)", a);
            return EXIT_BADINPUT;
        }
        const char *key = a + 2, *eq = strchr(key, '=');
        char name[64];
        const char *val;
        if (eq) {
            size_t n = (size_t)(eq - key);
            if (n >= sizeof name) n = sizeof name - 1;
            memcpy(name, key, n);
            name[n] = '\0';
            val = eq + 1;
        } else {
            snprintf(name, sizeof name, "%s", key);
            if (k + 1 >= argc) {
                *cause = xasprintf("--%s: missing value", name);
                return EXIT_BADINPUT;
            }
            val = argv[++k];
        }
        if (strcmp(name, "out") == 0) {
            if (*out_dir) {
                *cause = xasprintf("--out given twice ('%s', then '%s'); give it once", *out_dir, val);
                return EXIT_BADINPUT;
            }
            *out_dir = (char *)val;
            continue;
        }
        const struct pdef *d = lookup(scene, name);
        if (d && given[d - table]) {
            *cause = xasprintf("--%s given twice ('%s', then '%s'); give each parameter once", name,
                               given[d - table], val);
            return EXIT_BADINPUT;
        }
        int rc = params_set(p, name, val, cause);
        if (rc) return rc;
        if (d) given[d - table] = val;
    }
    return params_validate(p, cause);
}

int params_validate(const struct params *p, char **cause)
{
    for (size_t k = 0; k < NTABLE; k++) {
        const struct pdef *d = &table[k];
        if (!(d->scenes & (1u << p->scene))) continue;
        double v = get_value(p, d);
        char text[64];
        snprintf(text, sizeof text, "%.17g", v);
        int rc = check_range(d, v, text, cause);
        if (rc) return rc;
    }
    /* A resting cohesive contact must fit within the overlap limit, or no time step can help. */
    {
        double deq = p->model == MODEL_HERTZ_DMT ? pow(p->Nc / p->kn, 2.0 / 3.0)
                                                 : (p->model == MODEL_HOOKE_JKR ? 4.0 * p->Nc / p->kn : 0.0);
        double dmin = p->scene == SCENE_COLLISION ? fmin(p->d1, p->d2) : 1.0 - p->polydispersity;
        if (deq > p->overlap_limit * dmin) {
            *cause = xasprintf("--Nc = %g, --kn = %g: the equilibrium overlap %.3g d of a resting contact exceeds "
                               "--overlap-limit = %g of the smallest diameter %g (raise --kn or lower --Nc)",
                               p->Nc, p->kn, deq, p->overlap_limit, dmin);
            return EXIT_BADINPUT;
        }
    }
    /* Cross-parameter rules of the flow scenes (geometry of flow.h): the cell list needs 3 cells of
     * 2 R_max + skin across the periodic box, the pile at least one grain, and the run a sane size. */
    if (p->scene != SCENE_COLLISION) {
        double cell = (1.0 + p->polydispersity) + p->skin;
        if (p->Lx < 3 * cell || p->Ly < 3 * cell) {
            *cause = xasprintf("--Lx = %g, --Ly = %g: the periodic box must hold 3 cells of d_max + skin = %g d, "
                               "so Lx, Ly >= %g",
                               p->Lx, p->Ly, cell, 3 * cell);
            return EXIT_BADINPUT;
        }
        double vmean = M_PI / 6.0 * (1.0 + p->polydispersity * p->polydispersity);
        /* the base (flow.c bed_build): a square floor of ceil(Lx) ceil(Ly) grains, then deposited grains until
         * the bed holds the volume of a base_thickness layer at phi 0.6 */
        double nflow = 0.6 * p->Lx * p->Ly * p->H / vmean,
               nbase = ceil(p->Lx) * ceil(p->Ly) + 0.6 * p->Lx * p->Ly * p->base_thickness / vmean;
        if (nflow < 1) {
            *cause = xasprintf("--H = %g: the pile holds no grain in a %g x %g box (need H >= %.3g)", p->H, p->Lx,
                               p->Ly, vmean / (0.6 * p->Lx * p->Ly));
            return EXIT_BADINPUT;
        }
        if (nflow + nbase > PARAMS_MAX_GRAINS) {
            *cause = xasprintf("--Lx = %g, --Ly = %g, --H = %g, --base-thickness = %g: %.3g grains, more than the "
                               "limit %.0e", p->Lx, p->Ly, p->H, p->base_thickness, nflow + nbase, PARAMS_MAX_GRAINS);
            return EXIT_BADINPUT;
        }
    }
    return 0;
}

static void value_text(const struct params *p, const struct pdef *d, char *buf, size_t n)
{
    if (d->type == T_CHOICE) {
        int nw;
        snprintf(buf, n, "%s", choice_words(d, &nw)[*cfield((struct params *)p, d)]);
    }
    else if (d->type == T_INT) snprintf(buf, n, "%lld", (long long)*ifield((struct params *)p, d));
    else snprintf(buf, n, "%.17g", *dfield((struct params *)p, d));
}

void params_visit(const struct params *p, params_visit_fn fn, void *ctx)
{
    for (size_t k = 0; k < NTABLE; k++) {
        const struct pdef *d = &table[k];
        if (!(d->scenes & (1u << p->scene))) continue;
        char text[64];
        value_text(p, d, text, sizeof text);
        fn(ctx, d->name, d->unit, get_value(p, d), text);
    }
}

void params_write(const struct params *p, FILE *f)
{
    fprintf(f, "# dem parameters (units: length d, time (d/g)^1/2, force m g, angles deg)\n");
    fprintf(f, "scene: %s\n", params_scene_name(p->scene));
    for (size_t k = 0; k < NTABLE; k++) {
        const struct pdef *d = &table[k];
        if (!(d->scenes & (1u << p->scene))) continue;
        char text[64];
        value_text(p, d, text, sizeof text);
        fprintf(f, "%s: %s\n", d->name, text);
    }
}

void params_describe(int scene, FILE *f)
{
    fprintf(f, "scene: %s\ndem_version: \"%s\"\nparams:\n", params_scene_name(scene), COHESIM_VERSION);
    for (size_t k = 0; k < NTABLE; k++) {
        const struct pdef *d = &table[k];
        if (!(d->scenes & (1u << scene))) continue;
        static const char *tn[] = {"double", "int", "choice"};
        fprintf(f, "  - name: %s\n    type: %s\n    unit: \"%s\"\n", d->name, tn[d->type], d->unit);
        double def = default_for(d, scene);
        if (d->type == T_CHOICE) {
            int nw;
            const char *const *w = choice_words(d, &nw);
            fprintf(f, "    default: %s\n    choices: [", w[(int)def]);
            for (int m = 0; m < nw; m++) fprintf(f, "%s%s", m ? ", " : "", w[m]);
            fprintf(f, "]\n");
        } else {
            fprintf(f, "    default: %.17g\n    min: %.17g\n", def, d->min);
            if (d->min_open) fprintf(f, "    min_exclusive: true\n");
            if (isinf(d->max)) fprintf(f, "    max: .inf\n");
            else fprintf(f, "    max: %.17g\n", d->max);
        }
        fprintf(f, "    help: \"%s\"\n", d->help);
    }
}

void params_help(int scene, FILE *f)
{
    fprintf(f, "usage: dem %s --out RUN_DIR [--key value ...]\n", params_scene_name(scene));
    fprintf(f, "units: length d, time (d/g)^1/2, force m g, angles deg\n\n");
    for (size_t k = 0; k < NTABLE; k++) {
        const struct pdef *d = &table[k];
        if (!(d->scenes & (1u << scene))) continue;
        char r[96], dv[64];
        range_text(d, r, sizeof r);
        double def = default_for(d, scene);
        int nw;
        if (d->type == T_CHOICE) snprintf(dv, sizeof dv, "%s", choice_words(d, &nw)[(int)def]);
        else snprintf(dv, sizeof dv, "%g", def);
        fprintf(f, "  --%-17s %s\n  %-19s default %s, range %s, unit %s\n", d->name, d->help, "", dv, r, d->unit);
    }
}

/* demdesc.h: the solver's parameter table for one scene, as printed by `dem SCENE --describe`
 * (schema/dem-cli.md), and canonical parameter values.
 * Data, not a service: struct demdesc is visible and read-only after demdesc_parse; demdesc_destroy frees
 * it. The table is what makes a job's parameter set "fully defaulted" and what campaign values are
 * validated against (type, range, choices). */
#ifndef SWEEP_DEMDESC_H
#define SWEEP_DEMDESC_H
#include <stddef.h>

enum ptype { PT_DOUBLE, PT_INT, PT_CHOICE, PT_STRING };

/* One parameter value; the member used follows the parameter's type. Strings are not owned here. */
struct pval {
    double d;
    long long i;
    const char *s;
};

struct dparam {
    char *name;   /* as on the command line without "--", e.g. "dt-factor" */
    char *column; /* SQL column in jobs: non [A-Za-z0-9_] bytes become '_' (see db.c for clashes) */
    enum ptype type;
    char *unit, *help;
    int has_default;
    struct pval def; /* def.s owned (choice and string) */
    int has_min, has_max;
    int min_exclusive; /* `min_exclusive: true`: the value must exceed min */
    double min, max;   /* bounds, inclusive unless min_exclusive; .inf or absent: unbounded */
    char **choices;
    int nchoices;
};

struct demdesc {
    char *scene;
    char *dem_version;
    struct dparam *p; /* sorted by name (byte order): the canonical order */
    int n;
};

/* demdesc_parse: read describe YAML (name is used in messages). 0, or -1 with *cause. */
int demdesc_parse(const char *name, const char *text, size_t len, struct demdesc **out, char **cause);
/* demdesc_load: run `DEM SCENE --describe` and parse its output. An unknown scene (dem exits non-zero)
 * gives -1 with *cause holding dem's message. */
int demdesc_load(const char *dem, const char *scene, struct demdesc **out, char **cause);
void demdesc_destroy(struct demdesc *d);
/* demdesc_find: index of parameter `name`, or -1. */
int demdesc_find(const struct demdesc *d, const char *name);
/* dem_version_line: first line of `DEM --version` (fresh), or NULL with *cause. */
char *dem_version_line(const char *dem, char **cause);

/* canon_double: x rounded to 12 significant digits, -0 folded to 0 (identity must not depend on the
 * last bits of a generated float: 0.1 + 0.2 and 0.3 are one value). */
double canon_double(double x);
/* pval_format: the canonical text of a value ("%.12g" for doubles, decimal for ints, the string itself),
 * as used in the identity JSON and on dem's command line. buf must hold 64 bytes; the returned pointer is
 * buf or, for strings, the string. */
const char *pval_format(enum ptype t, const struct pval *v, char buf[64]);
/* pval_equal: canonical equality. */
int pval_equal(enum ptype t, const struct pval *a, const struct pval *b);
/* ptype_name: "double", "int", "choice", "string". */
const char *ptype_name(enum ptype t);
#endif

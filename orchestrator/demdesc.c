/* demdesc.c: see demdesc.h. */
#include "demdesc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "proc.h"
#include "xalloc.h"
#include "ydoc.h"

const char *ptype_name(enum ptype t)
{
    switch (t) {
    case PT_DOUBLE:
        return "double";
    case PT_INT:
        return "int";
    case PT_CHOICE:
        return "choice";
    default:
        return "string";
    }
}

double canon_double(double x)
{
    char buf[64];
    if (x == 0) return 0.0; /* folds -0 */
    snprintf(buf, sizeof buf, "%.11e", x);
    double y = strtod(buf, NULL);
    return y == 0 ? 0.0 : y;
}

const char *pval_format(enum ptype t, const struct pval *v, char buf[64])
{
    switch (t) {
    case PT_DOUBLE:
        snprintf(buf, 64, "%.12g", v->d);
        return buf;
    case PT_INT:
        snprintf(buf, 64, "%lld", v->i);
        return buf;
    default:
        return v->s ? v->s : "";
    }
}

int pval_equal(enum ptype t, const struct pval *a, const struct pval *b)
{
    switch (t) {
    case PT_DOUBLE:
        return canon_double(a->d) == canon_double(b->d);
    case PT_INT:
        return a->i == b->i;
    default:
        return a->s && b->s && !strcmp(a->s, b->s);
    }
}

static int cmp_param(const void *a, const void *b)
{
    return strcmp(((const struct dparam *)a)->name, ((const struct dparam *)b)->name);
}

static void dparam_free(struct dparam *p)
{
    free(p->name);
    free(p->column);
    free(p->unit);
    free(p->help);
    free((char *)p->def.s);
    for (int i = 0; i < p->nchoices; i++)
        free(p->choices[i]);
    free(p->choices);
}

void demdesc_destroy(struct demdesc *d)
{
    if (!d) return;
    for (int i = 0; i < d->n; i++)
        dparam_free(&d->p[i]);
    free(d->p);
    free(d->scene);
    free(d->dem_version);
    free(d);
}

int demdesc_find(const struct demdesc *d, const char *name)
{
    int lo = 0, hi = d->n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        int c = strcmp(name, d->p[mid].name);
        if (c == 0) return mid;
        if (c < 0)
            hi = mid - 1;
        else
            lo = mid + 1;
    }
    return -1;
}

/* the value of key in a mapping, or NULL */
static yaml_node_t *map_get(struct ydoc *doc, yaml_node_t *map, const char *key)
{
    if (!map || map->type != YAML_MAPPING_NODE) return NULL;
    for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top; pr++) {
        const char *k = ynode_str(ydoc_node(doc, pr->key));
        if (k && !strcmp(k, key)) return ydoc_node(doc, pr->value);
    }
    return NULL;
}

static int parse_param(struct ydoc *doc, yaml_node_t *n, struct dparam *p, char **cause)
{
    const char *name = ydoc_name(doc);
    if (n->type != YAML_MAPPING_NODE)
        return set_cause(cause, "%s:%lu:%lu: error: parameter entry is %s, expected a mapping", name,
                         ynode_line(n), ynode_col(n), ynode_kind(n));
    const char *pname = ynode_str(map_get(doc, n, "name"));
    const char *type = ynode_str(map_get(doc, n, "type"));
    if (!pname || !*pname || !type)
        return set_cause(cause, "%s:%lu:%lu: error: parameter entry needs 'name' and 'type'", name,
                         ynode_line(n), ynode_col(n));
    p->name = xstrdup(pname);
    p->column = xstrdup(pname);
    for (char *c = p->column; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9'))) *c = '_';
    if (!strcmp(type, "double"))
        p->type = PT_DOUBLE;
    else if (!strcmp(type, "int"))
        p->type = PT_INT;
    else if (!strcmp(type, "choice"))
        p->type = PT_CHOICE;
    else if (!strcmp(type, "string"))
        p->type = PT_STRING;
    else
        return set_cause(cause, "%s: error: parameter %s has unknown type '%s'", name, pname, type);
    const char *s;
    if ((s = ynode_str(map_get(doc, n, "unit")))) p->unit = xstrdup(s);
    if ((s = ynode_str(map_get(doc, n, "help")))) p->help = xstrdup(s);
    double v;
    int is_int;
    yaml_node_t *m;
    if ((m = map_get(doc, n, "min")) && ynode_number(m, &v, NULL) == 1) p->has_min = 1, p->min = v;
    if ((m = map_get(doc, n, "max")) && ynode_number(m, &v, NULL) == 1) p->has_max = 1, p->max = v;
    if ((m = map_get(doc, n, "min_exclusive")) && ynode_str(m) && !strcmp(ynode_str(m), "true"))
        p->min_exclusive = 1;
    if ((m = map_get(doc, n, "choices"))) {
        if (m->type != YAML_SEQUENCE_NODE)
            return set_cause(cause, "%s: error: choices of %s is not a list", name, pname);
        for (yaml_node_item_t *it = m->data.sequence.items.start; it < m->data.sequence.items.top; it++) {
            const char *c = ynode_str(ydoc_node(doc, *it));
            if (!c) continue;
            p->choices = xreallocarray(p->choices, (size_t)p->nchoices + 1, sizeof *p->choices);
            p->choices[p->nchoices++] = xstrdup(c);
        }
    }
    if (p->type == PT_CHOICE && p->nchoices == 0)
        return set_cause(cause, "%s: error: choice parameter %s lists no choices", name, pname);
    if ((m = map_get(doc, n, "default")) &&
        !(m->type == YAML_SCALAR_NODE && ynode_plain(m) &&
          (!strcmp(ynode_str(m), "") || !strcmp(ynode_str(m), "~") || !strcmp(ynode_str(m), "null")))) {
        p->has_default = 1;
        switch (p->type) {
        case PT_DOUBLE:
            if (ynode_number(m, &v, NULL) != 1)
                return set_cause(cause, "%s: error: default of %s is not a number", name, pname);
            p->def.d = canon_double(v);
            break;
        case PT_INT:
            if (ynode_number(m, &v, &is_int) != 1 || v != floor(v))
                return set_cause(cause, "%s: error: default of %s is not an integer", name, pname);
            p->def.i = (long long)v;
            break;
        default:
            if (!ynode_str(m))
                return set_cause(cause, "%s: error: default of %s is not a string", name, pname);
            p->def.s = xstrdup(ynode_str(m));
        }
    }
    return 0;
}

int demdesc_parse(const char *name, const char *text, size_t len, struct demdesc **out, char **cause)
{
    struct ydoc *doc = NULL;
    struct demdesc *d = xcalloc(1, sizeof *d);
    *out = NULL;
    if (ydoc_load(name, text, len, &doc, cause) != 0) goto fail;
    yaml_node_t *root = ydoc_root(doc);
    const char *scene = ynode_str(map_get(doc, root, "scene"));
    yaml_node_t *params = map_get(doc, root, "params");
    if (!scene || !params || params->type != YAML_SEQUENCE_NODE) {
        set_cause(cause, "%s: error: describe output needs 'scene' and a 'params' list", name);
        goto fail;
    }
    d->scene = xstrdup(scene);
    const char *ver = ynode_str(map_get(doc, root, "dem_version"));
    d->dem_version = xstrdup(ver ? ver : "unknown");
    size_t np = (size_t)(params->data.sequence.items.top - params->data.sequence.items.start);
    d->p = xcalloc(np ? np : 1, sizeof *d->p);
    for (yaml_node_item_t *it = params->data.sequence.items.start; it < params->data.sequence.items.top;
         it++) {
        if (parse_param(doc, ydoc_node(doc, *it), &d->p[d->n], cause) != 0) {
            d->n++;
            goto fail;
        }
        d->n++;
    }
    qsort(d->p, (size_t)d->n, sizeof *d->p, cmp_param);
    for (int i = 1; i < d->n; i++)
        if (!strcmp(d->p[i].name, d->p[i - 1].name)) {
            set_cause(cause, "%s: error: parameter %s listed twice", name, d->p[i].name);
            goto fail;
        }
    ydoc_destroy(doc);
    *out = d;
    return 0;
fail:
    ydoc_destroy(doc);
    demdesc_destroy(d);
    return -1;
}

int demdesc_load(const char *dem, const char *scene, struct demdesc **out, char **cause)
{
    char *argv[] = {(char *)dem, (char *)scene, "--describe", NULL};
    char *text = NULL, *err = NULL, *name = NULL;
    int status = 0, rc = -1;
    *out = NULL;
    /* a scene is a word: never hand dem an option or anything else to interpret */
    int word = scene[0] != '\0' && scene[0] != '-' && strlen(scene) < 64;
    for (const char *p = scene; *p; p++)
        if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') || *p == '_' ||
              *p == '-'))
            word = 0;
    if (!word) return set_cause(cause, "a scene name is a word of letters, digits, '_' and '-'");
    if (proc_capture(argv, 15, &text, &err, &status, cause) != 0) goto done;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        char *st = proc_status_text(status);
        /* dem's message on one line: trailing newlines dropped, inner ones as "; " */
        size_t n = err ? strlen(err) : 0;
        while (n && (err[n - 1] == '\n' || err[n - 1] == '\r'))
            err[--n] = '\0';
        for (size_t i = 0; i < n; i++)
            if (err[i] == '\n' || err[i] == '\r') err[i] = ';';
        set_cause(cause, "`%s %s --describe` failed (%s)%s%s", dem, scene, st, n ? ": " : "", n ? err : "");
        free(st);
        goto done;
    }
    name = xasprintf("%s %s --describe", dem, scene);
    rc = demdesc_parse(name, text, strlen(text), out, cause);
    if (rc == 0 && strcmp((*out)->scene, scene) != 0) {
        set_cause(cause, "`%s %s --describe` described scene '%s'", dem, scene, (*out)->scene);
        demdesc_destroy(*out);
        *out = NULL;
        rc = -1;
    }
done:
    free(name);
    free(text);
    free(err);
    return rc;
}

char *dem_version_line(const char *dem, char **cause)
{
    char *argv[] = {(char *)dem, "--version", NULL};
    char *text = NULL;
    int status = 0;
    if (proc_capture(argv, 30, &text, NULL, &status, cause) != 0) return NULL;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        char *st = proc_status_text(status);
        set_cause(cause, "`%s --version` failed (%s)", dem, st);
        free(st);
        free(text);
        return NULL;
    }
    char *nl = strchr(text, '\n');
    if (nl) *nl = '\0';
    return text;
}

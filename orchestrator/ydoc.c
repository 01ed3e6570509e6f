/* ydoc.c: see ydoc.h. */
#include "ydoc.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "xalloc.h"

struct ydoc {
    char *name;
    yaml_document_t doc;
};

int ydoc_load(const char *name, const char *text, size_t len, struct ydoc **out, char **cause)
{
    yaml_parser_t p;
    struct ydoc *d = xcalloc(1, sizeof *d);
    d->name = xstrdup(name);
    *out = NULL;
    if (!yaml_parser_initialize(&p)) {
        set_cause(cause, "%s: error: cannot initialise the YAML parser", name);
        free(d->name);
        free(d);
        return -1;
    }
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    if (!yaml_parser_load(&p, &d->doc)) {
        yaml_mark_t m = p.problem_mark;
        if (p.error == YAML_READER_ERROR || (m.line == 0 && m.column == 0 && p.context_mark.line))
            m = p.context_mark;
        set_cause(cause, "%s:%lu:%lu: error: malformed YAML: %s%s%s", name, (unsigned long)m.line + 1,
                  (unsigned long)m.column + 1, p.problem ? p.problem : "parse error", p.context ? " " : "",
                  p.context ? p.context : "");
        yaml_parser_delete(&p);
        free(d->name);
        free(d);
        return -1;
    }
    yaml_parser_delete(&p);
    *out = d;
    return 0;
}

void ydoc_destroy(struct ydoc *d)
{
    if (!d) return;
    yaml_document_delete(&d->doc);
    free(d->name);
    free(d);
}

const char *ydoc_name(const struct ydoc *d)
{
    return d->name;
}

yaml_node_t *ydoc_root(struct ydoc *d)
{
    return yaml_document_get_root_node(&d->doc);
}

yaml_node_t *ydoc_node(struct ydoc *d, int id)
{
    return yaml_document_get_node(&d->doc, id);
}

const char *ynode_str(const yaml_node_t *n)
{
    if (!n || n->type != YAML_SCALAR_NODE) return NULL;
    return (const char *)n->data.scalar.value;
}

int ynode_plain(const yaml_node_t *n)
{
    return n && n->type == YAML_SCALAR_NODE && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
}

int ynode_number(const yaml_node_t *n, double *v, int *is_int)
{
    if (!ynode_plain(n)) return 0;
    const char *s = ynode_str(n);
    const char *p = s;
    if (*p == '+' || *p == '-') p++;
    if (!strcmp(p, ".inf") || !strcmp(p, ".Inf") || !strcmp(p, ".INF") || !strcmp(s, ".nan") ||
        !strcmp(s, ".NaN") || !strcmp(s, ".NAN"))
        return -1;
    /* [-+]? ( digits [. digits*]? | . digits ) ( [eE] [-+]? digits )? */
    int digits = 0, frac = 0, expo = 0;
    while (*p >= '0' && *p <= '9')
        p++, digits++;
    if (*p == '.') {
        frac = 1;
        p++;
        while (*p >= '0' && *p <= '9')
            p++, digits++;
    }
    if (!digits) return 0;
    if (*p == 'e' || *p == 'E') {
        expo = 1;
        p++;
        if (*p == '+' || *p == '-') p++;
        if (!(*p >= '0' && *p <= '9')) return 0;
        while (*p >= '0' && *p <= '9')
            p++;
    }
    if (*p) return 0;
    char *end;
    double x = strtod(s, &end);
    if (!isfinite(x)) return -2; /* overflow (1e400) */
    if (fabs(x) < DBL_MIN) {     /* underflow to 0 or a denormal: zero only when every digit is 0 */
        for (const char *q = s; *q && *q != 'e' && *q != 'E'; q++)
            if (*q >= '1' && *q <= '9') return -2;
        x = 0.0 * x; /* an exact zero (sign kept) */
    }
    *v = x;
    if (is_int) *is_int = !frac && !expo;
    return 1;
}

const char *ynode_kind(const yaml_node_t *n)
{
    if (!n) return "nothing";
    switch (n->type) {
    case YAML_MAPPING_NODE:
        return "a mapping";
    case YAML_SEQUENCE_NODE:
        return "a list";
    case YAML_SCALAR_NODE: {
        double v;
        if (ynode_number(n, &v, NULL) == 1) return "a number";
        if (ynode_plain(n) && !*ynode_str(n)) return "an empty value";
        return "a string";
    }
    default:
        return "nothing";
    }
}

unsigned long ynode_line(const yaml_node_t *n)
{
    return n ? (unsigned long)n->start_mark.line + 1 : 0;
}

unsigned long ynode_col(const yaml_node_t *n)
{
    return n ? (unsigned long)n->start_mark.column + 1 : 0;
}

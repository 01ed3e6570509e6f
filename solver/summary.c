/* summary.c: see summary.h. */
#include "summary.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <yaml.h>

#include "atomic.h"
#include "util.h"

#define SUMMARY_HEADER                                                                                       \
    "# summary.yaml: scalar results of one dem run (flat key: value; flags are 0 or 1).\n"                   \
    "# Units: length d (mean grain diameter), time (d/g)^1/2, force m g (m = mean grain mass = 1).\n"

struct summary {
    struct summary_item *v;
    size_t n, cap;
};

summary *summary_create(void)
{
    return xcalloc(1, sizeof(summary));
}

void summary_destroy(summary *s)
{
    if (!s) return;
    for (size_t i = 0; i < s->n; i++) {
        free(s->v[i].key);
        free(s->v[i].str);
    }
    free(s->v);
    free(s);
}

/* The slot of key: the existing one (its string value released) or a new one at the end. */
static struct summary_item *slot(summary *s, const char *key)
{
    for (size_t i = 0; i < s->n; i++)
        if (strcmp(s->v[i].key, key) == 0) {
            free(s->v[i].str);
            s->v[i].str = NULL;
            return &s->v[i];
        }
    if (s->n == s->cap) {
        s->cap = s->cap ? 2 * s->cap : 32;
        s->v = xrealloc(s->v, s->cap * sizeof *s->v);
    }
    struct summary_item *it = &s->v[s->n++];
    memset(it, 0, sizeof *it);
    it->key = xstrdup(key);
    return it;
}

void summary_set_f64(summary *s, const char *key, double v)
{
    struct summary_item *it = slot(s, key);
    it->type = SUMMARY_F64;
    it->f64 = v;
}

void summary_set_i64(summary *s, const char *key, int64_t v)
{
    struct summary_item *it = slot(s, key);
    it->type = SUMMARY_I64;
    it->i64 = v;
}

void summary_set_str(summary *s, const char *key, const char *v)
{
    struct summary_item *it = slot(s, key);
    it->type = SUMMARY_STR;
    it->str = xstrdup(v ? v : "");
}

size_t summary_count(const summary *s)
{
    return s->n;
}

const struct summary_item *summary_at(const summary *s, size_t i)
{
    return i < s->n ? &s->v[i] : NULL;
}

const struct summary_item *summary_get(const summary *s, const char *key)
{
    for (size_t i = 0; i < s->n; i++)
        if (strcmp(s->v[i].key, key) == 0) return &s->v[i];
    return NULL;
}

int summary_get_f64(const summary *s, const char *key, double *v)
{
    const struct summary_item *it = summary_get(s, key);
    if (!it || it->type == SUMMARY_STR) return -1;
    *v = it->type == SUMMARY_F64 ? it->f64 : (double)it->i64;
    return 0;
}

int summary_get_i64(const summary *s, const char *key, int64_t *v)
{
    const struct summary_item *it = summary_get(s, key);
    if (!it || it->type != SUMMARY_I64) return -1;
    *v = it->i64;
    return 0;
}

const char *summary_get_str(const summary *s, const char *key)
{
    const struct summary_item *it = summary_get(s, key);
    return it && it->type == SUMMARY_STR ? it->str : NULL;
}

/* ---- writing ---- */

/* v as the shortest of %.15g..%.17g that strtod reads back bit-exactly, with a '.' in the mantissa. */
static void format_double(char *buf, size_t n, double v)
{
    if (isnan(v)) {
        snprintf(buf, n, ".nan");
        return;
    }
    if (isinf(v)) {
        snprintf(buf, n, v > 0 ? ".inf" : "-.inf");
        return;
    }
    for (int p = 15; p <= 17; p++) {
        snprintf(buf, n, "%.*g", p, v);
        if (strtod(buf, NULL) == v && signbit(strtod(buf, NULL)) == signbit(v)) break;
    }
    if (strchr(buf, '.')) return;
    char *e = strchr(buf, 'e');
    char tail[32] = "";
    if (e) {
        snprintf(tail, sizeof tail, "%s", e);
        *e = '\0';
    }
    size_t len = strlen(buf);
    snprintf(buf + len, n - len, ".0%s", tail);
}

struct outbuf {
    char *p;
    size_t n, cap;
};

static int out_write(void *data, unsigned char *bytes, size_t size)
{
    struct outbuf *o = data;
    if (o->n + size + 1 > o->cap) {
        while (o->n + size + 1 > o->cap)
            o->cap = o->cap ? 2 * o->cap : 4096;
        o->p = xrealloc(o->p, o->cap);
    }
    memcpy(o->p + o->n, bytes, size);
    o->n += size;
    o->p[o->n] = '\0';
    return 1;
}

static int emit_scalar(yaml_emitter_t *e, const char *text, yaml_scalar_style_t style)
{
    yaml_event_t ev;
    if (!yaml_scalar_event_initialize(&ev, NULL, NULL, (yaml_char_t *)text, (int)strlen(text), 1, 1, style))
        return 0;
    return yaml_emitter_emit(e, &ev);
}

char *summary_render(const summary *s, size_t *len, char **cause)
{
    yaml_emitter_t e;
    yaml_event_t ev;
    struct outbuf o = {NULL, 0, 0};
    out_write(&o, (unsigned char *)SUMMARY_HEADER, strlen(SUMMARY_HEADER));
    if (!yaml_emitter_initialize(&e)) {
        *cause = xstrdup("summary: cannot initialise the YAML emitter");
        free(o.p);
        return NULL;
    }
    yaml_emitter_set_output(&e, out_write, &o);
    yaml_emitter_set_unicode(&e, 1);
    yaml_emitter_set_width(&e, -1); /* never fold long strings */
    int ok = yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING) && yaml_emitter_emit(&e, &ev) &&
             yaml_document_start_event_initialize(&ev, NULL, NULL, NULL, 1) && yaml_emitter_emit(&e, &ev) &&
             yaml_mapping_start_event_initialize(&ev, NULL, NULL, 1, YAML_BLOCK_MAPPING_STYLE) &&
             yaml_emitter_emit(&e, &ev);
    for (size_t i = 0; ok && i < s->n; i++) {
        const struct summary_item *it = &s->v[i];
        char num[48];
        ok = emit_scalar(&e, it->key, YAML_PLAIN_SCALAR_STYLE);
        if (!ok) break;
        if (it->type == SUMMARY_STR) {
            ok = emit_scalar(&e, it->str, YAML_DOUBLE_QUOTED_SCALAR_STYLE);
        } else {
            if (it->type == SUMMARY_I64)
                snprintf(num, sizeof num, "%lld", (long long)it->i64);
            else
                format_double(num, sizeof num, it->f64);
            ok = emit_scalar(&e, num, YAML_PLAIN_SCALAR_STYLE);
        }
    }
    ok = ok && yaml_mapping_end_event_initialize(&ev) && yaml_emitter_emit(&e, &ev) &&
         yaml_document_end_event_initialize(&ev, 1) && yaml_emitter_emit(&e, &ev) &&
         yaml_stream_end_event_initialize(&ev) && yaml_emitter_emit(&e, &ev) && yaml_emitter_flush(&e);
    if (!ok) {
        *cause = xasprintf("summary: YAML emitter: %s", e.problem ? e.problem : "failed");
        yaml_emitter_delete(&e);
        free(o.p);
        return NULL;
    }
    yaml_emitter_delete(&e);
    *len = o.n;
    return o.p;
}

int summary_write(const summary *s, const char *path, char **cause)
{
    size_t len = 0;
    char *text = summary_render(s, &len, cause);
    if (!text) return -1;
    char *why = NULL;
    int rc = atomic_write_file(path, text, len, &why);
    if (rc) *cause = xasprintf("%s: cannot write: %s", path, why);
    free(why);
    free(text);
    return rc;
}

/* ---- reading ---- */

/* A plain scalar's value: int64 when it is a whole decimal integer in range, double when strtod takes
 * all of it (or it is a YAML .nan/.inf), else a string. */
static void set_plain(summary *s, const char *key, const char *v)
{
    char *end;
    const char *p = v;
    if (*p == '-' || *p == '+') p++;
    int digits = *p != '\0';
    for (const char *q = p; *q; q++)
        digits &= *q >= '0' && *q <= '9';
    if (digits) {
        errno = 0;
        long long x = strtoll(v, &end, 10);
        if (!errno && !*end) {
            summary_set_i64(s, key, (int64_t)x);
            return;
        }
    }
    if (strcasecmp(v, ".nan") == 0) {
        summary_set_f64(s, key, NAN);
        return;
    }
    if (strcasecmp(v, ".inf") == 0 || strcasecmp(v, "+.inf") == 0 || strcasecmp(v, "-.inf") == 0) {
        summary_set_f64(s, key, v[0] == '-' ? -INFINITY : INFINITY);
        return;
    }
    /* strtod would also take "nan", "inf", "0x1p3": YAML calls those strings (hex floats aside) */
    int numeric = *v != '\0';
    for (const char *q = v; *q; q++)
        numeric &= strchr("0123456789+-.eE", *q) != NULL;
    if (numeric) {
        double d = strtod(v, &end);
        if (!*end && end != v) {
            summary_set_f64(s, key, d);
            return;
        }
    }
    summary_set_str(s, key, v);
}

static char *slurp(const char *path, size_t *n, char **cause)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        *cause = xasprintf("%s: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 4096, len = 0;
    char *buf = xmalloc(cap);
    size_t r;
    while ((r = fread(buf + len, 1, cap - len, f)) > 0) {
        len += r;
        if (len == cap) buf = xrealloc(buf, cap *= 2);
    }
    if (ferror(f)) {
        *cause = xasprintf("%s: read: %s", path, strerror(errno));
        fclose(f);
        free(buf);
        return NULL;
    }
    fclose(f);
    *n = len;
    return buf;
}

summary *summary_read(const char *path, char **cause)
{
    size_t len = 0;
    char *text = slurp(path, &len, cause);
    if (!text) return NULL;
    summary *s = summary_create();
    yaml_parser_t p;
    yaml_event_t ev;
    char *key = NULL;
    int depth = 0, done = 0, docs = 0, have_ev = 0;
    if (!yaml_parser_initialize(&p)) {
        *cause = xasprintf("%s: cannot initialise the YAML parser", path);
        free(text);
        summary_destroy(s);
        return NULL;
    }
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    while (!done) {
        if (!yaml_parser_parse(&p, &ev)) {
            *cause = xasprintf("%s:%zu:%zu: %s", path, p.problem_mark.line + 1, p.problem_mark.column + 1,
                               p.problem ? p.problem : "YAML syntax error");
            goto fail;
        }
        have_ev = 1;
        const char *bad = NULL;
        switch (ev.type) {
        case YAML_STREAM_START_EVENT:
            break;
        case YAML_STREAM_END_EVENT:
            done = 1;
            break;
        case YAML_DOCUMENT_START_EVENT:
            if (++docs > 1) bad = "more than one YAML document";
            break;
        case YAML_DOCUMENT_END_EVENT:
            break;
        case YAML_MAPPING_START_EVENT:
            if (depth++ > 0 || key) bad = "nested mapping: summary.yaml is a flat key: value mapping";
            break;
        case YAML_MAPPING_END_EVENT:
            depth--;
            break;
        case YAML_SEQUENCE_START_EVENT:
            bad = "sequence: summary.yaml is a flat key: value mapping";
            break;
        case YAML_ALIAS_EVENT:
            bad = "alias: summary.yaml is a flat key: value mapping";
            break;
        case YAML_SCALAR_EVENT: {
            const char *v = (const char *)ev.data.scalar.value;
            if (depth != 1) {
                bad = "a bare scalar: summary.yaml is a flat key: value mapping";
            } else if (!key) {
                if (summary_get(s, v))
                    bad = "duplicate key";
                else
                    key = xstrdup(v);
            } else {
                if (ev.data.scalar.style == YAML_PLAIN_SCALAR_STYLE)
                    set_plain(s, key, v);
                else
                    summary_set_str(s, key, v);
                free(key);
                key = NULL;
            }
            break;
        }
        default:
            break;
        }
        if (bad) {
            *cause = xasprintf("%s:%zu:%zu: %s", path, ev.start_mark.line + 1, ev.start_mark.column + 1, bad);
            goto fail;
        }
        yaml_event_delete(&ev);
        have_ev = 0;
    }
    if (docs == 0) {
        *cause = xasprintf("%s: empty: no key: value pairs", path);
        goto fail;
    }
    yaml_parser_delete(&p);
    free(text);
    return s;
fail:
    if (have_ev) yaml_event_delete(&ev);
    yaml_parser_delete(&p);
    free(key);
    free(text);
    summary_destroy(s);
    return NULL;
}

/* xdmf.c: see xdmf.h. The index is regenerated whole from the list of snapshots at each call (O(number of
 * snapshots) text, written with atomic_write_file): it is never seen half written or out of step with the
 * snapshot files it names. */
#include "xdmf.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic.h"
#include "h5io.h"
#include "util.h"

#define SNAP_LAYOUT "cohesim-snapshot"
#define SNAP_VERSION 1

struct snap {
    char *name; /* relative to the index directory */
    double time;
    int64_t n;
    int frozen; /* has /grains/frozen */
};

struct xdmf {
    char *index; /* path of the .xmf file */
    char *dir;   /* its directory with a trailing '/', or "" */
    struct snap *v;
    size_t n, cap;
};

xdmf *xdmf_create(const char *index_path)
{
    xdmf *x = xcalloc(1, sizeof *x);
    x->index = xstrdup(index_path);
    const char *slash = strrchr(index_path, '/');
    x->dir = slash ? xasprintf("%.*s", (int)(slash - index_path + 1), index_path) : xstrdup("");
    return x;
}

void xdmf_destroy(xdmf *x)
{
    if (!x) return;
    for (size_t i = 0; i < x->n; i++)
        free(x->v[i].name);
    free(x->v);
    free(x->dir);
    free(x->index);
    free(x);
}

size_t xdmf_count(const xdmf *x)
{
    return x->n;
}

/* Where snapshot name lies on disk. */
static char *snap_path(const xdmf *x, const char *name)
{
    return name[0] == '/' ? xstrdup(name) : xasprintf("%s%s", x->dir, name);
}

/* Append s to buf (growing), XML-escaped when esc. */
struct text {
    char *p;
    size_t n, cap;
};

static void add(struct text *t, const char *s, int esc)
{
    for (; *s; s++) {
        const char *r = NULL;
        if (esc) switch (*s) {
            case '&':
                r = "&amp;";
                break;
            case '<':
                r = "&lt;";
                break;
            case '>':
                r = "&gt;";
                break;
            case '"':
                r = "&quot;";
                break;
            case '\'':
                r = "&apos;";
                break;
            default:
                break;
            }
        size_t k = r ? strlen(r) : 1;
        if (t->n + k + 1 > t->cap) {
            t->cap = t->cap ? 2 * t->cap + k : 4096;
            t->p = xrealloc(t->p, t->cap);
        }
        memcpy(t->p + t->n, r ? r : s, k);
        t->n += k;
        t->p[t->n] = '\0';
    }
}

__attribute__((format(printf, 2, 3))) static void addf(struct text *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *s = NULL;
    if (vasprintf(&s, fmt, ap) < 0) s = NULL;
    va_end(ap);
    if (s) add(t, s, 0);
    free(s);
}

/* One <DataItem> naming dataset path of snapshot file name. */
static void data_item(struct text *t, const char *name, const char *path, int64_t n, int cols,
                      const char *ntype, int prec)
{
    if (cols > 1)
        addf(t, "     <DataItem Dimensions=\"%lld %d\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">",
             (long long)n, cols, ntype, prec);
    else
        addf(t, "     <DataItem Dimensions=\"%lld\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">",
             (long long)n, ntype, prec);
    add(t, name, 1);
    add(t, ":", 0);
    add(t, path, 1);
    add(t, "</DataItem>\n", 0);
}

static void attribute(struct text *t, const char *aname, const char *type, const char *name, const char *path,
                      int64_t n, int cols, const char *ntype, int prec)
{
    addf(t, "    <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n", aname, type);
    data_item(t, name, path, n, cols, ntype, prec);
    add(t, "    </Attribute>\n", 0);
}

static int write_index(xdmf *x, char **cause)
{
    struct text t = {NULL, 0, 0};
    add(&t,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<!-- dem grain snapshots: open in ParaView; Glyph: Sphere, Scale Array radius, Scale Factor 2, All "
        "Points;\n"
        "     colour by velocity. Units: length d, time (d/g)^1/2, velocity (g d)^1/2. -->\n"
        "<Xdmf Version=\"2.0\">\n"
        " <Domain>\n"
        "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
        0);
    for (size_t i = 0; i < x->n; i++) {
        const struct snap *s = &x->v[i];
        addf(&t, "   <Grid Name=\"snapshot_%zu\" GridType=\"Uniform\">\n", i);
        addf(&t, "    <Time Value=\"%.17g\"/>\n", s->time);
        addf(&t,
             "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%lld\" NodesPerElement=\"1\"/>\n",
             (long long)s->n);
        add(&t, "    <Geometry GeometryType=\"XYZ\">\n", 0);
        data_item(&t, s->name, "/grains/position", s->n, 3, "Float", 8);
        add(&t, "    </Geometry>\n", 0);
        attribute(&t, "radius", "Scalar", s->name, "/grains/radius", s->n, 1, "Float", 8);
        attribute(&t, "velocity", "Vector", s->name, "/grains/velocity", s->n, 3, "Float", 8);
        attribute(&t, "id", "Scalar", s->name, "/grains/id", s->n, 1, "Int", 8);
        if (s->frozen) attribute(&t, "frozen", "Scalar", s->name, "/grains/frozen", s->n, 1, "UChar", 1);
        add(&t, "   </Grid>\n", 0);
    }
    add(&t, "  </Grid>\n </Domain>\n</Xdmf>\n", 0);
    char *why = NULL;
    int rc = atomic_write_file(x->index, t.p, t.n, &why);
    if (rc) *cause = xasprintf("%s: cannot write the XDMF index: %s", x->index, why);
    free(why);
    free(t.p);
    return rc;
}

static void push(xdmf *x, const char *name, double time, int64_t n, int frozen)
{
    for (size_t i = 0; i < x->n; i++)
        if (strcmp(x->v[i].name, name) == 0) { /* rewritten snapshot: update in place */
            x->v[i].time = time, x->v[i].n = n, x->v[i].frozen = frozen;
            return;
        }
    if (x->n == x->cap) {
        x->cap = x->cap ? 2 * x->cap : 64;
        x->v = xrealloc(x->v, x->cap * sizeof *x->v);
    }
    x->v[x->n++] = (struct snap){xstrdup(name), time, n, frozen};
}

int xdmf_snapshot(xdmf *x, const char *name, const struct xdmf_frame *fr, char **cause)
{
    char *path = snap_path(x, name);
    double *buf = NULL;
    h5io *f = NULL;
    int rc = -1;
    if (fr->n == 0) {
        *cause = xasprintf("%s: snapshot with no grains", path);
        goto fail;
    }
    if (!(f = h5io_create(path, SNAP_LAYOUT, SNAP_VERSION, cause))) goto fail;
    size_t n = fr->n;
    buf = xmalloc(3 * n * sizeof *buf);
    h5io_set_f64(f, "/", "time", fr->time);
    h5io_set_i64(f, "/", "step", fr->step);
    h5io_set_i64(f, "/", "n_grains", (int64_t)n);
    h5io_set_str(f, "/", "units", "length d, time (d/g)^1/2, velocity (g d)^1/2");
    for (size_t i = 0; i < n; i++)
        buf[3 * i] = fr->x[i], buf[3 * i + 1] = fr->y[i], buf[3 * i + 2] = fr->z[i];
    h5io_write_f64_2d(f, "/grains/position", n, 3, buf, "d", "grain centres: rows x, y, z");
    for (size_t i = 0; i < n; i++)
        buf[3 * i] = fr->vx[i], buf[3 * i + 1] = fr->vy[i], buf[3 * i + 2] = fr->vz[i];
    h5io_write_f64_2d(f, "/grains/velocity", n, 3, buf, "(g d)^1/2", "grain velocities: rows vx, vy, vz");
    h5io_write_f64(f, "/grains/radius", n, fr->radius, "d", "grain radius");
    h5io_write_i64(f, "/grains/id", n, fr->id, "-", "grain id");
    if (fr->frozen) h5io_write_u8(f, "/grains/frozen", n, fr->frozen, "-", "1 for base (frozen) grains");
    if (h5io_commit(f) != 0) {
        *cause = xstrdup(h5io_errmsg(f));
        goto fail;
    }
    push(x, name, fr->time, (int64_t)n, fr->frozen != NULL);
    rc = write_index(x, cause);
fail:
    h5io_close(f);
    free(buf);
    free(path);
    return rc;
}

int xdmf_add_existing(xdmf *x, const char *name, char **cause)
{
    char *path = snap_path(x, name);
    double time = 0;
    int64_t n = 0;
    int rc = -1;
    h5io *f = h5io_open(path, SNAP_LAYOUT, SNAP_VERSION, NULL, cause);
    if (!f) goto fail;
    if (h5io_verify(f) != 0 || h5io_get_f64(f, "/", "time", &time) != 0 ||
        h5io_get_i64(f, "/", "n_grains", &n) != 0) {
        *cause = xstrdup(h5io_errmsg(f));
        goto fail;
    }
    push(x, name, time, n, h5io_exists(f, "/grains/frozen"));
    rc = write_index(x, cause);
fail:
    h5io_close(f);
    free(path);
    return rc;
}

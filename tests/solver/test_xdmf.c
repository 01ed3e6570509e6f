/* test_xdmf.c: snapshot files and their XDMF index. The index is parsed by a small XML checker written
 * here (well-formedness: one root, balanced tags, quoted unique attributes, valid entities), then checked
 * as XDMF: a temporal collection of Polyvertex grids whose every "file.h5:/path" DataItem names a dataset
 * that exists with the stated dimensions, number type and precision; the data read back equals what was
 * written. The checker is shown to reject broken XML and dangling references. xmllint, when installed,
 * is asked too (skipped with a message otherwise). Scratch under $TMPDIR (or /tmp), removed at the end. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "h5io.h"
#include "harness.h"
#include "util.h"
#include "xdmf.h"

static char dir[256];

static char *tpath(const char *name)
{
    return xasprintf("%s/%s", dir, name);
}

static int has(const char *s, const char *sub)
{
    return s && strstr(s, sub) != NULL;
}

/* ---- a small XML reader: enough of XML 1.0 for well-formedness of what we write and what we must refuse
 * ---- */

struct node {
    char *name, *text;
    char **attr; /* name, value pairs */
    int nattr;
    struct node **kid;
    int nkid;
};

static void node_free(struct node *n)
{
    if (!n) return;
    for (int i = 0; i < 2 * n->nattr; i++)
        free(n->attr[i]);
    for (int i = 0; i < n->nkid; i++)
        node_free(n->kid[i]);
    free(n->attr), free(n->kid), free(n->name), free(n->text), free(n);
}

static const char *attr(const struct node *n, const char *name)
{
    for (int i = 0; i < n->nattr; i++)
        if (strcmp(n->attr[2 * i], name) == 0) return n->attr[2 * i + 1];
    return NULL;
}

struct xml {
    const char *p;
    char err[256];
};

static int xerr(struct xml *x, const char *what)
{
    if (!x->err[0]) snprintf(x->err, sizeof x->err, "%s at '%.20s'", what, x->p);
    return -1;
}

static int is_name(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || strchr("_:.-", c);
}

static void skip_ws(struct xml *x)
{
    while (*x->p == ' ' || *x->p == '\t' || *x->p == '\n' || *x->p == '\r')
        x->p++;
}

static char *read_name(struct xml *x)
{
    const char *s = x->p;
    if (!is_name(*s) || (*s >= '0' && *s <= '9') || *s == '-' || *s == '.') return NULL;
    while (is_name(*x->p))
        x->p++;
    return xasprintf("%.*s", (int)(x->p - s), s);
}

/* Decode character data up to stop (a quote or '<'), checking entities; NULL on error. */
static char *read_chars(struct xml *x, char stop)
{
    char *out = xmalloc(strlen(x->p) + 1);
    size_t n = 0;
    while (*x->p && *x->p != stop) {
        if (*x->p == '<' && stop != '<') {
            free(out);
            xerr(x, "'<' in an attribute value");
            return NULL;
        }
        if (*x->p == '&') {
            static const char *ent[][2] = {
                {"&amp;", "&"}, {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}};
            int k = 0;
            for (; k < 5; k++)
                if (strncmp(x->p, ent[k][0], strlen(ent[k][0])) == 0) break;
            if (k < 5) {
                out[n++] = ent[k][1][0];
                x->p += strlen(ent[k][0]);
                continue;
            }
            if (x->p[1] == '#' && strchr(x->p, ';')) { /* numeric reference: keep it opaque */
                const char *e = strchr(x->p, ';');
                x->p = e + 1;
                out[n++] = '?';
                continue;
            }
            free(out);
            xerr(x, "bad entity");
            return NULL;
        }
        out[n++] = *x->p++;
    }
    out[n] = '\0';
    return out;
}

/* Skip comments, processing instructions and a DOCTYPE (outside elements); -1 on an unterminated one. */
static int skip_misc(struct xml *x)
{
    for (;;) {
        skip_ws(x);
        const char *end = NULL;
        if (strncmp(x->p, "<!--", 4) == 0) {
            if (!(end = strstr(x->p + 4, "-->"))) return xerr(x, "unterminated comment");
            x->p = end + 3;
        } else if (strncmp(x->p, "<?", 2) == 0) {
            if (!(end = strstr(x->p, "?>"))) return xerr(x, "unterminated processing instruction");
            x->p = end + 2;
        } else if (strncmp(x->p, "<!DOCTYPE", 9) == 0) {
            if (!(end = strchr(x->p, '>'))) return xerr(x, "unterminated DOCTYPE");
            x->p = end + 1;
        } else {
            return 0;
        }
    }
}

static struct node *parse_element(struct xml *x, int depth)
{
    if (*x->p != '<' || depth > 64) {
        xerr(x, "expected an element");
        return NULL;
    }
    x->p++;
    struct node *n = xcalloc(1, sizeof *n);
    n->text = xstrdup("");
    if (!(n->name = read_name(x))) goto fail_name;
    for (;;) {
        const char *before = x->p;
        skip_ws(x);
        if (*x->p == '/' && x->p[1] == '>') {
            x->p += 2;
            return n;
        }
        if (*x->p == '>') {
            x->p++;
            break;
        }
        if (x->p == before) {
            xerr(x, "expected whitespace before an attribute");
            goto fail;
        }
        char *an = read_name(x);
        if (!an) goto fail_name;
        skip_ws(x);
        if (*x->p != '=') {
            free(an);
            xerr(x, "attribute without '='");
            goto fail;
        }
        x->p++;
        skip_ws(x);
        char q = *x->p;
        if (q != '"' && q != '\'') {
            free(an);
            xerr(x, "unquoted attribute value");
            goto fail;
        }
        x->p++;
        char *av = read_chars(x, q);
        if (!av || *x->p != q) {
            free(an), free(av);
            xerr(x, "unterminated attribute value");
            goto fail;
        }
        x->p++;
        if (attr(n, an)) {
            free(an), free(av);
            xerr(x, "duplicate attribute");
            goto fail;
        }
        n->attr = xrealloc(n->attr, (size_t)(2 * (n->nattr + 1)) * sizeof *n->attr);
        n->attr[2 * n->nattr] = an;
        n->attr[2 * n->nattr + 1] = av;
        n->nattr++;
    }
    for (;;) { /* content */
        char *t = read_chars(x, '<');
        if (!t) goto fail;
        char *all = xasprintf("%s%s", n->text, t);
        free(n->text), free(t);
        n->text = all;
        if (!*x->p) {
            xerr(x, "unexpected end of file inside an element");
            goto fail;
        }
        if (strncmp(x->p, "<!--", 4) == 0) {
            const char *end = strstr(x->p + 4, "-->");
            if (!end) {
                xerr(x, "unterminated comment");
                goto fail;
            }
            x->p = end + 3;
            continue;
        }
        if (x->p[1] == '/') {
            x->p += 2;
            char *cn = read_name(x);
            int same = cn && strcmp(cn, n->name) == 0;
            free(cn);
            skip_ws(x);
            if (!same || *x->p != '>') {
                xerr(x, "mismatched closing tag");
                goto fail;
            }
            x->p++;
            return n;
        }
        struct node *k = parse_element(x, depth + 1);
        if (!k) goto fail;
        n->kid = xrealloc(n->kid, (size_t)(n->nkid + 1) * sizeof *n->kid);
        n->kid[n->nkid++] = k;
    }
fail_name:
    xerr(x, "bad name");
fail:
    node_free(n);
    return NULL;
}

/* Parse a whole document: misc, one root element, misc, end. NULL with the reason in err. */
static struct node *xml_parse(const char *text, char *err, size_t nerr)
{
    struct xml x = {text, ""};
    struct node *root = NULL;
    if (skip_misc(&x) == 0 && (root = parse_element(&x, 0)) != NULL && skip_misc(&x) == 0 && *x.p) {
        xerr(&x, "content after the root element");
        node_free(root);
        root = NULL;
    }
    snprintf(err, nerr, "%s", x.err);
    return root;
}

static char *slurp(const char *p)
{
    FILE *f = fopen(p, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = xmalloc((size_t)n + 1);
    buf[fread(buf, 1, (size_t)n, f)] = '\0';
    fclose(f);
    return buf;
}

/* ---- XDMF checks ---- */

static const struct node *kid(const struct node *n, const char *name, int k)
{
    for (int i = 0; i < n->nkid; i++)
        if (strcmp(n->kid[i]->name, name) == 0 && k-- == 0) return n->kid[i];
    return NULL;
}

/* Check one HDF DataItem against the file it names (relative to xdir): dimensions, type, precision.
 * Returns 0, or -1 with the reason in err. */
static int check_item(const struct node *d, const char *xdir, char *err, size_t nerr)
{
    const char *fmt = attr(d, "Format"), *dims = attr(d, "Dimensions"), *nt = attr(d, "NumberType"),
               *prec = attr(d, "Precision");
    if (!fmt || strcmp(fmt, "HDF") != 0 || !dims || !nt || !prec) {
        snprintf(err, nerr, "DataItem without Format=HDF, Dimensions, NumberType, Precision");
        return -1;
    }
    char *text = xstrdup(d->text), *s = text;
    while (*s == ' ' || *s == '\n')
        s++;
    for (char *e = s + strlen(s); e > s && (e[-1] == ' ' || e[-1] == '\n'); e--)
        e[-1] = '\0';
    char *colon = strstr(s, ":/");
    int rc = -1;
    if (!colon) {
        snprintf(err, nerr, "DataItem '%s' is not file:/path", s);
        free(text);
        return -1;
    }
    *colon = '\0';
    char *file = s[0] == '/' ? xstrdup(s) : xasprintf("%s/%s", xdir, s), *cause = NULL;
    const char *path = colon + 1;
    h5io *f = h5io_open(file, NULL, 0, NULL, &cause);
    enum h5io_type t;
    int rank;
    size_t hd[H5IO_MAX_RANK];
    if (!f) {
        snprintf(err, nerr, "%s", cause);
        goto done;
    }
    if (h5io_shape(f, path, &t, &rank, hd) != 0) {
        snprintf(err, nerr, "%s", h5io_errmsg(f));
        goto done;
    }
    char shape[64] = "";
    for (int k = 0; k < rank; k++)
        snprintf(shape + strlen(shape), sizeof shape - strlen(shape), "%s%zu", k ? " " : "", hd[k]);
    const char *want_nt = t == H5IO_F64 ? "Float" : t == H5IO_I64 ? "Int" : t == H5IO_U64 ? "UInt" : "UChar";
    int want_prec = t == H5IO_U8 ? 1 : 8;
    if (strcmp(shape, dims) != 0) {
        snprintf(err, nerr, "%s:%s has dimensions '%s', the index says '%s'", file, path, shape, dims);
        goto done;
    }
    if (strcmp(nt, want_nt) != 0 || atoi(prec) != want_prec) {
        snprintf(err, nerr, "%s:%s is %s/%d, the index says %s/%s", file, path, want_nt, want_prec, nt, prec);
        goto done;
    }
    rc = 0;
done:
    h5io_close(f);
    free(cause);
    free(file);
    free(text);
    return rc;
}

/* The whole index: XML well-formed, XDMF structure, every DataItem resolvable. Fills times[] and
 * counts[] (up to max grids); returns the number of grids, or -1 with the reason in err. */
static int check_index(const char *xmf, const char *xdir, double *times, long *counts, int max, char *err,
                       size_t nerr)
{
    char *text = slurp(xmf);
    if (!text) {
        snprintf(err, nerr, "cannot read %s", xmf);
        return -1;
    }
    struct node *root = xml_parse(text, err, nerr);
    free(text);
    if (!root) return -1;
    int ng = -1;
    const struct node *dom = kid(root, "Domain", 0), *coll = dom ? kid(dom, "Grid", 0) : NULL;
    if (strcmp(root->name, "Xdmf") != 0 || !dom || !coll || !attr(coll, "GridType") ||
        strcmp(attr(coll, "GridType"), "Collection") != 0 || !attr(coll, "CollectionType") ||
        strcmp(attr(coll, "CollectionType"), "Temporal") != 0) {
        snprintf(err, nerr, "not Xdmf/Domain/Grid[Collection, Temporal]");
        goto done;
    }
    int g = 0;
    for (const struct node *grid; (grid = kid(coll, "Grid", g)) != NULL; g++) {
        const struct node *tm = kid(grid, "Time", 0), *topo = kid(grid, "Topology", 0),
                          *geo = kid(grid, "Geometry", 0);
        if (!tm || !attr(tm, "Value") || !topo || !attr(topo, "TopologyType") ||
            strcmp(attr(topo, "TopologyType"), "Polyvertex") != 0 || !attr(topo, "NumberOfElements") ||
            !geo || !attr(geo, "GeometryType") || strcmp(attr(geo, "GeometryType"), "XYZ") != 0 ||
            !kid(geo, "DataItem", 0)) {
            snprintf(err, nerr, "grid %d: missing Time, Polyvertex Topology or XYZ Geometry", g);
            goto done;
        }
        long n = atol(attr(topo, "NumberOfElements"));
        if (g < max) times[g] = strtod(attr(tm, "Value"), NULL), counts[g] = n;
        char want[64];
        snprintf(want, sizeof want, "%ld 3", n);
        if (strcmp(attr(kid(geo, "DataItem", 0), "Dimensions"), want) != 0) {
            snprintf(err, nerr, "grid %d: geometry is not %s", g, want);
            goto done;
        }
        if (check_item(kid(geo, "DataItem", 0), xdir, err, nerr) != 0) goto done;
        int nrad = 0, nvel = 0;
        for (int a = 0; a < grid->nkid; a++) {
            const struct node *at = grid->kid[a];
            if (strcmp(at->name, "Attribute") != 0) continue;
            const char *an = attr(at, "Name"), *ty = attr(at, "AttributeType"), *c = attr(at, "Center");
            const struct node *d = kid(at, "DataItem", 0);
            if (!an || !ty || !c || strcmp(c, "Node") != 0 || !d) {
                snprintf(err, nerr, "grid %d: attribute without Name, AttributeType, Center=Node or DataItem",
                         g);
                goto done;
            }
            snprintf(want, sizeof want, strcmp(ty, "Vector") == 0 ? "%ld 3" : "%ld", n);
            if (strcmp(attr(d, "Dimensions"), want) != 0) {
                snprintf(err, nerr, "grid %d: attribute %s is not %s", g, an, want);
                goto done;
            }
            if (check_item(d, xdir, err, nerr) != 0) goto done;
            nrad += strcmp(an, "radius") == 0 && strcmp(ty, "Scalar") == 0;
            nvel += strcmp(an, "velocity") == 0 && strcmp(ty, "Vector") == 0;
        }
        if (nrad != 1 || nvel != 1) {
            snprintf(err, nerr, "grid %d: needs one Scalar radius and one Vector velocity", g);
            goto done;
        }
    }
    ng = g;
done:
    node_free(root);
    return ng;
}

/* ---- tests ---- */

#define N 50

struct grains {
    double x[N], y[N], z[N], vx[N], vy[N], vz[N], r[N];
    int64_t id[N];
    uint8_t frozen[N];
};

static struct xdmf_frame frame_of(struct grains *g, size_t n, double t, int with_frozen)
{
    struct xdmf_frame f = {t,     (int64_t)(t * 100),
                           n,     g->x,
                           g->y,  g->z,
                           g->vx, g->vy,
                           g->vz, g->r,
                           g->id, with_frozen ? g->frozen : NULL};
    return f;
}

static void fill(struct grains *g, double t)
{
    for (int i = 0; i < N; i++) {
        g->x[i] = i + t, g->y[i] = 2 * i, g->z[i] = -i * 0.5;
        g->vx[i] = t, g->vy[i] = -t * i, g->vz[i] = 1e-3 * i;
        g->r[i] = 0.4 + 0.004 * i, g->id[i] = 1000 + i, g->frozen[i] = i < 10;
    }
}

static void test_index(void)
{
    char *xmf = tpath("snapshots.xmf"), *sub = tpath("snap"), *cause = NULL, err[512] = "";
    mkdir(sub, 0755);
    xdmf *x = xdmf_create(xmf);
    struct grains g;
    const char *names[4] = {"snap/000000.h5", "snap/000001.h5", "snap/a&b <1>.h5", "snap/000003.h5"};
    size_t counts[4] = {N, N, 30, N};
    for (int k = 0; k < 4; k++) {
        fill(&g, 0.5 * k);
        struct xdmf_frame f = frame_of(&g, counts[k], 0.5 * k, k != 1);
        CHECK(xdmf_snapshot(x, names[k], &f, &cause) == 0, "snapshot %d: %s", k, cause ? cause : "");
        free(cause);
        cause = NULL;
    }
    CHECK(xdmf_count(x) == 4, "4 snapshots listed");
    double times[8];
    long cnt[8];
    int ng = check_index(xmf, dir, times, cnt, 8, err, sizeof err);
    CHECK(ng == 4, "index valid XML and XDMF, every dataset present with the stated shape and type: %s", err);
    CHECK(ng == 4 && times[0] == 0 && times[3] == 1.5 && cnt[2] == 30 && cnt[3] == N,
          "times and sizes listed");
    char *text = slurp(xmf);
    CHECK(has(text, "snap/a&amp;b &lt;1&gt;.h5:/grains/position"), "file names XML-escaped");
    CHECK(has(text, "Name=\"frozen\"") && has(text, "NumberType=\"UChar\" Precision=\"1\""), "frozen listed");
    free(text);

    /* the data behind the index is what was written */
    char *snap3 = tpath("snap/000003.h5");
    h5io *f = h5io_open(snap3, "cohesim-snapshot", 1, NULL, &cause);
    double *pos = NULL, *vel = NULL, *rad = NULL, t = -1;
    int64_t *id = NULL, n = 0;
    size_t d[2] = {N, 3};
    fill(&g, 1.5);
    int ok = f && h5io_read(f, "/grains/position", H5IO_F64, 2, d, (void **)&pos) == 0 &&
             h5io_read(f, "/grains/velocity", H5IO_F64, 2, d, (void **)&vel) == 0 &&
             h5io_read_f64(f, "/grains/radius", N, &rad, NULL) == 0 &&
             h5io_read_i64(f, "/grains/id", N, &id, NULL) == 0 && h5io_get_f64(f, "/", "time", &t) == 0 &&
             h5io_get_i64(f, "/", "n_grains", &n) == 0 && t == 1.5 && n == N;
    for (int i = 0; ok && i < N; i++)
        ok = pos[3 * i] == g.x[i] && pos[3 * i + 1] == g.y[i] && pos[3 * i + 2] == g.z[i] &&
             vel[3 * i] == g.vx[i] && vel[3 * i + 1] == g.vy[i] && vel[3 * i + 2] == g.vz[i] &&
             rad[i] == g.r[i] && id[i] == g.id[i];
    CHECK(ok, "snapshot data equals the frame (positions and velocities interleaved as rows)");
    free(pos), free(vel), free(rad), free(id), free(snap3), free(cause);
    cause = NULL;
    h5io_close(f);

    /* xmllint, when installed, must agree that the index is well-formed */
    if (system("command -v xmllint >/dev/null 2>&1") == 0) {
        char *cmd = xasprintf("xmllint --noout '%s'", xmf);
        CHECK(system(cmd) == 0, "xmllint --noout accepts the index");
        free(cmd);
    } else {
        printf("skip xmllint not installed: only the built-in XML checker was used\n");
    }

    /* a restart: a new handle lists the earlier snapshots, then adds one */
    xdmf_destroy(x);
    x = xdmf_create(xmf);
    for (int k = 0; k < 4; k++) {
        CHECK(xdmf_add_existing(x, names[k], &cause) == 0, "add existing %d: %s", k, cause ? cause : "");
        free(cause);
        cause = NULL;
    }
    fill(&g, 2.0);
    struct xdmf_frame f4 = frame_of(&g, N, 2.0, 1);
    CHECK(xdmf_snapshot(x, "snap/000004.h5", &f4, &cause) == 0, "snapshot after restart");
    ng = check_index(xmf, dir, times, cnt, 8, err, sizeof err);
    CHECK(ng == 5 && times[2] == 1.0 && times[4] == 2.0 && cnt[2] == 30, "index after restart lists 5: %s",
          err);
    CHECK(xdmf_add_existing(x, "snap/missing.h5", &cause) == -1 && has(cause, "snap/missing.h5") &&
              has(cause, "No such file"),
          "missing snapshot refused: '%s'", cause);
    free(cause);
    cause = NULL;
    struct xdmf_frame empty = frame_of(&g, 0, 3.0, 0);
    CHECK(xdmf_snapshot(x, "snap/empty.h5", &empty, &cause) == -1 && has(cause, "no grains"),
          "empty frame refused");
    free(cause);
    cause = NULL;
    CHECK(xdmf_snapshot(x, "nodir/000005.h5", &f4, &cause) == -1 && has(cause, "nodir/000005.h5"),
          "unwritable snapshot reported: '%s'", cause);
    free(cause);
    cause = NULL;
    xdmf_destroy(x);

    /* the checker itself can fail: a dangling reference, a wrong shape, broken XML */
    char *bad = tpath("bad.xmf");
    text = slurp(xmf);
    char *edit = xstrdup(text);
    char *at = strstr(edit, "/grains/radius");
    memcpy(at, "/grains/radiux", 14);
    FILE *o = fopen(bad, "w");
    fputs(edit, o);
    fclose(o);
    CHECK(check_index(bad, dir, times, cnt, 8, err, sizeof err) == -1 &&
              has(err, "/grains/radiux: not found"),
          "checker finds a dangling dataset: %s", err);
    free(edit);
    edit = xstrdup(text);
    at = strstr(edit, "Dimensions=\"50\"");
    memcpy(at, "Dimensions=\"51\"", 15);
    o = fopen(bad, "w");
    fputs(edit, o);
    fclose(o);
    CHECK(check_index(bad, dir, times, cnt, 8, err, sizeof err) == -1 && has(err, "is not 50"),
          "checker finds a wrong size: %s", err);
    free(edit);
    const char *broken[] = {"<Xdmf><Domain></Xdmf>", "<Xdmf a=\"1\" a=\"2\"/>", "<Xdmf a=1/>",
                            "<Xdmf>&bogus;</Xdmf>",  "<Xdmf/><Xdmf/>",          "<Xdmf a=\"<\"/>",
                            "<!-- open <Xdmf/>"};
    for (size_t i = 0; i < sizeof broken / sizeof broken[0]; i++) {
        struct node *doc = xml_parse(broken[i], err, sizeof err);
        CHECK(doc == NULL && err[0], "checker rejects '%s' (%s)", broken[i], err);
        node_free(doc);
    }
    free(text);
    free(bad);
    free(sub);
    free(xmf);
}

/* test_xdmf [--keep DIR]: with --keep the files are written into DIR (which must exist) and left there, for
 * tests/solver/test_h5xdmf_paraview.sh to open with ParaView. */
int main(int argc, char **argv)
{
    int keep = argc == 3 && strcmp(argv[1], "--keep") == 0;
    if (keep) {
        snprintf(dir, sizeof dir, "%s", argv[2]);
    } else {
        const char *t = getenv("TMPDIR");
        snprintf(dir, sizeof dir, "%s/cohesim-xdmf-XXXXXX", t && t[0] ? t : "/tmp");
        if (!mkdtemp(dir)) {
            perror("mkdtemp");
            return 1;
        }
    }
    test_index();
    char *cmd = xasprintf("rm -rf '%s'", dir);
    if (!keep && system(cmd) != 0) printf("could not remove %s\n", dir);
    free(cmd);
    return test_report();
}

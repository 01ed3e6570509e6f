/* plot.c: see plot.h. The script is written whole (temp, rename) before gnuplot runs, so a failed render
 * leaves a script that reproduces the failure. Numbers are printed with %.10g (C locale, as sweep never
 * calls setlocale); gnuplot reads NaN as a missing point. */
#include "plot.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "proc.h"
#include "xalloc.h"

struct series {
    int style;
    char *title;
    char *expr;   /* a function when not NULL */
    double xr[2]; /* its sampling range, NaN: the axis */
    double *x, *y, *t;
    size_t n;
};

struct plot {
    char *title, *xlabel, *ylabel, *cblabel, *key;
    int logx, logy;
    double xr[2], yr[2], cbr[2];
    struct series *s;
    size_t ns;
};

struct plot *plot_create(const char *title, const char *xlabel, const char *ylabel)
{
    struct plot *p = xcalloc(1, sizeof *p);
    p->title = xstrdup(title ? title : "");
    p->xlabel = xstrdup(xlabel ? xlabel : "");
    p->ylabel = xstrdup(ylabel ? ylabel : "");
    p->xr[0] = p->xr[1] = p->yr[0] = p->yr[1] = p->cbr[0] = p->cbr[1] = NAN;
    p->key = xstrdup("outside right top");
    return p;
}

void plot_destroy(struct plot *p)
{
    if (!p) return;
    for (size_t i = 0; i < p->ns; i++) {
        free(p->s[i].title);
        free(p->s[i].expr);
        free(p->s[i].x);
        free(p->s[i].y);
        free(p->s[i].t);
    }
    free(p->s);
    free(p->title);
    free(p->xlabel);
    free(p->ylabel);
    free(p->cblabel);
    free(p->key);
    free(p);
}

void plot_set_log(struct plot *p, int logx, int logy)
{
    p->logx = logx;
    p->logy = logy;
}

void plot_set_range(struct plot *p, double xmin, double xmax, double ymin, double ymax)
{
    p->xr[0] = xmin;
    p->xr[1] = xmax;
    p->yr[0] = ymin;
    p->yr[1] = ymax;
}

void plot_set_cbrange(struct plot *p, double lo, double hi)
{
    p->cbr[0] = lo;
    p->cbr[1] = hi;
}

void plot_set_key(struct plot *p, const char *spec)
{
    free(p->key);
    p->key = xstrdup(spec ? spec : "outside right top");
}

char *plot_literal(const char *s)
{
    struct sbuf b = {0};
    for (; s && *s; s++) {
        if (strchr("_^{}@&~\\", *s)) sbuf_addc(&b, '\\');
        sbuf_addc(&b, *s);
    }
    return b.len ? sbuf_take(&b) : xstrdup("");
}

void plot_set_cblabel(struct plot *p, const char *label)
{
    free(p->cblabel);
    p->cblabel = label ? xstrdup(label) : NULL;
}

static struct series *new_series(struct plot *p, int style, const char *title)
{
    p->s = xreallocarray(p->s, p->ns + 1, sizeof *p->s);
    struct series *s = &p->s[p->ns++];
    memset(s, 0, sizeof *s);
    s->xr[0] = s->xr[1] = NAN;
    s->style = style;
    s->title = xstrdup(title ? title : "");
    return s;
}

static double *copy(const double *v, size_t n)
{
    if (!v) return NULL;
    double *c = xcalloc(n ? n : 1, sizeof *c);
    memcpy(c, v, n * sizeof *c);
    return c;
}

void plot_add(struct plot *p, int style, const char *title, const double *x, const double *y,
              const double *third, size_t n)
{
    struct series *s = new_series(p, style, title);
    s->x = copy(x, n);
    s->y = copy(y, n);
    s->t = copy(third, n);
    s->n = n;
}

void plot_add_function(struct plot *p, const char *title, const char *expr)
{
    struct series *s = new_series(p, PLOT_LINES, title);
    s->expr = xstrdup(expr);
}

void plot_add_function_range(struct plot *p, const char *title, const char *expr, double xlo, double xhi)
{
    struct series *s = new_series(p, PLOT_LINES, title);
    s->expr = xstrdup(expr);
    if (isfinite(xlo) && isfinite(xhi) && xhi > xlo && (!p->logx || xlo > 0)) {
        s->xr[0] = xlo;
        s->xr[1] = xhi;
    }
}

/* a gnuplot double-quoted string */
static void add_quoted(struct sbuf *b, const char *s)
{
    sbuf_addc(b, '"');
    for (; *s; s++) {
        if (*s == '"' || *s == '\\') sbuf_addc(b, '\\');
        if (*s == '\n') {
            sbuf_add(b, "\\n");
            continue;
        }
        sbuf_addc(b, *s);
    }
    sbuf_addc(b, '"');
}

static void add_num(struct sbuf *b, double v)
{
    if (isfinite(v))
        sbuf_addf(b, "%.10g", v);
    else
        sbuf_add(b, "NaN");
}

/* a point is drawn when x and y are finite and positive on log axes (the third value may be NaN) */
static int drawable(const struct plot *p, const struct series *s, size_t i)
{
    double x = s->x[i], y = s->y[i];
    if (!isfinite(x) || !isfinite(y)) return 0;
    if (p->logx && x <= 0) return 0;
    if (p->logy && y <= 0 && s->style != PLOT_IMAGE) return 0;
    return 1;
}

static size_t count_drawable(const struct plot *p, const struct series *s)
{
    size_t k = 0;
    if (s->expr) return 1;
    for (size_t i = 0; i < s->n; i++)
        k += drawable(p, s, i);
    return k;
}

static char *build_script(const struct plot *p, const char *png, size_t *ndrawn)
{
    struct sbuf b = {0};
    sbuf_add(&b, "# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it\n");
    sbuf_add(&b, "if (strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0) {\n"
                 "  set terminal pngcairo size 1000,700 enhanced font \"Sans,11\"\n"
                 "} else {\n"
                 "  set terminal png size 1000,700 enhanced\n"
                 "}\n");
    sbuf_add(&b, "set output ");
    add_quoted(&b, png);
    sbuf_add(&b, "\nset title ");
    add_quoted(&b, p->title);
    sbuf_add(&b, "\nset xlabel ");
    add_quoted(&b, p->xlabel);
    sbuf_add(&b, "\nset ylabel ");
    add_quoted(&b, p->ylabel);
    sbuf_addf(&b, "\nset grid\nset key %s spacing 1.1 font \",9\"\n", p->key);
    if (p->logx) sbuf_add(&b, "set logscale x\n");
    if (p->logy) sbuf_add(&b, "set logscale y\n");
    if (p->cblabel) {
        sbuf_add(&b, "set cblabel ");
        add_quoted(&b, p->cblabel);
        sbuf_addc(&b, '\n');
    }
    for (int ax = 0; ax < 3; ax++) {
        const double *r = ax == 2 ? p->cbr : ax ? p->yr : p->xr;
        if (isnan(r[0]) && isnan(r[1])) continue;
        sbuf_addf(&b, "set %srange [", ax == 2 ? "cb" : ax ? "y" : "x");
        if (!isnan(r[0])) add_num(&b, r[0]);
        sbuf_addc(&b, ':');
        if (!isnan(r[1])) add_num(&b, r[1]);
        sbuf_add(&b, "]\n");
    }
    /* data blocks */
    for (size_t k = 0; k < p->ns; k++) {
        const struct series *s = &p->s[k];
        if (s->expr || !count_drawable(p, s)) continue;
        sbuf_addf(&b, "$d%zu << EOD\n", k);
        for (size_t i = 0; i < s->n; i++) {
            if (!drawable(p, s, i)) continue;
            /* an image is a grid: a blank line whenever x changes (the rows of constant x) */
            if (s->style == PLOT_IMAGE && i > 0 && s->x[i] != s->x[i - 1]) sbuf_addc(&b, '\n');
            add_num(&b, s->x[i]);
            sbuf_addc(&b, ' ');
            add_num(&b, s->y[i]);
            if (s->t) {
                sbuf_addc(&b, ' ');
                add_num(&b, s->t[i]);
            }
            sbuf_addc(&b, '\n');
        }
        sbuf_add(&b, "EOD\n");
    }
    size_t drawn = 0;
    int pt = 0;
    for (size_t k = 0; k < p->ns; k++) {
        const struct series *s = &p->s[k];
        if (!count_drawable(p, s)) continue;
        sbuf_add(&b, drawn ? ", \\\n     " : "plot ");
        if (s->expr) {
            if (isfinite(s->xr[0])) { /* "sample" only on the first element (else a range is plot-wide) */
                sbuf_add(&b, drawn ? "[x=" : "sample [x=");
                add_num(&b, s->xr[0]);
                sbuf_addc(&b, ':');
                add_num(&b, s->xr[1]);
                sbuf_add(&b, "] ");
            }
            sbuf_addf(&b, "%s with lines dt 2 lw 2", s->expr);
        } else {
            sbuf_addf(&b, "$d%zu using ", k);
            switch (s->style) {
            case PLOT_LINES:
                sbuf_add(&b, "1:2 with lines lw 2");
                break;
            case PLOT_LINESPOINTS:
                sbuf_addf(&b, "1:2 with linespoints lw 1.5 pt %d", 1 + pt++ % 13);
                break;
            case PLOT_YERRORBARS:
                sbuf_addf(&b, "1:2:3 with yerrorlines pt %d", 1 + pt++ % 13);
                break;
            case PLOT_IMAGE:
                sbuf_add(&b, "1:2:3 with image");
                break;
            default:
                sbuf_addf(&b, "1:2 with points pt %d ps 1.2", 1 + pt++ % 13);
            }
        }
        sbuf_add(&b, " title ");
        add_quoted(&b, s->title);
        sbuf_add(&b, " noenhanced");
        drawn++;
    }
    sbuf_addc(&b, '\n');
    *ndrawn = drawn;
    return sbuf_take(&b);
}

/* gnuplot: $GNUPLOT, else the first executable "gnuplot" on $PATH (fresh string), NULL when none */
static char *find_gnuplot(void)
{
    const char *e = getenv("GNUPLOT");
    if (e && *e) return access(e, X_OK) == 0 ? xstrdup(e) : NULL;
    const char *path = getenv("PATH");
    if (!path || !*path) path = "/usr/local/bin:/usr/bin:/bin";
    char *copy_ = xstrdup(path), *save = NULL, *found = NULL;
    for (char *d = strtok_r(copy_, ":", &save); d && !found; d = strtok_r(NULL, ":", &save)) {
        char *c = path_join(*d ? d : ".", "gnuplot");
        struct stat st;
        if (stat(c, &st) == 0 && S_ISREG(st.st_mode) && access(c, X_OK) == 0)
            found = c;
        else
            free(c);
    }
    free(copy_);
    return found;
}

int plot_available(char **why)
{
    char *gp = find_gnuplot();
    if (!gp) return set_cause(why, "gnuplot not found (on PATH or $GNUPLOT)"), 0;
    char *argv[] = {gp, "--version", NULL};
    char *out = NULL, *err = NULL;
    int status = 0, ok = 0;
    if (proc_capture(argv, 30, &out, &err, &status, why) == 0) {
        ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        if (!ok) {
            char *st = proc_status_text(status);
            set_cause(why, "%s --version: %s", gp, st);
            free(st);
        }
    }
    free(out);
    free(err);
    free(gp);
    return ok;
}

/* The script names its PNG by base name and gnuplot runs with `cd` to the script's directory first, so the
 * script redraws its figure from wherever it is run: `cd DIR; gnuplot NAME.gp`. */
int plot_render(struct plot *p, const char *png_path, char **cause)
{
    size_t drawn = 0;
    char *dir = path_dirname(png_path), real[4096], *gp = NULL, *out = NULL, *err = NULL, *cd = NULL;
    const char *base = strrchr(png_path, '/') ? strrchr(png_path, '/') + 1 : png_path;
    char *script = build_script(p, base, &drawn), *gpfile = NULL;
    int rc = -1;
    if (!realpath(dir, real)) {
        set_cause(cause, "cannot write plots in %s: %s", dir, strerror(errno));
        goto done;
    }
    /* NAME.png -> NAME.gp */
    size_t len = strlen(base);
    if (len > 4 && !strcmp(base + len - 4, ".png"))
        gpfile = xasprintf("%s/%.*s.gp", real, (int)(len - 4), base);
    else
        gpfile = xasprintf("%s/%s.gp", real, base);
    if (drawn == 0) {
        rc = 1;
        goto done;
    }
    if (write_file_atomic(gpfile, script, strlen(script)) != 0) {
        set_cause(cause, "cannot write %s: %s", gpfile, strerror(errno));
        goto done;
    }
    gp = find_gnuplot();
    if (!gp) {
        set_cause(cause, "gnuplot not found (on PATH or $GNUPLOT); %s is written", gpfile);
        goto done;
    }
    unlink(png_path);
    struct sbuf c = {0};
    sbuf_add(&c, "cd ");
    add_quoted(&c, real);
    cd = sbuf_take(&c);
    char *argv[] = {gp, "-e", cd, gpfile, NULL};
    int status = 0;
    if (proc_capture(argv, 120, &out, &err, &status, cause) != 0) goto done;
    struct stat st;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || stat(png_path, &st) != 0 || st.st_size == 0) {
        char *s = proc_status_text(status);
        set_cause(cause, "gnuplot %s: %s, %s: %s", gpfile, s,
                  access(png_path, F_OK) ? "no PNG" : "PNG written", err && *err ? err : "(no message)");
        free(s);
        goto done;
    }
    rc = 0;
done:
    free(script);
    free(gpfile);
    free(gp);
    free(out);
    free(err);
    free(cd);
    free(dir);
    return rc;
}

/* neigh.c: cell binning and the Verlet list with history transfer; see neigh.h. */
#include "neigh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

void neigh_init(struct neigh *nb, int nm_cap, int n_cap, double skin)
{
    memset(nb, 0, sizeof *nb);
    nb->nm = nm_cap;
    nb->skin = skin;
    nb->start = xcalloc((size_t)nm_cap + 1, sizeof *nb->start);
    nb->old_start = xcalloc((size_t)nm_cap + 1, sizeof *nb->old_start);
    nb->x0 = xcalloc((size_t)n_cap, sizeof(double));
    nb->y0 = xcalloc((size_t)n_cap, sizeof(double));
    nb->z0 = xcalloc((size_t)n_cap, sizeof(double));
    nb->cell_of = xcalloc((size_t)n_cap, sizeof(int));
    nb->cell_list = xcalloc((size_t)n_cap, sizeof(int));
    nb->cell_xr = xcalloc((size_t)n_cap * 4, sizeof(double));
}

void neigh_free(struct neigh *nb)
{
    if (!nb) return;
    free(nb->entry);
    free(nb->hist);
    free(nb->start);
    free(nb->old_entry);
    free(nb->old_hist);
    free(nb->old_start);
    free(nb->x0);
    free(nb->y0);
    free(nb->z0);
    free(nb->cell_of);
    free(nb->cell_start);
    free(nb->cell_list);
    free(nb->cell_xr);
    free(nb->live);
    free(nb->row);
    memset(nb, 0, sizeof *nb);
}

/* Grid geometry along one axis: ncell cells of width w starting at origin o. */
struct axis {
    int nc, periodic;
    double o, w;
};

static int axis_setup(struct axis *a, int periodic, double L, double lo, double hi, double cs, int max_cells,
                      const char *name, char **cause)
{
    a->periodic = periodic;
    if (periodic) {
        a->nc = (int)floor(L / cs);
        if (a->nc < 3) {
            *cause = xasprintf("periodic box length L%s = %g is too small: it must hold at least 3 cells of "
                               "2 R_max + skin = %g d (L%s >= %g)",
                               name, L, cs, name, 3 * cs);
            return -1;
        }
        a->o = 0;
        a->w = L / a->nc;
    } else {
        double span = hi - lo;
        a->w = cs;
        if (span / cs + 1 > max_cells) a->w = span / (max_cells - 1); /* a few far grains: coarser cells */
        a->nc = (int)floor(span / a->w) + 1;
        a->o = lo;
    }
    return 0;
}

static inline int axis_cell(const struct axis *a, double v)
{
    int c = (int)floor((v - a->o) / a->w);
    return c < 0 ? 0 : (c >= a->nc ? a->nc - 1 : c);
}

static void bounds(const double *v, int n, double *lo, double *hi)
{
    double a = INFINITY, b = -INFINITY;
    for (int i = 0; i < n; i++) {
        if (v[i] < a) a = v[i];
        if (v[i] > b) b = v[i];
    }
    *lo = a;
    *hi = b;
}

/* A growable (entry, hist) array pair: the list itself, or one thread's part of it during a build. */
struct entries {
    uint32_t *e;
    struct contact_hist *h;
    int64_t cap;
};

static void ensure_entries(struct entries *a, int64_t need)
{
    if (need <= a->cap) return;
    int64_t cap = a->cap ? a->cap : 1024;
    while (cap < need) cap *= 2;
    a->e = xrealloc(a->e, (size_t)cap * sizeof *a->e);
    a->h = xrealloc(a->h, (size_t)cap * sizeof *a->h);
    a->cap = cap;
}

/* The cell grid of one build. */
struct grid {
    struct axis ax, ay, az;
    int ncx, ncy, ncz;
};

/* Insertion sort of one grain's entries by j, carrying nothing else (history is attached afterwards). */
static void sort_by_j(uint32_t *e, int64_t n)
{
    for (int64_t a = 1; a < n; a++) {
        uint32_t v = e[a];
        uint32_t key = v & NEIGH_J_MASK;
        int64_t b = a - 1;
        while (b >= 0 && (e[b] & NEIGH_J_MASK) > key) {
            e[b + 1] = e[b];
            b--;
        }
        e[b + 1] = v;
    }
}

/* Cell c (possibly one beyond either end) of an axis: wrapped through a periodic axis, with *shift the
 * image crossed (-1, 0, 1); -1 when it is off an open axis. */
static inline int neighbour_cell(const struct axis *a, int c, int *shift)
{
    *shift = 0;
    if (c >= 0 && c < a->nc) return c;
    if (!a->periodic) return -1;
    *shift = c < 0 ? -1 : 1;
    return c < 0 ? c + a->nc : c - a->nc;
}

/* The half list of grain i (its j > i within R_i + R_j + skin, sorted by j, with the history carried over
 * from the old list) appended to a at ne; returns the new end. start_i receives ne. */
static int64_t build_row(const struct neigh *nb, const struct neigh_input *in, const struct grid *g, int have_old,
                         int i, struct entries *a, int64_t ne, int64_t *start_i)
{
    const int ncx = g->ncx, ncy = g->ncy, ncz = g->ncz;
    const int *restrict cell_list = nb->cell_list, *restrict cell_start = nb->cell_start;
    const double *restrict cxr = nb->cell_xr;
    *start_i = ne;
    const double xi = in->x[i], yi = in->y[i], zi = in->z[i], ri = in->r[i] + nb->skin;
    const int ci = nb->cell_of[i];
    const int cx = ci % ncx, cy = (ci / ncx) % ncy, cz = ci / (ncx * ncy);
    for (int dz = -1; dz <= 1; dz++) {
        int zz = cz + dz;
        if (zz < 0 || zz >= ncz) continue;
        for (int dy = -1; dy <= 1; dy++) {
            int sy;
            const int yy = neighbour_cell(&g->ay, cy + dy, &sy);
            if (yy < 0) continue;
            for (int dx = -1; dx <= 1; dx++) {
                int sx;
                const int xx = neighbour_cell(&g->ax, cx + dx, &sx);
                if (xx < 0) continue;
                const int c = (zz * ncy + yy) * ncx + xx;
                /* a cell lists its grains in increasing index: only its grains j > i, from q0 on */
                const int qend = cell_start[c + 1];
                if (qend == cell_start[c] || cell_list[qend - 1] <= i) continue;
                int q0 = cell_start[c];
                while (cell_list[q0] <= i) q0++;
                ensure_entries(a, ne + (qend - q0));
                const uint32_t img = (uint32_t)((sx + 1) * 3 + (sy + 1)) << NEIGH_IMG_SHIFT;
                const double oxv = sx * in->Lx, oyv = sy * in->Ly;
                uint32_t *restrict e = a->e;
                for (int q = q0; q < qend; q++) { /* branch-free: the entry is written, kept when close */
                    const double *p = cxr + 4 * q;
                    const double ddx = xi - p[0] - oxv, ddy = yi - p[1] - oyv, ddz = zi - p[2];
                    const double cut = ri + p[3];
                    e[ne] = (uint32_t)cell_list[q] | img;
                    ne += ddx * ddx + ddy * ddy + ddz * ddz < cut * cut;
                }
            }
        }
    }
    sort_by_j(a->e + *start_i, ne - *start_i);
    /* History: merge with the old sorted list of i. */
    int64_t k = *start_i, b = have_old ? nb->old_start[i] : 0, bend = have_old ? nb->old_start[i + 1] : 0;
    for (; k < ne; k++) {
        uint32_t j = a->e[k] & NEIGH_J_MASK;
        while (b < bend && (nb->old_entry[b] & NEIGH_J_MASK) < j) b++;
        if (b < bend && (nb->old_entry[b] & NEIGH_J_MASK) == j) a->h[k] = nb->old_hist[b];
        else a->h[k] = (struct contact_hist){0, 0, 0};
    }
    return ne;
}

/* live[] and row[] sized for nentries */
static void derive_alloc(struct neigh *nb)
{
    if (nb->derived_cap < nb->nentries || !nb->live) {
        nb->derived_cap = nb->nentries > nb->derived_cap * 2 ? nb->nentries : nb->derived_cap * 2 + 1;
        free(nb->live);
        free(nb->row);
        nb->live = xmalloc((size_t)nb->derived_cap * sizeof *nb->live);
        nb->row = xmalloc((size_t)nb->derived_cap * sizeof *nb->row);
    }
}

/* live[] and row[] of rows i0 <= i < i1, whose entries end at kend (start[i1] when it is set) */
static void derive_rows(struct neigh *nb, int i0, int i1, int64_t kend)
{
    for (int64_t k = i0 < i1 ? nb->start[i0] : kend; k < kend; k++) {
        const struct contact_hist *h = &nb->hist[k];
        nb->live[k] = h->sx != 0 || h->sy != 0 || h->sz != 0;
    }
    for (int i = i0; i < i1; i++) {
        const int64_t e = i + 1 < i1 ? nb->start[i + 1] : kend;
        for (int64_t k = nb->start[i]; k < e; k++) nb->row[k] = i;
    }
}

/* Row shares share[0] = 0 <= ... <= share[nt] = nm of the threaded build (util.h, equal_shares): equal
 * shares of the previous list's entries plus one per row (old_start, permuted with the grains:
 * neigh_permute), or of the rows for a first build. */
static void build_shares(const struct neigh *nb, int have_old, int nm, int nt, int *share)
{
    double *cum = xmalloc(((size_t)nm + 1) * sizeof *cum);
    for (int i = 0; i <= nm; i++) cum[i] = have_old ? (double)(nb->old_start[i] - nb->old_start[0]) + i : i;
    equal_shares(cum, nm, nt, share);
    free(cum);
}

int neigh_build(struct neigh *nb, const struct neigh_input *in, char **cause)
{
    const int n = in->n, nm = in->nm;
    double rmax = 0;
    for (int i = 0; i < n; i++)
        if (in->r[i] > rmax) rmax = in->r[i];
    const double cs = 2 * rmax + nb->skin;
    double xlo, xhi, ylo, yhi, zlo, zhi;
    bounds(in->x, n, &xlo, &xhi);
    bounds(in->y, n, &ylo, &yhi);
    bounds(in->z, n, &zlo, &zhi);
    struct axis ax, ay, az;
    int maxc = 4 * n + 64;
    if (axis_setup(&ax, in->periodic, in->Lx, xlo, xhi, cs, maxc, "x", cause) ||
        axis_setup(&ay, in->periodic, in->Ly, ylo, yhi, cs, maxc, "y", cause))
        return -1;
    int maxz = (int)(maxc / ((double)ax.nc * ay.nc)) + 2;
    axis_setup(&az, 0, 0, zlo, zhi, cs, maxz, "z", cause);
    const int ncx = ax.nc, ncy = ay.nc, ncz = az.nc, ncells = ncx * ncy * ncz;

    /* Counting sort of all grains into cells (stable: increasing index within a cell). */
    if (ncells + 1 > nb->ncells_cap) {
        nb->ncells_cap = ncells + 1;
        nb->cell_start = xrealloc(nb->cell_start, (size_t)nb->ncells_cap * sizeof(int));
    }
    memset(nb->cell_start, 0, (size_t)(ncells + 1) * sizeof(int));
    for (int i = 0; i < n; i++) {
        int c = (axis_cell(&az, in->z[i]) * ncy + axis_cell(&ay, in->y[i])) * ncx + axis_cell(&ax, in->x[i]);
        nb->cell_of[i] = c;
        nb->cell_start[c + 1]++;
    }
    for (int c = 0; c < ncells; c++) nb->cell_start[c + 1] += nb->cell_start[c];
    {
        int *fill = nb->cell_list; /* place using a moving cursor per cell: reuse x0 as int scratch? no */
        int *cursor = xmalloc((size_t)ncells * sizeof(int));
        memcpy(cursor, nb->cell_start, (size_t)ncells * sizeof(int));
        for (int i = 0; i < n; i++) fill[cursor[nb->cell_of[i]]++] = i;
        free(cursor);
    }
    /* positions and radii in cell order, so that the stencil's candidates are read sequentially; on the
     * build's threads, each packing about the cells of its rows (z-sorted grains: cells and rows both rise
     * through the pile), so that its stencils mostly read lines it wrote */
    const int nt = in->threads > 1 ? (in->threads < 64 ? in->threads : 64) : 1;
#pragma omp parallel for num_threads(nt) schedule(static) if (nt > 1)
    for (int q = 0; q < n; q++) {
        const int j = nb->cell_list[q];
        double *p = nb->cell_xr + 4 * q;
        p[0] = in->x[j], p[1] = in->y[j], p[2] = in->z[j], p[3] = in->r[j];
    }

    /* Keep the old list for the history transfer. */
    {
        uint32_t *te = nb->old_entry;
        struct contact_hist *th = nb->old_hist;
        int64_t *ts = nb->old_start, tc = nb->old_cap;
        nb->old_entry = nb->entry;
        nb->old_hist = nb->hist;
        nb->old_start = nb->start;
        nb->old_cap = nb->cap;
        nb->entry = te;
        nb->hist = th;
        nb->start = ts;
        nb->cap = tc;
    }
    const int have_old = nb->builds > 0;

    for (int k = 0; k < 9; k++) {
        nb->ox[k] = (k / 3 - 1) * in->Lx;
        nb->oy[k] = (k % 3 - 1) * in->Ly;
    }
    const struct grid g = {ax, ay, az, ncx, ncy, ncz};
    int64_t ne = 0;
    if (nt == 1) {
        struct entries a = {nb->entry, nb->hist, nb->cap};
        for (int i = 0; i < nm; i++) ne = build_row(nb, in, &g, have_old, i, &a, ne, &nb->start[i]);
        nb->entry = a.e, nb->hist = a.h, nb->cap = a.cap;
    } else {
        /* Threads: each builds the rows of a share into its own arrays (start[i] relative to its part), then
         * the parts are copied one after the other: the same list, bit for bit, as serially, whatever the
         * shares. The shares balance the previous list's entries (a row's cost follows its neighbours: the
         * dense bottom of a pile costs more than its surface), even ones for a first build. */
        struct entries part[64] = {{0}};
        int64_t len[64], off[65];
        int share[65];
        build_shares(nb, have_old, nm, nt, share);
#pragma omp parallel num_threads(nt)
        {
            const int t = thread_num();
            const int i0 = share[t], i1 = share[t + 1];
            int64_t m = 0;
            for (int i = i0; i < i1; i++) m = build_row(nb, in, &g, have_old, i, &part[t], m, &nb->start[i]);
            len[t] = m;
#pragma omp barrier
#pragma omp single
            {
                off[0] = 0;
                for (int q = 0; q < nt; q++) off[q + 1] = off[q] + len[q];
                struct entries a = {nb->entry, nb->hist, nb->cap};
                ensure_entries(&a, off[nt] + 1);
                nb->entry = a.e, nb->hist = a.h, nb->cap = a.cap;
                nb->nentries = off[nt];
                derive_alloc(nb);
            }
            if (len[t]) {
                memcpy(nb->entry + off[t], part[t].e, (size_t)len[t] * sizeof *nb->entry);
                memcpy(nb->hist + off[t], part[t].h, (size_t)len[t] * sizeof *nb->hist);
            }
            for (int i = i0; i < i1; i++) nb->start[i] += off[t];
            free(part[t].e);
            free(part[t].h);
            derive_rows(nb, i0, i1, off[t] + len[t]); /* each thread its rows: no serial pass */
        }
        ne = off[nt];
    }
    nb->start[nm] = ne;
    nb->nentries = ne;
    if (nt == 1) neigh_derive(nb);
    memcpy(nb->x0, in->x, (size_t)n * sizeof(double));
    memcpy(nb->y0, in->y, (size_t)n * sizeof(double));
    memcpy(nb->z0, in->z, (size_t)n * sizeof(double));
    nb->builds++;
    return 0;
}

int64_t neigh_brute(const struct neigh_input *in, double skin, uint32_t **out_i, uint32_t **out_entry)
{
    int64_t cnt = 0, cap = 1024;
    uint32_t *oi = xmalloc((size_t)cap * sizeof *oi), *oe = xmalloc((size_t)cap * sizeof *oe);
    int ns = in->periodic ? 1 : 0;
    for (int i = 0; i < in->nm; i++)
        for (int j = i + 1; j < in->n; j++)
            for (int sx = -ns; sx <= ns; sx++)
                for (int sy = -ns; sy <= ns; sy++) {
                    double dx = in->x[i] - in->x[j] - sx * in->Lx, dy = in->y[i] - in->y[j] - sy * in->Ly;
                    double dz = in->z[i] - in->z[j], cut = in->r[i] + in->r[j] + skin;
                    if (dx * dx + dy * dy + dz * dz < cut * cut) {
                        if (cnt == cap) {
                            cap *= 2;
                            oi = xrealloc(oi, (size_t)cap * sizeof *oi);
                            oe = xrealloc(oe, (size_t)cap * sizeof *oe);
                        }
                        oi[cnt] = (uint32_t)i;
                        oe[cnt++] = (uint32_t)j | ((uint32_t)((sx + 1) * 3 + (sy + 1)) << NEIGH_IMG_SHIFT);
                    }
                }
    *out_i = oi;
    *out_entry = oe;
    return cnt;
}

void neigh_permute(struct neigh *nb, int nm, const int *new_of_old)
{
    /* Count the pairs with a live spring per new lower index. */
    int64_t *start = xcalloc((size_t)nm + 1, sizeof *start);
    for (int i = 0; i < nm; i++)
        for (int64_t k = nb->start[i]; k < nb->start[i + 1]; k++) {
            const struct contact_hist *h = &nb->hist[k];
            if (h->sx == 0 && h->sy == 0 && h->sz == 0) continue;
            int a = new_of_old[i], b = new_of_old[nb->entry[k] & NEIGH_J_MASK];
            start[(a < b ? a : b) + 1]++;
        }
    for (int i = 0; i < nm; i++) start[i + 1] += start[i];
    int64_t total = start[nm];
    uint32_t *entry = xmalloc((size_t)(total ? total : 1) * sizeof *entry);
    struct contact_hist *hist = xmalloc((size_t)(total ? total : 1) * sizeof *hist);
    int64_t *fill = xmalloc((size_t)nm * sizeof *fill);
    memcpy(fill, start, (size_t)nm * sizeof *fill);
    for (int i = 0; i < nm; i++)
        for (int64_t k = nb->start[i]; k < nb->start[i + 1]; k++) {
            struct contact_hist h = nb->hist[k];
            if (h.sx == 0 && h.sy == 0 && h.sz == 0) continue;
            int a = new_of_old[i], b = new_of_old[nb->entry[k] & NEIGH_J_MASK];
            if (b < a) { /* roles swap: the spring of (j, i) is minus that of (i, j) */
                int t = a;
                a = b, b = t;
                h.sx = -h.sx, h.sy = -h.sy, h.sz = -h.sz;
            }
            int64_t q = fill[a]++;
            entry[q] = (uint32_t)b;
            hist[q] = h;
        }
    for (int i = 0; i < nm; i++) /* sort each list by j, carrying the history */
        for (int64_t a = start[i] + 1; a < start[i + 1]; a++) {
            uint32_t e = entry[a];
            struct contact_hist h = hist[a];
            int64_t b = a - 1;
            while (b >= start[i] && entry[b] > e) {
                entry[b + 1] = entry[b];
                hist[b + 1] = hist[b];
                b--;
            }
            entry[b + 1] = e;
            hist[b + 1] = h;
        }
    free(fill);
    free(nb->entry);
    free(nb->hist);
    free(nb->start);
    nb->entry = entry;
    nb->hist = hist;
    nb->start = start;
    nb->cap = total ? total : 1;
    nb->nentries = total;
    neigh_derive(nb);
}

void neigh_derive(struct neigh *nb)
{
    derive_alloc(nb);
    derive_rows(nb, 0, nb->nm, nb->start[nb->nm]);
}

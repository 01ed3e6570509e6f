/* flow.c: base and initial lattice of the flow scenes; see flow.h. */
#include "flow.h"

#include <math.h>
#include <stdlib.h>

#include "rng.h"
#include "sim.h"
#include "util.h"

static double draw_diameter(struct rng *r, double p) { return 1.0 + p * (2.0 * rng_uniform(r) - 1.0); }

int flow_grain_count(const struct sim *s)
{
    double p = s->p.polydispersity;
    double vmean = M_PI / 6.0 * (1.0 + p * p);
    return (int)lround(FLOW_PHI0 * s->p.Lx * s->p.Ly * s->p.H / vmean);
}

double flow_base_peak(const struct sim *s)
{
    double top = 0;
    for (int i = s->nm; i < s->n; i++) top = fmax(top, s->z[i] + s->r[i]);
    return top;
}

double flow_base_top(const struct sim *s)
{
    /* mean over a grid of the base's upper envelope: at each point the height of the highest base sphere
     * surface above it (0 where no base grain covers it). Spacing 0.2 d, coarser for boxes above 200 x 200 d
     * so that the grid never holds more than about 1e6 points (8 MB). */
    double g = fmax(0.2, sqrt(s->Lx * s->Ly / 1e6));
    int ngx = (int)ceil(s->Lx / g), ngy = (int)ceil(s->Ly / g);
    double gx = s->Lx / ngx, gy = s->Ly / ngy, sum = 0;
    double *h = xcalloc((size_t)ngx * ngy, sizeof *h);
    for (int i = s->nm; i < s->n; i++) {
        double x = s->x[i], y = s->y[i], r = s->r[i];
        int x0 = (int)floor((x - r) / gx), x1 = (int)ceil((x + r) / gx);
        int y0 = (int)floor((y - r) / gy), y1 = (int)ceil((y + r) / gy);
        for (int jy = y0; jy <= y1; jy++)
            for (int jx = x0; jx <= x1; jx++) {
                double dx = jx * gx - x, dy = jy * gy - y, rho2 = dx * dx + dy * dy;
                if (rho2 >= r * r) continue;
                size_t k = (size_t)(((jy % ngy) + ngy) % ngy) * ngx + (size_t)(((jx % ngx) + ngx) % ngx);
                h[k] = fmax(h[k], s->z[i] + sqrt(r * r - rho2));
            }
    }
    for (size_t k = 0; k < (size_t)ngx * ngy; k++) sum += h[k];
    free(h);
    return sum / ((double)ngx * ngy);
}

/* A grain of the base under construction. */
struct bed_grain {
    double x, y, z, r;
};

/* The base under construction: its grains and a 2D bin grid over (x, y) for landing queries; bins are at
 * least 1 + p wide, the largest contact distance r_i + r_j, so a 3 x 3 block of bins holds every grain a
 * new one can touch (there are at least 3 bins per direction: Lx, Ly >= 3 (1 + p) is a parameter rule). */
struct bed {
    struct bed_grain *g;
    int n, cap;
    double Lx, Ly, bwx, bwy;
    int nbx, nby;
    int *head, *next; /* bin lists: head[bin] and next[grain], -1 terminated */
};

static double wrap_delta(double d, double L) { return d - L * nearbyint(d / L); }

static void bed_init(struct bed *b, double Lx, double Ly, double p)
{
    *b = (struct bed){.Lx = Lx, .Ly = Ly};
    b->nbx = (int)floor(Lx / (1.0 + p));
    b->nby = (int)floor(Ly / (1.0 + p));
    if (b->nbx < 3) b->nbx = 3; /* (unreachable given the parameter rules; wider bins stay correct) */
    if (b->nby < 3) b->nby = 3;
    b->bwx = Lx / b->nbx;
    b->bwy = Ly / b->nby;
    b->head = xmalloc((size_t)b->nbx * b->nby * sizeof *b->head);
    for (int i = 0; i < b->nbx * b->nby; i++) b->head[i] = -1;
}

static void bed_free(struct bed *b)
{
    free(b->g);
    free(b->head);
    free(b->next);
}

static int bed_bin(const struct bed *b, int ix, int iy)
{
    ix = ((ix % b->nbx) + b->nbx) % b->nbx;
    iy = ((iy % b->nby) + b->nby) % b->nby;
    return iy * b->nbx + ix;
}

/* Add a grain (position wrapped into the box). */
static void bed_add(struct bed *b, double x, double y, double z, double r)
{
    x -= b->Lx * floor(x / b->Lx);
    y -= b->Ly * floor(y / b->Ly);
    if (b->n == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 256;
        b->g = xrealloc(b->g, (size_t)b->cap * sizeof *b->g);
        b->next = xrealloc(b->next, (size_t)b->cap * sizeof *b->next);
    }
    int i = b->n++, bin = bed_bin(b, (int)(x / b->bwx), (int)(y / b->bwy));
    b->g[i] = (struct bed_grain){x, y, z, r};
    b->next[i] = b->head[bin];
    b->head[bin] = i;
}

/* Height at which a sphere of radius r dropped vertically at (x, y) first touches the bed. */
static double bed_landing(const struct bed *b, double x, double y, double r)
{
    double z = r; /* the plane z = 0 (never reached above the floor layer) */
    int ix = (int)(x / b->bwx), iy = (int)(y / b->bwy);
    for (int oy = -1; oy <= 1; oy++)
        for (int ox = -1; ox <= 1; ox++)
            for (int j = b->head[bed_bin(b, ix + ox, iy + oy)]; j >= 0; j = b->next[j]) {
                double dx = wrap_delta(b->g[j].x - x, b->Lx), dy = wrap_delta(b->g[j].y - y, b->Ly);
                double reach = r + b->g[j].r, rho2 = dx * dx + dy * dy;
                if (rho2 < reach * reach) z = fmax(z, b->g[j].z + sqrt(reach * reach - rho2));
            }
    return z;
}

/* Build the rough base: a floor of one square layer of grains of diameter 1 d at spacing s <= 1 d (ceil(L)
 * grains per side; frozen grains may overlap), which no grain can pass (the widest hole, s sqrt 2 - 1 =
 * 0.414 d, is narrower than the smallest grain, 1 - p >= 0.5 d), then grains of the size law deposited
 * one at a time, each dropped vertically at the lowest of BED_CANDIDATES random positions (a greedy "fill
 * the deepest hole" deposition that gives a dense disordered bed and hides the floor's order), until the
 * base holds the grain volume of a layer of the base thickness at volume fraction FLOW_PHI0 (the same
 * convention as the pile height H). The 1.8 d default is the floor and about one grain per d^2 deposited
 * on it: a disordered bed two grains deep. */
#define BED_CANDIDATES 24
static void bed_build(struct bed *b, struct rng *geo, double p, double thickness)
{
    int bx = (int)ceil(b->Lx), by = (int)ceil(b->Ly);
    double sx = b->Lx / bx, sy = b->Ly / by;
    for (int iy = 0; iy < by; iy++)
        for (int ix = 0; ix < bx; ix++) bed_add(b, (ix + 0.5) * sx, (iy + 0.5) * sy, 0.5, 0.5);
    double want = FLOW_PHI0 * b->Lx * b->Ly * thickness, have = 0;
    for (int i = 0; i < b->n; i++) have += 4.0 / 3.0 * M_PI * b->g[i].r * b->g[i].r * b->g[i].r;
    while (have < want) {
        double r = 0.5 * draw_diameter(geo, p), bestz = INFINITY, bestx = 0, besty = 0;
        have += 4.0 / 3.0 * M_PI * r * r * r;
        for (int c = 0; c < BED_CANDIDATES; c++) {
            double x = rng_uniform(geo) * b->Lx, y = rng_uniform(geo) * b->Ly, z = bed_landing(b, x, y, r);
            if (z < bestz) {
                bestz = z;
                bestx = x;
                besty = y;
            }
        }
        bed_add(b, bestx, besty, bestz, r);
    }
}

void flow_build(struct sim *s)
{
    const double p = s->p.polydispersity, Lx = s->p.Lx, Ly = s->p.Ly;
    s->periodic = 1;
    s->Lx = Lx;
    s->Ly = Ly;
    struct rng geo;
    rng_seed(&geo, rng_mix((uint64_t)s->p.seed) ^ 0x5a17ULL);
    struct bed bed;
    bed_init(&bed, Lx, Ly, p);
    bed_build(&bed, &geo, p, s->p.base_thickness);
    double zbase_top = 0;
    for (int i = 0; i < bed.n; i++) zbase_top = fmax(zbase_top, bed.g[i].z + bed.g[i].r);

    /* flowing grains on a loose cubic lattice (indices first: mobile grains precede frozen ones) */
    int nflow = flow_grain_count(s);
    double a = 1.2 * (1.0 + p);
    int nx = (int)floor(Lx / a), ny = (int)floor(Ly / a);
    if (nx < 1) nx = 1;
    if (ny < 1) ny = 1;
    double ax = Lx / nx, ay = Ly / ny;
    for (int k = 0; k < nflow; k++) {
        int ix = k % nx, iy = (k / nx) % ny, iz = k / (nx * ny);
        double d = draw_diameter(&geo, p);
        int i = sim_add_grain(s, (ix + 0.5) * ax, (iy + 0.5) * ay, zbase_top + 0.5 * a + iz * a, d, 0);
        struct rng gr;
        rng_seed(&gr, rng_mix((uint64_t)s->p.seed) ^ rng_mix((uint64_t)i + 1));
        s->vx[i] = 0.1 * rng_normal(&gr);
        s->vy[i] = 0.1 * rng_normal(&gr);
        s->vz[i] = 0.1 * rng_normal(&gr);
    }
    for (int i = 0; i < bed.n; i++) sim_add_grain(s, bed.g[i].x, bed.g[i].y, bed.g[i].z, 2.0 * bed.g[i].r, 1);
    bed_free(&bed);
}

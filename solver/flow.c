/* flow.c: base and initial lattice of the flow scenes; see flow.h. */
#include "flow.h"

#include <math.h>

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

static int base_layers(double thickness)
{
    /* layer k top at 0.5 + 0.65 k + 0.5: choose the count whose top is closest to the thickness */
    int nl = (int)lround((thickness - 1.0) / 0.65) + 1;
    return nl < 1 ? 1 : nl;
}

double flow_base_top(const struct sim *s)
{
    double top = 0;
    for (int i = s->nm; i < s->n; i++) top = fmax(top, s->z[i] + s->r[i]);
    return top;
}

void flow_build(struct sim *s)
{
    const double p = s->p.polydispersity, Lx = s->p.Lx, Ly = s->p.Ly;
    s->periodic = 1;
    s->Lx = Lx;
    s->Ly = Ly;
    struct rng geo;
    rng_seed(&geo, rng_mix((uint64_t)s->p.seed) ^ 0x5a17ULL);
    int nl = base_layers(s->p.base_thickness);
    /* highest possible base surface: top layer centre + jitter + largest radius (no initial overlap) */
    double zbase_top = 0.5 + 0.65 * (nl - 1) + 0.15 + 0.5 * (1.0 + p);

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
    /* rough base */
    int bx = (int)floor(Lx), by = (int)floor(Ly);
    double sx = Lx / bx, sy = Ly / by;
    for (int l = 0; l < nl; l++) {
        double shift = (l % 2) ? 0.5 : 0.0;
        for (int iy = 0; iy < by; iy++)
            for (int ix = 0; ix < bx; ix++) {
                double d = draw_diameter(&geo, p);
                double x = (ix + shift + 0.3 * (rng_uniform(&geo) - 0.5)) * sx;
                double y = (iy + shift + 0.3 * (rng_uniform(&geo) - 0.5)) * sy;
                double z = 0.5 + 0.65 * l + 0.3 * (rng_uniform(&geo) - 0.5);
                x -= Lx * floor(x / Lx);
                y -= Ly * floor(y / Ly);
                sim_add_grain(s, x, y, z, d, 1);
            }
    }
}

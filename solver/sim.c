/* sim.c: the simulation context, time step choice, integrator and numerical-trouble checks; see sim.h. */
#include "sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "force.h"
#include "util.h"

/* The per-grain double arrays, in one 64-byte aligned block: array k starts k (cap doubles + 7 cache lines)
 * into it. Allocated one by one, arrays of a power-of-two capacity start at the same offset within a page
 * (malloc maps large ones page by page), so element i of every array falls into the same L1 set: the
 * integrator reads some 25 of them at i, the law's gather 8 at i and 8 at j, and a 12-way set thrashes.
 * With the 7-line stagger array k starts at line 7k (mod 64) of a page when cap is a multiple of 512
 * (7 is odd: 64 different sets), and the same holds for the L2's wider set index. Contents are kept. */
#define GRAIN_STAGGER (7 * 64)
static void grow(struct sim *s, int cap)
{
    double **arrs[] = {&s->x,  &s->y,   &s->z,   &s->vx,  &s->vy,  &s->vz,  &s->wx,   &s->wy,
                       &s->wz, &s->fx,  &s->fy,  &s->fz,  &s->tx,  &s->ty,  &s->tz,   &s->ofx,
                       &s->ofy, &s->ofz, &s->otx, &s->oty, &s->otz, &s->r,   &s->m,    &s->invm, &s->invI,
                       &s->nx0, &s->ny0, &s->nz0};
    const size_t na = sizeof arrs / sizeof arrs[0];
    const size_t stride = ((size_t)cap * sizeof(double) + 63) / 64 * 64 + GRAIN_STAGGER;
    char *block = aligned_alloc(64, na * stride);
    if (!block) die(EXIT_FAILURE, "out of memory (%zu bytes for %d grains)", na * stride, cap);
    for (size_t k = 0; k < na; k++) {
        double *a = (double *)(block + k * stride);
        if (s->cap > 0) memcpy(a, *arrs[k], (size_t)s->cap * sizeof(double));
        memset(a + s->cap, 0, (size_t)(cap - s->cap) * sizeof(double));
        *arrs[k] = a;
    }
    free(s->grain_block);
    s->grain_block = block;
    s->id = xrealloc(s->id, (size_t)cap * sizeof *s->id);
    s->cap = cap;
}

void sim_reserve(struct sim *s, int n)
{
    int cap = s->cap;
    while (cap < n) cap *= 2;
    if (cap > s->cap) grow(s, cap);
}

struct sim *sim_create(const struct params *p)
{
    struct sim *s = xcalloc(1, sizeof *s);
    s->p = *p;
    contact_setup(&s->cp, p->model, p->kn, p->Nc, p->Q, p->mu);
    rng_seed(&s->rng, (uint64_t)p->seed);
    s->Lx = p->Lx;
    s->Ly = p->Ly;
    s->near_skin = SIM_NEAR_SKIN;
    s->near_of_build = -1;
    grow(s, 64);
    return s;
}

void sim_destroy(struct sim *s)
{
    if (!s) return;
    neigh_free(&s->nb);
    free(s->grain_block); /* every per-grain double array */
    free(s->id);
    free(s->ext);
    free(s->rec_i);
    free(s->rec_j);
    free(s->rec_f);
    free(s->rec_dz);
    for (int t = 0; t < s->tbuf_n; t++) free(s->tbuf[t]);
    free(s->tbuf);
    for (int t = 0; t < SIM_THREADS_MAX; t++) {
        free(s->near_k[t]), free(s->near_i[t]);
        free(s->near_e[t]), free(s->near_live[t]);
    }
    free(s->xr);
    free(s->f8);
    free(s->error);
    free(s);
}

double sim_mass_of_diameter(double d, double polydispersity)
{
    return d * d * d / (1.0 + polydispersity * polydispersity);
}

int sim_add_grain(struct sim *s, double x, double y, double z, double d, int frozen)
{
    if (s->n == s->cap) grow(s, 2 * s->cap);
    int i = s->n++;
    if (!frozen) s->nm++;
    s->x[i] = x, s->y[i] = y, s->z[i] = z;
    s->r[i] = 0.5 * d;
    s->m[i] = sim_mass_of_diameter(d, s->p.scene == SCENE_COLLISION ? 0.0 : s->p.polydispersity);
    s->invm[i] = frozen ? 0.0 : 1.0 / s->m[i];
    s->invI[i] = frozen ? 0.0 : 1.0 / (0.4 * s->m[i] * s->r[i] * s->r[i]);
    s->id[i] = i;
    return i;
}

void sim_set_theta(struct sim *s, double theta_deg)
{
    double t = theta_deg * M_PI / 180.0;
    s->g[0] = sin(t);
    s->g[1] = 0;
    s->g[2] = -cos(t);
}

/* Effective mass of the lightest pair: the two lightest mobile grains (m1 m2/(m1+m2)), or the lightest
 * alone when it is the only mobile grain (against a frozen grain m_eff = m1, heavier than any mobile pair). */
static double meff_min(const struct sim *s)
{
    double m1 = INFINITY, m2 = INFINITY;
    for (int i = 0; i < s->nm; i++) {
        if (s->m[i] < m1) m2 = m1, m1 = s->m[i];
        else if (s->m[i] < m2) m2 = s->m[i];
    }
    return isfinite(m2) ? m1 * m2 / (m1 + m2) : m1;
}

double sim_tc_min(const struct sim *s) { return contact_time(&s->cp, meff_min(s)); }

int sim_threads(const struct sim *s)
{
    int nt = (int)s->p.threads;
    if (nt < 1 || s->nm < SIM_PARALLEL_MIN) return 1;
    const int limit = thread_limit(); /* every region's work is split for exactly nt threads */
    if (nt > limit) nt = limit;
    return nt > SIM_THREADS_MAX ? SIM_THREADS_MAX : nt;
}

static struct neigh_input neigh_input_of(const struct sim *s)
{
    return (struct neigh_input){s->n, s->nm, s->x, s->y, s->z, s->r, s->periodic, s->Lx, s->Ly, sim_threads(s)};
}

static void wrap_positions(struct sim *s)
{
    if (!s->periodic) return;
    for (int i = 0; i < s->nm; i++) {
        s->x[i] -= s->Lx * floor(s->x[i] / s->Lx);
        s->y[i] -= s->Ly * floor(s->y[i] / s->Ly);
        if (s->x[i] >= s->Lx) s->x[i] = 0; /* floor rounding of values just below 0 */
        if (s->y[i] >= s->Ly) s->y[i] = 0;
    }
}

static int build(struct sim *s, char **cause)
{
    wrap_positions(s);
    struct neigh_input in = neigh_input_of(s);
    return neigh_build(&s->nb, &in, cause);
}

/* Spatial sort of the mobile grains (cells of side 2 R_max + skin, z-major then y then x, stable), so that
 * neighbours are close in memory. Every per-grain array is permuted; the contact history follows through
 * neigh_permute. Deterministic: depends only on the positions. */
static void reorder(struct sim *s)
{
    const int nm = s->nm, n = s->n;
    double rmax = 0, zlo = INFINITY;
    for (int i = 0; i < n; i++) rmax = fmax(rmax, s->r[i]), zlo = fmin(zlo, s->z[i]);
    const double cs = 2 * rmax + s->nb.skin;
    const int ncx = (int)fmax(1, floor(s->Lx / cs)), ncy = (int)fmax(1, floor(s->Ly / cs));
    int64_t *key = xmalloc((size_t)nm * sizeof *key), kmax = 0;
    for (int i = 0; i < nm; i++) {
        int cx = (int)(s->x[i] / s->Lx * ncx), cy = (int)(s->y[i] / s->Ly * ncy);
        cx = cx < 0 ? 0 : (cx >= ncx ? ncx - 1 : cx);
        cy = cy < 0 ? 0 : (cy >= ncy ? ncy - 1 : cy);
        int64_t cz = (int64_t)((s->z[i] - zlo) / cs);
        if (cz > 4 * nm) cz = 4 * nm; /* far-flung grains share the last z cell */
        key[i] = (cz * ncy + cy) * ncx + cx;
        if (key[i] > kmax) kmax = key[i];
    }
    int64_t *count = xcalloc((size_t)kmax + 2, sizeof *count);
    for (int i = 0; i < nm; i++) count[key[i] + 1]++;
    for (int64_t k = 0; k <= kmax; k++) count[k + 1] += count[k];
    int *new_of_old = xmalloc((size_t)n * sizeof *new_of_old), *old_of_new = xmalloc((size_t)nm * sizeof(int));
    for (int i = 0; i < nm; i++) {
        int q = (int)count[key[i]]++;
        new_of_old[i] = q;
        old_of_new[q] = i;
    }
    for (int i = nm; i < n; i++) new_of_old[i] = i;
    double *arrs[] = {s->x,  s->y,  s->z,  s->vx,  s->vy,  s->vz,  s->wx,  s->wy,  s->wz, s->fx,
                      s->fy, s->fz, s->tx, s->ty,  s->tz,  s->ofx, s->ofy, s->ofz, s->otx, s->oty,
                      s->otz, s->r, s->m,  s->invm, s->invI};
    double *tmp = xmalloc((size_t)nm * 3 * sizeof *tmp);
    for (size_t a = 0; a < sizeof arrs / sizeof arrs[0]; a++) {
        for (int q = 0; q < nm; q++) tmp[q] = arrs[a][old_of_new[q]];
        memcpy(arrs[a], tmp, (size_t)nm * sizeof *tmp);
    }
    int64_t *itmp = xmalloc((size_t)nm * sizeof *itmp);
    for (int q = 0; q < nm; q++) itmp[q] = s->id[old_of_new[q]];
    memcpy(s->id, itmp, (size_t)nm * sizeof *itmp);
    if (s->ext) {
        for (int q = 0; q < nm; q++)
            for (int c = 0; c < 3; c++) tmp[3 * q + c] = s->ext[3 * old_of_new[q] + c];
        memcpy(s->ext, tmp, (size_t)nm * 3 * sizeof *tmp);
    }
    if (s->nb.builds > 0) neigh_permute(&s->nb, nm, new_of_old); /* before the first build: no list yet */
    free(itmp);
    free(tmp);
    free(new_of_old);
    free(old_of_new);
    free(count);
    free(key);
}

/* Wrap, re-sort when sort is set, and build the list (the history carried through the sort). */
static void rebuild(struct sim *s, int sort)
{
    char *cause = NULL;
    wrap_positions(s);
    if (sort) reorder(s);
    struct neigh_input in = neigh_input_of(s);
    if (neigh_build(&s->nb, &in, &cause)) die(EXIT_BADINPUT, "%s", cause); /* validated at sim_prepare */
}

void sim_rebuild(struct sim *s)
{
    rebuild(s, s->sort_every > 0 && s->nb.builds > 0 && s->nb.builds % s->sort_every == 0);
}

void sim_sort(struct sim *s)
{
    if (s->nb.builds == 0) reorder(s); /* before sim_prepare: no list to build yet */
    else rebuild(s, 1);
}

int sim_prepare(struct sim *s, char **cause)
{
    double tc = sim_tc_min(s);
    double dmin = INFINITY;
    for (int i = 0; i < s->n; i++) dmin = fmin(dmin, 2 * s->r[i]);
    double dt_stable = contact_dt_stable(&s->cp, meff_min(s), s->p.overlap_limit * dmin);
    if (s->p.dt > 0) {
        if (s->p.dt > dt_stable) {
            *cause = xasprintf("--dt = %g is beyond the stability bound of the explicit scheme for the "
                               "stiffest pair: dt must be <= %.4g (t_c/%.3g; t_c = %.4g)",
                               s->p.dt, dt_stable, tc / dt_stable, tc);
            return EXIT_BADINPUT;
        }
        s->dt = s->p.dt;
    } else {
        s->dt = tc / s->p.dt_factor;
        if (s->dt > dt_stable) { /* cannot happen for dt-factor >= 10, kept as a guard */
            *cause = xasprintf("--dt-factor = %g gives dt = %g beyond the stability bound %.4g",
                               s->p.dt_factor, s->dt, dt_stable);
            return EXIT_BADINPUT;
        }
    }
    neigh_init(&s->nb, s->nm, s->cap, s->p.skin);
    if (build(s, cause)) return EXIT_BADINPUT;
    /* the initial forces, without slip: a spring may only grow during a step (dt = 0 here) */
    const double dt = s->dt;
    s->dt = 0;
    force_compute(s);
    s->dt = dt;
    if (s->max_overlap > s->p.overlap_limit) {
        s->error = xasprintf("numerical trouble at step %lld (t = %g): initial overlap %.3g of a grain "
                             "diameter exceeds --overlap-limit = %g",
                             (long long)s->step, s->time, s->max_overlap, s->p.overlap_limit);
        *cause = xstrdup(s->error);
        return EXIT_UNSTABLE;
    }
    s->ke_last = s->ke_check = sim_kinetic_energy(s);
    return 0;
}

double sim_kinetic_energy(const struct sim *s)
{
    double ke = 0;
    for (int i = 0; i < s->nm; i++) {
        double v2 = s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i];
        double w2 = s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] + s->wz[i] * s->wz[i];
        ke += 0.5 * s->m[i] * v2 + 0.5 * w2 / s->invI[i];
    }
    return ke;
}

/* The contact potential energy, summed per block of 1024 rows (each block in row order) and then over the
 * blocks in order: the same value on any number of threads, which share the blocks. */
#define ENERGY_BLOCK 1024
static double rows_contact_energy(const struct sim *s, int i0, int i1)
{
    double u = 0;
    for (int i = i0; i < i1; i++)
        for (int64_t k = s->nb.start[i]; k < s->nb.start[i + 1]; k++) {
            uint32_t e = s->nb.entry[k];
            int j = (int)(e & NEIGH_J_MASK), img = (int)(e >> NEIGH_IMG_SHIFT);
            double dx = s->x[i] - s->x[j] - s->nb.ox[img], dy = s->y[i] - s->y[j] - s->nb.oy[img];
            double dz = s->z[i] - s->z[j];
            const double rs = s->r[i] + s->r[j], d2 = dx * dx + dy * dy + dz * dz;
            if (d2 > rs * rs * (1 + 1e-9)) continue; /* apart beyond rounding: contact_energy would give 0 */
            u += contact_energy(&s->cp, rs - sqrt(d2));
        }
    return u;
}

double sim_contact_energy(const struct sim *s)
{
    const int nm = s->nm, nblk = (nm + ENERGY_BLOCK - 1) / ENERGY_BLOCK;
    double *part = xmalloc(((size_t)nblk + 1) * sizeof *part);
#pragma omp parallel for num_threads(sim_threads(s)) schedule(static)
    for (int b = 0; b < nblk; b++) {
        const int i0 = b * ENERGY_BLOCK, i1 = i0 + ENERGY_BLOCK < nm ? i0 + ENERGY_BLOCK : nm;
        part[b] = rows_contact_energy(s, i0, i1);
    }
    double u = 0;
    for (int b = 0; b < nblk; b++) u += part[b];
    free(part);
    return u;
}

void sim_record_pairs(struct sim *s, int on) { s->record = on; }

static int trouble(struct sim *s, const char *what, double value)
{
    free(s->error);
    s->error = xasprintf("numerical trouble at step %lld (t = %.6g): %s (%.4g); try a larger --dt-factor "
                         "(a smaller step) or check the parameters",
                         (long long)s->step, s->time, what, value);
    return EXIT_UNSTABLE;
}

/* Swap the force buffers: this step's forces become "old". */
static void swap_forces(struct sim *s)
{
    double *t;
#define SWAP(a, b) (t = (a), (a) = (b), (b) = t)
    SWAP(s->fx, s->ofx), SWAP(s->fy, s->ofy), SWAP(s->fz, s->ofz);
    SWAP(s->tx, s->otx), SWAP(s->ty, s->oty), SWAP(s->tz, s->otz);
#undef SWAP
}

/* Drift with the old acceleration and predict the full-step velocity (first half of the step).
 * Returns 1 when some grain moved more than half the skin since the last neighbour-list build (or has a
 * non-finite position), so the list must be rebuilt. Local restrict pointers
 * let the compiler vectorise the loop (the arrays never alias). */
static int drift(struct sim *s)
{
    const double half_skin2 = 0.25 * s->nb.skin * s->nb.skin;
    const int nm = s->nm;
    const double dt = s->dt, hdt2 = 0.5 * dt * dt, gx = s->g[0], gy = s->g[1], gz = s->g[2];
    double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z;
    double *restrict vx = s->vx, *restrict vy = s->vy, *restrict vz = s->vz;
    double *restrict wx = s->wx, *restrict wy = s->wy, *restrict wz = s->wz;
    const double *restrict fx = s->ofx, *restrict fy = s->ofy, *restrict fz = s->ofz;
    const double *restrict tx = s->otx, *restrict ty = s->oty, *restrict tz = s->otz;
    const double *restrict invm = s->invm, *restrict invI = s->invI;
    const double *restrict x0 = s->nb.x0, *restrict y0 = s->nb.y0, *restrict z0 = s->nb.z0;
    int moved = 0;
#pragma GCC ivdep
    for (int i = 0; i < nm; i++) {
        const double im = invm[i], iI = invI[i];
        double ax = fx[i] * im + gx, ay = fy[i] * im + gy, az = fz[i] * im + gz;
        x[i] += dt * vx[i] + hdt2 * ax;
        y[i] += dt * vy[i] + hdt2 * ay;
        z[i] += dt * vz[i] + hdt2 * az;
        vx[i] += dt * ax, vy[i] += dt * ay, vz[i] += dt * az;
        wx[i] += dt * tx[i] * iI, wy[i] += dt * ty[i] * iI, wz[i] += dt * tz[i] * iI;
        const double ddx = x[i] - x0[i], ddy = y[i] - y0[i], ddz = z[i] - z0[i];
        const double d2 = ddx * ddx + ddy * ddy + ddz * ddz;
        moved |= !(d2 <= half_skin2); /* true for NaN too */
    }
    return moved;
}

/* Second half of the step: v = v_pred + dt/2 (a_new - a_old); gravity and the external force cancel. */
static void correct(struct sim *s)
{
    const int nm = s->nm;
    const double hdt = 0.5 * s->dt;
    double *restrict vx = s->vx, *restrict vy = s->vy, *restrict vz = s->vz;
    double *restrict wx = s->wx, *restrict wy = s->wy, *restrict wz = s->wz;
    const double *restrict fx = s->fx, *restrict fy = s->fy, *restrict fz = s->fz;
    const double *restrict tx = s->tx, *restrict ty = s->ty, *restrict tz = s->tz;
    const double *restrict ofx = s->ofx, *restrict ofy = s->ofy, *restrict ofz = s->ofz;
    const double *restrict otx = s->otx, *restrict oty = s->oty, *restrict otz = s->otz;
    const double *restrict invm = s->invm, *restrict invI = s->invI;
#pragma GCC ivdep
    for (int i = 0; i < nm; i++) {
        const double im = invm[i] * hdt, iI = invI[i] * hdt;
        vx[i] += (fx[i] - ofx[i]) * im;
        vy[i] += (fy[i] - ofy[i]) * im;
        vz[i] += (fz[i] - ofz[i]) * im;
        wx[i] += (tx[i] - otx[i]) * iI;
        wy[i] += (ty[i] - oty[i]) * iI;
        wz[i] += (tz[i] - otz[i]) * iI;
    }
}

/* correct() of this step followed by drift() of the next one, in one pass over memory (the integrator is
 * memory-bound): per grain exactly the operations of correct, swap, drift, in that order, so the result is
 * bit-identical to calling them one after the other. Grains i0 <= i < i1. The step's forces are read from
 * their rows s->f8 (sim.h); they become the old forces ofx..otz (no swap needed) and their rows are zeroed
 * for the next evaluation, which so needs no zeroing pass of its mobile grains (force_evaluate with packed =
 * 1). The new positions are also written into the packed s->xr (x, y, z; R unchanged), so that the next
 * force evaluation needs no pack pass. */
static int correct_drift_rows_f8(struct sim *s, int i0, int i1)
{
    const double dt = s->dt, hdt = 0.5 * dt, hdt2 = 0.5 * dt * dt, gx = s->g[0], gy = s->g[1], gz = s->g[2];
    const double half_skin2 = 0.25 * s->nb.skin * s->nb.skin, half_near2 = 0.25 * s->near_skin * s->near_skin;
    double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z;
    double *restrict vx = s->vx, *restrict vy = s->vy, *restrict vz = s->vz;
    double *restrict wx = s->wx, *restrict wy = s->wy, *restrict wz = s->wz;
    const double *restrict nx0 = s->nx0, *restrict ny0 = s->ny0, *restrict nz0 = s->nz0;
    double *restrict f8 = s->f8;
    double *restrict ofx = s->ofx, *restrict ofy = s->ofy, *restrict ofz = s->ofz;
    double *restrict otx = s->otx, *restrict oty = s->oty, *restrict otz = s->otz;
    const double *restrict invm = s->invm, *restrict invI = s->invI;
    const double *restrict x0 = s->nb.x0, *restrict y0 = s->nb.y0, *restrict z0 = s->nb.z0;
    double *restrict xr = s->xr;
    int moved = 0, near = 0;
#pragma GCC ivdep
    for (int i = i0; i < i1; i++) {
        double *restrict row = f8 + 8 * (size_t)i;
        const double fx = row[0], fy = row[1], fz = row[2], tx = row[3], ty = row[4], tz = row[5];
        const double im = invm[i], iI = invI[i], imh = im * hdt, iIh = iI * hdt;
        double ux = vx[i] + (fx - ofx[i]) * imh, uy = vy[i] + (fy - ofy[i]) * imh;
        double uz = vz[i] + (fz - ofz[i]) * imh;
        double px = wx[i] + (tx - otx[i]) * iIh, py = wy[i] + (ty - oty[i]) * iIh;
        double pz = wz[i] + (tz - otz[i]) * iIh;
        const double ax = fx * im + gx, ay = fy * im + gy, az = fz * im + gz;
        x[i] += dt * ux + hdt2 * ax;
        y[i] += dt * uy + hdt2 * ay;
        z[i] += dt * uz + hdt2 * az;
        vx[i] = ux + dt * ax, vy[i] = uy + dt * ay, vz[i] = uz + dt * az;
        wx[i] = px + dt * tx * iI, wy[i] = py + dt * ty * iI, wz[i] = pz + dt * tz * iI;
        xr[4 * i] = x[i], xr[4 * i + 1] = y[i], xr[4 * i + 2] = z[i];
        ofx[i] = fx, ofy[i] = fy, ofz[i] = fz, otx[i] = tx, oty[i] = ty, otz[i] = tz;
        for (int c = 0; c < 8; c++) row[c] = 0;
        const double ddx = x[i] - x0[i], ddy = y[i] - y0[i], ddz = z[i] - z0[i];
        moved |= !(ddx * ddx + ddy * ddy + ddz * ddz <= half_skin2);
        const double dnx = x[i] - nx0[i], dny = y[i] - ny0[i], dnz = z[i] - nz0[i];
        near |= !(dnx * dnx + dny * dny + dnz * dnz <= half_near2);
    }
    return moved | near << 1;
}

/* correct_drift over all mobile grains; returns bit 0 when the list must be rebuilt, bit 1 when the near list
 * must (force.c). With --threads T > 1 (and enough grains) the grains are split into T static contiguous
 * ranges, one per thread: those of force.c's integrator_splits when the force evaluation just made used the
 * row split of the current list for T threads, else even ones (multiples of 8 grains: whole cache lines).
 * Every grain is updated by the same operations whatever the split, so the result does not depend on T. */
static int correct_drift(struct sim *s)
{
    const int nm = s->nm, nt = sim_threads(s);
    if (nt == 1) return correct_drift_rows_f8(s, 0, nm);
    const int fitted = s->split_nt == nt && s->split_build == s->nb.builds;
    int moved = 0;
#pragma omp parallel num_threads(nt) reduction(| : moved)
    {
        const int t = thread_num(), nth = thread_count();
        const int even0 = t == 0 ? 0 : (int)((int64_t)nm * t / nth) & ~7;
        const int even1 = t == nth - 1 ? nm : (int)((int64_t)nm * (t + 1) / nth) & ~7;
        const int i0 = fitted ? s->integ_row[t] : even0, i1 = fitted ? s->integ_row[t + 1] : even1;
        moved |= correct_drift_rows_f8(s, i0, i1);
    }
    return moved;
}

/* The fused loop on threads: up to k steps in one parallel region, each exactly the work of sim_run's
 * prepacked step followed by its fused integrator step (force_evaluate with packed = 1, correct_drift),
 * with two barriers per step (after the pair loops, after the integrator; util.h's spinning
 * team_barrier) instead of two parallel regions and an OpenMP barrier (docs/performance.md, session 6: a
 * region costs about 2.8 us, an OpenMP barrier 1.35 us). Each thread adds the spills of the grains it
 * integrates right before integrating them (force_thread_spills_into), so the spill sums need no phase and
 * no barrier of their own: the thread holding the band no longer sums it alone while the others wait
 * (docs/performance.md, session 7). The caller passes k steps that are neither the last of its call nor a
 * check step, so none needs the serial correct. Every thread decides from the same shared values (the
 * threads' overlap and moved flags), so all leave the loop together. Returns the steps begun; *overlap = 1
 * when the last of them stopped after its forces (an overlap beyond the limit: they are in the rows s->f8,
 * spills added, and the caller does the serial rest of that step), else every step begun was integrated
 * and *moved holds the last one's bit 0 (a list build is due); 0 when the runtime gave a smaller team than
 * asked for (nothing done). The results are those of the unfused loop, bit for bit. */
static int64_t fused_steps(struct sim *s, int64_t k, int *moved, int *overlap)
{
    const int nt = sim_threads(s);
    force_threads_begin(s, nt);
    double mo[SIM_THREADS_MAX];
    int64_t nc[SIM_THREADS_MAX];
    int mv[SIM_THREADS_MAX];
    int64_t begun = 0, nb_total = 0;
    int stop_overlap = 0, last_moved = 0;
    const int near_entry = force_near_stands(s, nt);
    const int writeback_ok = s->near_of_build == s->nb.builds; /* on the same list (else a fresh build) */
    struct team_barrier bar;
    team_barrier_init(&bar, nt);
#pragma omp parallel num_threads(nt)
    {
        const int t = thread_num();
        int phase = 0;
        const int i0 = s->integ_row[t], i1 = s->integ_row[t + 1];
        int near_ok = near_entry, m = 0;
        int64_t q, near_builds = 0;
        /* a team smaller than asked for (a thread limit of the runtime) would wait at the first barrier
         * forever: then no step is taken here, and sim_run takes them one by one */
        const int short_team = thread_count() != nt;
        for (q = 0; q < k && !short_team; q++) {
            if (!near_ok && (q > 0 || writeback_ok)) force_thread_writeback(s, t);
            force_thread_zero(s, t, nt, 1);
            force_thread_pairs(s, t, nt, near_ok, &mo[t], &nc[t]);
            near_builds += !near_ok;
            team_barrier(&bar, &phase);
            double over = 0;
            for (int u = 0; u < nt; u++) over = mo[u] > over ? mo[u] : over;
            if (over > s->p.overlap_limit) { /* the caller does this step's serial correct and stops */
                force_thread_spills(s, t, nt);
                break;
            }
            /* the spills into the grains this thread integrates, then those grains: no barrier between */
            force_thread_spills_frozen(s, t, nt);
            force_thread_spills_into(s, nt, i0, i1);
            mv[t] = correct_drift_rows_f8(s, i0, i1);
            team_barrier(&bar, &phase);
            m = 0;
            for (int u = 0; u < nt; u++) m |= mv[u];
            near_ok = !(m >> 1); /* same list, same thread count: only the displacement test can fail */
            if (m & 1) {
                q++;
                break;
            }
        }
        if (t == 0 && !short_team) {
            const int over_stop = q < k && !(m & 1);
            begun = over_stop ? q + 1 : q;
            stop_overlap = over_stop;
            last_moved = m;
            nb_total = near_builds;
        }
    }
    if (begun == 0) return 0;
    force_threads_diag(s, nt, mo, nc);
    for (int64_t q = 0; q < begun; q++) s->time += s->dt, s->step++;
    force_near_done(s, nt, nb_total);
    s->near_moved = stop_overlap ? 0 : last_moved >> 1;
    *moved = stop_overlap ? 0 : last_moved & 1;
    *overlap = stop_overlap;
    return begun;
}

/* Steps from the next one on that are neither the last of the call (st of nsteps) nor a check step (every
 * 128): the fused loop may take them. */
static int64_t fusable_steps(const struct sim *s, int64_t st, int64_t nsteps)
{
    int64_t k = 0;
    while (st + k < nsteps - 1 && ((s->step + k + 1) & 127) != 0) k++;
    return k;
}

int sim_run(struct sim *s, int64_t nsteps)
{
    if (nsteps <= 0) return 0;
    swap_forces(s); /* o* = forces of the previous step */
    int moved = drift(s);
    int packed = 0; /* correct_drift ran last: s->xr is current and the mobile rows of s->f8 are zero */
    for (int64_t st = 0; st < nsteps; st++) {
        if (moved) {
            packed = 0;
            for (int i = 0; i < s->nm; i++)
                if (!isfinite(s->x[i] + s->y[i] + s->z[i])) {
                    if (s->f8) force_publish(s); /* zero rows: fx..tz zero, as before the rows */
                    s->step++;
                    return trouble(s, "a grain position is not finite (NaN or inf)", s->x[i] + s->y[i] + s->z[i]);
                }
            sim_rebuild(s);
        }
        if (packed && sim_threads(s) > 1 && s->near_nt == sim_threads(s) && !s->ext && !s->record &&
            s->xr_cap >= s->cap) {
            const int64_t k = fusable_steps(s, st, nsteps);
            if (k > 0) {
                int overlap = 0;
                const int64_t begun = fused_steps(s, k, &moved, &overlap);
                if (begun > 0) {
                    st += begun - 1;
                    if (!overlap) continue; /* packed stays 1: xr current, the mobile rows zero */
                    packed = 0;
                    goto forces_done;
                }
            }
        }
        s->time += s->dt;
        s->step++;
        force_evaluate(s, packed); /* the forces are in the rows s->f8 */
    forces_done:
        packed = 0;
        /* the velocities are completed (correct) at the end of the call and every 128 steps, for the
         * checks; in between, correct and the next drift are fused */
        const int last = st == nsteps - 1, check = (s->step & 127) == 0;
        if (last || check || s->max_overlap > s->p.overlap_limit) {
            force_publish(s); /* fx..tz: the forces of this step, for correct, the checks and the caller */
            correct(s);
            if (s->max_overlap > s->p.overlap_limit)
                return trouble(s, "overlap beyond --overlap-limit (fraction of a diameter)", s->max_overlap);
            if (check) {
                double ke = sim_kinetic_energy(s);
                if (!isfinite(ke)) return trouble(s, "kinetic energy is not finite", ke);
                /* energy blow-up: the mechanical energy E = KE + U (U: the contact potential, adhesive wells
                 * negative) can only fall, apart from the work of gravity (M g v dt per step, tiny over 128
                 * steps); E rising by more than nine times the last KE + |U| while the grains already move
                 * (KE per grain above 1 m g d) is not physics at these time steps */
                const double u = sim_contact_energy(s);
                if ((ke + u) - (s->ke_check + s->u_check) > 9.0 * (s->ke_check + fabs(s->u_check)) &&
                    ke > 1.0 * s->nm)
                    return trouble(s, "energy blow-up: the mechanical energy grew more than tenfold in 128 steps", ke);
                s->ke_check = ke;
                s->u_check = u;
            }
            if (!last) {
                swap_forces(s);
                moved = drift(s);
            }
        } else {
            moved = correct_drift(s); /* the rows are now ofx..otz, and zero */
            s->near_moved = moved >> 1;
            moved &= 1;
            packed = 1;
        }
    }
    s->ke_last = sim_kinetic_energy(s);
    return 0;
}

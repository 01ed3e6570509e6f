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
    for (int t = 0; t < SIM_THREADS_MAX; t++) free(s->view_mem[t]);
    free(s->f8);
    free(s->error);
    free(s);
}

struct grain_view sim_shared_view(const struct sim *s)
{
    return (struct grain_view){s->xr, s->vx, s->vy, s->vz, s->wx, s->wy, s->wz};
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

/* The checks every 128 steps, on the step's full velocities (KE) and positions (U, the contact potential,
 * adhesive wells negative): 0 when they pass, 1 when KE is not finite, 2 on an energy blow-up: the
 * mechanical energy E = KE + U can only fall, apart from the work of gravity (M g v dt per step, tiny over
 * 128 steps); E rising by more than nine times the last KE + |U| while the grains already move (KE per
 * grain above 1 m g d) is not physics at these time steps. */
enum { CHECK_OK, CHECK_KE_NAN, CHECK_BLOWUP };
static int energy_check(const struct sim *s, double ke, double u)
{
    if (!isfinite(ke)) return CHECK_KE_NAN;
    if ((ke + u) - (s->ke_check + s->u_check) > 9.0 * (s->ke_check + fabs(s->u_check)) && ke > 1.0 * s->nm)
        return CHECK_BLOWUP;
    return CHECK_OK;
}

static int trouble(struct sim *s, const char *what, double value);
static int energy_trouble(struct sim *s, int why, double ke)
{
    return why == CHECK_KE_NAN ? trouble(s, "kinetic energy is not finite", ke)
                               : trouble(s, "energy blow-up: the mechanical energy grew more than tenfold in 128 steps", ke);
}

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
 * bit-identical to calling them one after the other. Grains i0 <= i < i1, their velocities, spins and
 * packed positions in the view gv (sim.h: the shared arrays outside sim.c's fused loop). The step's forces
 * are read from their rows s->f8 (sim.h); they become the old forces ofx..otz (no swap needed) and their
 * rows are zeroed for the next evaluation, which so needs no zeroing pass of its mobile grains
 * (force_evaluate with packed = 1). The new positions are also written into the packed xr (x, y, z; R
 * unchanged), so that the next force evaluation needs no pack pass. part = INTEG_CORRECT does only the
 * correct (the velocities of the step, for the checks: sim.c's fused loop), INTEG_DRIFT the rest from
 * those velocities (the same values as kept in registers by INTEG_BOTH). Returns bit 0 when a grain moved
 * more than half the skin since the list build, bit 1 when one moved half the near list's. */
enum { INTEG_BOTH, INTEG_CORRECT, INTEG_DRIFT };
static inline __attribute__((always_inline)) int integrate_rows(struct sim *s, const struct grain_view *gv, int i0,
                                                                int i1, const int part)
{
    const double dt = s->dt, hdt = 0.5 * dt, hdt2 = 0.5 * dt * dt, gx = s->g[0], gy = s->g[1], gz = s->g[2];
    const double half_skin2 = 0.25 * s->nb.skin * s->nb.skin, half_near2 = 0.25 * s->near_skin * s->near_skin;
    double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z;
    double *restrict vx = gv->vx, *restrict vy = gv->vy, *restrict vz = gv->vz;
    double *restrict wx = gv->wx, *restrict wy = gv->wy, *restrict wz = gv->wz;
    const double *restrict nx0 = s->nx0, *restrict ny0 = s->ny0, *restrict nz0 = s->nz0;
    double *restrict f8 = s->f8;
    double *restrict ofx = s->ofx, *restrict ofy = s->ofy, *restrict ofz = s->ofz;
    double *restrict otx = s->otx, *restrict oty = s->oty, *restrict otz = s->otz;
    const double *restrict invm = s->invm, *restrict invI = s->invI;
    const double *restrict x0 = s->nb.x0, *restrict y0 = s->nb.y0, *restrict z0 = s->nb.z0;
    double *restrict xr = gv->xr;
    int moved = 0, near = 0;
#pragma GCC ivdep
    for (int i = i0; i < i1; i++) {
        double *restrict row = f8 + 8 * (size_t)i;
        const double fx = row[0], fy = row[1], fz = row[2], tx = row[3], ty = row[4], tz = row[5];
        const double im = invm[i], iI = invI[i], imh = im * hdt, iIh = iI * hdt;
        double ux, uy, uz, px, py, pz;
        if (part == INTEG_DRIFT) {
            ux = vx[i], uy = vy[i], uz = vz[i], px = wx[i], py = wy[i], pz = wz[i];
        } else {
            ux = vx[i] + (fx - ofx[i]) * imh, uy = vy[i] + (fy - ofy[i]) * imh, uz = vz[i] + (fz - ofz[i]) * imh;
            px = wx[i] + (tx - otx[i]) * iIh, py = wy[i] + (ty - oty[i]) * iIh, pz = wz[i] + (tz - otz[i]) * iIh;
        }
        if (part == INTEG_CORRECT) {
            vx[i] = ux, vy[i] = uy, vz[i] = uz, wx[i] = px, wy[i] = py, wz[i] = pz;
            continue;
        }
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

static int correct_drift_rows_f8(struct sim *s, const struct grain_view *gv, int i0, int i1)
{
    return integrate_rows(s, gv, i0, i1, INTEG_BOTH);
}

static void correct_rows_f8(struct sim *s, const struct grain_view *gv, int i0, int i1)
{
    integrate_rows(s, gv, i0, i1, INTEG_CORRECT);
}

static int drift_rows_f8(struct sim *s, const struct grain_view *gv, int i0, int i1)
{
    return integrate_rows(s, gv, i0, i1, INTEG_DRIFT);
}

/* correct_drift over all mobile grains; returns bit 0 when the list must be rebuilt, bit 1 when the near list
 * must (force.c). With --threads T > 1 (and enough grains) the grains are split into T static contiguous
 * ranges, one per thread: each thread's rows (force.c's row split, as in the fused loop, so that a thread
 * integrates the grains whose forces it wrote) when the force evaluation just made used the row split of the
 * current list for T threads, else even ones (multiples of 8 grains: whole cache lines). Every grain is
 * updated by the same operations whatever the split, so the result does not depend on T. */
static int correct_drift(struct sim *s)
{
    const int nm = s->nm, nt = sim_threads(s);
    const struct grain_view sv = sim_shared_view(s);
    if (nt == 1) return correct_drift_rows_f8(s, &sv, 0, nm);
    const int fitted = s->split_nt == nt && s->split_build == s->nb.builds;
    int moved = 0;
#pragma omp parallel num_threads(nt) reduction(| : moved)
    {
        const int t = thread_num(), nth = thread_count();
        const int even0 = t == 0 ? 0 : (int)((int64_t)nm * t / nth) & ~7;
        const int even1 = t == nth - 1 ? nm : (int)((int64_t)nm * (t + 1) / nth) & ~7;
        const int i0 = fitted ? s->split_row[t] : even0, i1 = fitted ? s->split_row[t + 1] : even1;
        moved |= correct_drift_rows_f8(s, &sv, i0, i1);
    }
    return moved;
}

/* Private views (sim.h, view): thread t > 0 of the fused loop reads and writes its grains' packed
 * positions, velocities and spins in a copy of its own, and writes the shared arrays (the view of thread
 * 0) and the views of the other lower threads only for the grains their rows reach. A band line is so sent
 * to its reader once per step and never read back or updated in place by its owner, whose integrator
 * works on its own copy (docs/performance.md, session 14: the far placement's loss was those lines
 * going back and forth). */

/* The arrays of a view in one 64-byte aligned block of thread t, staggered like grow's (GRAIN_STAGGER). */
static void view_alloc(struct sim *s, int t)
{
    const size_t cap = (size_t)s->cap, pad = GRAIN_STAGGER / sizeof(double);
    if (s->view_cap[t] < s->cap) {
        free(s->view_mem[t]);
        const size_t bytes = (4 * cap + 6 * (cap + pad) + pad) * sizeof(double);
        s->view_mem[t] = aligned_alloc(64, (bytes + 63) & ~(size_t)63);
        if (!s->view_mem[t]) die(EXIT_FAILURE, "out of memory (%zu bytes)", bytes);
        s->view_cap[t] = s->cap;
    }
    double *m = s->view_mem[t];
    struct grain_view *v = &s->view[t];
    v->xr = m, m += 4 * cap + pad;
    double **a[] = {&v->vx, &v->vy, &v->vz, &v->wx, &v->wy, &v->wz};
    for (int k = 0; k < 6; k++) *a[k] = m, m += cap + pad;
}

/* grains g0 <= i < g1 of view src into view dst (ordinary stores) */
static void view_copy(const struct grain_view *dst, const struct grain_view *src, int g0, int g1)
{
    if (g1 <= g0) return;
    const size_t n = (size_t)(g1 - g0) * sizeof(double);
    memcpy(dst->xr + 4 * (size_t)g0, src->xr + 4 * (size_t)g0, 4 * n);
    memcpy(dst->vx + g0, src->vx + g0, n), memcpy(dst->vy + g0, src->vy + g0, n);
    memcpy(dst->vz + g0, src->vz + g0, n), memcpy(dst->wx + g0, src->wx + g0, n);
    memcpy(dst->wy + g0, src->wy + g0, n), memcpy(dst->wz + g0, src->wz + g0, n);
}

/* The first grain of thread t's rows that no lower thread's rows reach (t's rows r0 <= i < r1; a multiple
 * of 8 or r1): the grains below it are published at every step. */
static int view_band_end(const struct sim *s, int t)
{
    const int r0 = s->split_row[t], r1 = s->split_row[t + 1];
    int e = r0;
    for (int u = 0; u < t; u++) e = s->split_band[u] > e ? s->split_band[u] : e;
    e = (e + 7) & ~7;
    return e < r1 ? e : r1;
}

/* The end of the grains of thread t (rows r0 <= i < r1) it publishes to the view of thread u < t: those
 * below the end of u's band, by whole lines, up to view_band_end; r0 when u's rows reach none of them. */
static int published_end(const struct sim *s, int t, int u)
{
    const int r0 = s->split_row[t], e = view_band_end(s, t), b = (s->split_band[u] + 7) & ~7;
    return s->split_band[u] <= r0 ? r0 : b < e ? b : e;
}

/* Thread t's band (its grains from r0 = its first row on that lower threads' rows reach) from its view into
 * those threads' views. (Non-temporal stores for the copies were no faster with the vCPUs far apart, and
 * slower with them close: docs/performance.md, session 14.) */
static void publish_band(struct sim *s, int t, int r0)
{
    for (int u = 0; u < t; u++) view_copy(&s->view[u], &s->view[t], r0, published_end(s, t, u));
}

/* Thread t's grains r0 <= i < e that lower threads' rows reach (e = view_band_end), in its view, then
 * published. */
static int integrate_band(struct sim *s, int t, int r0, int e)
{
    const int res = correct_drift_rows_f8(s, &s->view[t], r0, e);
    publish_band(s, t, r0);
    return res;
}

/* Wait until *done (another thread's count of finished pair loops) reaches seq. */
static void wait_pairs(const atomic_llong *done, int64_t seq)
{
    for (unsigned spins = 0; atomic_load_explicit(done, memory_order_acquire) < seq; spins++) spin_turn(spins);
}

/* Why fused_steps stopped before its k steps (besides a list build being due). */
enum { FUSED_RAN, FUSED_OVERLAP, FUSED_OVERLAP_AT_CHECK, FUSED_CHECK_FAILED };

/* The checks of a check step (every 128) inside the fused loop, on the step's full velocities: thread 0
 * sums KE in grain order, as sim_kinetic_energy does (every thread t > 0 first copied its velocities into
 * the shared arrays), the threads share U's blocks as sim_contact_energy does (part[], one per block of
 * ENERGY_BLOCK rows), and a barrier later every thread reads the same values. */
static void fused_energies(struct sim *s, int t, int nt, double *part, double *ke)
{
    const int nm = s->nm, nblk = (nm + ENERGY_BLOCK - 1) / ENERGY_BLOCK;
    if (t == 0) *ke = sim_kinetic_energy(s);
    for (int b = (int)((int64_t)nblk * t / nt); b < (int)((int64_t)nblk * (t + 1) / nt); b++) {
        const int i0 = b * ENERGY_BLOCK, i1 = i0 + ENERGY_BLOCK < nm ? i0 + ENERGY_BLOCK : nm;
        part[b] = rows_contact_energy(s, i0, i1);
    }
}

/* The fused loop on threads: up to k steps in one parallel region, each exactly the work of sim_run's
 * prepacked step followed by its fused integrator step (force_evaluate with packed = 1, correct_drift),
 * with one barrier per step (util.h's spinning team_barrier, after the integrator) instead of parallel
 * regions and OpenMP barriers (docs/performance.md, session 6: a region costs about 2.8 us, an OpenMP
 * barrier 1.35 us). Each thread integrates its own rows (force.c, row_splits, whose split weighs the pair
 * loop and the integrator together), in its view (sim.h, view: threads t > 0 work on private copies).
 * Right after its pair loop a thread publishes that it is done (a release store of the step's number) and
 * integrates its grains that receive no spill; then it waits only for the threads whose spills reach its
 * rows (those before it: the half list points up the z-sorted pile; every thread when the frozen grains are
 * spilled), adds their spills (force_thread_spills_into), integrates the rest and copies them to the views
 * of the threads that read them (integrate_band). The barrier then orders every step's writes before the
 * next step's reads: the band copied before the lower threads' next pair loops, the spill rows read before
 * their owners zero them again. A check step (every 128) completes the velocities first (correct_rows_f8),
 * takes two more barriers for the overlap limit and the energy checks (fused_energies) and then drifts
 * (drift_rows_f8): the serial path's correct, checks, swap and drift, so the checks need no serial pass and
 * no unfused steps around them (docs/performance.md, session 14). The caller passes k steps none of which is
 * the last of its call. After each barrier every thread decides from the same shared values (the threads'
 * overlap and moved flags, the energies), so all leave the loop together. Returns the steps begun and in
 * *stop why it stopped early: FUSED_OVERLAP when the last step's forces had an overlap beyond the limit
 * (that step integrated: the run stops there, as on one thread), FUSED_OVERLAP_AT_CHECK and
 * FUSED_CHECK_FAILED (*check_why: energy_check's value) when a check step failed, its velocities completed
 * and not drifted, its forces in the rows s->f8, as the serial path leaves them; else *moved holds the
 * last step's bit 0 (a list build is due). 0 when the runtime gave a smaller team than asked for (nothing
 * done). Every grain is integrated by the operations of the unfused loop: the results are its results, bit
 * for bit. */
static int64_t fused_steps(struct sim *s, int64_t k, int *moved, int *stop, int *check_why)
{
    const int nt = sim_threads(s);
    force_threads_begin(s, nt);
    force_views_shared(s); /* view[0]: the shared arrays (pack_alloc may have moved xr) */
    for (int t = 1; t < nt; t++) view_alloc(s, t);
    /* what each thread publishes, one cache line per thread (adjacent values written by two cores at every
     * step would move their line between them); the values of step q in slot q & 1, as a thread past the
     * barrier of step q may write those of step q + 1 while another still reads those of step q (no thread
     * gets further ahead: the next barrier waits for every thread) */
    struct {
        _Alignas(64) atomic_llong done; /* the last step (1, 2, ...) whose pair loop it finished */
        double mo[2];
        int64_t nc[2];
        int mv[2];
    } pub[SIM_THREADS_MAX];
    for (int t = 0; t < nt; t++) atomic_init(&pub[t].done, 0);
    double mo[SIM_THREADS_MAX];
    int64_t nc[SIM_THREADS_MAX];
    int64_t begun = 0, nb_total = 0;
    int why_stop = FUSED_RAN, why_check = CHECK_OK, last_moved = 0;
    const int near_entry = force_near_stands(s, nt);
    const int writeback_ok = s->near_of_build == s->nb.builds; /* on the same list (else a fresh build) */
    const int frozen_spilled = s->split_frozen < 0; /* their sums need every thread's pair loop */
    const struct grain_view shared = sim_shared_view(s);
    double *part = xmalloc(((size_t)s->nm / ENERGY_BLOCK + 2) * sizeof *part), ke = 0;
    const int nblk = (s->nm + ENERGY_BLOCK - 1) / ENERGY_BLOCK;
    struct team_barrier bar;
    team_barrier_init(&bar, nt);
#pragma omp parallel num_threads(nt)
    {
        const int t = thread_num();
        const struct grain_view *gv = &s->view[t];
        int phase = 0;
        const int i0 = s->split_row[t], i1 = s->split_row[t + 1], ib = view_band_end(s, t);
        int near_ok = near_entry, m = 0, why = FUSED_RAN, cwhy = CHECK_OK;
        int64_t q, near_builds = 0;
        /* a team smaller than asked for (a thread limit of the runtime) would wait at the first barrier
         * forever: then no step is taken here, and sim_run takes them one by one */
        const int short_team = thread_count() != nt;
        if (t > 0 && !short_team) { /* thread t's view: its rows, the grains they reach, the frozen ones */
            view_copy(&s->view[t], &shared, i0, s->split_band[t]);
            view_copy(&s->view[t], &shared, s->nm, s->n);
        }
        for (q = 0; q < k && !short_team; q++) {
            const int par = (int)(q & 1), check = ((s->step + q + 1) & 127) == 0;
            if (!near_ok && (q > 0 || writeback_ok)) force_thread_writeback(s, t);
            force_thread_zero(s, t, nt, 1);
            force_thread_pairs(s, t, near_ok, &pub[t].mo[par], &pub[t].nc[par]);
            near_builds += !near_ok;
            atomic_store_explicit(&pub[t].done, q + 1, memory_order_release);
            /* the grains no other thread spills into, then the others once their spills are in */
            int mv = 0;
            if (check) correct_rows_f8(s, gv, ib, i1);
            else mv = correct_drift_rows_f8(s, gv, ib, i1);
            for (int u = 0; u < nt; u++)
                if (u != t && (frozen_spilled || (u < t && s->split_band[u] > i0))) wait_pairs(&pub[u].done, q + 1);
            force_thread_spills_frozen(s, t, nt);
            force_thread_spills_into(s, nt, i0, ib);
            if (check) {
                correct_rows_f8(s, gv, i0, ib);
                if (t > 0) view_copy(&shared, gv, i0, i1); /* the velocities, for thread 0's KE */
                team_barrier(&bar, &phase);
                double over = 0;
                for (int u = 0; u < nt; u++) over = pub[u].mo[par] > over ? pub[u].mo[par] : over;
                if (over > s->p.overlap_limit) { /* as the serial path: after correct, before the checks */
                    why = FUSED_OVERLAP_AT_CHECK;
                    q++;
                    break;
                }
                fused_energies(s, t, nt, part, &ke);
                team_barrier(&bar, &phase);
                double u = 0;
                for (int b = 0; b < nblk; b++) u += part[b];
                cwhy = energy_check(s, ke, u);
                if (cwhy) {
                    why = FUSED_CHECK_FAILED;
                    q++;
                    break;
                }
                team_barrier(&bar, &phase); /* every thread has read ke_check and u_check */
                if (t == 0) s->ke_check = ke, s->u_check = u;
                mv = drift_rows_f8(s, gv, i0, i1);
                publish_band(s, t, i0);
                pub[t].mv[par] = mv;
            } else {
                pub[t].mv[par] = mv | integrate_band(s, t, i0, ib);
            }
            team_barrier(&bar, &phase);
            double over = 0;
            m = 0;
            for (int u = 0; u < nt; u++) {
                over = pub[u].mo[par] > over ? pub[u].mo[par] : over;
                m |= pub[u].mv[par];
            }
            near_ok = !(m >> 1); /* same list, same thread count: only the displacement test can fail */
            if (over > s->p.overlap_limit || (m & 1)) {
                why = over > s->p.overlap_limit ? FUSED_OVERLAP : FUSED_RAN;
                q++;
                break;
            }
        }
        /* the shared arrays current again: what thread t did not copy to them at every step */
        if (t > 0 && !short_team) view_copy(&shared, gv, published_end(s, t, 0), i1);
        if (t == 0 && !short_team) {
            begun = q;
            why_stop = why;
            why_check = cwhy;
            last_moved = m;
            nb_total = near_builds;
        }
    }
    free(part);
    force_views_shared(s);
    if (begun == 0) return 0;
    const int last = (int)((begun - 1) & 1);
    for (int u = 0; u < nt; u++) mo[u] = pub[u].mo[last], nc[u] = pub[u].nc[last];
    force_threads_diag(s, nt, mo, nc);
    for (int64_t q = 0; q < begun; q++) s->time += s->dt, s->step++;
    force_near_done(s, nt, nb_total);
    const int integrated = why_stop == FUSED_RAN || why_stop == FUSED_OVERLAP;
    s->near_moved = integrated ? last_moved >> 1 : 0;
    *moved = integrated ? last_moved & 1 : 0;
    *stop = why_stop;
    *check_why = why_check;
    return begun;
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
            const int64_t k = nsteps - 1 - st; /* every step but the last of the call */
            if (k > 0) {
                int stop = FUSED_RAN, why = CHECK_OK;
                const int64_t begun = fused_steps(s, k, &moved, &stop, &why);
                if (begun > 0) {
                    st += begun - 1;
                    if (stop == FUSED_RAN) continue; /* packed stays 1: xr current, the mobile rows zero */
                    if (stop != FUSED_OVERLAP) force_publish(s); /* fx..tz: the forces, as the serial path has them */
                    if (stop == FUSED_CHECK_FAILED) return energy_trouble(s, why, sim_kinetic_energy(s));
                    /* that step's forces had the overlap: the serial path stops at the same step */
                    return trouble(s, "overlap beyond --overlap-limit (fraction of a diameter)", s->max_overlap);
                }
            }
        }
        s->time += s->dt;
        s->step++;
        force_evaluate(s, packed); /* the forces are in the rows s->f8 */
        packed = 0;
        /* the velocities are completed (correct) at the end of the call and every 128 steps, for the
         * checks; in between, correct and the next drift are fused (on threads, fused_steps does the checks
         * itself and only the steps around a list build and the last step come here) */
        const int last = st == nsteps - 1, check = (s->step & 127) == 0;
        if (last || check || s->max_overlap > s->p.overlap_limit) {
            force_publish(s); /* fx..tz: the forces of this step, for correct, the checks and the caller */
            correct(s);
            if (s->max_overlap > s->p.overlap_limit)
                return trouble(s, "overlap beyond --overlap-limit (fraction of a diameter)", s->max_overlap);
            if (check) {
                const double ke = sim_kinetic_energy(s);
                const double u = isfinite(ke) ? sim_contact_energy(s) : 0;
                const int why = energy_check(s, ke, u);
                if (why) return energy_trouble(s, why, ke);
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

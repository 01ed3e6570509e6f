/* force.c: the pair loop, specialised per contact model by always-inline expansion (the switch on the
 * model is taken once per call, never per pair). Method and order of evaluation: contact.h. */
#include "force.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "sim.h"
#include "util.h"

static void record_pair(struct sim *s, int i, int j, double fx, double fy, double fz, double dz)
{
    if (s->nrec == s->reccap) {
        s->reccap = s->reccap ? 2 * s->reccap : 4096;
        s->rec_i = xrealloc(s->rec_i, (size_t)s->reccap * sizeof *s->rec_i);
        s->rec_j = xrealloc(s->rec_j, (size_t)s->reccap * sizeof *s->rec_j);
        s->rec_f = xrealloc(s->rec_f, (size_t)s->reccap * 3 * sizeof *s->rec_f);
        s->rec_dz = xrealloc(s->rec_dz, (size_t)s->reccap * sizeof *s->rec_dz);
    }
    int64_t k = s->nrec++;
    s->rec_i[k] = i;
    s->rec_j[k] = j;
    s->rec_f[3 * k] = fx;
    s->rec_f[3 * k + 1] = fy;
    s->rec_f[3 * k + 2] = fz;
    s->rec_dz[k] = dz;
}

/* Output of one thread's share of the pair loop: where its forces and torques go, its diagnostics. */
struct force_out {
    double *f8;    /* the rows of grains j < jend (and of every i): the sim's own (s->f8) */
    double *spill; /* the rows of the other j: the thread's spill buffer */
    int jend, jfrozen; /* j goes to the sim's rows when j < jend or j >= jfrozen */
    const struct grain_view *gv; /* where the grains' velocities and spins are read (s->view[t]) */
    double max_overlap;
    int64_t ncontacts;
};

/* The pair loop works in three passes over batches of contacts:
 *   1. search (branch-free): for each list entry, is the pair in contact? Entries in contact go to the
 *      batch; the spring of the others is reset to zero (a contact that opened loses its history);
 *   2. contact law on the whole batch, vectorised across contacts (SIMD gathers; every branch of the law
 *      is a select). Writes the force on i, the cross product n x F_t, and the new spring into the batch;
 *   3. accumulation (scalar): forces and torques added to both grains and the springs stored, in batch
 *      order (GCC does not vectorise scatters, so every scattered store is here).
 * The batch order is the list order, so the result does not depend on the batch size. */
#define BATCH 256

typedef double v8d __attribute__((vector_size(64))); /* one row of f8 */

struct batch {
    int32_t i[BATCH], j[BATCH];
    int32_t k[BATCH]; /* list entry (the list holds < 2^31 entries) */
    double Fx[BATCH], Fy[BATCH], Fz[BATCH], cx[BATCH], cy[BATCH], cz[BATCH];
    double sx[BATCH], sy[BATCH], sz[BATCH]; /* the new springs (stored in pass 3: no SIMD scatter) */
    double dx[BATCH], dy[BATCH], dz[BATCH];  /* branch vector r_i - r_j (image included), from pass 1 */
    /* per-contact inputs of the law, copied by gather_inputs (scalar: cheaper than SIMD gathers here) */
    double ri[BATCH], rj[BATCH], sm[BATCH];    /* radii, 1/m_i + 1/m_j */
    double vrx[BATCH], vry[BATCH], vrz[BATCH]; /* v_i - v_j */
    double wsx[BATCH], wsy[BATCH], wsz[BATCH]; /* R_i w_i + R_j w_j */
    double hx[BATCH], hy[BATCH], hz[BATCH];    /* the stored spring */
};

/* Pass 1b: the grain data of each contact of the batch, copied into the batch (contiguous for the law).
 * Every value is computed by the same expression as the law used to (no contraction: -std=c11 means
 * -ffp-contract=off), so the results are unchanged. Kept scalar: GCC would vectorise it with gathers,
 * which are slower on this hardware than scalar loads from the few cache lines of each grain. */
__attribute__((noinline, optimize("no-tree-vectorize"))) static void gather_inputs(const struct sim *restrict s,
                                                                                  const struct grain_view *gv,
                                                                                  struct batch *restrict b, int nb)
{
    const double *restrict vx = gv->vx, *restrict vy = gv->vy, *restrict vz = gv->vz;
    const double *restrict wx = gv->wx, *restrict wy = gv->wy, *restrict wz = gv->wz;
    const double *restrict r = s->r, *restrict invm = s->invm;
    const struct contact_hist *restrict hist = s->nb.hist;
    for (int q = 0; q < nb; q++) {
        const int k = b->k[q], i = b->i[q], j = b->j[q]; /* written by collect */
        const double ri = r[i], rj = r[j];
        b->ri[q] = ri, b->rj[q] = rj, b->sm[q] = invm[i] + invm[j];
        b->vrx[q] = vx[i] - vx[j], b->vry[q] = vy[i] - vy[j], b->vrz[q] = vz[i] - vz[j];
        b->wsx[q] = ri * wx[i] + rj * wx[j], b->wsy[q] = ri * wy[i] + rj * wy[j], b->wsz[q] = ri * wz[i] + rj * wz[j];
        const struct contact_hist h = hist[k];
        b->hx[q] = h.sx, b->hy[q] = h.sy, b->hz[q] = h.sz;
    }
}

static inline __attribute__((always_inline)) double batch_law(struct sim *restrict s, struct batch *restrict b,
                                                              int nb, const int model, const int cohesive)
{
    const double kn = s->cp.kn, ktr = s->cp.kt_ratio, gam = s->cp.gamma_n, mu = s->cp.mu, Nc = s->cp.Nc;
    const double sknc2 = 2.0 * s->cp.sqrt_knNc, dt = s->dt;
    double max_ov = 0;
#pragma omp simd reduction(max : max_ov)
    for (int q = 0; q < nb; q++) {
        const double ri = b->ri[q], rj = b->rj[q];
        const double dx = b->dx[q], dy = b->dy[q], dz = b->dz[q];
        const double r2 = dx * dx + dy * dy + dz * dz;
        /* one division serves 1/r and m_eff = 1/(1/m_i + 1/m_j) */
        const double rr = sqrt(r2), sm = b->sm[q], q1 = 1.0 / (rr * sm);
        const double inv_r = q1 * sm, meff = q1 * rr, delta = ri + rj - rr;
        const double nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
        const double ov = delta / (2.0 * (ri < rj ? ri : rj));
        max_ov = ov > max_ov ? ov : max_ov;
        const double vrx = b->vrx[q], vry = b->vry[q], vrz = b->vrz[q];
        const double vn = vrx * nx + vry * ny + vrz * nz;

        /* normal force (repulsive positive) and the stiffness of the tangential spring */
        double Nel, Nvis, Nad = 0, kt;
        if (model == MODEL_HERTZ_DMT) {
            const double sd = sqrt(delta);
            Nel = kn * delta * sd;
            Nvis = -gam * meff * sd * vn;
            if (cohesive) Nad = Nc;
            kt = ktr * kn * sd;
        } else {
            Nel = kn * delta;
            Nvis = -gam * meff * vn;
            if (cohesive) {
                if (model == MODEL_HOOKE_JKR) Nad = sknc2 * sqrt(delta);
                else Nad = vn > 0 ? Nc : 0.0; /* hysteretic: attraction only while detaching */
            }
            kt = ktr * kn;
        }
        const double Nn = Nel + Nvis - Nad;

        /* tangential: relative velocity of the contact points, minus its normal part */
        const double wsx = b->wsx[q], wsy = b->wsy[q], wsz = b->wsz[q];
        const double vtx = vrx - vn * nx - (wsy * nz - wsz * ny);
        const double vty = vry - vn * ny - (wsz * nx - wsx * nz);
        const double vtz = vrz - vn * nz - (wsx * ny - wsy * nx);
        double sx = b->hx[q], sy = b->hy[q], sz = b->hz[q];
        /* 1. rotate the spring into the current tangent plane, keeping its length */
        const double s2 = sx * sx + sy * sy + sz * sz, sn = sx * nx + sy * ny + sz * nz;
        sx -= sn * nx, sy -= sn * ny, sz -= sn * nz;
        const double p2 = sx * sx + sy * sy + sz * sz;
        const double rot = p2 > 0 ? sqrt(s2 / (p2 > 0 ? p2 : 1.0)) : 1.0;
        sx *= rot, sy *= rot, sz *= rot;
        sx += vtx * dt, sy += vty * dt, sz += vtz * dt; /* 2. accumulate the slip */
        double ftx = -kt * sx, fty = -kt * sy, ftz = -kt * sz;
        /* 3. Coulomb slider: scale F_t (and with it the spring, s = -F_t/k_t) onto the bound */
        const double ft2 = ftx * ftx + fty * fty + ftz * ftz, fmax = mu * fabs(Nel + Nvis);
        const double slide = ft2 > fmax * fmax ? fmax / sqrt(ft2 > 0 ? ft2 : 1.0) : 1.0;
        ftx *= slide, fty *= slide, ftz *= slide;
        sx *= slide, sy *= slide, sz *= slide;
        b->sx[q] = sx, b->sy[q] = sy, b->sz[q] = sz;
        /* 4. force on i and n x F_t (torques: -R n x F_t on both grains) */
        b->Fx[q] = Nn * nx + ftx, b->Fy[q] = Nn * ny + fty, b->Fz[q] = Nn * nz + ftz;
        b->cx[q] = ny * ftz - nz * fty, b->cy[q] = nz * ftx - nx * ftz, b->cz[q] = nx * fty - ny * ftx;
    }
    return max_ov;
}

static inline __attribute__((always_inline)) void batch_flush(struct sim *restrict s, struct batch *restrict b,
                                                              int nb, struct force_out *o, const int model,
                                                              const int cohesive)
{
    gather_inputs(s, o->gv, b, nb);
    double ov = batch_law(s, b, nb, model, cohesive);
    if (ov > o->max_overlap) o->max_overlap = ov;
    const int jend = o->jend, jfrozen = o->jfrozen;
    struct contact_hist *restrict hist = s->nb.hist;
    /* a grain's force and torque are one row, added with vector operations; per component these are the
     * operations F_i += F, T_i -= R_i c, F_j -= F, T_j -= R_j c (T - R c is T + c (-R), exactly) */
    double *restrict f8 = o->f8, *restrict spill = o->spill;
    for (int q = 0; q < nb; q++) {
        const int i = b->i[q], j = b->j[q];
        hist[b->k[q]] = (struct contact_hist){b->sx[q], b->sy[q], b->sz[q]};
        const double ri = b->ri[q], rj = b->rj[q];
        const v8d F = {b->Fx[q], b->Fy[q], b->Fz[q], b->cx[q], b->cy[q], b->cz[q], 0, 0};
        const v8d si = {1, 1, 1, -ri, -ri, -ri, 0, 0}, sj = {1, 1, 1, rj, rj, rj, 0, 0};
        *(v8d *)(f8 + 8 * (size_t)i) += F * si;
        /* always on one thread; with threads, j of my rows or frozen ones I own */
        double *rows = j < jend || j >= jfrozen ? f8 : spill;
        *(v8d *)(rows + 8 * (size_t)j) -= F * sj;
    }
    if (s->record) {
        const double *z = s->z;
        for (int q = 0; q < nb; q++)
            record_pair(s, b->i[q], b->j[q], b->Fx[q], b->Fy[q], b->Fz[q], z[b->i[q]] - z[b->j[q]]);
    }
    o->ncontacts += nb;
}

/* Pass 1 over thread t's near list from *qp on, resumable: fills the batch with the entries in contact and
 * advances *qp. The near list is compact (each entry's i, packed j and image, list index k and live flag in
 * arrays of their own, in list order), so this is one flat, sequential loop, with no short, unpredictable
 * inner loop per grain; it runs in chunks of at most the room left in the batch (each entry adds at most
 * one contact) and stops when the room is under BATCH_SLACK or the entries are done. Model-independent and
 * kept out of line so that its loop has the registers to itself; scalar (on this hardware a gathered SIMD
 * version measured 15-20% slower). Positions and radii come from the packed xr (x, y, z, R); the branch
 * vector goes into the batch for the law. The spring of an entry whose contact just opened (live but no
 * longer in contact) is reset here: a rare, well-predicted branch instead of a write to every entry. While
 * a near list stands, the live flags are its own (near_live); the list's (nb.live) are brought up to date
 * before the next near build (near_writeback). */
#define BATCH_SLACK 32

/* The branch vector d = r_i - r_j of the list entry (i, e) from the packed positions xr, with the image
 * offsets (ox, oy) of j; returns R_i + R_j. Shared by the pair search and the near-list build. */
static inline __attribute__((always_inline)) double entry_branch(const double *restrict xr, const double *ox,
                                                                 const double *oy, int i, uint32_t e,
                                                                 double d[3])
{
    const int j = (int)(e & NEIGH_J_MASK), img = (int)(e >> NEIGH_IMG_SHIFT);
    const double *xi = xr + 4 * i, *xj = xr + 4 * j;
    d[0] = xi[0] - xj[0] - ox[img], d[1] = xi[1] - xj[1] - oy[img], d[2] = xi[2] - xj[2];
    return xi[3] + xj[3];
}

static __attribute__((noinline)) int collect(struct sim *restrict s, int t, int64_t *qp, struct batch *restrict b)
{
    const double *restrict xr = s->view[t].xr;
    const int32_t *restrict near = s->near_k[t], *restrict ni = s->near_i[t];
    const uint32_t *restrict ne = s->near_e[t];
    uint8_t *restrict live = s->near_live[t];
    struct contact_hist *restrict hist = s->nb.hist;
    const double *ox = s->nb.ox, *oy = s->nb.oy;
    const int64_t nq = s->near_n[t];
    int nb = 0;
    int64_t q = *qp;
    while (q < nq && nb <= BATCH - BATCH_SLACK) {
        const int64_t qstop = nq - q > BATCH - nb ? q + (BATCH - nb) : nq;
        for (; q < qstop; q++) {
            double d[3];
            const double rsum = entry_branch(xr, ox, oy, ni[q], ne[q], d);
            const double dx = d[0], dy = d[1], dz = d[2];
            const int in = dx * dx + dy * dy + dz * dz < rsum * rsum;
            if (live[q] != in) { /* rare: a contact opened (its spring reset) or closed */
                if (!in) hist[near[q]] = (struct contact_hist){0, 0, 0};
                live[q] = (uint8_t)in;
            }
            b->k[nb] = near[q];
            b->i[nb] = ni[q], b->j[nb] = (int32_t)(ne[q] & NEIGH_J_MASK);
            b->dx[nb] = dx, b->dy[nb] = dy, b->dz[nb] = dz;
            nb += in;
        }
    }
    *qp = q;
    return nb;
}

/* Build thread t's near list from the entries k0 <= k < k1 (its rows) at the current positions (xr): every
 * entry closer than R_i + R_j + near_skin, and every entry with a live spring whatever its distance, so that
 * a contact that opens is scanned once more and its spring reset. (A contact of the last step is closer
 * than near_skin unless its grains parted by near_skin in one step, about 100 (g d)^1/2 at these time
 * steps: that second rule is a guarantee, not a case the tests can reach.) Branch-free, like collect. */
static void near_build(struct sim *restrict s, int t, int64_t k0, int64_t k1)
{
    const uint8_t *restrict live = s->nb.live;
    if (s->near_cap[t] < k1 - k0) {
        free(s->near_k[t]), free(s->near_i[t]), free(s->near_e[t]), free(s->near_live[t]);
        const int64_t c = (k1 - k0) + (k1 - k0) / 4 + 64;
        s->near_cap[t] = c;
        s->near_k[t] = xmalloc((size_t)c * sizeof *s->near_k[t]);
        s->near_i[t] = xmalloc((size_t)c * sizeof *s->near_i[t]);
        s->near_e[t] = xmalloc((size_t)c * sizeof *s->near_e[t]);
        s->near_live[t] = xmalloc((size_t)c * sizeof *s->near_live[t]);
    }
    int32_t *restrict ok = s->near_k[t], *restrict oi = s->near_i[t];
    uint32_t *restrict oe = s->near_e[t];
    uint8_t *restrict ol = s->near_live[t];
    const double *restrict xr = s->view[t].xr;
    const uint32_t *restrict entry = s->nb.entry;
    const int32_t *restrict row = s->nb.row;
    const double *ox = s->nb.ox, *oy = s->nb.oy, ns = s->near_skin;
    int64_t n = 0;
    for (int64_t k = k0; k < k1; k++) {
        const uint32_t e = entry[k];
        const int i = row[k];
        double d[3];
        const double rn = entry_branch(xr, ox, oy, i, e, d) + ns;
        ok[n] = (int32_t)k, oi[n] = i, oe[n] = e, ol[n] = live[k];
        n += (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < rn * rn) | live[k];
    }
    s->near_n[t] = n;
}

/* Thread t's part of near_writeback: the live flags of its own near list (its entries are those of its
 * rows: no other thread's). */
void force_thread_writeback(struct sim *s, int t)
{
    uint8_t *restrict live = s->nb.live;
    const int32_t *restrict k = s->near_k[t];
    const uint8_t *restrict l = s->near_live[t];
    for (int64_t q = 0; q < s->near_n[t]; q++) live[k[q]] = l[q];
}

/* Before a near list is rebuilt on the same Verlet list: the live flags, kept in the near lists since
 * their build, back into the list's (a list build derives them from the springs instead). */
static void near_writeback(struct sim *s)
{
    for (int t = 0; t < s->near_nt; t++) force_thread_writeback(s, t);
}

/* The near lists stand when the integrator prepared the evaluation (the caller's part) and found no grain
 * beyond near_skin/2 of its reference, on the same list and thread count. */
int force_near_stands(const struct sim *s, int nt)
{
    return !s->near_moved && s->near_of_build == s->nb.builds && s->near_nt == nt;
}

/* After force evaluations on nt threads, near_builds of which rebuilt the near lists: they are the lists of
 * the current Verlet list, and nothing has moved since (the integrator sets near_moved). */
void force_near_done(struct sim *s, int nt, int64_t near_builds)
{
    s->near_builds += near_builds;
    s->near_of_build = s->nb.builds, s->near_nt = nt, s->near_moved = 0;
}

/* The step's diagnostics from the threads' own: the largest overlap, the contacts. */
void force_threads_diag(struct sim *s, int nt, const double *max_overlap, const int64_t *ncontacts)
{
    s->max_overlap = 0;
    s->ncontacts = 0;
    for (int t = 0; t < nt; t++) {
        if (max_overlap[t] > s->max_overlap) s->max_overlap = max_overlap[t];
        s->ncontacts += ncontacts[t];
    }
}

/* The positions of grains g0 <= i < g1 at the near build, for the integrator's displacement test. */
static void near_reference(struct sim *s, int g0, int g1)
{
    const size_t b = (size_t)g0 * sizeof(double), len = (size_t)(g1 - g0) * sizeof(double);
    memcpy((char *)s->nx0 + b, (char *)s->x + b, len);
    memcpy((char *)s->ny0 + b, (char *)s->y + b, len);
    memcpy((char *)s->nz0 + b, (char *)s->z + b, len);
}

/* The pairs of thread t's near list (rows i0 <= i < i1 of the half list). Forces on both grains of a pair
 * go to out. */
static inline __attribute__((always_inline)) void pair_loop(struct sim *restrict s, int t, struct force_out *o,
                                                            const int model, const int cohesive)
{
    struct batch b;
    const int64_t nq = s->near_n[t];
    int64_t q = 0;
    o->max_overlap = 0;
    o->ncontacts = 0;
    /* On threads, the band (the next thread's grains split_row[t + 1] <= j < split_band[t], which its rows
     * reach near their end: z-sorted) is prefetched from the start, two grain lines (8 grains each) per
     * batch: its lines come from the other core at every step (sim.c's views), and this hides that trip
     * behind the batches before (docs/performance.md, session 14: +2-3% on two far vCPUs). */
    int g = 0, gend = 0;
    if (o->spill && t + 1 < s->split_nt) g = s->split_row[t + 1], gend = s->split_band[t]; /* on threads */
    const struct grain_view *gv = &s->view[t];
    while (q < nq) {
        for (int c = 0; c < 2 && g < gend; c++, g += 8) {
            for (int l = 0; l < 4; l++) __builtin_prefetch(gv->xr + 4 * (size_t)g + 8 * l);
            __builtin_prefetch(gv->vx + g), __builtin_prefetch(gv->vy + g), __builtin_prefetch(gv->vz + g);
            __builtin_prefetch(gv->wx + g), __builtin_prefetch(gv->wy + g), __builtin_prefetch(gv->wz + g);
        }
        int nb = collect(s, t, &q, &b);
        if (nb) batch_flush(s, &b, nb, o, model, cohesive);
    }
}

/* The optional external force (tests, scenes) is part of F so that a_old and a_new both contain it. */
static void add_external_rows(struct sim *s)
{
    const double *e = s->ext;
    for (int i = 0; i < s->nm; i++) {
        double *r = s->f8 + 8 * (size_t)i;
        r[0] += e[3 * i], r[1] += e[3 * i + 1], r[2] += e[3 * i + 2];
    }
}

/* Thread t's rows i0 <= i < i1: its near list rebuilt first when stale (with the reference positions of
 * the grains of those rows: the ones the thread integrates, right after its pair loop in sim.c's fused loop
 * with no barrier between), then the model switch, taken once per call. */
static void pair_rows(struct sim *s, int t, int i0, int i1, int near_ok, struct force_out *o)
{
    if (!near_ok) {
        near_build(s, t, s->nb.start[i0], s->nb.start[i1]);
        near_reference(s, i0, i1);
    }
    const int coh = s->cp.Nc > 0;
    switch (s->cp.model) {
    case MODEL_HOOKE_JKR:
        if (coh) pair_loop(s, t, o, MODEL_HOOKE_JKR, 1);
        else pair_loop(s, t, o, MODEL_HOOKE_JKR, 0);
        break;
    case MODEL_HERTZ_DMT:
        if (coh) pair_loop(s, t, o, MODEL_HERTZ_DMT, 1);
        else pair_loop(s, t, o, MODEL_HERTZ_DMT, 0);
        break;
    default:
        if (coh) pair_loop(s, t, o, MODEL_HOOKE_DMT_HYST, 1);
        else pair_loop(s, t, o, MODEL_HOOKE_DMT_HYST, 0);
        break;
    }
}

/* Split of the rows between nt threads, so that each gets about the same work. A row's cost is its list
 * entries (the pair search) plus SPLIT_W per pair in contact (the law and the accumulation): the contacts
 * cluster in the dense bottom of the flow, so a split by entries alone gave thread 0 two thirds of the
 * work (perf, 10,000 grains). W = 4.5 is the measured cost of a contact relative to an entry (perf:
 * pair loop 42% and search 31% of a serial step at 3.5 entries per contact). The contacts are counted at
 * the positions of the last build (x0, y0, z0, stored in the checkpoint): the split is a function of the
 * list alone, so it is the same after a restart, and the results stay deterministic for a given thread
 * count. Computed once per build. */
#define SPLIT_W 4.5
/* A grain's integration in the same units: 4.4 ns per grain and step against 1.5 ns per unit of the pair
 * loop (one thread, the standard 10,000-grain chute: docs/performance.md, session 14). sim.c's fused loop
 * has each thread integrate its own rows, so the split weighs both. */
#define INTEG_W 2.7

static void row_splits(struct sim *s, int nt)
{
    const struct neigh *nb = &s->nb;
    if (s->split_nt == nt && s->split_build == nb->builds) return;
    const double *x0 = nb->x0, *y0 = nb->y0, *z0 = nb->z0, *r = s->r;
    const int nm = s->nm;
    double *cum = xmalloc(((size_t)nm + 1) * sizeof *cum);
    int *jmax = xmalloc(((size_t)nm + 1) * sizeof *jmax); /* largest mobile j of rows 0 .. i - 1 */
    int *contacts = xmalloc(((size_t)nm + 1) * sizeof *contacts);
    uint8_t *has_frozen = xmalloc((size_t)nm + 1);
    /* per row, on the nt threads (each row by itself: the same values whatever the count): its contacts at
     * the build positions, its largest mobile j (in jmax[i + 1] for now), whether it has a frozen j */
#pragma omp parallel for num_threads(nt) schedule(static)
    for (int i = 0; i < nm; i++) {
        int c = 0, jm = -1, frozen = 0;
        for (int64_t k = nb->start[i]; k < nb->start[i + 1]; k++) {
            const uint32_t e = nb->entry[k];
            const int j = (int)(e & NEIGH_J_MASK), img = (int)(e >> NEIGH_IMG_SHIFT);
            if (j < nm && j > jm) jm = j;
            frozen |= j >= nm;
            const double dx = x0[i] - x0[j] - nb->ox[img], dy = y0[i] - y0[j] - nb->oy[img], dz = z0[i] - z0[j];
            const double rs = r[i] + r[j];
            c += dx * dx + dy * dy + dz * dz < rs * rs;
        }
        contacts[i] = c, has_frozen[i] = (uint8_t)frozen;
        jmax[i + 1] = jm;
    }
    int ffirst = -1, flast = -1; /* the first and the last row with a frozen j */
    double total = 0;
    cum[0] = 0;
    jmax[0] = -1;
    for (int i = 0; i < nm; i++) { /* in row order: the cumulative cost and the running largest j */
        total += (double)(nb->start[i + 1] - nb->start[i]) + SPLIT_W * contacts[i] + INTEG_W;
        cum[i + 1] = total;
        if (jmax[i] > jmax[i + 1]) jmax[i + 1] = jmax[i];
        if (has_frozen[i]) flast = i, ffirst = ffirst < 0 ? i : ffirst;
    }
    free(contacts);
    free(has_frozen);
    equal_shares(cum, nm, nt, s->split_row);
    /* thread t spills the mobile grains split_row[t + 1] <= j < split_band[t] (its rows' j beyond them) */
    for (int t = 0; t < nt; t++) {
        const int e = s->split_row[t + 1], b = jmax[s->split_row[t + 1]] + 1;
        s->split_band[t] = b > e ? b : e;
    }
    /* the frozen grains: written directly by the one thread whose rows touch them (the bottom rows of a
     * z-sorted pile; thread 0 when none does), else spilled by every thread */
    s->split_frozen = ffirst < 0 ? 0 : -1;
    for (int t = 0; t < nt && ffirst >= 0; t++)
        if (s->split_row[t] <= ffirst && flast < s->split_row[t + 1]) s->split_frozen = t;
    free(jmax);
    free(cum);
    s->split_nt = nt;
    s->split_build = nb->builds;
}

/* n zeroed rows of 8 doubles, 64-byte aligned (one cache line each) */
static double *rows_alloc(int n)
{
    const size_t bytes = (size_t)(n > 0 ? n : 1) * 8 * sizeof(double);
    double *p = aligned_alloc(64, bytes);
    if (!p) die(EXIT_FAILURE, "out of memory (%zu bytes)", bytes);
    memset(p, 0, bytes);
    return p;
}

/* Pack positions and radii (x, y, z, R) per grain for the pair search: one cache line per neighbour.
 * pack_alloc sizes xr (and the force rows f8); pack_positions fills grains g0 <= i < g1. */
static void pack_alloc(struct sim *s)
{
    if (s->xr_cap < s->cap) {
        free(s->xr);
        /* 64-byte aligned, as the views' (sim.c): each grain's 32 bytes within one cache line */
        const size_t bytes = ((size_t)s->cap * 4 * sizeof *s->xr + 63) & ~(size_t)63;
        s->xr = aligned_alloc(64, bytes);
        if (!s->xr) die(EXIT_FAILURE, "out of memory (%zu bytes)", bytes);
        s->xr_cap = s->cap;
    }
    if (s->f8_cap < s->cap) {
        free(s->f8);
        s->f8 = rows_alloc(s->cap);
        s->f8_cap = s->cap;
    }
}

void force_views_shared(struct sim *s)
{
    for (int t = 0; t < SIM_THREADS_MAX; t++) s->view[t] = sim_shared_view(s);
}

/* The rows of f8 into fx..tz, and f8 zeroed (sim.h). */
void force_publish(struct sim *s)
{
    double *restrict f8 = s->f8;
    double *restrict fx = s->fx, *restrict fy = s->fy, *restrict fz = s->fz;
    double *restrict tx = s->tx, *restrict ty = s->ty, *restrict tz = s->tz;
    for (int i = 0; i < s->n; i++) {
        const double *r = f8 + 8 * (size_t)i;
        fx[i] = r[0], fy[i] = r[1], fz[i] = r[2], tx[i] = r[3], ty[i] = r[4], tz[i] = r[5];
    }
    memset(f8, 0, (size_t)s->n * 8 * sizeof *f8);
}

static void pack_positions(struct sim *s, int g0, int g1)
{
    double *restrict xr = s->xr;
    const double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z, *restrict r = s->r;
    for (int i = g0; i < g1; i++) xr[4 * i] = x[i], xr[4 * i + 1] = y[i], xr[4 * i + 2] = z[i], xr[4 * i + 3] = r[i];
}

/* Threads (OpenMP, --threads T): the rows are split between the threads (row_splits). Thread t adds the
 * forces of its pairs (i, j), split_row[t] <= i < j (half list), directly into the sim's rows (f8) for i
 * and for the j among its own rows, which no other thread writes; a j beyond its rows (the first rows of the
 * next thread, and the frozen grains) goes to its spill rows tbuf[t]. After a barrier each thread adds
 * the spills, in the fixed order 0, 1, ..., T-1, into the grains of its own rows and into its share of the
 * frozen grains. So the result is deterministic for a given T, and equal to the serial one up to rounding
 * (the spilled contributions of a grain are grouped per thread). The spill is zeroed over its band and the
 * frozen grains only: a few hundred grains instead of every grain. The pair-force record (tests) is serial
 * only. In the one parallel region each thread first packs its share of the grains (then a barrier),
 * unless the integrator already wrote xr (force_evaluate with packed = 1: no barrier). The per-thread parts
 * (force_thread_pairs, force_thread_spills) also serve sim.c's fused loop, which runs many steps in one
 * parallel region. */
void force_threads_begin(struct sim *s, int nt)
{
    pack_alloc(s);
    if (s->tbuf_n < nt || s->tbuf_cap < s->cap) {
        for (int t = 0; t < s->tbuf_n; t++) free(s->tbuf[t]);
        free(s->tbuf);
        s->tbuf_n = nt;
        s->tbuf_cap = s->cap;
        s->tbuf = xmalloc((size_t)s->tbuf_n * sizeof *s->tbuf);
        for (int t = 0; t < s->tbuf_n; t++) s->tbuf[t] = rows_alloc(s->cap);
    }
    row_splits(s, nt);
}

/* The frozen grains thread t writes: all of them (direct) if it owns them, else its share of the spill
 * sums; [*f0, *f1), and whether the frozen grains are spilled. */
static int frozen_share(const struct sim *s, int t, int nt, int *f0, int *f1)
{
    const int nm = s->nm, nf = s->n - nm, fown = s->split_frozen, spill_f = fown < 0;
    *f0 = spill_f ? nm + (int)((int64_t)nf * t / nt) : (fown == t ? nm : s->n);
    *f1 = spill_f ? nm + (int)((int64_t)nf * (t + 1) / nt) : s->n;
    return spill_f;
}

static void zero_rows(double *rows, int g0, int g1)
{
    if (g1 > g0) memset(rows + 8 * (size_t)g0, 0, (size_t)(g1 - g0) * 8 * sizeof *rows);
}

/* rows g0 <= i < g1 of dst += those of src (per component, in this order) */
static void add_rows(double *restrict dst, const double *restrict src, int g0, int g1)
{
    for (size_t k = 8 * (size_t)g0; k < 8 * (size_t)g1; k++) dst[k] += src[k];
}

/* Thread t's zeroing: its share of the frozen grains' rows, its spill band, and with packed = 0 its rows
 * (after force_threads_begin; with packed = 0 the caller packs xr and places a barrier between every
 * thread's zeroing and any thread's pair loop: see force_run). */
void force_thread_zero(struct sim *s, int t, int nt, int packed)
{
    const int r0 = s->split_row[t], r1 = s->split_row[t + 1], band = s->split_band[t];
    int f0, f1;
    const int spill_f = frozen_share(s, t, nt, &f0, &f1);
    zero_rows(s->f8, f0, f1);
    if (!packed) zero_rows(s->f8, r0, r1);
    zero_rows(s->tbuf[t], r1, band);
    if (spill_f) zero_rows(s->tbuf[t], s->nm, s->n);
}

/* Thread t's pair loop over its rows, into the rows s->f8 and its spill rows; near_ok: its near list
 * stands (else it is rebuilt first). Its largest overlap and contact count go to *max_overlap and
 * *ncontacts. */
void force_thread_pairs(struct sim *s, int t, int near_ok, double *max_overlap, int64_t *ncontacts)
{
    const int nm = s->nm, r0 = s->split_row[t], r1 = s->split_row[t + 1], fown = s->split_frozen;
    /* on this thread's stack: the threads' diagnostics in one array would share a cache line, written at
     * every batch */
    struct force_out mine = {
        .f8 = s->f8, .spill = s->tbuf[t], .jend = r1, .jfrozen = fown == t ? nm : s->n, .gv = &s->view[t]};
    pair_rows(s, t, r0, r1, near_ok, &mine);
    *max_overlap = mine.max_overlap;
    *ncontacts = mine.ncontacts;
}

/* After every thread's pair loop (a barrier): the spills, thread order 0 .. T-1 for every grain, into the
 * mobile grains g0 <= i < g1 (any range: each grain's spills are added once, by whichever thread's range
 * holds it, in the same order, so the sums do not depend on the ranges). */
void force_thread_spills_into(struct sim *s, int nt, int g0, int g1)
{
    for (int q = 0; q < nt; q++) {
        const int m0 = g0 > s->split_row[q + 1] ? g0 : s->split_row[q + 1]; /* spilled by q: >= its end */
        const int m1 = g1 < s->split_band[q] ? g1 : s->split_band[q];
        if (m0 < m1) add_rows(s->f8, s->tbuf[q], m0, m1);
    }
}

/* The same for thread t's share of the frozen grains, when they are spilled (nothing otherwise). */
void force_thread_spills_frozen(struct sim *s, int t, int nt)
{
    int f0, f1;
    if (!frozen_share(s, t, nt, &f0, &f1)) return;
    for (int q = 0; q < nt; q++) add_rows(s->f8, s->tbuf[q], f0, f1);
}

/* Both, into thread t's rows and its share of the frozen grains. */
void force_thread_spills(struct sim *s, int t, int nt)
{
    force_thread_spills_into(s, nt, s->split_row[t], s->split_row[t + 1]);
    force_thread_spills_frozen(s, t, nt);
}

static void force_run(struct sim *s, int packed, int publish)
{
    if (s->xr_cap < s->cap) packed = 0;
    pack_alloc(s);
    force_views_shared(s);
    const int nt = s->record ? 1 : sim_threads(s); /* the pair-force record is serial */
    s->nrec = 0;
    const int z0 = packed ? s->nm : 0; /* first grain whose row is still to zero */
    const int near_ok = packed && force_near_stands(s, nt);
    if (!near_ok && s->near_of_build == s->nb.builds) near_writeback(s);
    if (nt == 1) {
        if (!packed) pack_positions(s, 0, s->n);
        zero_rows(s->f8, z0, s->n); /* the mobile rows are zero when packed */
        struct force_out o = {.f8 = s->f8, .jend = s->n, .jfrozen = s->n, .gv = &s->view[0]}; /* every j direct */
        pair_rows(s, 0, 0, s->nm, near_ok, &o);
        s->max_overlap = o.max_overlap;
        s->ncontacts = o.ncontacts;
    } else {
        force_threads_begin(s, nt);
        double mo[SIM_THREADS_MAX];
        int64_t nc[SIM_THREADS_MAX];
#pragma omp parallel num_threads(nt)
        {
            const int t = thread_num();
            if (!packed) pack_positions(s, (int)((int64_t)s->n * t / nt), (int)((int64_t)s->n * (t + 1) / nt));
            force_thread_zero(s, t, nt, packed);
            if (!packed) {
#pragma omp barrier
            }
            force_thread_pairs(s, t, near_ok, &mo[t], &nc[t]);
#pragma omp barrier
            force_thread_spills(s, t, nt);
        }
        force_threads_diag(s, nt, mo, nc);
    }
    force_near_done(s, nt, !near_ok);
    if (s->ext) add_external_rows(s);
    if (publish) force_publish(s);
}

void force_compute(struct sim *s) { force_run(s, 0, 1); }

void force_evaluate(struct sim *s, int packed) { force_run(s, packed, 0); }

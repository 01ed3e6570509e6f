/* force.c: the pair loop, specialised per contact model by always-inline expansion (the switch on the
 * model is taken once per call, never per pair). Method and order of evaluation: contact.h. */
#include "force.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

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

#define PASS_ROW 64 /* entries examined per pass-1 block of a row */

/* Output of one thread's share of the pair loop: where its forces and torques go, its diagnostics. */
struct force_out {
    double *fx, *fy, *fz, *tx, *ty, *tz;
    double max_overlap;
    int64_t ncontacts;
};

/* The pairs of mobile grains i0 <= i < i1 (their half lists). Forces on both grains of a pair go to out. */
static inline __attribute__((always_inline)) void pair_loop(struct sim *restrict s, int i0, int i1,
                                                            struct force_out *o, const int model,
                                                            const int cohesive)
{
    const double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z;
    const double *restrict vx = s->vx, *restrict vy = s->vy, *restrict vz = s->vz;
    const double *restrict wx = s->wx, *restrict wy = s->wy, *restrict wz = s->wz;
    const double *restrict r = s->r, *restrict invm = s->invm;
    double *restrict fx = o->fx, *restrict fy = o->fy, *restrict fz = o->fz;
    double *restrict tx = o->tx, *restrict ty = o->ty, *restrict tz = o->tz;
    const uint32_t *restrict entry = s->nb.entry;
    struct contact_hist *restrict hist = s->nb.hist;
    const int64_t *restrict start = s->nb.start;
    const double *ox = s->nb.ox, *oy = s->nb.oy;
    const double kn = s->cp.kn, ktr = s->cp.kt_ratio, gam = s->cp.gamma_n, mu = s->cp.mu, Nc = s->cp.Nc;
    const double sknc2 = 2.0 * s->cp.sqrt_knNc, dt = s->dt;
    const int record = s->record;
    double max_ov = 0;
    int64_t ncont = 0;

    for (int i = i0; i < i1; i++) {
        const double xi = x[i], yi = y[i], zi = z[i], ri = r[i], invmi = invm[i];
        const double vxi = vx[i], vyi = vy[i], vzi = vz[i], wxi = wx[i], wyi = wy[i], wzi = wz[i];
        double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
        /* Pass 1 (branch-free): find the entries in contact; reset the spring of the others (a contact
         * that opened loses its history). Pass 2 runs the contact law on the compact list only, so the
         * unpredictable "in contact?" test costs no branch misses. */
        int64_t touch[PASS_ROW];
        for (int64_t k0 = start[i]; k0 < start[i + 1]; k0 += PASS_ROW) {
        const int64_t k1 = k0 + PASS_ROW < start[i + 1] ? k0 + PASS_ROW : start[i + 1];
        int nt = 0;
        for (int64_t k = k0; k < k1; k++) {
            const uint32_t e = entry[k];
            const int j = (int)(e & NEIGH_J_MASK), img = (int)(e >> NEIGH_IMG_SHIFT);
            const double dx = xi - x[j] - ox[img], dy = yi - y[j] - oy[img], dz = zi - z[j];
            const double rsum = ri + r[j], r2 = dx * dx + dy * dy + dz * dz;
            const int in = r2 < rsum * rsum;
            const double keep = in ? 1.0 : 0.0;
            hist[k].sx *= keep, hist[k].sy *= keep, hist[k].sz *= keep;
            touch[nt] = k;
            nt += in;
        }
        ncont += nt;
        for (int q = 0; q < nt; q++) {
            const int64_t k = touch[q];
            const uint32_t e = entry[k];
            const int j = (int)(e & NEIGH_J_MASK), img = (int)(e >> NEIGH_IMG_SHIFT);
            const double dx = xi - x[j] - ox[img], dy = yi - y[j] - oy[img], dz = zi - z[j];
            const double rsum = ri + r[j], r2 = dx * dx + dy * dy + dz * dz;
            struct contact_hist *h = &hist[k];
            /* one division serves 1/r and m_eff = 1/(1/m_i + 1/m_j) */
            const double rr = sqrt(r2), sm = invmi + invm[j], q1 = 1.0 / (rr * sm);
            const double inv_r = q1 * sm, meff = q1 * rr, delta = rsum - rr;
            const double nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
            const double rmin = ri < r[j] ? ri : r[j], ov = delta / (2.0 * rmin);
            max_ov = ov > max_ov ? ov : max_ov;
            const double vrx = vxi - vx[j], vry = vyi - vy[j], vrz = vzi - vz[j];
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
            const double wsx = ri * wxi + r[j] * wx[j], wsy = ri * wyi + r[j] * wy[j], wsz = ri * wzi + r[j] * wz[j];
            const double vtx = vrx - vn * nx - (wsy * nz - wsz * ny);
            const double vty = vry - vn * ny - (wsz * nx - wsx * nz);
            const double vtz = vrz - vn * nz - (wsx * ny - wsy * nx);
            double sx = h->sx, sy = h->sy, sz = h->sz;
            const double s2 = sx * sx + sy * sy + sz * sz;
            if (s2 > 0) { /* 1. rotate the spring into the current tangent plane, keeping its length */
                const double sn = sx * nx + sy * ny + sz * nz;
                sx -= sn * nx, sy -= sn * ny, sz -= sn * nz;
                const double p2 = sx * sx + sy * sy + sz * sz;
                if (p2 > 0) {
                    const double scale = sqrt(s2 / p2);
                    sx *= scale, sy *= scale, sz *= scale;
                }
            }
            sx += vtx * dt, sy += vty * dt, sz += vtz * dt; /* 2. accumulate the slip */
            double ftx = -kt * sx, fty = -kt * sy, ftz = -kt * sz;
            const double ft2 = ftx * ftx + fty * fty + ftz * ftz, fmax = mu * fabs(Nel + Nvis);
            if (ft2 > fmax * fmax) { /* 3. Coulomb slider */
                const double scale = fmax / sqrt(ft2);
                ftx *= scale, fty *= scale, ftz *= scale;
                if (kt > 0) sx = -ftx / kt, sy = -fty / kt, sz = -ftz / kt;
            }
            h->sx = sx, h->sy = sy, h->sz = sz;

            /* 4. forces and torques */
            const double Fx = Nn * nx + ftx, Fy = Nn * ny + fty, Fz = Nn * nz + ftz;
            fxi += Fx, fyi += Fy, fzi += Fz;
            fx[j] -= Fx, fy[j] -= Fy, fz[j] -= Fz;
            const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
            txi -= ri * cx, tyi -= ri * cy, tzi -= ri * cz;
            tx[j] -= r[j] * cx, ty[j] -= r[j] * cy, tz[j] -= r[j] * cz;
            if (record) record_pair(s, i, j, Fx, Fy, Fz, dz);
        }
        }
        fx[i] += fxi, fy[i] += fyi, fz[i] += fzi;
        tx[i] += txi, ty[i] += tyi, tz[i] += tzi;
    }
    o->max_overlap = max_ov;
    o->ncontacts = ncont;
}

/* The optional external force (tests, scenes) is part of F so that a_old and a_new both contain it. */
static void add_external(struct sim *s)
{
    const double *e = s->ext;
    for (int i = 0; i < s->nm; i++) s->fx[i] += e[3 * i], s->fy[i] += e[3 * i + 1], s->fz[i] += e[3 * i + 2];
}

/* One thread's rows: the model switch, taken once per call. */
static void pair_rows(struct sim *s, int i0, int i1, struct force_out *o)
{
    const int coh = s->cp.Nc > 0;
    switch (s->cp.model) {
    case MODEL_HOOKE_JKR:
        if (coh) pair_loop(s, i0, i1, o, MODEL_HOOKE_JKR, 1);
        else pair_loop(s, i0, i1, o, MODEL_HOOKE_JKR, 0);
        break;
    case MODEL_HERTZ_DMT:
        if (coh) pair_loop(s, i0, i1, o, MODEL_HERTZ_DMT, 1);
        else pair_loop(s, i0, i1, o, MODEL_HERTZ_DMT, 0);
        break;
    default:
        if (coh) pair_loop(s, i0, i1, o, MODEL_HOOKE_DMT_HYST, 1);
        else pair_loop(s, i0, i1, o, MODEL_HOOKE_DMT_HYST, 0);
        break;
    }
}

/* First row of thread t of nt: rows split so that each thread gets about the same number of list
 * entries (binary search in the CSR offsets). */
static int row_split(const struct sim *s, int t, int nt)
{
    if (t <= 0) return 0;
    if (t >= nt) return s->nm;
    int64_t target = s->nb.nentries * t / nt;
    int lo = 0, hi = s->nm;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (s->nb.start[mid] < target) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

static void zero6(double *const a[6], size_t n)
{
    for (int k = 0; k < 6; k++) memset(a[k], 0, n * sizeof(double));
}

/* Threads (OpenMP, --threads T): thread t computes its rows into private arrays (thread 0 into the sim's
 * own), then the arrays are summed grain by grain in the fixed order 0, 1, ..., T-1. The result is
 * deterministic for a given T and equal to the serial one up to rounding (a grain's contributions are
 * grouped per thread before being added). The pair-force record (tests) is serial only. */
void force_compute(struct sim *s)
{
    const size_t n = (size_t)s->n;
    int nt = (int)s->p.threads;
    if (nt < 1 || s->record || s->nm < 256) nt = 1;
    s->nrec = 0;
    if (nt == 1) {
        double *own[6] = {s->fx, s->fy, s->fz, s->tx, s->ty, s->tz};
        zero6(own, n);
        struct force_out o = {s->fx, s->fy, s->fz, s->tx, s->ty, s->tz, 0, 0};
        pair_rows(s, 0, s->nm, &o);
        s->max_overlap = o.max_overlap;
        s->ncontacts = o.ncontacts;
    } else {
        if (s->tbuf_n < nt - 1 || s->tbuf_cap < s->cap) {
            for (int t = 0; t < s->tbuf_n; t++) free(s->tbuf[t]);
            free(s->tbuf);
            s->tbuf_n = nt - 1;
            s->tbuf_cap = s->cap;
            s->tbuf = xmalloc((size_t)s->tbuf_n * sizeof *s->tbuf);
            for (int t = 0; t < s->tbuf_n; t++) s->tbuf[t] = xmalloc((size_t)s->cap * 6 * sizeof(double));
        }
        struct force_out out[64];
        if (nt > 64) nt = 64;
#pragma omp parallel num_threads(nt)
        {
#ifdef _OPENMP
            int t = omp_get_thread_num();
#else
            int t = 0;
#endif
            struct force_out *o = &out[t];
            if (t == 0) *o = (struct force_out){s->fx, s->fy, s->fz, s->tx, s->ty, s->tz, 0, 0};
            else {
                double *b = s->tbuf[t - 1];
                *o = (struct force_out){b, b + n, b + 2 * n, b + 3 * n, b + 4 * n, b + 5 * n, 0, 0};
            }
            double *mine[6] = {o->fx, o->fy, o->fz, o->tx, o->ty, o->tz};
            zero6(mine, n);
            pair_rows(s, row_split(s, t, nt), row_split(s, t + 1, nt), o);
#pragma omp barrier
            /* reduction over grains, in thread order 1..nt-1 for every grain */
            int g0 = (int)((int64_t)s->n * t / nt), g1 = (int)((int64_t)s->n * (t + 1) / nt);
            for (int q = 1; q < nt; q++) {
                const double *b = s->tbuf[q - 1];
                for (int k = 0; k < 6; k++) {
                    double *dst = (k == 0 ? s->fx : k == 1 ? s->fy : k == 2 ? s->fz : k == 3 ? s->tx : k == 4 ? s->ty : s->tz);
                    const double *src = b + (size_t)k * n;
                    for (int i = g0; i < g1; i++) dst[i] += src[i];
                }
            }
        }
        s->max_overlap = 0;
        s->ncontacts = 0;
        for (int t = 0; t < nt; t++) {
            if (out[t].max_overlap > s->max_overlap) s->max_overlap = out[t].max_overlap;
            s->ncontacts += out[t].ncontacts;
        }
    }
    if (s->ext) add_external(s);
}

/* test_neigh.c: the cell-list Verlet list (neigh.c) against exhaustive searches.
 *
 * For dense and dilute random packings, periodic and open, mono- and polydisperse, with frozen grains
 * (frozen after mobile, frozen-frozen pairs excluded), grains on the periodic faces, a box of exactly three
 * cells, and far outliers in an open box: neigh_build must list exactly the same set of (i, j, image)
 * triples as neigh_brute and as this file's own O(N^2) search (every pair with |r_i - r_j - offset| <
 * R_i + R_j + skin, offset over the 9 periodic images, or only 0 in an open box); each grain's list sorted
 * by j, j > i, no duplicates. The history transfer of a rebuild keeps exactly the springs of the pairs
 * present in both lists (also when a grain wraps through a face and its image code changes) and zeroes new
 * ones. A periodic box narrower than three cells is refused with a message. The list built on 2 and 3
 * threads (rows in parallel, parts concatenated) is the serial one bit for bit, histories included.
 * Units: d. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "neigh.h"
#include "util.h"

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double urand(void) /* xorshift64, uniform in [0, 1) */
{
    rng_state ^= rng_state << 13, rng_state ^= rng_state >> 7, rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

struct packing {
    int n, nm, periodic;
    double Lx, Ly;
    double *x, *y, *z, *r;
};

static void packing_free(struct packing *p)
{
    free(p->x), free(p->y), free(p->z), free(p->r);
}

static struct neigh_input input_of(const struct packing *p)
{
    return (struct neigh_input){p->n, p->nm, p->x, p->y, p->z, p->r, p->periodic, p->Lx, p->Ly, 1};
}

/* n grains, nfrozen of them (the last) in a base layer z in [0, 1); the others uniform in the box
 * [0, Lx) x [0, Ly) x [0, H); radii uniform in [rmin, rmax]. */
static struct packing make_packing(int n, int nfrozen, int periodic, double Lx, double Ly, double H, double rmin,
                                   double rmax)
{
    struct packing p = {n, n - nfrozen, periodic, Lx, Ly, NULL, NULL, NULL, NULL};
    p.x = xmalloc((size_t)n * sizeof(double)), p.y = xmalloc((size_t)n * sizeof(double));
    p.z = xmalloc((size_t)n * sizeof(double)), p.r = xmalloc((size_t)n * sizeof(double));
    for (int i = 0; i < n; i++) {
        p.x[i] = Lx * urand(), p.y[i] = Ly * urand();
        p.z[i] = i >= p.nm ? urand() : 1 + (H - 1) * urand();
        p.r[i] = rmin + (rmax - rmin) * urand();
    }
    return p;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* This file's own exhaustive search: sorted keys (i << 32 | entry). */
static int64_t own_search(const struct packing *p, double skin, uint64_t **out)
{
    int64_t cnt = 0, cap = 1024;
    uint64_t *k = xmalloc((size_t)cap * sizeof *k);
    int ns = p->periodic ? 1 : 0;
    for (int i = 0; i < p->nm; i++)
        for (int j = i + 1; j < p->n; j++)
            for (int sx = -ns; sx <= ns; sx++)
                for (int sy = -ns; sy <= ns; sy++) {
                    double dx = p->x[i] - (p->x[j] + sx * p->Lx), dy = p->y[i] - (p->y[j] + sy * p->Ly);
                    double dz = p->z[i] - p->z[j], cut = p->r[i] + p->r[j] + skin;
                    if (dx * dx + dy * dy + dz * dz >= cut * cut) continue;
                    if (cnt == cap) k = xrealloc(k, (size_t)(cap *= 2) * sizeof *k);
                    uint32_t img = (uint32_t)((sx + 1) * 3 + (sy + 1));
                    k[cnt++] = (uint64_t)i << 32 | ((uint32_t)j | img << NEIGH_IMG_SHIFT);
                }
    qsort(k, (size_t)cnt, sizeof *k, cmp_u64);
    *out = k;
    return cnt;
}

/* Keys of the built list, after checking its per-grain invariants (sorted by j, j > i, j < n). */
static int64_t list_keys(const struct neigh *nb, const struct packing *p, uint64_t **out, int *bad)
{
    int64_t cnt = nb->start[p->nm];
    uint64_t *k = xmalloc((size_t)(cnt ? cnt : 1) * sizeof *k);
    *bad = 0;
    for (int i = 0; i < p->nm; i++)
        for (int64_t e = nb->start[i]; e < nb->start[i + 1]; e++) {
            uint32_t j = nb->entry[e] & NEIGH_J_MASK;
            if ((int)j <= i || (int)j >= p->n) (*bad)++;
            if (e > nb->start[i] && (nb->entry[e - 1] & NEIGH_J_MASK) >= j) (*bad)++;
            k[e] = (uint64_t)i << 32 | nb->entry[e];
        }
    qsort(k, (size_t)cnt, sizeof *k, cmp_u64);
    *out = k;
    return cnt;
}

static void compare_case(const char *name, struct packing *p, double skin)
{
    struct neigh nb;
    neigh_init(&nb, p->nm, p->n, skin);
    struct neigh_input in = input_of(p);
    char *cause = NULL;
    int rc = neigh_build(&nb, &in, &cause);
    CHECK(rc == 0, "%s: neigh_build failed: %s", name, cause ? cause : "?");
    if (rc) {
        free(cause);
        neigh_free(&nb);
        return;
    }
    uint64_t *kb, *kr, *ko;
    int bad;
    int64_t nbuilt = list_keys(&nb, p, &kb, &bad);
    uint32_t *bi, *be;
    int64_t nbrute = neigh_brute(&in, skin, &bi, &be);
    kr = xmalloc((size_t)(nbrute ? nbrute : 1) * sizeof *kr);
    for (int64_t e = 0; e < nbrute; e++) kr[e] = (uint64_t)bi[e] << 32 | be[e];
    qsort(kr, (size_t)nbrute, sizeof *kr, cmp_u64);
    int64_t nown = own_search(p, skin, &ko);
    int same_brute = nbuilt == nbrute && memcmp(kb, kr, (size_t)nbuilt * sizeof *kb) == 0;
    int same_own = nbuilt == nown && memcmp(kb, ko, (size_t)nbuilt * sizeof *kb) == 0;
    int64_t frozen_pairs = 0, image_pairs = 0;
    for (int64_t e = 0; e < nbuilt; e++) {
        if ((int)(kb[e] & NEIGH_J_MASK) >= p->nm) frozen_pairs++;
        if (((kb[e] & 0xffffffffu) >> NEIGH_IMG_SHIFT) != 4) image_pairs++;
    }
    CHECK(bad == 0, "%s: %d list entries break the j > i / sorted-by-j invariants", name, bad);
    CHECK(same_brute, "%s: neigh_build %lld pairs vs neigh_brute %lld: sets differ", name, (long long)nbuilt,
          (long long)nbrute);
    CHECK(same_own, "%s: neigh_build %lld pairs vs own search %lld: sets differ", name, (long long)nbuilt,
          (long long)nown);
    printf("%s neighbours, %s: %lld pairs (%lld with a frozen grain, %lld through an image) = brute %lld = own %lld\n",
           bad == 0 && same_brute && same_own ? "ok  " : "FAIL", name, (long long)nbuilt, (long long)frozen_pairs,
           (long long)image_pairs, (long long)nbrute, (long long)nown);
    free(kb), free(kr), free(ko), free(bi), free(be);
    neigh_free(&nb);
}

static void test_sets(void)
{
    struct packing p;
    p = make_packing(1500, 150, 1, 8, 8, 22, 0.5, 0.5); /* dense (about 1 grain per d^3), monodisperse */
    compare_case("dense periodic monodisperse + 150 frozen", &p, 0.1);
    packing_free(&p);
    p = make_packing(1500, 150, 1, 8, 8, 22, 0.4, 0.6);
    compare_case("dense periodic polydisperse + 150 frozen", &p, 0.1);
    packing_free(&p);
    p = make_packing(1500, 150, 0, 8, 8, 22, 0.4, 0.6);
    compare_case("dense open polydisperse + 150 frozen", &p, 0.1);
    packing_free(&p);
    p = make_packing(300, 40, 1, 20, 14, 20, 0.4, 0.6); /* dilute, Lx != Ly */
    compare_case("dilute periodic (20 x 14) + 40 frozen", &p, 0.3);
    packing_free(&p);
    p = make_packing(300, 0, 0, 20, 20, 20, 0.4, 0.6);
    compare_case("dilute open, no frozen", &p, 0.1);
    packing_free(&p);
    /* exactly three cells across (cell side 2 R_max + skin = 1.3): L = 3.9 + a little */
    p = make_packing(200, 20, 1, 3.95, 3.95, 10, 0.4, 0.6);
    compare_case("periodic box of three cells", &p, 0.1);
    packing_free(&p);
    /* grains within 1e-3 of the faces, so most pairs go through an image */
    p = make_packing(400, 0, 1, 10, 10, 6, 0.5, 0.5);
    for (int i = 0; i < p.n; i++) {
        double u = urand();
        if (i % 2) p.x[i] = u < 0.5 ? 1e-3 * u : 10 - 1e-3 * u;
        else p.y[i] = u < 0.5 ? 1e-3 * u : 10 - 1e-3 * u;
    }
    compare_case("periodic, grains on the faces", &p, 0.1);
    packing_free(&p);
    /* open box with far outliers (coarsened cells) */
    p = make_packing(500, 50, 0, 10, 10, 10, 0.4, 0.6);
    p.z[0] = 1e4, p.x[1] = -500, p.y[2] = 3e3, p.x[3] = p.x[4] + 0.3, p.y[3] = p.y[4], p.z[3] = p.z[4];
    compare_case("open box with far outliers", &p, 0.1);
    packing_free(&p);
    /* nothing but frozen grains and one mobile one in the middle of them */
    p = make_packing(101, 100, 1, 8, 8, 3, 0.5, 0.5);
    p.z[0] = 0.9;
    compare_case("one mobile grain on a frozen bed", &p, 0.1);
    packing_free(&p);
}

/* History transfer: every entry of the first build gets a spring that encodes (i, j); grains then move by
 * less than skin/2 (some pairs enter, some leave), a few wrap through the x face (image code changes);
 * after the rebuild, pairs in both lists keep their spring, new pairs start at 0. */
static void test_history(void)
{
    const double skin = 0.2;
    struct packing p = make_packing(800, 80, 1, 8, 8, 12, 0.45, 0.55);
    for (int i = 0; i < 40; i++) p.x[i] = 0.02 * urand(); /* close to the x = 0 face */
    struct neigh nb;
    neigh_init(&nb, p.nm, p.n, skin);
    struct neigh_input in = input_of(&p);
    char *cause = NULL;
    if (neigh_build(&nb, &in, &cause)) {
        CHECK(0, "history: first build failed: %s", cause);
        return;
    }
    /* old pairs, for lookup */
    int64_t nold = nb.start[p.nm];
    uint64_t *old = xmalloc((size_t)nold * sizeof *old);
    for (int i = 0; i < p.nm; i++)
        for (int64_t e = nb.start[i]; e < nb.start[i + 1]; e++) {
            uint32_t j = nb.entry[e] & NEIGH_J_MASK;
            nb.hist[e] = (struct contact_hist){i + 1.0, j + 1.0, 0.5};
            old[e] = (uint64_t)i << 32 | j;
        }
    qsort(old, (size_t)nold, sizeof *old, cmp_u64);
    for (int i = 0; i < p.nm; i++) {
        p.x[i] += 0.09 * (urand() - 0.5), p.y[i] += 0.09 * (urand() - 0.5), p.z[i] += 0.09 * (urand() - 0.5);
        if (i < 40) p.x[i] -= 0.03; /* through the face */
        if (p.x[i] < 0) p.x[i] += p.Lx;
        if (p.x[i] >= p.Lx) p.x[i] -= p.Lx;
        if (p.y[i] < 0) p.y[i] += p.Ly;
        if (p.y[i] >= p.Ly) p.y[i] -= p.Ly;
    }
    if (neigh_build(&nb, &in, &cause)) {
        CHECK(0, "history: rebuild failed: %s", cause);
        return;
    }
    int64_t kept = 0, fresh = 0, wrong = 0, wrapped_kept = 0;
    for (int i = 0; i < p.nm; i++)
        for (int64_t e = nb.start[i]; e < nb.start[i + 1]; e++) {
            uint32_t j = nb.entry[e] & NEIGH_J_MASK;
            uint64_t key = (uint64_t)i << 32 | j;
            const struct contact_hist *h = &nb.hist[e];
            if (bsearch(&key, old, (size_t)nold, sizeof *old, cmp_u64)) {
                if (h->sx != i + 1.0 || h->sy != j + 1.0 || h->sz != 0.5) wrong++;
                kept++;
                if (i < 40 && (nb.entry[e] >> NEIGH_IMG_SHIFT) != 4) wrapped_kept++;
            } else {
                if (h->sx != 0 || h->sy != 0 || h->sz != 0) wrong++;
                fresh++;
            }
        }
    CHECK(wrong == 0 && kept > 1000 && fresh > 10 && wrapped_kept > 10,
          "history transfer: %lld wrong, %lld kept, %lld new, %lld kept through an image", (long long)wrong,
          (long long)kept, (long long)fresh, (long long)wrapped_kept);
    printf("%s history transfer at a rebuild: %lld springs kept (%lld of grains that wrapped), %lld new pairs "
           "zeroed, %lld wrong\n",
           wrong == 0 ? "ok  " : "FAIL", (long long)kept, (long long)wrapped_kept, (long long)fresh, (long long)wrong);
    free(old);
    neigh_free(&nb);
    packing_free(&p);
}

/* Threads: two lists, one built serially and one on T threads, through a build, a history-carrying rebuild
 * after the grains moved, equal entry for entry (j, image, spring, and the derived live flag and row) and
 * row for row. */
static void test_threads(int threads)
{
    const double skin = 0.2;
    struct packing p = make_packing(3000, 300, 1, 10, 10, 20, 0.4, 0.6);
    struct neigh a, b;
    neigh_init(&a, p.nm, p.n, skin);
    neigh_init(&b, p.nm, p.n, skin);
    struct neigh_input ia = input_of(&p), ib = input_of(&p);
    ib.threads = threads;
    char *cause = NULL;
    int64_t diff = 0, checked = 0;
    for (int round = 0; round < 2; round++) {
        if (neigh_build(&a, &ia, &cause) || neigh_build(&b, &ib, &cause)) {
            CHECK(0, "threads: build failed: %s", cause);
            break;
        }
        diff += a.nentries != b.nentries;
        for (int i = 0; i <= p.nm; i++) diff += a.start[i] != b.start[i];
        for (int64_t e = 0; e < a.nentries && e < b.nentries; e++, checked++) {
            diff += a.entry[e] != b.entry[e];
            diff += memcmp(&a.hist[e], &b.hist[e], sizeof a.hist[e]) != 0;
            diff += a.live[e] != b.live[e] || a.row[e] != b.row[e]; /* derived per thread in b */
            if (round == 0) { /* springs to carry through the rebuild */
                const struct contact_hist h = {urand(), urand(), urand()};
                a.hist[e] = b.hist[e] = h;
            }
        }
        for (int i = 0; i < p.nm; i++) {
            p.x[i] = fmod(p.x[i] + 0.09 * (urand() - 0.5) + p.Lx, p.Lx);
            p.y[i] = fmod(p.y[i] + 0.09 * (urand() - 0.5) + p.Ly, p.Ly);
            p.z[i] += 0.09 * (urand() - 0.5);
        }
    }
    CHECK(diff == 0 && checked > 10000, "threads %d: %lld differences over %lld entries (2 builds)", threads,
          (long long)diff, (long long)checked);
    printf("%s neigh_build on %d threads = serial, build and rebuild: %lld entries, %lld differences\n",
           diff == 0 ? "ok  " : "FAIL", threads, (long long)checked, (long long)diff);
    neigh_free(&a);
    neigh_free(&b);
    packing_free(&p);
}

/* A periodic box with fewer than three cells across is refused (-1) with a message naming the axis. */
static void test_small_box(void)
{
    struct packing p = make_packing(20, 0, 1, 3.0, 8, 4, 0.5, 0.5);
    struct neigh nb;
    neigh_init(&nb, p.nm, p.n, 0.1);
    struct neigh_input in = input_of(&p);
    char *cause = NULL;
    int rc = neigh_build(&nb, &in, &cause);
    CHECK(rc == -1 && cause && strstr(cause, "Lx") && strstr(cause, "too small"),
          "small periodic box: rc %d, cause '%s'", rc, cause ? cause : "(none)");
    if (rc == -1 && cause) printf("ok   a 3.0 d periodic box is refused: %s\n", cause);
    free(cause);
    neigh_free(&nb);
    packing_free(&p);
}

int main(void)
{
    double t0 = wall_seconds();
    test_sets();
    test_history();
    test_small_box();
    test_threads(2);
    test_threads(3);
    printf("time: %.2f s\n", wall_seconds() - t0);
    return test_report();
}

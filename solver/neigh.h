/* neigh.h: cell lists plus a Verlet neighbour list with a skin, and the contact history that lives on it.
 *
 * The list is a half list in CSR form: for each mobile grain i, start[i] .. start[i+1]-1 index entries
 * with j > i (mobile) or j frozen (frozen grains come after the mobile ones, so j > i holds too), sorted by
 * j, for every pair closer than R_i + R_j + skin at the time of the build. Frozen-frozen pairs are never
 * listed. Each entry packs j and its periodic image code: entry = j | (img << NEIGH_IMG_SHIFT); the image
 * offset of j is (ox[img], oy[img]), so the branch vector is r_i - r_j - (ox, oy).
 *
 * The list is rebuilt when some mobile grain has moved more than skin/2 since the last build (then no pair
 * can have come into contact unseen). Rebuilding carries the history (contact_hist) of every pair present
 * in both lists: the sorted per-i lists are merged, so the cost is linear. Building is O(N): counting sort of
 * the grains into cells of side >= 2 R_max + skin, a copy of (x, y, z, R) in cell order, and a 27-cell
 * stencil that reads each cell's candidates j > i sequentially from that copy, branch-free.
 * Service module over the visible struct; the caller owns the grain arrays. */
#ifndef COHESIM_NEIGH_H
#define COHESIM_NEIGH_H
#include <stdint.h>

#include "contact.h"

#define NEIGH_IMG_SHIFT 28
#define NEIGH_J_MASK ((1u << NEIGH_IMG_SHIFT) - 1u)

struct neigh {
    int nm;                     /* mobile grains: rows of the list (fixed at neigh_init) */
    int64_t nentries, cap;
    uint32_t *entry;            /* j | img << 28 */
    struct contact_hist *hist;  /* parallel to entry */
    int64_t *start;             /* nm + 1 */
    double ox[9], oy[9];        /* image offsets */
    /* derived per entry (neigh_derive): 1 whenever the entry's spring may be non-zero (invariant:
     * hist[k] != 0 implies live[k] = 1), so the pair loop resets only the springs of contacts that just
     * opened */
    uint8_t *live;
    int32_t *row; /* derived per entry: its grain i (start[i] <= k < start[i+1]), so that the pair search is
                     one flat loop over the entries, without a short inner loop per grain */
    int64_t derived_cap;
    double skin;
    /* positions at the last build, for the displacement test */
    double *x0, *y0, *z0;
    int64_t builds;
    /* scratch (cells, old list for history transfer) */
    int *cell_of, *cell_start, *cell_list;
    double *cell_xr; /* (x, y, z, R) of cell_list[q] at 4 q: the candidates in cell order */
    int ncells_cap;
    uint32_t *old_entry;
    struct contact_hist *old_hist;
    int64_t *old_start;
    int64_t old_cap;
};

struct neigh_input {
    int n, nm;
    const double *x, *y, *z, *r;
    int periodic;
    double Lx, Ly;
    int threads; /* rows built in parallel when > 1, at most 64 (the list is the same whatever the count) */
};

void neigh_init(struct neigh *nb, int nm_cap, int n_cap, double skin);
void neigh_free(struct neigh *nb);
/* Build the list for the current positions, carrying history from the previous list. Returns 0, or -1
 * with *cause when the periodic box is too small for the cell stencil (fewer than 3 cells across). */
int neigh_build(struct neigh *nb, const struct neigh_input *in, char **cause);
/* Recompute live[] from hist[] and row[] from start[] (after a build, a permutation, a checkpoint load). */
void neigh_derive(struct neigh *nb);
/* Renumber the mobile grains: new_of_old[i] is the new index of old grain i (frozen grains map to
 * themselves). Rewrites the current list into the new numbering, keeping only the pairs with a live
 * tangential spring (the others carry no state), so that the next neigh_build carries every history. */
void neigh_permute(struct neigh *nb, int nm, const int *new_of_old);
/* Reference O(N^2) search for tests: fills (i, j, img) triples of every pair closer than R_i + R_j + skin
 * (same rules as neigh_build). Returns the count; *out is allocated. */
int64_t neigh_brute(const struct neigh_input *in, double skin, uint32_t **out_i, uint32_t **out_entry);

#endif

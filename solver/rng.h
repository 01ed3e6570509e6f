/* rng.h: xoshiro256** pseudo-random numbers (Blackman & Vigna 2018, "Scrambled linear pseudorandom number
 * generators"), seeded through splitmix64. Visible struct: its four words are the whole state, saved in the
 * checkpoint so a restart draws the same numbers. Deterministic across machines (integer arithmetic only). */
#ifndef COHESIM_RNG_H
#define COHESIM_RNG_H
#include <stdint.h>

struct rng {
    uint64_t s[4];
};

/* splitmix64 step: used to derive seeds, e.g. rng_mix(seed ^ rng_mix(id)) for per-grain streams. */
uint64_t rng_mix(uint64_t x);
void rng_seed(struct rng *r, uint64_t seed);
uint64_t rng_next(struct rng *r);
/* uniform double in [0, 1) with 53 random bits. */
double rng_uniform(struct rng *r);
/* standard normal deviate (Box-Muller, one value per call; deterministic). */
double rng_normal(struct rng *r);

#endif

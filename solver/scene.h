/* scene.h: the scenes of `dem` and the ordered list of scalar results they produce.
 *
 * A scene builds its own sim (box, grains, duration), runs it, and fills a `results` list whose entries
 * become summary.yaml keys and result.h5 root attributes, in order. Each scene models only what it needs:
 * the collision has no box, no gravity and no base; the flow scenes compute only the outputs they report. */
#ifndef COHESIM_SCENE_H
#define COHESIM_SCENE_H
#include <stdint.h>

#include "params.h"

struct sim;

struct result_kv {
    char key[40];
    int is_text;
    double value;
    char text[64];
};

struct results {
    int n;
    struct result_kv kv[64];
};

void results_add(struct results *r, const char *key, double value);
void results_add_text(struct results *r, const char *key, const char *text);
/* Value of a key, NAN when absent. */
double results_get(const struct results *r, const char *key);

/* Binary collision (scene "collision"): two grains of diameters d1, d2, no gravity, approaching with
 * relative normal speed v at impact parameter b; contact onset at a random phase of the step grid drawn
 * from --seed. */
struct collision_out {
    double restitution;  /* rebound over impact relative normal speed; 0 when stuck */
    double contact_time; /* from first touch to separation, interpolated to the zero crossing of delta */
    double max_overlap;  /* largest delta, d */
    int stuck;           /* the contact never reopened within t-max */
    double tangential_restitution; /* -v_t'/v_t of the contact points (oblique impacts; 0 head-on) */
    int64_t steps;
    double dt;
};
int scene_collision(const struct params *p, struct collision_out *out, char **cause);

/* The collision run as `dem collision` reports it: scene_collision, then its summary keys into res. */
int scene_collision_results(const struct params *p, struct results *res, char **cause);

#endif

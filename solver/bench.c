/* bench.c: `dem bench`: the standard chute of the engine benchmark (make bench). Builds the flow geometry
 * of flow.h with the incline parameters, runs --t-collapse (d/g)^1/2 at --theta to reach a developed
 * flowing state, then times --t-avg (d/g)^1/2 and prints YAML: particle-steps per second (mobile grains x
 * steps / wall time of the timed part), contacts per mobile grain, kinetic energy per grain, neighbour-list
 * builds, and peak memory (VmHWM). Nothing is written to disk. */
#include "bench.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flow.h"
#include "sim.h"
#include "util.h"

static long peak_rss_kb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (!f) return -1;
    char line[256];
    long kb = -1;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "VmHWM:", 6) == 0) sscanf(line + 6, "%ld", &kb);
    fclose(f);
    return kb;
}

int bench_chute(const struct params *p)
{
    char *cause = NULL;
    struct sim *s = sim_create(p);
    flow_build(s);
    s->sort_every = 20;
    sim_set_theta(s, p->theta);
    int rc = sim_prepare(s, &cause);
    if (rc) {
        fprintf(stderr, "dem: %s\n", cause);
        return rc;
    }
    int64_t warm = (int64_t)ceil(p->t_collapse / s->dt), timed = (int64_t)ceil(p->t_avg / s->dt);
    double t0 = wall_seconds();
    rc = sim_run(s, warm);
    double t1 = wall_seconds();
    int64_t builds0 = s->nb.builds;
    double c1 = cpu_seconds();
    if (!rc) rc = sim_run(s, timed);
    double t2 = wall_seconds(), c2 = cpu_seconds();
    if (rc) {
        fprintf(stderr, "dem: %s\n", s->error);
        sim_destroy(s);
        return rc;
    }
    double ps = (double)s->nm * (double)timed / (t2 - t1);
    printf("# dem bench: standard chute (units d, (d/g)^1/2, m g)\n");
    printf("n_mobile: %d\nn_base: %d\ntheta: %g\nkn: %g\nQ: %g\nNc: %g\nmu: %g\ndt: %.6g\nskin: %g\n", s->nm,
           s->n - s->nm, p->theta, p->kn, p->Q, p->Nc, p->mu, s->dt, p->skin);
    printf("warm_steps: %lld\nwarm_wall_s: %.3f\ntimed_steps: %lld\ntimed_wall_s: %.3f\n", (long long)warm,
           t1 - t0, (long long)timed, t2 - t1);
    printf("particle_steps_per_s: %.4g\nns_per_particle_step: %.2f\n", ps, 1e9 / ps);
    printf("timed_cpu_s: %.3f\nparticle_steps_per_cpu_s: %.4g\n", c2 - c1, (double)s->nm * (double)timed / (c2 - c1));
    printf("contacts_per_grain: %.3f\nneighbours_per_grain: %.3f\n", 2.0 * s->ncontacts / s->nm,
           (double)s->nb.nentries / s->nm);
    printf("ke_per_grain: %.5g\nrebuilds_timed: %lld\npeak_rss_kb: %ld\n", s->ke_last / s->nm,
           (long long)(s->nb.builds - builds0), peak_rss_kb());
    sim_destroy(s);
    return 0;
}

/* bench.c: `dem bench`: the standard chute of the engine benchmark (make bench). Builds the flow geometry
 * of flow.h with the incline parameters, runs --t-collapse (d/g)^1/2 at --theta to reach a developed
 * flowing state, then times --t-avg (d/g)^1/2 and prints YAML: particle-steps per second (mobile grains x
 * steps / wall time of the timed part), contacts per mobile grain, kinetic energy per grain, neighbour-list
 * builds, and peak memory (VmHWM). Nothing is written to disk. With --lammps-data FILE the grains (and
 * velocities) come from a LAMMPS data file instead, e.g. the developed state of bench/lammps.sh, so both
 * engines are timed from the same state. */
#include "bench.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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

/* Read a LAMMPS data file (atom_style sphere: "id type diameter density x y z [ix iy iz]", optional
 * Velocities "id vx vy vz wx wy wz"); type 2 is the frozen base. Mobile grains are added first, in file
 * order, then the base. The box footprint becomes Lx, Ly (periodic). Returns 0 or -1 with *cause. */
static int read_lammps_data(struct sim *s, const char *path, char **cause)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        *cause = xasprintf("%s: cannot open: %m", path);
        return -1;
    }
    char line[512];
    long natoms = 0;
    double xlo = 0, xhi = 0, ylo = 0, yhi = 0;
    int section = 0; /* 1 atoms, 2 velocities */
    long cap = 0, na = 0, nv = 0;
    double *rows = NULL; /* per atom: id type d x y z vx vy vz wx wy wz */
    while (fgets(line, sizeof line, f)) {
        char *h = strchr(line, '#');
        int is_atoms = strncmp(line, "Atoms", 5) == 0, is_vel = strncmp(line, "Velocities", 10) == 0;
        if (h && !is_atoms) *h = '\0';
        if (is_atoms) { section = 1; continue; }
        if (is_vel) { section = 2; continue; }
        if (isalpha((unsigned char)line[0])) { section = 0; continue; }
        double a[10];
        if (section == 0) {
            if (strstr(line, "atoms")) sscanf(line, "%ld", &natoms);
            if (strstr(line, "xlo")) sscanf(line, "%lf %lf", &xlo, &xhi);
            if (strstr(line, "ylo")) sscanf(line, "%lf %lf", &ylo, &yhi);
            if (natoms > 0 && !rows) cap = natoms, rows = xcalloc((size_t)cap * 12, sizeof *rows);
        } else if (section == 1 && sscanf(line, "%lf %lf %lf %lf %lf %lf %lf", &a[0], &a[1], &a[2], &a[3], &a[4],
                                          &a[5], &a[6]) == 7) {
            if (na >= cap) break;
            double *r = rows + 12 * na++;
            r[0] = a[0], r[1] = a[1], r[2] = a[2], r[3] = a[4], r[4] = a[5], r[5] = a[6];
        } else if (section == 2 && sscanf(line, "%lf %lf %lf %lf %lf %lf %lf", &a[0], &a[1], &a[2], &a[3], &a[4],
                                          &a[5], &a[6]) == 7) {
            for (long k = 0; k < na; k++) /* ids are usually in order: fast path first */
                if (rows[12 * ((nv + k) % na)] == a[0]) {
                    double *r = rows + 12 * ((nv + k) % na);
                    for (int c = 0; c < 6; c++) r[6 + c] = a[1 + c];
                    break;
                }
            nv++;
        }
    }
    fclose(f);
    if (na == 0 || na != natoms) {
        *cause = xasprintf("%s: expected %ld atoms in an \"Atoms # sphere\" section, read %ld", path, natoms, na);
        free(rows);
        return -1;
    }
    s->periodic = 1;
    s->Lx = s->p.Lx = xhi - xlo;
    s->Ly = s->p.Ly = yhi - ylo;
    for (int pass = 0; pass < 2; pass++)
        for (long k = 0; k < na; k++) {
            double *r = rows + 12 * k;
            int frozen = r[1] == 2;
            if (frozen != pass) continue;
            int i = sim_add_grain(s, r[3] - xlo, r[4] - ylo, r[5], r[2], frozen);
            if (!frozen) {
                s->vx[i] = r[6], s->vy[i] = r[7], s->vz[i] = r[8];
                s->wx[i] = r[9], s->wy[i] = r[10], s->wz[i] = r[11];
            }
        }
    free(rows);
    return 0;
}

int bench_chute(const struct params *p, const char *lammps_data)
{
    char *cause = NULL;
    struct sim *s = sim_create(p);
    if (lammps_data) {
        if (read_lammps_data(s, lammps_data, &cause)) {
            fprintf(stderr, "dem: %s\n", cause);
            sim_destroy(s);
            return EXIT_BADINPUT;
        }
    } else flow_build(s);
    s->sort_every = 20;
    sim_sort(s); /* a data file's grains come in its own order; LAMMPS sorts at set-up too (atom_modify) */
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
    int64_t builds0 = s->nb.builds, near0 = s->near_builds;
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
    int64_t near = 0;
    for (int t = 0; t < s->near_nt; t++) near += s->near_n[t];
    printf("near_per_grain: %.3f\n", (double)near / s->nm);
    printf("ke_per_grain: %.5g\nrebuilds_timed: %lld\nnear_rebuilds_timed: %lld\npeak_rss_kb: %ld\n",
           s->ke_last / s->nm, (long long)(s->nb.builds - builds0), (long long)(s->near_builds - near0),
           peak_rss_kb());
    sim_destroy(s);
    return 0;
}

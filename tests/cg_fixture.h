/* cg_fixture.h: a coarse-graining accumulator for tests (header only): kernel k of width c on the grid
 * z0 + i dz, i < nz, over area A, the other settings cg_config_default's. A configuration cg_create refuses
 * ends the test binary (exit 1) with its message: it is a bug of the test, not a result. */
#ifndef COHESIM_CG_FIXTURE_H
#define COHESIM_CG_FIXTURE_H
#include <stdio.h>
#include <stdlib.h>

#include "cg.h"

static inline struct cg *make_cg(enum cg_kernel k, double c, double z0, double dz, int nz, double area)
{
    struct cg_config cfg;
    cg_config_default(&cfg);
    cfg.kernel = k;
    cfg.width = c;
    cfg.z0 = z0;
    cfg.dz = dz;
    cfg.nz = nz;
    cfg.area = area;
    char *cause = NULL;
    struct cg *cg = cg_create(&cfg, &cause);
    if (!cg) {
        printf("cg_create failed: %s\n", cause);
        free(cause);
        exit(1);
    }
    return cg;
}
#endif

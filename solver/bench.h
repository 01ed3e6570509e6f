/* bench.h: the benchmark chute (`dem bench`, see bench.c). */
#ifndef COHESIM_BENCH_H
#define COHESIM_BENCH_H
#include "params.h"
/* lammps_data: NULL (build the chute of flow.h) or a LAMMPS data file to start from. */
int bench_chute(const struct params *p, const char *lammps_data);
#endif

/* bench.h: the benchmark chute (`dem bench`, see bench.c). */
#ifndef COHESIM_BENCH_H
#define COHESIM_BENCH_H
#include "params.h"
int bench_chute(const struct params *p);
#endif

/* run.h: one run of a scene in its run directory: files, signals, checkpoints, exit status. */
#ifndef COHESIM_RUN_H
#define COHESIM_RUN_H
#include "params.h"

/* Start a new run of the scene of p in out_dir (created if missing). Returns the exit status. */
int run_start(const struct params *p, const char *out_dir);
/* Continue a run from out_dir/checkpoint.h5; extra argv may override --t-max. */
int run_resume(const char *out_dir, int argc, char **argv);

#endif

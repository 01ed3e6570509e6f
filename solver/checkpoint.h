/* checkpoint.h: the whole state of a flow run in RUN_DIR/checkpoint.h5 (layout schema/checkpoint-h5.md),
 * written atomically through h5io (temp file, fsync, rename, fsync directory) and read back so that a
 * resumed run continues bit for bit: grains, forces of the last step (the integrator's a_old), the
 * neighbour list with its contact history and build positions, the RNG state, time and step, every
 * parameter (as its exact text) and the scene's state (stage, detectors, series, CG accumulators). */
#ifndef COHESIM_CHECKPOINT_H
#define COHESIM_CHECKPOINT_H

struct flow;

#define CHECKPOINT_LAYOUT "cohesim-checkpoint"
/* 2: window table of 4 columns and series of 6 (mean v_x added); 1 is refused */
#define CHECKPOINT_VERSION 2

/* Write f's state to path. Returns 0 or -1 with *cause (names the path); the old file is then intact. */
int checkpoint_write(struct flow *f, const char *path, char **cause);
/* Read a checkpoint into a new flow. NULL with *cause (names the path and what is wrong). */
struct flow *checkpoint_read(const char *path, char **cause);

#endif

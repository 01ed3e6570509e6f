/* ingest.h: a finished run directory into the database: summary.yaml (libyaml) into results and
 * result_scalars, and (when the file and the HDF5 layout allow) result.h5 profiles into job_profiles.
 * Functions over a struct db handle, called inside the caller's write transaction so that a job becomes
 * `done` in the same commit that stores its results. Re-ingesting replaces the job's rows (idempotent). */
#ifndef SWEEP_INGEST_H
#define SWEEP_INGEST_H
#include "db.h"

/* ingest_summary: 0 on success; 1 when RUN_DIR/summary.yaml is missing or not a flat mapping (the run did
 * not finish: *cause says why); -1 on a database error (message on the handle). */
int ingest_summary(struct db *db, long long job_id, long long attempt_id, const char *run_dir, char **cause);
/* ingest_profiles: the key depth profiles of RUN_DIR/result.h5 (schema/result-h5.md: layout cohesim-result
 * version 1, `complete` = 1, each dataset's fnv1a64 checked) into job_profiles, one row per (quantity, node),
 * NaN stored as NULL. Quantities: v_x, phi, gamma_dot, I, sigma_zz, tau_xz, mu, C_eff, v_rms_x, v_rms_y,
 * v_rms_z (those present). 0 on success (*n rows), 1 when there is nothing usable to read (no result.h5, no
 * /profiles, wrong layout, bad checksum: *cause says which; the job's results stand without profiles), -1 on
 * a database error. */
int ingest_profiles(struct db *db, long long job_id, const char *run_dir, long *n, char **cause);
/* ingest_summary_exists: 1 when RUN_DIR/summary.yaml exists. */
int ingest_summary_exists(const char *run_dir);
#endif

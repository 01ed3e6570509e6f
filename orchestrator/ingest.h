/* ingest.h: a finished run directory into the database: summary.yaml (libyaml) into results and
 * result_scalars, and (when the file and the HDF5 layout allow) result.h5 profiles into job_profiles.
 * Functions over a struct db handle, called inside the caller's write transaction so that a job becomes
 * `done` in the same commit that stores its results. Re-ingesting replaces the job's rows (idempotent). */
#ifndef SWEEP_INGEST_H
#define SWEEP_INGEST_H
#include "db.h"

/* ingest_summary: 0 on success; 1 when RUN_DIR/summary.yaml is missing, not a flat mapping, or garbage
 * (*cause says why, one line, and nothing is stored); -1 on a database error (message on the handle).
 * Garbage: a key the contract requires for the job's scene is missing (schema/dem-cli.md, "Summary keys");
 * a count (n_grains, steps) that is not a whole number >= 0; sim_time, wall_s, particle_steps_per_s or a
 * collision result that is not a finite number; a measurement (v_s, h_c, phi_bulk, yield_*, theta_start,
 * base_*) that is neither a finite number nor .nan; a flag other than 0 or 1; an empty scene, model or
 * dem_version; a scene other than the job's, or a model other than the one the job asked for. Numbers
 * are plain YAML scalars ("0.5" in quotes is text). Keys outside the contract are not judged. */
int ingest_summary(struct db *db, long long job_id, long long attempt_id, const char *run_dir, char **cause);
/* ingest_profiles: the key depth profiles of RUN_DIR/result.h5 (schema/result-h5.md: layout cohesim-result
 * version 1, `complete` = 1, each dataset's fnv1a64 checked) into job_profiles, one row per (quantity, node),
 * NaN stored as NULL. Quantities: v_x, phi, gamma_dot, I, sigma_zz, tau_xz, mu, C_eff, v_rms_x, v_rms_y,
 * v_rms_z (those present). 0 on success (*n rows); 1 when there is nothing to read (no result.h5, another
 * layout or layout version, no /profiles: *cause says which; the job's results stand without profiles);
 * 2 when the file is damaged (not readable as HDF5, `complete` not 1, /profiles without a readable z, a
 * dataset that is unreadable, not 1-d, of another length than z, or fails its checksum: *cause says which,
 * nothing is stored); -1 on a database error. */
int ingest_profiles(struct db *db, long long job_id, const char *run_dir, long *n, char **cause);
/* ingest_run: a finished run directory in one savepoint: ingest_summary, then ingest_profiles. 0: stored
 * (*warn, when warn is not NULL, says why there are no profiles, e.g. "no result.h5"; else left alone).
 * 1: nothing stored, because summary.yaml is missing or garbage or result.h5 is damaged (*cause, one
 * line). Then, when attempt_id > 0, summary.yaml is moved to RUN_DIR/.sweep/attempt-ID.rejected-summary.yaml:
 * kept as evidence, and out of the way so that a retry runs dem again instead of finding the run
 * "finished". If summary.yaml is missing but that copy exists (the transaction that recorded the
 * rejection did not commit), the copy is judged again, so the same reason is recorded, and 1 is returned.
 * -1: database error. Call inside the caller's write transaction. */
int ingest_run(struct db *db, long long job_id, long long attempt_id, const char *run_dir, char **warn,
               char **cause);
/* ingest_summary_exists: 1 when RUN_DIR/summary.yaml exists. */
int ingest_summary_exists(const char *run_dir);
#endif

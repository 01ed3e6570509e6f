/* slurm.h: the SLURM backend of `sweep run/resume --backend slurm`: the campaign's pending jobs go to the
 * cluster as job arrays (sbatch --array=0-K%N), one array task per job, each running exactly the dem
 * command the local backend would run, under `sweep __shim` (so the run directory gets the same lock,
 * start, exit and log files as a local attempt). docs/slurm.md explains the use; the protocol is:
 *
 *   claim    BEGIN IMMEDIATE: up to MaxArraySize pending jobs -> running, one attempt each ('launching'),
 *            a slurm_arrays row (state 'submitting', a unique job name) and one slurm_tasks row per task;
 *            COMMIT. Then the manifest (one line per task index: attempt id, run dir, threads, dem argv)
 *            and the batch script are written next to the run directories, and sbatch is called.
 *   record   the array's SLURM job id is stored (state 'submitted'). An orchestrator killed between sbatch
 *            and this commit finds the array again by its job name (squeue --name) on resume, or, once the
 *            scheduler forgot it, by the files its tasks left; it never submits an array twice.
 *   compute  a task reads its manifest line, runs the shim (which writes RUN_DIR/.sweep/attempt-ID.exit
 *            atomically), writes RUN_DIR/.sweep/attempt-ID.slurm (the task's own end record) and exits. It
 *            never opens the database. A SIGUSR1 before the time limit (--signal=B:USR1@S) is recorded
 *            as RUN_DIR/.sweep/attempt-ID.walltime and forwarded to dem as SIGTERM (checkpoint, exit 75).
 *   poll     at most once per SWEEP_SLURM_POLL_S seconds (default 10): the end records are read, then one
 *            squeue call lists the tasks of the live arrays. The end record is the ground truth; a task
 *            the scheduler no longer knows, without any end record, for three polls, is 'lost' (resumed,
 *            not counted).
 *   finish   classification and ingestion as the local backend (ingest.h): 0 done; 2, 3 failed; 75 after
 *            the walltime signal or a TIMEOUT state 'timeout', after an outside scancel 'stopped', both
 *            counted and resumed (`dem resume RUN_DIR`) in a later array; a job cancelled with
 *            `sweep cancel` has its task scancel'ed and stays cancelled.
 * Only this process (the lease holder) writes the database. A signal to sweep stops the polling and leaves
 * the arrays on the cluster: `sweep resume` adopts them. */
#ifndef SWEEP_SLURM_H
#define SWEEP_SLURM_H
#include <stdio.h>

#include "db.h"

struct slurm_opts {
    const char *dem;         /* absolute path of the solver (on the shared file system) */
    const char *self_exe;    /* this sweep binary: the tasks run its shim */
    const char *dem_version; /* provenance for the attempts */
    const char *partition;   /* NULL: the cluster's default */
    const char *account;     /* NULL: the user's default */
    const char *time_limit;  /* sbatch --time (SLURM syntax: M, M:S, H:M:S, D-H:M); NULL: partition's */
    int throttle;            /* most tasks running at once (array %N and one array at a time); 0: no cap */
    int threads;             /* --threads / --cpus-per-task for jobs without run.threads; >= 1 */
    long long campaign_id;   /* 0: every pending job of the database */
    long long runner_id;     /* the lease holder's row */
    int quiet;
};

/* slurm_available: 0 when sbatch, squeue, scancel and scontrol can be run; -1 with *cause otherwise. */
int slurm_available(char **cause);
/* slurm_run: submit and supervise until no job in scope is pending or running, or a signal (the arrays
 * then stay queued). Returns the RUN_* codes of runner.h. */
int slurm_run(struct db *db, const struct slurm_opts *o);
/* slurm_settings_save / slurm_settings_load: the backend options of the last `--backend slurm` run, kept in
 * the database (table slurm_config) so that `sweep resume` continues with them. load returns 1 and fills
 * the strings (fresh: free them with slurm_settings_free) when the database has them, 0 when it never ran
 * on SLURM, -1 on errors. */
int slurm_settings_save(struct db *db, const struct slurm_opts *o);
int slurm_settings_load(struct db *db, struct slurm_opts *o);
void slurm_settings_free(struct slurm_opts *o);
/* slurm_cancel_jobs: scancel the array tasks of jobs that are now cancelled (after report_cancel). Prints
 * what it did on out; 0, or -1 with *cause. A database that never used SLURM is left alone. */
int slurm_cancel_jobs(struct db *db, FILE *out, char **cause);
/* slurm_status: the arrays and their live tasks (for `sweep status`); nothing when SLURM was never used. */
int slurm_status(struct db *db, FILE *out);
#endif

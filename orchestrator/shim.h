/* shim.h: `sweep __shim`, the small supervisor that runs one dem attempt, and the run-directory files it
 * leaves for the orchestrator (the run directory is the ground truth; the database is the index).
 *
 *   sweep __shim ATTEMPT_ID RUN_DIR THREADS -- DEM ARG...
 *
 * The orchestrator forks, calls setsid() (the shim leads a new session and process group, so a signal
 * to the group reaches the shim and dem, and a terminal's SIGINT reaches neither) and execs the shim. The
 * shim:
 *   1. takes flock(RUN_DIR/.sweep/lock) without closing it in dem: the lock is held while the shim or dem
 *      lives, so no second attempt can ever run in the same directory (exit SHIM_EXIT_BUSY otherwise);
 *   2. writes .sweep/attempt-ID.start (pid, pgid, start time, boot id, host) atomically;
 *   3. forks dem with cwd RUN_DIR, OMP_NUM_THREADS=THREADS, stdout/stderr into .sweep/attempt-ID.out/.err,
 *      default signal dispositions; ignores SIGINT/SIGTERM/SIGHUP itself (they are meant for dem);
 *   4. wait4()s dem and writes .sweep/attempt-ID.exit atomically (status, signal, wall/user/sys, max RSS);
 *   5. exits with dem's status (128 + signal when dem was killed).
 * If the orchestrator dies, the shim and dem live on; a later `sweep resume` reads the exit file or adopts
 * the still running group. */
#ifndef SWEEP_SHIM_H
#define SWEEP_SHIM_H

#define SHIM_EXIT_SETUP 120 /* could not create its files in the run directory */
#define SHIM_EXIT_BUSY 121  /* another process holds the run directory's lock */
#define SHIM_EXIT_EXEC 127  /* dem could not be executed */

struct shim_exit {
    int exited; /* 1: dem exited with code; 0: dem was killed by signal */
    int code;
    int signal;
    int core;
    double wall_s, user_s, sys_s;
    long maxrss_kb;
    double ended_at;
};

struct shim_start {
    int pid, pgid;
    unsigned long long pid_start;
    char boot_id[64];
    char host[256];
    double started_at;
};

int shim_main(int argc, char **argv);
/* shim_file: RUN_DIR/.sweep/attempt-ID.SUFFIX (fresh). */
char *shim_file(const char *run_dir, long long attempt_id, const char *suffix);
/* 0 and *e / *s when the file exists and parses, -1 otherwise. */
int shim_read_exit(const char *run_dir, long long attempt_id, struct shim_exit *e);
int shim_read_start(const char *run_dir, long long attempt_id, struct shim_start *s);
/* shim_dir_busy: 1 when some process holds RUN_DIR/.sweep/lock, 0 when nobody does. */
int shim_dir_busy(const char *run_dir);
#endif

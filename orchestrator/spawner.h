/* spawner.h: a small helper process ("zygote") that forks the shims, so that launching a job costs one fork
 * of a tiny process instead of an exec of the sweep binary (whose start-up, with HDF5 and its ~40 shared
 * libraries, costs more than the rest of a job's scheduling together).
 *
 * Service handle: spawner_start / spawner_stop. spawner_start forks the zygote at once, while sweep is still
 * small: the shims it forks share only that small image. The zygote never touches the database (it is forked
 * before any connection is used by it, closes every descriptor but its two pipes, and runs only shim code).
 * Protocol over two pipes: sweep -> zygote spawn requests; zygote -> sweep fixed-size records (the pid of
 * each spawned shim, then its wait status when it ends). The zygote exits when sweep closes the request pipe
 * or dies (end of file); the shims it started live on, as they would after a kill -9 of sweep. If the zygote
 * is gone, spawner_spawn fails and the caller falls back to fork + exec of the shim. */
#ifndef SWEEP_SPAWNER_H
#define SWEEP_SPAWNER_H
#include <sys/types.h>

struct spawner;

/* spawner_start: NULL with *cause when the zygote cannot be started (the caller then forks and execs). */
struct spawner *spawner_start(char **cause);
/* spawner_spawn: a shim for attempt_id in run_dir (its output to log_path), running argv (dem first) with
 * `threads`. On success *pid is the shim's pid, which leads its own session and process group. -1 with
 * *cause otherwise (the zygote died, or fork failed in it). */
int spawner_spawn(struct spawner *s, long long attempt_id, const char *run_dir, const char *log_path,
                  int threads, char *const argv[], pid_t *pid, char **cause);
/* spawner_fd: readable when an end can be collected with spawner_reap. */
int spawner_fd(const struct spawner *s);
/* spawner_reap: 1 with *pid and *status (as from waitpid) for a shim that ended, 0 when none is waiting,
 * -1 when the zygote is gone (its unreported shims must then be watched through their run directories). */
int spawner_reap(struct spawner *s, pid_t *pid, int *status);
/* spawner_alive: 0 once the zygote is known to be gone. */
int spawner_alive(const struct spawner *s);
void spawner_stop(struct spawner *s);
#endif

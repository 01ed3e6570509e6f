/* atomic.h: crash-safe replacement of a file (service module, no state).
 *
 * Method (the classic temp -> fsync -> rename -> fsync directory sequence, STYLE.md habit 8):
 *   tmp = atomic_begin(final)        a temporary name in the SAME directory as final (rename(2) is atomic
 *                                    only within one file system): "<dir>/.<base>.tmp.<pid>"
 *   ... the caller writes tmp completely (any writer: stdio, HDF5, write(2)) and closes it ...
 *   atomic_commit(tmp, final, &cause) fsync(tmp); rename(tmp, final); fsync(dir)
 * or atomic_abort(tmp) to give up. rename(2) replaces final in one step, so a SIGKILL or power loss at any
 * instant leaves final holding either its old content or the complete new one, never a mixture; the
 * worst a crash leaves behind is a stale "<dir>/.<base>.tmp.<pid>" (see atomic_cleanup_stale).
 *
 * Errors: functions return 0 on success and -1 on failure with a message in *cause (caller frees) that
 * names the path and the system's reason, e.g. "fsync run/.checkpoint.h5.tmp.812: No space left on device",
 * and errno holds that reason (ENOSPC, EACCES, ...) for callers that classify it.
 * On failure before the rename the temporary file is removed and final is untouched. */
#ifndef COHESIM_ATOMIC_H
#define COHESIM_ATOMIC_H
#include <stddef.h>

/* Temporary path for final (fresh memory, caller frees). Nothing is created on disk. */
char *atomic_begin(const char *final_path);
/* Make tmp durable and move it over final (see above). On failure before the rename tmp is unlinked;
 * if only the directory fsync fails, final already holds the new content (not yet durable) and -1 is
 * returned all the same. */
int atomic_commit(const char *tmp, const char *final_path, char **cause);
/* Remove tmp (ignores a missing file). Accepts NULL. */
void atomic_abort(const char *tmp);
/* Whole-file convenience: write n bytes of buf to path atomically (begin, write, commit). */
int atomic_write_file(const char *path, const void *buf, size_t n, char **cause);
/* Remove stale "<dir>/.<base>.tmp.<pid>" files of final whose pid is not a live process on this host
 * (leftovers of a writer killed mid-write). Call it only where this process is the sole writer of final
 * (one solver per run directory): a pid is checked on this host only. Returns the number removed. */
int atomic_cleanup_stale(const char *final_path);

#endif

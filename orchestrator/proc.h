/* proc.h: process helpers for sweep: run a command and capture its output, identify a process across
 * PID reuse and reboots, close inherited descriptors. Service module without state. */
#ifndef SWEEP_PROC_H
#define SWEEP_PROC_H
#include <sys/types.h>

/* proc_capture: run argv[0] (a path, not searched in PATH) with argv, wait for it, collect stdout into
 * *out (fresh, NUL-terminated) and the last 4 KiB of stderr into *err (fresh; may be NULL to discard).
 * *status gets the waitpid status. Returns 0 when the program ran (whatever its status), -1 with *cause
 * when it could not be started. timeout_s > 0 kills it (SIGKILL) after that many seconds. */
int proc_capture(char *const argv[], double timeout_s, char **out, char **err, int *status, char **cause);
/* proc_status_text: "exit 3", "signal 11 (Segmentation fault)": fresh string. */
char *proc_status_text(int status);
/* proc_start_time: field 22 of /proc/PID/stat (clock ticks since boot); 0 when the process is gone. */
unsigned long long proc_start_time(pid_t pid);
/* proc_boot_id: /proc/sys/kernel/random/boot_id into buf (37 bytes), "" when unknown. */
void proc_boot_id(char buf[64]);
/* proc_hostname: gethostname into buf. */
void proc_hostname(char buf[256]);
/* proc_alive: 1 when pid exists and (start != 0) its start time equals start. */
int proc_alive(pid_t pid, unsigned long long start);
/* proc_close_from: close every descriptor >= fd (used between fork and exec). */
void proc_close_from(int fd);
/* proc_self_exe: absolute path of the running binary (fresh), NULL if unknown. */
char *proc_self_exe(void);
#endif

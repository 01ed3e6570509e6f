/* proc.c: see proc.h. */
#include "proc.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include "xalloc.h"

int proc_capture(char *const argv[], double timeout_s, char **out, char **err, int *status, char **cause)
{
    int po[2] = {-1, -1}, pe[2] = {-1, -1};
    struct sbuf bo = {0}, be = {0};
    *out = NULL;
    if (err) *err = NULL;
    if (pipe2(po, O_CLOEXEC) != 0 || pipe2(pe, O_CLOEXEC) != 0) {
        set_cause(cause, "pipe: %s", strerror(errno));
        goto fail;
    }
    pid_t pid = fork();
    if (pid < 0) {
        set_cause(cause, "fork: %s", strerror(errno));
        goto fail;
    }
    if (pid == 0) {
        dup2(po[1], 1);
        dup2(pe[1], 2);
        int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) dup2(devnull, 0);
        proc_close_from(3);
        execv(argv[0], argv);
        fprintf(stderr, "cannot execute %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(po[1]);
    close(pe[1]);
    po[1] = pe[1] = -1;
    double t_end = timeout_s > 0 ? now_mono() + timeout_s : 0;
    int fo = po[0], fe = pe[0];
    po[0] = pe[0] = -1; /* closed below as they reach end of file */
    while (fo >= 0 || fe >= 0) {
        struct pollfd fds[2] = {{fo, POLLIN, 0}, {fe, POLLIN, 0}}; /* poll ignores negative fds */
        int ms = -1;
        if (t_end > 0) {
            double left = t_end - now_mono();
            ms = left > 0 ? (int)(left * 1000) + 1 : 0;
        }
        int r = poll(fds, 2, ms);
        if (r < 0 && errno == EINTR) continue;
        if (r == 0) { /* timed out: kill it, then drain until its pipes close */
            kill(pid, SIGKILL);
            t_end = 0;
            continue;
        }
        char buf[8192];
        if (fo >= 0 && fds[0].revents) {
            ssize_t n = read(fo, buf, sizeof buf);
            if (n > 0) {
                sbuf_addn(&bo, buf, (size_t)n);
            } else if (n == 0 || errno != EINTR) {
                close(fo);
                fo = -1;
            }
        }
        if (fe >= 0 && fds[1].revents) {
            ssize_t n = read(fe, buf, sizeof buf);
            if (n > 0) {
                sbuf_addn(&be, buf, (size_t)n);
                if (be.len > 8192) { /* keep only the tail */
                    memmove(be.s, be.s + be.len - 4096, 4096);
                    be.len = 4096;
                    be.s[be.len] = '\0';
                }
            } else if (n == 0 || errno != EINTR) {
                close(fe);
                fe = -1;
            }
        }
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
    }
    *status = st;
    *out = sbuf_take(&bo);
    if (err)
        *err = sbuf_take(&be);
    else
        sbuf_free(&be);
    return 0;
fail:
    for (int i = 0; i < 2; i++) {
        if (po[i] >= 0) close(po[i]);
        if (pe[i] >= 0) close(pe[i]);
    }
    sbuf_free(&bo);
    sbuf_free(&be);
    return -1;
}

char *proc_status_text(int status)
{
    if (WIFEXITED(status)) return xasprintf("exit %d", WEXITSTATUS(status));
    if (WIFSIGNALED(status))
        return xasprintf("signal %d (%s)%s", WTERMSIG(status), strsignal(WTERMSIG(status)),
                         WCOREDUMP(status) ? ", core dumped" : "");
    return xasprintf("status 0x%x", status);
}

unsigned long long proc_start_time(pid_t pid)
{
    char path[64], buf[1024];
    snprintf(path, sizeof path, "/proc/%d/stat", (int)pid);
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return 0;
    ssize_t n = read(fd, buf, sizeof buf - 1);
    close(fd);
    if (n <= 0) return 0;
    buf[n] = '\0';
    /* the command name (field 2) is in parentheses and may hold spaces: count fields after the last ')' */
    char *p = strrchr(buf, ')');
    if (!p) return 0;
    p++;
    for (int field = 3; field < 22; field++) {
        p = strchr(p + 1, ' ');
        if (!p) return 0;
    }
    return strtoull(p + 1, NULL, 10);
}

void proc_boot_id(char buf[64])
{
    buf[0] = '\0';
    int fd = open("/proc/sys/kernel/random/boot_id", O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    ssize_t n = read(fd, buf, 63);
    close(fd);
    if (n < 0) n = 0;
    buf[n] = '\0';
    char *nl = strchr(buf, '\n');
    if (nl) *nl = '\0';
}

void proc_hostname(char buf[256])
{
    char name[256] = "";
    if (gethostname(name, sizeof name - 1) != 0) snprintf(name, sizeof name, "unknown");
    name[255] = '\0';
    memcpy(buf, name, sizeof name);
}

int proc_alive(pid_t pid, unsigned long long start)
{
    if (pid <= 0) return 0;
    if (kill(pid, 0) != 0 && errno != EPERM) return 0;
    if (!start) return 1;
    return proc_start_time(pid) == start;
}

void proc_close_from(int fd)
{
#ifdef SYS_close_range
    if (syscall(SYS_close_range, (unsigned)fd, ~0U, 0) == 0) return;
#endif
    long max = sysconf(_SC_OPEN_MAX);
    if (max < 0 || max > 65536) max = 65536;
    for (int i = fd; i < max; i++)
        close(i);
}

char *proc_self_exe(void)
{
    char buf[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return NULL;
    buf[n] = '\0';
    return xstrdup(buf);
}

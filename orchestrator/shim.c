/* shim.c: see shim.h. */
#include "shim.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "proc.h"
#include "xalloc.h"

char *shim_file(const char *run_dir, long long attempt_id, const char *suffix)
{
    return xasprintf("%s/.sweep/attempt-%lld.%s", run_dir, attempt_id, suffix);
}

int shim_dir_busy(const char *run_dir)
{
    char *lock = xasprintf("%s/.sweep/lock", run_dir);
    int fd = open(lock, O_RDWR | O_CLOEXEC);
    free(lock);
    if (fd < 0) return 0;
    int busy = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    close(fd); /* releases the probe's lock, if it got it */
    return busy;
}

/* "key value" lines */
static int read_kv(const char *path, int (*fn)(void *ctx, const char *k, const char *v), void *ctx)
{
    char *text = NULL;
    if (read_file(path, &text, NULL) != 0) return -1;
    int n = 0;
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        char *sp = strchr(line, ' ');
        if (!sp) continue;
        *sp = '\0';
        n += fn(ctx, line, sp + 1);
    }
    free(text);
    return n > 0 ? 0 : -1;
}

static int exit_kv(void *ctx, const char *k, const char *v)
{
    struct shim_exit *e = ctx;
    if (!strcmp(k, "exited"))
        e->exited = atoi(v);
    else if (!strcmp(k, "code"))
        e->code = atoi(v);
    else if (!strcmp(k, "signal"))
        e->signal = atoi(v);
    else if (!strcmp(k, "core"))
        e->core = atoi(v);
    else if (!strcmp(k, "wall_s"))
        e->wall_s = atof(v);
    else if (!strcmp(k, "user_s"))
        e->user_s = atof(v);
    else if (!strcmp(k, "sys_s"))
        e->sys_s = atof(v);
    else if (!strcmp(k, "maxrss_kb"))
        e->maxrss_kb = atol(v);
    else if (!strcmp(k, "ended_at"))
        e->ended_at = atof(v);
    else
        return 0;
    return 1;
}

int shim_read_exit(const char *run_dir, long long attempt_id, struct shim_exit *e)
{
    char *p = shim_file(run_dir, attempt_id, "exit");
    memset(e, 0, sizeof *e);
    int rc = read_kv(p, exit_kv, e);
    free(p);
    return rc;
}

static int start_kv(void *ctx, const char *k, const char *v)
{
    struct shim_start *s = ctx;
    if (!strcmp(k, "pid"))
        s->pid = atoi(v);
    else if (!strcmp(k, "pgid"))
        s->pgid = atoi(v);
    else if (!strcmp(k, "pid_start"))
        s->pid_start = strtoull(v, NULL, 10);
    else if (!strcmp(k, "boot_id"))
        snprintf(s->boot_id, sizeof s->boot_id, "%s", v);
    else if (!strcmp(k, "host"))
        snprintf(s->host, sizeof s->host, "%s", v);
    else if (!strcmp(k, "started_at"))
        s->started_at = atof(v);
    else
        return 0;
    return 1;
}

int shim_read_start(const char *run_dir, long long attempt_id, struct shim_start *s)
{
    char *p = shim_file(run_dir, attempt_id, "start");
    memset(s, 0, sizeof *s);
    int rc = read_kv(p, start_kv, s);
    free(p);
    return rc;
}

static double tv_s(struct timeval t)
{
    return (double)t.tv_sec + 1e-6 * (double)t.tv_usec;
}

int shim_main(int argc, char **argv)
{
    /* argv: sweep __shim ID RUN_DIR THREADS -- DEM ARGS... */
    if (argc < 7 || strcmp(argv[5], "--") != 0) {
        fprintf(stderr, "sweep __shim: usage: sweep __shim ATTEMPT_ID RUN_DIR THREADS -- DEM ARG...\n");
        return SHIM_EXIT_SETUP;
    }
    long long id = atoll(argv[2]);
    const char *run_dir = argv[3];
    const char *threads = argv[4];
    char **dem_argv = &argv[6];
    struct sigaction ign = {0};
    ign.sa_handler = SIG_IGN;
    sigaction(SIGINT, &ign, NULL);
    sigaction(SIGTERM, &ign, NULL);
    sigaction(SIGHUP, &ign, NULL);
    sigaction(SIGPIPE, &ign, NULL);

    char *dir = xasprintf("%s/.sweep", run_dir);
    char *lock = xasprintf("%s/lock", dir);
    if (mkdir_p(dir) != 0) {
        fprintf(stderr, "sweep __shim: cannot create %s: %s\n", dir, strerror(errno));
        return SHIM_EXIT_SETUP;
    }
    int lfd = open(lock, O_RDWR | O_CREAT, 0666); /* no O_CLOEXEC: dem inherits and holds the lock too */
    if (lfd < 0) {
        fprintf(stderr, "sweep __shim: cannot open %s: %s\n", lock, strerror(errno));
        return SHIM_EXIT_SETUP;
    }
    int locked = 0;
    for (int i = 0; i < 40 && !locked; i++) { /* a probe by the orchestrator holds it for microseconds */
        if (flock(lfd, LOCK_EX | LOCK_NB) == 0)
            locked = 1;
        else
            usleep(25000);
    }
    if (!locked) {
        fprintf(stderr, "sweep __shim: %s is held by another process\n", lock);
        return SHIM_EXIT_BUSY;
    }
    char host[256], boot[64];
    proc_hostname(host);
    proc_boot_id(boot);
    double t0 = now_mono();
    char *start = xasprintf("pid %d\npgid %d\npid_start %llu\nboot_id %s\nhost %s\nstarted_at %.6f\n",
                            (int)getpid(), (int)getpgrp(), proc_start_time(getpid()), boot, host, now_wall());
    char *start_path = shim_file(run_dir, id, "start");
    if (write_file_replace(start_path, start, strlen(start)) != 0) { /* needed across process crashes only */
        fprintf(stderr, "sweep __shim: cannot write %s: %s\n", start_path, strerror(errno));
        return SHIM_EXIT_SETUP;
    }
    char *out_path = shim_file(run_dir, id, "out"), *err_path = shim_file(run_dir, id, "err");
    int ofd = open(out_path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
    int efd = open(err_path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
    if (ofd < 0 || efd < 0) {
        fprintf(stderr, "sweep __shim: cannot open %s: %s\n", ofd < 0 ? out_path : err_path, strerror(errno));
        return SHIM_EXIT_SETUP;
    }
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "sweep __shim: fork: %s\n", strerror(errno));
        return SHIM_EXIT_SETUP;
    }
    if (pid == 0) {
        struct sigaction dfl = {0};
        dfl.sa_handler = SIG_DFL;
        sigaction(SIGINT, &dfl, NULL);
        sigaction(SIGTERM, &dfl, NULL);
        sigaction(SIGHUP, &dfl, NULL);
        sigaction(SIGPIPE, &dfl, NULL);
        sigset_t none;
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, NULL);
        int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) dup2(devnull, 0);
        dup2(ofd, 1);
        dup2(efd, 2);
        if (chdir(run_dir) != 0) {
            fprintf(stderr, "sweep __shim: cannot enter %s: %s\n", run_dir, strerror(errno));
            _exit(SHIM_EXIT_SETUP);
        }
        setenv("OMP_NUM_THREADS", threads, 1);
        execv(dem_argv[0], dem_argv);
        fprintf(stderr, "sweep: cannot execute %s: %s\n", dem_argv[0], strerror(errno));
        _exit(SHIM_EXIT_EXEC);
    }
    close(ofd);
    close(efd);
    int status = 0;
    struct rusage ru;
    memset(&ru, 0, sizeof ru);
    while (wait4(pid, &status, 0, &ru) < 0) {
        if (errno != EINTR) {
            status = 0xff00; /* cannot happen for our own child; report as exit 255 */
            break;
        }
    }
    double wall = now_mono() - t0;
    struct sbuf b = {0};
    sbuf_addf(&b, "exited %d\ncode %d\nsignal %d\ncore %d\n", WIFEXITED(status) ? 1 : 0,
              WIFEXITED(status) ? WEXITSTATUS(status) : -1, WIFSIGNALED(status) ? WTERMSIG(status) : 0,
              WIFSIGNALED(status) && WCOREDUMP(status) ? 1 : 0);
    sbuf_addf(&b, "wall_s %.6f\nuser_s %.6f\nsys_s %.6f\nmaxrss_kb %ld\nended_at %.6f\n", wall,
              tv_s(ru.ru_utime), tv_s(ru.ru_stime), ru.ru_maxrss, now_wall());
    char *exit_path = shim_file(run_dir, id, "exit");
    /* no fsync: after a power loss a missing exit record only means a retry from the checkpoint, and the
     * orchestrator, if alive, has the same status from waitpid */
    if (write_file_replace(exit_path, b.s, b.len) != 0)
        fprintf(stderr, "sweep __shim: cannot write %s: %s\n", exit_path, strerror(errno));
    sbuf_free(&b);
    /* the lock goes with this process (and dem, already gone) */
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

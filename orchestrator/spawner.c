/* spawner.c: see spawner.h.
 * Request (sweep -> zygote): uint32 length, then length bytes:
 * "ATTEMPT_ID\0RUN_DIR\0LOG\0THREADS\0ARG0\0...". Record (zygote -> sweep): struct rec, written whole
 * (smaller than PIPE_BUF, so never interleaved). */
#include "spawner.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include "proc.h"
#include "shim.h"
#include "xalloc.h"

enum { REC_STARTED = 1, REC_FAILED = 2, REC_EXITED = 3 };

struct rec {
    int32_t type;
    int32_t pid;
    int32_t status; /* REC_EXITED: wait status; REC_FAILED: errno */
    int32_t pad;
};

struct spawner {
    pid_t zygote;
    int req; /* write end of the request pipe */
    int rep; /* read end of the record pipe (non-blocking) */
    int dead;
    struct rec *queue; /* REC_EXITED records read while waiting for a REC_STARTED */
    int nq, cq;
};

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n) {
        ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static int read_all(int fd, void *buf, size_t n)
{
    char *p = buf;
    while (n) {
        ssize_t r = read(fd, p, n);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return -1;
        p += r;
        n -= (size_t)r;
    }
    return 0;
}

/* the shim, in a fresh child of the zygote: same steps as `sweep __shim` after its exec */
static void run_shim(char *blob, size_t len)
{
    char *fields[4096];
    int n = 0;
    for (size_t i = 0; i < len && n < 4095; i++) {
        fields[n++] = blob + i;
        i += strlen(blob + i);
    }
    fields[n] = NULL;
    if (n < 5) _exit(SHIM_EXIT_SETUP);
    setsid();
    int lfd = open(fields[2], O_WRONLY | O_CREAT | O_APPEND, 0666);
    int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    if (lfd >= 0) {
        dup2(lfd, 1);
        dup2(lfd, 2);
    }
    proc_close_from(3);
    /* argv as `sweep __shim ID RUN_DIR THREADS -- DEM ARG...` */
    char **argv = xcalloc((size_t)n + 4, sizeof *argv);
    argv[0] = "sweep";
    argv[1] = "__shim";
    argv[2] = fields[0];
    argv[3] = fields[1];
    argv[4] = fields[3];
    argv[5] = "--";
    for (int i = 4; i < n; i++)
        argv[6 + i - 4] = fields[i];
    _exit(shim_main(6 + n - 4, argv));
}

static void zygote(int req, int rep)
{
    /* signals: SIGCHLD through a signalfd; the terminal's SIGINT and the runner's SIGTERM are not for us */
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGCHLD);
    sigprocmask(SIG_BLOCK, &set, NULL);
    struct sigaction ign = {0};
    ign.sa_handler = SIG_IGN;
    sigaction(SIGINT, &ign, NULL);
    sigaction(SIGTERM, &ign, NULL);
    sigaction(SIGHUP, &ign, NULL);
    sigaction(SIGPIPE, &ign, NULL);
    struct sigaction dfl = {0};
    dfl.sa_handler = SIG_DFL;
    sigaction(SIGCHLD, &dfl, NULL);
    int sfd = signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK);
    for (;;) {
        struct pollfd p[2] = {{req, POLLIN, 0}, {sfd, POLLIN, 0}};
        if (poll(p, sfd >= 0 ? 2 : 1, sfd >= 0 ? -1 : 100) < 0 && errno != EINTR) _exit(0);
        if (p[1].revents & POLLIN) {
            struct signalfd_siginfo si;
            while (read(sfd, &si, sizeof si) == (ssize_t)sizeof si) {
            }
        }
        int st;
        pid_t pid;
        while ((pid = waitpid(-1, &st, WNOHANG)) > 0) {
            struct rec r = {REC_EXITED, pid, st, 0};
            if (write_all(rep, &r, sizeof r) != 0) _exit(0);
        }
        if (p[0].revents & (POLLIN | POLLHUP | POLLERR)) {
            uint32_t len;
            if (read_all(req, &len, sizeof len) != 0 || len > (1u << 24)) _exit(0); /* sweep is gone */
            char *blob = xmalloc(len + 1);
            if (read_all(req, blob, len) != 0) _exit(0);
            blob[len] = '\0';
            pid_t c = fork();
            if (c == 0) {
                sigprocmask(SIG_UNBLOCK, &set, NULL);
                run_shim(blob, len);
            }
            struct rec r = {c > 0 ? REC_STARTED : REC_FAILED, c > 0 ? c : 0, c > 0 ? 0 : errno, 0};
            free(blob);
            if (write_all(rep, &r, sizeof r) != 0) _exit(0);
        }
    }
}

struct spawner *spawner_start(char **cause)
{
    int rq[2], rp[2];
    if (pipe2(rq, O_CLOEXEC) != 0) {
        set_cause(cause, "pipe: %s", strerror(errno));
        return NULL;
    }
    if (pipe2(rp, O_CLOEXEC) != 0) {
        set_cause(cause, "pipe: %s", strerror(errno));
        close(rq[0]);
        close(rq[1]);
        return NULL;
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        set_cause(cause, "fork: %s", strerror(errno));
        close(rq[0]), close(rq[1]), close(rp[0]), close(rp[1]);
        return NULL;
    }
    if (pid == 0) {
        /* keep only the two pipe ends, on fixed descriptors */
        int req = dup(rq[0]), rep = dup(rp[1]);
        if (req < 0 || rep < 0) _exit(0);
        dup2(req, 3);
        dup2(rep, 4);
        proc_close_from(5);
        zygote(3, 4);
        _exit(0);
    }
    close(rq[0]);
    close(rp[1]);
    fcntl(rp[0], F_SETFL, O_NONBLOCK);
    struct spawner *s = xcalloc(1, sizeof *s);
    s->zygote = pid;
    s->req = rq[1];
    s->rep = rp[0];
    return s;
}

int spawner_fd(const struct spawner *s)
{
    return s->rep;
}
int spawner_alive(const struct spawner *s)
{
    return s && !s->dead;
}

/* one record, waiting up to timeout_ms (-1: forever); 1 read, 0 none, -1 zygote gone */
static int read_rec(struct spawner *s, struct rec *r, int timeout_ms)
{
    for (;;) {
        ssize_t n = read(s->rep, r, sizeof *r);
        if (n == (ssize_t)sizeof *r) return 1;
        if (n == 0) {
            s->dead = 1;
            return -1;
        }
        if (n > 0) { /* records are written whole; a partial one means the zygote broke */
            s->dead = 1;
            return -1;
        }
        if (errno == EINTR) continue;
        if (errno != EAGAIN) {
            s->dead = 1;
            return -1;
        }
        if (timeout_ms == 0) return 0;
        struct pollfd p = {s->rep, POLLIN, 0};
        int pr = poll(&p, 1, timeout_ms);
        if (pr == 0) return 0;
        if (pr < 0 && errno != EINTR) {
            s->dead = 1;
            return -1;
        }
    }
}

int spawner_spawn(struct spawner *s, long long attempt_id, const char *run_dir, const char *log_path,
                  int threads, char *const argv[], pid_t *pid, char **cause)
{
    if (!s || s->dead) return set_cause(cause, "the spawner is gone");
    struct sbuf b = {0};
    char num[32];
    uint32_t zero = 0;
    sbuf_addn(&b, (const char *)&zero, sizeof zero); /* room for the length */
    snprintf(num, sizeof num, "%lld", attempt_id);
    sbuf_addn(&b, num, strlen(num) + 1);
    sbuf_addn(&b, run_dir, strlen(run_dir) + 1);
    sbuf_addn(&b, log_path, strlen(log_path) + 1);
    snprintf(num, sizeof num, "%d", threads);
    sbuf_addn(&b, num, strlen(num) + 1);
    for (int i = 0; argv[i]; i++)
        sbuf_addn(&b, argv[i], strlen(argv[i]) + 1);
    uint32_t len = (uint32_t)(b.len - sizeof len);
    memcpy(b.s, &len, sizeof len);
    struct sigaction old, ign = {0};
    ign.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ign, &old);
    int w = write_all(s->req, b.s, b.len);
    sigaction(SIGPIPE, &old, NULL);
    sbuf_free(&b);
    if (w != 0) {
        s->dead = 1;
        return set_cause(cause, "the spawner is gone (%s)", strerror(errno));
    }
    for (;;) {
        struct rec r;
        int k = read_rec(s, &r, 10000);
        if (k <= 0) {
            s->dead = 1;
            return set_cause(cause, "the spawner did not answer");
        }
        if (r.type == REC_EXITED) { /* an earlier shim ended: keep it for spawner_reap */
            if (s->nq == s->cq) {
                s->cq = s->cq ? 2 * s->cq : 8;
                s->queue = xreallocarray(s->queue, (size_t)s->cq, sizeof *s->queue);
            }
            s->queue[s->nq++] = r;
            continue;
        }
        if (r.type == REC_FAILED) return set_cause(cause, "fork: %s", strerror(r.status));
        *pid = r.pid;
        return 0;
    }
}

int spawner_reap(struct spawner *s, pid_t *pid, int *status)
{
    if (s->nq) {
        *pid = s->queue[0].pid;
        *status = s->queue[0].status;
        memmove(s->queue, s->queue + 1, sizeof *s->queue * (size_t)--s->nq);
        return 1;
    }
    if (s->dead) return -1;
    struct rec r;
    for (;;) {
        int k = read_rec(s, &r, 0);
        if (k <= 0) return k;
        if (r.type == REC_EXITED) {
            *pid = r.pid;
            *status = r.status;
            return 1;
        }
    }
}

void spawner_stop(struct spawner *s)
{
    if (!s) return;
    close(s->req); /* the zygote exits on end of file; its running shims are not touched */
    close(s->rep);
    int st;
    while (waitpid(s->zygote, &st, 0) < 0 && errno == EINTR) {
    }
    free(s->queue);
    free(s);
}

/* atomic.c: see atomic.h. */
#include "atomic.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "util.h"

/* Split path into its directory ("." when it has none) and base name; both fresh memory. */
static void split_path(const char *path, char **dir, char **base)
{
    const char *slash = strrchr(path, '/');
    if (!slash) {
        *dir = xstrdup(".");
        *base = xstrdup(path);
    } else if (slash == path) {
        *dir = xstrdup("/");
        *base = xstrdup(slash + 1);
    } else {
        *dir = xasprintf("%.*s", (int)(slash - path), path);
        *base = xstrdup(slash + 1);
    }
}

char *atomic_begin(const char *final_path)
{
    const char *slash = strrchr(final_path, '/');
    if (!slash) return xasprintf(".%s.tmp.%ld", final_path, (long)getpid());
    return xasprintf("%.*s.%s.tmp.%ld", (int)(slash - final_path + 1), final_path, slash + 1, (long)getpid());
}

/* fsync a directory. Some file systems refuse fsync on directories with EINVAL: nothing to make durable
 * there, so that is not an error. */
static int fsync_dir(const char *dir, char **cause)
{
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        *cause = xasprintf("open directory %s: %s", dir, strerror(errno));
        return -1;
    }
    if (fsync(fd) != 0 && errno != EINVAL) {
        *cause = xasprintf("fsync directory %s: %s", dir, strerror(errno));
        close(fd);
        return -1;
    }
    close(fd);
    return 0;
}

int atomic_commit(const char *tmp, const char *final_path, char **cause)
{
    char *dir = NULL, *base = NULL;
    int err = 0;
    int fd = open(tmp, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        err = errno;
        *cause = xasprintf("open %s: %s", tmp, strerror(err));
        goto fail;
    }
    /* fsync is per inode: it flushes what any descriptor (the writer's, now closed) left dirty. */
    if (fsync(fd) != 0) {
        err = errno;
        *cause = xasprintf("fsync %s: %s", tmp, strerror(err));
        close(fd);
        goto fail;
    }
    if (close(fd) != 0) {
        err = errno;
        *cause = xasprintf("close %s: %s", tmp, strerror(err));
        goto fail;
    }
    if (rename(tmp, final_path) != 0) {
        err = errno;
        *cause = xasprintf("rename %s -> %s: %s", tmp, final_path, strerror(err));
        goto fail;
    }
    split_path(final_path, &dir, &base);
    int rc = fsync_dir(dir, cause);
    err = errno;
    free(dir);
    free(base);
    if (rc) errno = err;
    return rc;
fail:
    unlink(tmp);
    errno = err;
    return -1;
}

void atomic_abort(const char *tmp)
{
    if (tmp) unlink(tmp);
}

int atomic_write_file(const char *path, const void *buf, size_t n, char **cause)
{
    char *tmp = atomic_begin(path);
    const char *p = buf;
    int err = 0;
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
        err = errno;
        *cause = xasprintf("create %s: %s", tmp, strerror(err));
        goto fail;
    }
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) {
            err = errno;
            *cause = xasprintf("write %s: %s", tmp, strerror(err));
            close(fd);
            goto fail;
        }
        p += w;
        n -= (size_t)w;
    }
    if (close(fd) != 0) {
        err = errno;
        *cause = xasprintf("close %s: %s", tmp, strerror(err));
        goto fail;
    }
    int rc = atomic_commit(tmp, path, cause); /* unlinks tmp itself on failure, keeps errno */
    free(tmp);
    return rc;
fail:
    unlink(tmp);
    free(tmp);
    errno = err;
    return -1;
}

int atomic_cleanup_stale(const char *final_path)
{
    char *dir, *base;
    split_path(final_path, &dir, &base);
    char *prefix = xasprintf(".%s.tmp.", base);
    size_t np = strlen(prefix);
    int removed = 0;
    DIR *d = opendir(dir);
    if (!d) goto done;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, prefix, np) != 0) continue;
        char *end;
        errno = 0;
        long pid = strtol(e->d_name + np, &end, 10);
        if (errno || *end || end == e->d_name + np || pid <= 0) continue;
        if (pid == (long)getpid()) continue;                      /* ours: possibly being written right now */
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue; /* alive (or not ours to judge) */
        char *p = xasprintf("%s/%s", dir, e->d_name);
        if (unlink(p) == 0) removed++;
        free(p);
    }
    closedir(d);
done:
    free(prefix);
    free(dir);
    free(base);
    return removed;
}

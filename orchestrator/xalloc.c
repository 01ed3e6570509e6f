/* xalloc.c: see xalloc.h. */
#include "xalloc.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

int set_cause(char **cause, const char *fmt, ...)
{
    if (!cause) return -1;
    va_list ap;
    va_start(ap, fmt);
    char *msg = xvasprintf(fmt, ap);
    va_end(ap);
    free(*cause);
    *cause = msg;
    return -1;
}

static void sbuf_grow(struct sbuf *b, size_t extra)
{
    if (b->len + extra + 1 <= b->cap) return;
    size_t cap = b->cap ? b->cap : 64;
    while (cap < b->len + extra + 1)
        cap *= 2;
    b->s = xrealloc(b->s, cap);
    b->cap = cap;
}

void sbuf_addn(struct sbuf *b, const char *s, size_t n)
{
    sbuf_grow(b, n);
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

void sbuf_add(struct sbuf *b, const char *s)
{
    sbuf_addn(b, s, strlen(s));
}

void sbuf_addc(struct sbuf *b, char c)
{
    sbuf_addn(b, &c, 1);
}

void sbuf_addf(struct sbuf *b, const char *fmt, ...)
{
    if (!fmt) fmt = "";
    va_list ap, aq;
    va_start(ap, fmt);
    va_copy(aq, ap);
    int n = vsnprintf(NULL, 0, fmt, aq);
    va_end(aq);
    if (n > 0) {
        sbuf_grow(b, (size_t)n);
        vsnprintf(b->s + b->len, (size_t)n + 1, fmt, ap);
        b->len += (size_t)n;
    }
    va_end(ap);
}

void sbuf_add_json_string(struct sbuf *b, const char *s)
{
    sbuf_addc(b, '"');
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\') {
            sbuf_addc(b, '\\');
            sbuf_addc(b, (char)*p);
        } else if (*p < 0x20) {
            sbuf_addf(b, "\\u%04x", *p);
        } else {
            sbuf_addc(b, (char)*p);
        }
    }
    sbuf_addc(b, '"');
}

void sbuf_add_escaped(struct sbuf *b, const char *s, size_t max)
{
    size_t n = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++, n++) {
        if (max && n >= max) {
            sbuf_add(b, "...");
            return;
        }
        if (*p == '\n')
            sbuf_add(b, "\\n");
        else if (*p == '\r')
            sbuf_add(b, "\\r");
        else if (*p == '\t')
            sbuf_add(b, "\\t");
        else if (*p < 0x20 || *p == 0x7f)
            sbuf_addf(b, "\\x%02x", *p);
        else
            sbuf_addc(b, (char)*p);
    }
}

void sbuf_add_shell_word(struct sbuf *b, const char *s)
{
    int plain = *s != '\0';
    for (const char *p = s; *p; p++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:+,%@", *p))
            plain = 0;
    if (plain) {
        sbuf_add(b, s);
        return;
    }
    sbuf_addc(b, '\'');
    for (const char *p = s; *p; p++) {
        if (*p == '\'')
            sbuf_add(b, "'\\''");
        else
            sbuf_addc(b, *p);
    }
    sbuf_addc(b, '\'');
}

const char *sbuf_str(const struct sbuf *b)
{
    return b->s ? b->s : "";
}

char *sbuf_take(struct sbuf *b)
{
    char *s = b->s ? b->s : xstrdup("");
    b->s = NULL;
    b->len = b->cap = 0;
    return s;
}

void sbuf_reset(struct sbuf *b)
{
    b->len = 0;
    if (b->s) b->s[0] = '\0';
}

void sbuf_free(struct sbuf *b)
{
    free(b->s);
    b->s = NULL;
    b->len = b->cap = 0;
}

int read_file(const char *path, char **out, size_t *len)
{
    struct sbuf b = {0};
    char chunk[65536];
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return -1;
    for (;;) {
        ssize_t n = read(fd, chunk, sizeof chunk);
        if (n < 0) {
            if (errno == EINTR) continue;
            int e = errno;
            close(fd);
            sbuf_free(&b);
            errno = e;
            return -1;
        }
        if (n == 0) break;
        sbuf_addn(&b, chunk, (size_t)n);
    }
    close(fd);
    if (len) *len = b.len;
    *out = sbuf_take(&b);
    return 0;
}

char *read_file_tail(const char *path, size_t max)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return NULL;
    struct stat st;
    if (fstat(fd, &st) != 0) {
        close(fd);
        return NULL;
    }
    off_t start = st.st_size > (off_t)max ? st.st_size - (off_t)max : 0;
    size_t n = (size_t)(st.st_size - start);
    char *buf = xmalloc(n + 1);
    ssize_t got = pread(fd, buf, n, start);
    close(fd);
    if (got < 0) got = 0;
    buf[got] = '\0';
    if (start > 0) { /* drop the partial first line */
        char *nl = strchr(buf, '\n');
        if (nl && nl[1]) memmove(buf, nl + 1, strlen(nl + 1) + 1);
    }
    return buf;
}

static int write_file(const char *path, const char *data, size_t len, int durable);

int write_file_atomic(const char *path, const char *data, size_t len)
{
    return write_file(path, data, len, 1);
}

int write_file_replace(const char *path, const char *data, size_t len)
{
    return write_file(path, data, len, 0);
}

static int write_file(const char *path, const char *data, size_t len, int durable)
{
    char *tmp = xasprintf("%s.tmp", path);
    char *dir = NULL;
    int fd = -1, dfd = -1, e = 0;
    fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) goto fail;
    size_t off = 0;
    while (off < len) {
        ssize_t n = write(fd, data + off, len - off);
        if (n < 0) {
            if (errno == EINTR) continue;
            goto fail;
        }
        off += (size_t)n;
    }
    if (durable && fsync(fd) != 0) goto fail;
    if (close(fd) != 0) {
        fd = -1;
        goto fail;
    }
    fd = -1;
    if (rename(tmp, path) != 0) goto fail;
    if (!durable) {
        free(tmp);
        return 0;
    }
    dir = path_dirname(path);
    dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        fsync(dfd); /* best effort: some file systems refuse fsync on directories */
        close(dfd);
    }
    free(dir);
    free(tmp);
    return 0;
fail:
    e = errno;
    if (fd >= 0) close(fd);
    unlink(tmp);
    free(dir);
    free(tmp);
    errno = e;
    return -1;
}

int mkdir_p(const char *path)
{
    char *p = xstrdup(path);
    for (char *q = p + 1; *q; q++) {
        if (*q != '/') continue;
        *q = '\0';
        if (mkdir(p, 0777) != 0 && errno != EEXIST) {
            int e = errno;
            free(p);
            errno = e;
            return -1;
        }
        *q = '/';
    }
    int rc = mkdir(p, 0777);
    int e = errno;
    free(p);
    if (rc != 0 && e != EEXIST) {
        errno = e;
        return -1;
    }
    struct stat st;
    if (stat(path, &st) != 0) return -1;
    if (!S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return -1;
    }
    return 0;
}

char *path_dirname(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash) return xstrdup(".");
    if (slash == path) return xstrdup("/");
    return xstrndup(path, (size_t)(slash - path));
}

char *path_join(const char *a, const char *b)
{
    if (b[0] == '/' || !a[0]) return xstrdup(b);
    size_t n = strlen(a);
    return xasprintf("%s%s%s", a, a[n - 1] == '/' ? "" : "/", b);
}

double now_wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double now_mono(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

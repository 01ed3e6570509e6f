/* xalloc.h: allocation (alloc.h, shared with dem), growable strings, small file and time helpers for sweep.
 * Service module without state. Allocation failure prints "sweep: out of memory" and aborts: the
 * orchestrator keeps no state that a restart cannot rebuild from the database and the run directories. */
#ifndef SWEEP_XALLOC_H
#define SWEEP_XALLOC_H
#include "alloc.h"

#include <stdarg.h>
#include <stddef.h>

/* set_cause: if cause is not NULL, replace *cause (freeing the old one) with a formatted message.
 * Returns -1 so that `return set_cause(cause, ...)` reads as the failure path. */
int set_cause(char **cause, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* A growable NUL-terminated string. Visible value type: zero-initialise, append, sbuf_free. */
struct sbuf {
    char *s;    /* always NUL-terminated once anything was appended; NULL when empty and fresh */
    size_t len; /* bytes before the NUL */
    size_t cap;
};
void sbuf_add(struct sbuf *b, const char *s);
void sbuf_addn(struct sbuf *b, const char *s, size_t n);
void sbuf_addc(struct sbuf *b, char c);
void sbuf_addf(struct sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* sbuf_add_json_string: s as a JSON string literal (quotes, escapes for " \ and control bytes). */
void sbuf_add_json_string(struct sbuf *b, const char *s);
/* sbuf_add_escaped: s with control bytes written as \n, \r, \t or \xHH (so that it stays on one line), cut
 * after max bytes with "..." (max 0: no limit). */
void sbuf_add_escaped(struct sbuf *b, const char *s, size_t max);
/* sbuf_add_shell_word: s quoted for a POSIX shell when it needs it (for logged command lines). */
void sbuf_add_shell_word(struct sbuf *b, const char *s);
const char *sbuf_str(const struct sbuf *b); /* "" when empty */
char *sbuf_take(struct sbuf *b);            /* hands the string to the caller, leaves b empty */
void sbuf_reset(struct sbuf *b);            /* length 0, keeps the memory */
void sbuf_free(struct sbuf *b);

/* read_file: whole file into fresh memory, NUL-terminated; *len gets its size. -1 and errno on failure. */
int read_file(const char *path, char **out, size_t *len);
/* read_file_tail: the last max bytes of a file (all of it when smaller), starting at a line boundary when
 * one exists in the tail. Returns NULL when the file cannot be read. */
char *read_file_tail(const char *path, size_t max);
/* write_file_atomic: data to path via path.tmp, fsync, rename, fsync of the directory. 0 or -1 (errno). */
int write_file_atomic(const char *path, const char *data, size_t len);
/* write_file_replace: data to path via path.tmp and rename, without fsync: atomic for readers and across
 * process crashes (not power loss). For records whose loss on power failure only costs a retry. */
int write_file_replace(const char *path, const char *data, size_t len);
/* mkdir_p: create a directory and its parents (mode 0777 & ~umask). 0 or -1 (errno). */
int mkdir_p(const char *path);
/* path_dirname / path_join: fresh strings. */
char *path_dirname(const char *path);
char *path_join(const char *a, const char *b);

/* now_wall: seconds since the epoch (CLOCK_REALTIME); now_mono: monotonic seconds. */
double now_wall(void);
double now_mono(void);
#endif

/* alloc.h: allocation that never returns NULL, shared by dem and sweep (sweep links solver/alloc.o).
 * Service module without state. On failure it prints "<program>: out of memory allocating N bytes" (the
 * program's own name) and aborts: neither program can recover inside a time step or a database
 * transaction, and both keep their durable state in files a restart reads back. A request for 0 bytes
 * allocates 1, so a successful call never returns NULL. */
#ifndef COHESIM_ALLOC_H
#define COHESIM_ALLOC_H
#include <stdarg.h>
#include <stddef.h>

void *xmalloc(size_t n);
void *xcalloc(size_t count, size_t size);
void *xrealloc(void *p, size_t n);
/* xreallocarray: p resized to count * size bytes; aborts on overflow. */
void *xreallocarray(void *p, size_t count, size_t size);
char *xstrdup(const char *s);
/* xstrndup: the first n bytes of s (which must have them) and a NUL. */
char *xstrndup(const char *s, size_t n);
/* xasprintf: formatted string in fresh memory (caller frees). */
char *xasprintf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
char *xvasprintf(const char *fmt, va_list ap) __attribute__((format(printf, 1, 0)));
#endif

/* sha256.h: SHA-256 (FIPS 180-4), used for job identity, derived seeds and provenance digests.
 * Value type (struct sha256 is visible so it can live on the stack); no allocation, no failure. */
#ifndef SWEEP_SHA256_H
#define SWEEP_SHA256_H
#include <stddef.h>
#include <stdint.h>

struct sha256 {
    uint32_t h[8];
    uint64_t nbytes; /* message length so far */
    unsigned char buf[64];
    size_t nbuf; /* bytes waiting in buf, < 64 */
};

void sha256_init(struct sha256 *c);
void sha256_update(struct sha256 *c, const void *data, size_t n);
void sha256_final(struct sha256 *c, unsigned char out[32]);
/* sha256_hex: digest of data as 64 lowercase hex digits plus NUL. */
void sha256_hex(const void *data, size_t n, char out[65]);
/* sha256_file_hex: digest of a file's contents; 0, or -1 with errno. */
int sha256_file_hex(const char *path, char out[65]);
#endif

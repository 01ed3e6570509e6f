/* summary.h: summary.yaml, the flat key: value scalars of one run (schema/dem-cli.md), written last and
 * atomically: its presence means the run finished. Service module: an opaque ordered list of pairs.
 *
 * File format (written with libyaml's emitter, read with its parser):
 *   # summary.yaml: ... units: length d (mean grain diameter), time (d/g)^1/2, force m g ...
 *   scene: "incline"
 *   n_grains: 4000
 *   v_s: 3.2614
 *   steady: 1
 * One block mapping, keys in the order they were set. Values:
 *   int64   plain decimal ("4000", "-3"); flags are the ints 0 and 1
 *   double  plain, the shortest of %.15g, %.16g, %.17g that reads back to the same bits (so %.17g
 *           round-trip precision), always with a '.' in the mantissa ("3.0", "1.0e-05", "0.1") so YAML
 *           1.1 and 1.2 readers (PyYAML, libyaml users) see a float, never an int or a string;
 *           non-finite values as YAML's ".nan", ".inf", "-.inf"
 *   string  always double-quoted ("0.1.0" stays a string), UTF-8 kept, escapes as YAML defines them
 * The reader gives quoted scalars as strings; a plain scalar that is a whole decimal integer as int64, one
 * that parses as a double (strtod, or .nan/.inf/-.inf in any case) as double, anything else as a string, so
 * hand-written files ("scene: incline") read too. Only a flat mapping of scalars is accepted; anything else
 * (nesting, sequences, several documents, duplicate keys, syntax errors) is refused with
 * "path:line:column: reason".
 *
 * Errors: summary_write/summary_read return 0/NULL-free success or -1/NULL with the reason in *cause
 * (caller frees), naming the path. Setting and lookup cannot fail (allocation failure aborts). */
#ifndef COHESIM_SUMMARY_H
#define COHESIM_SUMMARY_H
#include <stddef.h>
#include <stdint.h>

typedef struct summary summary;

enum summary_type { SUMMARY_F64, SUMMARY_I64, SUMMARY_STR };

struct summary_item {
    char *key;
    enum summary_type type;
    double f64;  /* SUMMARY_F64 */
    int64_t i64; /* SUMMARY_I64 */
    char *str;   /* SUMMARY_STR (owned by the summary) */
};

summary *summary_create(void);
/* Accepts NULL. */
void summary_destroy(summary *s);
/* Set key (appended; a key already present keeps its place and takes the new value and type). */
void summary_set_f64(summary *s, const char *key, double v);
void summary_set_i64(summary *s, const char *key, int64_t v);
void summary_set_str(summary *s, const char *key, const char *v);
size_t summary_count(const summary *s);
/* The i-th pair in order (i < summary_count), owned by s. */
const struct summary_item *summary_at(const summary *s, size_t i);
/* The pair of key, or NULL. */
const struct summary_item *summary_get(const summary *s, const char *key);
/* Typed lookups: 0 and *v set, or -1 when key is missing or of another type (an int64 value is accepted
 * by summary_get_f64 and converted). */
int summary_get_f64(const summary *s, const char *key, double *v);
int summary_get_i64(const summary *s, const char *key, int64_t *v);
/* The string of key, owned by s, or NULL. */
const char *summary_get_str(const summary *s, const char *key);
/* Render s as YAML text (fresh memory, *len bytes, NUL-terminated); NULL on an emitter failure. */
char *summary_render(const summary *s, size_t *len, char **cause);
/* Write s to path atomically (atomic.h: temp, fsync, rename, fsync directory). */
int summary_write(const summary *s, const char *path, char **cause);
/* Parse path; NULL with *cause on failure. */
summary *summary_read(const char *path, char **cause);

#endif

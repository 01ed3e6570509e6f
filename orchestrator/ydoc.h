/* ydoc.h: a loaded YAML document (libyaml's document API) with helpers that keep line and column
 * positions for error messages. Service handle: ydoc_load / ydoc_destroy. Node pointers returned by the
 * helpers belong to the document and live until ydoc_destroy.
 * Positions printed are 1-based (libyaml marks are 0-based). */
#ifndef SWEEP_YDOC_H
#define SWEEP_YDOC_H
#include <stddef.h>
#include <yaml.h>

struct ydoc;

/* ydoc_load: parse text (named `name` in messages). A malformed document gives -1 and
 * *cause = "NAME:LINE:COL: error: malformed YAML: PROBLEM". An empty document has a NULL root. */
int ydoc_load(const char *name, const char *text, size_t len, struct ydoc **out, char **cause);
void ydoc_destroy(struct ydoc *d);
const char *ydoc_name(const struct ydoc *d);
yaml_node_t *ydoc_root(struct ydoc *d);
yaml_node_t *ydoc_node(struct ydoc *d, int id);

/* Scalar helpers. ynode_str: the scalar's text (NUL-terminated in libyaml's buffer), NULL if not a scalar.
 * ynode_plain: 1 for an unquoted scalar (the only kind read as a number). */
const char *ynode_str(const yaml_node_t *n);
int ynode_plain(const yaml_node_t *n);
/* ynode_number: 1 and *v when n is a plain scalar spelling a finite decimal number (YAML 1.2 core: no hex,
 * no words); *is_int is 1 when it has no fraction and no exponent. 0 when it is not a number; -1 when
 * it is .nan/.inf (callers report "not finite"); -2 when the text is a number that a double cannot hold
 * (overflow, or a nonzero value that underflows to 0 or a denormal, such as 1e-400 or 1e-310: dem refuses
 * those too, so a campaign must not send them). */
int ynode_number(const yaml_node_t *n, double *v, int *is_int);
/* ynode_kind: "a mapping", "a list", "a string", "a number" for messages. */
const char *ynode_kind(const yaml_node_t *n);
unsigned long ynode_line(const yaml_node_t *n);
unsigned long ynode_col(const yaml_node_t *n);
#endif

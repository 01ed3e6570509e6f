/* campaign.h: a campaign file (YAML, libyaml) parsed, validated against the solver's parameter tables and
 * expanded into jobs with content-addressed identities.
 * Service handle: campaign_parse/campaign_load ... campaign_destroy. Invalid campaigns never produce a
 * handle: every problem found is reported at once, one line each, "FILE:LINE:COL: error: WHAT".
 *
 * File format (docs/orchestrator.md has the full reference):
 *   campaign: NAME                     required
 *   description: TEXT                  optional
 *   scene: S  |  scenes: [S, ...]  |  scenes: {S: {param: value, ...}, ...}   (per-scene defaults)
 *   model: M                           shorthand for params.model
 *   params: {param: value, ...}        fixed for every job (every scene must accept them)
 *   axes: {param: AXIS, ...}           AXIS = [v, ...] | v | {values: [...]} | {range: [a, b, step]}
 *                                             | {linspace: [a, b, n]} | {logspace: [a, b, n]}
 *   zip: [[p, q, ...], ...]            these axes advance together (equal lengths)
 *   exclude: [{param: v | [v, ...], ...}, ...]   drop jobs matching every key of one entry
 *   replicas: K                        K seeds per point, derived from the job identity
 *   run: {max_attempts: N, time_limit: T, grace: T, threads: N}   T: seconds or "90s", "30m", "2h"
 * Precedence: dem default < params < scenes.S < axes. Jobs are generated scene by scene, axes in file
 * order with the last axis varying fastest (a zip group sits where its first axis is), replicas innermost.
 *
 * Identity: the canonical JSON {"params":{...},"replica":K,"scene":"S"} over every parameter of the
 * scene's table (defaults included, keys in byte order, doubles rounded to 12 significant digits and
 * printed with %.12g), except `threads` (a resource) and `seed` when it is derived. The job hash is
 * SHA-256("cohesim-job-v1\n" + JSON); the derived seed is the first 8 bytes of
 * SHA-256(hash + "/seed") reduced into the seed parameter's [min, max]. */
#ifndef SWEEP_CAMPAIGN_H
#define SWEEP_CAMPAIGN_H
#include <stddef.h>

#include "demdesc.h"

struct campaign;

/* The solver table for a scene (owned by the provider, alive as long as the campaign), or NULL with
 * *cause (an unknown scene). */
typedef const struct demdesc *(*campaign_describe_fn)(void *ctx, const char *scene, char **cause);

int campaign_parse(const char *name, const char *text, size_t len, campaign_describe_fn describe, void *ctx,
                   struct campaign **out, char **errors);
int campaign_load(const char *path, campaign_describe_fn describe, void *ctx, struct campaign **out,
                  char **errors);
void campaign_destroy(struct campaign *c);

const char *campaign_name(const struct campaign *c);
const char *campaign_file(const struct campaign *c);
const char *campaign_text(const struct campaign *c);
int campaign_max_attempts(const struct campaign *c);  /* default 3 */
double campaign_time_limit(const struct campaign *c); /* seconds, 0: none */
double campaign_grace(const struct campaign *c);      /* seconds between SIGTERM and SIGKILL, default 30 */
int campaign_threads(const struct campaign *c);       /* 0: decided by sweep from -j and the cores */
int campaign_naxes(const struct campaign *c);
const char *campaign_axis(const struct campaign *c, int i);
/* campaign_axes_json: ["Nc","theta"] (fresh). */
char *campaign_axes_json(const struct campaign *c);

/* One expanded job, valid during the callback only. */
struct cjob {
    const char *scene;
    const struct demdesc *desc;
    const struct pval *values; /* desc->n canonical values in desc order; seed already derived */
    const char *const *texts;  /* desc->n canonical texts (pval_format), same order */
    int replica;
    const char *identity; /* the canonical JSON that is hashed */
    const char *hash;     /* 64 hex digits */
    long long seed;       /* 0 when the scene has no seed parameter */
    size_t index;         /* position in the expansion, from 0 */
};
/* campaign_expand: call fn for every job in order; a non-zero return stops the expansion and is returned.
 * *count (optional) gets the number of jobs passed to fn. */
typedef int (*campaign_job_fn)(void *ctx, const struct cjob *job);
int campaign_expand(struct campaign *c, campaign_job_fn fn, void *ctx, size_t *count);

/* canon_params_each: walk the "params" object of an identity JSON made here, calling fn with each name and
 * its canonical text (strings unquoted and unescaped). Returns -1 when the text is not such a JSON. */
int canon_params_each(const char *identity, void (*fn)(void *ctx, const char *name, const char *text),
                      void *ctx);
#endif

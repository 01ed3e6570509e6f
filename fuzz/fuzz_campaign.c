/* fuzz_campaign.c: libFuzzer target for the campaign parser of sweep (orchestrator/campaign.c).
 *
 * Input: arbitrary bytes given to campaign_parse as the text of a campaign file named "fuzz.yaml".
 * The solver's tables come from a fixed `dem SCENE --describe` snapshot (describe_snapshot.h, written by
 * `bash fuzz/run.sh snapshot`; run.sh warns when it no longer matches the built dem), parsed once with
 * demdesc_parse at start-up, so no dem process is run.
 * Besides the sanitizers the target checks the parser's contract (campaign.h) and aborts on a breach:
 *   - a refused campaign gives -1, no handle, and a non-empty report whose every line starts with
 *     "fuzz.yaml:" (one problem a line, "FILE:LINE:COL: error: WHAT" or "FILE: error: WHAT"). Only the
 *     first line is checked when FUZZ_CAMPAIGN_LINES=0: values with line breaks are echoed unescaped
 *     (/work/notes/orch-bugs.md, regression tests/orch/regress/campaign-newline-in-value.yaml), and with the
 *     check on that one finding ends every run;
 *   - an accepted one is expanded (at most MAX_JOBS jobs: the callback stops it there) and every job has a
 *     64-hex-digit hash, desc->n values inside the solver's ranges, texts for all of them, an identity that
 *     canon_params_each reads back, and consecutive indexes.
 * Campaigns that are valid but enormous are cut by MAX_JOBS; memory and time limits are libFuzzer's
 * (-rss_limit_mb, -timeout in run.sh): exceeding them is a finding (unbounded work from a small file). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "campaign.h"
#include "demdesc.h"
#include "describe_snapshot.h"

#define MAX_JOBS 2000

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

static struct demdesc *tables[4];
static int check_lines = 1; /* FUZZ_CAMPAIGN_LINES=0: only the report's first line */
static const char *const scene_names[4] = {"collision", "incline", "ramp", "pile"};

static void free_tables(void)
{
    for (int k = 0; k < 4; k++) demdesc_destroy(tables[k]);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    const char *lines = getenv("FUZZ_CAMPAIGN_LINES");
    check_lines = !(lines && !strcmp(lines, "0"));
    const char *texts[4] = {DESCRIBE_COLLISION, DESCRIBE_INCLINE, DESCRIBE_RAMP, DESCRIBE_PILE};
    for (int k = 0; k < 4; k++) {
        char *cause = NULL;
        if (demdesc_parse(scene_names[k], texts[k], strlen(texts[k]), &tables[k], &cause) != 0) {
            fprintf(stderr, "fuzz_campaign: the describe snapshot of %s does not parse: %s\n", scene_names[k],
                    cause);
            abort();
        }
    }
    atexit(free_tables);
    return 0;
}

static const struct demdesc *describe(void *ctx, const char *scene, char **cause)
{
    (void)ctx;
    for (int k = 0; k < 4; k++)
        if (!strcmp(scene, scene_names[k])) return tables[k];
    /* the message dem itself would give; the caller owns it */
    size_t n = strlen(scene) + 64;
    *cause = malloc(n);
    snprintf(*cause, n, "dem: unknown scene '%s'", scene);
    return NULL;
}

struct walk {
    size_t next;
    int nparams;
};

static void count_param(void *ctx, const char *name, const char *text)
{
    (void)name;
    (void)text;
    ((struct walk *)ctx)->nparams++;
}

static int in_range(const struct dparam *p, const struct pval *v)
{
    double x;
    switch (p->type) {
    case PT_DOUBLE: x = v->d; break;
    case PT_INT: x = (double)v->i; break;
    case PT_CHOICE:
        for (int i = 0; i < p->nchoices; i++)
            if (v->s && !strcmp(v->s, p->choices[i])) return 1;
        return 0;
    default: return v->s != NULL;
    }
    if (isnan(x)) return 0;
    if (p->has_min && (x < p->min || (p->min_exclusive && x == p->min))) return 0;
    if (p->has_max && x > p->max) return 0;
    return 1;
}

static int on_job(void *ctx, const struct cjob *job)
{
    struct walk *w = ctx;
    if (job->index != w->next++) abort();
    if (!job->hash || strlen(job->hash) != 64 || strspn(job->hash, "0123456789abcdef") != 64) abort();
    for (int i = 0; i < job->desc->n; i++) {
        const struct dparam *p = &job->desc->p[i];
        if (!job->texts[i]) abort();
        /* seed is derived into its range; every other value was typed against the table */
        if (!in_range(p, &job->values[i])) {
            fprintf(stderr, "job %zu: %s = %s outside the solver's range\n", job->index, p->name, job->texts[i]);
            abort();
        }
    }
    w->nparams = 0;
    if (canon_params_each(job->identity, count_param, w) != 0) {
        fprintf(stderr, "job %zu: identity does not read back: %s\n", job->index, job->identity);
        abort();
    }
    return w->next >= MAX_JOBS;
}

static void check_report(const char *errors)
{
    if (!errors || !*errors) {
        fprintf(stderr, "campaign refused without a report\n");
        abort();
    }
    if (!check_lines && strncmp(errors, "fuzz.yaml:", 10) != 0) {
        fprintf(stderr, "report without the file name:\n%s", errors);
        abort();
    }
    for (const char *line = errors; check_lines && *line;) {
        const char *nl = strchr(line, '\n');
        if (strncmp(line, "fuzz.yaml:", 10) != 0) {
            fprintf(stderr, "report line without the file name:\n%s\n--- whole report:\n%s", line, errors);
            abort();
        }
        if (!nl) break;
        line = nl + 1;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct campaign *c = NULL;
    char *errors = NULL;
    int rc = campaign_parse("fuzz.yaml", (const char *)data, size, describe, NULL, &c, &errors);
    if (rc != 0) {
        if (c) abort();
        check_report(errors);
        free(errors);
        return 0;
    }
    if (!c || errors) abort();
    char *axes = campaign_axes_json(c);
    free(axes);
    struct walk w = {0, 0};
    size_t count = 0;
    campaign_expand(c, on_job, &w, &count);
    if (count != w.next) abort();
    campaign_destroy(c);
    return 0;
}

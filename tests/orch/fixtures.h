/* fixtures.h: a fixed solver table (what `dem SCENE --describe` would print) for the orchestrator's unit
 * tests, so they need no dem. Header-only; include once per test binary. */
#ifndef SWEEP_TEST_FIXTURES_H
#define SWEEP_TEST_FIXTURES_H
#include <stdlib.h>
#include <string.h>

#include "campaign.h"
#include "xalloc.h"

static const char describe_flow[] =
    "scene: %s\n"
    "dem_version: \"test\"\n"
    "params:\n"
    "  - {name: model, type: choice, default: hooke_jkr, "
    "choices: [hooke_jkr, hertz_dmt, hooke_dmt_hyst]}\n"
    "  - {name: Nc, type: double, default: 0, min: 0, max: 1000000}\n"
    "  - {name: kn, type: double, default: 200000, min: 0, min_exclusive: true, "
    "max: .inf}\n"
    "  - {name: Q, type: double, default: 8.7, min: 0, min_exclusive: true}\n"
    "  - {name: theta, type: double, unit: deg, default: 25, min: 0, max: 90}\n"
    "  - {name: H, type: double, default: 20, min: 1, max: 10000}\n"
    "  - {name: dt-factor, type: double, default: 50, min: 10}\n"
    "  - {name: steps, type: int, default: 10, min: 1, max: 1000}\n"
    "  - {name: seed, type: int, default: 1, min: 0, max: 2147483647}\n"
    "  - {name: threads, type: int, default: 1, min: 1, max: 1024}\n"
    "  - {name: tag, type: string, default: \"x\"}\n";
static const char describe_coll[] =
    "scene: collision\n"
    "dem_version: \"test\"\n"
    "params:\n"
    "  - {name: model, type: choice, default: hooke_jkr, "
    "choices: [hooke_jkr, hertz_dmt, hooke_dmt_hyst]}\n"
    "  - {name: Nc, type: double, default: 0, min: 0}\n"
    "  - {name: kn, type: double, default: 200000, min: 0, min_exclusive: true}\n"
    "  - {name: Q, type: double, default: 8.7, min: 0, min_exclusive: true}\n"
    "  - {name: v, type: double, default: 0.5, min: 0}\n"
    "  - {name: seed, type: int, default: 1, min: 0, max: 2147483647}\n"
    "  - {name: threads, type: int, default: 1, min: 1}\n";

struct tables {
    struct demdesc *d[4];
    int n;
};

static inline const struct demdesc *describe(void *ctx, const char *scene, char **cause)
{
    struct tables *t = ctx;
    for (int i = 0; i < t->n; i++)
        if (!strcmp(t->d[i]->scene, scene)) return t->d[i];
    char *text;
    if (!strcmp(scene, "collision"))
        text = xstrdup(describe_coll);
    else if (!strcmp(scene, "incline") || !strcmp(scene, "ramp"))
        text = xasprintf(describe_flow, scene);
    else {
        set_cause(cause, "dem: unknown scene '%s'", scene);
        return NULL;
    }
    struct demdesc *d = NULL;
    int rc = demdesc_parse(scene, text, strlen(text), &d, cause);
    free(text);
    if (rc != 0) return NULL;
    t->d[t->n++] = d;
    return d;
}

static inline void tables_free(struct tables *t)
{
    for (int i = 0; i < t->n; i++)
        demdesc_destroy(t->d[i]);
    t->n = 0;
}
#endif

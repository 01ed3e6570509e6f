/* scene.c: the results list and the dispatch to the scenes. */
#include "scene.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "util.h"

static struct result_kv *slot(struct results *r, const char *key)
{
    for (int k = 0; k < r->n; k++)
        if (strcmp(r->kv[k].key, key) == 0) return &r->kv[k];
    if (r->n == (int)(sizeof r->kv / sizeof r->kv[0])) die(1, "internal: too many results");
    struct result_kv *kv = &r->kv[r->n++];
    memset(kv, 0, sizeof *kv);
    snprintf(kv->key, sizeof kv->key, "%s", key);
    return kv;
}

void results_add(struct results *r, const char *key, double value)
{
    struct result_kv *kv = slot(r, key);
    kv->is_text = 0;
    kv->value = value;
}

void results_add_text(struct results *r, const char *key, const char *text)
{
    struct result_kv *kv = slot(r, key);
    kv->is_text = 1;
    snprintf(kv->text, sizeof kv->text, "%s", text);
}

double results_get(const struct results *r, const char *key)
{
    for (int k = 0; k < r->n; k++)
        if (strcmp(r->kv[k].key, key) == 0 && !r->kv[k].is_text) return r->kv[k].value;
    return NAN;
}

/* ingest.c: see ingest.h. summary.yaml is flat `key: value` (schema/dem-cli.md); values that read as
 * numbers are stored as numbers, the rest as text. Keys the results table has no column for are kept in
 * result_scalars only. */
#include "ingest.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "xalloc.h"
#include "ydoc.h"

/* the summary keys with a column in results (schema/002-results.sql), in column order */
static const struct {
    const char *key;
    char kind; /* r real, i integer, t text */
} columns[] = {
    {"scene", 't'},       {"model", 't'},      {"n_grains", 'i'},    {"steps", 'i'},
    {"sim_time", 'r'},    {"wall_s", 'r'},     {"particle_steps_per_s", 'r'},
    {"dem_version", 't'}, {"restitution", 'r'}, {"contact_time", 'r'}, {"max_overlap", 'r'},
    {"stuck", 'i'},       {"v_s", 'r'},        {"h_c", 'r'},         {"phi_bulk", 'r'},
    {"yield_z", 'r'},     {"yield_tau", 'r'},  {"yield_sigma", 'r'}, {"steady", 'i'},
    {"arrested", 'i'},    {"theta_start", 'r'}, {"base_sigma", 'r'}, {"base_tau", 'r'},
};
#define NCOL ((int)(sizeof columns / sizeof *columns))

int ingest_summary_exists(const char *run_dir)
{
    char *p = path_join(run_dir, "summary.yaml");
    struct stat st;
    int rc = stat(p, &st) == 0 && S_ISREG(st.st_mode);
    free(p);
    return rc;
}

/* kind: 'r' real column, 'i' integer column, 't' text column, 'a' any (result_scalars) */
static void bind_value(sqlite3_stmt *st, int i, yaml_node_t *v, char kind)
{
    double x;
    int is_int;
    int num = ynode_number(v, &x, &is_int);
    const char *s = ynode_str(v);
    if (!s || (ynode_plain(v) && (!*s || !strcmp(s, "~") || !strcmp(s, "null")))) return; /* NULL */
    if (kind == 't')
        sqlite3_bind_text(st, i, s, -1, SQLITE_TRANSIENT);
    else if (num == 1 && (kind == 'i' || (kind == 'a' && is_int)) && x == (double)(long long)x)
        sqlite3_bind_int64(st, i, (long long)x);
    else if (num == 1)
        sqlite3_bind_double(st, i, x);
    else if (ynode_plain(v) && (!strcmp(s, "true") || !strcmp(s, "false")))
        sqlite3_bind_int(st, i, s[0] == 't');
    else if (kind == 'a') /* result_scalars: any type; .nan/.inf and words stay text, never fake numbers */
        sqlite3_bind_text(st, i, s, -1, SQLITE_TRANSIENT);
    /* a typed column of results that is not a number stays NULL; its text is kept in result_scalars */
}

int ingest_summary(struct db *db, long long job_id, long long attempt_id, const char *run_dir, char **cause)
{
    char *path = path_join(run_dir, "summary.yaml");
    char *text = NULL;
    size_t len = 0;
    struct ydoc *doc = NULL;
    int rc = 1;
    if (read_file(path, &text, &len) != 0) {
        set_cause(cause, "no summary.yaml in %s (%s)", run_dir, strerror(errno));
        goto done;
    }
    if (ydoc_load(path, text, len, &doc, cause) != 0) goto done;
    yaml_node_t *root = ydoc_root(doc);
    if (!root || root->type != YAML_MAPPING_NODE || root->data.mapping.pairs.top == root->data.mapping.pairs.start) {
        set_cause(cause, "%s is not a flat key: value mapping", path);
        goto done;
    }
    yaml_node_t *val[NCOL] = {0};
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; p++) {
        const char *k = ynode_str(ydoc_node(doc, p->key));
        yaml_node_t *v = ydoc_node(doc, p->value);
        if (!k || !v || v->type != YAML_SCALAR_NODE) {
            set_cause(cause, "%s: key %s is not a scalar (expected flat key: value)", path, k ? k : "?");
            goto done;
        }
        for (int i = 0; i < NCOL; i++)
            if (!strcmp(k, columns[i].key)) val[i] = v;
    }
    rc = -1;
    sqlite3_stmt *st = db_stmt(db, "INSERT OR REPLACE INTO results(job_id, attempt_id, ingested_at, scene, model, "
                                   "n_grains, steps, sim_time, wall_s, particle_steps_per_s, dem_version, "
                                   "restitution, contact_time, max_overlap, stuck, v_s, h_c, phi_bulk, yield_z, "
                                   "yield_tau, yield_sigma, steady, arrested, theta_start, base_sigma, base_tau) "
                                   "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    if (!st) goto done;
    sqlite3_bind_int64(st, 1, job_id);
    if (attempt_id > 0) sqlite3_bind_int64(st, 2, attempt_id);
    sqlite3_bind_double(st, 3, now_wall());
    for (int i = 0; i < NCOL; i++)
        if (val[i]) bind_value(st, 4 + i, val[i], columns[i].kind);
    if (db_step_done(db, st) != 0) goto done;
    st = db_stmt(db, "DELETE FROM result_scalars WHERE job_id = ?");
    if (!st) goto done;
    sqlite3_bind_int64(st, 1, job_id);
    if (db_step_done(db, st) != 0) goto done;
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; p++) {
        st = db_stmt(db, "INSERT OR REPLACE INTO result_scalars(job_id, key, value) VALUES (?, ?, ?)");
        if (!st) goto done;
        sqlite3_bind_int64(st, 1, job_id);
        sqlite3_bind_text(st, 2, ynode_str(ydoc_node(doc, p->key)), -1, SQLITE_TRANSIENT);
        bind_value(st, 3, ydoc_node(doc, p->value), 'a');
        if (db_step_done(db, st) != 0) goto done;
    }
    rc = 0;
done:
    ydoc_destroy(doc);
    free(text);
    free(path);
    return rc;
}

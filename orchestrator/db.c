/* db.c: see db.h. */
#include "db.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "proc.h"
#include "schema_sql.h"
#include "xalloc.h"

#define STMT_CACHE 96

struct db {
    sqlite3 *h;
    char *path, *dir;
    char *err;
    int readonly;
    struct {
        const char *key;
        sqlite3_stmt *st;
    } cache[STMT_CACHE];
    int ncache;
};

static const struct {
    int version;
    const char *file;
    const char *sql;
} migrations[] = {
    {1, "schema/001-core.sql", sweep_schema_001},
    {2, "schema/002-results.sql", sweep_schema_002},
};

const char *db_schema_sql(int v)
{
    for (size_t i = 0; i < sizeof migrations / sizeof *migrations; i++)
        if (migrations[i].version == v) return migrations[i].sql;
    return NULL;
}

const char *db_schema_file(int v)
{
    for (size_t i = 0; i < sizeof migrations / sizeof *migrations; i++)
        if (migrations[i].version == v) return migrations[i].file;
    return NULL;
}

int db_fail(struct db *db, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *m = xvasprintf(fmt, ap);
    va_end(ap);
    free(db->err);
    db->err = m;
    return -1;
}

/* the SQLite message, with a plain explanation for a busy database */
static int db_fail_sqlite(struct db *db, const char *what)
{
    int code = sqlite3_errcode(db->h);
    if (code == SQLITE_BUSY || code == SQLITE_LOCKED)
        return db_fail(db, "%s: database %s is locked by another process (gave up after the busy timeout)",
                       what, db->path);
    if (code == SQLITE_FULL) return db_fail(db, "%s: disk full while writing %s", what, db->path);
    return db_fail(db, "%s: %s", what, sqlite3_errmsg(db->h));
}

const char *db_errmsg(const struct db *db)
{
    return db->err ? db->err : "no error";
}
sqlite3 *db_sql(struct db *db)
{
    return db->h;
}
const char *db_path(const struct db *db)
{
    return db->path;
}
const char *db_dir(const struct db *db)
{
    return db->dir;
}

sqlite3_stmt *db_stmt(struct db *db, const char *sql)
{
    for (int i = 0; i < db->ncache; i++)
        if (db->cache[i].key == sql) {
            sqlite3_reset(db->cache[i].st);
            sqlite3_clear_bindings(db->cache[i].st);
            return db->cache[i].st;
        }
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v3(db->h, sql, -1, SQLITE_PREPARE_PERSISTENT, &st, NULL) != SQLITE_OK) {
        db_fail(db, "cannot prepare statement: %s (%.60s...)", sqlite3_errmsg(db->h), sql);
        return NULL;
    }
    if (db->ncache < STMT_CACHE) {
        db->cache[db->ncache].key = sql;
        db->cache[db->ncache].st = st;
        db->ncache++;
    } else { /* cache full: keep the statement anyway by evicting the oldest */
        sqlite3_finalize(db->cache[0].st);
        memmove(&db->cache[0], &db->cache[1], sizeof db->cache[0] * (STMT_CACHE - 1));
        db->cache[STMT_CACHE - 1].key = sql;
        db->cache[STMT_CACHE - 1].st = st;
    }
    return st;
}

int db_exec(struct db *db, const char *sql)
{
    char *msg = NULL;
    if (sqlite3_exec(db->h, sql, NULL, NULL, &msg) != SQLITE_OK) {
        int code = sqlite3_errcode(db->h);
        if (code == SQLITE_BUSY || code == SQLITE_FULL) {
            sqlite3_free(msg);
            return db_fail_sqlite(db, "write");
        }
        db_fail(db, "%s", msg ? msg : sqlite3_errmsg(db->h));
        sqlite3_free(msg);
        return -1;
    }
    return 0;
}

int db_begin(struct db *db)
{
    if (sqlite3_exec(db->h, "BEGIN IMMEDIATE", NULL, NULL, NULL) != SQLITE_OK)
        return db_fail_sqlite(db, "cannot start a write transaction");
    return 0;
}

int db_commit(struct db *db)
{
    if (sqlite3_exec(db->h, "COMMIT", NULL, NULL, NULL) != SQLITE_OK) {
        db_fail_sqlite(db, "commit failed");
        db_rollback(db);
        return -1;
    }
    return 0;
}

void db_rollback(struct db *db)
{
    if (!sqlite3_get_autocommit(db->h)) sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
}

int db_in_tx(struct db *db)
{
    return !sqlite3_get_autocommit(db->h);
}

int db_step_done(struct db *db, sqlite3_stmt *st)
{
    int rc = sqlite3_step(st);
    if (rc == SQLITE_DONE || rc == SQLITE_ROW) {
        sqlite3_reset(st);
        return 0;
    }
    db_fail_sqlite(db, "statement failed");
    sqlite3_reset(st);
    return -1;
}

static long long pragma_int(struct db *db, const char *sql)
{
    sqlite3_stmt *st = NULL;
    long long v = -1;
    if (sqlite3_prepare_v2(db->h, sql, -1, &st, NULL) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
        v = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return v;
}

int db_version(struct db *db)
{
    return (int)pragma_int(db, "PRAGMA user_version");
}

static int migrate(struct db *db)
{
    if (db_begin(db) != 0) return -1;
    long long app = pragma_int(db, "PRAGMA application_id");
    long long ver = pragma_int(db, "PRAGMA user_version");
    long long ntab = pragma_int(db, "SELECT count(*) FROM sqlite_schema");
    if (app != DB_APPLICATION_ID && (app != 0 || ntab > 0)) {
        db_rollback(db);
        return db_fail(db, "%s is not a sweep database (application_id %lld)", db->path, app);
    }
    if (ver > DB_SCHEMA_VERSION) {
        db_rollback(db);
        return db_fail(
            db, "%s has schema version %lld, newer than this sweep understands (%d): use a newer sweep",
            db->path, ver, DB_SCHEMA_VERSION);
    }
    for (int v = (int)ver + 1; v <= DB_SCHEMA_VERSION; v++) {
        if (db_exec(db, db_schema_sql(v)) != 0) {
            char *m = xstrdup(db_errmsg(db));
            db_rollback(db);
            db_fail(db, "cannot apply %s to %s: %s", db_schema_file(v), db->path, m);
            free(m);
            return -1;
        }
        char sql[96];
        snprintf(sql, sizeof sql, "PRAGMA user_version = %d; PRAGMA application_id = %d", v,
                 DB_APPLICATION_ID);
        if (db_exec(db, sql) != 0) {
            db_rollback(db);
            return -1;
        }
    }
    return db_commit(db);
}

int db_open(const char *path, int flags, struct db **out, char **cause)
{
    struct db *db = xcalloc(1, sizeof *db);
    *out = NULL;
    db->path = xstrdup(path);
    char *dir = path_dirname(path), real[4096];
    db->dir = realpath(dir, real) ? xstrdup(real) : xstrdup(dir); /* run directories hang off it */
    free(dir);
    db->readonly = (flags & DB_READONLY) != 0;
    struct stat st;
    if (stat(path, &st) != 0 && !(flags & DB_CREATE)) {
        set_cause(cause, "cannot open database %s: %s", path, strerror(errno));
        goto fail;
    }
    int oflags = db->readonly ? SQLITE_OPEN_READONLY
                              : SQLITE_OPEN_READWRITE | (flags & DB_CREATE ? SQLITE_OPEN_CREATE : 0);
    if (sqlite3_open_v2(path, &db->h, oflags | SQLITE_OPEN_NOMUTEX, NULL) != SQLITE_OK) {
        set_cause(cause, "cannot open database %s: %s", path,
                  db->h ? sqlite3_errmsg(db->h) : "out of memory");
        goto fail;
    }
    const char *bt = getenv("SWEEP_BUSY_TIMEOUT_MS");
    sqlite3_busy_timeout(db->h, bt && *bt ? atoi(bt) : 10000);
    sqlite3_extended_result_codes(db->h, 0);
    if (db->readonly) {
        int v = db_version(db);
        if (v < 0) {
            set_cause(cause, "cannot read %s: %s", path, sqlite3_errmsg(db->h));
            goto fail;
        }
        if (pragma_int(db, "PRAGMA application_id") != DB_APPLICATION_ID) {
            set_cause(cause, "%s is not a sweep database", path);
            goto fail;
        }
        if (v < DB_SCHEMA_VERSION) {
            set_cause(cause, "%s has schema version %d, older than %d: `sweep resume --db %s` upgrades it",
                      path, v, DB_SCHEMA_VERSION, path);
            goto fail;
        }
        if (v > DB_SCHEMA_VERSION) {
            set_cause(cause, "%s has schema version %d, newer than this sweep understands (%d)", path, v,
                      DB_SCHEMA_VERSION);
            goto fail;
        }
        db_exec(db, "PRAGMA query_only = ON");
    } else {
        /* a new file: 16 KiB pages (fewer, fuller B-tree pages: a 100,000-job insert costs about a quarter
         * less than with 4 KiB); only possible before the first write */
        if (pragma_int(db, "SELECT count(*) FROM sqlite_schema") == 0) db_exec(db, "PRAGMA page_size = 16384");
        if (db_exec(db, "PRAGMA journal_mode = WAL") != 0 ||
            db_exec(db, "PRAGMA synchronous = NORMAL") != 0 || db_exec(db, "PRAGMA foreign_keys = ON") != 0) {
            set_cause(cause, "cannot configure %s: %s", path, db_errmsg(db));
            goto fail;
        }
        if (migrate(db) != 0) {
            set_cause(cause, "%s", db_errmsg(db));
            goto fail;
        }
    }
    *out = db;
    return 0;
fail:
    db_close(db);
    return -1;
}

void db_close(struct db *db)
{
    if (!db) return;
    for (int i = 0; i < db->ncache; i++)
        sqlite3_finalize(db->cache[i].st);
    if (db->h) {
        db_rollback(db);
        sqlite3_close(db->h);
    }
    free(db->path);
    free(db->dir);
    free(db->err);
    free(db);
}

/* ---- lease ---- */

static int owner_read(struct db *db, struct db_owner *o, char *boot, unsigned long long *pstart,
                      double *expires)
{
    sqlite3_stmt *st =
        db_stmt(db, "SELECT r.id, r.host, r.pid, r.pid_start, r.boot_id, r.heartbeat_at, "
                    "l.expires_at FROM lease l JOIN runners r ON r.id = l.runner_id WHERE l.id = 1");
    if (!st) return -1;
    int rc = sqlite3_step(st);
    if (rc == SQLITE_DONE) return 0;
    if (rc != SQLITE_ROW) return db_fail_sqlite(db, "cannot read the lease");
    memset(o, 0, sizeof *o);
    o->runner_id = sqlite3_column_int64(st, 0);
    snprintf(o->host, sizeof o->host, "%s", (const char *)sqlite3_column_text(st, 1));
    o->pid = sqlite3_column_int(st, 2);
    *pstart = (unsigned long long)sqlite3_column_int64(st, 3);
    snprintf(boot, 64, "%s", (const char *)sqlite3_column_text(st, 4));
    o->heartbeat_age = now_wall() - sqlite3_column_double(st, 5);
    *expires = sqlite3_column_double(st, 6);
    sqlite3_reset(st);
    char host[256], myboot[64];
    proc_hostname(host);
    proc_boot_id(myboot);
    if (!strcmp(host, o->host) && !strcmp(myboot, boot))
        o->alive = o->pid != getpid() && proc_alive(o->pid, *pstart); /* provable on this host and boot */
    else
        o->alive = now_wall() <= *expires; /* another host or boot: trust the lease until it expires */
    return 1;
}

int db_lease_owner(struct db *db, struct db_owner *owner)
{
    char boot[64];
    unsigned long long ps;
    double exp;
    return owner_read(db, owner, boot, &ps, &exp);
}

int db_lease_acquire(struct db *db, int slots, int cores, const char *cmdline, long long *runner_id,
                     struct db_owner *owner, int *took_over)
{
    char boot[64], host[256];
    unsigned long long ps;
    double exp, now = now_wall();
    *took_over = 0;
    if (db_begin(db) != 0) return -1;
    int have = owner_read(db, owner, boot, &ps, &exp);
    if (have < 0) goto fail;
    if (have == 1 && owner->alive) {
        db_rollback(db);
        return 1;
    }
    if (have == 1) {
        sqlite3_stmt *st = db_stmt(db, "UPDATE runners SET stopped_at = ?, stop_reason = 'dead' "
                                       "WHERE id = ? AND stopped_at IS NULL");
        if (!st) goto fail;
        sqlite3_bind_double(st, 1, now);
        sqlite3_bind_int64(st, 2, owner->runner_id);
        if (db_step_done(db, st) != 0) goto fail;
        *took_over = 1;
    }
    proc_hostname(host);
    proc_boot_id(boot);
    sqlite3_stmt *st =
        db_stmt(db, "INSERT INTO runners(host, pid, pid_start, boot_id, started_at, heartbeat_at, "
                    "slots, cores, sweep_version, command_line) VALUES (?,?,?,?,?,?,?,?,?,?)");
    if (!st) goto fail;
    sqlite3_bind_text(st, 1, host, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(st, 2, (int)getpid());
    sqlite3_bind_int64(st, 3, (sqlite3_int64)proc_start_time(getpid()));
    sqlite3_bind_text(st, 4, boot, -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(st, 5, now);
    sqlite3_bind_double(st, 6, now);
    sqlite3_bind_int(st, 7, slots);
    sqlite3_bind_int(st, 8, cores);
    sqlite3_bind_text(st, 9, COHESIM_VERSION " (git " COHESIM_GIT ")", -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 10, cmdline, -1, SQLITE_TRANSIENT);
    if (db_step_done(db, st) != 0) goto fail;
    *runner_id = sqlite3_last_insert_rowid(db->h);
    st = db_stmt(db, "INSERT OR REPLACE INTO lease(id, runner_id, expires_at) VALUES (1, ?, ?)");
    if (!st) goto fail;
    sqlite3_bind_int64(st, 1, *runner_id);
    sqlite3_bind_double(st, 2, now + DB_LEASE_SECONDS);
    if (db_step_done(db, st) != 0) goto fail;
    if (db_commit(db) != 0) return -1;
    return 0;
fail:
    db_rollback(db);
    return -1;
}

int db_heartbeat(struct db *db, long long runner_id)
{
    double now = now_wall();
    sqlite3_stmt *st = db_stmt(db, "UPDATE runners SET heartbeat_at = ? WHERE id = ?");
    if (!st) return -1;
    sqlite3_bind_double(st, 1, now);
    sqlite3_bind_int64(st, 2, runner_id);
    if (db_step_done(db, st) != 0) return -1;
    st = db_stmt(db, "UPDATE lease SET expires_at = ? WHERE id = 1 AND runner_id = ?");
    if (!st) return -1;
    sqlite3_bind_double(st, 1, now + DB_LEASE_SECONDS);
    sqlite3_bind_int64(st, 2, runner_id);
    if (db_step_done(db, st) != 0) return -1;
    return sqlite3_changes(db->h) == 0 ? 1 : 0;
}

int db_lease_release(struct db *db, long long runner_id, const char *reason)
{
    if (db_begin(db) != 0) return -1;
    sqlite3_stmt *st = db_stmt(db, "DELETE FROM lease WHERE id = 1 AND runner_id = ?");
    if (!st) goto fail;
    sqlite3_bind_int64(st, 1, runner_id);
    if (db_step_done(db, st) != 0) goto fail;
    st = db_stmt(db, "UPDATE runners SET stopped_at = ?, stop_reason = ?, heartbeat_at = ? WHERE id = ?");
    if (!st) goto fail;
    double now = now_wall();
    sqlite3_bind_double(st, 1, now);
    sqlite3_bind_text(st, 2, reason, -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(st, 3, now);
    sqlite3_bind_int64(st, 4, runner_id);
    if (db_step_done(db, st) != 0) goto fail;
    return db_commit(db);
fail:
    db_rollback(db);
    return -1;
}

/* db.c: see db.h. */
#include "db.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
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

/* ---- opening: what is checked before anything is written ----
 *
 * A file sweep refuses must be left exactly as it was: not switched to WAL, no -wal/-shm/-journal created
 * beside it. So the checks run in this order, each before anything that could write:
 *   1. header_check: the first 100 bytes read with plain read(2), before SQLite opens the file (an SQLite
 *      connection creates -wal/-shm beside a WAL database even to read it).
 *   2. for writing commands: the file and its directory must be writable (SQLite keeps -wal/-shm there).
 *   3. SQLite opens the file: application_id and user_version as SQLite sees them (a non-empty -wal may hold
 *      newer pages than the header of step 1), then PRAGMA quick_check over the whole file (every b-tree
 *      page and its cells, not the free space; cost measured at 0.4 s for 110 MB on a loaded 2-core
 *      machine, so about 4 s per GB at each open), and only then WAL mode and the migration. */

static unsigned be16(const unsigned char *p)
{
    return (unsigned)p[0] << 8 | p[1];
}
static unsigned long be32(const unsigned char *p)
{
    return (unsigned long)p[0] << 24 | (unsigned long)p[1] << 16 | (unsigned long)p[2] << 8 | p[3];
}

/* The database header (https://www.sqlite.org/fileformat2.html, "1.3 The Database Header"): magic at 0,
 * page size at 16 (big-endian; 1 means 65536), file change counter at 24, page count at 28 (valid when it
 * is non-zero and the counter at 92 equals the one at 24), schema cookie at 40 (0: no table was ever
 * created), user_version at 60, application_id at 68. Fields other than the magic are trusted only when
 * no non-empty PATH-wal exists: committed pages may still wait there. 0, or -1 with *cause. */
static int header_check(const char *path, off_t size, int create, char **cause)
{
    if (size == 0) {
        if (create) return 0; /* SQLite treats an empty file as a new database */
        return set_cause(cause,
                         "%s is empty (0 bytes), not a sweep database; `sweep run CAMPAIGN.yaml --db %s` "
                         "creates one",
                         path, path);
    }
    unsigned char h[100];
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return set_cause(cause, "cannot read %s: %s", path, strerror(errno));
    ssize_t n = read(fd, h, sizeof h);
    int e = errno;
    close(fd);
    if (n < 0) return set_cause(cause, "cannot read %s: %s", path, strerror(e));
    if (n < (ssize_t)sizeof h)
        return set_cause(cause, "%s is not an SQLite database (%lld bytes, shorter than an SQLite header)",
                         path, (long long)size);
    if (memcmp(h, "SQLite format 3", 16) != 0)
        return set_cause(cause, "%s is not an SQLite database (it does not start with the SQLite header)",
                         path);
    char *wal = xasprintf("%s-wal", path);
    struct stat ws;
    int hot = stat(wal, &ws) == 0 && ws.st_size > 0;
    free(wal);
    if (hot) return 0; /* SQLite reads the real header through the WAL; db_open checks it after opening */
    unsigned long ps = be16(h + 16) == 1 ? 65536 : be16(h + 16);
    if (ps < 512 || ps > 65536 || (ps & (ps - 1)))
        return set_cause(cause, "%s is damaged (its header gives an impossible page size %lu)", path, ps);
    if (size % (off_t)ps)
        return set_cause(cause,
                         "%s is damaged or truncated (%lld bytes is not a whole number of %lu-byte pages)",
                         path, (long long)size, ps);
    unsigned long pages = be32(h + 28);
    if (pages && be32(h + 24) == be32(h + 92) && (unsigned long long)size < (unsigned long long)pages * ps)
        return set_cause(cause, "%s is truncated (%lld bytes; its header says %lu pages of %lu bytes)", path,
                         (long long)size, pages, ps);
    unsigned long app = be32(h + 68), cookie = be32(h + 40);
    long ver = (long)(int32_t)be32(h + 60);
    if (app != DB_APPLICATION_ID && app != 0)
        return set_cause(cause,
                         "%s is not a sweep database (an SQLite database of another application: "
                         "application_id %lu)",
                         path, app);
    if (app == 0 && cookie != 0)
        return set_cause(
            cause, "%s is not a sweep database (an SQLite database without sweep's application_id)", path);
    if (app == 0 && !create)
        return set_cause(cause, "%s is an empty SQLite database, not a sweep database", path);
    if (ver > DB_SCHEMA_VERSION)
        return set_cause(cause,
                         "%s has schema version %ld, newer than this sweep understands (%d): use a newer "
                         "sweep",
                         path, ver, DB_SCHEMA_VERSION);
    return 0;
}

/* "file:PATH?immutable=1" with the URI's special bytes of PATH percent-encoded (fresh) */
static char *immutable_uri(const char *path)
{
    struct sbuf b = {0};
    sbuf_add(&b, "file:");
    for (const unsigned char *p = (const unsigned char *)path; *p; p++) {
        if (*p == '%' || *p == '?' || *p == '#' || *p <= 0x20 || *p >= 0x7f)
            sbuf_addf(&b, "%%%02X", *p);
        else
            sbuf_addc(&b, (char)*p);
    }
    sbuf_add(&b, "?mode=ro&immutable=1");
    return sbuf_take(&b);
}

/* PRAGMA quick_check over the whole file: 0 when it says "ok", else -1 with *cause (one line) */
static int integrity_check(struct db *db, char **cause)
{
    sqlite3_stmt *st = NULL;
    int rc = -1;
    if (sqlite3_prepare_v2(db->h, "PRAGMA quick_check(1)", -1, &st, NULL) != SQLITE_OK) {
        set_cause(cause, "%s is damaged (%s)", db->path, sqlite3_errmsg(db->h));
        goto done;
    }
    int r = sqlite3_step(st);
    const char *t = r == SQLITE_ROW ? (const char *)sqlite3_column_text(st, 0) : NULL;
    if (t && !strcmp(t, "ok")) {
        rc = 0;
        goto done;
    }
    const char *head = "*** in database main ***\n"; /* quick_check's banner before the first problem */
    if (t && !strncmp(t, head, strlen(head))) t += strlen(head);
    struct sbuf b = {0};
    sbuf_add_escaped(&b, t ? t : sqlite3_errmsg(db->h), 200);
    char *what = sbuf_take(&b);
    set_cause(cause, "%s is damaged (SQLite quick_check: %s); restore it from a copy", db->path, what);
    free(what);
done:
    sqlite3_finalize(st);
    return rc;
}

int db_open(const char *path, int flags, struct db **out, char **cause)
{
    struct db *db = xcalloc(1, sizeof *db);
    char *uri = NULL, *wal = xasprintf("%s-wal", path);
    *out = NULL;
    db->path = xstrdup(path);
    char *dir = path_dirname(path), real[4096];
    db->dir = realpath(dir, real) ? xstrdup(real) : xstrdup(dir); /* run directories hang off it */
    db->readonly = (flags & DB_READONLY) != 0;
    struct stat st, ws;
    int exists = stat(path, &st) == 0;
    if (!exists && !(flags & DB_CREATE)) {
        set_cause(cause, "cannot open database %s: %s", path, strerror(errno));
        goto fail;
    }
    if (exists && !S_ISREG(st.st_mode)) {
        set_cause(cause, "%s is not a regular file, so not a sweep database", path);
        goto fail;
    }
    if (exists && header_check(path, st.st_size, !db->readonly && (flags & DB_CREATE), cause) != 0) goto fail;
    int have_wal = stat(wal, &ws) == 0;
    int fd = exists ? open(path, O_RDWR | O_CLOEXEC) : -1;
    int file_w = fd >= 0, file_errno = errno;
    if (fd >= 0) close(fd);
    int dir_w = access(dir, W_OK) == 0, dir_errno = errno;
    int oflags;
    if (db->readonly) {
        /* A read-only SQLite connection cannot remove the -wal/-shm it creates; a read-write one removes
         * them when it closes as the last connection. So: read-write (with query_only) where possible; the
         * file opened as immutable where nobody can write it and no -wal exists (SQLite then creates
         * nothing and takes no locks); a plain read-only connection beside an existing -wal. */
        if (!have_wal && file_w && dir_w)
            oflags = SQLITE_OPEN_READWRITE;
        else if (!have_wal) {
            uri = immutable_uri(path);
            oflags = SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
        } else
            oflags = SQLITE_OPEN_READONLY;
    } else {
        if (exists && !file_w) {
            set_cause(cause,
                      "cannot write %s: %s (it is read-only; `sweep status` and `sweep query` can read it)",
                      path, strerror(file_errno));
            goto fail;
        }
        if (!dir_w) {
            set_cause(cause,
                      "cannot write %s: its directory %s is not writable (%s), and SQLite keeps %s-wal "
                      "and %s-shm there",
                      path, dir, strerror(dir_errno), path, path);
            goto fail;
        }
        oflags = SQLITE_OPEN_READWRITE | (flags & DB_CREATE ? SQLITE_OPEN_CREATE : 0);
    }
    if (sqlite3_open_v2(uri ? uri : path, &db->h, oflags | SQLITE_OPEN_NOMUTEX, NULL) != SQLITE_OK) {
        set_cause(cause, "cannot open database %s: %s", path,
                  db->h ? sqlite3_errmsg(db->h) : "out of memory");
        goto fail;
    }
    const char *bt = getenv("SWEEP_BUSY_TIMEOUT_MS");
    sqlite3_busy_timeout(db->h, bt && *bt ? atoi(bt) : 10000);
    sqlite3_extended_result_codes(db->h, 0);
    /* identity and version as SQLite sees them (the WAL included), before anything is written */
    long long app = pragma_int(db, "PRAGMA application_id");
    int v = db_version(db);
    long long ntab = pragma_int(db, "SELECT count(*) FROM sqlite_schema");
    if (app < 0 || v < 0 || ntab < 0) {
        set_cause(cause, "cannot read %s: %s", path, sqlite3_errmsg(db->h));
        goto fail;
    }
    if (db->readonly ? app != DB_APPLICATION_ID : app != DB_APPLICATION_ID && (app != 0 || ntab > 0)) {
        set_cause(cause, "%s is not a sweep database (application_id %lld)", path, app);
        goto fail;
    }
    if (v > DB_SCHEMA_VERSION) {
        set_cause(cause,
                  "%s has schema version %d, newer than this sweep understands (%d): use a newer sweep", path,
                  v, DB_SCHEMA_VERSION);
        goto fail;
    }
    if (ntab > 0 && integrity_check(db, cause) != 0) goto fail;
    if (db->readonly) {
        if (v < DB_SCHEMA_VERSION) {
            set_cause(cause, "%s has schema version %d, older than %d: `sweep resume --db %s` upgrades it",
                      path, v, DB_SCHEMA_VERSION, path);
            goto fail;
        }
        db_exec(db, "PRAGMA query_only = ON");
    } else {
        /* a new file: 16 KiB pages (fewer, fuller B-tree pages: a 100,000-job insert costs about a quarter
         * less than with 4 KiB); only possible before the first write */
        if (ntab == 0) db_exec(db, "PRAGMA page_size = 16384");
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
    free(dir);
    free(uri);
    free(wal);
    *out = db;
    return 0;
fail:
    free(dir);
    free(uri);
    free(wal);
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

/* ---- lease ----
 * Clocks: on this host and boot, whether the holder lives is decided by its pid, the start time of that
 * pid (/proc/PID/stat, defeats pid reuse) and the boot id, never by a clock, so a jump of the wall clock
 * can neither make a live runner look dead nor keep a dead one alive. Across hosts (or boots) there is no
 * shared monotonic clock, so the lease's expires_at (written from the holder's CLOCK_REALTIME, compared
 * with ours) is the only test left: it necessarily uses wall time, and a clock skew or jump of S seconds
 * between the machines lengthens or shortens the lease by S (keep the hosts NTP-synchronised).
 * heartbeat_age is informational (messages, `sweep status`). */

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

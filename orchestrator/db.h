/* db.h: the sweep database (SQLite): open, apply and migrate the schema of schema/, transactions, cached
 * statements, and the run lease.
 * Service handle: db_open / db_close. Functions return 0 or -1; the message of the last failure is kept
 * on the handle (db_errmsg). Every connection uses WAL, synchronous=NORMAL, foreign keys and a busy
 * timeout (SWEEP_BUSY_TIMEOUT_MS, default 10000 ms). Writes go through db_begin (BEGIN IMMEDIATE: the
 * write lock is taken up front, never upgraded), so a busy database gives a clean, reported failure.
 * Never use a handle in a forked child (SQLite forbids it); the process pool execs at once. */
#ifndef SWEEP_DB_H
#define SWEEP_DB_H
#include <sqlite3.h>
#include <sys/types.h>

#define DB_SCHEMA_VERSION 2
#define DB_APPLICATION_ID 1398230065 /* 'SWP1' */

enum { DB_READONLY = 1, DB_CREATE = 2 };

struct db;

/* db_open: DB_READONLY opens an existing database for reading (no migration; an older schema is refused
 * with a hint). Otherwise the database is opened read-write (created with DB_CREATE), switched to WAL and
 * migrated to DB_SCHEMA_VERSION in one transaction. A newer schema, or a file that is not a sweep
 * database, is refused. */
int db_open(const char *path, int flags, struct db **out, char **cause);
void db_close(struct db *db);
sqlite3 *db_sql(struct db *db);
const char *db_path(const struct db *db);
const char *
db_dir(const struct db *db); /* directory of the database file: run directories are relative to it */
const char *db_errmsg(const struct db *db);
/* db_fail: set the handle's message (printf-style); returns -1. */
int db_fail(struct db *db, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
int db_version(struct db *db);

/* db_stmt: a prepared statement for sql, cached on the handle by the pointer and text of sql (pass string
 * literals); reset and cleared. NULL on error (message on the handle). */
sqlite3_stmt *db_stmt(struct db *db, const char *sql);
int db_exec(struct db *db, const char *sql);
int db_begin(struct db *db); /* BEGIN IMMEDIATE, waiting up to the busy timeout */
int db_commit(struct db *db);
void db_rollback(struct db *db);
int db_in_tx(struct db *db);
/* db_step_done: sqlite3_step expecting SQLITE_DONE; -1 with the message on the handle otherwise. */
int db_step_done(struct db *db, sqlite3_stmt *st);

/* db_schema_sql: the embedded SQL of schema version v (1..DB_SCHEMA_VERSION), or NULL. */
const char *db_schema_sql(int v);
const char *db_schema_file(int v);

/* The lease: one runner at a time may launch jobs and write. */
struct db_owner { /* who holds, or last held, the lease */
    long long runner_id;
    char host[256];
    int pid;
    double heartbeat_age; /* seconds since its last heartbeat */
    int alive; /* 1: provably alive (same host and boot: pid with the same start time) or lease unexpired */
};
/* db_lease_acquire: take the lease for this process, registering a runner row. If a live runner holds it,
 * returns 1 with *owner filled (nothing written). A dead holder is marked stopped ('dead') and taken over;
 * *owner then describes it and *took_over is 1. -1 on database errors. */
int db_lease_acquire(struct db *db, int slots, int cores, const char *cmdline, long long *runner_id,
                     struct db_owner *owner, int *took_over);
/* db_lease_owner: the current holder, if any (0: none, 1: filled). Read only. */
int db_lease_owner(struct db *db, struct db_owner *owner);
/* db_heartbeat: refresh the runner row and the lease (call inside a transaction). Returns 1 when the lease
 * is no longer ours (someone took it over), 0 otherwise, -1 on error. */
int db_heartbeat(struct db *db, long long runner_id);
/* db_lease_release: drop the lease and mark the runner stopped with reason (own transaction). */
int db_lease_release(struct db *db, long long runner_id, const char *reason);
#define DB_LEASE_SECONDS 60.0
#endif

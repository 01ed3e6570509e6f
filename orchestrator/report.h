/* report.h: `sweep status`, `sweep cancel`, `sweep retry`: short transactions over a struct db handle.
 * status reads one snapshot (never blocks a runner: WAL readers do not block the writer). cancel and retry
 * are small BEGIN IMMEDIATE writes that a running `sweep run` tolerates through the busy timeout; the
 * runner notices cancelled jobs within a second and stops them itself. */
#ifndef SWEEP_REPORT_H
#define SWEEP_REPORT_H
#include <stdio.h>

#include "db.h"

/* report_status: counts per campaign and state, progress per axis value, running attempts with elapsed
 * time, ETA; verbose adds the failed jobs with their messages. */
int report_status(struct db *db, int verbose, FILE *out);
/* report_cancel: pending and running jobs (all, or those whose id or hash prefix is given) -> cancelled.
 * With no live runner, an orphaned running group is sent SIGTERM and its attempt closed. */
int report_cancel(struct db *db, int all, char **jobs, int njobs, FILE *out, char **cause);
/* report_retry: failed (failed=1) and/or cancelled jobs, or the given ones, -> pending with failures 0. */
int report_retry(struct db *db, int failed, int cancelled, char **jobs, int njobs, FILE *out, char **cause);
/* report_query: run read-only SQL (the connection is query_only) and print rows as sqlite3 does: columns
 * separated by '|', NULL as empty; header adds the column names first. */
int report_query(struct db *db, const char *sql, int header, FILE *out, char **cause);
#endif

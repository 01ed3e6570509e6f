/* report.c: see report.h. */
#include "report.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "cores.h"
#include "eta.h"
#include "jobs.h"
#include "proc.h"
#include "shim.h"
#include "xalloc.h"

static void owner_line(struct db *db, FILE *out)
{
    struct db_owner o;
    int have = db_lease_owner(db, &o);
    if (have == 1 && o.alive)
        fprintf(out, "runner: pid %d on host %s (heartbeat %.0f s ago)\n", o.pid, o.host, o.heartbeat_age);
    else if (have == 1)
        fprintf(out,
                "runner: none alive (pid %d on %s stopped answering %.0f s ago; `sweep resume` takes over)\n",
                o.pid, o.host, o.heartbeat_age);
    else
        fprintf(out, "runner: none\n");
}

int report_status(struct db *db, int verbose, FILE *out)
{
    sqlite3 *h = db_sql(db);
    db_exec(db, "BEGIN"); /* one snapshot, short */
    fprintf(out, "database %s (schema %d)\n", db_path(db), db_version(db));
    owner_line(db, out);
    /* the slots of the ETAs: the live runner's, else what `sweep resume` here would take (its cores) */
    int slots = 0;
    sqlite3_stmt *ss = NULL;
    sqlite3_prepare_v2(h, "SELECT r.slots FROM lease l JOIN runners r ON r.id = l.runner_id", -1, &ss, NULL);
    if (ss && sqlite3_step(ss) == SQLITE_ROW && sqlite3_column_type(ss, 0) != SQLITE_NULL)
        slots = sqlite3_column_int(ss, 0);
    sqlite3_finalize(ss);
    if (slots < 1) {
        struct cores_info ci;
        cores_detect("/sys/fs/cgroup", "/proc/self/cgroup", &ci);
        slots = ci.cores;
    }
    const double now = now_wall();
    sqlite3_stmt *cs = NULL;
    sqlite3_prepare_v2(
        h,
        "SELECT c.id, c.name, (SELECT axes FROM campaign_revisions r WHERE r.campaign_id = c.id "
        "ORDER BY last_run_at DESC LIMIT 1) FROM campaigns c ORDER BY c.id",
        -1, &cs, NULL);
    while (cs && sqlite3_step(cs) == SQLITE_ROW) {
        long long cid = sqlite3_column_int64(cs, 0);
        const char *name = (const char *)sqlite3_column_text(cs, 1);
        const char *axes = (const char *)sqlite3_column_text(cs, 2);
        long long n[JS_NSTATES] = {0}, total = 0;
        sqlite3_stmt *st = NULL;
        sqlite3_prepare_v2(h,
                           "SELECT j.state, count(*) FROM campaign_jobs cj JOIN jobs j ON j.id = cj.job_id "
                           "WHERE cj.campaign_id = ? GROUP BY j.state",
                           -1, &st, NULL);
        sqlite3_bind_int64(st, 1, cid);
        while (sqlite3_step(st) == SQLITE_ROW) {
            int s = job_state_parse((const char *)sqlite3_column_text(st, 0));
            if (s >= 0) n[s] = sqlite3_column_int64(st, 1), total += n[s];
        }
        sqlite3_finalize(st);
        fprintf(
            out,
            "campaign %s: %lld jobs: %lld done, %lld running, %lld pending, %lld failed, %lld cancelled\n",
            name, total, n[JS_DONE], n[JS_RUNNING], n[JS_PENDING], n[JS_FAILED], n[JS_CANCELLED]);
        struct eta ce; /* as if run alone (`sweep resume --campaign NAME`) */
        if (n[JS_PENDING] + n[JS_RUNNING] > 0 && eta_estimate(db, cid, slots, now, &ce) == 0 && ce.seconds >= 0) {
            char eta[32], most[32];
            format_duration(ce.seconds, eta, sizeof eta);
            format_duration(ce.seconds_max, most, sizeof most);
            fprintf(out,
                    "  ETA on its own %s, at most %s if every job runs to its t-max (%lld of %lld left "
                    "predicted from done jobs of their scene, model and k_n)\n",
                    eta, most, ce.same_class, ce.left);
        }
        /* progress per axis: done / total for each value */
        st = NULL;
        sqlite3_prepare_v2(h, "SELECT value FROM json_each(?)", -1, &st, NULL);
        sqlite3_bind_text(st, 1, axes ? axes : "[]", -1, SQLITE_TRANSIENT);
        while (sqlite3_step(st) == SQLITE_ROW) {
            const char *ax = (const char *)sqlite3_column_text(st, 0);
            char *path = xasprintf("$.params.\"%s\"", ax);
            sqlite3_stmt *q = NULL;
            sqlite3_prepare_v2(
                h,
                "SELECT json_extract(j.params, ?1) AS v, sum(j.state = 'done'), count(*) "
                "FROM campaign_jobs cj JOIN jobs j ON j.id = cj.job_id WHERE cj.campaign_id = ?2 "
                "GROUP BY v ORDER BY v",
                -1, &q, NULL);
            sqlite3_bind_text(q, 1, path, -1, SQLITE_TRANSIENT);
            sqlite3_bind_int64(q, 2, cid);
            fprintf(out, "  %-10s", ax);
            int k = 0;
            while (sqlite3_step(q) == SQLITE_ROW) {
                if (k && k % 6 == 0) fprintf(out, "\n  %-10s", "");
                fprintf(out, "  %s: %lld/%lld",
                        sqlite3_column_text(q, 0) ? (const char *)sqlite3_column_text(q, 0) : "-",
                        sqlite3_column_int64(q, 1), sqlite3_column_int64(q, 2));
                k++;
            }
            fprintf(out, "\n");
            sqlite3_finalize(q);
            free(path);
        }
        sqlite3_finalize(st);
    }
    sqlite3_finalize(cs);
    /* running jobs with elapsed time */
    sqlite3_stmt *st = NULL;
    sqlite3_prepare_v2(
        h,
        "SELECT j.hash, j.scene, a.attempt_no, a.started_at, a.pid, a.host, a.resumed "
        "FROM attempts a JOIN jobs j ON j.id = a.job_id WHERE a.state IN ('launching', 'running') "
        "ORDER BY a.started_at",
        -1, &st, NULL);
    int nr = 0;
    while (st && sqlite3_step(st) == SQLITE_ROW) {
        if (!nr) fprintf(out, "running:\n");
        char el[32];
        format_duration(now - sqlite3_column_double(st, 3), el, sizeof el);
        fprintf(out, "  %.12s  %-10s attempt %d%s  pid %d on %s  elapsed %s\n", sqlite3_column_text(st, 0),
                sqlite3_column_text(st, 1), sqlite3_column_int(st, 2),
                sqlite3_column_int(st, 6) ? " (resumed)" : "", sqlite3_column_int(st, 4),
                sqlite3_column_text(st, 5), el);
        nr++;
    }
    sqlite3_finalize(st);
    /* ETA (eta.h): the unfinished jobs' predicted wall times on the slots */
    struct eta e;
    if (eta_estimate(db, 0, slots, now, &e) != 0)
        fprintf(out, "ETA unknown (%s)\n", db_errmsg(db));
    else if (e.left == 0)
        fprintf(out, "nothing left to run\n");
    else if (e.seconds >= 0) {
        char eta[32], most[32];
        format_duration(e.seconds, eta, sizeof eta);
        format_duration(e.seconds_max, most, sizeof most);
        fprintf(out,
                "ETA %s, at most %s if every job runs to its t-max (%lld jobs left, %lld of them predicted "
                "from done jobs of their own scene, model and k_n; %lld done jobs; %d slot(s))\n",
                eta, most, e.left, e.same_class, e.basis, slots);
    } else {
        fprintf(out, "ETA unknown (%lld jobs left, none finished yet)\n", e.left);
    }
    if (verbose) {
        st = NULL;
        sqlite3_prepare_v2(h, "SELECT hash, scene, message FROM jobs WHERE state = 'failed' ORDER BY id", -1,
                           &st, NULL);
        int nf = 0;
        while (st && sqlite3_step(st) == SQLITE_ROW) {
            if (!nf++) fprintf(out, "failed:\n");
            fprintf(out, "  %.12s  %-10s %s\n", sqlite3_column_text(st, 0), sqlite3_column_text(st, 1),
                    sqlite3_column_text(st, 2) ? (const char *)sqlite3_column_text(st, 2) : "");
        }
        sqlite3_finalize(st);
    }
    db_exec(db, "COMMIT");
    return 0;
}

/* the WHERE clause selecting jobs: ids or hash prefixes */
static int bind_selector(sqlite3_stmt *st, int idx, const char *sel)
{
    char *end;
    long long id = strtoll(sel, &end, 10);
    if (*end == '\0' && strlen(sel) < 8) {
        sqlite3_bind_int64(st, idx, id);
        sqlite3_bind_null(st, idx + 1);
    } else {
        sqlite3_bind_null(st, idx);
        char *pat = xasprintf("%s%%", sel);
        sqlite3_bind_text(st, idx + 1, pat, -1, SQLITE_TRANSIENT);
        free(pat);
    }
    return 0;
}

int report_cancel(struct db *db, int all, char **jobs, int njobs, FILE *out, char **cause)
{
    double now = now_wall();
    struct db_owner o;
    if (db_begin(db) != 0) return set_cause(cause, "%s", db_errmsg(db));
    int have = db_lease_owner(db, &o);
    int live_runner = have == 1 && o.alive;
    long long n = 0, nrunning = 0;
    int nsel = all ? 1 : njobs;
    for (int k = 0; k < nsel; k++) {
        sqlite3_stmt *st = db_stmt(db, "SELECT id, state FROM jobs WHERE state IN ('pending', 'running') AND "
                                       "(?1 = 1 OR id = ?2 OR hash LIKE ?3)");
        if (!st) goto fail;
        sqlite3_bind_int(st, 1, all);
        if (!all) bind_selector(st, 2, jobs[k]);
        long long *ids = NULL;
        int nids = 0, *running = NULL;
        while (sqlite3_step(st) == SQLITE_ROW) {
            ids = xreallocarray(ids, (size_t)nids + 1, sizeof *ids);
            running = xreallocarray(running, (size_t)nids + 1, sizeof *running);
            ids[nids] = sqlite3_column_int64(st, 0);
            running[nids] = !strcmp((const char *)sqlite3_column_text(st, 1), "running");
            nids++;
        }
        sqlite3_reset(st);
        if (!all && nids == 0) fprintf(out, "sweep cancel: no pending or running job matches %s\n", jobs[k]);
        for (int i = 0; i < nids; i++) {
            sqlite3_stmt *u =
                db_stmt(db, "UPDATE jobs SET state = 'cancelled', message = 'cancelled by sweep "
                            "cancel', state_changed_at = ?1, ended_at = ?1 WHERE id = ?2");
            if (!u) goto fail_ids;
            sqlite3_bind_double(u, 1, now);
            sqlite3_bind_int64(u, 2, ids[i]);
            if (db_step_done(db, u) != 0) goto fail_ids;
            n++;
            if (!running[i]) continue;
            nrunning++;
            if (live_runner) continue; /* the runner sees the state and stops the job itself */
            /* no runner alive: stop the orphaned group, if any, and close its attempt */
            sqlite3_stmt *a =
                db_stmt(db, "SELECT a.id, j.run_dir FROM attempts a JOIN jobs j ON j.id = a.job_id "
                            "WHERE a.job_id = ? AND a.state IN ('launching', 'running')");
            if (!a) goto fail_ids;
            sqlite3_bind_int64(a, 1, ids[i]);
            while (sqlite3_step(a) == SQLITE_ROW) {
                long long aid = sqlite3_column_int64(a, 0);
                char *rd = path_join(db_dir(db), (const char *)sqlite3_column_text(a, 1));
                struct shim_start ss;
                if (shim_dir_busy(rd) && shim_read_start(rd, aid, &ss) == 0 && ss.pgid > 1)
                    killpg(ss.pgid, SIGTERM);
                free(rd);
            }
            sqlite3_reset(a);
            sqlite3_stmt *ua =
                db_stmt(db, "UPDATE attempts SET state = 'cancelled', ended_at = ?, reason = "
                            "'cancelled by sweep cancel (no runner alive)' WHERE job_id = ? AND "
                            "state IN ('launching', 'running')");
            if (!ua) goto fail_ids;
            sqlite3_bind_double(ua, 1, now);
            sqlite3_bind_int64(ua, 2, ids[i]);
            if (db_step_done(db, ua) != 0) goto fail_ids;
        }
        free(ids);
        free(running);
        continue;
    fail_ids:
        free(ids);
        free(running);
        goto fail;
    }
    if (db_commit(db) != 0) return set_cause(cause, "%s", db_errmsg(db));
    fprintf(out, "cancelled %lld job(s)", n);
    if (nrunning && live_runner)
        fprintf(out, "; the runner (pid %d on %s) stops the %lld running one(s)", o.pid, o.host, nrunning);
    fprintf(out, "\n");
    return 0;
fail:
    set_cause(cause, "%s", db_errmsg(db));
    db_rollback(db);
    return -1;
}

int report_retry(struct db *db, int failed, int cancelled, char **jobs, int njobs, FILE *out, char **cause)
{
    double now = now_wall();
    if (db_begin(db) != 0) return set_cause(cause, "%s", db_errmsg(db));
    long long n = 0;
    int nsel = njobs ? njobs : 1;
    for (int k = 0; k < nsel; k++) {
        sqlite3_stmt *st =
            db_stmt(db, "UPDATE jobs SET state = 'pending', failures = 0, not_before = NULL, "
                        "message = 'retry requested', state_changed_at = ?1 WHERE "
                        "((?2 = 1 AND state = 'failed') OR (?3 = 1 AND state = 'cancelled') OR "
                        "(?6 = 1 AND state IN ('failed', 'cancelled') AND (id = ?4 OR hash LIKE ?5)))");
        if (!st) goto fail;
        sqlite3_bind_double(st, 1, now);
        sqlite3_bind_int(st, 2, failed && !njobs);
        sqlite3_bind_int(st, 3, cancelled && !njobs);
        if (njobs) bind_selector(st, 4, jobs[k]);
        sqlite3_bind_int(st, 6, njobs > 0);
        if (db_step_done(db, st) != 0) goto fail;
        int c = sqlite3_changes(db_sql(db));
        if (njobs && c == 0) fprintf(out, "sweep retry: no failed or cancelled job matches %s\n", jobs[k]);
        n += c;
    }
    if (db_commit(db) != 0) return set_cause(cause, "%s", db_errmsg(db));
    struct db_owner o;
    int live = db_lease_owner(db, &o) == 1 && o.alive;
    fprintf(out, "%lld job(s) back to pending%s\n", n,
            n == 0 ? ""
            : live ? "; the running sweep picks them up"
                   : "; run `sweep resume` to run them");
    return 0;
fail:
    set_cause(cause, "%s", db_errmsg(db));
    db_rollback(db);
    return -1;
}

int report_query(struct db *db, const char *sql, int header, FILE *out, char **cause)
{
    sqlite3 *h = db_sql(db);
    const char *tail = sql;
    while (tail && *tail) {
        sqlite3_stmt *st = NULL;
        if (sqlite3_prepare_v2(h, tail, -1, &st, &tail) != SQLITE_OK)
            return set_cause(cause, "%s", sqlite3_errmsg(h));
        if (!st) break; /* whitespace or a comment */
        int nc = sqlite3_column_count(st), rc;
        if (header && nc > 0)
            for (int i = 0; i < nc; i++)
                fprintf(out, "%s%s", sqlite3_column_name(st, i), i + 1 < nc ? "|" : "\n");
        while ((rc = sqlite3_step(st)) == SQLITE_ROW)
            for (int i = 0; i < nc; i++) {
                const unsigned char *t = sqlite3_column_text(st, i);
                fprintf(out, "%s%s", t ? (const char *)t : "", i + 1 < nc ? "|" : "\n");
            }
        if (rc != SQLITE_DONE) {
            set_cause(cause, "%s", sqlite3_errmsg(h));
            sqlite3_finalize(st);
            return -1;
        }
        sqlite3_finalize(st);
    }
    return 0;
}

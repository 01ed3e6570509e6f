/* test_store.c: the database layer and its helpers: SHA-256 vectors, canonical floats, N_c^eff, core
 * detection from cgroup/SLURM fixtures, schema creation and migration from version 1, refusal of newer or
 * foreign files, the state-machine trigger, idempotent and shared job insertion, summary ingestion and its
 * contract checks (garbage stores nothing), the lease (alive, dead, other host), the ETA, and the
 * classification of an attempt's end. Scratch files under /tmp/sweep-test-store-PID. */
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <unistd.h>

#include "cores.h"
#include "db.h"
#include "dbq.h"
#include "eta.h"
#include "fixtures.h"
#include "harness.h"
#include "ingest.h"
#include "jobs.h"
#include "proc.h"
#include "schema_sql.h"
#include "sha256.h"
#include "xalloc.h"

static char *tmp;
static struct tables T;

static void put(const char *path, const char *text)
{
    char *dir = path_dirname(path);
    mkdir_p(dir);
    free(dir);
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static double qd(struct db *db, const char *sql)
{
    sqlite3_stmt *st = NULL;
    double v = NAN;
    if (sqlite3_prepare_v2(db_sql(db), sql, -1, &st, NULL) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
        v = sqlite3_column_double(st, 0);
    sqlite3_finalize(st);
    return v;
}

static void test_sha256(void)
{
    char h[65];
    sha256_hex("", 0, h);
    CHECK(!strcmp(h, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"), "sha256('') = %s",
          h);
    sha256_hex("abc", 3, h);
    CHECK(!strcmp(h, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"), "sha256(abc) = %s",
          h);
    const char *m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    sha256_hex(m, strlen(m), h);
    CHECK(!strcmp(h, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"),
          "sha256(448 bits) = %s", h);
    /* one million 'a', fed in uneven pieces (FIPS 180-2 appendix B.3) */
    struct sha256 c;
    unsigned char d[32], buf[997];
    memset(buf, 'a', sizeof buf);
    sha256_init(&c);
    size_t left = 1000000;
    while (left) {
        size_t n = left < sizeof buf ? left : sizeof buf;
        sha256_update(&c, buf, n);
        left -= n;
    }
    sha256_final(&c, d);
    CHECK(d[0] == 0xcd && d[1] == 0xc7 && d[2] == 0x6e && d[31] == 0xd0, "sha256(1e6 x a) = cdc76e...d0");
}

static void test_canon(void)
{
    CHECK(canon_double(0.1 + 0.2) == canon_double(0.3), "0.1 + 0.2 canonicalises to 0.3");
    CHECK(!signbit(canon_double(-0.0)), "-0 folds to +0");
    CHECK(canon_double(123456789012345.0) == 123456789012000.0, "12 significant digits: %.17g",
          canon_double(123456789012345.0));
    CHECK(canon_double(1e-300) == 1e-300, "tiny values survive");
    char buf[64];
    struct pval v = {canon_double(2e5), 0, NULL};
    CHECK(!strcmp(pval_format(PT_DOUBLE, &v, buf), "200000"), "2e5 prints as 200000");
    double x;
    CHECK(nc_eff("hooke_jkr", 100, 2e5, 8.7, &x), "Nc_eff defined for hooke_jkr");
    CHECK_REL(x, pow(100, 1.5) * pow(2e5, -0.5) * pow(8.7, -0.25), 1e-12,
              "Nc_eff hooke_jkr = Nc^3/2 kn^-1/2 Q^-1/4");
    CHECK(nc_eff("hertz_dmt", 100, 2e5, 8.7, &x), "Nc_eff defined for hertz_dmt");
    CHECK_REL(x, pow(100, 4.0 / 3) * pow(2e5, -1.0 / 3) * pow(8.7, -0.75), 1e-12,
              "Nc_eff hertz_dmt = Nc^4/3 kn^-1/3 Q^-3/4");
    CHECK(!nc_eff("hooke_dmt_hyst", 100, 2e5, 8.7, &x), "Nc_eff undefined for hooke_dmt_hyst");
    char *rd = jobs_run_dir("/x/y/camp.db", "0123456789abcdef0123");
    CHECK(!strcmp(rd, "camp.runs/0123456789abcdef"), "run dir %s", rd);
    free(rd);
}

static void test_cores(void)
{
    CHECK(cores_from_cpu_max("150000 100000\n") == 2, "cpu.max 1.5 cores rounds up to 2");
    CHECK(cores_from_cpu_max("100000 100000") == 1, "cpu.max 1 core");
    CHECK(cores_from_cpu_max("max 100000") == 0, "cpu.max unlimited");
    CHECK(cores_from_slurm_list("4(x2),2") == 4, "SLURM_JOB_CPUS_PER_NODE first entry");
    CHECK(cores_from_slurm_list("x") == 0, "malformed SLURM list");
    char *root = xasprintf("%s/cg2", tmp), *pc = xasprintf("%s/cgroup2.txt", tmp), *f;
    put(pc, "0::/a/b\n");
    f = xasprintf("%s/a/b/cpu.max", root);
    put(f, "max 100000\n");
    free(f);
    f = xasprintf("%s/a/cpu.max", root);
    put(f, "300000 100000\n");
    free(f);
    struct cores_info ci;
    unsetenv("SLURM_CPUS_PER_TASK");
    unsetenv("SLURM_CPUS_ON_NODE");
    unsetenv("SLURM_JOB_CPUS_PER_NODE");
    cores_detect(root, pc, &ci);
    CHECK(ci.cgroup == 3, "cgroup v2 quota of an ancestor found: %d (%s)", ci.cgroup, ci.why);
    CHECK(ci.cores == (ci.affinity < 3 ? ci.affinity : 3), "cores = min(affinity, quota): %s", ci.why);
    free(root);
    free(pc);
    root = xasprintf("%s/cg1", tmp);
    pc = xasprintf("%s/cgroup1.txt", tmp);
    put(pc, "5:memory:/x\n4:cpu,cpuacct:/x\n");
    f = xasprintf("%s/cpu,cpuacct/x/cpu.cfs_quota_us", root);
    put(f, "100000\n");
    free(f);
    f = xasprintf("%s/cpu,cpuacct/x/cpu.cfs_period_us", root);
    put(f, "100000\n");
    free(f);
    cores_detect(root, pc, &ci);
    CHECK(ci.cgroup == 1 && ci.cores == 1, "cgroup v1 quota of one core: %s", ci.why);
    setenv("SLURM_CPUS_PER_TASK", "1", 1);
    cores_detect("/nonexistent", "/nonexistent", &ci);
    CHECK(ci.slurm == 1 && ci.cores == 1, "SLURM_CPUS_PER_TASK limits: %s", ci.why);
    unsetenv("SLURM_CPUS_PER_TASK");
    cores_detect("/nonexistent", "/nonexistent", &ci);
    CHECK(ci.cores >= 1 && ci.cgroup == 0 && ci.slurm == 0, "no limits: affinity only: %s", ci.why);
    free(root);
    free(pc);
}

static struct campaign *load(const char *yaml)
{
    struct campaign *c = NULL;
    char *errors = NULL;
    if (campaign_parse("t.yaml", yaml, strlen(yaml), describe, &T, &c, &errors) != 0)
        printf("errors: %s", errors);
    free(errors);
    return c;
}

static void test_schema(void)
{
    char *path = xasprintf("%s/new.db", tmp), *cause = NULL;
    struct db *db = NULL;
    CHECK(db_open(path, DB_CREATE, &db, &cause) == 0, "create: %s", cause ? cause : "");
    CHECK(db && db_version(db) == DB_SCHEMA_VERSION, "schema version %d", db ? db_version(db) : -1);
    CHECK(db && q1(db, "PRAGMA application_id") == DB_APPLICATION_ID, "application id set");
    CHECK(db &&
              q1(db, "SELECT count(*) FROM sqlite_schema WHERE name IN ('jobs','attempts','runners','lease',"
                     "'results','job_profiles','job_results','campaign_jobs')") == 8,
          "tables and views exist");
    sqlite3_stmt *st = NULL;
    sqlite3_prepare_v2(db_sql(db), "PRAGMA journal_mode", -1, &st, NULL);
    CHECK(sqlite3_step(st) == SQLITE_ROW && !strcmp((const char *)sqlite3_column_text(st, 0), "wal"),
          "WAL mode");
    sqlite3_finalize(st);
    db_exec(db, "INSERT INTO jobs(hash, scene, params, run_dir, created_at, state_changed_at) "
                "VALUES ('h1', 'incline', '{}', 'r', 0, 0)");
    CHECK(db_exec(db, "UPDATE jobs SET state = 'done' WHERE hash = 'h1'") != 0 &&
              strstr(db_errmsg(db), "illegal job state transition"),
          "pending -> done is refused by the trigger: %s", db_errmsg(db));
    CHECK(db_exec(db, "UPDATE jobs SET state = 'bogus' WHERE hash = 'h1'") != 0, "CHECK constraint on state");
    CHECK(db_exec(db, "UPDATE jobs SET state = 'running' WHERE hash = 'h1'") == 0 &&
              db_exec(db, "UPDATE jobs SET state = 'done' WHERE hash = 'h1'") == 0,
          "pending -> running -> done is allowed");
    CHECK(q1(db, "SELECT count(*) FROM events WHERE job_id = (SELECT id FROM jobs WHERE hash = 'h1')") == 2,
          "state changes are logged in events");
    db_close(db);
    db = NULL;
    /* the same file again: nothing to migrate, data kept */
    CHECK(db_open(path, 0, &db, &cause) == 0 && q1(db, "SELECT count(*) FROM jobs") == 1,
          "reopen keeps data");
    db_close(db);
    db = NULL;

    /* a version-1 database (as an older sweep left it) is migrated, keeping its rows */
    char *old = xasprintf("%s/v1.db", tmp);
    sqlite3 *h = NULL;
    sqlite3_open(old, &h);
    sqlite3_exec(h, sweep_schema_001, NULL, NULL, NULL);
    sqlite3_exec(h,
                 "PRAGMA user_version = 1; PRAGMA application_id = 1398230065; INSERT INTO jobs(hash, scene, "
                 "params, run_dir, created_at, state_changed_at) VALUES ('old', 'incline', '{}', 'r', 0, 0)",
                 NULL, NULL, NULL);
    sqlite3_close(h);
    CHECK(db_open(old, DB_READONLY, &db, &cause) != 0 && strstr(cause, "older"),
          "read-only open refuses v1: %s", cause ? cause : "");
    db = NULL;
    CHECK(db_open(old, 0, &db, &cause) == 0 && db_version(db) == 2, "v1 migrated to v2");
    CHECK(db && q1(db, "SELECT count(*) FROM jobs WHERE hash = 'old'") == 1, "migration keeps jobs");
    CHECK(db && q1(db, "SELECT count(*) FROM sqlite_schema WHERE name = 'job_results'") == 1,
          "migration adds views");
    db_close(db);
    db = NULL;
    /* newer and foreign files are refused, untouched */
    sqlite3_open(old, &h);
    sqlite3_exec(h, "PRAGMA user_version = 99", NULL, NULL, NULL);
    sqlite3_close(h);
    free(cause);
    cause = NULL;
    CHECK(db_open(old, 0, &db, &cause) != 0 && strstr(cause, "newer"), "newer schema refused: %s",
          cause ? cause : "");
    db = NULL;
    char *foreign = xasprintf("%s/foreign.db", tmp);
    sqlite3_open(foreign, &h);
    sqlite3_exec(h, "CREATE TABLE x(a)", NULL, NULL, NULL);
    sqlite3_close(h);
    free(cause);
    cause = NULL;
    CHECK(db_open(foreign, 0, &db, &cause) != 0 && strstr(cause, "not a sweep database"),
          "foreign file refused: %s", cause ? cause : "");
    free(cause);
    free(foreign);
    free(old);
    free(path);
}

static void test_jobs(void)
{
    char *path = xasprintf("%s/jobs.db", tmp), *cause = NULL;
    struct db *db = NULL;
    db_open(path, DB_CREATE, &db, &cause);
    struct jobs_prov prov = {"test", "/bin/dem", "dem test", NULL};
    struct jobs_counts n;
    struct campaign *a = load("campaign: A\nscene: incline\nparams: {Nc: 100, kn: 2e5, Q: 8.7}\naxes:\n"
                              "  theta: [20, 25, 30]\n  H: [10, 20]\n");
    CHECK(a && jobs_apply(db, a, &prov, &n) == 0, "apply A: %s", db_errmsg(db));
    CHECK(n.n_jobs == 6 && n.n_new == 6, "A: 6 jobs, 6 new (got %zu, %zu)", n.n_jobs, n.n_new);
    CHECK(jobs_apply(db, a, &prov, &n) == 0 && n.n_jobs == 6 && n.n_new == 0 && n.by_state[JS_PENDING] == 6,
          "relaunch of A inserts nothing (new %zu)", n.n_new);
    CHECK(q1(db, "SELECT count(*) FROM campaign_revisions") == 1, "same text: one revision");
    struct campaign *b =
        load("campaign: B\nscene: incline\nparams: {Nc: 100, kn: 2e5, Q: 8.7, H: 20}\naxes:\n"
             "  theta: [25, 30, 35, 40]\n");
    CHECK(b && jobs_apply(db, b, &prov, &n) == 0 && n.n_jobs == 4 && n.n_new == 2,
          "B shares 2 of its 4 jobs with A (new %zu)", n.n_new);
    CHECK(q1(db, "SELECT count(*) FROM jobs") == 8, "8 distinct jobs");
    CHECK(q1(db, "SELECT count(*) FROM campaign_jobs") == 10, "10 memberships");
    struct campaign *a2 = load("campaign: A\nscene: incline\nparams: {Nc: 100, kn: 2e5, Q: 8.7}\naxes:\n"
                               "  theta: [20, 25, 30, 35]\n  H: [10, 20]\n");
    CHECK(a2 && jobs_apply(db, a2, &prov, &n) == 0 && n.n_jobs == 8 && n.n_new == 1,
          "extending A by theta=35 adds 1 job (H=20 exists through B; new %zu)", n.n_new);
    CHECK(q1(db, "SELECT count(*) FROM campaign_revisions WHERE campaign_id = 1") == 2,
          "extended text: new revision");
    CHECK(q1(db, "SELECT count(*) FROM jobs WHERE theta = 30 AND H = 10 AND Nc = 100 AND kn = 200000 AND "
                 "model = 'hooke_jkr' AND steps = 10 AND tag = 'x' AND seed IS NOT NULL") == 1,
          "parameters are columns, including ones added for this solver (steps, tag)");
    CHECK(q1(db, "SELECT count(*) FROM param_columns WHERE param IN ('steps', 'tag')") == 2,
          "new columns recorded");
    CHECK_REL(qd(db, "SELECT Nc_eff FROM jobs LIMIT 1"), pow(100, 1.5) * pow(2e5, -0.5) * pow(8.7, -0.25),
              1e-12, "Nc_eff stored");
    struct jobs_counts p;
    CHECK(jobs_plan(db, b, 0, stdout, &p) == 0 && p.n_jobs == 4 && p.n_new == 0 &&
              p.by_state[JS_PENDING] == 4,
          "plan of B: all known, pending");
    db_exec(db, "UPDATE jobs SET state = 'running' WHERE theta = 40");
    db_exec(db, "UPDATE jobs SET state = 'done' WHERE theta = 40");
    CHECK(jobs_plan(NULL, b, 0, stdout, &p) == 0 && p.n_new == 4, "plan without a database: all new");
    CHECK(jobs_plan(db, b, 0, stdout, &p) == 0 && p.by_state[JS_DONE] == 1, "plan sees the done job");

    /* ingestion of a summary */
    char *rd = xasprintf("%s/run1", tmp), *sf = xasprintf("%s/run1/summary.yaml", tmp);
    put(sf, "scene: incline\nmodel: hooke_jkr\nn_grains: 4800\nsteps: 1000\nsim_time: 300\nwall_s: 12.5\n"
            "particle_steps_per_s: 3.84e5\ndem_version: \"0.1.0\"\nv_s: 1.25\nh_c: 3.5\nphi_bulk: 0.58\n"
            "yield_z: .nan\nyield_tau: .nan\nyield_sigma: .nan\nsteady: 1\narrested: 0\nextra_key: hello\n");
    long long jid = q1(db, "SELECT id FROM jobs WHERE theta = 40");
    db_begin(db);
    CHECK(ingest_summary(db, jid, 0, rd, &cause) == 0, "ingest summary: %s %s", cause ? cause : "",
          db_errmsg(db));
    db_commit(db);
    CHECK_REL(qd(db, "SELECT v_s FROM job_results WHERE campaign = 'B'"), 1.25, 0, "v_s through job_results");
    CHECK(q1(db, "SELECT steady FROM results") == 1 && q1(db, "SELECT n_grains FROM results") == 4800,
          "flags and ints");
    CHECK(q1(db, "SELECT yield_z IS NULL FROM results") == 1 &&
              q1(db, "SELECT count(*) FROM result_scalars WHERE key = 'yield_z' AND value = '.nan'") == 1,
          ".nan is no fake number: NULL in results, text in result_scalars");
    CHECK(q1(db, "SELECT count(*) FROM result_scalars WHERE key = 'extra_key' AND value = 'hello'") == 1,
          "unknown keys kept in result_scalars");
    CHECK(q1(db, "SELECT count(*) FROM job_results") == 1, "only done jobs in job_results");
    db_begin(db);
    CHECK(ingest_summary(db, jid, 0, rd, &cause) == 0 && q1(db, "SELECT count(*) FROM result_scalars") == 17,
          "re-ingestion replaces, never duplicates");
    db_commit(db);
    char *rd2 = xasprintf("%s/run-missing", tmp);
    CHECK(ingest_summary(db, jid, 0, rd2, &cause) == 1 && strstr(cause, "no summary.yaml"),
          "missing summary: %s", cause ? cause : "");
    free(rd2);
    free(rd);
    free(sf);
    campaign_destroy(a);
    campaign_destroy(a2);
    campaign_destroy(b);
    db_close(db);
    free(cause);
    free(path);
}

/* a minimal result.h5 in the layout of schema/result-h5.md; bad_sum corrupts the checksum of phi */
static uint64_t fnv(const void *p, size_t n)
{
    const unsigned char *b = p;
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 0x100000001b3ULL;
    return h;
}

static void h5_dataset(hid_t g, const char *name, const double *v, hsize_t n, int bad_sum)
{
    hid_t sp = H5Screate_simple(1, &n, NULL);
    hid_t d = H5Dcreate2(g, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    unsigned long long sum = fnv(v, n * sizeof *v) + (bad_sum ? 1 : 0);
    hid_t as = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(d, "fnv1a64", H5T_STD_U64LE, as, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_ULLONG, &sum);
    H5Aclose(a);
    H5Sclose(as);
    H5Dclose(d);
    H5Sclose(sp);
}

static void write_result_h5(const char *path, int bad_sum, int complete)
{
    hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    hid_t as = H5Screate(H5S_SCALAR), st = H5Tcopy(H5T_C_S1);
    H5Tset_size(st, 15);
    hid_t a = H5Acreate2(f, "layout", st, as, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, st, "cohesim-result");
    H5Aclose(a);
    long long one = 1, comp = complete;
    a = H5Acreate2(f, "layout_version", H5T_STD_I64LE, as, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_LLONG, &one);
    H5Aclose(a);
    a = H5Acreate2(f, "complete", H5T_STD_I64LE, as, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_LLONG, &comp);
    H5Aclose(a);
    hid_t g = H5Gcreate2(f, "profiles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    double z[4] = {0.5, 1.5, 2.5, 3.5}, vx[4] = {0.1, 0.4, 0.9, 1.6}, phi[4] = {0.6, 0.59, 0.58, NAN};
    h5_dataset(g, "z", z, 4, 0);
    h5_dataset(g, "v_x", vx, 4, 0);
    h5_dataset(g, "phi", phi, 4, bad_sum);
    H5Gclose(g);
    H5Tclose(st);
    H5Sclose(as);
    H5Fclose(f);
}

static void test_profiles(void)
{
    char *path = xasprintf("%s/prof.db", tmp), *cause = NULL;
    struct db *db = NULL;
    db_open(path, DB_CREATE, &db, &cause);
    db_exec(db, "INSERT INTO jobs(id, hash, scene, params, run_dir, created_at, state_changed_at) "
                "VALUES (7, 'p7', 'incline', '{}', 'r', 0, 0)");
    char *rd = xasprintf("%s/prun", tmp), *h5 = xasprintf("%s/prun/result.h5", tmp);
    mkdir_p(rd);
    long n = 0;
    CHECK(ingest_profiles(db, 7, rd, &n, &cause) == 1 && strstr(cause, "no result.h5"),
          "no file: nothing, said so");
    write_result_h5(h5, 0, 1);
    db_begin(db);
    CHECK(ingest_profiles(db, 7, rd, &n, &cause) == 0 && n == 8, "two quantities x 4 nodes ingested (%ld)",
          n);
    db_commit(db);
    CHECK_REL(qd(db, "SELECT value FROM job_profiles WHERE job_id = 7 AND quantity = 'v_x' AND i = 2"), 0.9,
              0, "v_x at node 2");
    CHECK_REL(qd(db, "SELECT z FROM job_profiles WHERE job_id = 7 AND quantity = 'phi' AND i = 3"), 3.5, 0,
              "z of node 3");
    CHECK(q1(db, "SELECT value IS NULL FROM job_profiles WHERE quantity = 'phi' AND i = 3") == 1,
          "NaN stored as NULL");
    db_begin(db);
    CHECK(ingest_profiles(db, 7, rd, &n, &cause) == 0 && q1(db, "SELECT count(*) FROM job_profiles") == 8,
          "re-ingestion replaces");
    db_commit(db);
    write_result_h5(h5, 1, 1);
    free(cause);
    cause = NULL;
    CHECK(ingest_profiles(db, 7, rd, &n, &cause) == 2 && strstr(cause, "fails its fnv1a64 checksum"),
          "a corrupt dataset is refused: %s", cause ? cause : "");
    write_result_h5(h5, 0, 0);
    CHECK(ingest_profiles(db, 7, rd, &n, &cause) == 2 && strstr(cause, "incomplete"),
          "an incomplete file is refused");
    put(h5, "not hdf5");
    CHECK(ingest_profiles(db, 7, rd, &n, &cause) == 2 && strstr(cause, "not a readable HDF5"),
          "a non-HDF5 file is refused");
    db_close(db);
    free(rd);
    free(h5);
    free(path);
    free(cause);
}

/* ingest_run: a good summary with a damaged result.h5 stores nothing (one savepoint) and sets the summary
 * aside; judged again from the set-aside copy; the contract checks of ingest_summary */
static void test_ingest_run(void)
{
    char *path = xasprintf("%s/run.db", tmp), *cause = NULL, *warn = NULL;
    struct db *db = NULL;
    db_open(path, DB_CREATE, &db, &cause);
    db_exec(db, "INSERT INTO jobs(id, hash, scene, model, params, run_dir, created_at, state_changed_at) "
                "VALUES (9, 'p9', 'incline', 'hooke_jkr', '{}', 'r', 0, 0); INSERT INTO attempts(id, job_id, "
                "attempt_no, state) VALUES (55, 9, 1, 'running')");
    char *rd = xasprintf("%s/irun", tmp), *h5 = xasprintf("%s/irun/result.h5", tmp);
    char *sf = xasprintf("%s/irun/summary.yaml", tmp),
         *aside = xasprintf("%s/irun/.sweep/attempt-55.rejected-summary.yaml", tmp);
    const char *good =
        "scene: \"incline\"\nmodel: \"hooke_jkr\"\nn_grains: 500\nsteps: 100\nsim_time: 10\n"
        "wall_s: 1.5\nparticle_steps_per_s: 3.3e4\ndem_version: \"0.1.0\"\nv_s: 1.25\nh_c: .nan\n"
        "phi_bulk: 0.58\nyield_z: .nan\nyield_tau: .nan\nyield_sigma: .nan\nsteady: 1\narrested: 0\n";
    put(sf, good);
    write_result_h5(h5, 1, 1); /* a checksum that does not match */
    db_begin(db);
    CHECK(ingest_run(db, 9, 55, rd, &warn, &cause) == 1 && strstr(cause, "fails its fnv1a64 checksum"),
          "good summary, damaged result.h5: refused: %s", cause ? cause : "");
    db_commit(db);
    CHECK(q1(db, "SELECT (SELECT count(*) FROM results) + (SELECT count(*) FROM result_scalars) + "
                 "(SELECT count(*) FROM job_profiles)") == 0,
          "nothing of it stored: the summary's rows were rolled back with the profiles");
    struct stat st;
    CHECK(stat(sf, &st) != 0 && stat(aside, &st) == 0,
          "summary.yaml set aside as attempt-55.rejected-summary.yaml");
    free(cause);
    cause = NULL;
    CHECK(ingest_run(db, 9, 55, rd, &warn, &cause) == 1 && cause &&
              strstr(cause, "fails its fnv1a64 checksum"),
          "judged again from the set-aside copy (a rolled-back record): the same reason: %s",
          cause ? cause : "");
    CHECK(q1(db, "SELECT count(*) FROM results") == 0 && stat(aside, &st) == 0, "... still nothing stored");
    /* the retry writes good outputs */
    put(sf, good);
    write_result_h5(h5, 0, 1);
    db_begin(db);
    CHECK(ingest_run(db, 9, 55, rd, &warn, &cause) == 0, "good outputs ingested");
    db_commit(db);
    CHECK(q1(db, "SELECT count(*) FROM results WHERE job_id = 9 AND attempt_id = 55 AND h_c IS NULL") == 1 &&
              q1(db, "SELECT count(*) FROM job_profiles WHERE job_id = 9") == 8,
          "results (h_c .nan as NULL) and 8 profile rows");
    /* contract checks, one line each (nothing stored, file set aside) */
    static const struct {
        const char *from, *to, *why;
    } bad[] = {
        {"v_s: 1.25\n", "", "lacks the key v_s, which every incline summary holds"},
        {"sim_time: 10\n", "sim_time: .nan\n", "sim_time = .nan is not finite"},
        {"v_s: 1.25\n", "v_s: -.inf\n", "v_s = -.inf is infinite"},
        {"v_s: 1.25\n", "v_s: \"1.25\"\n", "v_s = 1.25 is not a number (nor .nan)"},
        {"steps: 100\n", "steps: 1.5\n", "steps = 1.5 is not a whole number >= 0"},
        {"n_grains: 500\n", "n_grains: -2\n", "n_grains = -2 is not a whole number >= 0"},
        {"steady: 1\n", "steady: true\n", "steady = true is not a flag (0 or 1)"},
        {"scene: \"incline\"\n", "scene: \"ramp\"\n",
         "is the summary of a ramp run, but the job's scene is incline"},
        {"model: \"hooke_jkr\"\n", "model: \"hertz_dmt\"\n",
         "reports model hertz_dmt, but the job asked for hooke_jkr"},
        {"dem_version: \"0.1.0\"\n", "dem_version: \"\"\n", "dem_version =  is empty"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        const char *at = strstr(good, bad[i].from);
        char *text = xasprintf("%.*s%s%s", (int)(at - good), good, bad[i].to, at + strlen(bad[i].from));
        put(sf, text);
        free(cause);
        cause = NULL;
        db_begin(db);
        db_exec(db, "DELETE FROM results; DELETE FROM result_scalars; DELETE FROM job_profiles");
        int rc = ingest_run(db, 9, 0, rd, &warn, &cause);
        db_commit(db);
        CHECK(rc == 1 && cause && strstr(cause, bad[i].why) && !strchr(cause, '\n') &&
                  q1(db, "SELECT count(*) FROM results") == 0,
              "%s -> refused: %s", bad[i].to[0] ? bad[i].to : "(key removed)", cause ? cause : "");
        free(text);
    }
    db_close(db);
    free(rd);
    free(h5);
    free(sf);
    free(aside);
    free(path);
    free(cause);
    free(warn);
}

static void test_lease(void)
{
    char *path = xasprintf("%s/lease.db", tmp), *cause = NULL;
    struct db *db = NULL;
    db_open(path, DB_CREATE, &db, &cause);
    char host[256], boot[64];
    proc_hostname(host);
    proc_boot_id(boot);
    /* a live holder on this host: our parent process (alive, with its true start time) */
    char *sql =
        xasprintf("INSERT INTO runners(id, host, pid, pid_start, boot_id, started_at, heartbeat_at, slots, "
                  "cores, sweep_version, command_line) VALUES (100, '%s', %d, %llu, '%s', 0, %f, 1, 1, 'x', "
                  "'x'); INSERT INTO lease VALUES (1, 100, %f)",
                  host, (int)getppid(), proc_start_time(getppid()), boot, now_wall(), now_wall() + 60);
    db_exec(db, sql);
    free(sql);
    long long me;
    struct db_owner o;
    int took;
    CHECK(db_lease_acquire(db, 2, 2, "test", &me, &o, &took) == 1 && o.pid == (int)getppid() && o.alive,
          "a live owner is refused (pid %d)", o.pid);
    /* the same pid with another start time: a reused pid, so the owner is dead */
    db_exec(db, "UPDATE runners SET pid_start = pid_start + 1 WHERE id = 100");
    CHECK(db_lease_acquire(db, 2, 2, "test", &me, &o, &took) == 0 && took, "a dead owner is taken over");
    CHECK(q1(db, "SELECT stop_reason = 'dead' FROM runners WHERE id = 100") == 1, "the dead owner is marked");
    CHECK(db_heartbeat(db, me) == 0, "heartbeat keeps the lease");
    /* another host: trusted until its lease expires */
    db_exec(db, "UPDATE runners SET host = 'elsewhere' WHERE id = 100; UPDATE lease SET runner_id = 100, "
                "expires_at = 1e12");
    CHECK(db_heartbeat(db, me) == 1, "heartbeat notices the lease was taken");
    CHECK(db_lease_acquire(db, 2, 2, "test", &me, &o, &took) == 1 && !strcmp(o.host, "elsewhere"),
          "an unexpired lease on another host is respected");
    db_exec(db, "UPDATE lease SET expires_at = 1");
    CHECK(db_lease_acquire(db, 2, 2, "test", &me, &o, &took) == 0 && took, "an expired lease is taken over");
    CHECK(db_lease_release(db, me, "finished") == 0 && q1(db, "SELECT count(*) FROM lease") == 0, "release");
    db_close(db);
    free(path);
    free(cause);
}

/* The ETA (eta.h): the slot schedule, and the predictions from finished jobs: own scene and k_n (a resumed
 * job's attempts add up, a lost attempt's time is left out), the scene scaled by (k_n/k_n')^1/2, all jobs; a
 * running job counts what it has left. */
/* jobs_classify_end over its matrix (both backends classify a dem end with it): the state, whether it counts
 * towards max_attempts, whether it is fatal, and the reason's key words. */
static void test_classify_end(void)
{
    const struct {
        int have_code, code, sig;
        enum end_cause cause;
        int killed;
        const char *state;
        int count, fatal;
        const char *words;
    } cases[] = {
        {1, 2, 0, END_NONE, 0, "failed", 0, 1, "bad input (exit 2): dem: x"},
        {1, 3, 0, END_TIMEOUT, 0, "failed", 0, 1, "numerical instability (exit 3): dem: x"},
        {1, 75, 0, END_SHUTDOWN, 0, "interrupted", 0, 0, "when sweep was interrupted"},
        {1, 75, 0, END_WIDEN, 0, "interrupted", 0, 0, "to resume on the idle cores"},
        {1, 75, 0, END_TIMEOUT, 0, "timeout", 1, 0, "wall-clock limit of 60 s; stopped with a checkpoint"},
        {1, 75, 0, END_WALLTIME, 0, "timeout", 1, 0, "before its SLURM time limit"},
        {1, 75, 0, END_NONE, 0, "stopped", 1, 0, "from outside sweep (hint), with a checkpoint"},
        {0, 0, 9, END_TIMEOUT, 1, "timeout", 1, 0, "wall-clock limit of 60 s; signal 9"},
        {0, 0, 9, END_WALLTIME, 0, "timeout", 1, 0, "passed its SLURM time limit; signal 9"},
        {0, 0, 15, END_SHUTDOWN, 0, "interrupted", 0, 0, "killed while sweep was interrupted (signal 15"},
        {0, 0, 9, END_WIDEN, 1, "interrupted", 0, 0, "killed after its grace period"},
        {0, 0, 11, END_WIDEN, 0, "crashed", 1, 0, "crashed: signal 11"},
        {1, 1, 0, END_NONE, 0, "crashed", 1, 0, "crashed: exit 1: dem: x"},
        {0, 0, 0, END_NONE, 0, "crashed", 1, 0, "crashed: ended without an exit record: dem: x"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const struct attempt_end e = jobs_classify_end(cases[c].have_code, cases[c].code, cases[c].sig,
                                                       "dem: x", cases[c].cause, 60, cases[c].killed, " (hint)");
        CHECK(!strcmp(e.state, cases[c].state) && e.count == cases[c].count && e.fatal == cases[c].fatal &&
                  strstr(e.reason, cases[c].words),
              "classify case %zu: %s count %d fatal %d \"%s\" (want %s %d %d, \"%s\")", c, e.state, e.count,
              e.fatal, e.reason, cases[c].state, cases[c].count, cases[c].fatal, cases[c].words);
        free(e.reason);
    }
}

static void test_eta(void)
{
    const double run10[] = {10}, five[] = {5, 5, 5};
    CHECK(eta_schedule(run10, 1, five, 3, 2) == 15, "eta_schedule 2 slots: %g (want 15)",
          eta_schedule(run10, 1, five, 3, 2));
    CHECK(eta_schedule(run10, 1, five, 3, 1) == 25, "eta_schedule 1 slot: %g (want 25)",
          eta_schedule(run10, 1, five, 3, 1));
    CHECK(eta_schedule(NULL, 0, NULL, 0, 4) == 0, "eta_schedule of nothing");
    char *path = xasprintf("%s/eta.db", tmp), *cause = NULL;
    struct db *db = NULL;
    CHECK(db_open(path, DB_CREATE, &db, &cause) == 0, "eta: create: %s", cause ? cause : "");
    if (!db) return;
    struct eta e;
    CHECK(eta_estimate(db, 0, 1, 1000, &e) == 0 && e.left == 0 && e.seconds < 0, "eta: empty database");
    db_exec(db, "ALTER TABLE jobs ADD COLUMN \"kn\" REAL");
    const char *rows[][4] = {/* hash, scene, kn, final state */
                             {"a", "incline", "2e5", "done"},    {"b", "incline", "2e5", "done"},
                             {"c", "incline", "2e6", "done"},    {"p1", "incline", "2e5", "pending"},
                             {"p2", "incline", "2e6", "pending"}, {"p3", "incline", "2e7", "pending"},
                             {"p4", "ramp", "2e5", "pending"},   {"r1", "incline", "2e5", "running"},
                             {"p5", "incline", "1e7", "pending"}};
    for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
        char *sql = xasprintf("INSERT INTO jobs(hash, scene, params, run_dir, created_at, state_changed_at, kn) "
                              "VALUES ('%s', '%s', '{}', 'r%zu', 0, 0, %s)",
                              rows[k][0], rows[k][1], k, rows[k][2]);
        db_exec(db, sql);
        free(sql);
        if (strcmp(rows[k][3], "pending") != 0) {
            sql = xasprintf("UPDATE jobs SET state = 'running' WHERE hash = '%s'", rows[k][0]);
            db_exec(db, sql);
            free(sql);
        }
        if (!strcmp(rows[k][3], "done")) {
            sql = xasprintf("UPDATE jobs SET state = 'done' WHERE hash = '%s'", rows[k][0]);
            db_exec(db, sql);
            free(sql);
        }
    }
    /* a: 100 s and a lost attempt of 1e6 s; b: 300 s; c: resumed, 200 + 400 s; r1: running for 50 s */
    db_exec(db, "INSERT INTO attempts(job_id, attempt_no, state, wall_s, started_at) SELECT id, 1, 'lost', 1e6, 0 "
                "FROM jobs WHERE hash = 'a'");
    db_exec(db, "INSERT INTO attempts(job_id, attempt_no, state, wall_s, started_at) SELECT id, 2, 'done', 100, 0 "
                "FROM jobs WHERE hash = 'a'");
    db_exec(db, "INSERT INTO attempts(job_id, attempt_no, state, wall_s, started_at) SELECT id, 1, 'done', 300, 0 "
                "FROM jobs WHERE hash = 'b'");
    db_exec(db, "INSERT INTO attempts(job_id, attempt_no, state, wall_s, started_at) SELECT id, 1, "
                "'interrupted', 200, 0 FROM jobs WHERE hash = 'c'");
    db_exec(db, "INSERT INTO attempts(job_id, attempt_no, state, wall_s, started_at) SELECT id, 2, 'done', 400, 0 "
                "FROM jobs WHERE hash = 'c'");
    db_exec(db, "INSERT INTO attempts(job_id, attempt_no, state, started_at) SELECT id, 1, 'running', 950 "
                "FROM jobs WHERE hash = 'r1'");
    db_exec(db, "UPDATE jobs SET model = 'hertz_dmt' WHERE hash = 'p5'"); /* another model: its k_n is
                                                                            * another quantity */
    /* predictions: p1 200 (own class), p2 600 (own), p3 (1000 + 3000 + 600 sqrt(10)) / 3 (the scene and
     * model scaled to 2e7), p4 (100 + 300 + 600) / 3 (all: no ramp done), p5 the same (its scene, unscaled:
     * no hertz_dmt done); r1 200 - 50 left */
    const double p3 = (1000 + 3000 + 600 * sqrt(10.0)) / 3, p4 = 1000.0 / 3, p5 = p4;
    const double want1 = 150 + 200 + 600 + p3 + p4 + p5;
    CHECK(eta_estimate(db, 0, 1, 1000, &e) == 0 && fabs(e.seconds - want1) < 1e-6 && e.left == 6 &&
              e.basis == 3 && e.same_class == 3,
          "eta on 1 slot: %.6g s (want %.6g), %lld left, %lld done, %lld own class", e.seconds, want1, e.left,
          e.basis, e.same_class);
    /* 2 slots: r1 (150) on one, p1 (200) on the other; p2 (600) after r1 at 750; p3 (1965.8) after p1 at
     * 2165.8; p4 (333.3) after p2 at 1083.3; p5 (333.3) after p4 at 1416.7: the end is 2165.8 */
    const double want2 = 200 + p3;
    CHECK(eta_estimate(db, 0, 2, 1000, &e) == 0 && fabs(e.seconds - want2) < 1e-6,
          "eta on 2 slots: %.6g s (want %.6g)", e.seconds, want2);
    CHECK(e.seconds_max >= e.seconds, "the bound is no lower than the estimate (%g, %g)", e.seconds_max,
          e.seconds);
    /* a job past its mean (200) but not past the longest of its class (b, 300): that bounds it */
    CHECK(eta_estimate(db, 0, 1, 1000 + 200, &e) == 0 && fabs(e.seconds - (want1 - 150 + 50)) < 1e-6,
          "eta with a running job past the mean of its class: %.6g s (want %.6g)", e.seconds, want1 - 150 + 50);
    /* a job that has outlived every job of its class keeps a tenth of its prediction */
    CHECK(eta_estimate(db, 0, 1, 1000 + 1000, &e) == 0 && fabs(e.seconds - (want1 - 150 + 20)) < 1e-6,
          "eta with a running job past its prediction: %.6g s (want %.6g)", e.seconds, want1 - 150 + 20);
    /* r1's own progress (its run directory: t-max 100; started at wall 950, checkpoint at t = 40 logged at
     * 990, so 1 time unit a second): at 1000 it needs 60 - 10 = 50 s, fewer than its class's 150 */
    char *rd = xasprintf("%s/r7", tmp), *f = xasprintf("%s/params", rd);
    mkdir_p(rd);
    put(f, "# dem parameters\nscene: incline\nt-max: 100\n");
    free(f);
    f = xasprintf("%s/log", rd);
    put(f, "dem 0.0.0 (git x): incline run\n10 mobile grains\ncheckpoint at t = 40 (step 9), 0.01 s\n");
    struct timeval tv[2] = {{990, 0}, {990, 0}};
    utimes(f, tv);
    CHECK(eta_estimate(db, 0, 1, 1000, &e) == 0 && fabs(e.seconds - (want1 - 150 + 50)) < 1e-6,
          "eta with a running job's progress: %.6g s (want %.6g)", e.seconds, want1 - 150 + 50);
    /* past its class's mean (200 s), its progress replaces the guesses: at 1200 it needs 60 - 210 < 0: 0 s */
    CHECK(eta_estimate(db, 0, 1, 1000 + 200, &e) == 0 && fabs(e.seconds - (want1 - 150)) < 1e-6,
          "eta with a running job's progress, past the mean: %.6g s (want %.6g)", e.seconds, want1 - 150);
    /* resumed: the pace is that of this attempt only (t = 30 at its start, 50 at 990: 0.5 per second) */
    put(f, "dem 0.0.0 (git x): incline run\ncheckpoint at t = 30 (step 7), 0.01 s\nstopped by signal 15 "
                  "at step 7; resumable\nresumed at t = 30 (step 7), t-max 100, threads 1\ncheckpoint at t = "
                  "50 (step 9), 0.01 s\n");
    utimes(f, tv);
    CHECK(eta_estimate(db, 0, 1, 1000, &e) == 0 && fabs(e.seconds - (want1 - 150 + 90)) < 1e-6,
          "eta with a resumed job's progress: %.6g s (want %.6g)", e.seconds, want1 - 150 + 90);
    /* a resume that extended t-max to 120 (dem resume --t-max): 70 more at 0.5 per second, less 10 s */
    put(f, "dem 0.0.0 (git x): incline run\ncheckpoint at t = 30 (step 7), 0.01 s\nresumed at t = 30 (step 7), "
           "t-max 120, threads 1\ncheckpoint at t = 50 (step 9), 0.01 s\n");
    utimes(f, tv);
    CHECK(eta_estimate(db, 0, 1, 1000, &e) == 0 && fabs(e.seconds - (want1 - 150 + 130)) < 1e-6,
          "eta with an extended t-max: %.6g s (want %.6g)", e.seconds, want1 - 150 + 130);
    /* no checkpoint since the attempt began: nothing known, the class's guess stays */
    put(f, "dem 0.0.0 (git x): incline run\ncheckpoint at t = 30 (step 7), 0.01 s\nresumed at t = 30\n");
    utimes(f, tv);
    CHECK(eta_estimate(db, 0, 1, 1000, &e) == 0 && fabs(e.seconds - want1) < 1e-6,
          "eta without progress since the attempt began: %.6g s (want %.6g)", e.seconds, want1);
    free(f);
    free(rd);
    /* the pile height: once jobs has an H column, a done job's wall time is scaled by H/H' (ramps of 10 and
     * 20 d took 100 and 400 s: a 40 d ramp is predicted (400 + 800) / 2 = 600 s, not their mean 250) */
    db_exec(db, "ALTER TABLE jobs ADD COLUMN \"H\" REAL");
    db_exec(db, "ALTER TABLE jobs ADD COLUMN t_max REAL");
    const char *hrows[][4] = {{"h10", "10", "100", "50"}, {"h20", "20", "400", "100"}}; /* ..., sim_time */
    for (int k = 0; k < 2; k++) {
        char *sql = xasprintf("INSERT INTO jobs(hash, scene, params, run_dir, created_at, state_changed_at, "
                              "kn, model, H, state) VALUES ('%s', 'ramp', '{}', 'rh%d', 0, 0, 3e5, "
                              "'hooke_jkr', %s, 'running')",
                              hrows[k][0], k, hrows[k][1]);
        db_exec(db, sql);
        free(sql);
        sql = xasprintf("UPDATE jobs SET state = 'done' WHERE hash = '%s'", hrows[k][0]);
        db_exec(db, sql);
        free(sql);
        sql = xasprintf("INSERT INTO attempts(job_id, attempt_no, state, wall_s, started_at) SELECT id, 1, "
                        "'done', %s, 0 FROM jobs WHERE hash = '%s'",
                        hrows[k][2], hrows[k][0]);
        db_exec(db, sql);
        free(sql);
        sql = xasprintf("INSERT INTO results(job_id, ingested_at, sim_time) SELECT id, 0, %s FROM jobs WHERE "
                        "hash = '%s'",
                        hrows[k][3], hrows[k][0]);
        db_exec(db, sql);
        free(sql);
    }
    db_exec(db, "INSERT INTO campaigns(name, created_at) VALUES ('hc', 0)");
    db_exec(db, "INSERT INTO jobs(hash, scene, params, run_dir, created_at, state_changed_at, kn, model, H, "
                "t_max) VALUES ('h40', 'ramp', '{}', 'rh40', 0, 0, 3e5, 'hooke_jkr', 40, 200)");
    db_exec(db, "INSERT INTO campaign_jobs(campaign_id, job_id, position) SELECT c.id, j.id, 0 FROM "
                "campaigns c, jobs j WHERE c.name = 'hc' AND j.hash = 'h40'");
    sqlite3_stmt *cst = NULL;
    sqlite3_prepare_v2(db_sql(db), "SELECT id FROM campaigns WHERE name = 'hc'", -1, &cst, NULL);
    const long long cid = cst && sqlite3_step(cst) == SQLITE_ROW ? sqlite3_column_int64(cst, 0) : -1;
    sqlite3_finalize(cst);
    CHECK(eta_estimate(db, cid, 1, 1000, &e) == 0 && fabs(e.seconds - 600) < 1e-6 && e.left == 1,
          "eta scaled by the pile height: %.6g s (want 600), %lld left", e.seconds, e.left);
    /* at most: to its t-max of 200 at their rates, 2 and 4 s per unit of time, scaled to H = 40: 8 x 200 */
    CHECK(fabs(e.seconds_max - 1600) < 1e-6, "eta if it runs to its t-max: %.6g s (want 1600)",
          e.seconds_max);
    db_close(db);
    free(path);
}

int main(void)
{
    tmp = xasprintf("/tmp/sweep-test-store-%d", (int)getpid());
    mkdir_p(tmp);
    test_sha256();
    test_canon();
    test_cores();
    test_schema();
    test_jobs();
    test_lease();
    test_profiles();
    test_ingest_run();
    test_eta();
    test_classify_end();
    tables_free(&T);
    char *cmd = xasprintf("rm -rf '%s'", tmp);
    if (system(cmd) != 0) printf("could not remove %s\n", tmp);
    free(cmd);
    free(tmp);
    return test_report();
}

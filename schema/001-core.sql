-- cohesim sweep database, schema version 1: campaigns, jobs, attempts, runners and the run lease.
-- Applied by `sweep` (orchestrator/db.c) inside one BEGIN IMMEDIATE transaction that also sets
-- PRAGMA user_version = 1. Per connection sweep sets journal_mode=WAL, synchronous=NORMAL,
-- foreign_keys=ON and a busy timeout. Times are seconds since the epoch (REAL). See README-db.md.

CREATE TABLE meta(                         -- key/value facts about this database
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
) STRICT;
INSERT INTO meta VALUES ('identity', 'cohesim-job-v1'), ('created_by', 'sweep');

CREATE TABLE campaigns(
  id         INTEGER PRIMARY KEY,
  name       TEXT NOT NULL UNIQUE,
  created_at REAL NOT NULL
) STRICT;

CREATE TABLE campaign_revisions(           -- provenance: every distinct campaign text that was run
  id            INTEGER PRIMARY KEY,
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(id),
  file          TEXT NOT NULL,             -- path as given on the command line
  yaml_text     TEXT NOT NULL,             -- the whole campaign file
  yaml_sha256   TEXT NOT NULL,
  axes          TEXT NOT NULL,             -- JSON list of the axis names, for `sweep status`
  command_line  TEXT NOT NULL,
  sweep_version TEXT NOT NULL,
  dem_path      TEXT NOT NULL,
  dem_version   TEXT NOT NULL,             -- first line of `dem --version`
  dem_sha256    TEXT,                      -- digest of the dem executable
  n_jobs        INTEGER NOT NULL,          -- jobs the campaign expands to
  n_new         INTEGER NOT NULL,          -- of which new to this database at first application
  applied_at    REAL NOT NULL,
  last_run_at   REAL NOT NULL,
  UNIQUE(campaign_id, yaml_sha256)
) STRICT;

-- One row per distinct parameter set (content-addressed: `hash` is SHA-256 of the canonical identity
-- JSON kept in `params`). Jobs are shared by campaigns through campaign_jobs. The parameters are columns:
-- the ones below always exist; any other solver parameter gets a column (ALTER TABLE ADD COLUMN) the first
-- time a campaign uses a scene that has it, recorded in param_columns.
CREATE TABLE jobs(
  id               INTEGER PRIMARY KEY,
  hash             TEXT NOT NULL UNIQUE,
  scene            TEXT NOT NULL,
  replica          INTEGER NOT NULL DEFAULT 0,
  seed             INTEGER,                -- the seed passed to dem (derived from hash unless explicit)
  params           TEXT NOT NULL,          -- canonical identity JSON {"params":{...},"replica":K,"scene":S}
  model            TEXT,
  Nc               REAL,
  kn               REAL,
  Q                REAL,
  mu               REAL,
  theta            REAL,
  polydispersity   REAL,
  Lx               REAL,
  Ly               REAL,
  H                REAL,
  dt_factor        REAL,
  t_max            REAL,
  Nc_eff           REAL,                   -- effective adhesion (README-db.md), NULL when undefined
  state            TEXT NOT NULL DEFAULT 'pending'
                   CHECK (state IN ('pending', 'running', 'done', 'failed', 'cancelled')),
  attempts         INTEGER NOT NULL DEFAULT 0,   -- tries started
  failures         INTEGER NOT NULL DEFAULT 0,   -- tries that count against max_attempts
  max_attempts     INTEGER NOT NULL DEFAULT 3 CHECK (max_attempts >= 1),
  time_limit_s     REAL,                   -- wall-clock limit per attempt, NULL: none
  grace_s          REAL NOT NULL DEFAULT 30,
  threads          INTEGER CHECK (threads IS NULL OR threads >= 1),  -- NULL: sweep decides per run
  not_before       REAL,                   -- do not launch before this time (backoff)
  run_dir          TEXT NOT NULL,          -- relative to the database's directory
  message          TEXT,                   -- why it failed / was cancelled / was retried
  created_at       REAL NOT NULL,
  state_changed_at REAL NOT NULL,
  started_at       REAL,                   -- first launch
  ended_at         REAL                    -- reached done/failed/cancelled
) STRICT;
CREATE INDEX jobs_by_state ON jobs(state, id);

CREATE TABLE param_columns(                -- solver parameter name -> column of jobs
  param       TEXT PRIMARY KEY,
  column_name TEXT NOT NULL UNIQUE,
  type        TEXT NOT NULL CHECK (type IN ('double', 'int', 'choice', 'string'))
) STRICT;
INSERT INTO param_columns VALUES
  ('model', 'model', 'choice'), ('Nc', 'Nc', 'double'), ('kn', 'kn', 'double'), ('Q', 'Q', 'double'),
  ('mu', 'mu', 'double'), ('theta', 'theta', 'double'), ('polydispersity', 'polydispersity', 'double'),
  ('Lx', 'Lx', 'double'), ('Ly', 'Ly', 'double'), ('H', 'H', 'double'), ('dt-factor', 'dt_factor', 'double'),
  ('t-max', 't_max', 'double'), ('seed', 'seed', 'int');

CREATE TABLE campaign_jobs(                -- membership: the same job may belong to several campaigns
  campaign_id INTEGER NOT NULL REFERENCES campaigns(id),
  job_id      INTEGER NOT NULL REFERENCES jobs(id),
  position    INTEGER NOT NULL,            -- order of the campaign's expansion
  PRIMARY KEY(campaign_id, job_id)
) STRICT, WITHOUT ROWID;
CREATE INDEX campaign_jobs_by_job ON campaign_jobs(job_id);

-- The job state machine, enforced here and not only in C.
--   pending -> running -> done | failed | pending (retry, interrupted) | cancelled
--   pending -> cancelled;  failed | cancelled -> pending (sweep retry)
CREATE TRIGGER jobs_state_guard BEFORE UPDATE OF state ON jobs
WHEN NEW.state <> OLD.state AND NOT (
     (OLD.state = 'pending'   AND NEW.state IN ('running', 'cancelled'))
  OR (OLD.state = 'running'   AND NEW.state IN ('done', 'failed', 'pending', 'cancelled'))
  OR (OLD.state = 'failed'    AND NEW.state = 'pending')
  OR (OLD.state = 'cancelled' AND NEW.state = 'pending'))
BEGIN
  SELECT RAISE(ABORT, 'illegal job state transition');
END;

CREATE TABLE runners(                      -- one row per orchestrator process that ran this database
  id           INTEGER PRIMARY KEY,
  host         TEXT NOT NULL,
  pid          INTEGER NOT NULL,
  pid_start    INTEGER NOT NULL,           -- /proc/PID/stat field 22: defeats PID reuse
  boot_id      TEXT NOT NULL,              -- /proc/sys/kernel/random/boot_id: defeats reboots
  started_at   REAL NOT NULL,
  heartbeat_at REAL NOT NULL,
  stopped_at   REAL,
  stop_reason  TEXT,                       -- finished, interrupted, error, dead (found by a successor)
  slots        INTEGER NOT NULL,
  cores        INTEGER NOT NULL,
  sweep_version TEXT NOT NULL,
  command_line TEXT NOT NULL
) STRICT;

CREATE TABLE lease(                        -- at most one row: the runner allowed to launch and write
  id         INTEGER PRIMARY KEY CHECK (id = 1),
  runner_id  INTEGER NOT NULL REFERENCES runners(id),
  expires_at REAL NOT NULL                 -- heartbeat + lease length (matters across hosts)
) STRICT;

CREATE TABLE attempts(                     -- every try of every job is kept
  id           INTEGER PRIMARY KEY,
  job_id       INTEGER NOT NULL REFERENCES jobs(id),
  attempt_no   INTEGER NOT NULL,
  runner_id    INTEGER REFERENCES runners(id),
  state        TEXT NOT NULL CHECK (state IN (
                 'launching',     -- committed before fork: write-ahead
                 'running',
                 'done',          -- exit 0 and summary.yaml ingested
                 'failed',        -- exit 2 (bad input) or 3 (instability): no retry
                 'crashed',       -- other exit status or a signal: retried from the checkpoint
                 'timeout',       -- passed its wall-clock limit and was stopped
                 'interrupted',   -- exit 75 after sweep itself asked it to stop: resumed later
                 'stopped',       -- exit 75 nobody here asked for (e.g. a user's kill): resumed later
                 'lost',          -- its processes vanished without an exit record (reboot, kill -9 of all)
                 'cancelled',     -- sweep cancel
                 'launch_failed'  -- could not be started (run directory, fork, exec)
               )),
  resumed      INTEGER NOT NULL DEFAULT 0,   -- 1: started as `dem resume RUN_DIR` from checkpoint.h5
  host         TEXT,
  pid          INTEGER,                      -- the supervising shim (sweep __shim), leader of the group
  pgid         INTEGER,
  pid_start    INTEGER,
  boot_id      TEXT,
  command_line TEXT,                         -- the dem command, shell-quoted
  dem_version  TEXT,
  started_at   REAL,
  ended_at     REAL,
  exit_code    INTEGER,                      -- dem's exit status, when it exited
  term_signal  INTEGER,                      -- the signal that ended dem (or the shim), when one did
  reason       TEXT,                         -- one line: why it ended as it did
  wall_s       REAL,
  user_s       REAL,
  sys_s        REAL,
  maxrss_kb    INTEGER,
  stderr_tail  TEXT,
  UNIQUE(job_id, attempt_no)
) STRICT;
CREATE INDEX attempts_active ON attempts(state) WHERE state IN ('launching', 'running');

CREATE TABLE events(                       -- append-only log of job state changes
  id         INTEGER PRIMARY KEY,
  at         REAL NOT NULL,
  job_id     INTEGER NOT NULL,
  from_state TEXT NOT NULL,
  to_state   TEXT NOT NULL,
  message    TEXT
) STRICT;
CREATE INDEX events_by_job ON events(job_id, id);

CREATE TRIGGER jobs_state_log AFTER UPDATE OF state ON jobs
WHEN NEW.state <> OLD.state
BEGIN
  INSERT INTO events(at, job_id, from_state, to_state, message)
  VALUES (NEW.state_changed_at, NEW.id, OLD.state, NEW.state, NEW.message);
END;

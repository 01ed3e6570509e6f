-- cohesim sweep database, schema version 2: ingested results and the views users query.
-- Applied after 001-core.sql (PRAGMA user_version = 2). A database at version 1 is migrated by sweep.

-- One row per finished job: the scalar keys of summary.yaml (schema/dem-cli.md) as columns.
CREATE TABLE results(
  job_id               INTEGER PRIMARY KEY REFERENCES jobs(id),
  attempt_id           INTEGER REFERENCES attempts(id),
  ingested_at          REAL NOT NULL,
  scene                TEXT,
  model                TEXT,
  n_grains             INTEGER,
  steps                INTEGER,
  sim_time             REAL,
  wall_s               REAL,
  particle_steps_per_s REAL,
  dem_version          TEXT,
  restitution          REAL,               -- collision
  contact_time         REAL,
  max_overlap          REAL,
  stuck                INTEGER,
  v_s                  REAL,               -- incline
  h_c                  REAL,
  phi_bulk             REAL,               -- incline, pile
  yield_z              REAL,
  yield_tau            REAL,
  yield_sigma          REAL,
  steady               INTEGER,
  arrested             INTEGER,
  theta_start          REAL,               -- ramp
  base_sigma           REAL,
  base_tau             REAL
) STRICT;

-- Every key of summary.yaml, including ones this schema has no column for.
CREATE TABLE result_scalars(
  job_id INTEGER NOT NULL REFERENCES jobs(id),
  key    TEXT NOT NULL,
  value  ANY,                              -- REAL or INTEGER when the text is a number, else TEXT
  PRIMARY KEY(job_id, key)
) STRICT, WITHOUT ROWID;

-- Depth profiles from result.h5 (layout: schema/result-h5.md): one row per (quantity, sample).
CREATE TABLE job_profiles(
  job_id   INTEGER NOT NULL REFERENCES jobs(id),
  quantity TEXT NOT NULL,                  -- v_x, phi, gamma_dot, I, sigma_zz, tau_xz, mu, C_eff, ...
  i        INTEGER NOT NULL,               -- sample index along z
  z        REAL NOT NULL,                  -- height above the base, in d
  value    REAL,
  PRIMARY KEY(job_id, quantity, i)
) STRICT, WITHOUT ROWID;

-- One row per finished job and campaign it belongs to (DESIGN.md names).
CREATE VIEW job_results AS
SELECT c.name AS campaign, j.id AS job_id, j.hash, j.scene, j.model, j.Nc, j.kn, j.Q, j.theta, j.H, j.seed,
       j.replica, j.Nc_eff, r.v_s, r.h_c, r.phi_bulk, r.yield_z, r.yield_tau, r.yield_sigma, r.steady,
       r.arrested, r.theta_start, r.base_sigma, r.base_tau, r.restitution, r.contact_time, r.max_overlap,
       r.stuck, r.n_grains, r.steps, r.sim_time, r.wall_s, r.particle_steps_per_s, r.dem_version, j.run_dir
FROM jobs j
JOIN results r ON r.job_id = j.id
JOIN campaign_jobs cj ON cj.job_id = j.id
JOIN campaigns c ON c.id = cj.campaign_id
WHERE j.state = 'done';

-- Counts per campaign and state (`sweep status`).
CREATE VIEW job_progress AS
SELECT c.name AS campaign, j.state, count(*) AS n
FROM campaigns c JOIN campaign_jobs cj ON cj.campaign_id = c.id JOIN jobs j ON j.id = cj.job_id
GROUP BY c.name, j.state;

-- The last attempt of each job, with its evidence.
CREATE VIEW job_last_attempt AS
SELECT a.* FROM attempts a
WHERE a.attempt_no = (SELECT max(b.attempt_no) FROM attempts b WHERE b.job_id = a.job_id);

-- Failed jobs with the reason and the tail of dem's stderr.
CREATE VIEW job_failures AS
SELECT j.id AS job_id, j.hash, j.scene, j.params, j.message, a.attempt_no, a.state AS attempt_state,
       a.exit_code, a.term_signal, a.reason, a.host, a.stderr_tail
FROM jobs j JOIN job_last_attempt a ON a.job_id = j.id
WHERE j.state = 'failed';

-- cohesim sweep database: the analysis layer (`sweep aggregate`, orchestrator/aggregate.c).
-- Derived data only. Every table below is recomputed by aggregate_run from jobs, results, result_scalars,
-- job_profiles and the run directories' result.h5, in ONE write transaction that deletes and refills them
-- all (idempotent: running it twice gives the same rows). Nothing else writes them; nothing here references
-- another table with a foreign key, so a derived row never blocks a change to the job tables.
-- The DDL is idempotent (IF NOT EXISTS): aggregate_run executes this file itself before writing, and it may
-- equally be registered as a migration. Definitions and formulas: docs/analysis.md.
-- Units: length d, time (d/g)^1/2, velocity (g d)^1/2, force m g, stress m g/d^2, angles deg.
-- A value that cannot be defined is NULL, never NaN; a status column says why.

-- One row per aggregation: what was analysed, with which options (provenance).
CREATE TABLE IF NOT EXISTS analysis_runs(
  id                 INTEGER PRIMARY KEY,
  started_at         REAL NOT NULL,
  finished_at        REAL NOT NULL,
  sweep_version      TEXT NOT NULL,
  campaign           TEXT,                  -- NULL: every done job of the database
  options            TEXT NOT NULL,         -- JSON: the aggregate options used
  n_jobs             INTEGER NOT NULL,      -- done flow jobs (incline, ramp, pile) analysed
  n_materials        INTEGER NOT NULL,
  n_profiles         INTEGER NOT NULL,      -- incline and pile jobs whose profiles were read
  n_profiles_missing INTEGER NOT NULL,      -- incline and pile jobs with no readable profile (job_analysis)
  notes              TEXT
) STRICT;

-- Per job: the scalar results, the derived flags and N_c^eff of the job's model.
CREATE TABLE IF NOT EXISTS job_analysis(
  job_id               INTEGER PRIMARY KEY, -- jobs.id
  scene                TEXT NOT NULL,
  model                TEXT,
  Nc                   REAL,
  kn                   REAL,
  Q                    REAL,
  theta                REAL,
  H                    REAL,
  seed                 INTEGER,
  replica              INTEGER,
  Nc_eff               REAL,                -- hooke_jkr: Nc (Nc/kn)^1/2 / Q^1/4; hertz_dmt: Nc (Nc/kn)^1/3 / Q^3/4
  Nc_eff_source        TEXT,                -- 'model' (formula of the model), 'dem' (summary.yaml), NULL
  v_s                  REAL,
  h_c                  REAL,
  phi_bulk             REAL,
  yield_z              REAL,
  yield_tau            REAL,
  yield_sigma          REAL,
  has_plug             INTEGER,
  steady               INTEGER,
  arrested             INTEGER,
  plug_flow            INTEGER NOT NULL,    -- 1: incline, steady, flowing (not arrested), plug: h_c > 0, v_s > 0
  theta_start          REAL,                -- ramp
  base_sigma           REAL,
  base_tau             REAL,
  flow_started         INTEGER,
  settled              INTEGER,
  z_surface            REAL,
  base_top             REAL,
  wall_s               REAL,                -- of the finishing attempt (summary.yaml)
  wall_s_attempts      REAL,                -- summed over every attempt (attempts.wall_s)
  sim_time             REAL,
  steps                INTEGER,
  particle_steps_per_s REAL,
  n_grains             INTEGER,
  profile_source       TEXT,                -- 'job_profiles', 'result.h5', NULL (none read)
  profile_note         TEXT,                -- why no profile, when none
  profile_nodes        INTEGER,
  rheology_samples     INTEGER              -- incline: samples in the rheology pool; pile: used pile_samples
) STRICT;

-- Every candidate yield point, used or not, and why not.
--   dyn:  incline jobs, (yield_sigma, yield_tau) at the plug/shear interface;
--   stat: ramp jobs, (base_sigma, base_tau) at theta_start.
CREATE TABLE IF NOT EXISTS locus_points(
  kind          TEXT NOT NULL CHECK (kind IN ('dyn', 'stat')),
  job_id        INTEGER NOT NULL,
  model         TEXT NOT NULL,
  Nc            REAL NOT NULL,
  kn            REAL NOT NULL,
  Q             REAL NOT NULL,
  theta         REAL,
  H             REAL,
  sigma         REAL,
  tau           REAL,
  used          INTEGER NOT NULL,           -- in the material's fit (material_fits)
  reason        TEXT,                       -- why not; NULL when used
  used_pooled   INTEGER,                    -- stat only: in the pooled (model, Nc) fit (static_fits)
  reason_pooled TEXT,
  PRIMARY KEY(kind, job_id)
) STRICT;

-- Per material (model, Nc, kn, Q): Mohr-Coulomb fits tau = tau_c + mu_s sigma of both yield loci.
-- The DESIGN.md columns (model, Nc, kn, Q, Nc_eff, tau_c_dyn, mu_s_dyn, r2_dyn, n_dyn, tau_c_stat, mu_s_stat,
-- n_stat) and more. *_se: standard errors; cov_*: covariance of (tau_c, mu_s); rmse_*: residual sd.
-- status_*: ok | exact_no_errors (2 points) | not_enough_data | x_does_not_vary (vertical locus).
CREATE TABLE IF NOT EXISTS material_fits(
  model          TEXT NOT NULL,
  Nc             REAL NOT NULL,
  kn             REAL NOT NULL,
  Q              REAL NOT NULL,
  Nc_eff         REAL,
  n_jobs         INTEGER NOT NULL,          -- incline and ramp jobs of the material
  tau_c_dyn      REAL,
  tau_c_dyn_se   REAL,
  mu_s_dyn       REAL,
  mu_s_dyn_se    REAL,
  cov_dyn        REAL,
  r2_dyn         REAL,
  rmse_dyn       REAL,
  n_dyn          INTEGER NOT NULL,          -- points in the dynamic fit
  n_dyn_excluded INTEGER NOT NULL,          -- incline jobs of the material left out (locus_points.reason)
  theta_min_dyn  REAL,
  theta_max_dyn  REAL,
  status_dyn     TEXT NOT NULL,
  note_dyn       TEXT,
  tau_c_stat     REAL,
  tau_c_stat_se  REAL,
  mu_s_stat      REAL,
  mu_s_stat_se   REAL,
  cov_stat       REAL,
  r2_stat        REAL,
  rmse_stat      REAL,
  n_stat         INTEGER NOT NULL,          -- points in the static fit (the thick-pile part)
  n_stat_points  INTEGER NOT NULL,          -- valid static points before the thick-pile rule
  sigma_min_stat REAL,                      -- smallest sigma in the static fit
  status_stat    TEXT NOT NULL,
  note_stat      TEXT,
  PRIMARY KEY(model, Nc, kn, Q)
) STRICT;

-- Static loci pooled per (model, Nc) across kn and Q, as the paper fits them (Fig. 4B).
CREATE TABLE IF NOT EXISTS static_fits(
  model          TEXT NOT NULL,
  Nc             REAL NOT NULL,
  n_materials    INTEGER NOT NULL,
  n_points       INTEGER NOT NULL,          -- valid points before the thick-pile rule
  n_stat         INTEGER NOT NULL,          -- points in the fit
  tau_c_stat     REAL,
  tau_c_stat_se  REAL,
  mu_s_stat      REAL,
  mu_s_stat_se   REAL,
  cov_stat       REAL,
  r2_stat        REAL,
  rmse_stat      REAL,
  sigma_min_stat REAL,
  status_stat    TEXT NOT NULL,
  note_stat      TEXT,
  PRIMARY KEY(model, Nc)
) STRICT;

-- Fits across materials:
--   'tau_c_dyn~Nc_eff'  material_fits.tau_c_dyn against Nc_eff      (paper Eq. 3: slope 1.31)
--   'tau_c_stat~Nc'     static_fits.tau_c_stat against Nc           (paper Eq. 4: slope 0.07)
--   'mu0~C_eff'         rheology_cbins.mu0 against C_eff            (paper: mu(0, C) = 0.44 + 1.31 C)
-- form 'proportional': y = slope x; 'affine': y = intercept + slope x.
CREATE TABLE IF NOT EXISTS scaling_fits(
  relation        TEXT NOT NULL,
  model           TEXT NOT NULL,
  form            TEXT NOT NULL CHECK (form IN ('proportional', 'affine')),
  n               INTEGER NOT NULL,
  slope           REAL,
  slope_se        REAL,
  intercept       REAL,
  intercept_se    REAL,
  r2              REAL,
  rmse            REAL,
  status          TEXT NOT NULL,
  note            TEXT,
  paper_slope     REAL,
  paper_intercept REAL,
  PRIMARY KEY(relation, model, form)
) STRICT;

-- Plug onset per (model, theta) over steady, flowing incline jobs with a known Nc_eff (paper: 0.6 at 29 deg).
CREATE TABLE IF NOT EXISTS plug_onset(
  model              TEXT NOT NULL,
  theta              REAL NOT NULL,
  n_jobs             INTEGER NOT NULL,
  n_plug             INTEGER NOT NULL,
  nc_eff_max_no_plug REAL,                  -- largest Nc_eff of a job without a plug
  nc_eff_min_plug    REAL,                  -- smallest Nc_eff of a job with a plug
  nc_eff_onset       REAL,                  -- midpoint of the two, when both exist
  overlap            INTEGER,               -- 1: the two sets overlap (no clean threshold)
  status             TEXT NOT NULL,         -- ok | overlap | no_plug_jobs | no_plugless_jobs
  PRIMARY KEY(model, theta)
) STRICT;

-- The quasi-static I range (docs/analysis.md, "Rheology"): mu0 = mu(I -> 0, C_eff) is the intercept of a line
-- through the I bins of a C_eff bin with mean I <= i_qs_max (default 0.1); here the mu0~C_eff fit of
-- scaling_fits again with i_qs_max 0.1, 0.15, 0.2 and 0.3 (at 0.1 it is scaling_fits' row).
CREATE TABLE IF NOT EXISTS rheology_qs_sensitivity(
  model       TEXT NOT NULL,
  i_qs_max    REAL NOT NULL,
  n_cbins     INTEGER NOT NULL,             -- C_eff bins whose quasi-static line has errors (3+ I bins)
  c_eff_min   REAL,                         -- the range of their mean C_eff
  c_eff_max   REAL,
  mu0         REAL,                         -- mu0 at C_eff = 0 (intercept), weighted by 1/se(mu0)^2
  mu0_se      REAL,
  dmu0_dC_eff REAL,                         -- slope (paper: 1.31, with mu0 = 0.44)
  dmu0_dC_eff_se REAL,
  status      TEXT NOT NULL,                -- fit status of the line (fit.h)
  PRIMARY KEY(model, i_qs_max)
) STRICT;

-- Trends in C_eff at fixed I (docs/analysis.md, "Rheology", item 9; ACCEPTANCE E8: mu rising with C_eff at
-- small I, the mu(I) curves merging at high I, phi falling with C_eff). In each band of the bins' mean I,
-- the slopes of mu and phi against C_eff over the rheology_bins means, weighted by their counts, with an
-- intercept per I bin (a within-I-bin regression). Only I bins with two C_eff bins or more count.
CREATE TABLE IF NOT EXISTS rheology_trends(
  model       TEXT NOT NULL,
  i_lo        REAL NOT NULL,                -- the band of mean I: [i_lo, i_hi)
  i_hi        REAL,                         -- NULL: no upper end
  n_samples   INTEGER NOT NULL,
  n_bins      INTEGER NOT NULL,             -- rheology_bins rows used
  n_ibins     INTEGER NOT NULL,             -- I bins among them (one intercept each)
  c_eff_min   REAL,                         -- the range of the used bins' mean C_eff
  c_eff_max   REAL,
  dmu_dC_eff  REAL,
  dmu_dC_eff_se REAL,                       -- from the residuals; a lower bound (depth samples correlate)
  dphi_dC_eff REAL,
  dphi_dC_eff_se REAL,
  status      TEXT NOT NULL,                -- ok; not_enough_data (no residual degree of freedom);
                                            -- x_does_not_vary (one C_eff per I bin)
  PRIMARY KEY(model, i_lo)
) STRICT;

-- The yield criterion (docs/analysis.md, "The yield criterion"): the paper defines the yield point only as
-- where the plug meets the sheared layer (gamma_dot -> 0); dem takes the first height below the surface
-- where gamma_dot exceeds plug_frac = 0.05 of its maximum (docs/coarse-graining.md). Here every steady,
-- not arrested incline job with a gamma_dot profile is measured again from its stored profile with
-- plug_frac 0.02, 0.05, 0.10 and 0.20 (the same functions, solver/measure.c; at 0.05 the values are dem's).
CREATE TABLE IF NOT EXISTS yield_criterion_jobs(
  job_id      INTEGER NOT NULL,
  plug_frac   REAL NOT NULL,                -- threshold on gamma_dot relative to its maximum
  status      TEXT NOT NULL,                -- ok | no profile (left out) | the measure's error (solver/measure.c)
  has_plug    INTEGER,
  h_c         REAL,                         -- plug thickness, d (0: no plug)
  yield_z     REAL,                         -- height of the yield point, d
  yield_sigma REAL,                         -- sigma_zz there, m g/d^2
  yield_tau   REAL,                         -- tau_xz there, m g/d^2
  PRIMARY KEY(job_id, plug_frac)
) STRICT;

-- Per (model, plug_frac): the headline numbers of the dynamic yield with that criterion, by the same rules as
-- paper_comparison (loci of 3 points or more, weighted) and plug_onset (theta = onset_theta).
CREATE TABLE IF NOT EXISTS yield_criterion_fits(
  model          TEXT NOT NULL,
  plug_frac      REAL NOT NULL,
  n_loci         INTEGER NOT NULL,          -- dynamic loci with errors (3 points or more)
  mu_s_dyn       REAL,                      -- their 1/se^2-weighted mean slope
  mu_s_dyn_se    REAL,
  tau_per_nc_eff REAL,                      -- slope of tau_c_dyn = k Nc_eff over those loci, weighted
  tau_per_nc_eff_se REAL,
  onset_theta    REAL,                      -- the angle of the onset columns (29 when there are jobs at 29)
  nc_eff_max_no_plug REAL,
  nc_eff_min_plug    REAL,
  nc_eff_onset   REAL,
  onset_status   TEXT,                      -- as plug_onset.status
  PRIMARY KEY(model, plug_frac)
) STRICT;

-- The exponent search for Nc_eff = Nc (Nc/kn)^a / Q^b, per (model, theta), over plug-flow jobs.
CREATE TABLE IF NOT EXISTS exponent_search(
  model           TEXT NOT NULL,
  theta           REAL NOT NULL,
  n               INTEGER NOT NULL,         -- plug-flow jobs used
  status          TEXT NOT NULL,            -- ok | not_enough_data | x_does_not_vary
  a               REAL,                     -- the grid cell with the largest R2_vs + R2_hc
  b               REAL,
  r2_vs           REAL,
  r2_hc           REAL,
  r2_sum          REAL,
  vs_prefactor    REAL,                     -- v_s = vs_prefactor Nc_eff^vs_exponent at (a, b)
  vs_exponent     REAL,
  vs_exponent_se  REAL,
  hc_prefactor    REAL,                     -- h_c = hc_prefactor Nc_eff^hc_exponent
  hc_exponent     REAL,
  hc_exponent_se  REAL,
  a_lo            REAL,                     -- bounding box of the 95 % region (docs/analysis.md)
  a_hi            REAL,
  b_lo            REAL,
  b_hi            REAL,
  n_region        INTEGER,
  a_identified    INTEGER,                  -- 0: the jobs cannot separate a (one kn, or kn tied to Nc)
  b_identified    INTEGER,
  r2_sum_paper    REAL,                     -- R2_vs + R2_hc at the paper's (1/2, 1/4) (or (1/3, 3/4))
  paper_in_region INTEGER,
  grid            TEXT NOT NULL,            -- "a_min:a_max:na b_min:b_max:nb"
  PRIMARY KEY(model, theta)
) STRICT;

-- The whole R2 surface of each search (for plots): one row per grid cell.
CREATE TABLE IF NOT EXISTS exponent_surface(
  model     TEXT NOT NULL,
  theta     REAL NOT NULL,
  ia        INTEGER NOT NULL,
  ib        INTEGER NOT NULL,
  a         REAL NOT NULL,
  b         REAL NOT NULL,
  r2_vs     REAL,
  r2_hc     REAL,
  r2_sum    REAL,
  lr        REAL,                           -- likelihood-ratio statistic against the grid's best, >= 0
  in_region INTEGER NOT NULL,
  PRIMARY KEY(model, theta, ia, ib)
) STRICT, WITHOUT ROWID;

-- Depth profiles of the analysed incline jobs (granular nodes only), with the rheology selection.
CREATE TABLE IF NOT EXISTS profile_samples(
  job_id    INTEGER NOT NULL,
  node      INTEGER NOT NULL,               -- node index in the job's profile (result.h5 /profiles order)
  z         REAL NOT NULL,
  v_x       REAL,
  phi       REAL,
  gamma_dot REAL,
  I         REAL,
  C_eff     REAL,
  mu        REAL,
  sigma_zz  REAL,
  tau_xz    REAL,
  used      INTEGER NOT NULL,               -- 1: in the rheology pool
  reason    TEXT,                           -- why not (docs/analysis.md: between_samples, edge, I_below_min, ...)
  PRIMARY KEY(job_id, node)
) STRICT, WITHOUT ROWID;

-- Binned local rheology mu(I, C_eff), phi(I, C_eff) per model: C_eff bins of width c_width, I bins of
-- width i_width (paper Fig. 5: 0.02 and 0.01). Means, sample sd and standard errors of the mean.
CREATE TABLE IF NOT EXISTS rheology_bins(
  model      TEXT NOT NULL,
  c_bin      INTEGER NOT NULL,              -- C_eff in [c_lo, c_hi)
  i_bin      INTEGER NOT NULL,              -- I in [i_lo, i_hi)
  c_lo       REAL NOT NULL,
  c_hi       REAL NOT NULL,
  i_lo       REAL NOT NULL,
  i_hi       REAL NOT NULL,
  n          INTEGER NOT NULL,
  n_jobs     INTEGER NOT NULL,
  I_mean     REAL,
  C_eff_mean REAL,
  mu_mean    REAL,
  mu_sd      REAL,
  mu_se      REAL,
  phi_mean   REAL,
  phi_sd     REAL,
  phi_se     REAL,
  PRIMARY KEY(model, c_bin, i_bin)
) STRICT;

-- Per C_eff bin: the quasi-static limit mu0 = mu(I -> 0) from a line mu = mu0 + k I over the bins with
-- I_mean <= i_qs_max (weighted by bin counts).
CREATE TABLE IF NOT EXISTS rheology_cbins(
  model      TEXT NOT NULL,
  c_bin      INTEGER NOT NULL,
  c_lo       REAL NOT NULL,
  c_hi       REAL NOT NULL,
  n          INTEGER NOT NULL,              -- samples in the C_eff bin
  C_eff_mean REAL,
  phi_mean   REAL,
  n_fit      INTEGER NOT NULL,              -- I bins in the mu0 fit
  mu0        REAL,
  mu0_se     REAL,
  dmu_dI     REAL,
  status     TEXT NOT NULL,
  PRIMARY KEY(model, c_bin)
) STRICT;

-- Headline numbers beside the paper's (ACCEPTANCE.md E), one row per quantity and model.
CREATE TABLE IF NOT EXISTS paper_comparison(
  quantity    TEXT NOT NULL,
  model       TEXT NOT NULL,
  value       REAL,
  se          REAL,
  n           INTEGER,
  paper_value REAL,
  tolerance   REAL,                         -- ACCEPTANCE.md tolerance, NULL when none is set
  within      INTEGER,                      -- |value - paper_value| <= tolerance; NULL when undecidable;
                                            -- phi_offset_max(C) (a lower bound): value > paper_value;
                                            -- the E8 trends (no paper_value): the paper's sign by > 2 se
  note        TEXT,
  PRIMARY KEY(quantity, model)
) STRICT;

-- Depth profiles of the analysed pile jobs (granular nodes only), with the compaction selection (paper
-- Fig. 6): one sample every sample_dz from the base, pile_edge_points dropped next to the base and next to
-- the free surface, only settled piles. C_eff = Nc_eff/(sigma_zz d^2) as the solver stored it, C =
-- Nc/(sigma_zz d^2) (d = 1).
CREATE TABLE IF NOT EXISTS pile_samples(
  job_id    INTEGER NOT NULL,
  node      INTEGER NOT NULL,               -- node index in the job's profile
  z         REAL NOT NULL,
  phi       REAL,
  sigma_zz  REAL,
  C_eff     REAL,
  C         REAL,
  used      INTEGER NOT NULL,               -- 1: on the job's compaction curve
  reason    TEXT,                           -- why not: below_base, above_surface, between_samples, edge,
                                            -- job_not_settled, undefined
  PRIMARY KEY(job_id, node)
) STRICT, WITHOUT ROWID;

-- Per model and variable ('C_eff' or 'C'): how well phi of the used pile samples collapses on one curve
-- against log10 of the variable (ACCEPTANCE E9). Samples at variable = 0 (N_c = 0) are off the log axis.
-- Binned: bins of width log_width shared by >= 2 piles; scatter = pooled sd of phi about the bin means,
-- eta2 = 1 - SS_within/SS_total. Pairwise: each pile is a curve phi(log10 x), linear between its samples;
-- a pair of piles overlaps when >= 2 samples of one lie in the other's range; its offset is the mean
-- difference there. offset_max = the largest |offset| (max_job_above lies above max_job_below),
-- offset_rms = rms of every difference. status: ok | not_enough_data (no overlapping pair).
CREATE TABLE IF NOT EXISTS pile_collapse(
  model         TEXT NOT NULL,
  variable      TEXT NOT NULL CHECK (variable IN ('C_eff', 'C')),
  n_piles       INTEGER NOT NULL,           -- pile jobs of the model
  n_piles_used  INTEGER NOT NULL,           -- with used samples
  n             INTEGER NOT NULL,           -- used samples with variable > 0
  n_zero        INTEGER NOT NULL,           -- used samples with variable = 0
  log_width     REAL NOT NULL,
  n_bins        INTEGER NOT NULL,
  n_binned      INTEGER NOT NULL,           -- samples in those bins
  scatter       REAL,
  eta2          REAL,
  n_curves      INTEGER NOT NULL,           -- piles with >= 2 distinct values of the variable
  n_pairs       INTEGER NOT NULL,
  offset_rms    REAL,
  offset_max    REAL,
  max_job_above INTEGER,
  max_job_below INTEGER,
  status        TEXT NOT NULL,
  note          TEXT,
  PRIMARY KEY(model, variable)
) STRICT;

-- The used pile samples with their job's material (one SELECT for Fig. 6 and its inset).
CREATE VIEW IF NOT EXISTS pile_points AS
SELECT s.job_id, j.model, j.Nc, j.kn, j.Q, j.Nc_eff, s.z, s.phi, s.sigma_zz, s.C_eff, s.C
FROM pile_samples s JOIN job_analysis j USING (job_id)
WHERE s.used = 1;

-- The dynamic yield loci with the material's fit beside each point (one SELECT for Fig. 4A inset).
CREATE VIEW IF NOT EXISTS dyn_locus AS
SELECT p.model, p.Nc, p.kn, p.Q, m.Nc_eff, p.theta, p.job_id, p.sigma, p.tau, p.used, p.reason,
       m.tau_c_dyn, m.mu_s_dyn, m.tau_c_dyn + m.mu_s_dyn * p.sigma AS tau_fit
FROM locus_points p JOIN material_fits m USING (model, Nc, kn, Q)
WHERE p.kind = 'dyn';

-- The static loci with the pooled fit of their (model, Nc) (Fig. 4B inset).
CREATE VIEW IF NOT EXISTS stat_locus AS
SELECT p.model, p.Nc, p.kn, p.Q, p.H, p.job_id, p.sigma, p.tau, p.used, p.reason, p.used_pooled,
       p.reason_pooled, s.tau_c_stat, s.mu_s_stat, s.tau_c_stat + s.mu_s_stat * p.sigma AS tau_fit
FROM locus_points p LEFT JOIN static_fits s USING (model, Nc)
WHERE p.kind = 'stat';

-- What was left out of the fits, and why, counted. Dropped and re-created (still idempotent) so that a
-- database analysed by an older sweep gets the 'pile' rows too.
DROP VIEW IF EXISTS analysis_exclusions;
CREATE VIEW analysis_exclusions AS
SELECT kind, reason, count(*) AS n FROM locus_points WHERE used = 0 GROUP BY kind, reason
UNION ALL
SELECT 'rheology', reason, count(*) FROM profile_samples WHERE used = 0 GROUP BY reason
UNION ALL
SELECT 'pile', reason, count(*) FROM pile_samples WHERE used = 0 GROUP BY reason;

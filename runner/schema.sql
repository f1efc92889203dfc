-- gransweep campaign database, schema version 1 (PRAGMA user_version = 1).
-- Created by dem-sweep on first use; WAL mode, busy timeout 5 s. Only dem-sweep commands
-- write it, each in a short BEGIN IMMEDIATE ... COMMIT transaction.

-- One row per submitted spec. Submitting the same spec again (same spec_hash) reuses it.
CREATE TABLE campaigns (
  id           INTEGER PRIMARY KEY,
  name         TEXT NOT NULL,
  spec_json    TEXT NOT NULL,         -- the spec, canonical JSON, a file base inlined
  spec_hash    TEXT NOT NULL UNIQUE,  -- SHA-256 of spec_json
  created      TEXT NOT NULL,         -- UTC, ISO 8601
  code_version TEXT NOT NULL          -- git describe of the dem-sweep that submitted it
);

-- One row per distinct scene, shared by every campaign that contains it.
CREATE TABLE jobs (
  hash         TEXT PRIMARY KEY,      -- SHA-256 of scene_json
  scene_json   TEXT NOT NULL,         -- canonical resolved scene (every default filled in)
  state        TEXT NOT NULL DEFAULT 'pending'
               CHECK (state IN ('pending', 'running', 'done', 'failed', 'cancelled')),
  attempts     INTEGER NOT NULL DEFAULT 0,
  pid          INTEGER,               -- worker process of the current or last attempt
  host         TEXT,
  started      TEXT,                  -- UTC, ISO 8601
  finished     TEXT,
  run_dir      TEXT,
  error        TEXT,                  -- last lines of a failed attempt's stderr
  exit_code    INTEGER,
  code_version TEXT                   -- git describe of the dem-run that produced the result
);

-- Which jobs a campaign contains, and the swept values that made each one
-- (params_json: an object of scene JSON pointer -> value).
CREATE TABLE campaign_jobs (
  campaign_id  INTEGER NOT NULL REFERENCES campaigns(id),
  job_hash     TEXT NOT NULL REFERENCES jobs(hash),
  params_json  TEXT NOT NULL,
  PRIMARY KEY (campaign_id, job_hash)
) WITHOUT ROWID;

-- The flat numeric statistics of a done job's summary.json, one column each, and the
-- whole summary beside them.
CREATE TABLE results (
  job_hash                   TEXT PRIMARY KEY REFERENCES jobs(hash),
  mu_s_mean                  REAL,
  mu_s_std                   REAL,
  mu_s_sem                   REAL,
  mu_e_mean                  REAL,
  mu_e_std                   REAL,
  mu_e_sem                   REAL,
  mu_d_mean                  REAL,
  mu_d_std                   REAL,
  mu_d_sem                   REAL,
  mu_stored_mean             REAL,
  mu_consistency             REAL,
  energy_balance_error       REAL,
  energy_fraction_normal     REAL,
  energy_fraction_tangential REAL,
  energy_fraction_rolling    REAL,
  energy_fraction_twisting   REAL,
  damping_fraction           REAL,
  inertial_number            REAL,
  coordination               REAL,
  sliding_fraction           REAL,
  sigma_n_mean               REAL,
  sigma_n_rel_error          REAL,
  mu_s_peak                  REAL,
  mu_s_peak_strain           REAL,
  particles                  INTEGER,
  steps                      INTEGER,
  dt                         REAL,
  wall_seconds               REAL,
  regime                     TEXT,
  summary_json               TEXT
);

-- Where and with what each result was produced.
CREATE TABLE provenance (
  job_hash     TEXT PRIMARY KEY REFERENCES jobs(hash),
  code_version TEXT,
  compiler     TEXT,
  host         TEXT,
  seed         INTEGER,
  wall_seconds REAL
);

CREATE INDEX jobs_by_state ON jobs(state);
CREATE INDEX campaign_jobs_by_job ON campaign_jobs(job_hash);

PRAGMA user_version = 1;

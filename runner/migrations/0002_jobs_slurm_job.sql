-- Schema 2: the Slurm executor's job id of a job's current attempt. With it, the two
-- columns of shared specimen jobs that schema 1 gained before its databases were
-- upgraded by number (a database made before them lacks them too).
ALTER TABLE jobs ADD COLUMN role TEXT NOT NULL DEFAULT 'run' CHECK (role IN ('run', 'specimen'));
ALTER TABLE jobs ADD COLUMN depends_on TEXT REFERENCES jobs(hash);
CREATE INDEX IF NOT EXISTS jobs_by_dependency ON jobs(depends_on);
ALTER TABLE jobs ADD COLUMN slurm_job TEXT;

"""gransweep.open(db): a campaign database and its run directories, read-only."""
import builtins
import json
import os
import tempfile

import pandas as pd

from . import cli, runfiles
from .cli import CliError  # noqa: F401  (part of the package's interface)
from .sqlite import open_readonly


def open(path, dem_sweep=None):  # noqa: A001  (gransweep.open, as the issue names it)
    """The campaign database at path; when there is none yet, the first submit makes it.
    dem_sweep: the program to call (default: found, see cli.find_program)."""
    return Database(path, dem_sweep=dem_sweep)


def resolve_run_dir(db_path, job_hash, stored):
    """A stored jobs.run_dir as a path: relative ones from the database's directory (the
    rule of dem-sweep), else the runner's own place <db>.runs/<hash> when the stored one
    is gone (a database moved before its run dirs were stored relative); None if neither
    exists."""
    db_path = os.path.abspath(db_path)
    if stored:
        path = stored if os.path.isabs(stored) else os.path.join(os.path.dirname(db_path), stored)
        if os.path.isdir(path):
            return os.path.normpath(path)
    beside = os.path.join(db_path + ".runs", job_hash)
    return beside if os.path.isdir(beside) else None


class Database:
    """A campaign database. Every call opens its own read-only connection, so the
    answers follow a runner that is busy on the database, and nothing is held open."""

    def __init__(self, path, dem_sweep=None):
        self.path = os.path.abspath(path)
        self._dem_sweep = dem_sweep
        if os.path.exists(self.path):  # a foreign file fails here; none yet: submit makes it
            con = open_readonly(self.path)
            try:
                con.execute("SELECT count(*) FROM campaigns").fetchone()
            finally:
                con.close()

    def __repr__(self):
        return f"gransweep.Database({self.path!r})"

    def _query(self, sql, params=()):
        con = open_readonly(self.path)
        try:
            return pd.read_sql_query(sql, con, params=params)
        finally:
            con.close()

    def _rows(self, sql, params=()):
        con = open_readonly(self.path)
        try:
            return [dict(r) for r in con.execute(sql, params)]
        finally:
            con.close()

    # --- campaigns and jobs -----------------------------------------------------------

    def campaigns(self):
        """One row per campaign: id, name, created, code_version, and its job counts by
        state (specimen preparations not counted)."""
        return self._query(
            """SELECT c.id, c.name, c.created, c.code_version,
                      count(j.hash) AS jobs,
                      sum(j.state = 'done') AS done, sum(j.state = 'running') AS running,
                      sum(j.state = 'pending') AS pending, sum(j.state = 'failed') AS failed,
                      sum(j.state = 'cancelled') AS cancelled
               FROM campaigns c
                 LEFT JOIN campaign_jobs cj ON cj.campaign_id = c.id
                 LEFT JOIN jobs j ON j.hash = cj.job_hash AND j.role = 'run'
               GROUP BY c.id ORDER BY c.id""")

    def campaign_id(self, campaign):
        """A campaign's id from its id or its name (the latest campaign of that name:
        a spec edited and submitted again is a new campaign)."""
        rows = self._rows("SELECT id, name FROM campaigns ORDER BY id")
        if isinstance(campaign, int) and not isinstance(campaign, bool):
            if any(r["id"] == campaign for r in rows):
                return campaign
        else:
            ids = [r["id"] for r in rows if r["name"] == campaign]
            if ids:
                return ids[-1]
        names = ", ".join(f"{r['id']}: {r['name']!r}" for r in rows) or "none"
        raise KeyError(f"no campaign {campaign!r} in {self.path} (campaigns: {names})")

    def jobs(self, campaign=None):
        """One row per job (specimen preparations included, role says which): state,
        attempts, exit code, error, times and the resolved run directory."""
        sql = """SELECT hash AS job_hash, role, state, attempts, exit_code, error, started,
                        finished, host, code_version, run_dir FROM jobs"""
        params = ()
        if campaign is not None:
            sql += """ WHERE hash IN (SELECT job_hash FROM campaign_jobs WHERE campaign_id = ?)
                       OR hash IN (SELECT d.depends_on FROM jobs d JOIN campaign_jobs c
                                   ON c.job_hash = d.hash WHERE c.campaign_id = ?)"""
            params = (self.campaign_id(campaign),) * 2
        frame = self._query(sql + " ORDER BY rowid", params)
        frame["run_dir"] = [self._resolve(h, s) for h, s in zip(frame["job_hash"], frame["run_dir"])]
        return frame

    # --- results ----------------------------------------------------------------------

    def results(self, campaign=None):
        """One row per done run job: job_hash, every parameter swept anywhere in the
        database (its value from the job's resolved scene where its campaign did not
        sweep it), and every statistic (the results columns, dotted names for nested
        ones such as energy.dissipated.normal). With campaign (id or name): that
        campaign's jobs, with its campaign_id; without: each job once."""
        if campaign is not None:
            return self._query("SELECT * FROM results_by_params WHERE campaign_id = ? "
                               "ORDER BY job_hash", (self.campaign_id(campaign),))
        frame = self._query("SELECT * FROM results_by_params ORDER BY job_hash, campaign_id")
        return frame.drop_duplicates("job_hash").drop(columns="campaign_id").reset_index(drop=True)

    def by_point(self, campaign=None):
        """results_by_point: per campaign and grid point (the swept values but the seed),
        n runs, and per statistic its mean, its 95 % interval (x_ci95: the t interval over
        the repeats when n >= 2, else 1.96 x the run's own standard error; ci_basis says
        which) and the spread between specimens."""
        if campaign is None:
            return self._query("SELECT * FROM results_by_point")
        return self._query("SELECT * FROM results_by_point WHERE campaign_id = ?",
                           (self.campaign_id(campaign),))

    # --- one job --------------------------------------------------------------------

    def _job(self, job_hash):
        """The job row of a hash, or of a unique prefix of at least 8 hex digits."""
        if not isinstance(job_hash, str) or len(job_hash) < 8 or \
                any(ch not in "0123456789abcdef" for ch in job_hash):
            raise KeyError(f"{job_hash!r} is not a job hash (64 hex digits, or a unique "
                           "prefix of at least 8)")
        rows = self._rows("SELECT hash, scene_json, run_dir, state FROM jobs "
                          "WHERE substr(hash, 1, ?) = ? LIMIT 2", (len(job_hash), job_hash))
        if len(rows) != 1:
            raise KeyError(f"{'no' if not rows else 'more than one'} job {job_hash!r} in {self.path}")
        return rows[0]

    def _resolve(self, job_hash, stored):
        return resolve_run_dir(self.path, job_hash, stored)

    def run_dir(self, job_hash):
        """The job's run directory (None before it ever ran)."""
        job = self._job(job_hash)
        return self._resolve(job["hash"], job["run_dir"])

    def scene(self, job_hash):
        """The job's resolved scene (every default filled in), as a dict."""
        return json.loads(self._job(job_hash)["scene_json"])

    def summary(self, job_hash):
        """A done job's summary.json as ingested, as a dict."""
        job = self._job(job_hash)
        rows = self._rows("SELECT summary_json FROM results WHERE job_hash = ?", (job["hash"],))
        if not rows:
            raise KeyError(f"job {job_hash} has no result (state {job['state']})")
        return json.loads(rows[0]["summary_json"])

    def _existing_run_dir(self, job_hash):
        path = self.run_dir(job_hash)
        if path is None:
            raise FileNotFoundError(f"job {job_hash} has no run directory (has it run?)")
        return path

    def series(self, job_hash):
        """The job's series.h5 as a DataFrame (one row per sample), units in
        .attrs["units"]."""
        return runfiles.read_series(self._existing_run_dir(job_hash))

    def snapshots(self, job_hash):
        """The job's snapshots, one dict of arrays per snapshot (see runfiles)."""
        return runfiles.read_snapshots(self._existing_run_dir(job_hash))

    # --- the command line -------------------------------------------------------------

    def submit(self, spec, rerun_stale=False):
        """dem-sweep submit: spec is a path or a dict (a spec as JSON). Returns what it
        printed. Raises CliError (e.g. exit_code 2, invalid input, naming the field)."""
        options = ["--db", self.path] + (["--rerun-stale"] if rerun_stale else [])
        program = cli.find_program("dem-sweep", self._dem_sweep)
        if not isinstance(spec, dict):
            return cli.call([program, "submit", builtins.str(spec)] + options)
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump(spec, f)
        try:
            return cli.call([program, "submit", f.name] + options)
        finally:
            os.unlink(f.name)

    def run(self, workers=None, threads=None, campaign=None, quiet=True, check=True,
            dem_run=None):
        """dem-sweep run until the pending jobs are done or given up. Raises CliError
        when it exits non-zero (code_name "jobs_failed" when some job failed) unless
        check is False; returns its exit code."""
        args = [cli.find_program("dem-sweep", self._dem_sweep), "run", "--db", self.path]
        if workers is not None:
            args += ["--workers", builtins.str(workers)]
        if threads is not None:
            args += ["--threads", builtins.str(threads)]
        if campaign is not None:
            args += ["--campaign", builtins.str(self.campaign_id(campaign))]
        if quiet:
            args.append("--quiet")
        if dem_run is not None:
            args += ["--dem-run", dem_run]
        try:
            cli.call(args, stream=not quiet)
        except CliError as e:
            if check:
                raise
            return e.exit_code
        return 0

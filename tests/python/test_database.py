"""gransweep.open(db): results, per-point aggregates, series and snapshots against what
the runs wrote, a moved database, and errors that name their cause."""
import math
import os
import shutil

import h5py
import numpy as np
import pytest
from scipy import stats

import gransweep
from conftest import DEM_SWEEP, FREE, SNAPSHOTS_AT


def swept_columns(specs):
    return sorted({p.lstrip("/").replace("/", ".") for s in specs for p in s["grid"]})


def test_results_one_row_per_done_run_with_every_swept_parameter(campaign):
    path, specs = campaign
    db = gransweep.open(path)
    frame = db.results()
    jobs = db.jobs()
    done_runs = jobs[(jobs.state == "done") & (jobs.role == "run")]
    assert sorted(frame.job_hash) == sorted(done_runs.job_hash)
    assert len(frame) == 2 + 2 + 1  # free mu_p x2, shear seeds x2, shear mu_r x1
    shear = frame[frame["particles"] > 2]
    for column in swept_columns(specs):
        assert column in frame.columns
        # Every shear job has a value for every parameter swept anywhere (taken from its
        # scene where its campaign did not sweep it), and it is the scene's value.
        assert shear[column].notna().all(), column
        for job_hash, value in zip(shear.job_hash, shear[column]):
            assert value == gransweep.pointer_get(db.scene(job_hash), "/" + column.replace(".", "/"))
    # The unswept mu_r of the seed campaign is the base scene's value.
    base_mu_r = specs[1]["base"]["contact"]["mu_r"]
    seeds = db.results("shear-seeds")
    assert list(seeds["contact.mu_r"]) == [base_mu_r, base_mu_r]


def test_statistics_are_the_summaries_values_by_dotted_name(campaign):
    db = gransweep.open(campaign[0])
    frame = db.results()
    for row in frame.to_dict("records"):
        summary = db.summary(row["job_hash"])
        for column in ("mu_s_mean", "mu_stored_sem", "sigma_n_max_rel_deviation",
                       "energy.dissipated.normal", "energy_balance_error", "steps"):
            value = gransweep.pointer_get(summary, "/" + column.replace(".", "/"), None)
            if value is None:
                assert row[column] is None or math.isnan(row[column]), column
            else:
                assert row[column] == value, (column, row[column], value)


def test_results_of_one_campaign_by_name_or_id(campaign):
    db = gransweep.open(campaign[0])
    campaigns = db.campaigns()
    assert list(campaigns.name) == ["free-mu-p", "shear-seeds", "shear-mu-r"]
    assert list(campaigns.done) == [2, 2, 1] and list(campaigns.failed) == [0, 0, 0]
    by_name = db.results("shear-seeds")
    by_id = db.results(int(campaigns.id[1]))
    assert sorted(by_name.job_hash) == sorted(by_id.job_hash) and len(by_name) == 2
    with pytest.raises(KeyError, match="shear-seeds"):
        db.results("no-such-campaign")  # the message lists the campaigns there are


def test_by_point_is_the_t_interval_over_the_repeats(campaign):
    db = gransweep.open(campaign[0])
    runs = db.results("shear-seeds")
    point = db.by_point("shear-seeds")
    assert len(point) == 1 and int(point.n[0]) == 2
    values = np.array(runs.mu_s_mean)
    assert point.mu_s_mean[0] == pytest.approx(values.mean(), rel=1e-12)
    half = stats.t.ppf(0.975, 1) * values.std(ddof=1) / math.sqrt(2)
    assert point.mu_s_ci95[0] == pytest.approx(half, rel=1e-9)
    assert point.ci_basis[0] == "repeats"
    # A parameter this campaign does not sweep shows the runs' scene value, as in results.
    assert point["contact.mu_r"][0] == runs["contact.mu_r"][0]
    everywhere = db.by_point()
    shear = everywhere[everywhere["campaign_id"] != db.campaign_id("free-mu-p")]
    assert shear["contact.mu_p"].notna().all() and shear["contact.mu_r"].notna().all()


def test_series_is_series_h5_with_units(campaign):
    db = gransweep.open(campaign[0])
    job = db.results("shear-seeds").job_hash[0]
    series = db.series(job)
    with h5py.File(os.path.join(db.run_dir(job), gransweep.RUN_DIR["series"]), "r") as f:
        names = sorted(k for k in f if f[k].ndim == 1)
        assert sorted(series.columns) == names
        np.testing.assert_array_equal(series["mu_s"].to_numpy(), f["mu_s"][()])
    assert series.attrs["units"]["sigma_n"] == "Pa"
    assert series.attrs["units"]["mu_s"] == "1"
    assert series.attrs["file"]["normal_stress_target_pa"] == 700000.0
    strain = series["strain"].to_numpy()
    assert np.all(np.diff(strain) > 0) and strain[-1] == pytest.approx(0.02, abs=1e-3)
    # A short prefix of the hash names the job as well.
    assert db.series(job[:12]).equals(series)


def test_snapshots_are_arrays_per_snapshot(campaign):
    db = gransweep.open(campaign[0])
    job = db.results("shear-seeds").job_hash[0]
    particles = db.summary(job)["particles"]
    snaps = db.snapshots(job)
    assert len(snaps) == len(SNAPSHOTS_AT)
    strains = [s["strain"] for s in snaps]
    assert strains == sorted(strains)
    for snap in snaps:
        assert snap["positions"].shape == (particles, 3)
        assert snap["radius"].shape == (particles,)
        assert snap["units"]["positions"] == "m"
    assert db.snapshots(db.results("free-mu-p").job_hash[0]) == []  # a free scene has none


def test_a_moved_database_finds_its_runs(campaign, tmp_path):
    path = campaign[0]
    before = gransweep.open(path).results()
    shutil.copytree(path.parent, tmp_path / "moved")
    moved = gransweep.open(tmp_path / "moved" / path.name)
    after = moved.results()
    assert after.equals(before)
    job = after.job_hash[len(after) - 1]
    assert moved.run_dir(job).startswith(str(tmp_path / "moved"))
    assert moved.series(job).equals(gransweep.open(path).series(job))


def test_reading_leaves_no_file_behind(campaign):
    path = campaign[0]
    listing = sorted(os.listdir(path.parent))
    db = gransweep.open(path)
    db.results(), db.by_point(), db.jobs(), db.campaigns()
    assert sorted(os.listdir(path.parent)) == listing


def test_errors_name_their_cause(campaign, tmp_path):
    db = gransweep.open(campaign[0])
    with pytest.raises(KeyError, match="not a job hash"):
        db.series("../../etc")
    with pytest.raises(KeyError, match="no job"):
        db.series("0" * 64)
    bad = {"name": "bad", "base": FREE, "grid": {"/contact/mu_p": [-1]}}
    with pytest.raises(gransweep.CliError) as caught:
        gransweep.open(tmp_path / "new.db", dem_sweep=DEM_SWEEP).submit(bad)
    assert caught.value.exit_code == gransweep.EXIT_CODES["invalid_input"] == 2
    assert caught.value.code_name == "invalid_input"
    assert "/contact/mu_p" in caught.value.stderr
    assert not (tmp_path / "new.db").exists()  # a refused spec makes no database
    with pytest.raises(FileNotFoundError, match="no campaign database"):
        gransweep.open(tmp_path / "none.db").results()

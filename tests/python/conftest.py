"""A small real campaign database shared by the tests: free impacts swept over mu_p,
shear runs of a 350-sphere specimen over two seeds (repeats) with snapshots, and a second
campaign sweeping mu_r, run by this build's dem-sweep and dem-run."""
import copy
import json
import os
import sys
from pathlib import Path

import pytest

import gransweep

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "chaos"))
from harness import FREE_BASE  # noqa: E402

BUILD = Path(os.environ.get("GRANSWEEP_BUILD", ROOT / "build"))
DEM_SWEEP = str(BUILD / "runner" / "dem-sweep")

FREE = FREE_BASE  # a spinning sphere hits a smaller one
SNAPSHOTS_AT = [0.0, 0.01, 0.02]


def shear_scene():
    scene = json.loads((ROOT / "sweeps/scenes/quick.json").read_text())
    scene["specimen"]["scale"] = 0.02  # 350 spheres
    scene["loading"]["max_strain"] = 0.02
    scene["loading"]["steady_from"] = 0.01
    scene["output"] = {"every_strain": 0.001, "snapshots_at_strain": SNAPSHOTS_AT}
    return scene


SPECS = [
    {"name": "free-mu-p", "base": FREE, "grid": {"/contact/mu_p": [0.1, 0.3]}},
    {"name": "shear-seeds", "base": shear_scene(),
     "grid": {"/specimen/seed": [1, 2], "/contact/mu_p": [0.3]}},
    {"name": "shear-mu-r", "base": shear_scene(),
     "grid": {"/specimen/seed": [1], "/contact/mu_r": [0.05]}},
]


@pytest.fixture(scope="session")
def campaign(tmp_path_factory):
    """The database (every job done) and the specs, as a user makes them from Python."""
    path = tmp_path_factory.mktemp("campaign") / "c.db"
    db = gransweep.open(path, dem_sweep=DEM_SWEEP)
    for spec in SPECS:
        db.submit(copy.deepcopy(spec))
    assert db.run(workers=2) == 0
    return path, SPECS

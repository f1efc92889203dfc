"""Shared by the chaos and storage-fault scripts: the small campaigns they run, the
dem-sweep and dem-run of a build, and checks on databases, processes and files."""
import json
import os
import re
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def exit_code(name):
    """An exit code by its name in contract/include/gransweep/exit_codes.hpp (written once
    there), e.g. exit_code("kJobsFailed")."""
    text = (ROOT / "contract/include/gransweep/exit_codes.hpp").read_text()
    match = re.search(r"constexpr int " + name + r" = (\d+);", text)
    if not match:
        raise KeyError(f"{name} is not an integer exit code in exit_codes.hpp")
    return int(match.group(1))


FREE_BASE = {
    "kind": "free",
    "box": {"size": [0.002, 0.002, 0.002], "periodic": [True, True, True]},
    "particles": [
        {"x": [0.00080, 0.0010, 0.0010], "v": [0.5, 0.1, 0.0], "w": [0, 0, 200], "r": 0.00015},
        {"x": [0.00122, 0.0011, 0.0010], "v": [-0.5, 0.0, 0.0], "w": [0, 0, 0], "r": 0.00010},
    ],
    "time": {"dt_safety": 0.15, "duration": 0.0002},
}


def shear_base():
    scene = json.loads((ROOT / "sweeps/scenes/quick.json").read_text())
    scene["specimen"]["scale"] = 0.02  # 350 spheres
    scene["loading"]["max_strain"] = 0.02
    scene["loading"]["steady_from"] = 0.01
    scene["output"] = {"every_strain": 0.005, "checkpoint_every_steps": 300}
    return scene


def write_specs(work):
    free = {"name": "chaos-free", "base": FREE_BASE,
            "grid": {"/contact/mu_p": [0.1, 0.2, 0.3, 0.4, 0.5],
                     "/time/duration": [0.0001, 0.0002, 0.0003, 0.0004]}}
    shear = {"name": "chaos-shear", "base": shear_base(),
             "grid": {"/specimen/seed": [1, 2], "/contact/mu_p": [0.2, 0.4]}}
    paths = []
    for spec in (free, shear):
        p = work / (spec["name"] + ".json")
        p.write_text(json.dumps(spec, indent=1))
        paths.append(p)
    return paths


class Tools:
    """dem-sweep and dem-run of a build tree."""

    def __init__(self, build):
        self.sweep = str(build / "runner/dem-sweep")
        self.dem_run = str(build / "core/dem-run")
        for exe in (self.sweep, self.dem_run):
            if not os.access(exe, os.X_OK):
                sys.exit(f"{exe} is missing; build first (scripts/build)")

    def submit(self, specs, db):
        for spec in specs:
            subprocess.run([self.sweep, "submit", str(spec), "--db", str(db)], check=True,
                           stdout=subprocess.DEVNULL)

    def runner(self, db, log, dem_run=None, workers=2):
        """A dem-sweep run process (output appended to log); dem_run: another worker."""
        with open(log, "ab") as out:
            return subprocess.Popen(
                [self.sweep, "run", "--db", str(db), "--workers", str(workers), "--quiet",
                 "--dem-run", dem_run or self.dem_run], stdout=out, stderr=out)

    def sweep_cmd(self, *args):
        """dem-sweep ARGS: (exit code, stdout, stderr)."""
        r = subprocess.run([self.sweep, *map(str, args)], capture_output=True, text=True)
        return r.returncode, r.stdout, r.stderr


def query(db, sql, args=()):
    # Not mode=ro: a read-only connection would leave the -wal and -shm files behind.
    con = sqlite3.connect(db, timeout=30)
    try:
        con.execute("PRAGMA query_only = ON")
        return con.execute(sql, args).fetchall()
    finally:
        con.close()


def comparable(summary_text):
    s = json.loads(summary_text)
    for key in ("wall_seconds", "particle_steps_per_second"):
        s.pop(key, None)
    return json.dumps(s, sort_keys=True)


def dem_runs_mentioning(needle):
    pids = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
            if stat[stat.rfind(")") + 2] == "Z":
                continue
            cmd = Path(f"/proc/{entry}/cmdline").read_bytes().decode(errors="replace")
        except (OSError, IndexError):
            continue
        if "dem-run" in cmd and needle in cmd:
            pids.append(int(entry))
    return pids


def wait_no_workers(needle, timeout=10.0):
    deadline = time.monotonic() + timeout
    while dem_runs_mentioning(needle):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True


TEMP_PATTERN = re.compile(r"\.tmp(\.\d+)?$|-journal$|-wal$|-shm$")


def temp_files(work):
    """Temporary files of atomic writes (and SQLite's) left under work."""
    return sorted(str(p.relative_to(work)) for p in work.rglob("*") if TEMP_PATTERN.search(p.name))

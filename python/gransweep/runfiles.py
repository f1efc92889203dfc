"""The files of a run directory (names from _contract.RUN_DIR): series.h5 as a pandas
DataFrame, snapshots as arrays."""
import glob
import os

import h5py
import numpy as np
import pandas as pd

from ._contract import RUN_DIR


def _plain(value):
    """An HDF5 attribute as a plain Python value."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def read_series(run_dir):
    """series.h5 of a run directory: one column per dataset (one row per sample), with
    .attrs["units"] and .attrs["descriptions"] per column and .attrs["file"] holding the
    file's own attributes (area, dt, targets, code version)."""
    path = os.path.join(run_dir, RUN_DIR["series"])
    if not os.path.isfile(path):
        raise FileNotFoundError(f"no {RUN_DIR['series']} in {run_dir} (a free scene writes none)")
    with h5py.File(path, "r") as f:
        columns, units, descriptions = {}, {}, {}
        for name, item in f.items():
            if not isinstance(item, h5py.Dataset) or item.ndim != 1:
                continue
            columns[name] = item[()]
            units[name] = _plain(item.attrs.get("units", ""))
            descriptions[name] = _plain(item.attrs.get("description", ""))
        frame = pd.DataFrame(columns)
        frame.attrs["units"] = units
        frame.attrs["descriptions"] = descriptions
        frame.attrs["file"] = {k: _plain(v) for k, v in f.attrs.items()}
    return frame


def snapshot_files(run_dir):
    """The snapshot files of a run directory, in the order they were written."""
    prefix, suffix = RUN_DIR["snapshot_prefix"], RUN_DIR["snapshot_suffix"]
    found = glob.glob(os.path.join(glob.escape(run_dir), prefix + "*" + suffix))

    def index(path):
        digits = os.path.basename(path)[len(prefix):-len(suffix)]
        return int(digits) if digits.isdigit() else -1

    return sorted((p for p in found if index(p) >= 0), key=index)


def read_snapshots(run_dir):
    """One dict per snapshot: each dataset as a numpy array (positions, velocities,
    radius, ...), each file attribute as a value (step, strain, time, ...), and "units"
    mapping every dataset to its unit."""
    out = []
    for path in snapshot_files(run_dir):
        with h5py.File(path, "r") as f:
            snap = {k: _plain(v) for k, v in f.attrs.items()}
            snap["units"] = {}
            for name, item in f.items():
                if isinstance(item, h5py.Dataset):
                    snap[name] = item[()]
                    snap["units"][name] = _plain(item.attrs.get("units", ""))
            snap["file"] = path
        out.append(snap)
    return out

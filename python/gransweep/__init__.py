"""gransweep from Python: a campaign database, its results, and the files of its runs.

    import gransweep
    db = gransweep.open("campaign.db")
    db.results()            # pandas DataFrame: one row per done job
    db.by_point()           # per grid point: the mean over repeats with its 95 % interval
    db.series(job_hash)     # series.h5 as a DataFrame, units in .attrs["units"]
    db.snapshots(job_hash)  # one dict of arrays per snapshot
    db.submit("spec.json"); db.run(workers=2)   # the dem-sweep command line

The database is only read (never written, not even a -shm file when no runner has it
open), so this works while `dem-sweep run` is busy on it. docs/python.md has an example.
"""
from ._contract import EXIT_CODES, RUN_DIR, VERSION
from .database import CliError, Database, open
from .scene import pointer_get

__version__ = VERSION
__all__ = ["open", "Database", "CliError", "pointer_get", "RUN_DIR", "EXIT_CODES", "__version__"]

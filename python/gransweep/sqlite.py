"""Read-only connections to a campaign database, opened as dem-sweep's readers are."""
import os
import sqlite3
from urllib.parse import quote


def open_readonly(path, timeout=5.0):
    """A read-only connection whose rows are sqlite3.Row (by column name).

    A WAL database has a -wal file exactly while some connection has it open: without
    one nothing is writing it, and it is read as immutable (no lock, no -shm file made);
    with one (a runner is busy on it) the reader shares the writer's -wal and -shm."""
    path = os.path.abspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"no campaign database at {path!r} (dem-sweep submit makes one)")
    immutable = not os.path.exists(path + "-wal")
    uri = f"file:{quote(path)}?mode=ro" + ("&immutable=1" if immutable else "")
    con = sqlite3.connect(uri, uri=True, timeout=timeout)
    con.row_factory = sqlite3.Row
    return con

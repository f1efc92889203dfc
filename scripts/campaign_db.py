"""Reading a dem-sweep campaign database from Python: shared by scripts/plot-paper and
scripts/report-accuracy (the runner may be writing the database meanwhile, so it is
opened read-only)."""
import os
import sqlite3

_MISSING = object()


def open_readonly(path, timeout=5.0):
    """A read-only connection whose rows are sqlite3.Row (by column name)."""
    con = sqlite3.connect(f"file:{os.path.abspath(path)}?mode=ro", uri=True, timeout=timeout)
    con.row_factory = sqlite3.Row
    return con


def pointer_get(doc, pointer, default=_MISSING):
    """The value at a JSON pointer (RFC 6901, as in sweep specs) in a scene; default when a
    key is absent, or KeyError if no default is given."""
    for part in pointer.lstrip("/").split("/"):
        part = part.replace("~1", "/").replace("~0", "~")
        if not isinstance(doc, dict) or part not in doc:
            if default is _MISSING:
                raise KeyError(pointer)
            return default
        doc = doc[part]
    return doc

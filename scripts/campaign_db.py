"""How the scripts read campaign databases: through the Python package gransweep of the
build tree ($GRANSWEEP_BUILD/python, default build/python), the one reader for scripts
and users (python/gransweep). The runner may be writing a database meanwhile, so it is
opened read-only."""
import os
import sys

_BUILD = os.environ.get("GRANSWEEP_BUILD",
                        os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "build"))
sys.path.insert(0, os.path.join(os.path.abspath(_BUILD), "python"))
try:
    from gransweep.database import resolve_run_dir  # noqa: E402,F401
    from gransweep.scene import pointer_get  # noqa: E402,F401
    from gransweep.sqlite import open_readonly  # noqa: E402,F401
except ImportError as e:
    sys.exit(f"{os.path.basename(sys.argv[0])}: the Python package gransweep is not in "
             f"{_BUILD}/python ({e}): build first (scripts/build), or set GRANSWEEP_BUILD")

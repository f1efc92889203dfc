"""The gransweep programs (dem-sweep, dem-run) as the package finds and calls them."""
import os
import shutil
import subprocess

from ._contract import BUILD_BIN_DIRS, EXIT_CODES

_CODE_NAMES = {code: name for name, code in EXIT_CODES.items()}


class CliError(RuntimeError):
    """A gransweep program exited non-zero; .exit_code, .code_name ("jobs_failed", ...)
    and .stderr say how."""

    def __init__(self, args, exit_code, stderr):
        self.exit_code = exit_code
        self.code_name = _CODE_NAMES.get(exit_code, "signal" if exit_code < 0 else "unknown")
        self.stderr = stderr
        tail = "\n".join(stderr.strip().splitlines()[-5:])
        super().__init__(f"{os.path.basename(args[0])} exited {exit_code} ({self.code_name}):\n{tail}")


def find_program(name, explicit=None):
    """A program's path: explicit, else $GRANSWEEP_DEM_SWEEP (for dem-sweep; likewise
    $GRANSWEEP_DEM_RUN), else the bin/ of the prefix this package is installed in,
    else the build tree that generated the package, else PATH."""
    if explicit:
        return explicit
    env = os.environ.get("GRANSWEEP_" + name.upper().replace("-", "_"))
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    # P/lib/python3/dist-packages/gransweep -> P/bin
    places = [os.path.join(here, "..", "..", "..", "..", "bin")] + list(BUILD_BIN_DIRS)
    for place in places:
        path = os.path.normpath(os.path.join(place, name))
        if os.access(path, os.X_OK) and os.path.isfile(path):
            return path
    found = shutil.which(name)
    if not found:
        raise FileNotFoundError(f"{name} not found: put the install's bin/ on PATH, or set "
                                f"GRANSWEEP_{name.upper().replace('-', '_')}")
    return found


def call(args, check=True, stream=False):
    """Runs a program; its stdout as text. stream: its stderr goes to ours (progress)."""
    done = subprocess.run(args, stdout=subprocess.PIPE,
                          stderr=None if stream else subprocess.PIPE, text=True)
    if check and done.returncode != 0:
        raise CliError(args, done.returncode, done.stderr or "")
    return done.stdout

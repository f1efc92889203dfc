"""docs/python.md's example, run as written (scripts/doc-example) against the test
campaign: it must print the grid point and draw its figure."""
import os
import subprocess
from pathlib import Path

from conftest import ROOT


def test_the_example_in_docs_python_md_runs(campaign, tmp_path):
    figure = tmp_path / "example.png"
    out = subprocess.run(
        ["/usr/bin/python3", str(ROOT / "scripts/doc-example"), str(ROOT / "docs/python.md"),
         "--set", f"DB={str(campaign[0])!r}", "--set", "CAMPAIGN='shear-seeds'",
         "--set", f"FIGURE={str(figure)!r}"],
        capture_output=True, text=True, env=dict(os.environ), cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "repeats" in out.stdout  # the grid point's row, with its interval basis
    assert figure.stat().st_size > 10_000
    assert Path(figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

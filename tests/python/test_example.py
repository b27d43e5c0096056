# The docs/ example runs from a fresh build and draws its plot.
import subprocess
import sys

from conftest import SOURCE


def test_sweep_example_runs(tmp_path):
    png = tmp_path / "sweep.png"
    done = subprocess.run([sys.executable, str(SOURCE / "docs" / "examples" / "sweep_alphaR.py"), "--angles", "25",
                           "35", "--out", str(png)], capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr
    rows = [l.split() for l in done.stdout.splitlines() if l.strip() and l.split()[0].replace(".", "").isdigit()]
    assert [float(r[0]) for r in rows] == [25, 35]
    heights = [float(r[1]) for r in rows]
    assert heights[0] != heights[1]
    assert png.stat().st_size > 10000

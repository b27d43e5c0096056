# The terminal summary and the iteration log say what their numbers are: volumes in mL equal to
# metrics.json's m³ values, "detF(tet)" (tetrahedra only) apart from the log's "min detF(all
# terms)", "moved" measured from the stage's own rest shape (for gravity: the sutured shape).
import json
import math
import os
import re
import subprocess

import pytest

from conftest import scene


@pytest.fixture(scope="module")
def symmetric(tmp_path_factory):
    out = tmp_path_factory.mktemp("summary") / "r"
    done = subprocess.run([os.environ["SUTURA_PROGRAM"], "run", scene("reduction_symmetric.xml"), "--out", str(out)],
                          capture_output=True, text=True, check=True)
    return done.stdout, done.stderr, json.loads((out / "metrics.json").read_text())


def stage_rows(stdout):
    """stage name -> the summary row's columns."""
    rows = {}
    for line in stdout.splitlines():
        cols = line.split()
        if len(cols) == 9 and cols[1] in ("yes", "NO"):
            rows[cols[0]] = cols
    return rows


def test_header_names_units_and_the_tetrahedron_determinant(symmetric):
    stdout, stderr, _ = symmetric
    assert re.search(r"^stage +conv +iter +time\[s\] +energy\[J\] +volume\[mL\] +vol\.chg +detF\(tet\) +constr\[m\]$",
                     stdout, re.M)
    # The log's determinant covers every term (membranes included): a different label.
    assert re.search(r"^\[suture\] +1 .* min detF\(all terms\) \d\.\d{4}", stderr, re.M)
    assert "detF(tet)" not in stderr


def test_volumes_in_millilitres_and_determinant_of_tetrahedra(symmetric):
    stdout, _, metrics = symmetric
    rows = stage_rows(stdout)
    assert set(rows) == {"suture", "gravity"}
    for name, cols in rows.items():
        stage = metrics["stages"][name]
        assert float(cols[5]) == pytest.approx(stage["volume"]["after"] * 1e6, abs=0.006)  # mL, 2 decimals
        assert 500 < float(cols[5]) < 1500  # a breast, not m³ or mm³
        assert float(cols[7]) == pytest.approx(stage["minDetF"], abs=6e-5)
    # The generator's exact volumes, printed in mL: the truncated sphere minus the 60° wedge.
    R, d = 0.09, 0.02
    h = R - d
    incised = math.pi * h * h * (3 * R - h) / 3 * (300 / 360) * 1e6
    geometry = re.search(r"^geometry 'breast':.* incisedVolume ([0-9.]+) mL", stdout, re.M)
    assert geometry and float(geometry.group(1)) == pytest.approx(incised, rel=5e-4)
    assert "m^3" not in stdout


def test_moved_is_from_the_stages_rest_shape(symmetric):
    stdout, _, metrics = symmetric
    moved = [float(v) for v in re.findall(r"^    apex 'apex' at .*, moved ([0-9.]+) mm from the stage's rest shape$",
                                          stdout, re.M)]
    suture, gravity = (metrics["stages"][s]["probes"]["apex"] for s in ("suture", "gravity"))
    assert moved == pytest.approx([suture["displacementNorm"] * 1e3, gravity["displacementNorm"] * 1e3], abs=0.006)
    # Gravity's rest shape is the sutured one, so its apex starts where the suture left it.
    assert gravity["restPosition"] == pytest.approx(suture["position"], abs=1e-15)
    for probe in (suture, gravity):
        d = [p - r for p, r in zip(probe["position"], probe["restPosition"])]
        assert probe["displacementNorm"] == pytest.approx(math.sqrt(sum(x * x for x in d)), rel=1e-12)

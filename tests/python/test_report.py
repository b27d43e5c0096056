# report.html: self-contained (nothing fetched), with every stage's pictures, convergence
# plot and metrics table, and the run's warnings; drawn by headless Chromium.
import os
import re
import subprocess
import tempfile

import pytest


def test_report_is_self_contained_and_complete(symmetric_run):
    text = (symmetric_run / "report.html").read_text()
    assert not re.search(r'(src|href)="(https?:|//)', text)
    assert "<script" not in text
    for stage in ["suture", "gravity"]:
        assert f'id="stage-{stage}"' in text
        assert f"{stage} - frontal view" in text and f"{stage} - lateral view" in text
    assert text.count("energy E (J)") == 2 and text.count("residual max |grad E|") == 2
    assert "<h2>Warnings</h2>" in text and "Metrics (metrics.json" in text
    assert text.count("<svg") == 6  # 4 pictures, 2 plots


def test_report_warns_of_an_unconverged_start(tmp_path, source):
    program = os.environ.get("SUTURA_PROGRAM")
    out = tmp_path / "r"
    done = subprocess.run([program, "run", str(source / "scenes" / "reduction_symmetric.xml"), "--out", str(out),
                           "--set", "suture/solver.maxIterations=2"], capture_output=True, text=True)
    assert done.returncode == 3
    text = (out / "report.html").read_text()
    assert "NOT CONVERGED" in text
    assert "stage gravity starts from stage &#39;suture&#39;" in text or "stage gravity starts from stage 'suture'" in text


@pytest.mark.skipif(not os.environ.get("SUTURA_CHROMIUM"), reason="chromium not installed")
def test_chromium_draws_the_report(symmetric_run, tmp_path):
    import matplotlib.image

    png = tmp_path / "report.png"
    with tempfile.TemporaryDirectory() as profile:
        subprocess.run([os.environ["SUTURA_CHROMIUM"], "--headless", "--no-sandbox", "--disable-gpu",
                        "--disable-background-networking", "--disable-component-update", "--disable-sync",
                        "--no-first-run", f"--user-data-dir={profile}", f"--screenshot={png}",
                        "--window-size=1200,1600", (symmetric_run / "report.html").as_uri()],
                       capture_output=True, timeout=120, check=True)
    image = matplotlib.image.imread(png)
    assert image.shape[:2] == (1600, 1200)
    # drawn, not blank: dark text and the skin colour of the pictures are there
    rgb = image[..., :3]
    assert (rgb.sum(axis=2) < 0.5).mean() > 0.001
    skin = (abs(rgb[..., 0] - 0.78) < 0.08) & (abs(rgb[..., 1] - 0.62) < 0.08) & (abs(rgb[..., 2] - 0.52) < 0.08)
    assert skin.mean() > 0.001

# The Python module: load, override, run, read every stage as numpy arrays and dicts; errors
# as sutura.InputError with file, line, component and field.
import json

import numpy as np
import pytest
import sutura
from conftest import SOURCE, scene


@pytest.fixture(scope="module")
def symmetric():
    return sutura.run(scene("reduction_symmetric.xml"))


def test_stages_in_order_with_arrays(symmetric):
    assert symmetric.converged
    assert [s.name for s in symmetric.stages] == ["suture", "gravity"]
    g = symmetric["gravity"]
    n = len(g.rest)
    assert g.rest.shape == (n, 3) and g.positions.shape == (n, 3) and g.rest.dtype == np.float64
    assert g.tetrahedra.shape[1] == 4 and g.tetrahedra.min() == 0 and g.tetrahedra.max() == n - 1
    np.testing.assert_array_equal(g.displacement, g.positions - g.rest)
    # gravity rests on the sutured shape
    np.testing.assert_array_equal(g.rest, symmetric["suture"].positions)
    assert g.regions["apex"]["kind"] == "points"
    assert g.regions["skin"]["kind"] == "surface" and g.regions["skin"]["triangles"].shape[1] == 3
    assert g.regions["sutureLeft"]["edges"].shape[1] == 2
    assert len(g.detF) == len(g.tetrahedra) and g.detF.min() > 0


def test_history_and_metrics(symmetric):
    g = symmetric["gravity"]
    h = g.history
    assert len(h["iteration"]) == g.iterations
    assert h["residual"][-1] == pytest.approx(g.residual)
    assert h["residual"][-1] < 1e-8 < h["residual"][0]
    # the metrics dict is metrics.json's stage entry
    apex = g.metrics["probes"]["apex"]
    assert apex["position"][2] < apex["restPosition"][2]  # it hangs
    assert symmetric.metrics["stages"]["gravity"]["iterations"] == g.iterations
    assert "breast" in symmetric.metrics["geometry"]


def test_override_changes_the_result(symmetric):
    r = sutura.run(scene("reduction_symmetric.xml"), {"breast.alphaR": 40.0, "breast.alphaL": 40})
    assert r.overrides == ["breast.alphaR=40.0", "breast.alphaL=40"]
    assert r["gravity"].metrics["volume"]["before"] < symmetric["gravity"].metrics["volume"]["before"]


def test_results_folder_written_when_asked(tmp_path):
    r = sutura.run(scene("block_gravity.xml"), {"gravity/tissue.youngModulus": 2000}, out=tmp_path / "r")
    assert r.output == str(tmp_path / "r")
    for f in ["gravity.vtu", "results.pvd", "report.html"]:
        assert (tmp_path / "r" / f).is_file(), f
    assert sutura.run(scene("block_gravity.xml")).output is None


def test_scene_object_checks_before_running():
    s = sutura.Scene(scene("block_gravity.xml"))
    assert s.stages == ["gravity"]
    r = s.run()
    assert r.converged and r["gravity"].iterations > 0
    with pytest.raises(RuntimeError, match="already run"):
        s.run()


def test_input_error_carries_file_line_component_field(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<Scene>\n  <BoxGenerator name="b" size="1 1 1x"/>\n</Scene>\n')
    with pytest.raises(sutura.InputError) as e:
        sutura.Scene(str(bad))
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(bad) and e.value.line == 2
    assert e.value.component == "BoxGenerator 'b'" and e.value.field == "size"
    assert "bad.xml:2" in str(e.value)


def test_override_errors_are_input_errors():
    with pytest.raises(sutura.InputError, match="named 'tissue'"):
        sutura.run(scene("block_gravity.xml"), {"gravity/NeoHookean.youngModulus": 2000})
    with pytest.raises(sutura.InputError, match="not a number"):
        sutura.run(scene("block_gravity.xml"), {"gravity/tissue.youngModulus": "2e3x"})


def test_not_converged_is_a_result_not_an_exception():
    r = sutura.run(scene("block_gravity.xml"), {"gravity/solver.maxIterations": 1})
    assert not r.converged and r.not_converged
    assert not r["gravity"].converged and "NOT CONVERGED" in repr(r["gravity"])


def test_components_listed():
    names = sutura.components()
    assert "KinsolSolver" in names and "VtuExporter" in names
    assert sutura.__version__


def test_coarse_level_gives_the_same_answer_in_fewer_iterations(symmetric):
    r = sutura.run(scene("reduction_symmetric.xml"), {"breast.resolution": 10}, coarse={"breast.resolution": 5})
    plain = sutura.run(scene("reduction_symmetric.xml"), {"breast.resolution": 10})
    assert r.converged and r.coarse_levels == ["breast.resolution=5"] and plain.coarse_levels == []
    for name in ["suture", "gravity"]:
        assert r[name].energy == pytest.approx(plain[name].energy, rel=1e-9)
        np.testing.assert_allclose(r[name].positions, plain[name].positions, atol=1e-8)
    assert r["suture"].iterations < plain["suture"].iterations
    auto = sutura.run(scene("reduction_symmetric.xml"), {"breast.resolution": 10}, coarse="auto")
    assert auto.coarse_levels == ["breast.resolution=5"]
    assert auto["gravity"].energy == pytest.approx(r["gravity"].energy, rel=1e-12)
    with pytest.raises(sutura.InputError, match="coarse level 1"):
        sutura.run(scene("block_gravity.xml"), coarse=[{"block.divison": "1 1 1"}])


def test_a_large_scene_starts_from_a_coarse_level_by_default():
    large = {"block.divisions": "15 15 15"}  # 20250 tetrahedra: at the default's threshold
    by_default = sutura.run(scene("block_gravity.xml"), large)
    assert by_default.converged and by_default.coarse_levels == ["block.divisions=8 8 8"]
    assert by_default["gravity"].metrics["startedFrom"] == "/gravity/state of coarse level 1 (block.divisions=8 8 8)"
    own = sutura.run(scene("block_gravity.xml"), large, coarse=None)
    assert own["gravity"].metrics["startedFrom"] == "its initial guess"
    assert own.coarse_levels == [] and sutura.run(scene("block_gravity.xml"), large, coarse="none").coarse_levels == []
    assert sutura.run(scene("block_gravity.xml"), {"block.divisions": "10 10 10"}).coarse_levels == []
    with pytest.raises(sutura.InputError, match="'default', 'none', 'auto'"):
        sutura.run(scene("block_gravity.xml"), coarse="automatic")

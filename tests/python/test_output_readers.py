# Every file a run writes, read back by the readers researchers use: VTK (python3-vtk9) and
# meshio (python3-meshio) for the VTU files, checked against each other and against the
# stage results of the Python module; the PVD collections with VTK (and ParaView's own
# PVD reader when pvpython is installed); SVG and HTML as XML/HTML; JSON as JSON.
import html.parser
import json
import os
import pathlib
import subprocess
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest
import sutura
import vtk
from vtk.util.numpy_support import vtk_to_numpy
from conftest import scene

VTK_CELL = {"tetra": vtk.VTK_TETRA, "triangle": vtk.VTK_TRIANGLE}


def read_vtk(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    assert r.GetErrorCode() == 0, path
    return r.GetOutput()


def arrays(data):
    return {data.GetArrayName(i): vtk_to_numpy(data.GetArray(i)) for i in range(data.GetNumberOfArrays())}


def vtk_cells(grid):
    types = {grid.GetCellType(i) for i in range(grid.GetNumberOfCells())}
    assert len(types) == 1
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray())
    n = grid.GetCell(0).GetNumberOfPoints()
    return types.pop(), conn.reshape(-1, n)


@pytest.fixture(scope="module")
def module_result():
    return sutura.run(scene("reduction_symmetric.xml"))


def test_every_file_is_read(symmetric_run):
    files = sorted(p.name for p in symmetric_run.iterdir() if not p.name.startswith("."))  # not the results marker
    kinds = {pathlib.Path(f).suffix for f in files}
    assert kinds == {".vtu", ".pvd", ".svg", ".json", ".html"}, files
    for f in files:
        p = symmetric_run / f
        if f.endswith(".vtu"):
            read_vtk(p)
            meshio.read(p)
        elif f.endswith((".svg", ".pvd")):
            ET.parse(p)
        elif f.endswith(".json"):
            json.loads(p.read_text())
        elif f.endswith(".html"):
            html.parser.HTMLParser().feed(p.read_text())


def test_vtk_and_meshio_agree_on_every_vtu(symmetric_run):
    vtus = sorted(symmetric_run.glob("*.vtu"))
    assert len(vtus) == 6  # rest mesh, suture, gravity; each with its skin
    for p in vtus:
        g = read_vtk(p)
        m = meshio.read(p)
        np.testing.assert_array_equal(vtk_to_numpy(g.GetPoints().GetData()), m.points)
        assert len(m.cells) == 1
        kind, conn = vtk_cells(g)
        assert VTK_CELL[m.cells[0].type] == kind
        np.testing.assert_array_equal(conn, m.cells[0].data)
        pd, cd, fd = arrays(g.GetPointData()), arrays(g.GetCellData()), arrays(g.GetFieldData())
        assert set(pd) == set(m.point_data) and set(cd) == set(m.cell_data) and set(fd) == set(m.field_data)
        for name, values in pd.items():
            np.testing.assert_array_equal(values, m.point_data[name], err_msg=f"{p.name} {name}")
        for name, values in cd.items():
            np.testing.assert_array_equal(values, m.cell_data[name][0], err_msg=f"{p.name} {name}")
        for name, values in fd.items():
            np.testing.assert_array_equal(values.ravel(), np.asarray(m.field_data[name]).ravel())
        assert {"displacement", "position"} <= set(pd)
        assert fd["converged"][0] == 1 and fd["startsFromUnconverged"][0] == 0


def test_vtu_values_are_the_stage_results(symmetric_run, module_result):
    for stage in module_result.stages:
        m = meshio.read(symmetric_run / f"{stage.name}.vtu")
        np.testing.assert_allclose(m.points, stage.rest, rtol=0, atol=1e-12)
        np.testing.assert_allclose(m.point_data["position"], stage.positions, rtol=0, atol=1e-12)
        np.testing.assert_allclose(m.point_data["displacement"], stage.displacement, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(m.cells[0].data, stage.tetrahedra)
        np.testing.assert_allclose(m.cell_data["detF"][0], stage.detF, rtol=1e-12)
        for name, region in stage.regions.items():
            if region["kind"] == "volume":
                tag = m.cell_data["region:" + name][0]
                np.testing.assert_array_equal(np.flatnonzero(tag), region["tetrahedra"])
            else:
                tag = m.point_data["region:" + name]
                np.testing.assert_array_equal(np.flatnonzero(tag), region["nodes"])
        assert m.field_data["iterations"][0] == stage.iterations
        skin = meshio.read(symmetric_run / f"{stage.name}_skin.vtu")
        assert skin.cells[0].data.shape == stage.regions["skin"]["triangles"].shape
        assert skin.cell_data["skinStretch"][0].min() > 0
    rest = meshio.read(symmetric_run / "breast.vtu")
    np.testing.assert_allclose(rest.points, module_result["suture"].rest, rtol=0, atol=1e-12)
    assert np.all(rest.point_data["displacement"] == 0) and np.all(rest.cell_data["detF"][0] == 1)


def test_stage_and_solver_names_are_in_metrics(symmetric_run):
    metrics = json.loads((symmetric_run / "metrics.json").read_text())
    assert list(metrics["stages"]) == ["suture", "gravity"]
    assert metrics["stages"]["gravity"]["solver"] == "KinsolSolver"


@pytest.mark.parametrize("pvd,suffix", [("results.pvd", ""), ("results_skin.pvd", "_skin")])
def test_pvd_lists_rest_then_stages_in_order(symmetric_run, pvd, suffix):
    entries = ET.parse(symmetric_run / pvd).getroot().find("Collection").findall("DataSet")
    assert [e.get("file") for e in entries] == [f"breast{suffix}.vtu", f"suture{suffix}.vtu", f"gravity{suffix}.vtu"]
    assert [float(e.get("timestep")) for e in entries] == [0, 1, 2]
    assert [e.get("name") for e in entries] == ["rest (breast)", "suture", "gravity"]
    for e in entries:
        read_vtk(symmetric_run / e.get("file"))


PV_SCRIPT = """
import sys
from paraview.simple import PVDReader, UpdatePipeline
r = PVDReader(FileName=sys.argv[1])
times = list(r.TimestepValues)
counts = []
for t in times:
    UpdatePipeline(time=t, proxy=r)
    counts.append(r.GetDataInformation().GetNumberOfPoints())
print(times, counts, sorted(r.PointData.keys()))
"""


@pytest.mark.skipif(not os.environ.get("SUTURA_PVPYTHON"), reason="pvpython/pvbatch (Debian paraview) not installed")
@pytest.mark.parametrize("pvd", ["results.pvd", "results_skin.pvd"])
def test_paraview_pvd_reader_opens_the_collections(symmetric_run, pvd, tmp_path):
    script = tmp_path / "open.py"
    script.write_text(PV_SCRIPT)
    out = subprocess.run([os.environ["SUTURA_PVPYTHON"], "--force-offscreen-rendering", str(script),
                          str(symmetric_run / pvd)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    line = out.stdout.strip().splitlines()[-1]
    assert line.startswith("[0.0, 1.0, 2.0]"), line
    assert "'displacement'" in line and "'position'" in line


def test_unconverged_stage_and_its_successor_are_flagged(tmp_path, source):
    out = tmp_path / "nc"
    done = subprocess.run([os.environ.get("SUTURA_PROGRAM"), "run", str(source / "scenes" / "reduction_symmetric.xml"),
                           "--out", str(out), "--set", "suture/solver.maxIterations=2"], capture_output=True, text=True)
    assert done.returncode == 3
    for reader in (lambda p: {k: v for k, v in meshio.read(p).field_data.items()},
                   lambda p: arrays(read_vtk(p).GetFieldData())):
        suture, gravity = reader(out / "suture.vtu"), reader(out / "gravity.vtu")
        assert suture["converged"][0] == 0 and suture["startsFromUnconverged"][0] == 0
        assert gravity["startsFromUnconverged"][0] == 1
    assert "UNCONVERGED START" in (out / "gravity_frontal.svg").read_text()
    assert "starts from stage 'suture', which did not converge" in done.stderr
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["stages"]["gravity"]["startsFromUnconverged"] is True
    assert metrics["stages"]["suture"]["startsFromUnconverged"] is False
    assert "WARNING: starts from stage 'suture'" in done.stdout  # the summary
    assert "volume[mL]" in done.stdout

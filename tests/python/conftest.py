# Shared set-up of the Python tests: where the program, the sources and the module are.
# ctest passes them (tests/python.cmake); by hand:
#   PYTHONPATH=build/python SUTURA_PROGRAM=build/bin/sutura /usr/bin/python3 -m pytest tests/python
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("SUTURA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
PROGRAM = os.environ.get("SUTURA_PROGRAM", str(SOURCE / "build" / "bin" / "sutura"))


def scene(name):
    return str(SOURCE / "scenes" / name)


@pytest.fixture(scope="session")
def source():
    return SOURCE


@pytest.fixture(scope="session")
def symmetric_run(tmp_path_factory):
    """The symmetric reduction scene run once by the program: its results folder."""
    out = tmp_path_factory.mktemp("cli") / "reduction_symmetric"
    subprocess.run([PROGRAM, "run", scene("reduction_symmetric.xml"), "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return out

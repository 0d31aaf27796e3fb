"""The worked examples of docs/python.md (python/examples/) run as written,
from the repository, and print what the page says they print; the figure
script writes both SVG figures. Not run under the ASan library
(tests/test_python.sh: matplotlib's and joblib's own C code is not what
that run checks)."""

import ast
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import svcvv
from conftest import REPO


def example(name, *args):
    env = dict(os.environ, PYTHONPATH=os.path.join(REPO, "python"))
    p = subprocess.run([sys.executable, os.path.join(REPO, "python", "examples", name)]
                       + [str(a) for a in args], cwd=REPO, env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
    assert p.returncode == 0, "%s: exit %d: %s" % (name, p.returncode, p.stderr)
    return p.stdout


def test_vertical_test_example():
    out = example("vertical_test.py")
    rows = re.findall(r"^(fixed|double) +(\d+) s .*diff ([-+0-9.e]+) pp$", out, re.M)
    assert len(rows) == 8, out
    for engine, _, diff in rows:
        assert abs(float(diff)) <= (0.05 if engine == "fixed" else 1e-3)


def test_fusion_ride_example():
    out = example("fusion_ride.py")
    assert "read 6000 rows" in out and "6011 steps" in out, out
    assert re.search(r"theta_g 3\d\.\d \.\. 15\d\.\d deg", out), out


def test_cf_gain_sweep_example():
    out = example("cf_gain_sweep.py")
    lines = [ln for ln in out.splitlines() if ln.startswith("cf_gain ")]
    assert len(lines) == 5, out
    src = open(os.path.join(REPO, "python", "examples", "cf_gain_sweep.py")).read()
    doc = ast.parse(src).body[0]  # the docstring
    code = [ln for ln in src.splitlines()[doc.end_lineno:] if ln.strip()]
    assert len(code) == 5, code  # "in five lines"


def test_many_rides_example(ride):
    csv, y4m = ride
    out = example("many_rides.py", "%s:%s" % (csv, y4m), csv)
    got = re.findall(r": MSI SVC ([0-9.]+) %, SVC-VV ([0-9.na]+) %", out)
    assert len(got) == 2, out
    frames, times = svcvv.read_y4m(y4m)
    ref = svcvv.run(*svcvv.read_imu(csv), frames=frames, frame_times=times)
    assert float(got[0][0]) == round(ref["msi_svc"][-1], 4)
    assert float(got[0][1]) == round(ref["msi_svcvv"][-1], 4)
    assert got[1][1] == "nan"  # no camera: the SVC-VV is not available


def test_figures_example(tmp_path):
    example("figures.py", tmp_path)
    for name in ("python_vertical.svg", "python_fusion.svg"):
        root = ET.parse(str(tmp_path / name)).getroot()
        assert root.tag.endswith("svg")
        assert len(root.findall(".//{http://www.w3.org/2000/svg}path")) > 20

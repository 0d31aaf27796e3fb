"""The visual-vertical predictor alone: svcvv.VVP over a video gives the
theta_vv the model run holds (its output column), vvp() and VVP agree, row
strides and copies give the same result, and the angle convention holds
(docs/interfaces.md section 1: vertical edges 90 deg; a mirrored picture
180 - theta)."""

import os

import numpy as np
import pytest

import svcvv
from conftest import REPO


def camera_image():
    """tests/data/camera_320x240.pgm (a binary PGM) as a uint8 array."""
    with open(os.path.join(REPO, "tests", "data", "camera_320x240.pgm"), "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:  # P5, width, height, maxval; '#' comments
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    assert fields[0] == b"P5" and fields[3] == b"255"
    w, h = int(fields[1]), int(fields[2])
    return np.frombuffer(data[pos + 1:pos + 1 + w * h], np.uint8).reshape(h, w)


@pytest.mark.parametrize("engine", ["fixed", "double"])
def test_vvp_sequence_is_the_runs_theta_vv(engine, ride):
    csv, y4m = ride
    imu = svcvv.read_imu(csv)
    frames, times = svcvv.read_y4m(y4m)
    out = svcvv.run(*imu, frames=frames, frame_times=times, engine=engine)
    with svcvv.VVP(engine=engine) as p:
        v = p.frames(frames)
    assert v["theta"].shape == (900,) and v["bins"].shape == (900, 3)
    # row i holds the newest frame at or before it (on the 1 us clock)
    us = np.round(times * 1e6).astype(np.int64)
    k = np.searchsorted(us, np.round(out["t"] * 1e6).astype(np.int64), side="right") - 1
    assert k.min() == 0 and k.max() == 899
    assert np.array_equal(out["theta_vv"], v["theta"][k])
    assert np.ptp(v["theta"]) > 1 and np.allclose(v["weights"].sum(axis=1), 1.0)
    assert not v["no_edges"].any()  # the rendered room always has edges


def test_vvp_single_and_sequence():
    img = camera_image()
    one = svcvv.vvp(img)
    with svcvv.VVP(decimate=2) as p:
        first = p.frame(img)
        second = p(img)
    assert one["theta"] == first["theta"] and one["theta_raw"] == first["theta_raw"]
    assert np.array_equal(one["bins"], first["bins"])
    # the same picture again: the raw angle repeats, the smoothed one moves toward it
    assert second["theta_raw"] == first["theta_raw"]
    fixed, double = svcvv.vvp(img), svcvv.vvp(img, engine="double")
    print("  camera_320x240: theta_raw fixed %.4f, double %.4f deg" % (fixed["theta_raw"],
                                                                     double["theta_raw"]))
    assert abs(fixed["theta_raw"] - double["theta_raw"]) < 0.5


def test_vvp_strides_and_copies():
    img = camera_image()
    view = img[20:200, 30:290]  # rows of stride 320 > width 260: passed as they are
    assert view.strides[0] == 320 and not view.flags.c_contiguous
    a, b = svcvv.vvp(view), svcvv.vvp(view.copy())
    assert a["theta_raw"] == b["theta_raw"] and np.array_equal(a["weights"], b["weights"])
    every2 = img[:, ::2]  # pixel step 2: copied first
    c, d = svcvv.vvp(every2), svcvv.vvp(np.ascontiguousarray(every2))
    assert c["theta_raw"] == d["theta_raw"]
    flipped = img[::-1]  # negative row stride: copied first
    e, f = svcvv.vvp(flipped), svcvv.vvp(flipped.copy())
    assert e["theta_raw"] == f["theta_raw"]


def test_vvp_angle_convention():
    y, x = np.mgrid[0:120, 0:160]
    stripes = np.where((x // 10) % 2 == 0, 220, 30).astype(np.uint8)  # vertical edges
    for engine in ("fixed", "double"):
        r = svcvv.vvp(stripes, engine=engine)
        assert r["theta_raw"] == 90.0 and not r["no_edges"], (engine, r)
    flat = np.full((120, 160), 128, np.uint8)
    assert svcvv.vvp(flat)["no_edges"]
    # edges leaning one way; the mirrored picture leans the other way
    lean = np.where(((x + 0.25 * y) // 12) % 2 == 0, 210, 40).astype(np.uint8)
    a, b = svcvv.vvp(lean, engine="double"), svcvv.vvp(lean[:, ::-1], engine="double")
    print("  leaning stripes: theta_raw %.3f, mirrored %.3f deg" % (a["theta_raw"], b["theta_raw"]))
    assert abs(a["theta_raw"] - 90.0) > 5
    assert abs(a["theta_raw"] + b["theta_raw"] - 180.0) < 1.0


def test_vvp_kernel_and_bins_options():
    """vvp_kernel and vvp_bins reach the library: with the double engine each
    changes the estimate a little on a camera picture, and the fixed engine
    gives the same top-3 bins and theta_raw within the parity bar of
    tests/test_vvp_parity.c (0.5 deg) under each."""
    img = camera_image()
    base = svcvv.vvp(img, engine="double")
    for opt in (dict(vvp_kernel="scharr"), dict(vvp_bins="floor"),
                dict(vvp_kernel="scharr", vvp_bins="floor")):
        r = svcvv.vvp(img, engine="double", **opt)
        print("  %s: theta_raw %.4f deg (sobel, round: %.4f)" % (opt, r["theta_raw"],
                                                                base["theta_raw"]))
        assert r["theta_raw"] != base["theta_raw"] and abs(r["theta_raw"] - base["theta_raw"]) < 3
        q = svcvv.vvp(img, engine="fixed", **opt)
        assert list(q["bins"]) == list(r["bins"]), (opt, q["bins"], r["bins"])
        assert abs(q["theta_raw"] - r["theta_raw"]) < 0.5, (opt, q["theta_raw"], r["theta_raw"])

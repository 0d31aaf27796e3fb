"""The binding gives msisim's outputs (issue 14, "What must hold"): for the
same input, every column of svcvv.run() equals `msisim --out FILE
--out-format exact`: bit for bit with the fixed engine (NaN where msisim's
field is empty), within 1e-12 with the double engine. On the 60 s x-io
Fusion recording (read with svcvv.read_imu and the options msisim gets), the
EuRoC sample, and a ridegen ride with its head-camera video (read_y4m);
vvp_method="vp3d" with its three columns more against msisim --vvp-method
vp3d (batch, intrinsics, streaming Model.feed and Model.step)."""

import numpy as np
import pytest

import svcvv
from conftest import EUROC, FUSION, FUSION_OPTS, compare, fusion_msisim_args, msisim


def _cli(opts):
    """run() keyword options -> msisim arguments (the same names)."""
    a = []
    for k, v in opts.items():
        a += ["--" + k.replace("_", "-"), str(v)]
    return a


# (id, read_imu arguments, msisim import arguments, options for both)
FUSION_CASES = [
    ("xio-fixed", dict(format="xio"), ["--imu-format", "xio"], {}),
    ("xio-upright-fixed", dict(format="xio"), ["--imu-format", "xio"],
     dict(no_camera_vv="upright")),
    ("xio-upright-double", dict(format="xio"), ["--imu-format", "xio"],
     dict(no_camera_vv="upright", engine="double")),
    ("columns-resample-off-fixed", FUSION_OPTS, fusion_msisim_args(),
     dict(no_camera_vv="upright", resample="off")),
    ("columns-resample-off-double", FUSION_OPTS, fusion_msisim_args(),
     dict(no_camera_vv="upright", resample="off", engine="double")),
    ("model-options-fixed", dict(format="xio"), ["--imu-format", "xio"],
     dict(no_camera_vv="upright", hill_n=1, cf_gain=0.02, vv_scale="projected")),
    ("gyro-only-double", dict(format="xio"), ["--imu-format", "xio"],
     dict(no_camera_vv="upright", gravity="gyro-only", hill_n=3, engine="double")),
]


@pytest.mark.parametrize("case", FUSION_CASES, ids=[c[0] for c in FUSION_CASES])
def test_fusion(case, tmp_path):
    _, read_args, cli_args, opts = case
    imu = svcvv.read_imu(FUSION, **read_args)
    assert imu.t.shape == (6000,) and imu.acc.shape == (6000, 3)
    out = svcvv.run(*imu, **opts)
    ref = msisim(tmp_path, "--imu", FUSION, *cli_args, *_cli(opts))
    engine = opts.get("engine", "fixed")
    d = compare(out, ref, engine)
    print("fusion %s: %d rows, max |python - msisim| %g" % (case[0], len(out["t"]), d))
    # not a trivial agreement: the hand turns move theta_g by tens of degrees
    assert np.ptp(out["theta_g"]) > 30
    if opts.get("no_camera_vv") == "upright":
        assert np.all(np.isfinite(out["msi_svcvv"]))
    else:  # no camera: the SVC-VV is not available on any step
        assert np.all(np.isnan(out["msi_svcvv"]))


def test_fusion_preset_equals_columns():
    a = svcvv.read_imu(FUSION, format="xio")
    b = svcvv.read_imu(FUSION, **FUSION_OPTS)
    for x, y in zip(a, b):
        assert np.array_equal(x, y)
    # the raw file's first row: az = 0.9970807 g is the head's +y
    assert a.acc[0, 1] == 0.9970807 * 9.80665
    assert a.t[0] == 0.0 and a.t[1] == 0.010078907


@pytest.mark.parametrize("engine", ["fixed", "double"])
def test_euroc(engine, tmp_path):
    imu = svcvv.read_imu(EUROC, format="euroc")
    assert imu.t[0] == 0.0  # ns times: seconds since the first row
    out = svcvv.run(*imu, engine=engine, no_camera_vv="upright")
    # the library's rows keep the stream's time (from the first row); msisim
    # writes the recording's own clock unless told --log-time zero
    ref = msisim(tmp_path, "--imu", EUROC, "--imu-format", "euroc", "--engine", engine,
                 "--no-camera-vv", "upright", "--log-time", "zero")
    compare(out, ref, engine)


RIDE_CASES = [
    ("fixed", {}),
    ("double", dict(engine="double")),
    ("fixed-decimate1-reflect", dict(decimate=1, vvp_border="reflect101")),
    ("double-decimate3", dict(engine="double", decimate=3, cf_gain=0.05)),
    ("fixed-scharr-floor", dict(vvp_kernel="scharr", vvp_bins="floor")),
    ("double-scharr-floor", dict(engine="double", vvp_kernel="scharr", vvp_bins="floor")),
    ("fixed-k-vc-k-vvc", dict(k_vc=1.5, k_vvc=3.5)),
    ("double-k-vc-k-vvc", dict(engine="double", k_vc=4.0, k_vvc=0.75)),
]


@pytest.mark.parametrize("case", RIDE_CASES, ids=[c[0] for c in RIDE_CASES])
def test_ride_with_video(case, ride, tmp_path):
    csv, y4m = ride
    _, opts = case
    imu = svcvv.read_imu(csv)
    frames, times = svcvv.read_y4m(y4m)
    assert frames.shape == (900, 64, 160) and times[30] == 1.0
    out = svcvv.run(*imu, frames=frames, frame_times=times, **opts)
    ref = msisim(tmp_path, "--imu", csv, "--video", y4m, *_cli(opts))
    d = compare(out, ref, opts.get("engine", "fixed"))
    print("ride %s: %d rows, max |python - msisim| %g" % (case[0], len(out["t"]), d))
    # the camera is used: theta_vv moves and the SVC-VV is available
    assert np.ptp(out["theta_vv"]) > 1
    assert np.isfinite(out["msi_svcvv"][-1])


VP3D_CASES = [
    ("vp3d", dict(vvp_method="vp3d")),
    ("vp3d-intrinsics", dict(vvp_method="vp3d", camera_intrinsics=(300.5, 310.25, 161, 118.75))),
    ("vp3d-model-options", dict(vvp_method="vp3d", hill_n=1, cf_gain=0.05)),
    ("vp3d-decimate", dict(vvp_method="vp3d", vp3d_decimate=2)),
    ("paper", dict(vvp_method="paper")),
]


def _cli_vp3d(opts):
    a = []
    for k, v in opts.items():
        if k == "camera_intrinsics":
            v = ",".join(repr(float(x)) for x in v)
        a += ["--" + k.replace("_", "-"), str(v)]
    return a


@pytest.mark.parametrize("case", VP3D_CASES, ids=[c[0] for c in VP3D_CASES])
def test_ride_vp3d(case, ride_vp3d, tmp_path):
    csv, y4m = ride_vp3d
    _, opts = case
    imu = svcvv.read_imu(csv)
    frames, times = svcvv.read_y4m(y4m)
    out = svcvv.run(*imu, frames=frames, frame_times=times, **opts)
    ref = msisim(tmp_path, "--imu", csv, "--video", y4m, *_cli_vp3d(opts))
    d = compare(out, ref, "fixed")
    print("ride %s: %d rows, max |python - msisim| %g" % (case[0], len(out["t"]), d))
    if opts["vvp_method"] == "paper":  # the 14 columns only, as before
        assert tuple(out) == svcvv.columns() and "theta_vv_pitch" not in ref
        return
    assert tuple(out) == svcvv.columns() + svcvv.vp3d_columns()
    # vp3d estimates: a confidence and a pitch on most rows
    assert np.mean((out["vv_conf"] > 0.1) & (out["theta_vv_pitch"] != 0)) > 0.5
    assert np.all((out["vv_conf"] >= 0) & (out["vv_conf"] <= 1))
    assert np.isfinite(out["msi_svcvv"][-1])


def test_ride_vp3d_streaming(ride_vp3d, tmp_path):
    csv, y4m = ride_vp3d
    imu = svcvv.read_imu(csv)
    frames, times = svcvv.read_y4m(y4m)
    ref = msisim(tmp_path, "--imu", csv, "--video", y4m, "--vvp-method", "vp3d",
                 "--resample", "off")
    with svcvv.Model(vvp_method="vp3d") as m:
        out = m.feed(*imu, frames=frames, frame_times=times)
    compare(out, ref, "fixed")
    # step() by step() gives Rows with the same fields and values
    with svcvv.Model(vvp_method="vp3d") as m:
        k = 0
        for i in range(400):
            while k < len(times) and times[k] <= imu.t[i] + 2e-6:
                m.frame(times[k], frames[k])
                k += 1
            row = m.step(imu.t[i], imu.acc[i], imu.gyro[i])
            assert row._fields == svcvv.columns() + svcvv.vp3d_columns()
            for name in ("theta_vv_pitch", "theta_g_pitch", "vv_conf", "msi_svc"):
                assert np.float64(getattr(row, name)).view(np.uint64) == \
                    np.float64(out[name][i]).view(np.uint64), (i, name)
    assert np.any(out["vv_conf"][:400] > 0)


@pytest.mark.parametrize("intr", [None, (300.5, 310.25, 161, 118.75)], ids=["default", "intrinsics"])
def test_vp3d_vvp_is_the_runs(intr, ride_vp3d):
    """VVP(vvp_method="vp3d") over the ride's frames gives, at every frame
    with an estimate, the theta_vv, theta_vv_pitch and vv_conf the model run
    holds from the first step at or after that frame (the same bits)."""
    csv, y4m = ride_vp3d
    imu = svcvv.read_imu(csv)
    frames, times = svcvv.read_y4m(y4m)
    opts = dict(vvp_method="vp3d")
    if intr is not None:
        opts["camera_intrinsics"] = intr
    out = svcvv.run(*imu, frames=frames, frame_times=times, **opts)
    with svcvv.VVP(**opts) as p:
        v = p.frames(frames)
    assert v["u"].shape == (len(times), 3) and np.allclose(np.linalg.norm(v["u"], axis=1), 1, atol=1e-6)
    k = np.searchsorted(out["t"], times - 1e-6)
    est = ~v["no_est"] & (k < len(out["t"]))
    assert est.sum() > len(times) // 2
    for name, col in (("theta", "theta_vv"), ("pitch", "theta_vv_pitch"), ("conf", "vv_conf")):
        a = v[name][est]
        b = out[col][k[est]]
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), name
    one = svcvv.vvp(frames[0], **opts)
    assert one["theta_raw"] == v["theta_raw"][0] and one["edges"] == v["edges"][0]
    with pytest.raises(svcvv.SvcvvError, match="engine fixed"):
        svcvv.vvp(frames[0], vvp_method="vp3d", engine="double")


def test_vp3d_refusals(ride_vp3d):
    csv, y4m = ride_vp3d
    imu = svcvv.read_imu(csv)
    frames, times = svcvv.read_y4m(y4m)
    for opts, msg in ((dict(engine="double"), "needs engine fixed"),
                      (dict(vv_scale="projected"), "vv_scale does not apply")):
        with pytest.raises(svcvv.SvcvvError, match=msg):
            svcvv.run(*imu, frames=frames[:5], frame_times=times[:5], vvp_method="vp3d", **opts)
    with pytest.raises(svcvv.SvcvvError, match="feeds vvp_method vp3d"):
        svcvv.run(*imu, frames=frames[:5], frame_times=times[:5], camera_intrinsics=(300, 300, 160, 120))
    with pytest.raises(svcvv.SvcvvError, match="is not fx,fy,cx,cy"):
        svcvv.run(*imu, vvp_method="vp3d", camera_intrinsics=(0, 1, 2, 3))
    with pytest.raises(svcvv.SvcvvError, match="give frames"):
        svcvv.run(*imu, vvp_method="vp3d", theta_vv=[90.0], theta_vv_t=[0.0])


def test_dataframe():
    import pandas  # python3-pandas: a test dependency (make deps)
    imu = svcvv.read_imu(FUSION, format="xio")
    df = svcvv.run(*imu, no_camera_vv="upright", dataframe=True)
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == list(svcvv.columns())
    d = svcvv.run(*imu, no_camera_vv="upright")
    for c in svcvv.columns():
        assert np.array_equal(df[c].to_numpy(), d[c])
    assert df["flags"].dtype == np.int64

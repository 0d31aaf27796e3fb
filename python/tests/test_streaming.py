"""The streaming Model: on a recording already on the 10 ms grid (a ridegen
ride, 100 Hz), Model.feed() of the whole ride with its camera frames equals
the batch run with resample="off", bit for bit in both engines; step() one
sample at a time and feed() in pieces give the same rows (state carried
over); theta_vv() instead of frames likewise."""

import numpy as np
import pytest

import svcvv
from conftest import compare


@pytest.fixture(scope="module")
def data(ride):
    csv, y4m = ride
    imu = svcvv.read_imu(csv)
    frames, times = svcvv.read_y4m(y4m)
    return imu, frames, times


def _same(a, b):
    compare(a, b, "fixed")  # every column bit for bit, NaN where the other is


@pytest.mark.parametrize("engine", ["fixed", "double"])
def test_feed_equals_batch(engine, data):
    imu, frames, times = data
    batch = svcvv.run(*imu, frames=frames, frame_times=times, resample="off", engine=engine)
    with svcvv.Model(engine=engine) as m:
        live = m.feed(*imu, frames=frames, frame_times=times)
    assert len(live["t"]) == len(imu.t) == len(batch["t"])
    compare(live, batch, "fixed")  # bit for bit, in both engines
    assert np.isfinite(live["msi_svcvv"][-1]) and np.ptp(live["theta_vv"]) > 1


def test_pieces_and_steps(data):
    imu, frames, times = data
    t, f, w = imu
    whole = svcvv.run(t, f, w, frames=frames, frame_times=times, resample="off")
    with svcvv.Model() as m:
        parts = []
        for a, b in ((0, 1000), (1000, 1001), (1001, len(t))):
            sel = (times > (t[a - 1] if a else -1.0)) & (times <= t[b - 1])
            parts.append(m.feed(t[a:b], f[a:b], w[a:b], frames=frames[sel],
                                frame_times=times[sel]))
    joined = {c: np.concatenate([p[c] for p in parts]) for c in svcvv.columns()}
    _same(joined, whole)
    # one step at a time, frames given just before the step they precede
    with svcvv.Model() as m:
        k = 0
        for i in range(300):
            while k < len(times) and times[k] <= t[i] + 2e-6:  # held by the library until due
                m.frame(times[k], frames[k])
                k += 1
            row = m.step(t[i], f[i], w[i])
            for j, c in enumerate(svcvv.columns()):
                v = getattr(row, c)
                ref = whole[c][i]
                assert (np.isnan(v) and np.isnan(ref)) or v == ref, (i, c, v, ref)
            assert row._asdict()["t"] == whole["t"][i]


def test_theta_vv_stream_equals_batch(data):
    imu, _, _ = data
    t = imu.t
    # a visual vertical measured elsewhere: 10 Hz, rolling +-8 deg
    tv = np.arange(0.0, t[-1], 0.1)
    th = 90.0 + 8.0 * np.sin(2 * np.pi * tv / 7.0)
    batch = svcvv.run(*imu, theta_vv=th, theta_vv_t=tv, resample="off")
    with svcvv.Model() as m:
        live = m.feed(*imu, theta_vv=th, theta_vv_t=tv)
    _same(live, batch)
    with svcvv.Model() as m:  # theta_vv() per value, before its step
        k = 0
        rows = []
        for i in range(len(t)):
            while k < len(tv) and tv[k] <= t[i] + 2e-6:
                m.theta_vv(tv[k], th[k])
                k += 1
            rows.append(m.step(t[i], imu.acc[i], imu.gyro[i]))
    for j, c in enumerate(svcvv.columns()):
        col = np.array([r[j] for r in rows], dtype=np.float64)
        assert np.array_equal(col, batch[c], equal_nan=True), c
    # the held value shows in theta_vv: at 5 s the sample of 5.0 s or just before
    i = int(np.flatnonzero(t >= 5.0)[0])
    k = int(np.flatnonzero(tv <= t[i])[-1])
    assert abs(batch["theta_vv"][i] - th[k]) < 0.01


def test_closed_model_raises():
    m = svcvv.Model()
    m.step(0.0, [0, 9.81, 0], [0, 0, 0])
    m.close()
    m.close()  # twice is harmless
    with pytest.raises(ValueError, match="closed"):
        m.step(0.01, [0, 9.81, 0], [0, 0, 0])


def test_runs_in_threads(data):
    """Runs are independent (svcvv.h: one thread per run; ctypes releases the
    GIL during each call): four runs on two threads give the serial bits."""
    from concurrent.futures import ThreadPoolExecutor
    imu, frames, times = data
    opts = [dict(), dict(engine="double"), dict(cf_gain=0.03), dict(decimate=1)]

    def one(o):
        return svcvv.run(*imu, frames=frames, frame_times=times, **o)

    serial = [one(o) for o in opts]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(one, opts))
    for a, b in zip(threaded, serial):
        compare(a, b, "fixed")
    assert not np.array_equal(serial[0]["msi_svcvv"], serial[2]["msi_svcvv"])


def test_camera_starting_later(data):
    """Frames from 0.5 s on: the batch run knows it has a camera; a stream
    must be told (camera="on"), else the first late frame is refused."""
    imu, frames, times = data
    late = times >= 0.5
    batch = svcvv.run(*imu, frames=frames[late], frame_times=times[late], resample="off")
    assert np.isnan(batch["msi_svcvv"][:50]).all() and np.isfinite(batch["msi_svcvv"][60])
    with svcvv.Model() as m:
        with pytest.raises(ValueError, match="camera on"):
            m.feed(*imu, frames=frames[late], frame_times=times[late])
    with svcvv.Model(camera="on") as m:
        live = m.feed(*imu, frames=frames[late], frame_times=times[late])
    compare(live, batch, "fixed")

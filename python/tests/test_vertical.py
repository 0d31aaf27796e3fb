"""The lab's published In1 numbers through the binding (issue 2): the
vertical test, samples t_k = 0.01 k, f = (0, 9.81 + 9.81 sqrt(2) 0.234
sin(2 pi 0.2 t_k), 0), w = 0, gyro-only gravity, n = 2, MSI of the SVC. The
figures are the lab's (../shared/INTERFACES.md; tests/test_in1.c, which
checks the C engines, and docs/model.md "Lab's published In1 numbers"); the
tolerances are issue 2's: 0.05 percentage points in fixed point, 1e-3 in
double. The MSI after step k is stamped t_k + 0.01 by In1, which is the row
msisim and svcvv stamp t_{k+1} (tests/test_resample.sh reads it at
"600.000000")."""

import numpy as np
import pytest

import svcvv

IN1 = {60.0: 0.213036, 600.0: 14.333333, 1800.0: 50.562003, 7200.0: 70.989271}
TOL = {"fixed": 0.05, "double": 1e-3}


def vertical(seconds):
    k = np.arange(int(round(seconds * 100)) + 1)
    t = 0.01 * k
    f = np.zeros((k.size, 3))
    f[:, 1] = 9.81 + 9.81 * np.sqrt(2.0) * 0.234 * np.sin(2.0 * np.pi * 0.2 * t)
    return t, f, np.zeros((k.size, 3))


@pytest.mark.parametrize("engine", ["fixed", "double"])
def test_in1_batch(engine):
    t, f, w = vertical(7200.0)
    out = svcvv.run(t, f, w, engine=engine, gravity="gyro-only", hill_n=2, resample="off")
    assert len(out["t"]) == len(t)
    for at, want in IN1.items():
        i = int(np.flatnonzero(np.abs(out["t"] - at) < 1e-9)[0])
        got = out["msi_svc"][i]
        print("  %s MSI_SVC at %6.0f s: %10.6f %% (In1 %10.6f, diff %+.2e)"
              % (engine, at, got, want, got - want))
        assert abs(got - want) <= TOL[engine], (at, got, want)
    # a still theta_g: the vertical test never tilts the head
    assert np.max(np.abs(out["theta_g"] - 90.0)) < 1e-6


def test_in1_streaming():
    """The same through Model.feed, for the first 600 s, in two pieces."""
    t, f, w = vertical(600.0)
    with svcvv.Model(gravity="gyro-only") as m:
        a = m.feed(t[:30000], f[:30000], w[:30000])
        b = m.feed(t[30000:], f[30000:], w[30000:])
    msi = np.concatenate([a["msi_svc"], b["msi_svc"]])
    assert abs(msi[60000] - IN1[600.0]) <= TOL["fixed"]
    assert abs(msi[6000] - IN1[60.0]) <= TOL["fixed"]

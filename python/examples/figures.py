"""The figures of docs/python.md, made with svcvv and matplotlib
(Debian: python3-matplotlib):

    PYTHONPATH=python python3 python/examples/figures.py [OUT_DIR]

writes OUT_DIR/python_vertical.svg (the lab's vertical test, both engines,
against the In1 figures) and OUT_DIR/python_fusion.svg (the x-io Fusion
recording: theta_g and both models' MSI); OUT_DIR defaults to docs/img.
Run from the repository (make lib first)."""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import svcvv  # noqa: E402

OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join("docs", "img")
matplotlib.rcParams["svg.hashsalt"] = "svcvv"  # the same bytes on every run
matplotlib.rcParams["font.size"] = 9


def save(fig, name):
    path = os.path.join(OUT, name)
    fig.savefig(path, format="svg", metadata={"Date": None}, bbox_inches="tight")
    print("wrote", path)


# the lab's vertical test: 7200 s, 0.2 Hz, 0.234 g RMS along the head's y axis
t = np.arange(720001) * 0.01
f = np.zeros((t.size, 3))
f[:, 1] = 9.81 + 9.81 * np.sqrt(2) * 0.234 * np.sin(2 * np.pi * 0.2 * t)
w = np.zeros((t.size, 3))
in1 = {60: 0.213036, 600: 14.333333, 1800: 50.562003, 7200: 70.989271}
fig, ax = plt.subplots(figsize=(6.4, 3.0))
for engine, style in (("double", "-"), ("fixed", "--")):
    out = svcvv.run(t, f, w, engine=engine, gravity="gyro-only", resample="off")
    ax.plot(out["t"][::100] / 60, out["msi_svc"][::100], style, lw=1.2,
            label="svcvv.run, engine=%r" % engine)
ax.plot(np.array(list(in1)) / 60, list(in1.values()), "o", mfc="none", color="k",
        label="the lab's In1 figures")
ax.set_xlabel("time (min)")
ax.set_ylabel("MSI of the SVC (%)")
ax.set_title("Vertical test: 0.2 Hz, 0.234 g RMS, gyro-only gravity, n = 2")
ax.grid(alpha=0.3)
ax.legend(loc="lower right")
save(fig, "python_vertical.svg")

# a recorded ride: the x-io Fusion sample, no camera (SVC-VV against an upright room)
imu = svcvv.read_imu(os.path.join("tests", "data", "fusion_sensor_data_slice.csv"), format="xio")
out = svcvv.run(*imu, no_camera_vv="upright")
fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 4.2), sharex=True)
a1.plot(out["t"], out["theta_g"], lw=1.0, label="theta_g (gravity estimate)")
a1.plot(out["t"], out["theta_vv"], lw=1.0, ls="--", label="theta_vv (upright room)")
a1.set_ylabel("angle (deg, 90 upright)")
a1.legend(loc="lower left")
a1.grid(alpha=0.3)
a2.plot(out["t"], out["msi_svc"], lw=1.2, label="SVC")
a2.plot(out["t"], out["msi_svcvv"], lw=1.2, label="SVC-VV")
a2.set_xlabel("time (s)")
a2.set_ylabel("MSI (%)")
a2.legend(loc="upper left")
a2.grid(alpha=0.3)
a1.set_title("x-io Fusion recording (read_imu format='xio'), fixed engine")
save(fig, "python_fusion.svg")

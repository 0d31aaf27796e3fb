"""The lab's vertical test through svcvv (docs/python.md, "The lab's vertical
test"): a head held upright, moved up and down at 0.2 Hz with 0.234 g RMS,
7200 s; gyro-only gravity, n = 2, the SVC's MSI against the lab's published
In1 figures. Run from the repository: python3 python/examples/vertical_test.py"""
import numpy as np
import svcvv

t = np.arange(720001) * 0.01                          # s, 100 Hz, 0 .. 7200 s
f = np.zeros((t.size, 3))                             # specific force, m/s^2, head frame
f[:, 1] = 9.81 + 9.81 * np.sqrt(2) * 0.234 * np.sin(2 * np.pi * 0.2 * t)   # +y is up
w = np.zeros((t.size, 3))                             # rad/s: no rotation
in1 = {60: 0.213036, 600: 14.333333, 1800: 50.562003, 7200: 70.989271}    # %, the lab's
for engine in ("fixed", "double"):
    out = svcvv.run(t, f, w, engine=engine, gravity="gyro-only", hill_n=2, resample="off")
    for s, want in in1.items():
        got = out["msi_svc"][s * 100]                 # the row stamped s seconds
        print("%-6s %5d s  MSI_SVC %10.6f %%  In1 %10.6f %%  diff %+.1e pp"
              % (engine, s, got, want, got - want))

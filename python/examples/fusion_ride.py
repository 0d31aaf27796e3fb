"""A recorded ride (docs/python.md, "A recorded ride"): the x-io Fusion
sample (60 s, still, then turned by hand) read with msisim's xio preset, run
without a camera (the SVC-VV against an upright room, as the paper's offline
runs) and summarised; also as a pandas DataFrame.
Run from the repository: python3 python/examples/fusion_ride.py"""
import numpy as np
import svcvv

imu = svcvv.read_imu("tests/data/fusion_sensor_data_slice.csv", format="xio")
print("read %d rows, %.2f .. %.2f s, first f = %s m/s^2"
      % (len(imu.t), imu.t[0], imu.t[-1], np.round(imu.acc[0], 3)))
out = svcvv.run(*imu, no_camera_vv="upright")        # rows on the 10 ms grid
print("%d steps; theta_g %.1f .. %.1f deg; MSI at %.2f s: SVC %.5f %%, SVC-VV %.5f %%"
      % (len(out["t"]), out["theta_g"].min(), out["theta_g"].max(), out["t"][-1],
         out["msi_svc"][-1], out["msi_svcvv"][-1]))
held = np.count_nonzero(out["imu_flags"] & 2)         # bit 1: sample held across a gap
print("imu_flags: %d interpolated across a gap, %d held" %
      (np.count_nonzero(out["imu_flags"] & 1), held))
try:
    df = svcvv.run(*imu, no_camera_vv="upright", dataframe=True)
    print(df[["t", "theta_g", "msi_svc", "msi_svcvv"]].describe().loc[["min", "max"]])
except ImportError as e:                              # pandas is optional
    print(e)

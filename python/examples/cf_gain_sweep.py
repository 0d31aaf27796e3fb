"""A cf_gain sweep over a ride in five lines (docs/python.md, "A parameter
sweep"). Run from the repository: python3 python/examples/cf_gain_sweep.py"""
import svcvv
imu = svcvv.read_imu("tests/data/fusion_sensor_data_slice.csv", format="xio")
for g in (0.002, 0.005, 0.01, 0.02, 0.05):
    out = svcvv.run(*imu, cf_gain=g, no_camera_vv="upright")
    print(f"cf_gain {g:.3f}: theta_g max {out['theta_g'].max():.1f} deg, peak MSI SVC {out['msi_svc'].max():.5f} %, SVC-VV {out['msi_svcvv'].max():.5f} %")

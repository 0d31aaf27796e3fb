# Azure Kinect DK colour camera, 1280 x 720, of pyk4a's tests/assets/recording.mkv,
# written by host_sim/scripts/k4a_slice.py from the device's factory calibration
# (calibration.json, beside this file): intrinsics of the 4096 x 3072 sensor scaled
# by 0.3125 and cropped by 384 rows top and bottom (the 16:9 mode); k1, k2 a least-squares
# fit of the rational Brown-Conrady radial factor over the frame (largest error
# 1.7 px), p1, p2 as calibrated. T_cam_imu: colour camera <- accelerometer,
# R_color R_accel^T from the calibration's Rt (depth camera -> sensor); translation
# not used (0).
cam0:
  T_cam_imu:
  - [0.002511, -0.999995, -0.001740, 0.0]
  - [0.022419, -0.001683, 0.999747, 0.0]
  - [-0.999746, -0.002549, 0.022415, 0.0]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  distortion_model: radtan
  distortion_coeffs: [0.095457, -0.049948, -0.0001618, -0.0001294]
  intrinsics: [611.795, 611.927, 639.804, 366.353]
  resolution: [1280, 720]

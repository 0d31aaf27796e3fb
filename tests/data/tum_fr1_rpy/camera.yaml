%YAML:1.0
# TUM RGB-D "Freiburg 1" Kinect colour camera (rgbd_dataset_freiburg1_*),
# 640 x 480: the intrinsics and the OpenCV (plumb bob) distortion k1, k2, p1,
# p2, k3 that the TUM RGB-D benchmark publishes for the fr1 RGB camera (the
# frames are not rectified), as an OpenCV calibration YAML for msisim
# --camera. No camera-IMU rotation here: it is given with --cam-imu
# (docs/results.md, "Visual vertical on real recordings").
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 517.306408, 0., 318.643040, 0., 516.469215, 255.313989, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0.262383, -0.953104, -0.005358, 0.002628, 1.163314 ]
image_width: 640
image_height: 480

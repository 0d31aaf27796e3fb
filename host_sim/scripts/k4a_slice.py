#!/usr/bin/env python3
"""Write the Azure Kinect still-camera slice (tests/data/azure_kinect/).

    host_sim/scripts/k4a_slice.py RECORDING.mkv CALIBRATION.json OUTDIR

RECORDING.mkv and CALIBRATION.json are pyk4a's tests/assets/recording.mkv
and tests/assets/calibration.json (https://github.com/etiennedub/pyk4a,
MIT): an Azure Kinect DK standing still on a desk, 0.46 s, one 1280 x 720
MJPEG colour frame, one IMU sample (docs/results.md, "Visual vertical on
real recordings"). Writes, for msisim:

  data/color.jpg  the colour frame, its JPEG bitstream as recorded (ffmpeg
                  -c:v copy; grey is taken by msisim)
  data.csv        EuRoC-style frame list: that frame every 200 ms (the
                  recording's 5 fps) for 3 s: the camera is still, so a
                  still camera's frames are that frame again
  imu.csv         t,ax,ay,az,wx,wy,wz at 100 Hz for 3 s: the recording's one
                  accelerometer sample held (m/s^2, the accelerometer's own
                  axes); the gyro 0 (its one sample, 0.006 rad/s at most, is
                  at the gyro's bias level and would only turn theta_g
                  while held)
  camera.yaml     Kalibr camchain: the colour camera's factory intrinsics in
                  the 720p mode, a radial-tangential (k1, k2, p1, p2) fit of
                  its rational Brown-Conrady lens, and T_cam_imu = R_color
                  R_acc^T from the calibration's Rt (depth camera -> sensor)

Needs ffmpeg; Python standard library only.
"""
import json
import math
import os
import struct
import subprocess
import sys

W, H = 1280, 720   # the recording's colour mode (720p: 16:9 crop of 4:3)
FPS, DUR, IMU_HZ = 5, 3.0, 100


def mat(rt):
    r = rt['Rotation']
    return [r[0:3], r[3:6], r[6:9]]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)]
            for i in range(3)]


def tr(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def fit_k1k2(fx, fy, cx, cy, k):
    """least squares k1, k2 of 1 + k1 r^2 + k2 r^4 to the rational radial
    factor (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6)
    over the frame (8 px grid); returns k1, k2 and the largest error (px)"""
    s11 = s12 = s22 = b1 = b2 = 0.0
    pts = []
    for v in range(0, H, 8):
        for u in range(0, W, 8):
            x, y = (u - cx) / fx, (v - cy) / fy
            r2 = x * x + y * y
            f = ((1 + k[0] * r2 + k[1] * r2 ** 2 + k[2] * r2 ** 3)
                 / (1 + k[3] * r2 + k[4] * r2 ** 2 + k[5] * r2 ** 3)) - 1
            pts.append((r2, f))
            s11 += r2 * r2
            s12 += r2 ** 3
            s22 += r2 ** 4
            b1 += r2 * f
            b2 += r2 * r2 * f
    det = s11 * s22 - s12 * s12
    a1 = (b1 * s22 - b2 * s12) / det
    a2 = (s11 * b2 - s12 * b1) / det
    err = max(abs(a1 * r2 + a2 * r2 * r2 - f) * math.sqrt(r2) * fx
              for r2, f in pts)
    return a1, a2, err


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    mkv, cal, out = sys.argv[1:]
    os.makedirs(os.path.join(out, 'data'), exist_ok=True)
    subprocess.run(['ffmpeg', '-v', 'error', '-y', '-i', mkv, '-map', '0:0',
                    '-c:v', 'copy', '-frames:v', '1', '-f', 'image2',
                    os.path.join(out, 'data', 'color.jpg')], check=True)
    imu = subprocess.run(['ffmpeg', '-v', 'error', '-i', mkv, '-map', '0:3',
                          '-c', 'copy', '-f', 'data', '-'], check=True,
                         capture_output=True).stdout
    # the K4A IMU track: records of acc_ts (ns), acc x y z (m/s^2), gyro_ts,
    # gyro x y z (rad/s), little endian
    recs = [struct.unpack_from('<Q3fQ3f', imu, i)
            for i in range(0, len(imu) - 39, 40)]
    if len(recs) != 1:
        sys.exit('k4a_slice: %d IMU samples, expected the one of pyk4a\'s '
                 'recording' % len(recs))
    acc = recs[0][1:4]
    with open(os.path.join(out, 'imu.csv'), 'w') as f:
        f.write('t,ax,ay,az,wx,wy,wz\n')
        for i in range(int(DUR * IMU_HZ) + 1):
            f.write('%.2f,%.6f,%.6f,%.6f,0,0,0\n' % ((i / IMU_HZ,) + acc))
    with open(os.path.join(out, 'data.csv'), 'w') as f:
        f.write('#timestamp [ns],filename\n')
        for i in range(int(DUR * FPS)):
            f.write('%d,color.jpg\n' % (i * 1000000000 // FPS))
    c = json.load(open(cal))['CalibrationInformation']
    col = [x for x in c['Cameras']
           if x['Purpose'] == 'CALIBRATION_CameraPurposePhotoVideo'][0]
    accel = [x for x in c['InertialSensors']
             if x['SensorType'] == 'CALIBRATION_InertialSensorType_Accelerometer'][0]
    # ModelParameters: cx, cy, fx, fy (over the 4096 x 3072 sensor's width
    # and height), k1..k6, codx, cody, p2, p1
    p = col['Intrinsics']['ModelParameters']
    sw, sh = col['SensorWidth'], col['SensorHeight']
    s = W / sw                      # 4096 -> 1280
    crop = (sh - H / s) / 2         # 3072 rows -> the middle 2304
    cx, cy, fx, fy = p[0] * sw * s, (p[1] * sh - crop) * s, p[2] * sw * s, p[3] * sh * s
    k1, k2, err = fit_k1k2(fx, fy, cx, cy, p[4:10])
    p1, p2 = p[13], p[12]
    r = mul(mat(col['Rt']), tr(mat(accel['Rt'])))   # colour <- accelerometer
    with open(os.path.join(out, 'camera.yaml'), 'w') as f:
        f.write('# Azure Kinect DK colour camera, 1280 x 720, of pyk4a\'s '
                'tests/assets/recording.mkv,\n# written by '
                'host_sim/scripts/k4a_slice.py from the device\'s factory '
                'calibration\n# (calibration.json, beside this file): '
                'intrinsics of the 4096 x 3072 sensor scaled\n# by %g and '
                'cropped by %g rows top and bottom (the 16:9 mode); k1, k2 a '
                'least-squares\n# fit of the rational Brown-Conrady radial '
                'factor over the frame (largest error\n# %.1f px), p1, p2 '
                'as calibrated. T_cam_imu: colour camera <- accelerometer,\n'
                '# R_color R_accel^T from the calibration\'s Rt (depth camera '
                '-> sensor); translation\n# not used (0).\n'
                % (s, crop, err))
        f.write('cam0:\n  T_cam_imu:\n')
        for row in r:
            f.write('  - [%.6f, %.6f, %.6f, 0.0]\n' % tuple(row))
        f.write('  - [0.0, 0.0, 0.0, 1.0]\n')
        f.write('  camera_model: pinhole\n  distortion_model: radtan\n')
        f.write('  distortion_coeffs: [%.6f, %.6f, %.7f, %.7f]\n'
                % (k1, k2, p1, p2))
        f.write('  intrinsics: [%.3f, %.3f, %.3f, %.3f]\n' % (fx, fy, cx, cy))
        f.write('  resolution: [%d, %d]\n' % (W, H))
    up = [sum(r[i][j] * acc[j] for j in range(3)) for i in range(3)]
    n = math.sqrt(sum(u * u for u in up))
    print('k4a_slice: accelerometer %s m/s^2 (|f| %.3f); in the colour '
          'camera (x right, y down, z forward) %s: roll %.2f deg (90 '
          'upright), pitch %.2f deg (+ looking down)'
          % (tuple(round(a, 3) for a in acc), n,
             tuple(round(u, 3) for u in up),
             math.degrees(math.atan2(-up[1], up[0])),
             math.degrees(math.asin(-up[2] / n))))


if __name__ == '__main__':
    main()

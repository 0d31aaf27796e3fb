#!/usr/bin/env python3
"""Write the TUM RGB-D fr1_rpy slice (tests/data/tum_fr1_rpy/).

    host_sim/scripts/tum_slice.py SEQ_DIR OUTDIR [SECONDS]

SEQ_DIR holds TUM RGB-D's rgbd_dataset_freiburg1_rpy files (rgb.txt,
rgb/*.png, accelerometer.txt, groundtruth.txt; Sturm et al., IROS 2012,
CC BY 4.0), e.g. the copy in jmstark/gpu_odometry's data/. Writes for
msisim the first SECONDS (default 10) of frames, with the IMU from 1 s
before the first frame (the orientation filter's start):

  video.mkv  the frames as grey H.264 (libx264 -crf 26 -preset slow, yuv420p
             luma only used), each at its own TUM time stamp (to 1 ms, VFR)
  acc.csv    t,ax,ay,az: the Kinect's accelerometer as recorded (m/s^2, its
             own axes; TUM's duplicate time stamps dropped), t in s from 1 s
             before the first frame (--video-t0 1)
  gyro.csv   t,wx,wy,wz: the Kinect has no gyro: the angular rate derived
             from the motion capture orientation (groundtruth.txt, 100 Hz,
             the colour camera's pose): R^T dR/dt by central differences,
             turned into the accelerometer's axes (rad/s)
  frames.csv the TUM file name and time of each frame (for the check
             against the PNGs)
  mocap.csv  t,roll,pitch: the motion capture's gravity in the camera frame
             (world z taken as up) in theta_g's conventions (roll 90
             upright, pitch + looking down), 100 Hz, same clock as acc.csv:
             a reference independent of the accelerometer

and prints the camera <- accelerometer rotation: the rotation that best
(least squares, Kabsch) turns the accelerometer, averaged over +-0.1 s,
into the motion capture's up direction (world z) in the camera frame over
the whole sequence, as msisim's --cam-imu quaternion, its angle from the
nominal 180 deg about z, and the residual. Needs numpy and ffmpeg.
"""
import os
import subprocess
import sys

import numpy as np


def load(path):
    with open(path) as f:
        return np.array([[float(x) for x in ln.split()] for ln in f
                         if ln.strip() and not ln.startswith('#')])


def quat_to_r(q):
    """TUM's qx qy qz qw -> rotation matrix (camera -> world)"""
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def r_to_quat(m):
    """rotation matrix -> (w, x, y, z), w >= 0 (Bar-Itzhack's eigenvector)"""
    k = np.array([
        [m[0, 0] - m[1, 1] - m[2, 2], m[1, 0] + m[0, 1], m[2, 0] + m[0, 2],
         m[2, 1] - m[1, 2]],
        [m[1, 0] + m[0, 1], m[1, 1] - m[0, 0] - m[2, 2], m[2, 1] + m[1, 2],
         m[0, 2] - m[2, 0]],
        [m[2, 0] + m[0, 2], m[2, 1] + m[1, 2], m[2, 2] - m[0, 0] - m[1, 1],
         m[1, 0] - m[0, 1]],
        [m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1],
         m[0, 0] + m[1, 1] + m[2, 2]]]) / 3.0
    q = np.linalg.eigh(k)[1][:, -1]
    q = np.array([q[3], q[0], q[1], q[2]])
    return q * (1 if q[0] >= 0 else -1)


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    seq, out = sys.argv[1], sys.argv[2]
    secs = float(sys.argv[3]) if len(sys.argv) == 4 else 10.0
    os.makedirs(out, exist_ok=True)
    acc = load(os.path.join(seq, 'accelerometer.txt'))
    gt = load(os.path.join(seq, 'groundtruth.txt'))
    with open(os.path.join(seq, 'rgb.txt')) as f:
        rgb = [ln.split() for ln in f if ln.strip() and not ln.startswith('#')]
    tf0 = float(rgb[0][0])
    t0 = tf0 - 1.0                      # IMU time 0: 1 s before frame 0
    rs = np.array([quat_to_r(q) for q in gt[:, 4:8]])
    tg = gt[:, 0]
    # the mounting: accelerometer (+-0.1 s mean) against the mocap's up
    a = np.array([acc[(acc[:, 0] > t - 0.1) & (acc[:, 0] < t + 0.1), 1:4]
                  .mean(0) for t in tg])
    up = np.einsum('nji,j->ni', rs, np.array([0.0, 0.0, 9.81]))
    u, _s, vt = np.linalg.svd(a.T @ up)
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    r_ca = vt.T @ d @ u.T               # camera <- accelerometer
    nominal = np.diag([-1.0, -1.0, 1.0])

    def angle(x, y):
        c = (x * y).sum(1) / np.linalg.norm(x, axis=1) / np.linalg.norm(y, axis=1)
        return np.degrees(np.arccos(np.clip(c, -1, 1)))
    q = r_to_quat(r_ca)
    print('tum_slice: camera <- accelerometer %s; --cam-imu %s; %.1f deg '
          'from 180 deg about z; accelerometer vs mocap up: median %.2f '
          'deg (nominal axes %.2f)'
          % (np.array2string(r_ca, precision=4).replace('\n', ''),
             ','.join('%.6f' % v for v in q),
             np.degrees(np.arccos((np.trace(r_ca @ nominal.T) - 1) / 2)),
             np.median(angle(a @ r_ca.T, up)),
             np.median(angle(a @ nominal.T, up))))
    # the frames of the slice
    sel = [(float(ts), fn) for ts, fn in rgb if float(ts) - tf0 < secs]
    lst = os.path.join(out, 'concat.txt')
    # ffconcat: each PNG for its own duration; the image demuxer at a
    # 1 ms time base (its default 1/25 s would round the stamps)
    with open(lst, 'w') as f:
        f.write('ffconcat version 1.0\n')
        for i, (ts, fn) in enumerate(sel):
            nxt = sel[i + 1][0] if i + 1 < len(sel) else ts + 1 / 30.0
            f.write("file '%s'\noption framerate 1000\nduration %.6f\n"
                    % (os.path.abspath(os.path.join(seq, fn)), nxt - ts))
    subprocess.run(['ffmpeg', '-v', 'error', '-y', '-f', 'concat', '-safe',
                    '0', '-i', lst, '-vf', 'format=gray', '-c:v', 'libx264',
                    '-preset', 'slow', '-crf', '26', '-pix_fmt', 'yuv420p',
                    '-fps_mode', 'vfr', '-enc_time_base', '1/1000', '-an',
                    '-map_metadata', '-1',
                    os.path.join(out, 'video.mkv')], check=True)
    os.unlink(lst)
    with open(os.path.join(out, 'frames.csv'), 'w') as f:
        f.write('t,file\n')
        for ts, fn in sel:
            f.write('%.6f,%s\n' % (ts - tf0, os.path.basename(fn)))
    t_end = sel[-1][0] + 0.2
    with open(os.path.join(out, 'acc.csv'), 'w') as f:
        f.write('t,ax,ay,az\n')
        last = None
        for r in acc:
            if r[0] < t0 or r[0] > t_end or (last is not None and r[0] <= last):
                continue
            last = r[0]
            f.write('%.6f,%.6f,%.6f,%.6f\n' % (r[0] - t0, r[1], r[2], r[3]))
    with open(os.path.join(out, 'mocap.csv'), 'w') as f:
        f.write('t,roll,pitch\n')
        for i in range(len(tg)):
            if tg[i] < t0 or tg[i] > t_end:
                continue
            g = rs[i].T @ np.array([0.0, 0.0, -1.0])   # down, camera frame
            f.write('%.6f,%.3f,%.3f\n'
                    % (tg[i] - t0, np.degrees(np.arctan2(g[1], -g[0])),
                       np.degrees(np.arcsin(np.clip(g[2], -1, 1)))))
    with open(os.path.join(out, 'gyro.csv'), 'w') as f:
        f.write('t,wx,wy,wz\n')
        for i in range(1, len(tg) - 1):
            if tg[i] < t0 or tg[i] > t_end:
                continue
            w = rs[i].T @ ((rs[i + 1] - rs[i - 1]) / (tg[i + 1] - tg[i - 1]))
            wc = np.array([w[2, 1] - w[1, 2], w[0, 2] - w[2, 0],
                           w[1, 0] - w[0, 1]]) / 2
            wa = r_ca.T @ wc
            f.write('%.6f,%.6f,%.6f,%.6f\n' % (tg[i] - t0, wa[0], wa[1], wa[2]))


if __name__ == '__main__':
    main()

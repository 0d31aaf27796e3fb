#!/usr/bin/env python3
"""Evaluate the visual-vertical predictors on real camera + IMU recordings.

    host_sim/scripts/eval_vvp.py [--msisim PATH] [--euroc MAV0_DIR]
                                 [--md docs/results.md] [--csv OUT.csv]
                                 [--robust] [--display] [--unstab]
                                 [--tmp DIR]

Runs msisim with --vvp-method paper at --decimate 1, 2, 4 and with
--vvp-method vp3d on each recording (the committed GoPro slices in
tests/data/gopro/, the still Azure Kinect frame in tests/data/azure_kinect/
and the handheld TUM RGB-D fr1_rpy slice in tests/data/tum_fr1_rpy/, with
an extra row per method over its rows within vp3d's range; with --euroc also a local EuRoC-format sequence, e.g. the
MicroEurocDataset of MIT-SPARK/Kimera-VIO, which is not committed: its
licence is the ASL/ETHZ dataset's own) and prints one row per recording and
method. vp3d gets each recording's lens model where it has one (the walk's
camera.yaml, EuRoC's cam0/sensor.yaml, both through --camera: rectified
frames); the rows "vp3d, 60 deg FOV" (walk) and "vp3d, pinhole only"
(EuRoC: --camera-intrinsics, no distortion) are vp3d without it:

  r        Pearson r(theta_vv, theta_g) over the evaluated rows (n/a where
           theta_g's SD is below 0.01 deg: the still camera)
  SD       standard deviations of theta_vv and theta_g there (r means
           little where either hardly moves)
  med, p90 median and 90th percentile of |theta_vv - theta_g| (deg, wrapped)
  pitch    vp3d only: median |theta_vv_pitch - theta_g_pitch| (deg)
  noest    share of frames without an estimate (the summary's counts)
  fps      frames / wall time of the whole msisim run (decoding included)

Evaluated rows: msisim's 10 ms grid rows from the first frame on, whose
held frame had an estimate (flags bit 1 clear) and whose camera is not
missing or stale (status bits 2, 3 clear). --robust adds issue 22 item 5
on real frames: vp3d on the walk's frames with +-1 grey level of noise and
re-encoded as MJPEG, its held roll and pitch compared row by row with the
unperturbed run where both have an estimate (ffmpeg). A second table
compares theta_vv with the walk's image-frame gravity, R(IORI) GRAV
(tests/data/gopro/max_walk/orient.csv): the MAX's stabiliser turns the
picture against the body, so the image's vertical is not theta_g's.
--unstab adds a semi-synthetic table, clearly labelled as such: the walk
re-rendered with the stabiliser's recorded rotation undone (unstab_walk.py,
needs numpy), the picture a camera rigid with the body would have given,
against the body's theta_g. --display adds a
synthetic fallback, clearly labelled as such: the walk's frames rotated by
20 deg, as on a rolled display, seen by a still upright head. With --md the table replaces
the section between the markers in that file. Standard library only.
"""
import csv
import math
import os
import re
import subprocess
import sys
import time

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), '..', '..'))
DATA = os.path.join(ROOT, 'tests', 'data', 'gopro')
BEGIN = '<!-- eval_vvp.py: begin -->'
END = '<!-- eval_vvp.py: end -->'
IBEGIN = '<!-- eval_vvp.py image: begin -->'
IEND = '<!-- eval_vvp.py image: end -->'
UBEGIN = '<!-- eval_vvp.py unstab: begin -->'
UEND = '<!-- eval_vvp.py unstab: end -->'
DBEGIN = '<!-- eval_vvp.py display: begin -->'
DEND = '<!-- eval_vvp.py display: end -->'
RBEGIN = '<!-- eval_vvp.py robust: begin -->'
REND = '<!-- eval_vvp.py robust: end -->'
# item 5 on real frames: the walk's frames with +-1 grey level of uniform
# noise (each pixel -1, 0 or +1, clipped) and re-encoded as MJPEG -q:v 5
PERTURB = [('+-1 grey level', ['-vf', "format=gray,geq=lum='clip(lum(X\\,Y)"
                               "+floor(random(1)*3)-1\\,0\\,255)'",
                               '-f', 'yuv4mpegpipe', '-pix_fmt', 'gray'],
            'y4m'),
           ('MJPEG -q:v 5', ['-vf', 'format=gray', '-c:v', 'mjpeg', '-q:v',
                             '5', '-pix_fmt', 'yuvj420p'], 'mkv')]

# name, description, inputs, cwd, mounting / camera arguments per method
# (the head frame: x right, y up, z backward). The walk's camera.yaml holds
# its lens model and the same mounting as --axis-remap x=-x,y=-y,z=z
# (tests/data/gopro/max_walk/camera.yaml); its "vp3d, 60 deg FOV" row is
# vp3d without it (the lens uncorrected, the field of view assumed).
WALK_CAM = ['--camera', 'max_walk/camera.yaml']
# the Kinect's camera.yaml: its factory intrinsics, a radial-tangential fit of
# its lens and T_cam_imu from its calibration (host_sim/scripts/k4a_slice.py)
AK = os.path.join(ROOT, 'tests', 'data', 'azure_kinect')
AK_CAM = ['--camera', 'camera.yaml']
# TUM RGB-D fr1_rpy (host_sim/scripts/tum_slice.py): the Kinect's
# accelerometer in its own axes, the gyro derived from the motion capture in
# the same axes, the camera <- accelerometer rotation fitted to the motion
# capture's up (tum_slice.py prints it); the lens model in camera.yaml
TUM = os.path.join(ROOT, 'tests', 'data', 'tum_fr1_rpy')
TUM_MOUNT = ['--cam-imu', '0.011905,0.023826,-0.027634,-0.999263']
# recordings whose theta_g leaves vp3d's chart (docs/vvp.md "vp3d" step 5:
# roll and pitch within about 51 deg): an extra row per method over the rows
# where |theta_g - 90| and |theta_g_pitch| are both <= this (deg)
IN_RANGE = {'tum_fr1_rpy': 45.0}
WALK_REMAP = ['--axis-remap', 'x=-x,y=-y,z=z']
RECS = [
    ('gopro_max_walk', 'GoPro MAX (hero mode) handheld, walking outdoors '
     'past a building, 10.5 s, 848x480 29.97 fps',
     ['--acc', 'max_walk/acc.csv', '--gyro', 'max_walk/gyro.csv',
      '--resample', 'auto', '--video', 'max_walk.mp4', '--video-t0', '0'],
     DATA, {'paper': WALK_CAM, 'vp3d': WALK_CAM, 'vp3d k=1': WALK_CAM,
            'vp3d, 60 deg FOV': WALK_REMAP}),
    ('gopro_karma_flight', 'GoPro HERO5 on the Karma drone\'s gimbal, '
     'coast flight, 6 s, 854x480 29.97 fps',
     ['--acc', 'karma_flight/acc.csv', '--gyro', 'karma_flight/gyro.csv',
      '--resample', 'auto', '--video', 'karma_flight.mp4', '--video-t0', '0'],
     DATA, {'paper': ['--axis-remap', 'x=-z,y=x,z=-y'],
            'vp3d': ['--axis-remap', 'x=-z,y=x,z=-y'],
            'vp3d k=1': ['--axis-remap', 'x=-z,y=x,z=-y']}),
    ('azure_kinect_still', 'Azure Kinect DK standing still on a desk, '
     'looking 15.7 deg up at a wall and window; its one frame held 3 s, '
     '1280x720',
     ['--imu', 'imu.csv', '--video-frames', 'data.csv', '--video-t0', '0'],
     AK, {'paper': AK_CAM, 'vp3d': AK_CAM}),
    ('tum_fr1_rpy', 'TUM RGB-D fr1_rpy: a Kinect turned by hand in an '
     'office (roll, pitch, yaw), first 10 s of its frames, 640x480 30 fps',
     ['--acc', 'acc.csv', '--gyro', 'gyro.csv', '--resample', 'auto',
      '--video', 'video.mkv', '--video-t0', '1'] + TUM_MOUNT,
     TUM, {'paper': [], 'vp3d': ['--camera', 'camera.yaml'],
           'vp3d k=1': ['--camera', 'camera.yaml']}),
]
# the walk's own image-frame gravity (GRAV, IORI: gpmf_imu.py --orient)
ORIENT = {'gopro_max_walk': os.path.join(DATA, 'max_walk', 'orient.csv')}
EUROC_REMAP = ['--axis-remap', 'x=y,y=x,z=-z']
EUROC = ('euroc_v1_01_micro', 'EuRoC V1_01 (95 frames, 4.75 s; local, not '
         'committed), 752x480 20 fps',
         ['--imu-format', 'euroc', '--imu', 'imu0/data.csv',
          '--video-frames', 'cam0/data.csv'],
         {'paper': EUROC_REMAP, 'vp3d': ['--camera', 'cam0/sensor.yaml'],
          'vp3d k=1': ['--camera', 'cam0/sensor.yaml'],
          'vp3d, pinhole only': EUROC_REMAP + [
              '--camera-intrinsics', '458.654,457.296,367.215,248.375']})
METHODS = [('paper k=1', ['--decimate', '1']),
           ('paper k=2', ['--decimate', '2']),
           ('paper k=4', ['--decimate', '4']),
           ('vp3d', ['--vvp-method', 'vp3d']),
           ('vp3d k=1', ['--vvp-method', 'vp3d', '--vp3d-decimate', '1']),
           ('vp3d, 60 deg FOV', ['--vvp-method', 'vp3d']),
           ('vp3d, pinhole only', ['--vvp-method', 'vp3d'])]


# theta_g's SD below which r(theta_vv, theta_g) is reported n/a (deg)
STILL_SD = 0.01


def quat_rot(q, v):
    """R(q) v for a unit quaternion q = (w, x, y, z) (Hamilton)"""
    w, x, y, z = q
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return (v[0] * (1 - 2 * (y * y + z * z)) + v[1] * 2 * (x * y - w * z)
            + v[2] * 2 * (x * z + w * y),
            v[0] * 2 * (x * y + w * z) + v[1] * (1 - 2 * (x * x + z * z))
            + v[2] * 2 * (y * z - w * x),
            v[0] * 2 * (x * z - w * y) + v[1] * 2 * (y * z + w * x)
            + v[2] * (1 - 2 * (x * x + y * y)))


def image_gravity(path):
    """orient.csv -> [(t, roll, pitch)] of the image-frame gravity R(IORI)
    GRAV, in theta_g's conventions: camera frame x right, y down, z
    forward; up = -g; head = (x, -y, -z); roll atan2(up_y, up_x), 90
    upright; pitch asin(up_z / |up|), + looking down"""
    out = []
    with open(path) as f:
        for r in csv.DictReader(f):
            g = (float(r['grav_x']), float(r['grav_y']), float(r['grav_z']))
            q = (float(r['iori_w']), float(r['iori_x']), float(r['iori_y']),
                 float(r['iori_z']))
            gi = quat_rot(q, g)
            n = math.sqrt(sum(c * c for c in gi))
            out.append((float(r['t']), math.degrees(math.atan2(gi[1], -gi[0])),
                        math.degrees(math.asin(gi[2] / n))))
    return out


def g_pitch(r):
    """theta_g's pitch of an output row from its gravity columns (head
    frame: gz / |g|, + looking down; theta_g_pitch where vp3d writes it)"""
    gx, gy, gz = float(r['gx']), float(r['gy']), float(r['gz'])
    n = math.sqrt(gx * gx + gy * gy + gz * gz)
    return math.degrees(math.asin(max(-1.0, min(1.0, gz / n)))) if n else 0.0


def wrap(d):
    return (d + 180.0) % 360.0 - 180.0


def pct(v, q):
    if not v:
        return float('nan')
    v = sorted(v)
    i = q * (len(v) - 1)
    lo = int(math.floor(i))
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (i - lo)


def sd(a):
    if len(a) < 2:
        return float('nan')
    m = sum(a) / len(a)
    return math.sqrt(sum((x - m) ** 2 for x in a) / len(a))


def pearson(a, b):
    n = len(a)
    if n < 3:
        return float('nan')
    ma, mb = sum(a) / n, sum(b) / n
    sab = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    saa = sum((x - ma) ** 2 for x in a)
    sbb = sum((y - mb) ** 2 for y in b)
    if saa <= 0 or sbb <= 0:
        return float('nan')
    return sab / math.sqrt(saa * sbb)


def run(msisim, cwd, args, out):
    t = time.monotonic()
    p = subprocess.run([msisim] + args + ['--out', out], cwd=cwd,
                       capture_output=True, text=True)
    wall = time.monotonic() - t
    if p.returncode != 0:
        sys.exit('eval_vvp: msisim failed (%d): %s' % (p.returncode, p.stderr))
    return p.stdout + p.stderr, wall


def evaluate(msisim, name, cwd, args, mounts, tmp):
    rows = []
    img = image_gravity(ORIENT[name]) if name in ORIENT else None
    for meth, margs in METHODS:
        key = 'paper' if meth.startswith('paper') else meth
        if key not in mounts:
            continue
        out = os.path.join(tmp, '%s_%s.csv' % (name, re.sub('[^a-z0-9=]', '',
                                                             meth)))
        summ, wall = run(msisim, cwd, args + mounts[key] + margs, out)
        m = re.search(r'video: (\d+) frames .*?, (\d+) without usable edges',
                      summ)
        nfr, nno = int(m.group(1)), int(m.group(2))
        m = re.search(r'vp3d \(3D\), (\d+) of (\d+) frames with an estimate',
                      summ)
        if m:
            nfr, nno = int(m.group(2)), int(m.group(2)) - int(m.group(1))
        vv, g, pe, ivv, ig, ipe = [], [], [], [], [], []
        inr = []      # (theta_vv, theta_g, pitch error) where theta_g is in range
        ngrid = 0
        j = 0
        with open(out) as f:
            for r in csv.DictReader(f):
                ngrid += 1
                fl, st = int(r['flags']), int(r['status'])
                if fl & 2 or st & 12:
                    continue
                vv.append(float(r['theta_vv']))
                g.append(float(r['theta_g']))
                if name in IN_RANGE and abs(g[-1] - 90) <= IN_RANGE[name] \
                        and abs(g_pitch(r)) <= IN_RANGE[name]:
                    inr.append((vv[-1], g[-1], abs(float(r['theta_vv_pitch'])
                                               - float(r['theta_g_pitch']))
                                if 'theta_vv_pitch' in r else None))
                if 'theta_vv_pitch' in r:
                    pe.append(abs(float(r['theta_vv_pitch'])
                                  - float(r['theta_g_pitch'])))
                if img:
                    # the image's gravity at the newest frame at or before t
                    t = float(r['t'])
                    while j + 1 < len(img) and img[j + 1][0] <= t + 1e-6:
                        j += 1
                    ivv.append(vv[-1])
                    ig.append(img[j][1])
                    if 'theta_vv_pitch' in r:
                        ipe.append(abs(float(r['theta_vv_pitch']) - img[j][2]))
        d = [abs(wrap(a - b)) for a, b in zip(vv, g)]
        idd = [abs(wrap(a - b)) for a, b in zip(ivv, ig)]
        mvv = sum(vv) / len(vv) if vv else float('nan')
        vp = meth.startswith('vp3d')
        # r is undefined where theta_g stands still (the still camera: only
        # rounding noise would correlate)
        rg = pearson(vv, g) if sd(g) >= STILL_SD else float('nan')
        rows.append({'rec': name, 'method': meth, 'frames': nfr,
                     'grid': ngrid, 'rows': len(vv), 'r': rg,
                     'sd_vv': sd(vv), 'sd_g': sd(g), 'mean_vv': mvv,
                     'med': pct(d, 0.5), 'p90': pct(d, 0.9),
                     'pitch': pct(pe, 0.5) if vp else None,
                     'noest': nno / nfr if nfr else float('nan'),
                     'fps': nfr / wall if wall > 0 else float('nan'),
                     'img': bool(img), 'img_r': pearson(ivv, ig),
                     'img_sd': sd(ig), 'img_med': pct(idd, 0.5),
                     'img_p90': pct(idd, 0.9),
                     'img_pitch': pct(ipe, 0.5) if vp else None})
        if name in IN_RANGE:
            a = [x[0] for x in inr]
            b = [x[1] for x in inr]
            dd = [abs(wrap(x - y)) for x, y in zip(a, b)]
            rr = dict(rows[-1])
            rr.update({'method': '%s (θg within %g deg)' % (meth, IN_RANGE[name]),
                       'rows': len(inr), 'r': pearson(a, b), 'sd_vv': sd(a),
                       'sd_g': sd(b), 'med': pct(dd, 0.5), 'p90': pct(dd, 0.9),
                       'pitch': pct([x[2] for x in inr], 0.5) if vp else None,
                       'mean_vv': sum(a) / len(a) if a else float('nan')})
            rows.append(rr)
    return rows


def display(msisim, tmp, deg):
    """Synthetic fallback (no licensed real recording of a display was
    found): the walk's frames shown rotated by deg (ffmpeg rotate, black
    corners) to a still, upright head (a written IMU: f = (0, 9.81, 0)
    m/s^2, no rotation, 100 Hz)."""
    name, _desc, args, cwd, _m = RECS[0]
    vid = os.path.join(tmp, 'display.y4m')
    subprocess.run(['ffmpeg', '-v', 'error', '-y', '-i',
                    os.path.join(cwd, args[args.index('--video') + 1]),
                    '-vf', 'extractplanes=y,rotate=%g*PI/180' % deg, '-f',
                    'yuv4mpegpipe', '-pix_fmt', 'gray', vid], check=True)
    imu = os.path.join(tmp, 'still.csv')
    with open(imu, 'w') as f:
        f.write('t,ax,ay,az,wx,wy,wz\n')
        for i in range(1051):
            f.write('%.2f,0,9.81,0,0,0,0\n' % (i / 100.0))
    rows = evaluate(msisim, 'synthetic_display_roll%g' % deg, tmp,
                    ['--imu', imu, '--video', vid, '--video-t0', '0'],
                    {'paper': [], 'vp3d': []}, tmp)
    os.unlink(vid)
    os.unlink(imu)
    return rows


def unstab(msisim, tmp):
    """Semi-synthetic: the walk re-rendered as the camera body saw it
    (host_sim/scripts/unstab_walk.py undoes the stabiliser's IORI; needs
    numpy), rectified to the pinhole of camera.yaml's intrinsics, against
    the body's theta_g. None when no python with numpy is found."""
    py = None
    for cand in (sys.executable, '/usr/bin/python3'):
        if os.path.exists(cand) and subprocess.run(
                [cand, '-c', 'import numpy'], capture_output=True).returncode == 0:
            py = cand
            break
    if not py:
        print('eval_vvp: --unstab skipped: no python3 with numpy (Debian '
              'python3-numpy)', file=sys.stderr)
        return None
    name, _desc, args, cwd, _m = RECS[0]
    vid = os.path.join(tmp, 'unstab.y4m')
    subprocess.run([py, os.path.join(ROOT, 'host_sim', 'scripts',
                                     'unstab_walk.py'),
                    os.path.join(cwd, 'max_walk.mp4'),
                    os.path.join(cwd, 'max_walk', 'orient.csv'),
                    os.path.join(cwd, 'max_walk', 'camera.yaml'), vid],
                   check=True, capture_output=True)
    with open(os.path.join(cwd, 'max_walk', 'camera.yaml')) as f:
        k = re.search(r'intrinsics:\s*\[([^\]]*)\]', f.read()).group(1)
    a = list(args)
    a[a.index('--video') + 1] = vid
    rows = evaluate(msisim, name + '_unstab', cwd, a,
                    {'paper': WALK_REMAP,
                     'vp3d': WALK_REMAP + ['--camera-intrinsics',
                                           k.replace(' ', '')],
                     'vp3d k=1': WALK_REMAP + ['--camera-intrinsics',
                                               k.replace(' ', '')]}, tmp)
    os.unlink(vid)
    return rows


def held(path):
    """grid rows -> (theta_vv, pitch) where the held frame had an estimate"""
    out = {}
    with open(path) as f:
        for i, r in enumerate(csv.DictReader(f)):
            if not int(r['flags']) & 2 and not int(r['status']) & 12:
                out[i] = (float(r['theta_vv']), float(r['theta_vv_pitch']))
    return out


def robust(msisim, tmp):
    """vp3d's held roll and pitch on the walk against perturbed frames"""
    name, _desc, args, cwd, mounts = RECS[0]
    args = args + mounts['vp3d']
    vi = args.index('--video') + 1
    base = os.path.join(tmp, 'base.y4m')
    subprocess.run(['ffmpeg', '-v', 'error', '-y', '-i',
                    os.path.join(cwd, args[vi]), '-vf', 'extractplanes=y', '-f',
                    'yuv4mpegpipe', '-pix_fmt', 'gray', base], check=True)
    runs = {}
    for label, fa, ext in [('base', None, None)] + PERTURB:
        vid = base
        if fa:
            vid = os.path.join(tmp, 'p.' + ext)
            subprocess.run(['ffmpeg', '-v', 'error', '-y', '-i', base] + fa
                           + [vid], check=True)
        a = list(args)
        a[vi] = os.path.abspath(vid)
        out = os.path.join(tmp, 'r.csv')
        run(msisim, cwd, a + ['--vvp-method', 'vp3d'], out)
        runs[label] = held(out)
        if fa:
            os.unlink(vid)
    os.unlink(base)
    lines = ['| %s, vp3d | rows with an estimate (base / perturbed / both) | '
             'roll change median (deg) | p99 | pitch change median | p99 |'
             % name, '|---|---|---|---|---|---|']
    b = runs['base']
    for label, _fa, _ext in PERTURB:
        p = runs[label]
        both = sorted(set(b) & set(p))
        dr = [abs(wrap(b[i][0] - p[i][0])) for i in both]
        dp = [abs(b[i][1] - p[i][1]) for i in both]
        lines.append('| %s | %d / %d / %d | %s | %s | %s | %s |'
                     % (label, len(b), len(p), len(both), fmt(pct(dr, .5)),
                        fmt(pct(dr, .99)), fmt(pct(dp, .5)),
                        fmt(pct(dp, .99))))
    return '\n'.join(lines)


def replace(md, begin, end, t):
    with open(md) as f:
        text = f.read()
    i, j = text.find(begin), text.find(end)
    if i < 0 or j < i:
        sys.exit('eval_vvp: markers not found in ' + md)
    text = text[:i + len(begin)] + '\n' + t + '\n' + text[j:]
    with open(md + '.tmp', 'w') as f:
        f.write(text)
    os.replace(md + '.tmp', md)


def fmt(x, p=2):
    if x is None:
        return '-'
    if isinstance(x, float) and math.isnan(x):
        return 'n/a'
    return '%.*f' % (p, x)


def table(rows):
    out = ['| recording | method | frames | evaluated rows | r(θvv, θg) | '
           'SD θvv / θg (deg) | median \\|θvv − θg\\| (deg) | p90 (deg) | median pitch error '
           '(deg) | no estimate | host fps |',
           '|---|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        out.append('| %s | %s | %d | %d of %d | %s | %s / %s | %s | %s | %s '
                   '| %s %% | %.0f |' % (r['rec'], r['method'], r['frames'],
                               r['rows'], r['grid'], fmt(r['r']),
                               fmt(r['sd_vv'], 2), fmt(r['sd_g'], 2),
                               fmt(r['med'], 1),
                               fmt(r['p90'], 1), fmt(r['pitch'], 1),
                               fmt(100 * r['noest'], 0), r['fps']))
    return '\n'.join(out)


def image_table(rows):
    out = ['| recording | method | r(θvv, θ image) | SD θ image (deg) | '
           'median \\|θvv − θ image\\| (deg) | p90 (deg) | median pitch error '
           '(deg) |', '|---|---|---|---|---|---|---|']
    for r in rows:
        if r['img']:
            out.append('| %s | %s | %s | %s | %s | %s | %s |'
                       % (r['rec'], r['method'], fmt(r['img_r']),
                          fmt(r['img_sd']), fmt(r['img_med'], 1),
                          fmt(r['img_p90'], 1), fmt(r['img_pitch'], 1)))
    return '\n'.join(out)


def main():
    a = sys.argv[1:]

    def opt(name, dflt=None):
        return a[a.index(name) + 1] if name in a else dflt
    msisim = os.path.abspath(opt('--msisim', os.path.join(ROOT, 'build',
                                                          'host', 'msisim')))
    tmp = opt('--tmp') or os.environ.get('TMPDIR', '/tmp')
    tmp = os.path.join(tmp, 'eval_vvp.%d' % os.getpid())
    os.makedirs(tmp)
    rows = []
    for name, _desc, args, cwd, mounts in RECS:
        rows += evaluate(msisim, name, cwd, args, mounts, tmp)
    if opt('--euroc'):
        name, _desc, args, mounts = EUROC
        rows += evaluate(msisim, name, os.path.abspath(opt('--euroc')), args,
                         mounts, tmp)
    t = table(rows)
    print(t)
    it = image_table(rows)
    print()
    print(it)
    dt = None
    if '--display' in a:
        drows = display(msisim, tmp, 20.0)
        dt = ('| recording (SYNTHETIC: the walk on a display rolled 20 deg, '
              'head still upright) | method | mean θvv (deg) | θg | '
              'no estimate |\n|---|---|---|---|---|\n') + '\n'.join(
            '| %s | %s | %s | 90 | %s %% |' % (r['rec'], r['method'],
                                               fmt(r['mean_vv'], 1),
                                               fmt(100 * r['noest'], 0))
            for r in drows)
        rows += drows
        print()
        print(dt)
    if opt('--csv'):
        with open(opt('--csv'), 'w') as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            for r in rows:
                w.writerow(r)
    ut = None
    if '--unstab' in a:
        urows = unstab(msisim, tmp)
        if urows:
            ut = table(urows)
            print()
            print(ut)
    rt = None
    if '--robust' in a:
        rt = robust(msisim, tmp)
        print()
        print(rt)
    if opt('--md'):
        replace(opt('--md'), BEGIN, END, t)
        replace(opt('--md'), IBEGIN, IEND, it)
        if rt:
            replace(opt('--md'), RBEGIN, REND, rt)
        if ut:
            replace(opt('--md'), UBEGIN, UEND, ut)
        if dt:
            replace(opt('--md'), DBEGIN, DEND, dt)
    for f in os.listdir(tmp):
        os.unlink(os.path.join(tmp, f))
    os.rmdir(tmp)


if __name__ == '__main__':
    main()

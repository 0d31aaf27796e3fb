#!/usr/bin/python3
"""How peaked Algorithm 1's edge histogram is on a clip's frames.

    edge_peak.py [--every N] [--decimate K] FILE...

FILE: ridegen's gray YUV4MPEG2 (.y4m), or any video or picture FFmpeg
reads (scaled to 320 pixels wide, keeping its aspect, and cropped to the
middle 320 x 128: the study's frame; needs the ffmpeg program). Per frame
(every N-th, default 10), the histogram of docs/vvp.md steps 1-6 (block
decimation by K, default 2, as the study's msisim --decimate 2; Sobel on
the interior; the magnitude weights normalised; rounding 1-degree bins),
and of bins 30..150 the share of the weight in the three heaviest: the
three bins Algorithm 1 averages. 3/121 = 0.025 for a flat histogram, 1
for a frame of one edge direction. Prints the mean and the median share
over the frames. Needs numpy (Debian python3-numpy). docs/scene.md,
"Clutter in the perspective room", uses it on real indoor clips and on
ridegen's rooms.
"""
import subprocess
import sys

import numpy as np

W, H = 320, 128


def y4m_frames(path):
    with open(path, 'rb') as f:
        hdr = f.readline().split()
        w = int([h for h in hdr if h.startswith(b'W')][0][1:])
        h = int([h for h in hdr if h.startswith(b'H')][0][1:])
        while f.readline():
            buf = f.read(w * h)
            if len(buf) < w * h:
                return
            yield np.frombuffer(buf, np.uint8).reshape(h, w)


def ffmpeg_frames(path):
    vf = 'scale=%d:-2,crop=%d:%d' % (W, W, H)
    raw = subprocess.run(['ffmpeg', '-v', 'error', '-i', path, '-vf', vf, '-pix_fmt', 'gray',
                          '-f', 'rawvideo', '-'], check=True, stdout=subprocess.PIPE).stdout
    a = np.frombuffer(raw, np.uint8)
    n = a.size // (W * H)
    for i in range(n):
        yield a[i * W * H:(i + 1) * W * H].reshape(H, W)


def top3_share(img, k):
    h, w = img.shape
    hd, wd = h // k, w // k
    d = img[:hd * k, :wd * k].reshape(hd, k, wd, k).astype(float).sum(axis=(1, 3))
    gx = (d[:-2, 2:] + 2 * d[1:-1, 2:] + d[2:, 2:]) - (d[:-2, :-2] + 2 * d[1:-1, :-2] + d[2:, :-2])
    gr = (d[2:, :-2] + 2 * d[2:, 1:-1] + d[2:, 2:]) - (d[:-2, :-2] + 2 * d[:-2, 1:-1] + d[:-2, 2:])
    m = np.hypot(gx, gr)
    if m.max() == m.min():
        return None
    wgt = (m - m.min()) / (m.max() - m.min())
    th = np.degrees(np.arctan2(gx, gr))
    th[th < 0] += 180
    b = np.floor(th + 0.5).astype(int) % 180
    hist = np.bincount(b.ravel(), wgt.ravel(), 180)[30:151]
    if hist.sum() <= 0:
        return None
    return np.sort(hist)[::-1][:3].sum() / hist.sum()


def main(argv):
    every, k, files = 10, 2, []
    i = 0
    while i < len(argv):
        if argv[i] in ('--every', '--decimate') and i + 1 < len(argv):
            v = int(argv[i + 1])
            if v < 1:
                sys.exit('edge_peak: %s must be >= 1' % argv[i])
            every, k = (v, k) if argv[i] == '--every' else (every, v)
            i += 2
        else:
            files.append(argv[i])
            i += 1
    if not files:
        sys.exit(__doc__.strip().split('\n\n')[1])
    for path in files:
        gen = y4m_frames(path) if path.endswith('.y4m') else ffmpeg_frames(path)
        s = [top3_share(f, k) for j, f in enumerate(gen) if j % every == 0]
        s = np.array([x for x in s if x is not None])
        if not s.size:
            print('%s: no frame with edges' % path)
            continue
        print('%s: %d frames, top-3 share of bins 30..150: mean %.4f, median %.4f'
              % (path, s.size, s.mean(), np.median(s)))


if __name__ == '__main__':
    main(sys.argv[1:])

#!/usr/bin/env python3
"""make bench: the integer VVP (model/vvp.c, through build/host/bench_vvp)
against a float NumPy + OpenCV version of the same steps, on the same
rendered 1000x400 frame, in the same run: k x k box mean (k = 2), 3x3 Sobel,
magnitude and angle (cv2.cartToPolar), folding to [0, 180), the weighted
histogram of bins 30..150 (weights (M - min M) / (max M - min M)), the top
3 bins and their weighted mean. Prints ms per frame (best of REPS) and the
ratio. Needs python3-opencv and python3-numpy (bench only: the Makefile's
bench target installs them). Prints figures; asserts nothing.

usage: bench_opencv.py [BENCH_VVP]   (default build/host/bench_vvp)
"""
import os
import re
import subprocess
import sys
import tempfile
import time

import cv2
import numpy as np

REPS = 20


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    m = re.match(rb"P5\s+(\d+)\s+(\d+)\s+255\s", data)
    w, h = int(m.group(1)), int(m.group(2))
    return np.frombuffer(data, dtype=np.uint8, offset=m.end(), count=w * h).reshape(h, w)


def vvp_float(img, k):
    h, w = img.shape
    if k > 1:  # k x k box mean of the whole blocks
        img = cv2.resize(img[: h // k * k, : w // k * k], (w // k, h // k),
                         interpolation=cv2.INTER_AREA)
    f = img.astype(np.float32)
    gx = cv2.Sobel(f, cv2.CV_32F, 1, 0, ksize=3)[1:-1, 1:-1]  # interior pixels
    gr = cv2.Sobel(f, cv2.CV_32F, 0, 1, ksize=3)[1:-1, 1:-1]
    mag, ang = cv2.cartToPolar(gr, gx, angleInDegrees=True)  # atan2(gx, gr), [0, 360)
    lo, hi = cv2.minMaxLoc(mag)[:2]
    if hi <= lo:
        return None
    d = np.rint(ang).astype(np.intp).ravel()  # nearest degree, 0..360
    wts = ((mag - lo) * (1.0 / (hi - lo))).ravel()
    h360 = np.bincount(d, weights=wts, minlength=361)
    hist = (h360[:180] + h360[180:360])[30:151]  # folded to [0, 180): bins 30..150
    top = np.argsort(hist, kind="stable")[::-1][:3]
    wts = hist[top]
    return float(np.dot(top + 30, wts) / wts.sum())


def main():
    bench = sys.argv[1] if len(sys.argv) > 1 else "build/host/bench_vvp"
    with tempfile.TemporaryDirectory() as tmp:
        pgm = os.path.join(tmp, "room.pgm")
        out = subprocess.run([bench, "--pgm", pgm], check=True, capture_output=True,
                             text=True).stdout
        img = read_pgm(pgm)
    fixed = {}
    for line in out.splitlines():
        m = re.match(r"\s+(\d+)\s+(\d+)\s+[\d.]+\s+\d+\s*$", line)
        if m:
            fixed[int(m.group(1))] = int(m.group(2)) * 1e-9
    cv2.setNumThreads(1)  # one core, as the integer code
    print("bench_opencv: %dx%d, the same rendered room, best of %d frames (thread CPU time), one thread (OpenCV %s)"
          % (img.shape[1], img.shape[0], REPS, cv2.__version__))
    for k in (1, 2):
        best, theta = 1e30, None
        for _ in range(REPS):
            t = time.thread_time()
            theta = vvp_float(img, k)
            best = min(best, time.thread_time() - t)
        print("  k=%d: OpenCV float %.2f ms/frame (theta_raw %.2f), integer VVP %.2f ms/frame: "
              "%.1fx faster" % (k, best * 1e3, theta, fixed[k] * 1e3, best / fixed[k]))


if __name__ == "__main__":
    main()

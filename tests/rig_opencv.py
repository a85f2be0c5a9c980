#!/usr/bin/env python3
"""rig_opencv.py CAMCAL DIR - camcal's rig against cv2.stereoCalibrate and
cv2.stereoRectify on synthetic stereo views made through OpenCV's own
model (cv2.projectPoints): the same minimum (RMS no higher), the relative
pose within its 1 sigma of the truth, the rectification OpenCV computes
from camcal's cameras, and rectified rows that agree.

Prints "ok - NAME" or "FAIL - NAME: DETAIL" and the timings; exits 1 when
a case failed."""
import re
import subprocess
import sys
import time

import cv2
import numpy as np

camcal, tmp = sys.argv[1], sys.argv[2]
failed = 0


def check(name, good, detail=""):
    global failed
    if good:
        print("ok - " + name)
    else:
        failed += 1
        print("FAIL - %s: %s" % (name, detail))


W, H = 640, 480
rng = np.random.default_rng(3)
K1 = np.array([[610.0, 0, 321.5], [0, 611.2, 242.0], [0, 0, 1]])
K2 = np.array([[640.0, 0, 317.0], [0, 640.9, 244.5], [0, 0, 1]])
D1 = np.array([-0.21, 0.06, 0, 0, 0])
D2 = np.array([-0.18, 0.04, 0, 0, 0])
R_true, _ = cv2.Rodrigues(np.array([0.012, -0.05, 0.004]))
T_true = np.array([[-120.0], [1.5], [2.0]])
board = np.array([[25.0 * (k % 9), 25.0 * (k // 9), 0] for k in range(54)])
noise, ninst = 0.2, 15

obj, im1, im2, clean = [], [], [], []
for i in range(ninst):
    rv = np.array([rng.uniform(-0.45, 0.45), rng.uniform(-0.45, 0.45),
                   rng.uniform(-0.25, 0.25)])
    R0, _ = cv2.Rodrigues(rv)
    t0 = np.array([rng.uniform(-50, 0), rng.uniform(-30, 50),
                   rng.uniform(420, 600)]) - R0 @ np.array([100, 62.5, 0])
    p1, _ = cv2.projectPoints(board, rv, t0, K1, D1)
    r2, _ = cv2.Rodrigues(R_true @ R0)
    p2, _ = cv2.projectPoints(board, r2, R_true @ t0 + T_true[:, 0], K2, D2)
    p1, p2 = p1.reshape(-1, 2), p2.reshape(-1, 2)
    clean.append((p1.copy(), p2.copy()))
    p1 = p1 + noise * rng.standard_normal(p1.shape)
    p2 = p2 + noise * rng.standard_normal(p2.shape)
    obj.append(board.astype(np.float32))
    im1.append(p1.astype(np.float32))
    im2.append(p2.astype(np.float32))
    for name, p in (("L", p1), ("R", p2)):
        # what OpenCV is given: the float32 pixels
        q = p.astype(np.float32).astype(np.float64)
        with open("%s/%s%02d.txt" % (tmp, name, i + 1), "w") as f:
            for P, x in zip(board, q):
                f.write("%.17g %.17g 0 %.17g %.17g\n" % (P[0], P[1], x[0], x[1]))

files = lambda n: ["%s/%s%02d.txt" % (tmp, n, i + 1) for i in range(ninst)]
common = ["calibrate", "--rig", "--distortion", "brown", "--zero-skew",
          "--image-size", "%dx%d" % (W, H)]
cams = ["--camera", "left"] + files("L") + ["--camera", "right"] + files("R")
t = time.perf_counter()
run = subprocess.run([camcal] + common + ["-o", tmp + "/rig.yaml"] + cams,
                     capture_output=True, text=True)
t_camcal = time.perf_counter() - t
check("calibrate --rig (camcal layout)", run.returncode == 0, run.stderr)
run = subprocess.run([camcal] + common + ["--format", "opencv", "-o",
                     tmp + "/rig.cv.yaml"] + cams, capture_output=True,
                     text=True)
check("calibrate --rig --format opencv", run.returncode == 0, run.stderr)
if failed:
    sys.exit(1)

fs = cv2.FileStorage(tmp + "/rig.cv.yaml", cv2.FILE_STORAGE_READ)
M1, M2 = fs.getNode("M1").mat(), fs.getNode("M2").mat()
d1, d2 = fs.getNode("D1").mat().ravel(), fs.getNode("D2").mat().ravel()
R, T = fs.getNode("R").mat(), fs.getNode("T").mat().reshape(3, 1)
rect = {k: fs.getNode(k).mat() for k in ("R1", "R2", "P1", "P2", "Q")}
fs.release()
text = open(tmp + "/rig.yaml").read()
top_fit = re.search(r"^fit:\n((?:  .*\n)+)", text, re.M).group(1)
rms_camcal = float(re.search(r"rms_px: (\S+)", top_fit).group(1))

# OpenCV: each camera alone, then the pair with free intrinsics
flags = cv2.CALIB_ZERO_TANGENT_DIST | cv2.CALIB_FIX_K3
crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 300, 1e-15)
_, k1, dd1, _, _ = cv2.calibrateCamera(obj, im1, (W, H), None, None,
                                       flags=flags, criteria=crit)
_, k2, dd2, _, _ = cv2.calibrateCamera(obj, im2, (W, H), None, None,
                                       flags=flags, criteria=crit)
t = time.perf_counter()
out = cv2.stereoCalibrate(obj, im1, im2, k1, dd1, k2, dd2, (W, H),
                          flags=flags | cv2.CALIB_USE_INTRINSIC_GUESS,
                          criteria=crit)
t_cv = time.perf_counter() - t
rms_cv, cM1, cD1, cM2, cD2, cR, cT = out[:7]
print("# RMS camcal %.12f, OpenCV %.12f; time: camcal's whole process "
      "%.1f ms, cv2.stereoCalibrate alone %.1f ms (after two "
      "calibrateCamera)" % (rms_camcal, rms_cv, 1e3 * t_camcal, 1e3 * t_cv))
check("RMS no higher than OpenCV's (%.9f vs %.9f)" % (rms_camcal, rms_cv),
      rms_camcal <= rms_cv * (1 + 1e-9))
dT = np.linalg.norm(T - cT) / np.linalg.norm(cT)
check("the same baseline as OpenCV's (relative %.2g)" % dT, dT < 1e-5)
dR = np.linalg.norm(cv2.Rodrigues(R @ cR.T)[0])
check("the same rotation as OpenCV's (%.2g rad)" % dR, dR < 1e-6)

# the truth within the 1 sigma camcal reports (3 sigma allowed)
sig = re.search(r"^- name: right\n(?:.*\n)*?  baseline: (\S+)\n"
                r"(?:.*\n)*?    baseline: (\S+)\n", text, re.M)
b, sb = float(sig.group(1)), float(sig.group(2))
bt = float(np.linalg.norm(T_true))
check("baseline %.4f within 3 sigma (%.4f) of the truth %.4f" % (b, sb, bt),
      abs(b - bt) <= 3 * sb and sb > 0)
ang = np.linalg.norm(cv2.Rodrigues(R @ R_true.T)[0])
blk = text[text.index("- name: right"):]
blk = blk[blk.index("  uncertainty:"):]
sr = [float(re.search(r"\n    %s: (\S+)" % k, blk).group(1)) for k in
      ("rx", "ry", "rz")]
sa = float(np.linalg.norm(sr))
check("rotation within 3 sigma (%.2g rad) of the truth (%.2g)" % (sa, ang),
      ang <= 3 * sa)

# the rectification OpenCV computes from camcal's cameras
for alpha in (-1,):
    cR1, cR2, cP1, cP2, cQ = cv2.stereoRectify(M1, d1, M2, d2, (W, H), R, T,
                                               alpha=alpha)[:5]
    e = max(np.abs(rect["R1"] - cR1).max(), np.abs(rect["R2"] - cR2).max())
    check("R1, R2 as cv2.stereoRectify's (%.2g)" % e, e < 1e-9)
    e = abs(rect["P1"][0, 0] - cP1[0, 0]) / cP1[0, 0]
    check("the rectified focal length as OpenCV's (relative %.2g)" % e,
          e < 1e-9)
    # the principal points: OpenCV maps the corners in single precision
    e = max(np.abs(rect["P1"] - cP1).max(), np.abs(rect["P2"][:, :3] -
                                                   cP2[:, :3]).max())
    check("P1, P2 as OpenCV's to its single precision (%.2g px)" % e,
          e < 1e-3)
    e = abs(rect["P2"][0, 3] - cP2[0, 3]) / abs(cP2[0, 3])
    check("P2's Tx = -fx B as OpenCV's (relative %.2g)" % e, e < 1e-6)

# corresponding points land on the same row: the true pixels (the error
# is the calibration's) and the measured ones (the noise's too, of two
# points: sqrt 2 times the noise)
for what, pairs, bound in (("true", clean, noise),
                           ("measured", list(zip(im1, im2)),
                            1.2 * np.sqrt(2) * noise)):
    d = []
    for p1, p2 in pairs:
        crit = (cv2.TERM_CRITERIA_COUNT, 50, 0)
        u1 = cv2.undistortPointsIter(np.float64(p1).reshape(-1, 1, 2), M1,
                                     d1, rect["R1"], rect["P1"], crit)
        u2 = cv2.undistortPointsIter(np.float64(p2).reshape(-1, 1, 2), M2,
                                     d2, rect["R2"], rect["P2"], crit)
        d.extend(u1[:, 0, 1] - u2[:, 0, 1])
    d = np.array(d)
    rms = float(np.sqrt(np.mean(d * d)))
    check("rectified rows of the %s corresponding points: RMS difference "
          "%.3g px (max %.3g), below %.3g" % (what, rms, np.abs(d).max(),
                                               bound), rms < bound)
sys.exit(1 if failed else 0)

"""rectify_opencv.py RECTIFY_DUMP - cc_stereo_rectify against cv2.stereoRectify.

RECTIFY_DUMP is tests/rectify_dump (cc_stereo_rectify on numbers from
stdin, printed with %.17g).  The same pairs go to cv2.stereoRectify
(CALIB_ZERO_DISPARITY, OpenCV's default): horizontal and vertical, brown,
rational and no distortion, alpha -1, 0, 0.5 and 1, the input's size and
a larger one.  Prints one "ok: ..." or "FAIL: ..." line per check (the
shell script counts them) and "rectify:" lines with the largest
differences found.

Tolerances:
  R1, R2                      1e-12 absolute (their entries are <= 1)
  fx, fy, P2's baseline term  1e-12 relative at alpha = -1
  E, F                        1e-10 relative to their largest entry, F
                              against F = K2^-T [T]x R K1^-1 (F22 = 1) as
                              cv2.stereoCalibrate defines it
  cx, cy; the alpha-scaled fx and baseline term, and Q
                              TOL below: in pixels, and relative
OpenCV takes the image corners and its 9 x 9 grid in single precision and
undistorts them with five fixed-point steps, where camcal converges to
1e-12: cx, cy and the alpha scale agree only to that precision.  Without
distortion only the floats remain (measured 5.4e-6 px, 1.2e-7 relative);
with the lenses below the five steps dominate (1.1e-4 px, 1.5e-6), and
grow with the lens (k1 = -0.4, k2 = 0.2: 1.6e-3 px, 3.2e-5).
"""
import subprocess
import sys

import cv2
import numpy as np

DUMP = sys.argv[1]
# (cx, cy in pixels, alpha-scaled values relative): 4-8 times the
# largest difference measured, without and with a lens
TOL = {False: (2e-5, 1e-6), True: (1e-3, 1e-5)}
worst = {"R": 0.0, "f": 0.0, "c": 0.0, "s": 0.0, "EF": 0.0, "Q": 0.0}


def check(what, cond, detail=""):
    print(("ok: " if cond else "FAIL: ") + what + ("" if cond else " " + detail))


def fmt(a):
    return " ".join("%.17g" % v for v in np.asarray(a, dtype=float).ravel())


def dump(K1, D1, K2, D2, R, T, size, alpha, new):
    text = " ".join([
        "%d %d %.17g %d %d" % (size[0], size[1], alpha, new[0], new[1]),
        fmt(K1), str(len(D1)), fmt(D1), fmt(K2), str(len(D2)), fmt(D2),
        fmt(R), fmt(T)])
    p = subprocess.run([DUMP], input=text, capture_output=True, text=True)
    if p.returncode != 0:
        return None, p.stderr.strip()
    out = {}
    for line in p.stdout.splitlines():
        w = line.split()
        out[w[0]] = np.array([float(v) for v in w[1:]])
    shapes = {"R1": (3, 3), "R2": (3, 3), "P1": (3, 4), "P2": (3, 4),
              "Q": (4, 4), "E": (3, 3), "F": (3, 3)}
    for k, s in shapes.items():
        out[k] = out[k].reshape(s)
    return out, ""


def rel(a, b):
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def epipolar(K1, K2, R, T):
    Tx = np.array([[0, -T[2], T[1]], [T[2], 0, -T[0]], [-T[1], T[0], 0]])
    E = Tx @ R
    F = np.linalg.inv(K2).T @ E @ np.linalg.inv(K1)
    return E, F / F[2, 2]


def case(name, K1, D1, K2, D2, R, T, size, alpha, new=(0, 0)):
    got, msg = dump(K1, D1, K2, D2, R, T, size, alpha, new)
    what = "%s alpha %g size %dx%d" % (name, alpha, *(new if new[0] else size))
    tol_px, tol_rel = TOL[len(D1) + len(D2) > 0]
    if got is None:
        check(what + ": rectified", False, msg)
        return
    R1, R2, P1, P2, Q, roi1, roi2 = cv2.stereoRectify(
        K1, np.array(D1), K2, np.array(D2), size, R, T, alpha=alpha,
        newImageSize=tuple(new), flags=cv2.CALIB_ZERO_DISPARITY)
    idx = 1 if abs(P2[1, 3]) > abs(P2[0, 3]) else 0
    check(what + ": vertical as OpenCV", got["vertical"][0] == idx)
    dR = max(np.max(np.abs(got["R1"] - R1)), np.max(np.abs(got["R2"] - R2)))
    worst["R"] = max(worst["R"], dR)
    check(what + ": R1, R2 to 1e-12", dR <= 1e-12, "(%.3g)" % dR)
    f = np.array([P1[0, 0], P1[1, 1], P2[0, 0], P2[1, 1], P2[idx, 3]])
    g = np.array([got["P1"][0, 0], got["P1"][1, 1], got["P2"][0, 0],
                  got["P2"][1, 1], got["P2"][idx, 3]])
    df = float(np.max(np.abs(g - f) / np.abs(f)))
    if alpha < 0:
        worst["f"] = max(worst["f"], df)
        check(what + ": fx, fy, baseline term to 1e-12", df <= 1e-12,
              "(%.3g)" % df)
    else:
        worst["s"] = max(worst["s"], df)
        check(what + ": scaled fx, fy, baseline term to %g" % tol_rel,
              df <= tol_rel, "(%.3g)" % df)
    c = np.array([P1[0, 2], P1[1, 2], P2[0, 2], P2[1, 2]])
    gc = np.array([got["P1"][0, 2], got["P1"][1, 2], got["P2"][0, 2],
                   got["P2"][1, 2]])
    dc = float(np.max(np.abs(gc - c)))
    worst["c"] = max(worst["c"], dc)
    check(what + ": cx, cy to %g px" % tol_px, dc <= tol_px,
          "(%.3g px)" % dc)
    # the rest of P agrees exactly: zeros and the one
    rest = np.ones((3, 4), bool)
    rest[0, 0] = rest[1, 1] = rest[0, 2] = rest[1, 2] = False
    check(what + ": P1's other entries", np.array_equal(got["P1"][rest],
                                                        P1[rest]))
    rest[idx, 3] = False
    check(what + ": P2's other entries", np.array_equal(got["P2"][rest],
                                                        P2[rest]))
    # Q: OpenCV's against camcal's, and camcal's against its own P1, P2
    dq = rel(got["Q"], Q)
    worst["Q"] = max(worst["Q"], dq)
    check(what + ": Q as OpenCV's to %g" % tol_rel, dq <= tol_rel,
          "(%.3g)" % dq)
    p1, p2 = got["P1"], got["P2"]
    tx = p2[idx, 3] / p2[0, 0]
    own = np.array([[1, 0, 0, -p1[0, 2]], [0, 1, 0, -p1[1, 2]],
                    [0, 0, 0, p1[0, 0]],
                    [0, 0, -1 / tx, (p1[idx, 2] - p2[idx, 2]) / tx]])
    check(what + ": Q from P1, P2", rel(got["Q"], own) <= 1e-14,
          "(%.3g)" % rel(got["Q"], own))
    E, F = epipolar(K1, K2, R, T)
    de = max(rel(got["E"], E), rel(got["F"], F))
    worst["EF"] = max(worst["EF"], de)
    check(what + ": E, F to 1e-10", de <= 1e-10, "(%.3g)" % de)


def main():
    K1 = np.array([[812.0, 0, 331.5], [0, 806.0, 243.25], [0, 0, 1]])
    K2 = np.array([[798.0, 0, 318.75], [0, 801.0, 236.5], [0, 0, 1]])
    brown1 = [-0.21, 0.065, 0.0012, -0.0008, -0.01]
    brown2 = [-0.19, 0.05, -0.0006, 0.0009, 0.004]
    rat1 = [-0.21, 0.065, 0.0012, -0.0008, -0.01, 0.02, 0.003, -0.001]
    rat2 = [-0.19, 0.05, -0.0006, 0.0009, 0.004, 0.01, -0.002, 0.0005]
    Rh = cv2.Rodrigues(np.array([0.012, -0.035, 0.021]))[0]
    Th = np.array([-0.12, 0.0021, -0.0013])
    Rv = cv2.Rodrigues(np.array([-0.02, 0.015, 0.03]))[0]
    Tv = np.array([0.0018, 0.118, 0.0025])
    size = (640, 480)
    for pair, R, T in (("horizontal", Rh, Th), ("vertical", Rv, Tv)):
        for lens, D1, D2 in (("none", [], []), ("brown", brown1, brown2),
                             ("rational", rat1, rat2)):
            for alpha in (-1, 0, 0.5, 1):
                case("%s %s" % (pair, lens), K1, D1, K2, D2, R, T, size,
                     alpha)
            case("%s %s" % (pair, lens), K1, D1, K2, D2, R, T, size, 0.5,
                 (800, 600))
            case("%s %s" % (pair, lens), K1, D1, K2, D2, R, T, size, -1,
                 (960, 540))
    print("rectify: largest differences from cv2.stereoRectify: "
          "R1 R2 %.3g, fx at alpha -1 %.3g (relative), cx cy %.3g px, "
          "scaled fx %.3g (relative), Q %.3g (relative), E F %.3g "
          "(relative)" % (worst["R"], worst["f"], worst["c"], worst["s"],
                          worst["Q"], worst["EF"]))


main()

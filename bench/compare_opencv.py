#!/usr/bin/env python3
"""Compare camcal with OpenCV's cv2.calibrateCamera: on one single-view,
non-coplanar rig (data/sample.txt by default), then on a joint calibration
of 13 synthetic views of a 9 x 6 chessboard; see bench/README.md.

    bench/compare_opencv.py [--camcal ./camcal] [--bench build/bench]
                            [--image-size WxH] [--min-time S] [FILE]

Both fit the same model: fx, fy, cx, cy (zero skew), k1, k2 (brown),
p1 = p2 = 0, k3 = 0, and the pose.  OpenCV starts from camcal's linear K
(CALIB_USE_INTRINSIC_GUESS, which OpenCV requires for non-coplanar object
points: without a guess it initialises K from planar homographies and
rejects a 3D rig).  camcal's time is measured in-process by
`build/bench --one FILE` (C, clock_gettime), OpenCV's in-process by
time.perf_counter() around cv2.calibrateCamera (which includes the Python
binding's argument conversion).  Both RMS figures are per point,
sqrt(sum |e_i|^2 / n) in pixels; this script checks that OpenCV's return
value is that.  Each part prints the time ratio OpenCV / camcal against
the target (>= 20x); the joint part also checks that both reach the same
minimum.

Exits 0 without comparing when cv2 cannot be imported.
"""
import argparse
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time


def import_cv2():
    """cv2 and numpy, or (None, reason).  Debian's python3-opencv is
    installed for /usr/bin/python3; when another python3 comes first in
    PATH (pyenv, a venv), run this script again under the system one."""
    try:
        import numpy
        import cv2
        return cv2, numpy, None
    except ImportError as e:
        reason = str(e)
    system = "/usr/bin/python3"
    if (os.environ.get("CAMCAL_CV2_REEXEC") is None and os.path.exists(system)
            and os.path.realpath(sys.executable) != os.path.realpath(system)):
        os.environ["CAMCAL_CV2_REEXEC"] = "1"
        sys.stdout.flush()
        os.execv(system, [system] + sys.argv)
    return None, None, reason


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("file", nargs="?", default="data/sample.txt")
    ap.add_argument("--camcal", default="./camcal")
    ap.add_argument("--bench", default="build/bench")
    ap.add_argument("--image-size", default=None,
                    help="WxH for OpenCV (default: 768x576 for the sample, "
                         "else the pixel extent)")
    ap.add_argument("--min-time", type=float, default=1.0,
                    help="seconds of repeats per timing (default 1)")
    return ap.parse_args()


def load_points(path, np):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].replace(",", " ").split()
            if not line:
                continue
            try:
                rows.append([float(v) for v in line])
            except ValueError:
                continue  # a header line
    a = np.array(rows, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 5:
        sys.exit("compare_opencv: %s: expected X Y Z x y rows" % path)
    return np.ascontiguousarray(a[:, :3]), np.ascontiguousarray(a[:, 3:])


def yaml_seq(text, key):
    """The numbers of a flow sequence `key: [a, b, ...]` (top level)."""
    m = re.search(r"^%s: \[([^\]]*)\]" % re.escape(key), text, re.M)
    return [float(v) for v in m.group(1).split(",")] if m else None


def yaml_K(text):
    m = re.search(r"^K:\n- \[([^\]]*)\]\n- \[([^\]]*)\]\n- \[([^\]]*)\]",
                  text, re.M)
    if not m:
        sys.exit("compare_opencv: no K in camcal's output")
    return [[float(v) for v in m.group(i).split(",")] for i in (1, 2, 3)]


def camcal_yaml(args, extra):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "cam.yaml")
        cmd = [args.camcal, "calibrate"] + extra + [args.file, "-o", out]
        r = subprocess.run(cmd, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            sys.exit("compare_opencv: %s failed: %s" % (" ".join(cmd),
                                                       r.stderr.strip()))
        with open(out) as f:
            return f.read()


def camcal_inprocess(args):
    cmd = [args.bench, "--one", args.file, "--min-time", str(args.min_time)]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True)
    if r.returncode != 0 or "camcal_one" not in r.stdout:
        sys.exit("compare_opencv: %s failed: %s" % (" ".join(cmd),
                                                   r.stderr.strip()))
    kv = dict(t.split("=", 1) for t in r.stdout.split()[1:])
    return kv


T_RATIO = 20.0  # OpenCV's time / camcal's, at least (both parts)


def verdict(ok):
    return "PASS" if ok else "FAIL"


def timed(fn, min_time, min_runs=10):
    t, total = [], 0.0
    while len(t) < min_runs or total < min_time:
        t0 = time.perf_counter()
        res = fn()
        dt = time.perf_counter() - t0
        t.append(dt)
        total += dt
    return statistics.median(t), min(t), len(t), res


def rms_per_point(img, proj, np):
    d = img - proj.reshape(-1, 2)
    return math.sqrt(float(np.sum(d * d)) / len(img))


# Part 2: joint calibration of a planar board, as OpenCV's calibration
# sample does it (left01..13.jpg: 13 views of a 9 x 6 chessboard, 640 x 480).
JW, JH = 640, 480
JCOLS, JROWS, JSQUARE = 9, 6, 25.0  # inner corners, mm
JVIEWS = 13
JNOISE = 0.2  # px
JSEED = 20240613
# the camera: fx ~ fy ~ 530 as OpenCV's sample gives, brown k1 k2
JK = (531.2, 529.7, 322.4, 241.7)
JDIST = (-0.28, 0.09)


def joint_views(cv2, np):
    """The 13 views: each a seeded pose of the board (tilted up to ~35
    degrees about x and y, turned up to ~17 about z, 300..500 mm away,
    every corner inside the image), projected by cv2.projectPoints, with
    0.2 px of seeded noise; rounded to float32 (calibrateCamera's type), so
    that both libraries fit the same numbers."""
    rng = np.random.default_rng(JSEED)
    K = np.array([[JK[0], 0, JK[2]], [0, JK[1], JK[3]], [0, 0, 1.0]])
    dist = np.array([JDIST[0], JDIST[1], 0, 0, 0])
    k = np.arange(JCOLS * JROWS)
    obj = np.stack([JSQUARE * (k % JCOLS), JSQUARE * (k // JCOLS),
                    np.zeros(len(k))], axis=1)
    centre = np.array([JSQUARE * (JCOLS - 1) / 2, JSQUARE * (JROWS - 1) / 2,
                       0])
    views, tries = [], 0
    while len(views) < JVIEWS:
        tries += 1
        if tries > 1000:
            sys.exit("compare_opencv: no 13 board poses inside the image")
        ax, ay, az = rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), \
            rng.uniform(-0.3, 0.3)
        R = cv2.Rodrigues(np.array([ax, ay, az]))[0]
        pos = np.array([rng.uniform(-60, 60), rng.uniform(-40, 40),
                        rng.uniform(300, 500)])
        t = pos - R @ centre
        proj, _ = cv2.projectPoints(obj, cv2.Rodrigues(R)[0], t, K, dist)
        proj = proj.reshape(-1, 2)
        noisy = proj + rng.normal(0, JNOISE, proj.shape)
        cam = obj @ R.T + t
        if (cam[:, 2] <= 0).any() or (noisy[:, 0] < 5).any() or \
                (noisy[:, 0] > JW - 6).any() or (noisy[:, 1] < 5).any() or \
                (noisy[:, 1] > JH - 6).any():
            continue  # a corner outside the image: draw another pose
        views.append(noisy.astype(np.float32))
    return obj.astype(np.float32), views, tries


def camcal_joint(args, files):
    cmd = [args.bench, "--one-joint"] + files + ["--min-time",
                                                 str(args.min_time)]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True)
    if r.returncode != 0 or "camcal_one_joint" not in r.stdout:
        sys.exit("compare_opencv: %s failed: %s" % (" ".join(cmd[:2]),
                                                   r.stderr.strip()))
    return dict(t.split("=", 1) for t in r.stdout.split()[1:])


def joint(args, cv2, np):
    obj, views, tries = joint_views(cv2, np)
    n = len(obj) * len(views)
    with tempfile.TemporaryDirectory() as d:
        files = []
        for v, img in enumerate(views):
            path = os.path.join(d, "view%02d.txt" % (v + 1))
            with open(path, "w") as f:
                f.write("# X Y Z x y (float32 values, exactly)\n")
                for P, p in zip(obj, img):
                    f.write("%r %r %r %r %r\n" % (float(P[0]), float(P[1]),
                            float(P[2]), float(p[0]), float(p[1])))
            files.append(path)
        one = camcal_joint(args, files)
    objs = [obj.reshape(-1, 1, 3)] * len(views)
    imgs = [img.reshape(-1, 1, 2) for img in views]
    flags = cv2.CALIB_ZERO_TANGENT_DIST | cv2.CALIB_FIX_K3

    def run():
        return cv2.calibrateCamera(objs, imgs, (JW, JH), None, None,
                                   flags=flags)

    med, mn, runs, res = timed(run, args.min_time)
    rms_cv, K, dist, rvecs, tvecs = res
    # OpenCV's RMS recomputed: sqrt(sum over all views |e|^2 / n)
    sse, obj64 = 0.0, obj.astype(np.float64)  # float32 in, float32 out
    for img, rv, tv in zip(views, rvecs, tvecs):
        proj, _ = cv2.projectPoints(obj64, rv, tv, K, dist)
        e = img.astype(np.float64) - proj.reshape(-1, 2)
        sse += float(np.sum(e * e))
    rms_cv_check = math.sqrt(sse / n)
    dist = dist.ravel()
    cam_ms, cv_ms = float(one["median_ms"]), med * 1e3
    rms_cam = float(one["rms_px"])

    print()
    print("camcal vs OpenCV %s: joint calibration, %d views of a %d x %d "
          "chessboard (%g mm squares)," % (cv2.__version__, len(views),
                                          JCOLS, JROWS, JSQUARE))
    print("  %d points, image %dx%d.  Synthetic, numpy seed %d: camera fx "
          "%g fy %g cx %g cy %g," % (n, JW, JH, JSEED, *JK))
    print("  brown k1 %g k2 %g; %d board poses (%d drawn; a pose with a "
          "corner outside the image" % (JDIST[0], JDIST[1], len(views),
                                        tries))
    print("  is drawn again) projected by cv2.projectPoints, %.1f px of "
          "noise, rounded to float32" % JNOISE)
    print("  for both libraries.")
    print("  model: fx fy cx cy, zero skew, brown k1 k2 (camcal --joint "
          "--distortion brown --radial 2")
    print("  --zero-skew, in-process `bench --one-joint`; OpenCV "
          "calibrateCamera, CALIB_ZERO_TANGENT_DIST |")
    print("  CALIB_FIX_K3, no intrinsic guess (OpenCV starts from its own "
          "planar initialisation),")
    print("  default criteria).  Median over >= %g s and >= 10 calls each."
          % args.min_time)
    print()
    print("  %-34s %18s %18s %12s" % ("", "camcal", "OpenCV", "|diff|/sigma"))
    print("  %-34s %15.4f ms %15.4f ms" % ("time per calibration (median)",
                                           cam_ms, cv_ms))
    print("  %-34s %15.4f ms %15.4f ms" % ("  fastest run",
                                           float(one["min_ms"]), mn * 1e3))
    print("  %-34s %18s %18d" % ("  runs", one["runs"], runs))
    print("  %-34s %18.9f %18.9f" % ("RMS px (per point)", rms_cam, rms_cv))
    worst = 0.0
    rows = (("fx", K[0, 0], "sigma_fx"), ("fy", K[1, 1], "sigma_fy"),
            ("cx", K[0, 2], "sigma_cx"), ("cy", K[1, 2], "sigma_cy"),
            ("k1", dist[0], "sigma_k1"), ("k2", dist[1], "sigma_k2"))
    for name, cv, sig in rows:
        cam = float(one[name])
        z = abs(cam - cv) / float(one[sig])
        worst = max(worst, z)
        print("  %-34s %18.9f %18.9f %12.2e" % (name, cam, cv, z))
    print("  %-34s %18s %18s" % ("iterations", one["iterations"],
                                 "<= 30 (not reported)"))
    print()
    rel = abs(rms_cam - rms_cv) / rms_cv
    same = rel <= 1e-6 and worst <= 1e-3
    print("  RMS check: OpenCV's return value %.9f px, recomputed with "
          "projectPoints %.9f px" % (rms_cv, rms_cv_check))
    print("  same minimum? RMS differs by %.2e relative (<= 1e-6), the "
          "parameters by at most" % rel)
    print("    %.2e of camcal's 1-sigma (<= 1e-3): %s" % (
        worst, "yes" if same else "NO"))
    print("  time ratio OpenCV / camcal: %.2f (camcal %s)" %
          (cv_ms / cam_ms, "faster" if cv_ms > cam_ms else "slower"))
    print("  target: joint, OpenCV / camcal >= %.0fx: %.2fx  %s" %
          (T_RATIO, cv_ms / cam_ms, verdict(cv_ms / cam_ms >= T_RATIO)))
    print("  target: the same minimum (RMS and parameters above): %s" %
          verdict(same))


def main():
    args = parse_args()
    cv2, np, why = import_cv2()
    if cv2 is None:
        print("compare_opencv: skipped: cannot import cv2 (%s); install "
              "python3-opencv (Debian: apt-get install python3-opencv) "
              "for %s" % (why, sys.executable))
        return 0
    for exe in (args.camcal, args.bench):
        if not os.access(exe, os.X_OK):
            print("compare_opencv: skipped: %s is not an executable (run "
                  "`make camcal` and build the bench first)" % exe)
            return 0
    obj, img = load_points(args.file, np)
    n = len(obj)
    if args.image_size:
        w, h = (int(v) for v in args.image_size.lower().split("x"))
    elif os.path.basename(args.file) == "sample.txt":
        w, h = 768, 576  # data/README.md
    else:
        w, h = int(math.ceil(img[:, 0].max())) + 1, \
            int(math.ceil(img[:, 1].max())) + 1

    # camcal: the linear K (OpenCV's starting point) and the same fit
    lin = yaml_K(camcal_yaml(args, ["--linear"]))
    K0 = np.array([[lin[0][0], 0.0, lin[0][2]],
                   [0.0, lin[1][1], lin[1][2]],
                   [0.0, 0.0, 1.0]])
    ref = camcal_yaml(args, ["--distortion", "brown", "--radial", "2",
                             "--zero-skew"])
    cK = np.array(yaml_K(ref))
    cdist = np.array(yaml_seq(ref, "  coefficients"))  # k1 k2 p1 p2 k3
    crvec = np.array(yaml_seq(ref, "rvec"))
    ct = np.array(yaml_seq(ref, "t"))
    one = camcal_inprocess(args)

    # OpenCV
    flags = (cv2.CALIB_USE_INTRINSIC_GUESS | cv2.CALIB_ZERO_TANGENT_DIST |
             cv2.CALIB_FIX_K3)
    objf = [obj.astype(np.float32).reshape(-1, 1, 3)]
    imgf = [img.astype(np.float32).reshape(-1, 1, 2)]
    crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 30,
            sys.float_info.epsilon)  # OpenCV's default

    def run():
        return cv2.calibrateCamera(objf, imgf, (w, h), K0.copy(),
                                   np.zeros(5), flags=flags, criteria=crit)

    try:
        cv2.calibrateCamera(objf, imgf, (w, h), None, None,
                            flags=cv2.CALIB_ZERO_TANGENT_DIST |
                            cv2.CALIB_FIX_K3)
        no_guess = "it did not (it accepted the rig)"
    except cv2.error as e:
        m = re.search(r"error: \([^)]*\) ([^\n]*?) in function", str(e))
        no_guess = '"%s"' % (m.group(1) if m else str(e).strip())

    med, mn, runs, res = timed(run, args.min_time)
    rms_cv, K, dist, rvecs, tvecs = res
    proj, _ = cv2.projectPoints(obj, rvecs[0], tvecs[0], K, dist)
    rms_cv_check = rms_per_point(img, proj, np)
    # camcal's camera through OpenCV's projection: the same model?
    cproj, _ = cv2.projectPoints(obj, crvec, ct, cK, cdist)
    rms_camcal_in_cv = rms_per_point(img, cproj, np)

    cam_ms = float(one["median_ms"])
    cv_ms = med * 1e3
    print("camcal vs OpenCV %s: %s, %d points, image %dx%d" %
          (cv2.__version__, args.file, n, w, h))
    print("  model: fx fy cx cy, zero skew, brown k1 k2 free, p1 = p2 = 0, "
          "k3 = 0 (camcal --distortion brown")
    print("  --radial 2 --zero-skew; OpenCV CALIB_USE_INTRINSIC_GUESS | "
          "CALIB_ZERO_TANGENT_DIST | CALIB_FIX_K3,")
    print("  default criteria COUNT+EPS 30 / DBL_EPSILON), OpenCV seeded "
          "with camcal's linear K (skew dropped):")
    print("    K0 = fx %.4f fy %.4f cx %.4f cy %.4f" %
          (K0[0, 0], K0[1, 1], K0[0, 2], K0[1, 2]))
    print("  OpenCV gets float32 points (calibrateCamera accepts only "
          "CV_32F point arrays).")
    print("  Without CALIB_USE_INTRINSIC_GUESS OpenCV refuses this rig: %s"
          % no_guess)
    if os.environ.get("CAMCAL_CV2_REEXEC"):
        print("  (run under %s: cv2 was not importable from the python3 "
              "first in PATH)" % sys.executable)
    print()
    print("  %-34s %16s %16s" % ("", "camcal", "OpenCV"))
    print("  %-34s %13.4f ms %13.4f ms" % ("time per calibration (median)",
                                            cam_ms, cv_ms))
    print("  %-34s %13.4f ms %13.4f ms" % ("  fastest run",
                                            float(one["min_ms"]), mn * 1e3))
    print("  %-34s %16s %16d" % ("  runs", one["runs"], runs))
    print("  %-34s %16.6f %16.6f" % ("RMS px (per point)",
                                     float(one["rms_px"]), rms_cv))
    print("  %-34s %16.4f %16.4f" % ("fx", float(one["fx"]), K[0, 0]))
    print("  %-34s %16.4f %16.4f" % ("fy", float(one["fy"]), K[1, 1]))
    print("  %-34s %16.4f %16.4f" % ("cx", float(one["cx"]), K[0, 2]))
    print("  %-34s %16.4f %16.4f" % ("cy", float(one["cy"]), K[1, 2]))
    print("  %-34s %16.6f %16.6f" % ("k1", float(one["k1"]), dist.ravel()[0]))
    print("  %-34s %16.6f %16.6f" % ("k2", float(one["k2"]), dist.ravel()[1]))
    print("  %-34s %16s %16s" % ("iterations", one["iterations"],
                                 "<= 30 (not reported)"))
    print()
    print("  time ratio OpenCV / camcal: %.2f (camcal %s)" %
          (cv_ms / cam_ms, "faster" if cv_ms > cam_ms else "slower"))
    print("  target: single view, OpenCV / camcal >= %.0fx: %.2fx  %s" %
          (T_RATIO, cv_ms / cam_ms, verdict(cv_ms / cam_ms >= T_RATIO)))
    print("  RMS check: OpenCV's return value %.6f px, recomputed with "
          "projectPoints as" % rms_cv)
    print("    sqrt(sum |e_i|^2 / n) = %.6f px: %s" % (
        rms_cv_check, "same definition as camcal (design §5), no conversion"
        if abs(rms_cv_check - rms_cv) < 1e-6 * max(rms_cv, 1) else
        "DIFFERENT definitions"))
    print("  camcal's camera projected by cv2.projectPoints: RMS %.6f px "
          "(camcal says %.6f):" % (rms_camcal_in_cv, float(one["rms_px"])))
    print("    %s" % ("the same model in both libraries"
                      if abs(rms_camcal_in_cv - float(one["rms_px"])) < 1e-6
                      else "the models differ"))
    print("  RMS difference camcal - OpenCV: %+.3g px" %
          (float(one["rms_px"]) - rms_cv))
    joint(args, cv2, np)
    return 0


if __name__ == "__main__":
    sys.exit(main())

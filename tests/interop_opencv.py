"""interop_opencv.py DIR CAMCAL [LENSPROBE] - OpenCV's side of tests/interop_opencv.sh.

DIR holds what the shell script made from data/sample.txt: cam.yaml
(camcal), cam.opencv.yaml, cam.ros.yaml, info.txt (camcal info --sensor
6.4x4.8) and info0.txt (camcal info).  Prints one "ok: ..." or
"FAIL: ..." line per check; the shell script counts them.

Numbers are compared with ==: camcal writes %.17g and OpenCV reads doubles
back exactly, so anything else is a bug.  The fields of view are printed
by `info` with 15 significant digits, hence the 1e-13 there.

With LENSPROBE (tests/lensprobe, which prints the lens models to the last
bit), the lens models too: projection against cv2.projectPoints and
cv2.fisheye.projectPoints to 1e-9 px, undistortion against
cv2.undistortPointsIter and cv2.fisheye.undistortPoints, and calibration
against cv2.calibrateCamera and cv2.fisheye.calibrate on the same
synthetic views.  "lens:" lines give the comparison's figures.
"""
import math
import os
import subprocess
import sys

import cv2
import numpy as np

DIR, CAMCAL = sys.argv[1], sys.argv[2]
PROBE = sys.argv[3] if len(sys.argv) > 3 else None
SENSOR = (6.4, 4.8)  # mm, as given to info --sensor


def check(what, cond, detail=""):
    print(("ok: " if cond else "FAIL: ") + what + ("" if cond else " " + detail))


def path(name):
    return os.path.join(DIR, name)


def camcal_yaml(name):
    """The numbers of a camcal camera file, with a YAML parser of its own."""
    text = open(path(name)).read()
    try:
        import yaml  # PyYAML, strings only: the floats are ours to parse
        doc = yaml.load(text, Loader=yaml.BaseLoader)
        return {
            "size": [int(v) for v in doc["image_size"]],
            "K": [[float(v) for v in row] for row in doc["K"]],
            "D": [float(v) for v in doc["distortion"]["coefficients"]],
            "rms": float(doc["fit"]["rms_px"]),
        }
    except ImportError:
        return camcal_lines(text)


def camcal_lines(text):
    """Without PyYAML: the fixed block layout camcal writes."""
    lines = text.splitlines()

    def flow(s):
        return [float(v) for v in s[s.index("[") + 1:s.rindex("]")].split(",")]

    def under(block, key):
        i = lines.index(block + ":")
        for line in lines[i + 1:]:
            if line.startswith("  " + key + ":"):
                return line.split(":", 1)[1]
        raise KeyError(key)

    size = next(l for l in lines if l.startswith("image_size:"))
    k = lines.index("K:")
    return {
        "size": [int(v) for v in flow(size)],
        "K": [flow(lines[k + 1 + i]) for i in range(3)],
        "D": flow(under("distortion", "coefficients")),
        "rms": float(under("fit", "rms_px")),
    }


def storage(name):
    """cv2.FileStorage of a file; a ROS file gets OpenCV's header first."""
    text = open(path(name)).read()
    if not text.startswith("%YAML"):
        text = "%YAML:1.0\n---\n" + text
    return cv2.FileStorage(text, cv2.FILE_STORAGE_READ | cv2.FILE_STORAGE_MEMORY)


def seq(node):
    return [node.at(i).real() for i in range(node.size())]


def same(what, got, want):
    got, want = list(got), list(want)
    check(what, got == want, "%r != %r" % (got, want))


def opencv_file(cam):
    fs = cv2.FileStorage(path("cam.opencv.yaml"), cv2.FILE_STORAGE_READ)
    check("cv2.FileStorage opens the OpenCV file", fs.isOpened())
    K, D = fs.getNode("camera_matrix").mat(), fs.getNode("distortion_coefficients").mat()
    check("camera_matrix is a 3x3 double matrix", K is not None and K.shape == (3, 3)
          and K.dtype == np.float64)
    check("distortion_coefficients is 1x5", D is not None and D.shape == (1, 5))
    same("OpenCV K == camcal K, every bit", K.flatten().tolist(), sum(cam["K"], []))
    same("OpenCV D == camcal D, every bit", D.flatten().tolist(), cam["D"])
    same("OpenCV image size", [fs.getNode("image_width").real(),
                               fs.getNode("image_height").real()], cam["size"])
    same("OpenCV avg_reprojection_error == camcal rms_px",
         [fs.getNode("avg_reprojection_error").real()], [cam["rms"]])
    fs.release()


def ros_file(cam):
    fs = storage("cam.ros.yaml")
    K = sum(cam["K"], [])
    same("ROS camera_matrix == camcal K", seq(fs.getNode("camera_matrix").getNode("data")), K)
    same("ROS distortion == camcal D",
         seq(fs.getNode("distortion_coefficients").getNode("data")), cam["D"])
    check("ROS distortion_model is plumb_bob",
          fs.getNode("distortion_model").string() == "plumb_bob")
    same("ROS rectification is I", seq(fs.getNode("rectification_matrix").getNode("data")),
         [1, 0, 0, 0, 1, 0, 0, 0, 1])
    same("ROS projection is [K | 0]", seq(fs.getNode("projection_matrix").getNode("data")),
         K[0:3] + [0] + K[3:6] + [0] + K[6:9] + [0])
    same("ROS image size", [fs.getNode("image_width").real(),
                            fs.getNode("image_height").real()], cam["size"])
    fs.release()


def info(name):
    out = {}
    for line in open(path(name)):
        key, _, value = line.rstrip("\n").partition(": ")
        out[key] = value
    return out


def close(what, got, want, tol=1e-13):
    check(what, abs(got - want) <= tol * max(abs(want), 1), "%.17g != %.17g" % (got, want))


def fov(cam):
    K = np.array(cam["K"])
    w, h = cam["size"]
    fovx, fovy, f, pp, aspect = cv2.calibrationMatrixValues(K, (w, h), *SENSOR)
    s, s0 = info("info.txt"), info("info0.txt")
    close("info horizontal fov == cv2.calibrationMatrixValues fovx",
          float(s["horizontal fov (deg)"]), fovx)
    close("info vertical fov == cv2.calibrationMatrixValues fovy",
          float(s["vertical fov (deg)"]), fovy)
    close("info fov without --sensor is the same", float(s0["horizontal fov (deg)"]), fovx)
    close("info focal length (mm) == cv2 focalLength", float(s["focal length (mm)"]), f)
    ppx, ppy = (float(v) for v in s["principal point (mm)"].split())
    close("info principal point (mm) == cv2 principalPoint x", ppx, pp[0])
    close("info principal point (mm) == cv2 principalPoint y", ppy, pp[1])
    # cv2's aspectRatio is fy/fx; camcal's (design §5) is alpha/beta
    close("info aspect ratio == 1 / cv2 aspectRatio", float(s["aspect ratio"]), 1 / aspect)
    # the diagonal: the angle between the rays of opposite corners
    a = np.linalg.solve(K, [0, 0, 1.0])
    b = np.linalg.solve(K, [w, h, 1.0])
    diag = math.degrees(math.acos(a.dot(b) / np.linalg.norm(a) / np.linalg.norm(b)))
    close("info diagonal fov == angle of the corner rays", float(s["diagonal fov (deg)"]),
          diag, 1e-9)


def camcal(*args, stdin=None):
    return subprocess.run([CAMCAL] + list(args), input=stdin, capture_output=True, text=True)


def opencv_writes():
    """A file OpenCV wrote, through camcal and back to OpenCV unchanged."""
    K = np.array([[1234.5678901234567, 0, 401.25], [0, 1230.0000000000002, 299.75], [0, 0, 1]])
    D = np.array([[-0.21, 0.075, 1.25e-3, -7.5e-4, 0.0123456789]])
    fs = cv2.FileStorage(path("native.yaml"), cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", 800)
    fs.write("image_height", 600)
    fs.write("camera_matrix", K)
    fs.write("distortion_coefficients", D)
    fs.write("avg_reprojection_error", 0.3141592653589793)
    fs.release()
    r = camcal("convert", "--format", "camcal", path("native.yaml"))
    check("camcal reads OpenCV's own file", r.returncode == 0, r.stderr)
    r = camcal("convert", "--format", "opencv", "-o", path("back.yaml"), "-", stdin=r.stdout)
    check("camcal converts it back to OpenCV", r.returncode == 0, r.stderr)
    fs = cv2.FileStorage(path("back.yaml"), cv2.FILE_STORAGE_READ)
    same("OpenCV -> camcal -> OpenCV keeps K", fs.getNode("camera_matrix").mat().flatten(),
         K.flatten())
    same("OpenCV -> camcal -> OpenCV keeps D", fs.getNode("distortion_coefficients").mat()
         .flatten(), D.flatten())
    same("OpenCV -> camcal -> OpenCV keeps size and RMS",
         [fs.getNode("image_width").real(), fs.getNode("image_height").real(),
          fs.getNode("avg_reprojection_error").real()], [800, 600, 0.3141592653589793])


# ---------------------------------------------------------------------------
# The lens models against OpenCV's own functions

W, H = 1280, 960
NAMES = ["k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4",
         "tau_x", "tau_y"]
MODELS = [  # name, camcal model, coefficient count, OpenCV flags
    ("brown", "brown", 5, 0),
    ("rational", "rational", 8, cv2.CALIB_RATIONAL_MODEL),
    ("rational+thin-prism", "rational", 12,
     cv2.CALIB_RATIONAL_MODEL | cv2.CALIB_THIN_PRISM_MODEL),
    ("rational+thin-prism+tilt", "rational", 14,
     cv2.CALIB_RATIONAL_MODEL | cv2.CALIB_THIN_PRISM_MODEL | cv2.CALIB_TILTED_MODEL),
]


def write_camcal(name, K, R, t, model, D):
    """A camcal camera file; K without skew, or with cv::fisheye's."""
    fx, fy, cx, cy, s = K[0, 0], K[1, 1], K[0, 2], K[1, 2], K[0, 1]
    th = 90.0 if s == 0 else math.degrees(math.atan2(fx, -s))
    beta = fy if s == 0 else fy * math.sin(math.radians(th))
    row = lambda r: "- [%s]" % ", ".join("%.17g" % v for v in r)
    lines = ["camcal: 1", "model: perspective", "K:"] + [row(r) for r in K]
    lines.append("intrinsics: {alpha: %.17g, beta: %.17g, theta_deg: %.17g, "
                 "x0: %.17g, y0: %.17g}" % (fx, beta, th, cx, cy))
    lines += ["R:"] + [row(r) for r in R]
    lines.append("t: [%s]" % ", ".join("%.17g" % v for v in t))
    lines.append("distortion: {model: %s, coefficients: [%s]}"
                 % (model, ", ".join("%.17g" % v for v in D)))
    with open(path(name), "w") as f:
        f.write("\n".join(lines) + "\n")


def probe(what, name, rows):
    text = "\n".join(" ".join("%.17g" % v for v in r) for r in rows) + "\n"
    r = subprocess.run([PROBE, what, path(name)], input=text, capture_output=True,
                       text=True)
    if r.returncode != 0:
        raise RuntimeError(r.stderr)
    return np.array([[float(v) for v in l.split()] for l in r.stdout.splitlines()])


def random_lens(rng, n, fisheye):
    """Coefficients of a lens that is monotonic over the whole image."""
    if fisheye:
        return np.array([rng.uniform(-.03, -.01), rng.uniform(.001, .004),
                         rng.uniform(-5e-4, -1e-4), rng.uniform(1e-5, 3e-5)])
    D = np.zeros(n)
    D[:5] = [rng.uniform(-.3, -.1), rng.uniform(0, .1), rng.uniform(-.002, .002),
             rng.uniform(-.002, .002), rng.uniform(-.01, .01)]
    if n >= 8:
        D[5:8] = [rng.uniform(0, .2), rng.uniform(-.05, .05), rng.uniform(-.01, .01)]
    if n >= 12:
        D[8:12] = rng.uniform(-.002, .002, 4)
    if n >= 14:
        D[12:14] = rng.uniform(-.02, .02, 2)
    return D


def lens_case(rng, n, fisheye):
    """A camera (K, rvec, R, t, D) and ideal points over the whole image."""
    f = rng.uniform(350, 420) if fisheye else rng.uniform(700, 900)
    K = np.array([[f, 0, W / 2 + rng.uniform(-20, 20)],
                  [0, f * rng.uniform(.98, 1.02), H / 2 + rng.uniform(-20, 20)],
                  [0, 0, 1.0]])
    rvec = rng.uniform(-1, 1, 3)
    R, _ = cv2.Rodrigues(rvec)
    t = rng.uniform(-1, 1, 3)
    D = random_lens(rng, n, fisheye)
    if fisheye:  # OpenCV's fisheye takes theta = atan(r): rays in front only
        th, ph = np.radians(rng.uniform(0, 80, 3000)), rng.uniform(0, 2 * np.pi, 3000)
        xn = np.stack([np.tan(th) * np.cos(ph), np.tan(th) * np.sin(ph)], 1)
    else:
        xn = np.stack([rng.uniform(-W / 2 / f, W / 2 / f, 3000) * 1.1,
                       rng.uniform(-H / 2 / f, H / 2 / f, 3000) * 1.1], 1)
    return K, rvec, R, t, D, xn


def lens_projection():
    rng = np.random.RandomState(20)
    for name, model, n, _ in MODELS + [("fisheye", "fisheye", 4, None)]:
        fe = model == "fisheye"
        K, rvec, R, t, D, xn = lens_case(rng, n, fe)
        z = rng.uniform(1, 10, len(xn))
        P = (np.stack([xn[:, 0] * z, xn[:, 1] * z, z], 1) - t) @ R
        write_camcal("lens.yaml", K, R, t, model, D)
        ours = probe("project", "lens.yaml", P)
        if fe:
            cv, _ = cv2.fisheye.projectPoints(P.reshape(-1, 1, 3), rvec, t, K, D)
        else:
            cv, _ = cv2.projectPoints(P, rvec, t, K, D)
        cv = cv.reshape(-1, 2)
        d = np.abs(ours - cv).max()
        check("lens: %s projection == cv2 to 1e-9 px (%d points, worst %.2g px)"
              % (name, len(P), d), d <= 1e-9 and not np.isnan(ours).any())


def lens_undistortion():
    """Where OpenCV's iteration converges camcal gives its point; camcal's
    round trip is at rounding everywhere, OpenCV's default is not."""
    rng = np.random.RandomState(21)
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 1e-15)
    for name, model, n, _ in MODELS + [("fisheye", "fisheye", 4, None)]:
        fe = model == "fisheye"
        K, rvec, R, t, D, xn = lens_case(rng, n, fe)
        write_camcal("lens.yaml", K, np.eye(3), np.zeros(3), model, D)
        px = probe("distort", "lens.yaml", xn)
        ours = probe("undistort", "lens.yaml", px)
        src = px.reshape(-1, 1, 2)
        if fe:
            dflt = cv2.fisheye.undistortPoints(src, K, D).reshape(-1, 2)
            it = cv2.fisheye.undistortPoints(src, K, D, criteria=crit).reshape(-1, 2)
        else:
            dflt = cv2.undistortPoints(src, K, D).reshape(-1, 2)
            it = cv2.undistortPointsIter(src, K, D, None, None, crit).reshape(-1, 2)
        rt = lambda u: np.hypot(*(probe("distort", "lens.yaml", u) - px).T)
        mine, theirs, their_it = rt(ours), rt(dflt), rt(it)
        conv = their_it <= 1e-9
        agree = np.abs(ours[conv] - it[conv]).max() if conv.any() else 0
        check("lens: %s undistortion == cv2 where it converges (%d of %d, "
              "worst %.2g)" % (name, conv.sum(), len(px), agree),
              conv.sum() > len(px) / 2 and agree <= 1e-12)
        check("lens: %s undistortion round trip %.2g px (cv2 default %.2g px, "
              "iterated %.2g px)" % (name, mine.max(), theirs.max(), their_it.max()),
              mine.max() <= 1e-9 and np.abs(ours - xn).max() <= 1e-12)


def unproject_undistort():
    """camcal unproject --undistort against cv2.undistortPoints(..., P=K)
    iterated to convergence (1000 iterations, eps 1e-15), where OpenCV's
    iteration converges (its own round trip within 1e-9 px)."""
    rng = np.random.RandomState(22)
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 1e-15)
    for name, model, n, _ in MODELS + [("fisheye", "fisheye", 4, None)]:
        fe = model == "fisheye"
        K, rvec, R, t, D, xn = lens_case(rng, n, fe)
        write_camcal("unp.yaml", K, np.eye(3), np.zeros(3), model, D)
        z = rng.uniform(1, 10, len(xn))
        P = np.stack([xn[:, 0] * z, xn[:, 1] * z, z], 1)
        text = "\n".join("%.17g %.17g %.17g" % tuple(r) for r in P) + "\n"
        r = camcal("project", path("unp.yaml"), "-", stdin=text)
        if r.returncode != 0:
            check("unproject: %s project" % name, False, r.stderr)
            continue
        px = np.array([[float(v) for v in l.split()] for l in r.stdout.splitlines()])
        r = camcal("unproject", "--undistort", path("unp.yaml"), "-", stdin=r.stdout)
        if r.returncode != 0:
            check("unproject --undistort: %s" % name, False, r.stderr)
            continue
        ours = np.array([[float(v) for v in l.split()] for l in r.stdout.splitlines()])
        src = px.reshape(-1, 1, 2)
        if fe:
            it = cv2.fisheye.undistortPoints(src, K, D, R=np.eye(3), P=K,
                                             criteria=crit).reshape(-1, 2)
            back, _ = cv2.fisheye.projectPoints(
                np.hstack([np.linalg.solve(K, np.vstack([it.T, np.ones(len(it))])).T])
                .reshape(-1, 1, 3), np.zeros(3), np.zeros(3), K, D)
        else:
            it = cv2.undistortPointsIter(src, K, D, None, K, crit).reshape(-1, 2)
            back, _ = cv2.projectPoints(
                np.linalg.solve(K, np.vstack([it.T, np.ones(len(it))])).T,
                np.zeros(3), np.zeros(3), K, D)
        conv = np.hypot(*(back.reshape(-1, 2) - px).T) <= 1e-9
        agree = np.abs(ours[conv] - it[conv]).max() if conv.any() else 0
        ideal = (K @ np.vstack([xn.T, np.ones(len(xn))]))[:2].T
        truth = np.abs(ours - ideal).max()
        check("unproject --undistort: %s == cv2.undistortPoints(P=K) iterated, where it "
              "converges (%d of %d, worst %.2g px; the ideal pixel to %.2g px)"
              % (name, conv.sum(), len(px), agree, truth),
              conv.sum() > len(px) / 2 and agree <= 1e-9 and truth <= 1e-9)


def board_views(rng, K, D, fisheye, nv=20, sigma=0.3):
    """nv views of a 10 x 7 board (30 mm) anywhere in the image, float32
    pixels (what cv2.calibrateCamera takes), all points in front."""
    obj = np.array([[30.0 * (j % 10), 30.0 * (j // 10), 0] for j in range(70)],
                   np.float32)
    views = []
    while len(views) < nv:
        ang, a = math.radians(rng.uniform(10, 50)), rng.uniform(0, 2 * np.pi)
        rvec = np.array([ang * math.cos(a), ang * math.sin(a), rng.uniform(-.5, .5)])
        R, _ = cv2.Rodrigues(rvec)
        u, v = rng.uniform(.1 * W, .9 * W), rng.uniform(.1 * H, .9 * H)
        ray = [(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], 1.0]
        if fisheye:  # the board's centre 0-70 degrees off the axis
            th, ph = math.radians(rng.uniform(0, 70)), rng.uniform(0, 2 * np.pi)
            ray = [math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)]
        c = np.array(ray) / np.linalg.norm(ray) * rng.uniform(250, 600)
        t = c - R @ np.array([135.0, 90, 0])
        if ((obj @ R.T + t)[:, 2] <= 0).any():
            continue
        if fisheye:
            img, _ = cv2.fisheye.projectPoints(obj.reshape(-1, 1, 3).astype(float),
                                               rvec, t, K, D)
        else:
            img, _ = cv2.projectPoints(obj.astype(float), rvec, t, K, D)
        img = img.reshape(-1, 2)
        if (img < 0).any() or (img[:, 0] > W).any() or (img[:, 1] > H).any():
            continue
        views.append((obj, (img + rng.normal(0, sigma, img.shape)).astype(np.float32)))
    return views


def camcal_joint(views, args):
    files = []
    for i, (o, p) in enumerate(views):
        files.append(path("view%02d.txt" % i))
        with open(files[-1], "w") as f:
            for a, b in zip(o, p):
                f.write("%.17g %.17g %.17g %.17g %.17g\n" % (a[0], a[1], a[2], b[0], b[1]))
    r = camcal("calibrate", "--joint", "--zero-skew", "-o", path("lens_cal.yaml"),
               *(args + files))
    if r.returncode != 0:
        return None, r.stderr
    return camcal_block(open(path("lens_cal.yaml")).read()), ""


def camcal_block(text):
    """K, the coefficients, rms_px and the uncertainty of a camcal file,
    from its fixed block layout (no YAML parser needed)."""
    out, block = {"u": {}}, None
    for line in text.splitlines():
        if not line.startswith(" ") and not line.startswith("- "):
            block = line.split(":")[0]
        key, _, val = line.strip().partition(": ")
        if block == "K" and line.startswith("- "):
            out.setdefault("K", []).append([float(v) for v in line[3:-1].split(",")])
        elif block == "distortion" and key == "coefficients":
            out["D"] = [float(v) for v in val.strip("[]").split(",")]
        elif block == "fit" and key == "rms_px":
            out["rms"] = float(val)
        elif block == "uncertainty" and val:
            out["u"][key] = float(val)
    return out


def compare(name, c, rms, K, D, n):
    """RMS no higher than OpenCV's (1e-6 relative); at the same minimum,
    every parameter within camcal's 1 sigma of OpenCV's."""
    k = np.array(c["K"])
    par = [("fx", k[0, 0], K[0, 0]), ("fy", k[1, 1], K[1, 1]),
           ("cx", k[0, 2], K[0, 2]), ("cy", k[1, 2], K[1, 2])]
    par += [(NAMES[j] if n != 4 else "k%d" % (j + 1), c["D"][j], D[j])
            for j in range(n)]
    dev = max(abs(a - b) / c["u"][nm] for nm, a, b in par if nm in c["u"])
    same = abs(c["rms"] - rms) <= 1e-6 * rms
    verdict = "same minimum" if same else "camcal lower" if c["rms"] < rms else "camcal higher"
    print("lens: %-26s rms camcal %.9f opencv %.9f  max |diff|/sigma %.2g  (%s)"
          % (name, c["rms"], rms, dev, verdict))
    check("lens: %s calibration reaches OpenCV's minimum" % name,
          c["rms"] <= rms * (1 + 1e-6) and (not same or dev <= 1))


def lens_calibration():
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 2.2e-16)
    rng = np.random.RandomState(7)
    K0 = np.array([[700.0, 0, 645], [0, 707, 478], [0, 0, 1]])
    for name, model, n, flags in MODELS:
        D = np.array([-0.25, 0.08, 0.001, -0.0015, -0.01, 0.1, -0.02, 0.004, 0.002,
                      -0.0005, -0.0015, 0.0003, 0.01, -0.008])[:n]
        views = board_views(rng, K0, D, False)
        rms, K, Dc, _, _ = cv2.calibrateCamera([v[0] for v in views], [v[1] for v in views],
                                               (W, H), None, None, flags=flags, criteria=crit)
        args = ["--distortion", model]
        args += ["--radial", "3", "--tangential"] if model == "brown" else []
        args += ["--thin-prism"] if n >= 12 else []
        args += ["--tilt"] if n >= 14 else []
        c, err = camcal_joint(views, args)
        check("lens: camcal calibrates %s" % name, c is not None, err)
        if c is not None:
            compare(name, c, rms, K, Dc.ravel(), n)
    # fisheye, as cv::fisheye calibrates it (skew fixed, extrinsics recomputed)
    Kf = np.array([[400.0, 0, 642], [0, 402, 482], [0, 0, 1]])
    Df = np.array([-0.02, 0.003, -3e-4, 2e-5])
    views = board_views(rng, Kf, Df, True)
    flags = cv2.fisheye.CALIB_RECOMPUTE_EXTRINSIC | cv2.fisheye.CALIB_FIX_SKEW
    rms, K, Dc, _, _ = cv2.fisheye.calibrate(
        [v[0].reshape(-1, 1, 3).astype(float) for v in views],
        [v[1].reshape(-1, 1, 2).astype(float) for v in views], (W, H), None, None,
        flags=flags, criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 1e-15))
    c, err = camcal_joint(views, ["--distortion", "fisheye"])
    check("lens: camcal calibrates fisheye", c is not None, err)
    if c is not None:
        compare("fisheye", c, rms, K, Dc.ravel(), 4)


def main():
    cam = camcal_yaml("cam.yaml")
    opencv_file(cam)
    ros_file(cam)
    fov(cam)
    opencv_writes()
    unproject_undistort()
    if PROBE:
        lens_projection()
        lens_undistortion()
        lens_calibration()


main()

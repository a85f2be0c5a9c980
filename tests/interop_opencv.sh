#!/bin/sh
# interop_opencv.sh [CAMCAL [LENSPROBE [RECTIFY_DUMP [RIGPROBE]]]] - camcal's
# OpenCV and ROS camera files against OpenCV itself (python3 with cv2):
# every number camcal writes is read back by cv2.FileStorage to the last
# bit, `info` agrees with cv2.calibrationMatrixValues, and a file OpenCV
# wrote goes through camcal and back unchanged; with RECTIFY_DUMP,
# cc_stereo_rectify against cv2.stereoRectify (tests/rectify_opencv.py);
# with RIGPROBE, its OpenCV stereo files.  Without python3 or cv2 it says
# why and passes.
# Ends with "N passed, N failed"; exits 1 when something failed.
set -u

CAMCAL=${1:-./camcal}
PROBE=${2:-}
RECT=${3:-}
RIGPROBE=${4:-}
here=$(dirname "$0")
sample=$here/../data/sample.txt

# The python3 on PATH may be a private one without cv2 (pyenv, venv);
# Debian's python3-opencv is for the system's.
py=
for p in python3 /usr/bin/python3; do
	command -v "$p" >/dev/null 2>&1 || continue
	if "$p" -c 'import cv2, numpy' >/dev/null 2>&1; then
		py=$p
		break
	fi
done
if [ -z "$py" ]; then
	if command -v python3 >/dev/null 2>&1; then
		echo "skipped: python3 has no cv2 (Debian: apt-get install python3-opencv)"
	else
		echo "skipped: python3 not found"
	fi
	exit 0
fi

tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' INT TERM
pass=0
fail=0

ok() { pass=$((pass + 1)); echo "ok: $1"; }
bad() { fail=$((fail + 1)); echo "FAIL: $1"; }

# run DESCRIPTION COMMAND...: passes when the command exits 0
run() {
	what=$1
	shift
	if "$@" >"$tmp/out" 2>"$tmp/err"; then
		ok "$what"
	else
		bad "$what (exit $?)"
		sed 's/^/    /' "$tmp/err"
	fi
}

opts="--distortion brown --zero-skew --image-size 768x576"
# shellcheck disable=SC2086
run "calibrate --format opencv" "$CAMCAL" calibrate $opts --format opencv \
	-o "$tmp/cam.opencv.yaml" "$sample"
# shellcheck disable=SC2086
run "calibrate --format ros" "$CAMCAL" calibrate $opts --format ros \
	-o "$tmp/cam.ros.yaml" "$sample"
# shellcheck disable=SC2086
run "calibrate --format camcal" "$CAMCAL" calibrate $opts \
	-o "$tmp/cam.yaml" "$sample"
run "info --sensor 6.4x4.8" sh -c '"$1" info --sensor 6.4x4.8 "$2" >"$3"' \
	sh "$CAMCAL" "$tmp/cam.yaml" "$tmp/info.txt"
run "info" sh -c '"$1" info "$2" >"$3"' sh "$CAMCAL" "$tmp/cam.yaml" \
	"$tmp/info0.txt"

# convert gives what calibrate gives, and converts back without change
for f in opencv ros; do
	run "convert camcal -> $f is calibrate's $f file" sh -c \
		'"$1" convert --format "$2" "$3" | cmp -s - "$4"' sh "$CAMCAL" \
		"$f" "$tmp/cam.yaml" "$tmp/cam.$f.yaml"
	run "$f -> camcal -> $f gives the same bytes" sh -c \
		'"$1" convert --format camcal "$3" |
		 "$1" convert --format "$2" - | cmp -s - "$3"' sh "$CAMCAL" \
		"$f" "$tmp/cam.$f.yaml"
done

# the fp model cannot go to OpenCV: asked for, it is refused up front
# (exit 2), saying how to get a camera; not asked for, brown is calibrated
"$CAMCAL" calibrate --distortion fp --format opencv "$sample" >"$tmp/out" 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 2 ] && grep -q -- "--distortion brown --zero-skew" "$tmp/err" &&
	[ ! -s "$tmp/out" ]; then
	ok "an fp camera is refused for OpenCV, with the way out"
else
	bad "an fp camera is refused for OpenCV (exit $rc)"
fi

if [ -s "$tmp/cam.yaml" ] && [ -s "$tmp/info.txt" ]; then
	"$py" "$here/interop_opencv.py" "$tmp" "$CAMCAL" $PROBE >"$tmp/py" 2>&1
	rc=$?
	cat "$tmp/py"
	pass=$((pass + $(grep -c '^ok: ' "$tmp/py")))
	fail=$((fail + $(grep -c '^FAIL: ' "$tmp/py")))
	if [ "$rc" -ne 0 ]; then
		bad "interop_opencv.py exited $rc"
	fi
else
	bad "no camera files to give to OpenCV"
fi

if [ -n "$RECT" ]; then
	"$py" "$here/rectify_opencv.py" "$RECT" >"$tmp/rect" 2>&1
	rc=$?
	cat "$tmp/rect"
	pass=$((pass + $(grep -c '^ok: ' "$tmp/rect")))
	fail=$((fail + $(grep -c '^FAIL: ' "$tmp/rect")))
	if [ "$rc" -ne 0 ]; then
		bad "rectify_opencv.py exited $rc"
	fi
fi

# A rig's OpenCV stereo file (tests/rigprobe): cv2.FileStorage reads every
# matrix camcal wrote to the last bit, and a stereo file cv2 writes (with
# cv2.stereoRectify's R1 R2 P1 P2 Q) is read by camcal to the last bit.
if [ -n "$RIGPROBE" ]; then
	if "$RIGPROBE" write "$tmp/stereo.yaml" >"$tmp/rig.txt" 2>"$tmp/err"; then
		ok "rigprobe writes an OpenCV stereo file"
		"$py" - "$RIGPROBE" "$tmp" >"$tmp/py" 2>&1 <<'PYEOF'
import subprocess, sys
import cv2
import numpy as np

probe, tmp = sys.argv[1], sys.argv[2]


def check(what, cond, detail=""):
    print(("ok: " if cond else "FAIL: ") + what + ("" if cond else " " + detail))


def table(text):
    out = {}
    for line in text.splitlines():
        k, *v = line.split()
        out[k] = [float(x) for x in v]
    return out


want = table(open(tmp + "/rig.txt").read())
fs = cv2.FileStorage(tmp + "/stereo.yaml", cv2.FILE_STORAGE_READ)
for k, v in want.items():
    m = fs.getNode(k).mat()
    got = [] if m is None else m.flatten().tolist()
    check("cv2 reads the stereo file's %s" % k, got == v, "%r != %r" % (got, v))
check("cv2 reads image_width and image_height",
      fs.getNode("image_width").real() == 640 and
      fs.getNode("image_height").real() == 480)
fs.release()

M1 = np.array(want["M1"]).reshape(3, 3)
M2 = np.array(want["M2"]).reshape(3, 3)
D1 = np.array(want["D1"]).reshape(1, 5)
D2 = np.array(want["D2"]).reshape(1, 5)
R, _ = cv2.Rodrigues(np.array([0.013, -0.021, 0.004]))
T = np.array([[-0.25], [0.003], [0.001]])
R1, R2, P1, P2, Q, _, _ = cv2.stereoRectify(M1, D1, M2, D2, (640, 480), R, T,
                                            alpha=0)
Tx = np.array([[0, -T[2, 0], T[1, 0]], [T[2, 0], 0, -T[0, 0]],
               [-T[1, 0], T[0, 0], 0]])
E = Tx @ R
F = np.linalg.inv(M2).T @ E @ np.linalg.inv(M1)
F = F / F[2, 2]
mats = {"M1": M1, "D1": D1, "M2": M2, "D2": D2, "R": R, "T": T, "E": E,
        "F": F, "R1": R1, "R2": R2, "P1": P1, "P2": P2, "Q": Q}
fs = cv2.FileStorage(tmp + "/cv.yaml", cv2.FILE_STORAGE_WRITE)
fs.write("image_width", 640)
fs.write("image_height", 480)
for k, m in mats.items():
    fs.write(k, m)
fs.release()
run = subprocess.run([probe, "read", tmp + "/cv.yaml"], capture_output=True,
                     text=True)
check("camcal reads cv2's stereo file", run.returncode == 0, run.stderr)
got = table(run.stdout) if run.returncode == 0 else {}
for k, m in mats.items():
    check("camcal reads cv2's %s" % k, got.get(k) == m.flatten().tolist(),
          "%r != %r" % (got.get(k), m.flatten().tolist()))
PYEOF
		rc=$?
		cat "$tmp/py"
		pass=$((pass + $(grep -c '^ok: ' "$tmp/py")))
		fail=$((fail + $(grep -c '^FAIL: ' "$tmp/py")))
		[ "$rc" -eq 0 ] || bad "the stereo file check exited $rc"
	else
		bad "rigprobe writes an OpenCV stereo file"
		sed 's/^/    /' "$tmp/err"
	fi
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

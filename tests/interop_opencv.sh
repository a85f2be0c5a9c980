#!/bin/sh
# interop_opencv.sh [CAMCAL [LENSPROBE [RECTIFY_DUMP]]] - camcal's OpenCV and
# ROS camera files against OpenCV itself (python3 with cv2): every number
# camcal writes is read back by cv2.FileStorage to the last bit, `info`
# agrees with cv2.calibrationMatrixValues, and a file OpenCV wrote goes
# through camcal and back unchanged; with RECTIFY_DUMP, cc_stereo_rectify
# against cv2.stereoRectify (tests/rectify_opencv.py).  Without python3 or
# cv2 it says why and passes.
# Ends with "N passed, N failed"; exits 1 when something failed.
set -u

CAMCAL=${1:-./camcal}
PROBE=${2:-}
RECT=${3:-}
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

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

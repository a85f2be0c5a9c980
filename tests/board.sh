#!/bin/sh
# tests/board.sh - from a corner detector to a camera: board input
# (--board with "x y" files and corners.vnl), camcal board, and, where
# mrgingham and python3-opencv are installed, a detector run on rendered
# chessboard images.
#
#   sh tests/board.sh ./camcal
#
# Every case prints "ok - NAME", "ok - NAME # SKIP WHY" or
# "FAIL - NAME: DETAIL"; the last line is "N passed, N failed".

CAMCAL=${1:-./camcal}
case $CAMCAL in
	/*) ;;
	*) CAMCAL=$(pwd)/$CAMCAL ;;
esac
CAMCAL_WRAP=${CAMCAL_WRAP-}
ROOT=$(cd "$(dirname "$0")/.." && pwd)

T=$(mktemp -d "${TMPDIR:-/tmp}/camcal-board.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
cd "$T" || exit 1

PASS=0
FAILN=0
ok() { PASS=$((PASS + 1)); echo "ok - $1"; }
skip() { PASS=$((PASS + 1)); echo "ok - $1 # SKIP $2"; }
fail() { FAILN=$((FAILN + 1)); echo "FAIL - $1: $2"; }
check() { if [ "$2" -eq 0 ]; then ok "$1"; else fail "$1" "$3"; fi; }
run() {
	$CAMCAL_WRAP "$CAMCAL" "$@" >out 2>err </dev/null
	rc=$?
}
what() { echo "exit $rc, stderr '$(head -n 1 err | cut -c 1-160)'"; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && d <= t) }'; }
kval() { # FILE ROW COL: an entry of K
	awk -v r="$2" -v c="$3" '/^K:/ { k = 1; next } k && r-- == 0 { gsub(/[][,]/, " "); split($0, v, " "); print v[c + 2]; exit }' "$1"
}

# Noise-free views of a 9x6 board, 25 units a square, through a pinhole
# camera fx 800, fy 790, cx 330, cy 245: each view turned about x and y.
# view ANGLE_X ANGLE_Y [mirror]: "x y" lines in the detector's order.
view() {
	awk -v ax="$1" -v ay="$2" -v mirror="${3-0}" 'BEGIN {
		cx = cos(ax); sx = sin(ax); cy = cos(ay); sy = sin(ay)
		for (r = 0; r < 6; r++) for (c = 0; c < 9; c++) {
			i = mirror ? r : c; j = mirror ? c : r
			X = 25 * i - 100; Y = 25 * j - 62.5
			y1 = cx * Y; z1 = sx * Y                 # about x, then y
			x = cy * X + sy * z1 + 10; y = y1 - 5; z = -sy * X + cy * z1 + 600
			printf "%.17g %.17g\n", 800 * x / z + 330, 790 * y / z + 245
		} }'
}
view 0.3 0.1 >v1.txt
view -0.2 0.35 >v2.txt
view 0.1 -0.4 >v3.txt
view -0.35 -0.15 >v4.txt

run calibrate --board 9x6 --square 25 --distortion brown --radial 0 --zero-skew v1.txt v2.txt v3.txt v4.txt
check "four noise-free 'x y' views: K recovered to 1e-6 px" \
    "$([ $rc -eq 0 ] && near "$(kval out 0 0)" 800 1e-6 && near "$(kval out 1 1)" 790 1e-6 &&
       near "$(kval out 0 2)" 330 1e-6 && near "$(kval out 1 2)" 245 1e-6; echo $?)" \
    "$(what), fx $(kval out 0 0) fy $(kval out 1 1)"
check "--board implies --joint: one view a file, named by the file" \
    "$(grep -c '^- name: v[1-4].txt' out | grep -qx 4; echo $?)" "$(grep 'name:' out | tr '\n' ' ')"

{
	echo '# filename x y level'
	for i in 1 2 3 4; do awk -v n="img$i.png" '{ print n, $1, $2, 0 }' v$i.txt; done
	echo 'blank.png - - -'
} >corners.vnl
run calibrate --board 9x6 --square 25 --distortion brown --radial 0 --zero-skew corners.vnl
check "corners.vnl: the same camera, views named by their images" \
    "$([ $rc -eq 0 ] && near "$(kval out 0 0)" 800 1e-6 && grep -q '^- name: img3.png' out; echo $?)" "$(what)"
check "corners.vnl: an image without a board is skipped and named" \
    "$(grep -q 'no board in blank.png' err; echo $?)" "$(tr '\n' '|' <err)"

head -n 53 v2.txt >short.txt
run calibrate --board 9x6 --square 25 v1.txt short.txt v3.txt
check "a view with 53 corners: an error naming it and the count" \
    "$([ $rc -eq 1 ] && grep -q 'short.txt: 53 corners: the 9x6 board has 54' err; echo $?)" "$(what)"
awk 'NR != 60' corners.vnl >gap.vnl
run calibrate --board 9x6 --square 25 gap.vnl
check "corners.vnl: an image with a corner missing: an error naming the image" \
    "$([ $rc -eq 1 ] && grep -q 'image img2.png: 53 corners' err; echo $?)" "$(what)"
run calibrate --board 9x6 v1.txt v2.txt v3.txt
check "--board without --square: usage error" "$([ $rc -eq 2 ]; echo $?)" "$(what)"
run calibrate --square 25 v1.txt
check "--square without --board: usage error" "$([ $rc -eq 2 ] && grep -q 'does not apply' err; echo $?)" "$(what)"

# A square board whose corners a detector listed transposed in one view:
# that view sees the board from its back.
view 0.3 0.1 >s1.txt
view -0.2 0.35 >s2.txt
view 0.1 -0.4 >s3.txt
awk 'BEGIN { for (r = 0; r < 6; r++) for (c = 0; c < 6; c++) print r * 9 + c }' >keep.idx
for i in 1 2 3; do awk 'NR == FNR { k[$1 + 1] = 1; next } k[FNR]' keep.idx s$i.txt >q$i.txt; done
view -0.35 -0.15 1 >m4all.txt
awk 'NR == FNR { k[$1 + 1] = 1; next } k[FNR]' keep.idx m4all.txt >q4.txt
run calibrate --board 6x6 --square 25 --distortion brown --radial 0 --zero-skew q1.txt q2.txt q3.txt q4.txt
check "a view in the mirror order: a warning names it" \
    "$([ $rc -eq 0 ] && grep -q 'view 4 (q4.txt).*mirror order' err; echo $?)" "$(what)"

run board 9x6 --square 25
check "camcal board 9x6: 54 object points, row-major, Z = 0" \
    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = 54 ] && [ "$(sed -n 2p out)" = '25 0 0' ] &&
       [ "$(tail -n 1 out)" = '200 125 0' ]; echo $?)" "$(what), '$(sed -n 2p out)' '$(tail -n 1 out)'"
paste -d ' ' out v1.txt >full.txt
run calibrate --distortion brown --radial 0 --zero-skew --joint full.txt v2.txt 2>/dev/null
run board 1x6 --square 25
check "camcal board 1x6: usage error" "$([ $rc -eq 2 ]; echo $?)" "$(what)"

# ---------------------------------------------------------------------------
# A real detector on rendered images (mrgingham, python3-opencv).

PY=
for p in python3 /usr/bin/python3; do
	if command -v "$p" >/dev/null 2>&1 && "$p" -c 'import cv2, numpy' 2>/dev/null; then
		PY=$p
		break
	fi
done
N="mrgingham on 8 rendered chessboard images -> camcal: fx, fy within 0.5%, centre within 2 px"
if ! command -v mrgingham >/dev/null 2>&1; then
	skip "$N" "mrgingham is not installed (Debian: apt-get install mrgingham)"
elif [ -z "$PY" ]; then
	skip "$N" "python3 has no cv2 (Debian: apt-get install python3-opencv)"
else
	"$PY" "$ROOT/tests/render_board.py" 8 && mrgingham img*.png >det.vnl 2>/dev/null
	run calibrate --board 10x10 --square 30 --distortion brown --zero-skew -v det.vnl
	check "$N" "$([ $rc -eq 0 ] && near "$(kval out 0 0)" 1100 5.5 && near "$(kval out 1 1)" 1100 5.5 &&
	       near "$(kval out 0 2)" 650 2 && near "$(kval out 1 2)" 470 2; echo $?)" \
	    "$(what), fx $(kval out 0 0) fy $(kval out 1 1) cx $(kval out 0 2) cy $(kval out 1 2)"
fi

# ---------------------------------------------------------------------------
# Files that carry what downstream needs.

run calibrate --board 9x6 --square 25 --format opencv -o cv.yaml v1.txt v2.txt v3.txt v4.txt
check "--format opencv without model options: brown, zero skew, said on stderr" \
    "$([ $rc -eq 0 ] && grep -q 'calibrating with the brown model and zero skew' err; echo $?)" "$(what)"
check "--joint --format opencv: nr_of_frames, per-view errors, extrinsic_parameters (N x 6)" \
    "$(grep -q '^nr_of_frames: 4' cv.yaml && grep -A2 '^extrinsic_parameters' cv.yaml | grep -q 'rows: 4' &&
       grep -A3 '^extrinsic_parameters' cv.yaml | grep -q 'cols: 6' && grep -q '^per_view_reprojection_errors' cv.yaml; echo $?)" \
    "$(grep -E '^[a-z_]+:' cv.yaml | tr '\n' ' ')"
for names in "cameraMatrix distCoeffs" "K D" "camera_matrix dist_coeffs"; do
	set -- $names
	cat >alt.yaml <<EOF2
%YAML:1.0
---
imageSize: !!opencv-matrix
   rows: 2
   cols: 1
   dt: i
   data: [ 640, 480 ]
$1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 800., 0., 320., 0., 810., 240., 0., 0., 1. ]
$2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0. ]
EOF2
	run info alt.yaml
	check "an OpenCV file with $1 / $2 and cv2's imageSize reads" \
	    "$([ $rc -eq 0 ] && grep -qx 'format: opencv' out && grep -qx 'image size: 640x480' out &&
	       grep -qx 'fx: 800' out && grep -q 'k1=-0.1' out; echo $?)" "$(what)"
done
printf 'foo: 1\nbar: [1, 2]\n' >none.yaml
run info none.yaml
check "a file of no known layout: the message lists the keys looked for" \
    "$([ $rc -eq 1 ] && grep -q 'cameraMatrix' err && grep -q 'distortion_model' err; echo $?)" "$(what)"
printf 'camcal: 1\nmodel: perspective\nK: [[800, 0, 320], [0, 800, 240], [0, 0, 1]]\nintrinsics: {alpha: 800, beta: 800, theta_deg: 90, x0: 320, y0: 240}\ndistortion: {model: none, coefficients: []}\n' >nosize.yaml
run info --image-size 640x480 nosize.yaml
check "info --image-size gives the fields of view of a file without a size" \
    "$([ $rc -eq 0 ] && grep -q '^horizontal fov (deg): 43.6' out; echo $?)" "$(what), $(grep fov out | head -n 1)"

# ---------------------------------------------------------------------------
# project: a view of a joint file, camera-frame points.

run calibrate --board 9x6 --square 25 --distortion brown --radial 0 --zero-skew -o joint.yaml v1.txt v2.txt v3.txt v4.txt
run board 9x6 --square 25
cp out obj.txt
for v in 2 v3.txt; do
	run project --view "$v" joint.yaml obj.txt
	want=$([ "$v" = 2 ] && echo v2.txt || echo v3.txt)
	check "project --view $v: the board's corners land on that view's pixels (1e-6 px)" \
	    "$([ $rc -eq 0 ] && paste -d ' ' out "$want" | awk '{ d = ($1 - $3)^2 + ($2 - $4)^2; if (d > 1e-12) bad = 1 } END { exit bad }'; echo $?)" "$(what)"
done
run project --view 9 joint.yaml obj.txt
check "project --view 9 of 4 views: an error found in the file (exit 1)" "$([ $rc -eq 1 ] && grep -q 'no view' err; echo $?)" "$(what)"
printf '0 0 1000\n10 -20 500\n' >cf.txt
run project --camera-frame joint.yaml cf.txt
check "project --camera-frame: (0, 0, Z) lands on the principal point" \
    "$([ $rc -eq 0 ] && near "$(head -n 1 out | cut -d ' ' -f 1)" 330 1e-6 && near "$(head -n 1 out | cut -d ' ' -f 2)" 245 1e-6; echo $?)" "$(what), '$(head -n 1 out)'"
run convert --format opencv joint.yaml
cp out joint_cv.yaml
run project joint_cv.yaml cf.txt
cp out cv_out.txt
run project --camera-frame joint.yaml cf.txt
check "project of an OpenCV file (no pose): camera-frame points, as --camera-frame" \
    "$(cmp -s out cv_out.txt; echo $?)" "'$(head -n 1 cv_out.txt)' vs '$(head -n 1 out)'"

echo "$PASS passed, $FAILN failed"
[ "$FAILN" -eq 0 ]

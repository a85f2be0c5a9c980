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

# an "x y" file with a header line of its own (as unproject reads one):
# the header, not a corners.vnl line
{ echo "x y"; cat v1.txt; } >h1.txt
{ echo "u,v"; cat v2.txt; } >h2.txt
run calibrate --board 9x6 --square 25 --distortion brown --radial 0 --zero-skew h1.txt h2.txt v3.txt v4.txt
check "'x y' views with a header line ('x y', 'u,v'): the same camera" \
    "$([ $rc -eq 0 ] && near "$(kval out 0 0)" 800 1e-6 && near "$(kval out 1 1)" 790 1e-6; echo $?)" "$(what)"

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

# ---------------------------------------------------------------------------
# Kalibr's camchain.yaml: the layout default, the refusals up front, the
# round trip, the commands that read it, hand-edited files.

run calibrate --board 9x6 --square 25 --format kalibr -o kb.yaml v1.txt v2.txt v3.txt v4.txt
check "--format kalibr without --image-size: refused up front, nothing written" \
    "$([ $rc -eq 2 ] && grep -q 'needs the image size' err && [ ! -e kb.yaml ]; echo $?)" "$(what)"
run calibrate --board 9x6 --square 25 --format kalibr --image-size 640x480 -o kb.yaml v1.txt v2.txt v3.txt v4.txt
check "--format kalibr without model options: brown k1 k2 p1 p2, k3 at 0, zero skew, said on stderr" \
    "$([ $rc -eq 0 ] && grep -q 'brown model (k1 k2 p1 p2, k3 fixed at 0) and zero skew' err; echo $?)" "$(what)"
kb() { awk -v k="$1" '$1 == k ":" { sub(/^[^:]*: */, ""); print; exit }' kb.yaml; }
check "--format kalibr: cam0 pinhole radtan, 4 coefficients, resolution [640, 480]" \
    "$(head -n 1 kb.yaml | grep -qx 'cam0:' && [ "$(kb camera_model)" = pinhole ] && [ "$(kb distortion_model)" = radtan ] &&
       [ "$(kb distortion_coeffs | tr ',' '\n' | wc -l)" = 4 ] && [ "$(kb resolution)" = '[640, 480]' ]; echo $?)" "$(tr '\n' '|' <kb.yaml)"
fu=$(kb intrinsics | tr -d '[],' | awk '{ print $1 }')
fv=$(kb intrinsics | tr -d '[],' | awk '{ print $2 }')
check "--format kalibr: the noise-free views' fu, fv to 1e-6 px" \
    "$(near "$fu" 800 1e-6 && near "$fv" 790 1e-6; echo $?)" "fu $fu fv $fv"
run calibrate --board 9x6 --square 25 --format kalibr --image-size 640x480 --distortion brown --radial 3 --zero-skew -o k3.yaml v1.txt v2.txt v3.txt v4.txt
check "--format kalibr --radial 3: k3 refused before calibrating, the way out named" \
    "$([ $rc -eq 2 ] && grep -q 'has k3' err && grep -q -- '--radial 2 --tangential --zero-skew' err && [ ! -e k3.yaml ]; echo $?)" "$(what)"
run calibrate --board 9x6 --square 25 --format kalibr --image-size 640x480 --distortion rational --zero-skew v1.txt v2.txt v3.txt v4.txt
check "--format kalibr --distortion rational: refused up front" \
    "$([ $rc -eq 2 ] && grep -q 'rational model' err && [ ! -s out ]; echo $?)" "$(what)"
run calibrate --board 9x6 --square 25 --format kalibr --image-size 640x480 --distortion brown --tangential -o ks.yaml v1.txt v2.txt v3.txt v4.txt
check "--format kalibr --distortion brown without --zero-skew: zero skew, said on stderr" \
    "$([ $rc -eq 0 ] && grep -q 'format kalibr: calibrating with zero skew' err; echo $?)" "$(what)"
run calibrate --board 9x6 --square 25 --image-size 640x480 --distortion brown --tangential --zero-skew -o kc.yaml v1.txt v2.txt v3.txt v4.txt
run convert --format kalibr kc.yaml
check "convert of the same camcal camera to kalibr: calibrate's kalibr file" "$([ $rc -eq 0 ] && cmp -s out kb.yaml; echo $?)" "$(what)"
run convert --format camcal kb.yaml
mv out kb_cc.yaml
run convert --format kalibr kb_cc.yaml
check "kalibr -> camcal -> kalibr gives the same bytes" "$([ $rc -eq 0 ] && cmp -s out kb.yaml; echo $?)" "$(what)"
run info kb.yaml
check "info reads it: format kalibr, its size, its model" \
    "$([ $rc -eq 0 ] && grep -qx 'format: kalibr' out && grep -qx 'image size: 640x480' out && grep -qx 'distortion model: brown' out; echo $?)" "$(what)"
printf '10 20 600\n-50 30 400\n' >cf3.txt
run project kb.yaml cf3.txt
mv out kb_p.txt
run project --camera-frame kc.yaml cf3.txt
check "project through it: camera-frame points, as the camcal camera's" "$([ $rc -eq 0 ] && cmp -s out kb_p.txt; echo $?)" "$(what)"
run unproject kb.yaml kb_p.txt
mv out kb_u.txt
run unproject kc.yaml kb_p.txt
check "unproject through it: the camcal camera's rays" "$([ $rc -eq 0 ] && [ -s out ] && cmp -s out kb_u.txt; echo $?)" "$(what)"
run unproject --world kb.yaml kb_p.txt
check "unproject --world of a Kalibr file: refused, it has no pose" "$([ $rc -eq 1 ] && grep -q 'pose' err; echo $?)" "$(what)"
# hand-edited files: sed-command, what the message must say
while IFS='|' read -r edit needle; do
	sed "$edit" kb.yaml >ke.yaml
	run info ke.yaml
	check "a hand-edited camchain ($edit): refused, '$needle'" \
	    "$([ $rc -eq 1 ] && grep -q "ke.yaml:[0-9]*: .*$needle" err && [ ! -s out ]; echo $?)" "$(what)"
done <<'EOF2'
/intrinsics/d|missing key 'cam0.intrinsics'
/resolution/d|missing key 'cam0.resolution'
s/intrinsics: \[\([^,]*\),/intrinsics: [/|'cam0.intrinsics' must be a list of 4
s/distortion_coeffs: \[/distortion_coeffs: [0.5, /|has 5 numbers: radtan has 4
s/radtan/fov/|distortion_model 'fov'
s/radtan/equidistant/;s/distortion_coeffs: \[\([^,]*\),/distortion_coeffs: [/|equidistant has 4
s/pinhole/omni/|camera_model 'omni'
s/^cam0:/cam1:/|without 'cam0' (it has 'cam1')
s/resolution: \[640/resolution: [640.5/|whole numbers
EOF2
run calibrate --image-size 768x576 --distortion brown --tangential -o kskew.yaml "$ROOT/data/sample.txt"
run convert --format kalibr kskew.yaml
check "convert of a camera with skew to kalibr: refused, nothing written" \
    "$([ $rc -eq 1 ] && grep -q 'skew' err && [ ! -s out ]; echo $?)" "$(what)"

# ---------------------------------------------------------------------------
# --board-warp: a board bowed by 0.6 along its rows and -0.3 along its
# columns (units of the 30-unit squares: 0.02 S and -0.01 S), 8 views with
# 0.2 px of noise (awk's generator, fixed seeds).
bowview() { # AX AY KX KY SEED
	awk -v ax="$1" -v ay="$2" -v kx="$3" -v ky="$4" -v seed="$5" 'BEGIN {
		srand(seed); pi = atan2(0, -1)
		cx = cos(ax); sx = sin(ax); cy = cos(ay); sy = sin(ay)
		for (r = 0; r < 7; r++) for (c = 0; c < 10; c++) {
			xn = 2 * c / 9 - 1; yn = 2 * r / 6 - 1
			X = 30 * c - 135; Y = 30 * r - 90
			Z = kx * (1 - xn * xn) + ky * (1 - yn * yn)
			y1 = cx * Y - sx * Z; z1 = sx * Y + cx * Z
			x = cy * X + sy * z1 + 10; y = y1 - 5; z = -sy * X + cy * z1 + 600
			u1 = rand(); u2 = rand(); g = sqrt(-2 * log(1 - u1))
			printf "%.17g %.17g\n", 800 * x / z + 330 + 0.2 * g * cos(2 * pi * u2),
			    790 * y / z + 245 + 0.2 * g * sin(2 * pi * u2)
		} }'
}
i=0
for a in "0.3 0.1" "-0.2 0.35" "0.1 -0.4" "-0.35 -0.15" "0.4 0.3" "-0.45 0.2" "0.25 -0.45" "-0.1 -0.5"; do
	i=$((i + 1))
	bowview $a 0.6 -0.3 $i >bow$i.txt
	bowview $a 0 0 $i >flat$i.txt
done
wopts="--board 10x7 --square 30 --distortion brown --zero-skew"
run calibrate -v $wopts bow1.txt bow2.txt bow3.txt bow4.txt bow5.txt bow6.txt bow7.txt bow8.txt
cp out bow_nw.yaml
rms_nw=$(awk '$1 == "rms_px:" { print $2; exit }' bow_nw.yaml)
run calibrate -v $wopts --board-warp --residuals bow_res.txt bow1.txt bow2.txt bow3.txt bow4.txt bow5.txt bow6.txt bow7.txt bow8.txt
cp out bow_w.yaml
rms_w=$(awk '$1 == "rms_px:" { print $2; exit }' bow_w.yaml)
wk() { awk -v k="$2" '/^board_warp:/ { w = 1; next } w && /^[^ ]/ { w = 0 } w && $1 == k ":" { print $2; exit }' "$1"; }
kx=$(wk bow_w.yaml kx); ky=$(wk bow_w.yaml ky); skx=$(wk bow_w.yaml sigma_kx); sky=$(wk bow_w.yaml sigma_ky)
check "--board-warp: kx, ky within 3 sigma of the bow (0.6, -0.3): $kx +- $skx, $ky +- $sky" \
    "$([ $rc -eq 0 ] && awk -v a="$kx" -v b="$ky" -v sa="$skx" -v sb="$sky" 'BEGIN {
        exit !(sa > 0 && sb > 0 && (a - 0.6) ^ 2 <= 9 * sa * sa && (b + 0.3) ^ 2 <= 9 * sb * sb) }'; echo $?)" "$(what)"
check "--board-warp: the RMS falls, $rms_nw px flat to $rms_w px bowed" \
    "$(awk -v a="$rms_w" -v b="$rms_nw" 'BEGIN { exit !(a > 0 && a < b) }'; echo $?)" "$rms_w vs $rms_nw"
check "--board-warp -v: the warp and its sigma on stderr" \
    "$(grep -q "board warp kx $(printf '%.6g' "$kx") +- " err; echo $?)" "$(grep warp err)"
check "--board-warp --residuals: the residuals of the bowed board (their RMS is the file's)" \
    "$(awk -v want="$rms_w" '!/^#/ { s += $7 * $7; n++ } END { d = sqrt(s / n) - want; exit !(n == 560 && d * d < 1e-20) }' bow_res.txt; echo $?)" \
    "$(awk '!/^#/ { s += $7 * $7; n++ } END { print sqrt(s / n) }' bow_res.txt) vs $rms_w"
run convert --format camcal bow_w.yaml
check "a camcal file with board_warp: convert gives the same bytes" "$([ $rc -eq 0 ] && cmp -s out bow_w.yaml; echo $?)" "$(what)"
fx_of() { kval "$1" 0 0; }
sfx() { awk '/^uncertainty:/ { u = 1; next } u && /^[^ ]/ { u = 0 } u && $1 == "fx:" { print $2; exit }' "$1"; }
check "--board-warp: fx within 3 sigma of 800 ($(fx_of bow_w.yaml) +- $(sfx bow_w.yaml); flat fit $(fx_of bow_nw.yaml))" \
    "$(awk -v f="$(fx_of bow_w.yaml)" -v s="$(sfx bow_w.yaml)" 'BEGIN { exit !((f - 800) ^ 2 <= 9 * s * s) }'; echo $?)" ""
run calibrate $wopts --board-warp flat1.txt flat2.txt flat3.txt flat4.txt flat5.txt flat6.txt flat7.txt flat8.txt
cp out flat_w.yaml
check "--board-warp on a flat board: the warp within 3 sigma of 0 ($(wk flat_w.yaml kx) +- $(wk flat_w.yaml sigma_kx), $(wk flat_w.yaml ky) +- $(wk flat_w.yaml sigma_ky))" \
    "$([ $rc -eq 0 ] && awk -v a="$(wk flat_w.yaml kx)" -v b="$(wk flat_w.yaml ky)" -v sa="$(wk flat_w.yaml sigma_kx)" -v sb="$(wk flat_w.yaml sigma_ky)" 'BEGIN {
        exit !(a * a <= 9 * sa * sa && b * b <= 9 * sb * sb) }'; echo $?)" "$(what)"
run calibrate --board-warp "$ROOT/data/sample.txt"
check "--board-warp without --board: usage error" "$([ $rc -eq 2 ] && grep -q 'needs --board' err; echo $?)" "$(what)"
# every corner of a board 2 wide (or tall) is on an edge: 1 - xn^2 = 0
for b in 2x5 5x2 2x2; do
	run calibrate --board $b --square 30 --board-warp bow1.txt
	check "--board $b --board-warp: usage error, the bow touches no corner" \
	    "$([ $rc -eq 2 ] && [ ! -s out ] && grep -q '2 corners wide or tall' err; echo $?)" "$(what)"
done

echo "$PASS passed, $FAILN failed"
[ "$FAILN" -eq 0 ]

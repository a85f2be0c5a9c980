#!/bin/sh
# tests/agree.sh - what camcal writes agrees with itself: the residuals and
# the plot with the fit, the options with each other, a header with its
# columns, a file's figures with its numbers.  Each case guards a problem a
# second adversarial review found (the number in brackets is its item).
#
#   sh tests/agree.sh ./camcal
#   CAMCAL_WRAP="valgrind -q --error-exitcode=99" sh tests/agree.sh ./camcal
#
# Every case prints "ok - NAME" or "FAIL - NAME: DETAIL"; the last line is
# "N passed, N failed".

CAMCAL=${1:-./camcal}
case $CAMCAL in
	/*) ;;
	*) CAMCAL=$(pwd)/$CAMCAL ;;
esac
CAMCAL_WRAP=${CAMCAL_WRAP-}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SAMPLE=$ROOT/data/sample.txt

T=$(mktemp -d "${TMPDIR:-/tmp}/camcal-agree.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
cd "$T" || exit 1

PASS=0
FAILN=0
ok() { PASS=$((PASS + 1)); echo "ok - $1"; }
fail() { FAILN=$((FAILN + 1)); echo "FAIL - $1: $2"; }
check() { # NAME CONDITION-STATUS DETAIL
	if [ "$2" -eq 0 ]; then ok "$1"; else fail "$1" "$3"; fi
}
run() {
	$CAMCAL_WRAP "$CAMCAL" "$@" >out 2>err </dev/null
	rc=$?
}
what() { echo "exit $rc, stderr '$(head -n 1 err | cut -c 1-160)'"; }
yget() { # FILE KEY: a top-level or fit. scalar of a camcal file
	awk -v k="$2" '
		BEGIN { n = split(k, p, ".") }
		n == 1 && $1 == p[1] ":" { sub(/^[^:]*: */, ""); print; exit }
		n == 2 && $0 ~ "^" p[1] ":" { in1 = 1; next }
		n == 2 && in1 && /^[^ ]/ { in1 = 0 }
		n == 2 && in1 && $1 == p[2] ":" { sub(/^[^:]*: */, ""); print; exit }' "$1"
}
# near A B TOL: |A - B| <= TOL |B|
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(a != "" && d <= t * m) }'; }
# rms FILE: the RMS of a residual table's last column
rms() { awk '!/^#/ { s += $NF * $NF; n++ } END { if (n) printf "%.17g\n", sqrt(s / n) }' "$1"; }

grep -v '^#' "$SAMPLE" >pts.txt

# ---------------------------------------------------------------------------
# [23] an affine camera's residuals and plot are its predictions A P + b
run calibrate --model affine --residuals aff.res --plot aff.svg pts.txt
check "[23] --model affine --residuals: no nan, the RMS of fit.rms_px (1e-12)" \
    "$([ $rc -eq 0 ] && ! grep -q nan aff.res &&
       [ "$(grep -vc '^#' aff.res)" = "$(yget out fit.points)" ] &&
       near "$(rms aff.res)" "$(yget out fit.rms_px)" 1e-12; echo $?)" \
    "$(what), RMS $(rms aff.res) vs $(yget out fit.rms_px)"
title=$(grep -o 'RMS [0-9.e+-]* px' aff.svg)
want=$(awk -v r="$(yget out fit.rms_px)" 'BEGIN { printf "RMS %.3g px\n", r }')
check "[23] --model affine --plot: the title's RMS is fit.rms_px, every point drawn" \
    "$([ "$title" = "$want" ] && ! grep -q 'not projected' aff.svg; echo $?)" \
    "title '$title', want '$want'"

# [7] project: --camera-frame with --view conflicts; a view the file does
# not have is found in it (exit 1, as EXIT STATUS says); standard input
# named twice is refused
for k in 1 2 3; do awk -v k=$k 'NF == 5 && $k == 0' pts.txt >face$k.txt; done
run calibrate --joint --distortion brown --zero-skew -o faces.yaml face1.txt face2.txt face3.txt
run calibrate -o one.yaml pts.txt
printf '1 2 10\n' >p3.txt
run project --view 2 --camera-frame faces.yaml p3.txt
check "[7] project --view 2 --camera-frame: exit 2, nothing written" \
    "$([ $rc -eq 2 ] && [ ! -s out ] && grep -q conflict err; echo $?)" "$(what)"
for v in "0 faces.yaml" "1 one.yaml"; do
	set -- $v
	run project --view "$1" "$2" p3.txt
	check "[7] project --view $1 $2: no such view, exit 1" \
	    "$([ $rc -eq 1 ] && grep -q 'no view' err; echo $?)" "$(what)"
done
for name in /dev/fd/0 /dev/stdin; do
	[ -e "$name" ] || continue
	cat one.yaml | "$CAMCAL" project - "$name" >out 2>err
	rc=$?
	check "[7] cat cam | project - $name: both standard input, exit 2" \
	    "$([ $rc -eq 2 ] && grep -q 'standard input' err; echo $?)" "$(what)"
done
"$CAMCAL" project one.yaml p3.txt <p3.txt >out 2>err
rc=$?
check "[7] project CAM FILE < FILE: not standard input twice" "$([ $rc -eq 0 ] && [ -s out ]; echo $?)" "$(what)"

# [21] the plot's frame: the image, or the points kept; a dropped outlier
# far outside is marked at the edge, and does not squeeze the others
span() { # SVG: the x extent of the observed-point circles (plot units)
	grep -o '<circle cx="[0-9.]*" cy="[0-9.]*" r="3.5"/>' "$1" |
	    awk -F'"' 'NR == 1 || $2 < lo { lo = $2 } NR == 1 || $2 > hi { hi = $2 } END { print hi - lo + 0 }'
}
awk 'NR == 20 { print "0 20 240 46242.6983 54.440959"; next } { print }' pts.txt >typo.txt
awk 'NR == 20 { print "0 0 0 1e10 250.45"; next } { print }' pts.txt >far.txt
for c in "typo.txt --image-size 768x576" "far.txt"; do
	set -- $c
	run calibrate --ransac --plot far.svg "$@"
	check "[21] --ransac --plot $*: the kept points span the plot, the outlier at its edge" \
	    "$([ $rc -eq 0 ] && awk -v s="$(span far.svg)" 'BEGIN { exit !(s > 400) }' &&
	       grep -q 'class="outside"' far.svg && grep -q 'beyond the frame' far.svg; echo $?)" \
	    "$(what), span $(span far.svg) of about 800"
done

# [13] a view given twice is warned like a repeated point; views that
# share a name keep it, and project --view refuses the ambiguous name
view() { awk -v ax="$1" -v ay="$2" 'BEGIN { cx = cos(ax); sx = sin(ax); cy = cos(ay); sy = sin(ay)
	for (r = 0; r < 6; r++) for (c = 0; c < 9; c++) { X = 25 * c - 100; Y = 25 * r - 62.5; y1 = cx * Y; z1 = sx * Y
	x = cy * X + sy * z1 + 10; y = y1 - 5; z = -sy * X + cy * z1 + 600; printf "%.17g %.17g\n", 800 * x / z + 330, 790 * y / z + 245 } }'; }
view 0.3 0.1 >b1.txt; view -0.2 0.35 >b2.txt; view 0.1 -0.4 >b3.txt; view -0.35 -0.15 >b4.txt
{ echo "# filename x y level"; for i in 1 2 3 4; do awk -v f=img$i.png '{ print f, $1, $2, 0 }' b$i.txt; done; } >c.vnl
B="--board 9x6 --square 25 --distortion brown --radial 0 --zero-skew"
run calibrate $B b1.txt b2.txt b3.txt b4.txt
check "[13] four distinct views: no warning" "$([ $rc -eq 0 ] && [ ! -s err ]; echo $?)" "$(what)"
run calibrate $B b1.txt b2.txt b3.txt b4.txt b1.txt
check "[13] a file given twice: warned, view 5 = view 1, and the shared name" \
    "$([ $rc -eq 0 ] && grep -q '1 of 5 views repeats an earlier view exactly (view 5 = view 1)' err &&
       grep -q 'name of an earlier one (the first: view 5 = view 1, b1.txt)' err; echo $?)" "$(what)"
run calibrate $B -o twice.yaml c.vnl c.vnl
check "[13] a corners.vnl given twice: 4 of 8 views warned" \
    "$([ $rc -eq 0 ] && grep -q '4 of 8 views repeat an earlier view exactly (view 5 = view 1, view 6 = view 2' err; echo $?)" "$(what)"
awk '$1 == "img3.png" { $1 = "img1.png" } { print }' c.vnl >dupname.vnl
run calibrate $B dupname.vnl
check "[13] an image name met twice (other corners): the name warned, not a repeat" \
    "$([ $rc -eq 0 ] && grep -q '1 of 4 views has the name of an earlier one (the first: view 3 = view 1, img1.png)' err &&
       ! grep -q 'repeats an earlier view' err; echo $?)" "$(what)"
run board 9x6 --square 25
cp out corners.txt
run project --view img1.png twice.yaml corners.txt
check "[13] project --view NAME that two views have: refused, exit 1" \
    "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q 'views 1 and 5 are both named' err; echo $?)" "$(what)"
run project --view 5 twice.yaml corners.txt
check "[13] project --view 5 of the same file: its number works" "$([ $rc -eq 0 ] && [ -s out ]; echo $?)" "$(what)"

# [14] a header that contradicts the columns is refused, naming its line
awk 'BEGIN { print "u v X Y Z" } { print $4, $5, $1, $2, $3 }' pts.txt >uvfirst.txt
run calibrate uvfirst.txt
check "[14] 'u v X Y Z' over pixels-first columns: refused at file:1" \
    "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q '^camcal: uvfirst.txt:1: the header .u v X Y Z. orders the columns' err; echo $?)" "$(what)"
{ echo "# a comment"; echo "X Y Z"; cat pts.txt; } >three.txt
run calibrate three.txt
check "[14] three names over five columns: refused at the header's line (2)" \
    "$([ $rc -eq 1 ] && grep -q '^camcal: three.txt:2: the header names 3 columns' err; echo $?)" "$(what)"
run calibrate -o cam.yaml pts.txt
printf 'X Y\n1 2 30\n' >two.txt
run project cam.yaml two.txt
check "[14] project: two names over three columns: refused at file:1" \
    "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q 'two.txt:1: the header names 2 columns' err; echo $?)" "$(what)"
# pixels first under other names of theirs, or world names over the
# pixel columns: the world names alone tell (they were not judged unless
# all five names were known)
awk '{ print $4, $5, $1, $2, $3 }' pts.txt >pxfirst.txt
for h in "px py X Y Z" "col row X Y Z" "pixel_x pixel_y X Y Z" \
    "image_x image_y world_x world_y world_z" "x(px) y(px) X Y Z" \
    "u v x y z" "X Y Z Y X" "a b c Y X" "a b c x_mm y_mm"; do
	{ echo "$h"; cat pxfirst.txt; } >named.txt
	run calibrate named.txt
	check "[14] the header '$h' over pixels-first columns: refused at file:1" \
	    "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q "^camcal: named.txt:1: the header '$h' orders the columns otherwise" err; echo $?)" "$(what)"
done
for h in "X Y Z x y" "x_mm y_mm z_mm u_px v_px" '"X","Y","Z","u","v"' "a b c d e" \
    "X Y Z px py" "X Y Z col row" "world_x world_y world_z pixel_x pixel_y" \
    "x y z x y" "x y z px py" '"World X","World Y",Z,x(px),y[px]'; do
	{ echo "$h"; cat pts.txt; } >named.txt
	run calibrate named.txt
	check "[14] the header '$h' over X Y Z x y: accepted" "$([ $rc -eq 0 ]; echo $?)" "$(what)"
done

# [18] an OpenCV file of 12 or 14 coefficients whose thin-prism and tilt
# terms are 0 converts to ROS: plumb_bob, or rational_polynomial
run calibrate --format opencv --distortion brown --zero-skew --image-size 768x576 -o cv5.yaml pts.txt
for c in "14 0 plumb_bob 5" "12 0 plumb_bob 5" "14 0.2 rational_polynomial 8"; do
	set -- $c
	extra=$(awk -v n="$1" 'BEGIN { for (i = 6; i <= n; i++) printf ", 0" }')
	sed "s/data: \[-0.1[^]]*\]/data: [0.1, 0.01, 0, 0, 0$extra]/; s/cols: 5/cols: $1/" cv5.yaml |
	    awk -v k4="$2" '/data: \[0.1, 0.01/ { sub(/0, 0, 0, 0, 0, 0/, "0, 0, 0, " k4 ", 0, 0") } { print }' >cvn.yaml
	run convert --format ros cvn.yaml
	check "[18] OpenCV $1 coefficients, prism and tilt 0, k4 $2: ROS $3 with $4" \
	    "$([ $rc -eq 0 ] && grep -q "^distortion_model: $3" out &&
	       grep -A2 '^distortion_coefficients' out | grep -q "cols: $4"; echo $?)" "$(what)"
done
sed "s/data: \[-0.1[^]]*\]/data: [0.1, 0.01, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.001, 0]/; s/cols: 5/cols: 14/" cv5.yaml >cvtilt.yaml
run convert --format ros cvtilt.yaml
check "[18] a tilt that is not 0: still refused for ROS" "$([ $rc -eq 1 ] && grep -q 'tilt' err; echo $?)" "$(what)"

# [22] a fisheye camera in OpenCV's layout keeps its skew; ROS's forces 0
k01() { # FILE: K01 of an OpenCV or ROS file's camera_matrix
	grep -A5 '^camera_matrix' "$1" | grep 'data:' | awk -F'[][,]' '{ gsub(/ /, "", $3); print $3 }'; }
run calibrate --distortion fisheye -o fe.yaml pts.txt
run convert --format opencv fe.yaml
cp out fe_cv.yaml
run calibrate --distortion fisheye --format opencv pts.txt
check "[22] --distortion fisheye --format opencv: the skew is fitted, as convert writes it (1e-9)" \
    "$([ $rc -eq 0 ] && ! grep -q 'zero skew' err && [ "$(k01 out)" != 0 ] &&
       near "$(k01 out)" "$(k01 fe_cv.yaml)" 1e-9; echo $?)" "$(what), K01 $(k01 out) vs $(k01 fe_cv.yaml)"
run calibrate --distortion fisheye --format ros --image-size 768x576 pts.txt
check "[22] --distortion fisheye --format ros: zero skew, said" \
    "$([ $rc -eq 0 ] && grep -q 'zero skew' err && [ "$(k01 out)" = 0 ]; echo $?)" "$(what), K01 $(k01 out)"

# [9] info never prints nan or inf: a figure out of range is said to be
run calibrate --format opencv --distortion brown --zero-skew --image-size 768x576 -o cvk.yaml pts.txt
for k in "1e-300, 0, 388, 0, 1e-300, 279" "1000, 0, 1e308, 0, 1000, -1e308" "5e-324, 0, 388, 0, 1e300, 279"; do
	sed "s/data: \[1006[^]]*\]/data: [$k, 0, 0, 1]/" cvk.yaml >absurd.yaml
	run info --sensor 6x4 absurd.yaml
	check "[9] info of K = [$k ...]: no nan or inf, the figure said not finite" \
	    "$([ $rc -eq 0 ] && ! grep -qi 'nan\|inf' out &&
	       grep -q 'not finite for these intrinsics' out; echo $?)" "$(what), '$(grep -i 'nan\|inf' out | head -n 1)'"
done
run info --sensor 6x4 cvk.yaml
check "[9] info of a real camera: every figure a number" "$([ $rc -eq 0 ] && ! grep -q 'not finite' out; echo $?)" "$(what)"

# [11] decompose: det A of a matrix with a zero row is 0, and standard
# input is "<stdin>" in every message
printf '0 0 0 0\n0 1 0 0\n0 0 1 5\n' >zerorow.txt
"$CAMCAL" decompose <zerorow.txt >out 2>err
rc=$?
check "[11] decompose of a zero row on stdin: 'det A = 0', named <stdin>" \
    "$([ $rc -eq 1 ] && grep -q '^camcal: <stdin>: not a perspective camera: det A = 0 ' err; echo $?)" "$(what)"
for m in '1 2 x' '1 2 3'; do
	printf '%s\n' "$m" | "$CAMCAL" decompose - >out 2>err
	rc=$?
	check "[11] decompose - of '$m': named <stdin>" "$([ $rc -eq 1 ] && grep -q '^camcal: <stdin>[:]' err; echo $?)" "$(what)"
done

# [19] the manuals say what the readers do: an affine file reads back;
# every key the OpenCV detection looks for, and every dt it takes, is
# documented in camcal(5)
run calibrate --model affine -o aff.yaml pts.txt
printf '0 0 0\n' >zero.txt
run project aff.yaml zero.txt
p_ok=$rc
run convert --format camcal aff.yaml
check "[19] an affine file reads back (project, info, convert), and camcal(1) says so" \
    "$([ $p_ok -eq 0 ] && [ $rc -eq 0 ] && cmp -s out aff.yaml && "$CAMCAL" info aff.yaml >/dev/null 2>&1 &&
       ! tr '\n' ' ' <"$ROOT/man/camcal.1" | grep -q 'cannot yet be read back'; echo $?)" "$(what)"
printf 'nothing: 1\n' >none.yaml
run info none.yaml
keys=$(grep -o "'[A-Za-z_]*'" err | tr -d "'" | sort -u)
missing=
for k in $keys; do
	grep -q "^\.B[R]* $k\( \|$\)" "$ROOT/man/camcal.5" || missing="$missing $k"
done
check "[19] camcal(5) names every key the layout detection looks for" \
    "$([ -n "$keys" ] && [ -z "$missing" ]; echo $?)" "not documented:$missing"
run calibrate --format opencv --distortion brown --zero-skew -o dt.yaml pts.txt
missing=
for dt in d f i; do
	sed "s/dt: d/dt: $dt/" dt.yaml >dt_$dt.yaml
	run info dt_$dt.yaml
	[ $rc -eq 0 ] || missing="$missing $dt(refused)"
	sed -n '/^\.SS The OpenCV layout/,/^\.SS The ROS layout/p' "$ROOT/man/camcal.5" |
	    sed -n '/^\.B dt$/,/^and$/p' | grep -qw "$dt" || missing="$missing $dt"
done
check "[19] OpenCV dt d, f and i are read, and camcal(5) lists them" "$([ -z "$missing" ]; echo $?)" "missing:$missing"

# Terms exactly 0 are not terms a layout would drop: an OpenCV file of 8,
# 12 or 14 coefficients whose extra terms are 0 converts to Kalibr's
# radtan and to ROS as its 5-coefficient form does (k3 = 0); a k4 that is
# not 0 is still refused.
ocv() { # NAME COEFFICIENTS
	printf '%%YAML:1.0\n---\nimage_width: 768\nimage_height: 576\ncamera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [800, 0, 400, 0, 780, 300, 0, 0, 1]\ndistortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: %d\n  dt: d\n  data: [%s]\n' \
	    "$(echo "$2" | awk -F, '{ print NF }')" "$2" >"$1.yaml"
}
ocv cv5 '-0.2, 0.05, 0.001, -0.002, 0'
run convert --format kalibr cv5.yaml
cp out cv5.kalibr
for n in 8 12 14; do
	ocv cv$n "-0.2, 0.05, 0.001, -0.002$(awk -v n=$n 'BEGIN { for (i = 5; i <= n; i++) printf ", 0" }')"
	run convert --format kalibr cv$n.yaml
	check "convert --format kalibr of $n coefficients, the extra ones 0: radtan, as of 5" \
	    "$([ $rc -eq 0 ] && [ -s out ] && cmp -s out cv5.kalibr; echo $?)" "$(what)"
	run convert --format ros cv$n.yaml
	check "convert --format ros of $n coefficients, the extra ones 0: written" "$([ $rc -eq 0 ] && [ -s out ]; echo $?)" "$(what)"
done
ocv cv8k4 '-0.2, 0.05, 0.001, -0.002, 0, 0.1, 0, 0'
run convert --format kalibr cv8k4.yaml
check "convert --format kalibr of a rational camera (k4 0.1): refused" \
    "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q 'rational model' err; echo $?)" "$(what)"

# info's fisheye fields of view are signed as its pinhole ones: with the
# principal point (388, 289) past a 100 x 100 image both edge rays lie on
# one side, and the field is their difference, not their sum.
run calibrate --distortion fisheye --zero-skew -o fe.yaml "$SAMPLE"
run info --image-size 100x100 fe.yaml
cp out fe.info
# the edges through the principal point (cx, cy), both past the image
awk -F': ' '$1 == "cx" { x = $2 } $1 == "cy" { y = $2 }
	END { printf "0 %s\n100 %s\n%s 0\n%s 100\n", y, y, x, x }' fe.info >edges.px
run unproject fe.yaml edges.px
awk '{ a[NR] = atan2(sqrt($1 * $1 + $2 * $2), $3) * 45 / atan2(1, 1) }
	END { printf "%.17g %.17g\n", a[1] - a[2], a[3] - a[4] }' out >fe.want
cp fe.info out
awk -F': ' -v w="$(cat fe.want)" 'BEGIN { split(w, v, " ") }
	/^horizontal fov/ { d = $2 - v[1]; h = 1 } /^vertical fov/ { e = $2 - v[2]; g = 1 }
	END { exit !(h && g && d * d < 1e-18 && e * e < 1e-18) }' out
fov_ok=$?
check "info: a fisheye's fov with the principal point outside the image is the edges' difference ($(cat fe.want))" \
    "$([ $rc -eq 0 ] && [ $fov_ok -eq 0 ]; echo $?)" "$(grep fov out | tr '\n' ' ')"

# Small things the command line says: the layout's notice only for a run
# that goes ahead; the option given named; an empty camera name; help on
# help; Kalibr's equi spelled as a camchain spells it.
run calibrate --format kalibr --radial 3 "$SAMPLE"
check "calibrate --format kalibr --radial 3: refused, without a notice that it calibrates" \
    "$([ $rc -eq 2 ] && grep -q 'k3' err && ! grep -q 'calibrating with' err; echo $?)" "$(what)"
run calibrate --format ros "$SAMPLE"
check "calibrate --format ros without --image-size: refused, without the notice" \
    "$([ $rc -eq 2 ] && grep -q 'image size' err && ! grep -q 'calibrating with' err; echo $?)" "$(what)"
mkdir -p odir
run calibrate -O odir --board 9x6 --square 25 "$SAMPLE"
check "-O with --board: the message names --board, not --joint" \
    "$([ $rc -eq 2 ] && grep -q -- '--board takes' err && ! grep -q -- '--joint takes' err; echo $?)" "$(what)"
run calibrate --format ros --image-size 800x600 --camera-name '' "$SAMPLE"
check "--camera-name '': usage error" "$([ $rc -eq 2 ] && [ ! -s out ] && grep -q 'empty' err; echo $?)" "$(what)"
run help help
check "camcal help help: its usage, exit 0" "$([ $rc -eq 0 ] && grep -q 'camcal help \[COMMAND\]' out; echo $?)" "$(what)"
run calibrate --format kalibr --image-size 800x600 -o kb.yaml "$SAMPLE"
sed 's/distortion_model: radtan/distortion_model: equi/' kb.yaml >equi.yaml
run info equi.yaml
check "a camchain's distortion_model equi: refused, the hint spells it equidistant" \
    "$([ $rc -eq 1 ] && grep -q "'equi'" err && grep -q 'equidistant)' err && ! grep -q fov err; echo $?)" "$(what)"

echo "$PASS passed, $FAILN failed"
[ "$FAILN" -eq 0 ]

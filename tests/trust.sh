#!/bin/sh
# tests/trust.sh - the inputs, paths and signals real users bring: no lost
# data, no silent wrong camera.  Each case guards a problem an adversarial
# review found (the number in brackets is the item of that review).
#
#   sh tests/trust.sh ./camcal
#   CAMCAL_WRAP="valgrind -q --error-exitcode=99" sh tests/trust.sh ./camcal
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

T=$(mktemp -d "${TMPDIR:-/tmp}/camcal-trust.XXXXXX") || exit 1
trap 'chmod -R u+rwx "$T" 2>/dev/null; rm -rf "$T"' EXIT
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
temps() { find "$T" -name '.*.??????' -o -name '.camcal.??????' | head -n 1; }
yget() { # FILE KEY: a top-level or fit. scalar of a camcal file
	awk -v k="$2" '
		BEGIN { n = split(k, p, ".") }
		n == 1 && $1 == p[1] ":" { sub(/^[^:]*: */, ""); print; exit }
		n == 2 && $0 ~ "^" p[1] ":" { in1 = 1; next }
		n == 2 && in1 && /^[^ ]/ { in1 = 0 }
		n == 2 && in1 && $1 == p[2] ":" { sub(/^[^:]*: */, ""); print; exit }' "$1"
}

grep -v '^#' "$SAMPLE" >pts.txt
# near A B TOL: |A - B| <= TOL |B|
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(a != "" && d <= t * m) }'; }
$CAMCAL calibrate "$SAMPLE" >ref.yaml 2>/dev/null || { echo "FAIL - setup"; exit 1; }

# ---------------------------------------------------------------------------
# Data safety: outputs that must not destroy anything.

# [2] -o /dev/stdout while stdout is redirected (appended) to a file.
echo HEAD >log
$CAMCAL calibrate "$SAMPLE" -o /dev/stdout >>log 2>err
rc=$?
check "[2] -o /dev/stdout >> log appends, keeps the log" \
    "$([ $rc -eq 0 ] && [ "$(head -n 1 log)" = HEAD ] && tail -n +2 log | cmp -s - ref.yaml; echo $?)" \
    "$(what), log starts '$(head -n 1 log)'"
for p in /dev/fd/1 /proc/self/fd/1; do
	[ -e "$p" ] || continue
	{ echo H; $CAMCAL calibrate "$SAMPLE" -o "$p"; echo F; } >grp 2>err
	check "[2] { echo H; camcal -o $p; echo F; } > f keeps H and F" \
	    "$([ "$(head -n 1 grp)" = H ] && [ "$(tail -n 1 grp)" = F ] &&
	       [ "$(wc -l <grp)" -gt 10 ]; echo $?)" "got $(wc -l <grp) lines"
done

# [3] empty names are usage errors before any work
for opt in -o -O --residuals --plot; do
	run calibrate "$opt" "" "$SAMPLE"
	check "[3] calibrate $opt '': exit 2, names the option" \
	    "$([ $rc -eq 2 ] && grep -q -- "$opt: an empty file name" err && [ ! -e /.yaml ]; echo $?)" "$(what)"
done
run convert --format camcal -o "" ref.yaml
check "[3] convert -o '': exit 2" "$([ $rc -eq 2 ]; echo $?)" "$(what)"
run decompose -o "" /dev/null
check "[3] decompose -o '': exit 2" "$([ $rc -eq 2 ]; echo $?)" "$(what)"

# [4] an output that is an input
cp pts.txt in.txt
run calibrate -o in.txt in.txt
check "[4] -o IN IN: refused, input untouched" \
    "$([ $rc -eq 2 ] && cmp -s in.txt pts.txt; echo $?)" "$(what)"
run calibrate --residuals in.txt in.txt
check "[4] --residuals IN IN: refused, input untouched" \
    "$([ $rc -eq 2 ] && cmp -s in.txt pts.txt; echo $?)" "$(what)"
ln -sf in.txt link.txt
run calibrate -o link.txt in.txt
check "[4] -o LINK-TO-IN IN: refused (same file through a link)" \
    "$([ $rc -eq 2 ] && cmp -s in.txt pts.txt; echo $?)" "$(what)"
mkdir -p bd
cp pts.txt bd/in.yaml
run calibrate -O bd bd/in.yaml
check "[4] -O D with D/NAME.yaml an input: refused" \
    "$([ $rc -eq 2 ] && cmp -s bd/in.yaml pts.txt; echo $?)" "$(what)"
run calibrate -o same.txt --plot same.txt "$SAMPLE"
check "[4] two outputs that are one file: refused" "$([ $rc -eq 2 ] && [ ! -e same.txt ]; echo $?)" "$(what)"

# [5] the replaced file keeps its mode; links
cp ref.yaml private.yaml
chmod 600 private.yaml
run calibrate -o private.yaml "$SAMPLE"
check "[5] a 0600 camera file stays 0600" \
    "$([ $rc -eq 0 ] && [ "$(stat -c %a private.yaml)" = 600 ]; echo $?)" "mode $(stat -c %a private.yaml)"
ln -sf nowhere.yaml dangling.yaml
run calibrate -o dangling.yaml "$SAMPLE"
check "[5] a dangling link: its target is created, the link stays" \
    "$([ $rc -eq 0 ] && [ -L dangling.yaml ] && cmp -s nowhere.yaml ref.yaml; echo $?)" "$(what)"
ln -sf loop2.yaml loop1.yaml
ln -sf loop1.yaml loop2.yaml
run calibrate -o loop1.yaml "$SAMPLE"
check "[5] a link loop: an error, the links stay" \
    "$([ $rc -eq 1 ] && [ -L loop1.yaml ] && [ -L loop2.yaml ] && grep -qi 'symbolic links' err; echo $?)" "$(what)"

# [6] a signal while working leaves no temporary behind
awk 'BEGIN { srand(7); for (i = 0; i < 1000000; i++)
	printf "%.4f %.4f %.4f %.3f %.3f\n", rand(), rand(), rand() + 5, rand() * 640, rand() * 480 }' >big.txt
# A background job of a non-interactive shell starts with SIGINT ignored,
# and camcal keeps a signal ignored on entry: env resets it to the default.
# The points come through a pipe held open past the signal, so that the
# signal finds camcal working however fast the machine reads them.
for sig in INT TERM HUP; do
	rm -f sig.yaml sig.res
	{ cat big.txt; sleep 2; } | env --default-signal="$sig" $CAMCAL \
	    calibrate --linear -o sig.yaml --residuals sig.res - >/dev/null 2>&1 &
	pid=$!
	sleep 0.3
	kill -"$sig" "$pid" 2>/dev/null
	wait "$pid"
	rc=$?
	left=$(temps)
	check "[6] SIG$sig: no temporary left, exit 128+signal" \
	    "$([ -z "$left" ] && [ $rc -gt 128 ] && [ ! -e sig.yaml ]; echo $?)" "exit $rc, left '$left'"
done

# ... and one ignored on entry stays ignored (nohup)
rm -f sig.yaml sig.fifo
mkfifo sig.fifo
env --ignore-signal=HUP $CAMCAL calibrate -o sig.yaml sig.fifo >/dev/null 2>&1 &
pid=$!
sleep 0.3 # blocked opening the FIFO, its handlers set
kill -HUP "$pid" 2>/dev/null
timeout 10 sh -c 'cat "$1" >sig.fifo' sh "$SAMPLE"
wait "$pid"
rc=$?
check "[6] SIGHUP ignored on entry (nohup): the calibration completes" \
    "$([ $rc -eq 0 ] && cmp -s sig.yaml ref.yaml; echo $?)" "exit $rc"

# [7] nothing is written when the camera cannot be
cp ref.yaml old.res
run calibrate --format ros --residuals old.res --plot new.svg "$SAMPLE"
check "[7] --format ros without --image-size: refused up front, old residuals kept" \
    "$([ $rc -eq 2 ] && cmp -s old.res ref.yaml && [ ! -e new.svg ]; echo $?)" "$(what)"
run calibrate -o no/such/dir/c.yaml --residuals old.res "$SAMPLE"
check "[7] -o into a missing directory: nothing replaced" \
    "$([ $rc -eq 1 ] && cmp -s old.res ref.yaml && [ -z "$(temps)" ]; echo $?)" "$(what)"

# [8] a valid name of 250 bytes
long=$(awk 'BEGIN { while (length(s) < 245) s = s "n"; print s ".yaml" }')
run calibrate -o "$long" "$SAMPLE"
check "[8] a 250-byte output name" "$([ $rc -eq 0 ] && cmp -s "$long" ref.yaml; echo $?)" "$(what)"

# ---------------------------------------------------------------------------
# Numbers that must not be silently wrong.

# [1, 17] reject on noise-free points of an integer camera settles and
# keeps them all: the robust scale has a floor
awk 'BEGIN { srand(3); for (i = 0; i < 75; i++) {
	X = int(rand() * 200) - 100; Y = int(rand() * 200) - 100; Z = int(rand() * 200) - 100
	z = Z + 1000; printf "%d %d %d %.17g %.17g\n", X, Y, Z, 1000 * X / z + 320, 1000 * Y / z + 240 } }' >exact.txt
run calibrate --distortion brown --radial 0 --zero-skew --reject 2 -v exact.txt
check "[1, 17] --reject 2 on noise-free points: exit 0, nothing rejected" \
    "$([ $rc -eq 0 ] && [ "$(yget out fit.points)" = 75 ] && grep -q 'rejected: \[\]' out; echo $?)" "$(what)"

# [16] one outlier behind the camera is dropped by the robust paths
awk 'NR == 10 { printf "%.6f %.6f %.6f %s %s\n", 2 * 536.3 - $1, 2 * 535.2 - $2, 2 * 602.2 - $3, $4, $5; next } { print }' pts.txt >behind.txt
for opt in "--reject 3" --ransac; do
	run calibrate $opt behind.txt
	check "[16] $opt drops the point behind the camera" \
	    "$([ $rc -eq 0 ] && grep -q 'rejected: \[9\]' out; echo $?)" "$(what)"
done
run calibrate behind.txt
check "[16] without them, a point behind the camera is an error" "$([ $rc -eq 1 ] && grep -q 'behind the camera' err; echo $?)" "$(what)"

# [15] the refinement does not depend on where the world origin is
for o in 1e6 1e7; do
	awk -v o=$o 'NF == 5 { printf "%.17g %.17g %.17g %s %s\n", $1 + o, $2 - o, $3 + o, $4, $5 }' pts.txt >off.txt
	run calibrate off.txt
	check "[15] a rig shifted by $o: the same alpha (1e-9), the same iterations" \
	    "$([ $rc -eq 0 ] && [ "$(yget out fit.iterations)" = "$(yget ref.yaml fit.iterations)" ] &&
	       near "$(yget out intrinsics.alpha)" "$(yget ref.yaml intrinsics.alpha)" 1e-9; echo $?)" \
	    "$(what), alpha $(yget out intrinsics.alpha), iterations $(yget out fit.iterations)"
done
for s in 1e-200 1e160; do
	awk -v s=$s 'NF == 5 { printf "%.17g %.17g %.17g %s %s\n", $1 * s, $2 * s, $3 * s, $4, $5 }' pts.txt >units.txt
	run calibrate units.txt
	check "[15] a rig in units of $s: calibrated like the sample" \
	    "$([ $rc -eq 0 ] && near "$(yget out fit.rms_px)" "$(yget ref.yaml fit.rms_px)" 1e-9 &&
	       near "$(yget out intrinsics.alpha)" "$(yget ref.yaml intrinsics.alpha)" 1e-9; echo $?)" \
	    "$(what), rms $(yget out fit.rms_px)"
done
printf '1e155 2e155 3e155 4e155\n0 1e155 0 0\n0 0 1e155 5e157\n' >m155.txt
printf '1 2 3 4\n0 1 0 0\n0 0 1 500\n' >m1.txt
run decompose m155.txt
cp out m155.yaml
run decompose m1.txt
check "[15] decompose of M times 1e155 is M's camera" "$(cmp -s out m155.yaml; echo $?)" "$(what)"

# [18] near-degenerate geometry is not silent: 39 points on one twisted
# cubic (the camera off it) constrain the camera little better than 6
# points, and warn; on a cubic through the camera centre the DLT cannot
# single out a camera, and is refused.  Each message names its figure.
# Noise from a Park-Miller generator, so that every awk gives the same data.
cubic() { # ON: 0 the camera off the cubic, 1 on it at t = 2
	awk -v on="$1" '
	function rnd() { seed = (seed * 16807) % 2147483647; return seed / 2147483647 }
	function gauss() { return sqrt(-2 * log(rnd())) * cos(6.283185307179586 * rnd()) }
	function img(i, k) { return (d[0] * k[0] + d[1] * k[1] + d[2] * k[2]) / zc }
	function at(i) { for (k = 0; k < 3; k++) d[k] = P[i, k] - C[k]; zc = d[0] * z[0] + d[1] * z[1] + d[2] * z[2] }
	BEGIN {
		seed = 18; n = 39; split("0.9 0.3 -0.2 -0.3 0.8 0.4 0.2 -0.3 0.7", A, " ")
		for (i = 0; i < n; i++) {
			t = -1 + 2 * i / (n - 1)
			for (k = 0; k < 3; k++) {
				P[i, k] = A[3 * k + 1] * t + A[3 * k + 2] * t * t + A[3 * k + 3] * t * t * t
				c[k] += P[i, k] / n
			}
		}
		if (on) for (k = 0; k < 3; k++) C[k] = 2 * A[3 * k + 1] + 4 * A[3 * k + 2] + 8 * A[3 * k + 3]
		else { C[0] = c[0] + 2.4; C[1] = c[1] - 1.6; C[2] = c[2] + 2 }
		for (k = 0; k < 3; k++) z[k] = c[k] - C[k]
		m = sqrt(z[0] ^ 2 + z[1] ^ 2 + z[2] ^ 2); for (k = 0; k < 3; k++) z[k] /= m
		x[0] = z[1]; x[1] = -z[0]; x[2] = 0; m = sqrt(x[0] ^ 2 + x[1] ^ 2); x[0] /= m; x[1] /= m
		y[0] = z[1] * x[2] - z[2] * x[1]; y[1] = z[2] * x[0] - z[0] * x[2]; y[2] = z[0] * x[1] - z[1] * x[0]
		f = 1000
		if (on) { # an image about 500 px across
			w = 0
			for (i = 0; i < n; i++) {
				at(i); u = img(i, x); v = img(i, y)
				if (u < 0) u = -u; if (v < 0) v = -v; if (u > w) w = u; if (v > w) w = v
			}
			f = 250 / w
		}
		for (i = 0; i < n; i++) {
			at(i)
			printf "%.9f %.9f %.9f %.4f %.4f\n", P[i, 0], P[i, 1], P[i, 2],
			    f * img(i, x) + 320 + 0.14 * gauss(), f * img(i, y) + 240 + 0.14 * gauss()
		}
	}'
}
cubic 0 >cubic.txt
run calibrate cubic.txt
check "[18] 39 points on one twisted cubic: exit 0, a warning naming the quadric spread" \
    "$([ $rc -eq 0 ] && grep -q '^camcal: warning: the 3D points lie close to one twisted cubic (quadric spread sigma8/sigma1 = ' err; echo $?)" "$(what)"
run calibrate --reject 3 cubic.txt
check "[18] the same with --reject 3: the warning once" \
    "$([ $rc -eq 0 ] && [ "$(grep -c 'twisted cubic' err)" = 1 ]; echo $?)" "$(what)"
cubic 1 >oncubic.txt
run calibrate oncubic.txt
check "[18] a twisted cubic through the camera centre: exit 1, the DLT null-space gap named, nothing written" \
    "$([ $rc -eq 1 ] && grep -q 'too close to a degenerate configuration.*null-space gap sigma12/sigma11 is ' err && [ ! -s out ]; echo $?)" "$(what)"

# [20] the loss scale's range, and tolerances of 0
run calibrate --loss huber --loss-scale 1e-300 "$SAMPLE"
check "[20] --loss-scale 1e-300: usage error naming the range" "$([ $rc -eq 2 ] && grep -q '1e-06' err; echo $?)" "$(what)"
run calibrate --loss cauchy --loss-scale 1e160 "$SAMPLE"
check "[20] --loss-scale 1e160: usage error" "$([ $rc -eq 2 ]; echo $?)" "$(what)"
run calibrate --xtol 0 --ftol 0 "$SAMPLE"
check "[20] --xtol 0 --ftol 0: converges at machine precision" \
    "$([ $rc -eq 0 ] && grep -Eq 'termination: (small_cost_change|small_step|small_gradient)' out; echo $?)" "$(what)"

# ---------------------------------------------------------------------------
# Outputs that say what happened; one rule for options.

# [22] the plot of a robust fit: rejected points apart, the kept RMS
run calibrate --reject 3 --plot rej.svg behind.txt
check "[22] --plot with --reject: the title has the kept set's RMS, a grey cross" \
    "$([ $rc -eq 0 ] && grep -q '506 points, RMS 0.289 px' rej.svg && grep -q '1 rejected' rej.svg; echo $?)" \
    "$(grep -o 'Reprojection:[^<]*' rej.svg)"

# [25] options that cannot apply are usage errors
for args in "--loss-scale 2" "--seed 3" "--ransac-threshold 1" "--camera-name x" \
    "--model affine --zero-skew" "--model affine --radial 1" "--linear --zero-skew" "--linear --loss cauchy"; do
	run calibrate $args "$SAMPLE"
	check "[25] calibrate $args: exit 2, 'does not apply'" "$([ $rc -eq 2 ] && grep -q 'does not apply' err; echo $?)" "$(what)"
done
run calibrate --distortion fp --radial 0 --zero-skew --format opencv "$SAMPLE"
check "[25] fp with --radial 0 is no distortion: OpenCV zeros" \
    "$([ $rc -eq 0 ] && grep -q 'data: \[0, 0, 0, 0, 0\]' out; echo $?)" "$(what)"

# [26] messages for invalid values name the valid ones; batch names
run calibrate --radial 4 "$SAMPLE"
check "[26] --radial 4 names 0 to 3" "$([ $rc -eq 2 ] && grep -q '0 to 3' err; echo $?)" "$(what)"
run calibrate --image-size 768 "$SAMPLE"
check "[26] --image-size 768 names WxH" "$([ $rc -eq 2 ] && grep -q 'WxH' err; echo $?)" "$(what)"
mkdir -p cams
run calibrate -O cams/ "$SAMPLE"
check "[26] -O cams/: no doubled slash" "$([ $rc -eq 0 ] && [ -s cams/sample.yaml ] && ! grep -q '//' err out; echo $?)" "$(what)"
run calibrate -O cams -
check "[26] batch of '-': usage error" "$([ $rc -eq 2 ] && [ ! -e cams/-.yaml ]; echo $?)" "$(what)"

printf 'image_width: 768\nimage_height: 576\ncamera_name: "x\\nfx: 1\\e[31m"\ncamera_matrix: {rows: 3, cols: 3, data: [800, 0, 320, 0, 800, 240, 0, 0, 1]}\ndistortion_model: plumb_bob\ndistortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n' >inject.yaml
run info inject.yaml
check "[12] info of a crafted camera_name: no injected line, no escape sequence" \
    "$([ $rc -eq 0 ] && [ "$(grep -c '^fx:' out)" = 1 ] && ! grep -q "$(printf '\033')" out; echo $?)" "$(what), $(grep -c '^fx:' out) fx lines"

# [26] --image-size that the pixels contradict warns
run calibrate --image-size 576x768 "$SAMPLE"
check "[26] --image-size with W and H swapped: a warning saying so" \
    "$([ $rc -eq 0 ] && grep -q 'swapped' err; echo $?)" "$(what)"
run calibrate --image-size 768x576 "$SAMPLE"
check "[26] --image-size that fits: no warning" "$([ $rc -eq 0 ] && [ ! -s err ]; echo $?)" "$(what)"

# [12] names that would break a table or a terminal are escaped
tabname=$(printf 'a\tb.txt')
cp pts.txt "$tabname"
run calibrate -O cams "$tabname"
check "[12] a tab in a batch file name: one column, escaped" \
    "$([ $rc -eq 0 ] && [ "$(tail -n 1 out | awk -F '\t' '{ print NF }')" = 9 ] && grep -q 'a\\tb.txt' out; echo $?)" "$(what)"
latin=$(printf 'v\351.txt')
awk 'NR % 2' pts.txt >"$latin"
awk 'NR % 2 == 0' pts.txt >v2.txt
run calibrate --joint "$latin" v2.txt
check "[12] a Latin-1 view name: escaped in the file, a warning, exit 0" \
    "$([ $rc -eq 0 ] && grep -q 'v\\xE9.txt' out && grep -q 'not UTF-8' err; echo $?)" "$(what)"
run calibrate --format ros --image-size 768x576 --distortion brown --zero-skew --camera-name "$(printf 'x\377')" "$SAMPLE"
check "[12] --camera-name that is not UTF-8: usage error" "$([ $rc -eq 2 ] && grep -q 'UTF-8' err; echo $?)" "$(what)"


# [24] project: a streaming filter, per-point failures, 5 columns
$CAMCAL calibrate "$SAMPLE" -o cam.yaml 2>/dev/null
yes '10 20 30' | head -n 300000 | $CAMCAL_WRAP "$CAMCAL" project cam.yaml - | head -n 3 >out 2>err
check "[24] project of an endless stream writes as it reads" "$([ "$(wc -l <out)" = 3 ]; echo $?)" "$(wc -l <out) lines"
C=$(sed -n 's/^camera_center: *\[\(.*\)\]/\1/p' cam.yaml | tr -d ,)
# a point behind the camera: a sample point mirrored through the centre
B=$(echo "$C" | awk -v p="$(head -n 1 pts.txt)" '{ split(p, q, " "); printf "%.6f %.6f %.6f\n", 2 * $1 - q[1], 2 * $2 - q[2], 2 * $3 - q[3] }')
printf '1 2 3\n%s\n4 5 6\n' "$B" >behind3.txt
run project cam.yaml behind3.txt
check "[24] a point behind: an error at its line, the line before written" \
    "$([ $rc -eq 1 ] && grep -q 'behind3.txt:2:' err && [ "$(wc -l <out)" = 1 ]; echo $?)" "$(what)"
run project --nan cam.yaml behind3.txt
check "[24] --nan: nan nan for it, the others projected, exit 0" \
    "$([ $rc -eq 0 ] && [ "$(sed -n 2p out)" = "nan nan" ] && [ "$(wc -l <out)" = 3 ]; echo $?)" "$(what)"
printf '%s\n' "$C" >centre.txt
run project cam.yaml centre.txt
check "[24] the camera centre itself: an error, or finite numbers, never inf or nan" \
    "$(! grep -Eqi 'inf|nan' out && { [ $rc -eq 1 ] || [ $rc -eq 0 ]; }; echo $?)" "$(what), '$(cat out)'"
run project cam.yaml pts.txt
check "[24] project of a 5-column calibration input" "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = "$(grep -c . pts.txt)" ]; echo $?)" "$(what)"

# [24] unproject: the same filter the other way, its hostile lines
printf '320 240\n330 250\n' >px2.txt
printf '320 240\n330\n' >px1col.txt
printf '320 240\n1 2 3\n' >px3col.txt
printf '320 240\nnan 250\n' >pxnan.txt
: >pxempty.txt
run unproject cam.yaml px1col.txt
check "[24] unproject of a 1-column line: an error naming px1col.txt:2, the line before written" \
    "$([ $rc -eq 1 ] && grep -q 'px1col.txt:2: 1 columns' err && [ "$(wc -l <out)" = 1 ]; echo $?)" "$(what)"
run unproject cam.yaml px3col.txt
check "[24] unproject of a 3-column line (a world point): an error naming px3col.txt:2" \
    "$([ $rc -eq 1 ] && grep -q 'px3col.txt:2: 3 columns: expected 2' err; echo $?)" "$(what)"
run unproject cam.yaml pxnan.txt
check "[24] unproject of a NaN: an error naming pxnan.txt:2" \
    "$([ $rc -eq 1 ] && grep -q 'pxnan.txt:2:.*NaN' err; echo $?)" "$(what)"
run unproject --nan cam.yaml pxnan.txt
check "[24] unproject --nan of a NaN: still an error (bad input, not a pixel without a ray)" \
    "$([ $rc -eq 1 ] && grep -q 'pxnan.txt:2:' err; echo $?)" "$(what)"
run unproject cam.yaml pxempty.txt
check "[24] unproject of an empty file: nothing out, exit 0" "$([ $rc -eq 0 ] && [ ! -s out ] && [ ! -s err ]; echo $?)" "$(what)"
run unproject nosuch.yaml px2.txt
check "[24] unproject with a missing camera: an error naming it, nothing out" \
    "$([ $rc -eq 1 ] && grep -q 'nosuch.yaml' err && [ ! -s out ]; echo $?)" "$(what)"
run unproject cam.yaml nosuch.txt
check "[24] unproject of a missing pixel file: an error naming it" "$([ $rc -eq 1 ] && grep -q 'nosuch.txt' err; echo $?)" "$(what)"
# a fold: brown with k1 = -0.5 (r (1 - r^2 / 2) peaks at 0.544 at
# r = sqrt(2/3)), a pixel at distorted radius 0.6 has no ray
# (the fp fit's covariance names kappa1, kappa2: not this camera's, dropped)
sed 's/^  coefficients: .*/  coefficients: [-0.5, 0, 0, 0, 0]/; s/^  model: fp/  model: brown/' cam.yaml |
	awk '/^covariance:/ { skip = 1; next } skip && /^ / { next } { skip = 0; print }' >fold.yaml
awk '/^K:/ { getline; gsub(/[][,]/, " "); split($0, a, " "); f = a[2]; x0 = a[4]
	getline; gsub(/[][,]/, " "); split($0, b, " "); y0 = b[4]
	printf "%.17g %.17g\n%.17g %.17g\n%.17g %.17g\n", x0, y0, x0 + 0.6 * f, y0, x0 + 0.1 * f, y0 }' fold.yaml >pxfold.txt
run unproject fold.yaml pxfold.txt
check "[24] unproject past the fold: an error naming pxfold.txt:2, the line before written" \
    "$([ $rc -eq 1 ] && grep -q 'pxfold.txt:2:.*no ray' err && [ "$(wc -l <out)" = 1 ]; echo $?)" "$(what)"
run unproject --nan fold.yaml pxfold.txt
check "[24] unproject --nan past the fold: nan nan nan, the rest unprojected, a warning, exit 0" \
    "$([ $rc -eq 0 ] && [ "$(sed -n 2p out)" = "nan nan nan" ] && [ "$(wc -l <out)" = 3 ] &&
       grep -q 'warning: 1 pixels have no ray' err; echo $?)" "$(what)"

# ---------------------------------------------------------------------------
# Camera files: the round trip, and files that must not be believed.

# [23] convert camcal -> camcal gives back the same bytes, whatever made it
awk 'NR % 3 == 0' behind.txt >j1.txt
awk 'NR % 3 == 1' behind.txt >j2.txt
awk 'NR % 3 == 2' behind.txt >j3.txt
i=0
while read -r args; do
	i=$((i + 1))
	run calibrate $args -o rt$i.yaml
	if [ $rc -ne 0 ]; then fail "[23] calibrate $args" "$(what)"; continue; fi
	run convert --format camcal rt$i.yaml
	check "[23] convert of 'calibrate $args' is byte-identical" "$(cmp -s out rt$i.yaml; echo $?)" \
	    "$(diff rt$i.yaml out | head -n 3 | tr '\n' '|')"
done <<EOF2
pts.txt
--reject 3 behind.txt
--ransac behind.txt
--ransac --reject 2 --seed 5 behind.txt
--loss cauchy pts.txt
--loss huber --loss-scale 0.5 pts.txt
--distortion brown --tangential --radial 3 pts.txt
--unit-aspect --fix-center --radial 1 pts.txt
--linear pts.txt
--linear --reject 3 behind.txt
--model affine pts.txt
--image-size 768x576 --zero-skew pts.txt
--joint j1.txt j2.txt j3.txt --reject 3
--joint --loss cauchy j1.txt j3.txt
EOF2

# [11] derived keys that contradict the primary ones
run calibrate -o good.yaml "$SAMPLE"
for edit in 's/^mirrored: false/mirrored: true/:mirrored' \
            's/^camera_center: \[/camera_center: [1/:camera_center' \
            's/^rvec: \[/rvec: [1/:rvec' \
            '/^projection_matrix:/{n;s/\[/[1/}:projection_matrix' \
            's/^  aspect_ratio: /  aspect_ratio: 1/:aspect_ratio'; do
	key=${edit##*:}
	sed "${edit%:*}" good.yaml >edited.yaml
	run info edited.yaml
	check "[11] an edited $key is refused, naming it" \
	    "$([ $rc -eq 1 ] && grep -q "edited.yaml:[0-9]*: .*$key" err; echo $?)" "$(what)"
done

# [13] a long ROS camera name survives the round trip; too long is refused
name=$(awk 'BEGIN { while (length(s) < 200) s = s "cam"; print substr(s, 1, 200) }')
run calibrate --distortion brown --zero-skew --image-size 768x576 --format ros --camera-name "$name" -o ros.yaml "$SAMPLE"
run convert --format ros ros.yaml
check "[13] a 200-byte ROS camera_name: convert gives the same file" "$([ $rc -eq 0 ] && cmp -s out ros.yaml; echo $?)" "$(what)"
run calibrate --distortion brown --zero-skew --image-size 768x576 --format ros --camera-name "$name$name" "$SAMPLE"
check "[13] a 400-byte --camera-name: usage error" "$([ $rc -eq 2 ]; echo $?)" "$(what)"

# The covariance (design §4.13): kept by convert, refused when edited into
# something that is not a covariance of this camera.
run convert --format camcal good.yaml
check "covariance: convert camcal -> camcal gives the same file" \
    "$([ $rc -eq 0 ] && cmp -s out good.yaml && grep -q '^covariance:' out; echo $?)" "$(what)"
# covedit NAME AWK-PROGRAM: edited.yaml = good.yaml with the covariance's
# rows changed (r: the row number from 1, in the matrix; names: the line)
covedit() {
	awk "
		/^covariance:/ { cov = 1 }
		cov && /^  matrix:/ { mat = 1; print; next }
		cov && mat && /^  - \[/ { r++; $2; print; next }
		cov && /^  names:/ { $2; print; next }
		/^[^ ]/ && !/^covariance:/ { cov = 0; mat = 0 }
		{ print }" good.yaml >edited.yaml
	run info edited.yaml
	check "covariance: $1 is refused, naming the file" \
	    "$([ $rc -eq 1 ] && grep -q "edited.yaml:[0-9]*: .*covariance" err; echo $?)" "$(what)"
}
covedit "an asymmetric matrix" 'if (r == 1) sub(/, [^,]*,/, ", 7,")'
covedit "a negative variance" 'if (r == 2) { split($0, f, ", "); sub(/^  - \[/, "", f[1]); $0 = "  - [" f[1] ", -" f[2]; for (i = 3; i in f; i++) $0 = $0 ", " f[i] }'
covedit "a matrix of the wrong size" 'if (r == 13) next'
covedit "a name of another model" 'sub(/kappa1/, "k1")'
covedit "names out of order" 'sub(/alpha, beta/, "beta, alpha")'
covedit "no pose rows for a camera with a pose" 'sub(/, rx, ry, rz, tx, ty, tz/, "")'
# alpha and beta correlated 10 times beyond 1: not a covariance
awk '/^covariance:/ { cov = 1 } cov && /^  - \[/ { r++
	if (r <= 2) { n = split($0, f, ", "); sub(/^  - \[/, "", f[1])
		if (r == 1) big = 10 * f[2]
		f[3 - r] = big
		$0 = "  - [" f[1]; for (i = 2; i <= n; i++) $0 = $0 ", " f[i] } }
	{ print }' good.yaml >edited.yaml
run info edited.yaml
check "covariance: a matrix that is not positive semidefinite is refused, naming the file" \
    "$([ $rc -eq 1 ] && grep -q "edited.yaml:[0-9]*: .*positive semidefinite" err; echo $?)" "$(what)"

# Var(alpha) = 0 with alpha's covariances kept: the 2 x 2 minors are
# negative, so it is no covariance, though its correlation matrix (a zero
# variance's row left out) is; project --sigma printed nan and a rho
# beyond 1 from it
awk '/^covariance:/ { cov = 1 } cov && /^  - \[/ { r++
	if (r == 1) sub(/^  - \[[^,]*,/, "  - [0,") }
	{ print }' good.yaml >edited.yaml
printf '0 0 0\n' >origin.txt
run project --sigma edited.yaml origin.txt
check "covariance: a zero variance with non-zero covariances is refused, naming the file" \
    "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q "edited.yaml:[0-9]*: .*positive semidefinite: the variance \[0\]\[0\] is 0" err; echo $?)" "$(what)"

# the uncertainty is the covariance's diagonal: info printed the edited
# 1-sigma, project --sigma used the covariance's
awk '/^uncertainty:/ { u = 1 } /^[^ ]/ && !/^uncertainty:/ { u = 0 }
	u && /^  alpha:/ { $0 = "  alpha: 100" } { print }' good.yaml >edited.yaml
run info edited.yaml
check "uncertainty: a 1-sigma that is not the covariance's is refused, naming its line" \
    "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q "edited.yaml:[0-9]*: 'uncertainty.alpha' is 100, but" err; echo $?)" "$(what)"
run calibrate --distortion brown -o brown.yaml "$SAMPLE"
awk '/^uncertainty:/ { u = 1 } /^[^ ]/ && !/^uncertainty:/ { u = 0 }
	{ print } u && /^  k2:/ { print "  k3: 0.5" }' brown.yaml >edited.yaml
run info edited.yaml
check "uncertainty: a 1-sigma for a fixed coefficient is refused, naming its line" \
    "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q "edited.yaml:[0-9]*: 'uncertainty.k3' is given, but 'covariance' has no row" err; echo $?)" "$(what)"

echo "$PASS passed, $FAILN failed"
[ "$FAILN" -eq 0 ]

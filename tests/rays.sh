#!/bin/sh
# tests/rays.sh - from pixels back to rays: `camcal unproject` against
# `camcal project` for every lens model, its four outputs, a fisheye past
# 90 degrees, and the README's pipeline from a corner detector's file to
# rays.
#
#   sh tests/rays.sh ./camcal
#
# Every case prints "ok - NAME" or "FAIL - NAME: DETAIL" (the round trips
# name their worst error); the last line is "N passed, N failed".

CAMCAL=${1:-./camcal}
case $CAMCAL in
	/*) ;;
	*) CAMCAL=$(pwd)/$CAMCAL ;;
esac
CAMCAL_WRAP=${CAMCAL_WRAP-}
ROOT=$(cd "$(dirname "$0")/.." && pwd)

T=$(mktemp -d "${TMPDIR:-/tmp}/camcal-rays.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
cd "$T" || exit 1

PASS=0
FAILN=0
ok() { PASS=$((PASS + 1)); echo "ok - $1"; }
fail() { FAILN=$((FAILN + 1)); echo "FAIL - $1: $2"; }
check() { if [ "$2" -eq 0 ]; then ok "$1"; else fail "$1" "$3"; fi; }
run() {
	$CAMCAL_WRAP "$CAMCAL" "$@" >out 2>err </dev/null
	rc=$?
}
what() { echo "exit $rc, stderr '$(head -n 1 err | cut -c 1-160)'"; }
# worst A B: the largest |a - b| over the columns of two files, line by line
worst() {
	paste -d ' ' "$1" "$2" | awk '{ n = NF / 2; for (i = 1; i <= n; i++) {
		d = $i - $(i + n); if (d < 0) d = -d; if (d > w) w = d } }
		END { printf "%.3g\n", w + 0 }'
}
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "" && a + 0 <= b + 0) }'; }

# camera NAME MODEL THETA_DEG FX "COEFFICIENTS": a camcal file, K of
# (1.14) written as camcal computes it, R = Rz(0.3) Ry(-0.4) Rx(0.2),
# t = (0.1, -0.2, 3); the centre and R go to NAME.pose for the checks.
camera() {
	awk -v name="$1" -v model="$2" -v th="$3" -v f="$4" -v k="$5" 'BEGIN {
		pi = atan2(0, -1); s = sin(th * pi / 180); c = cos(th * pi / 180)
		if (th == 90) c = 0
		a = f; b = f * 0.9875; x0 = 330; y0 = 245
		printf "camcal: 1\nmodel: perspective\nK:\n" >(name ".yaml")
		printf "- [%.17g, %.17g, %.17g]\n", a, c == 0 ? 0 : -a * c / s, x0 >>(name ".yaml")
		printf "- [0, %.17g, %.17g]\n- [0, 0, 1]\n", b / s, y0 >>(name ".yaml")
		printf "intrinsics: {alpha: %.17g, beta: %.17g, theta_deg: %.17g, x0: %.17g, y0: %.17g}\n", a, b, th, x0, y0 >>(name ".yaml")
		ax = 0.2; ay = -0.4; az = 0.3
		X[1,1] = 1; X[2,2] = cos(ax); X[2,3] = -sin(ax); X[3,2] = sin(ax); X[3,3] = cos(ax)
		Y[2,2] = 1; Y[1,1] = cos(ay); Y[1,3] = sin(ay); Y[3,1] = -sin(ay); Y[3,3] = cos(ay)
		Z[3,3] = 1; Z[1,1] = cos(az); Z[1,2] = -sin(az); Z[2,1] = sin(az); Z[2,2] = cos(az)
		for (i = 1; i <= 3; i++) for (j = 1; j <= 3; j++) {
			M[i,j] = 0; for (m = 1; m <= 3; m++) M[i,j] += Y[i,m] * X[m,j] }
		for (i = 1; i <= 3; i++) for (j = 1; j <= 3; j++) {
			R[i,j] = 0; for (m = 1; m <= 3; m++) R[i,j] += Z[i,m] * M[m,j] }
		t[1] = 0.1; t[2] = -0.2; t[3] = 3
		printf "R:\n" >>(name ".yaml")
		for (i = 1; i <= 3; i++)
			printf "- [%.17g, %.17g, %.17g]\n", R[i,1], R[i,2], R[i,3] >>(name ".yaml")
		printf "t: [%.17g, %.17g, %.17g]\n", t[1], t[2], t[3] >>(name ".yaml")
		printf "distortion: {model: %s, coefficients: [%s]}\n", model, k >>(name ".yaml")
		for (j = 1; j <= 3; j++) O[j] = -(R[1,j] * t[1] + R[2,j] * t[2] + R[3,j] * t[3])
		printf "%.17g %.17g %.17g", O[1], O[2], O[3] >(name ".pose")
		for (i = 1; i <= 3; i++) for (j = 1; j <= 3; j++) printf " %.17g", R[i,j] >>(name ".pose")
		printf "\n" >>(name ".pose")
	}'
}

# rays NAME FISHEYE: the rays of the test (unit, camera frame) in
# NAME.ray, their world points 0.5-5 units out in NAME.P, and (not
# fisheye) the ideal pixels they come from in NAME.q.  Not fisheye: a
# 25 x 19 grid of pixels over the 640 x 480 image and a quarter of it
# again on each side, through K^-1; fisheye: 0 to 95 degrees off the axis.
rays() {
	awk -v name="$1" -v fe="$2" -v pose="$(cat "$1.pose")" '
	function out(x, y, z, u, v,   n, s) {
		n = sqrt(x * x + y * y + z * z); x /= n; y /= n; z /= n
		s = 0.5 + 4.5 * ((k++ * 0.618034) % 1)
		printf "%.17g %.17g %.17g\n", x, y, z >(name ".ray")
		printf "%.17g %.17g %.17g\n", o[1] + s * (r[1] * x + r[4] * y + r[7] * z),
		    o[2] + s * (r[2] * x + r[5] * y + r[8] * z),
		    o[3] + s * (r[3] * x + r[6] * y + r[9] * z) >(name ".P")
		if (!fe) printf "%.17g %.17g\n", u, v >(name ".q")
	}
	BEGIN {
		split(pose, p, " "); for (i = 1; i <= 3; i++) o[i] = p[i]
		for (i = 1; i <= 9; i++) r[i] = p[i + 3]
		getline; getline; getline; getline; split($0, k0, /[][, ]+/)
		getline; split($0, k1, /[][, ]+/)
		a = k0[2]; sk = k0[3]; x0 = k0[4]; b = k1[3]; y0 = k1[4]
		pi = atan2(0, -1)
		if (fe) for (i = 0; i <= 40; i++) for (j = 0; j < 24; j++) {
			th = i * 95 / 40 * pi / 180; ph = j * 2 * pi / 24 + i * 0.1
			out(sin(th) * cos(ph), sin(th) * sin(ph), cos(th))
		} else for (i = 0; i < 25; i++) for (j = 0; j < 19; j++) {
			u = -160 + 960 * i / 24; v = -120 + 720 * j / 18
			yn = (v - y0) / b; xn = (u - x0 - sk * yn) / a
			out(xn, yn, 1, u, v)
		}
	}' <"$1.yaml"
}

# name model theta f coefficients: one line a lens (fisheye last)
cat >lenses <<'EOF'
none none 90 800 -
fp fp 90 800 0.05, -0.01, 0.002
brown brown 90 800 -0.25, 0.08, 0.001, -0.0005, 0.01
brown-skew brown 89.5 800 -0.25, 0.08, 0.001, -0.0005, 0.01
brown-tilt brown 90 800 -0.2, 0.05, 0.001, -0.001, 0.005, 0, 0, 0, 0, 0, 0, 0, 0.01, -0.015
rational rational 90 800 -0.2, 0.05, 0.001, -0.001, 0.005, 0.1, 0.02, 0.001
rational-prism rational 90 800 -0.2, 0.05, 0.001, -0.001, 0.005, 0.1, 0.02, 0.001, 0.002, -0.001, 0.0015, 0.0005
rational-prism-tilt rational 90 800 -0.2, 0.05, 0.001, -0.001, 0.005, 0.1, 0.02, 0.001, 0.002, -0.001, 0.0015, 0.0005, 0.01, -0.015
fisheye fisheye 90 300 -0.02, 0.003, -0.0003, 0.00002
EOF

while read -r name model th f k; do
	fe=0
	[ "$model" = fisheye ] && fe=1
	[ "$k" = - ] && k=
	camera "$name" "$model" "$th" "$f" "$k"
	rays "$name" $fe
	n=$(wc -l <"$name.ray")
	run project "$name.yaml" "$name.P"
	if [ $rc -ne 0 ]; then fail "$name: project" "$(what)"; continue; fi
	mv out "$name.px"
	run unproject "$name.yaml" "$name.px"
	w=$(worst out "$name.ray")
	check "$name: unproject(project(P)) is P's unit ray over the image and beyond ($n pixels, worst $w)" \
	    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = "$n" ] && le "$w" 1e-12; echo $?)" "$(what)"
	if [ $fe -eq 1 ]; then
		check "$name: rays past 90 degrees come back with z < 0" \
		    "$(awk '$3 < 0 { b++ } END { exit !(b >= 24) }' out; echo $?)" "$(awk '$3 < 0' out | wc -l) behind"
	fi
	awk -v p="$(cat "$name.pose")" '{ split(p, r, " ")
		printf "%s %s %s %.17g %.17g %.17g\n", r[1], r[2], r[3],
		    r[4] * $1 + r[7] * $2 + r[10] * $3, r[5] * $1 + r[8] * $2 + r[11] * $3,
		    r[6] * $1 + r[9] * $2 + r[12] * $3 }' "$name.ray" >"$name.world"
	run unproject --world "$name.yaml" "$name.px"
	w=$(worst out "$name.world")
	check "$name: --world is the centre and R^T ray (worst $w)" \
	    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = "$n" ] && le "$w" 1e-12; echo $?)" "$(what)"
	[ $fe -eq 1 ] && continue
	awk '{ printf "%.17g %.17g\n", $1 / $3, $2 / $3 }' "$name.ray" >"$name.n"
	run unproject --normalized "$name.yaml" "$name.px"
	w=$(worst out "$name.n")
	check "$name: --normalized is x/z y/z (worst $w)" \
	    "$([ $rc -eq 0 ] && le "$w" 1e-12; echo $?)" "$(what)"
	run unproject --undistort "$name.yaml" "$name.px"
	w=$(worst out "$name.q")
	check "$name: --undistort is the ideal pixel under the same K (worst $w px)" \
	    "$([ $rc -eq 0 ] && le "$w" 1e-9; echo $?)" "$(what)"
done <lenses

# Lens models that are the identity, or nearly, far from the axis: OpenCV
# files with every radial term 0 (a ROS rectified camera's D = 0), 8 and
# 14 zeros, tangential terms only, tilt only, k1 = 1e-300.  The map is
# one-to-one well past normalised radius 1 (45 degrees): points out to
# radius 8 project and come back as their unit rays.
ocv() {
	printf '%%YAML:1.0\n---\nimage_width: 768\nimage_height: 576\ncamera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [800, 0, 400, 0, 780, 300, 0, 0, 1]\ndistortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: %d\n  dt: d\n  data: [%s]\n' \
	    "$(echo "$2" | awk -F, '{ print NF }')" "$2" >"$1.yaml"
}
awk 'BEGIN { for (i = 0; i <= 40; i++) for (j = 0; j < 6; j++) {
	r = i * 0.2; ph = j * 1.0471975511965976 + 0.3
	x = r * cos(ph); y = r * sin(ph); n = sqrt(x * x + y * y + 1)
	printf "%.17g %.17g %.17g\n", x, y, 1 >"flat.P"
	printf "%.17g %.17g %.17g\n", x / n, y / n, 1 / n >"flat.ray" } }'
while read -r name k; do
	ocv "$name" "$k"
	run project "$name.yaml" flat.P
	if [ $rc -ne 0 ]; then fail "$name: project" "$(what)"; continue; fi
	mv out "$name.px"
	run unproject "$name.yaml" "$name.px"
	w=$(worst out flat.ray)
	check "$name: every pixel out to normalised radius 8 has its ray (worst $w)" \
	    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = "$(wc -l <flat.ray)" ] && le "$w" 1e-12; echo $?)" "$(what)"
done <<'EOF'
zero5 0, 0, 0, 0, 0
zero8 0, 0, 0, 0, 0, 0, 0, 0
zero14 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0
tangential 0, 0, 0.001, 0.001, 0
tilt-only 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.01, -0.015
k1-1e-300 1e-300, 0, 0, 0, 0
EOF

# Far from the axis the inverses' test is relative (design 3.9): a brown
# lens without a fold (g increases on [0, inf)) maps every pixel, out to
# 1e100 pixels, and a fisheye theta_d = theta + theta^9 every angle to
# 179 degrees, where theta_d is 1e4 and one ulp of it 2e-12.
ocv farbrown '-0.19435596922158474, 0.04113836013511888, 0, 0, 0'
awk 'BEGIN { for (e = 3; e <= 100; e += 0.5) for (y = 0; y < 6; y++) printf "%.17g %d\n", 10 ^ e, y }' >far.px
run unproject farbrown.yaml far.px
cp out far.ray
run project farbrown.yaml far.ray
w=$(paste -d ' ' far.px out | awk '{ d = ($3 - $1) / $1; e = ($4 - $2) / $1
	if (d < 0) d = -d; if (e < 0) e = -e; if (d > w) w = d; if (e > w) w = e }
	END { printf "%.3g\n", w + 0 }')
check "brown without a fold: pixels out to 1e100 have rays, and project them back (worst $w relative)" \
    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = "$(wc -l <far.px)" ] && le "$w" 1e-12; echo $?)" "$(what)"
camera farfish fisheye 90 300 "0, 0, 0, 1"
awk 'BEGIN { pi = atan2(0, -1); for (i = 0; i <= 179; i++) for (j = 0; j < 4; j++) {
	th = i * pi / 180; ph = j * pi / 2 + 0.2
	printf "%.17g %.17g %.17g\n", sin(th) * cos(ph), sin(th) * sin(ph), cos(th) } }' >farfish.ray
awk -v p="$(cat farfish.pose)" '{ split(p, r, " ")
	printf "%.17g %.17g %.17g\n", r[1] + r[4] * $1 + r[7] * $2 + r[10] * $3,
	    r[2] + r[5] * $1 + r[8] * $2 + r[11] * $3, r[3] + r[6] * $1 + r[9] * $2 + r[12] * $3 }' farfish.ray >farfish.P
run project farfish.yaml farfish.P
mv out farfish.px
run unproject farfish.yaml farfish.px
w=$(worst out farfish.ray)
check "fisheye theta + theta^9: every angle to 179 degrees has its ray (worst $w)" \
    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = "$(wc -l <farfish.ray)" ] && le "$w" 1e-12; echo $?)" "$(what)"

# A pinhole's pixels far out: the ray (x_d, 1) is scaled before it is
# normalised, so a pixel at 1e200 (whose squares overflow) still gives a
# unit ray along x_d, in front (z > 0), never 0 0 0.
printf '1e100 245\n1e200 245\n-1e300 245\n330 1e306\n' >huge.px
run unproject none.yaml huge.px
check "none: pixels out to 1e306 give unit rays along the pixel, z > 0" \
    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = 4 ] && awk -v s="1 1 -1 0" -v t="0 0 0 1" '
	BEGIN { split(s, a, " "); split(t, b, " ") }
	{ n = $1 * $1 + $2 * $2 + $3 * $3; d = n - 1; if (d < 0) d = -d
	  if (d > 1e-15 || !($3 > 0) || $1 != a[NR] || $2 != b[NR]) bad++ }
	END { exit bad > 0 }' out; echo $?)" "$(what), $(tr '\n' '|' <out)"
run unproject --normalized none.yaml huge.px
check "none: and their normalised points" \
    "$([ $rc -eq 0 ] && awk 'NR == 2 { exit !($1 > 1.24e197 && $1 < 1.26e197 && $2 == 0) }' out; echo $?)" "$(what)"

# The fp model's inverse, lambda x_d, overflows first: its ray is then
# (x_d, 1 / lambda); past where lambda itself overflows there is none.
printf '1e20 245\n1e50 245\n-1e48 245\n1e100 245\n' >hugefp.px
run unproject --nan fp.yaml hugefp.px
check "fp: pixels out to 1e50 give unit rays along the pixel, 1e100 none" \
    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = 4 ] && awk -v s="1 1 -1" '
	BEGIN { split(s, a, " ") }
	NR < 4 { n = $1 * $1 + $2 * $2 + $3 * $3; d = n - 1; if (d < 0) d = -d
	  if (d > 1e-15 || !($3 >= 0) || $1 != a[NR] || $2 != 0) bad++ }
	NR == 4 && $0 != "nan nan nan" { bad++ }
	END { exit bad > 0 }' out; echo $?)" "$(what), $(tr '\n' '|' <out)"

# Past the radial part's maximum (|u| 0.8034 at r = 1.136 here) the
# tangential terms carry points of the axis branch further: their pixels
# have rays (det J > 0 all the way from the axis to them).
ocv tanfar '-0.1604, -0.0662, -0.005, 0.0084, 0.0114'
printf '0.75585543 -0.62149003 1\n1.03494395 -0.05026081 1\n0.9 0.1 1\n' >tanfar.P
awk '{ printf "%.17g %.17g\n", $1, $2 }' tanfar.P >tanfar.n
run project tanfar.yaml tanfar.P
mv out tanfar.px
run unproject --normalized tanfar.yaml tanfar.px
w=$(worst out tanfar.n)
check "tangential terms past the radial maximum: the pixels have their rays (worst $w)" \
    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = 3 ] && le "$w" 1e-12; echo $?)" "$(what)"

# A calibrated camera, beyond the region its points cover: the sample's
# pixels span about 100-700 x 40-560; a grid over -200..1000 x -200..800
# goes to world rays (200 units out along each), back to pixels through
# project, and to the same rays again.  Far out the fitted lens folds
# (--nan marks those pixels); every pixel of the points' region has a ray.
# (The rational model fitted to the sample folds at 9 degrees, inside
# its points: `info` says so, and unproject refuses the pixels past it.)
for dist in fp brown; do
	tang=
	[ $dist = brown ] && tang=--tangential
	run calibrate --distortion $dist --radial 3 $tang "$ROOT/data/sample.txt"
	cp out cal_$dist.yaml
	awk 'BEGIN { for (u = -200; u <= 1000; u += 25) for (v = -200; v <= 800; v += 25) print u, v }' >grid.px
	run unproject --nan --world cal_$dist.yaml grid.px
	paste -d ' ' grid.px out | awk '$3 != "nan"' >grid.ok
	awk '$1 >= 100 && $1 <= 700 && $2 >= 40 && $2 <= 560' grid.px | wc -l >inside.n
	awk '$1 >= 100 && $1 <= 700 && $2 >= 40 && $2 <= 560' grid.ok | wc -l >inside.ok
	awk '{ print $1, $2 }' grid.ok >grid.okpx
	awk '{ printf "%.17g %.17g %.17g\n", $3 + 200 * $6, $4 + 200 * $7, $5 + 200 * $8 }' grid.ok >grid.P
	awk '{ print $6, $7, $8 }' grid.ok >grid.dir
	run project cal_$dist.yaml grid.P
	w=$(worst out grid.okpx)
	check "calibrated $dist: project(unproject(p)) is p beyond the points' region ($(wc -l <grid.ok) of $(wc -l <grid.px) pixels have a ray, all $(cat inside.n) inside; worst $w px)" \
	    "$([ $rc -eq 0 ] && [ "$(cat inside.n)" = "$(cat inside.ok)" ] && [ "$(wc -l <grid.ok)" -gt "$(cat inside.n)" ] && le "$w" 1e-9; echo $?)" "$(what)"
	cp out grid.back
	run unproject --world cal_$dist.yaml grid.back
	awk '{ print $4, $5, $6 }' out >grid.dir2
	w=$(worst grid.dir2 grid.dir)
	check "calibrated $dist: and unproject of that is the same ray (worst $w)" \
	    "$([ $rc -eq 0 ] && [ -s grid.dir2 ] && le "$w" 1e-12; echo $?)" "$(what)"
done

# A fisheye pixel past 90 degrees has a ray but no normalised point.
awk '$3 < 0 { print NR; exit }' fisheye.ray >line
L=$(cat line)
run unproject --normalized fisheye.yaml fisheye.px
check "fisheye: --normalized of a ray past 90 degrees: an error naming fisheye.px:$L" \
    "$([ $rc -eq 1 ] && grep -q "fisheye.px:$L:" err && [ "$(wc -l <out)" = $((L - 1)) ]; echo $?)" "$(what)"
run unproject --nan --undistort fisheye.yaml fisheye.px
check "fisheye: --nan --undistort writes nan nan for it, warns, exit 0" \
    "$([ $rc -eq 0 ] && [ "$(sed -n "${L}p" out)" = "nan nan" ] && grep -q 'warning: .* no ray' err &&
       [ "$(wc -l <out)" = "$(wc -l <fisheye.px)" ]; echo $?)" "$(what)"

# Streaming: a line out as each comes in, the same as a file.
sed -n 1,5p brown.px >head5.px
sed -n 1,5p brown.px | $CAMCAL_WRAP "$CAMCAL" unproject brown.yaml >stdin.out 2>err
run unproject brown.yaml head5.px
check "standard input: the same rays as from the file" \
    "$([ $rc -eq 0 ] && [ -s out ] && cmp -s out stdin.out; echo $?)" "$(what)"
yes '320 240' | head -n 300000 | $CAMCAL_WRAP "$CAMCAL" unproject brown.yaml - | head -n 3 >out 2>err
check "an endless stream is written as it is read" "$([ "$(wc -l <out)" = 3 ]; echo $?)" "$(wc -l <out) lines"
printf '# a comment\n\n320 240\n  # another\n330 245\n' >cm.txt
run unproject brown.yaml cm.txt
check "comments and blank lines are skipped, as project skips them" \
    "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = 2 ]; echo $?)" "$(what)"

# --view and --world of a joint file; usage errors.  view AX AY [N S]:
# a board of 9 x 6 corners 25 apart (or N x N, S apart) turned about x
# and y, 600 in front of fx 800, fy 790, cx 330, cy 245.
view() {
	awk -v ax="$1" -v ay="$2" -v n="${3-}" -v sq="${4-25}" 'BEGIN {
		cx = cos(ax); sx = sin(ax); cy = cos(ay); sy = sin(ay)
		nc = n ? n : 9; nr = n ? n : 6
		for (r = 0; r < nr; r++) for (c = 0; c < nc; c++) {
			X = sq * (c - (nc - 1) / 2); Y = sq * (r - (nr - 1) / 2)
			y1 = cx * Y; z1 = sx * Y
			x = cy * X + sy * z1 + 10; y = y1 - 5; z = -sy * X + cy * z1 + 600
			printf "%.17g %.17g\n", 800 * x / z + 330, 790 * y / z + 245
		} }'
}
view 0.3 0.1 >v1.txt
view -0.2 0.35 >v2.txt
view 0.1 -0.4 >v3.txt
run calibrate --board 9x6 --square 25 --distortion brown --radial 0 --zero-skew -o joint.yaml v1.txt v2.txt v3.txt
"$CAMCAL" board 9x6 --square 25 >obj.txt
run unproject --world --view 2 joint.yaml v2.txt
# each corner's ray passes through its board point: |(P - O) x d| small
paste -d ' ' out obj.txt | awk '{ px = $7 - $1; py = $8 - $2; pz = $9 - $3
	cx = py * $6 - pz * $5; cy = pz * $4 - px * $6; cz = px * $5 - py * $4
	d = sqrt(cx * cx + cy * cy + cz * cz); if (d > w) w = d }
	END { printf "%.3g\n", w }' >dist
check "--world --view 2: every corner's ray passes through its board point (worst $(cat dist))" \
    "$([ $rc -eq 0 ] && le "$(cat dist)" 1e-6; echo $?)" "$(what)"
run unproject --world --view v3.txt joint.yaml v3.txt
check "--view NAME: the view so named" "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = 54 ]; echo $?)" "$(what)"
run unproject --view 2 joint.yaml v2.txt
check "--view without --world: usage error" "$([ $rc -eq 2 ] && grep -q -- '--world' err; echo $?)" "$(what)"
run unproject --normalized --undistort brown.yaml brown.px
check "two outputs: usage error" "$([ $rc -eq 2 ] && [ ! -s out ]; echo $?)" "$(what)"
run unproject --world --view 7 joint.yaml v2.txt
check "--view 7 of 3 views: an error found in the file (exit 1)" "$([ $rc -eq 1 ] && grep -q 'no view' err; echo $?)" "$(what)"
# Views named by frame numbers: a string that is one view's name and
# another's number is refused (exit 1, naming both), project's too; a
# number that is no view's name, or a name that is no valid number,
# selects as before.
{
	echo '# filename x y level'
	view 0.3 0.1 | awk '{ print "2", $1, $2, 0 }'
	view -0.2 0.35 | awk '{ print "1", $1, $2, 0 }'
	view 0.1 -0.4 | awk '{ print "02", $1, $2, 0 }'
	view 0.25 -0.2 | awk '{ print "9", $1, $2, 0 }'
} >frames.vnl
run calibrate --board 9x6 --square 25 --distortion brown --radial 0 --zero-skew -o frames.yaml frames.vnl
for v in 1 2 02; do
	run unproject --world --view $v frames.yaml v1.txt
	check "unproject --view $v, a view's name and another's number: refused, both named" \
	    "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q "ambiguous" err && grep -q "view [1-4] is so named, and view [1-4] has that number" err; echo $?)" "$(what)"
	run project --view $v frames.yaml obj.txt
	check "project --view $v: refused likewise" "$([ $rc -eq 1 ] && [ ! -s out ] && grep -q ambiguous err; echo $?)" "$(what)"
done
run unproject --world --view 3 frames.yaml v3.txt
cp out f3.out
run unproject --world --view 9 frames.yaml v3.txt
check "--view 3 (no view so named) and --view 9 (view 4's name, no view 9): they select" \
    "$([ $rc -eq 0 ] && [ -s out ] && [ -s f3.out ] && ! cmp -s out f3.out; echo $?)" "$(what)"
run unproject --world --view ' 3' frames.yaml v3.txt
check "--view ' 3' is not view 3" "$([ $rc -eq 1 ] && grep -q 'no view' err; echo $?)" "$(what)"
run convert --format opencv joint.yaml
printf '%s\n' "$(cat out)" >cv.yaml
run unproject --world cv.yaml v1.txt
check "--world of a file without a pose: refused, saying why" "$([ $rc -eq 1 ] && grep -q 'pose' err && [ ! -s out ]; echo $?)" "$(what)"
run unproject cv.yaml v1.txt
check "an OpenCV file: camera-frame rays" "$([ $rc -eq 0 ] && [ "$(wc -l <out)" = 54 ]; echo $?)" "$(what)"

# The README's pipeline, word for word, on a detector's corners.vnl of
# three views of a 10 x 10 board (generated here as mrgingham writes it).
{
	echo '# filename x y level'
	for i in 1 2 3; do view $(echo "0.3 0.1 -0.2 0.35 0.1 -0.4" | cut -d ' ' -f $((2 * i - 1))-$((2 * i))) 10 30 |
		awk -v n="img$i.png" '{ print n, $1, $2, 0 }'; done
} >corners.vnl
printf '330 245\n0 0\n639 479\n' >pixels.txt
(
	set -e
	camcal() { $CAMCAL_WRAP "$CAMCAL" "$@"; }
	# --- from README.md
	camcal calibrate --board 10x10 --square 30 --distortion brown -o cam.yaml corners.vnl
	camcal unproject cam.yaml pixels.txt > rays.txt
	camcal unproject --world --view img2.png cam.yaml pixels.txt > world.txt
	# ---
) >/dev/null 2>err
rc=$?
check "README pipeline: corners.vnl -> calibrate --board -> unproject" \
    "$([ $rc -eq 0 ] && [ "$(wc -l <rays.txt)" = 3 ] && [ "$(awk 'NF == 6' world.txt | wc -l)" = 3 ] &&
       awk 'NR == 1 { exit !($1 * $1 + $2 * $2 < 1e-8 && $3 > 0.99999999) }' rays.txt; echo $?)" "$(what)"
grep -q 'camcal calibrate --board 10x10 --square 30 --distortion brown -o cam.yaml corners.vnl' "$ROOT/README.md" &&
	grep -q 'camcal unproject cam.yaml pixels.txt > rays.txt' "$ROOT/README.md" &&
	grep -q 'camcal unproject --world --view img2.png cam.yaml pixels.txt > world.txt' "$ROOT/README.md"
check "README pipeline: the commands run here are the README's" "$?" "README.md and tests/rays.sh differ"

echo "$PASS passed, $FAILN failed"
[ "$FAILN" -eq 0 ]

#!/bin/sh
# tests/rig.sh - `camcal calibrate --rig`: two and three cameras from
# synthetic views (tests/riggen), instants some cameras missed, the
# layouts of a rig file, project and unproject of one of its cameras, the
# usage and input errors; and, with python3's cv2, the comparison with
# cv2.stereoCalibrate and cv2.stereoRectify (tests/rig_opencv.py).
#
#   sh tests/rig.sh ./camcal ./build/tests/riggen
#
# Every case prints "ok - NAME" or "FAIL - NAME: DETAIL"; the last line is
# "N passed, N failed".

CAMCAL=${1:-./camcal}
RIGGEN=${2:-./build/tests/riggen}
for v in CAMCAL RIGGEN; do
	eval "p=\$$v"
	case $p in
		/*) ;;
		*) eval "$v=\$(pwd)/\$p" ;;
	esac
done
CAMCAL_WRAP=${CAMCAL_WRAP-}
ROOT=$(cd "$(dirname "$0")/.." && pwd)

T=$(mktemp -d "${TMPDIR:-/tmp}/camcal-rig.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
cd "$T" || exit 1

PASS=0
FAILN=0
ok() { PASS=$((PASS + 1)); echo "ok - $1"; }
fail() { FAILN=$((FAILN + 1)); echo "FAIL - $1: $2"; }
run() {
	$CAMCAL_WRAP "$CAMCAL" "$@" >out 2>err </dev/null
	rc=$?
}
what() { echo "exit $rc, stderr '$(head -n 1 err | cut -c 1-200)'"; }
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "" && a + 0 <= b + 0) }'; }
# expect NAME STATUS PATTERN: the last run exited STATUS, stderr matching
expect() {
	if [ "$rc" -eq "$2" ] && grep -q -- "$3" err; then ok "$1"
	else fail "$1" "$(what)"; fi
}
# views CAM N [MISS]: CAM's files of instants 1..N, --skip where missing
views() {
	i=1
	while [ "$i" -le "$2" ]; do
		f=$(printf '%s/%s-%02d.txt' "$3" "$1" "$i")
		if [ -f "$f" ]; then printf '%s\n' "$f"; else echo --skip; fi
		i=$((i + 1))
	done
}
# key FILE CAMERA KEY: the value of KEY in CAMERA's block of a rig file
key() {
	awk -v cam="$2" -v k="$3" '
		/^- name: / || /^  - name: / { in_cam = ($NF == cam) }
		in_cam && $1 == k ":" { print $2; exit }' "$1"
}

mkdir two three miss
"$RIGGEN" two 2 12 0.2 1 && "$RIGGEN" three 3 12 0.2 2 &&
	"$RIGGEN" miss 2 12 0.2 3 miss || { echo "FAIL - riggen"; exit 1; }
BASE="--distortion brown --zero-skew --image-size 640x480"
read -r _ _ _ _ _ _ _ tx ty tz <<EOF
$(sed -n 2p two/truth.txt)
EOF
B_TRUE=$(awk -v x="$tx" -v y="$ty" -v z="$tz" 'BEGIN { printf "%.17g", sqrt(x*x + y*y + z*z) }')

# --- two cameras, the camcal layout -------------------------------------
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE -v -o rig.yaml --camera left $(views left 12 two) \
	--camera right $(views right 12 two)
N="calibrate --rig: two cameras, 12 instants"
if [ "$rc" -eq 0 ] && grep -q '^model: rig$' rig.yaml && grep -q '^rig: 2 cameras, 12 instants' err
then ok "$N"; else fail "$N" "$(what)"; fi
cp rig.yaml two.yaml
b=$(key rig.yaml right baseline)
sb=$(awk '/^- name: right/ { c = 1 } c && /^  uncertainty:/ { u = 1 } c && u && $1 == "baseline:" { print $2; exit }' rig.yaml)
N="the baseline within 3 sigma of the truth ($b, sigma $sb, truth $B_TRUE)"
if [ -n "$b" ] && [ -n "$sb" ] && awk -v b="$b" -v s="$sb" -v t="$B_TRUE" 'BEGIN { d = b - t; if (d < 0) d = -d; exit !(s > 0 && d <= 3 * s) }'
then ok "$N"; else fail "$N" "baseline '$b' sigma '$sb'"; fi
N="-v: each camera, its baseline and the rectification"
if grep -q '^  left (reference): fx' err && grep -q '^    baseline ' err && grep -q '^  rectified (horizontal' err
then ok "$N"; else fail "$N" "$(tr '\n' '|' <err)"; fi
N="the rig file has the rectification"
if grep -q '^rectification:' rig.yaml; then ok "$N"; else fail "$N" "no rectification key"; fi

# the same rig read back and written again: the same bytes
run convert --format camcal -o again.yaml rig.yaml
N="convert of a rig file"
if [ "$rc" -eq 0 ] && cmp -s rig.yaml again.yaml; then ok "$N"
else fail "$N (a rig file is converted whole or refused)" "$(what)"; fi

# --- project and unproject through one camera of the rig -----------------
printf '10 20 500\n-30 5 650\n' >pts.txt
run project --camera right rig.yaml pts.txt
N="project --camera right: the points in the reference camera's frame"
if [ "$rc" -eq 0 ] && [ "$(wc -l <out)" -eq 2 ]; then ok "$N"; else fail "$N" "$(what)"; fi
cp out right.px
run unproject --camera right --world rig.yaml right.px
N="unproject --camera right --world: rays through the points, in the reference frame"
if [ "$rc" -eq 0 ] && paste -d ' ' out pts.txt | awk '{
	# centre c, direction d; the point P: |(P - c) x d| / |P - c| small
	px = $7 - $1; py = $8 - $2; pz = $9 - $3
	cx = py * $6 - pz * $5; cy = pz * $4 - px * $6; cz = px * $5 - py * $4
	e = sqrt(cx * cx + cy * cy + cz * cz) / sqrt(px * px + py * py + pz * pz)
	if (e > 1e-9) bad = 1 } END { exit bad }'
then ok "$N"; else fail "$N" "$(what) $(tr '\n' '|' <out)"; fi
run info --camera right rig.yaml
N="info --camera right: the camera's figures"
if [ "$rc" -eq 0 ] && grep -q '^camera name: right$' out; then ok "$N"; else fail "$N" "$(what)"; fi
run project rig.yaml pts.txt
expect "project of a rig file without --camera: the cameras named" 1 'choose one with --camera NAME'
run project --camera middle rig.yaml pts.txt
expect "project --camera of a camera the rig has not" 1 "no camera 'middle' in the rig (it has left, right)"
run project --camera left "$ROOT/data/sample_truth.yaml" pts.txt
expect "project --camera of a single camera's file" 1 'one camera'

# --- the other layouts ---------------------------------------------------
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE --format opencv -o rig.cv.yaml --camera left \
	$(views left 12 two) --camera right $(views right 12 two)
N="--format opencv: OpenCV's stereo file"
if [ "$rc" -eq 0 ] && grep -q '^M1: !!opencv-matrix' rig.cv.yaml && grep -q '^Q: !!opencv-matrix' rig.cv.yaml
then ok "$N"; else fail "$N" "$(what)"; fi
mkdir ros
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE --format ros -O ros --camera left \
	$(views left 12 two) --camera right $(views right 12 two)
N="--format ros -O DIR: one camera_info per camera"
if [ "$rc" -eq 0 ] && [ -f ros/left.yaml ] && [ -f ros/right.yaml ] && grep -q '^camera_name: right' ros/right.yaml
then ok "$N"; else fail "$N" "$(what)"; fi
# the right camera's P: Tx = -fx B, B the baseline
N="ROS: the right camera's projection has Tx = -fx B"
if awk -v b="$b" '/^projection_matrix:/ { p = 1 } p && /data:/ {
	s = $0; sub(/.*\[/, "", s); sub(/\].*/, "", s); n = split(s, v, ",")
	fx = v[1] + 0; tx = v[4] + 0; d = tx + fx * b; if (d < 0) d = -d
	exit !(n == 12 && d <= 1e-6 * fx * b) }' ros/right.yaml
then ok "$N"; else fail "$N" "$(grep -A3 projection_matrix ros/right.yaml | tr '\n' '|')"; fi
# shellcheck disable=SC2046,SC2086
run calibrate --rig --distortion brown --zero-skew --tangential --image-size 640x480 \
	--format kalibr -o chain.yaml --camera left $(views left 12 three) \
	--camera right $(views right 12 three) --camera top $(views top 12 three)
N="--format kalibr: a camchain of three cameras"
if [ "$rc" -eq 0 ] && grep -q '^cam2:' chain.yaml && grep -q 'T_cn_cnm1' chain.yaml
then ok "$N"; else fail "$N" "$(what)"; fi
run project --camera cam2 chain.yaml pts.txt
N="project --camera cam2: a camchain's third camera (Kalibr names them camN)"
if [ "$rc" -eq 0 ] && [ "$(wc -l <out)" -eq 2 ]; then ok "$N"; else fail "$N" "$(what)"; fi

# --- a lens model per camera ---------------------------------------------
# shellcheck disable=SC2046
run calibrate --rig --zero-skew --image-size 640x480 -o models.yaml \
	--camera left --distortion brown $(views left 12 two) \
	--camera right --distortion fp --radial 3 $(views right 12 two)
N="a lens model per camera: brown and fp with 3 terms"
if [ "$rc" -eq 0 ] && [ "$(grep -c '^    model: brown$' models.yaml)" -eq 1 ] &&
	[ "$(grep -c '^    model: fp$' models.yaml)" -eq 1 ]
then ok "$N"; else fail "$N" "$(what) $(grep 'model:' models.yaml | tr '\n' '|')"; fi
# shellcheck disable=SC2046
run calibrate --rig --distortion fisheye --image-size 640x480 -o x.yaml \
	--camera left --tangential $(views left 12 two) --camera right $(views right 12 two)
expect "a lens option that cannot apply to a camera's model" 2 'tangential needs'

# --- instants some cameras missed ----------------------------------------
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE -v -o miss.yaml --camera left $(views left 12 miss) \
	--camera right $(views right 12 miss)
N="--skip: the right camera missed 6 of 12 instants"
if [ "$rc" -eq 0 ] && grep -q '^  right: .*, 6 views' err; then ok "$N"; else fail "$N" "$(what) $(grep right err)"; fi
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE -o x.yaml --camera left $(views left 6 two) \
	--skip --skip --skip --skip --skip --skip --camera right --skip --skip \
	--skip --skip --skip --skip two/right-07.txt two/right-08.txt \
	two/right-09.txt two/right-10.txt two/right-11.txt two/right-12.txt
expect "no instant both cameras saw: refused, naming them" 1 'camera right saw the target at no instant the reference camera left saw'
[ ! -e x.yaml ] && ok "no file written for a refused rig" || fail "no file written for a refused rig" "x.yaml exists"

# views shifted by one instant: the pairing is doubted
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE -o x.yaml --camera left $(views left 11 two) \
	--camera right $(views right 12 two | sed 1d)
N="views not paired by instant: said so"
if grep -q 'differs from instant to instant (by .* degrees, median): are the views paired by instant' err
then ok "$N"; else fail "$N" "$(what)"; fi

# a "right" camera that is the left one (copies of its files): the baseline
# is 0 within its sigma, the rig is written without a rectification
mkdir same
for f in two/left-*.txt; do cp "$f" "same/$(basename "$f")"; done
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE -o same.yaml --camera left $(views left 12 two) \
	--camera right $(views left 12 same)
N="a baseline within 3 sigma of 0: written, not rectified, said so"
if [ "$rc" -eq 0 ] && grep -q 'not rectified: the baseline of left and right' err && ! grep -q '^rectification:' same.yaml
then ok "$N"; else fail "$N" "$(what)"; fi
run calibrate --rig $BASE -o x.yaml --camera left two/left-01.txt two/left-02.txt \
	--camera right two/right-01.txt two/left-02.txt
expect "one file as the view of two cameras" 2 'two/left-02.txt is a view of two cameras, left and right'
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE -o x.yaml --camera left $(views left 12 two) \
	--camera right $(views right 9 two)
expect "a shorter list: the last instants missed, said so" 0 'camera right has 9 views for 12 instants: the last 3 count as missed'

# a damaged rig file is reported as the rig it is, never read as one camera
sed 's/^- name: right/- name: left/' two.yaml >dup.yaml
run convert --format camcal -o x.yaml dup.yaml
expect "convert of a rig file with a camera name twice: the rig's error" 1 "camera name 'left' repeated"
awk '/^cam1:/ { c = 1 } c && /- \[0, 0, 0, 1\]/ { sub(/1\]/, "2]"); c = 0 } { print }' chain.yaml >chain-bad.yaml
run convert --format camcal -o chain-x.yaml chain-bad.yaml
N="convert of a camchain whose cam1 is broken: refused, not read as cam0"
if [ "$rc" -eq 1 ] && grep -q "T_cn_cnm1" err && [ ! -e chain-x.yaml ]; then ok "$N"; else fail "$N" "$(what)"; fi
run project chain.yaml pts.txt
expect "a camchain of three cameras where one is expected: --camera asked for" 1 'a rig of 3 cameras (cam0, cam1, cam2): choose one with --camera NAME'

# one view's corners listed from the other end of the board: the instant named
mkdir flip
cp two/*.txt flip/
paste -d ' ' "$(pwd)/flip/right-04.txt" /dev/null | cut -d ' ' -f 1-3 >flip/xyz
cut -d ' ' -f 4,5 flip/right-04.txt | awk '{ l[NR] = $0 } END { for (i = NR; i > 0; i--) print l[i] }' >flip/px
paste -d ' ' flip/xyz flip/px >flip/right-04.txt
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE -o x.yaml --camera left $(views left 12 flip) --camera right $(views right 12 flip)
expect "a view turned by 180 degrees: camera and instant named" 1 'camera right: at instant 4 its pose relative to camera left differs from the other instants. by 180 degrees'
: >empty.txt
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE -o x.yaml --camera left $(views left 12 two) --camera right empty.txt $(views right 12 two | sed 1d)
expect "an empty view file: refused, naming it" 1 'empty.txt: no points (an instant the camera did not see is --skip)'
# shellcheck disable=SC2046
run calibrate --rig --distortion brown --zero-skew -o sizes.yaml --camera left --image-size 640x480 \
	$(views left 12 two) --camera right --image-size 800x600 $(views right 12 two)
N="--image-size after --camera: that camera's own"
if [ "$rc" -eq 0 ] && grep -q '^  image_size: \[640, 480\]' sizes.yaml && grep -q '^  image_size: \[800, 600\]' sizes.yaml
then ok "$N"; else fail "$N" "$(what) $(grep image_size sizes.yaml | tr '\n' '|')"; fi
run calibrate --rig --camera .. two/left-01.txt --camera right two/right-01.txt
expect "a camera called '..' (its ROS file would be hidden)" 2 'invalid argument for --camera'
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE --format kalibr -v -o k.yaml --camera left $(views left 12 two) --camera right $(views right 12 two)
expect "a camchain in millimetres: Kalibr's metres said" 0 "Kalibr's T_cn_cnm1 expects metres"
N="-v: the warnings counted"
nw=$(grep -c '^camcal: warning:' err)
if [ "$nw" -ge 1 ] && grep -q "^  warnings: $nw, above\$" err; then ok "$N"; else fail "$N" "$nw: $(grep warnings err)"; fi
run convert --format kalibr -o conv-k.yaml two.yaml
expect "convert of a millimetre rig to Kalibr: the metres said" 0 "Kalibr's T_cn_cnm1 expects metres"

# two views swapped in one camera's list: refused, not a wrong rig
mkdir swap
cp two/*.txt swap/
mv swap/left-03.txt swap/t && mv swap/left-05.txt swap/left-03.txt && mv swap/t swap/left-05.txt
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE -o swap.yaml --camera left $(views left 12 swap) --camera right $(views right 12 swap)
N="views swapped between instants: refused, the camera named, nothing written"
if [ "$rc" -eq 1 ] && grep -q 'camera left: the rig fits its views with an RMS of' err && [ ! -e swap.yaml ]
then ok "$N"; else fail "$N" "$(what)"; fi
# -O DIR's camera file that is an input
mkdir rosin
cp two/right-01.txt rosin/right.yaml
# shellcheck disable=SC2046,SC2086
run calibrate --rig $BASE --format ros -O rosin --camera left $(views left 12 two) --camera right rosin/right.yaml $(views right 12 two | sed 1d)
N="-O DIR whose NAME.yaml is an input: refused, the input kept"
if [ "$rc" -eq 2 ] && cmp -s rosin/right.yaml two/right-01.txt; then ok "$N"; else fail "$N" "$(what)"; fi
# the reference extracted as a camera file reads back
run convert --format camcal --camera left -o left-one.yaml two.yaml
N="convert --camera of the reference: a camera file camcal reads"
if [ "$rc" -eq 0 ] && "$CAMCAL" info left-one.yaml >/dev/null 2>&1 && echo '0 0 500' | "$CAMCAL" project --sigma left-one.yaml >/dev/null 2>&1
then ok "$N"; else fail "$N" "$(what)"; fi
run info --sigma-map --camera right two.yaml
expect "info --sigma-map --camera without --depth: asked for" 2 'needs --depth'

# a camera file or a rig file from a FIFO: read once (it cannot be opened
# and read again), tried as a rig and then as a camera
mkfifo cam.fifo
cat "$ROOT/data/sample_truth.yaml" >cam.fifo &
run project cam.fifo pts.txt
wait
N="project of a camera file from a FIFO"
if [ "$rc" -eq 0 ] && [ "$(wc -l <out)" -eq 2 ]; then ok "$N"; else fail "$N" "$(what)"; fi
cat two.yaml >cam.fifo &
run project cam.fifo pts.txt
wait
expect "project of a rig file from a FIFO: its cameras named" 1 'a rig of 2 cameras (left, right)'

# --- usage errors ---------------------------------------------------------
run calibrate --camera left two/left-01.txt
expect "--camera without --rig" 2 'it needs --rig'
run calibrate --rig --camera left two/left-01.txt two/left-02.txt
expect "--rig with one camera" 2 'two cameras or more'
run calibrate --rig two/left-01.txt --camera left two/left-02.txt --camera right two/right-01.txt
expect "a FILE before any --camera" 2 'follows the --camera NAME'
run calibrate --rig --reject 3 --camera left two/left-01.txt --camera right two/right-01.txt
expect "--rig --reject" 2 'a rig is refined without outlier rejection'
run calibrate --rig --alpha 0 --camera left two/left-01.txt --camera right two/right-01.txt
expect "--alpha without the image size" 2 'rectification is of two cameras'
run calibrate --rig --alpha 2 --image-size 640x480 --camera left two/left-01.txt --camera right two/right-01.txt
expect "--alpha 2" 2 'invalid argument for --alpha'
run calibrate --rig --camera left two/left-01.txt --camera left two/right-01.txt
expect "two cameras with one name" 2 'each camera once'
run calibrate --rig --camera a/b two/left-01.txt --camera right two/right-01.txt
expect "a camera name with a slash" 2 'invalid argument for --camera'
run calibrate --rig --camera '' two/left-01.txt --camera right two/right-01.txt
expect "an empty camera name" 2 'invalid argument for --camera'
run calibrate --rig $BASE --format ros -o x.yaml --camera left two/left-01.txt --camera right two/right-01.txt
expect "--format ros with -o" 2 'one file per camera: -O DIR'
run calibrate --rig $BASE --format opencv -o x.yaml --camera a two/left-01.txt --camera b two/right-01.txt --camera c two/left-02.txt
expect "--format opencv with three cameras" 2 'two cameras'
run calibrate --rig --camera left --skip --camera right two/right-01.txt
expect "a camera with no view" 2 'no view'
run calibrate --rig -o two/left-01.txt --camera left two/left-01.txt --camera right two/right-01.txt
expect "-o an input of the rig" 2 'is the input two/left-01.txt'
printf '1 2 3 4\n' >bad.txt
# shellcheck disable=SC2046
run calibrate --rig -o x.yaml --camera left $(views left 12 two) --camera right bad.txt
expect "a malformed view: the file and line named" 1 'bad.txt:1: too few columns'

# --- OpenCV ---------------------------------------------------------------
py=
for p in python3 /usr/bin/python3; do
	command -v "$p" >/dev/null 2>&1 || continue
	if "$p" -c 'import cv2, numpy' >/dev/null 2>&1; then py=$p; break; fi
done
if [ -z "$py" ]; then
	echo "skipped: python3 with cv2 (the comparison with cv2.stereoCalibrate)"
else
	mkdir cv
	"$py" "$ROOT/tests/rig_opencv.py" "$CAMCAL" "$T/cv" >cv.out 2>&1
	while IFS= read -r line; do
		case $line in
			"ok - "*) ok "opencv: ${line#ok - }" ;;
			"FAIL - "*) fail "opencv: ${line#FAIL - }" "" ;;
			*) echo "$line" ;;
		esac
	done <cv.out
	grep -q '^ok - \|^FAIL - ' cv.out || fail "rig_opencv.py" "$(tail -n 3 cv.out | tr '\n' '|')"
fi

echo "$PASS passed, $FAILN failed"
[ "$FAILN" -eq 0 ]

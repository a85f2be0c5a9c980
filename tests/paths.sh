#!/bin/sh
# tests/paths.sh - outputs against inputs, streams and descriptors: the
# spellings of one file that a second adversarial round found camcal did
# not recognise (the letter and number in brackets is that round's item).
#
#   sh tests/paths.sh ./camcal
#   CAMCAL_WRAP="valgrind -q --error-exitcode=99" sh tests/paths.sh ./camcal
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

T=$(mktemp -d "${TMPDIR:-/tmp}/camcal-paths.XXXXXX") || exit 1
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
what() { echo "exit $rc, stderr '$(head -n 1 err | cut -c 1-160)'"; }
temps() { find "$T" -name '.*.??????' -o -name '.camcal.??????' | head -n 1; }
W() { $CAMCAL_WRAP "$CAMCAL" "$@"; }

$CAMCAL calibrate "$SAMPLE" >ref.yaml 2>/dev/null || { echo "FAIL - setup"; exit 1; }
printf '2 0 0 0\n0 2 0 0\n0 0 2 10\n' >M0.txt

# [P1] an output that is the input read on standard input
cp "$SAMPLE" in.txt
W calibrate -o in.txt <in.txt >out 2>err
rc=$?
check "[P1] -o FILE < FILE: refused, the input kept" \
    "$([ $rc -eq 2 ] && cmp -s in.txt "$SAMPLE" && grep -q 'is the input <stdin>' err; echo $?)" "$(what)"
W calibrate -o in.txt - <in.txt >out 2>err
rc=$?
check "[P1] -o FILE - < FILE: refused" "$([ $rc -eq 2 ] && cmp -s in.txt "$SAMPLE"; echo $?)" "$(what)"
W calibrate -o /dev/stdin <in.txt >out 2>err
rc=$?
check "[P1] -o /dev/stdin < FILE: refused" "$([ $rc -eq 2 ] && cmp -s in.txt "$SAMPLE"; echo $?)" "$(what)"
W calibrate --residuals in.txt <in.txt >out 2>err
rc=$?
check "[P1] --residuals FILE < FILE: refused" "$([ $rc -eq 2 ] && cmp -s in.txt "$SAMPLE"; echo $?)" "$(what)"
W calibrate -o /dev/fd/3 - <in.txt 3<>in.txt >out 2>err
rc=$?
check "[P1] -o /dev/fd/3 with 3 the input: refused, not half-overwritten" \
    "$([ $rc -eq 2 ] && cmp -s in.txt "$SAMPLE"; echo $?)" "$(what)"
cp M0.txt M.txt
W decompose -o M.txt <M.txt >out 2>err
rc=$?
check "[P1] decompose -o FILE < FILE: refused" "$([ $rc -eq 2 ] && cmp -s M.txt M0.txt; echo $?)" "$(what)"
W calibrate "$SAMPLE" <in.txt >out 2>err
rc=$?
check "[P1] a named input with standard input redirected: fine" "$([ $rc -eq 0 ] && cmp -s out ref.yaml; echo $?)" "$(what)"

# [P10] decompose and convert: an output that is the input
W decompose -o M.txt M.txt >out 2>err
rc=$?
check "[P10] decompose -o M M: refused, the matrix kept" "$([ $rc -eq 2 ] && cmp -s M.txt M0.txt; echo $?)" "$(what)"
cp ref.yaml cam.yaml
W convert --format opencv -o cam.yaml cam.yaml >out 2>err
rc=$?
check "[P10] convert -o C C: refused, the camera kept" "$([ $rc -eq 2 ] && cmp -s cam.yaml ref.yaml; echo $?)" "$(what)"
ln -s cam.yaml link.yaml
W convert --format ros -o link.yaml cam.yaml >out 2>err
rc=$?
check "[P10] convert -o LINK-TO-C C: refused" "$([ $rc -eq 2 ] && cmp -s cam.yaml ref.yaml; echo $?)" "$(what)"
W convert --format opencv cam.yaml >cam.yaml 2>err
rc=$?
check "[P10] convert C > C (emptied by the shell): refused" "$([ $rc -eq 2 ]; echo $?)" "$(what)"
cp ref.yaml cam.yaml

# [P2] a failed write to standard output leaves the other outputs as they were
if [ -w /dev/full ]; then
	echo OLD >r.txt
	echo OLD >p.svg
	W calibrate --residuals r.txt --plot p.svg "$SAMPLE" >/dev/full 2>err
	rc=$?
	check "[P2] stdout on /dev/full: exit 1, --residuals and --plot kept" \
	    "$([ $rc -eq 1 ] && [ "$(cat r.txt)" = OLD ] && [ "$(cat p.svg)" = OLD ] && [ -z "$(temps)" ]; echo $?)" "$(what)"
else
	ok "[P2] skipped: no /dev/full"
fi
echo OLD >r.txt
W calibrate --residuals r.txt "$SAMPLE" >&- 2>err
rc=$?
check "[P2] stdout closed: exit 1, --residuals kept" \
    "$([ $rc -eq 1 ] && [ "$(cat r.txt)" = OLD ] && grep -q 'write error' err; echo $?)" "$(what)"
W calibrate --residuals r.txt -o /dev/fd/7 "$SAMPLE" >out 2>err
rc=$?
check "[P2] -o /dev/fd/7, not open: usage error before the work" \
    "$([ $rc -eq 2 ] && [ "$(cat r.txt)" = OLD ] && grep -q 'not a descriptor open for writing' err; echo $?)" "$(what)"

# [A4] /dev/stdin as an output is descriptor 0, like /dev/fd/0; a
# descriptor open only for reading is refused before the work
cat "$SAMPLE" | W calibrate -o /dev/stdin >out 2>err
rc=$?
check "[A4] -o /dev/stdin with the points on stdin: refused" \
    "$([ $rc -eq 2 ]; echo $?)" "$(what)"
echo hello >other.txt
W calibrate -o /dev/stdin "$SAMPLE" <other.txt >out 2>err
rc=$?
check "[A4] -o /dev/stdin, stdin a file read-only: refused, the file kept" \
    "$([ $rc -eq 2 ] && [ "$(cat other.txt)" = hello ]; echo $?)" "$(what)"
W calibrate -o /dev/fd/8 "$SAMPLE" 8<other.txt >out 2>err
rc=$?
check "[A4] -o /dev/fd/8 open for reading: usage error before the work" \
    "$([ $rc -eq 2 ] && grep -q 'open for writing' err; echo $?)" "$(what)"
W calibrate -o /dev/fd/8 "$SAMPLE" 8>fd8.yaml >out 2>err
rc=$?
check "[A4] -o /dev/fd/8 open for writing: the camera written through it" \
    "$([ $rc -eq 0 ] && cmp -s fd8.yaml ref.yaml; echo $?)" "$(what)"

# [A6] the camera and the pixels both standard input, by any name
W calibrate -o c6.yaml "$SAMPLE" >out 2>err
for cmd in project unproject; do
	cat c6.yaml | W $cmd /dev/stdin >out 2>err
	rc=$?
	check "[A6] $cmd /dev/stdin with the pixels on stdin too: usage error" \
	    "$([ $rc -eq 2 ]; echo $?)" "$(what)"
done

# [S11] info --sigma-map --plot and diff --plot: a failed stdout keeps the plot
if [ -w /dev/full ]; then
	echo OLD >m.svg
	W info --sigma-map --image-size 768x576 --plot m.svg ref.yaml >/dev/full 2>err
	rc=$?
	check "[S11] info --sigma-map --plot with stdout on /dev/full: the plot kept" \
	    "$([ $rc -eq 1 ] && [ "$(cat m.svg)" = OLD ]; echo $?)" "$(what)"
	W diff --image-size 768x576 --plot m.svg ref.yaml ref.yaml >/dev/full 2>err
	rc=$?
	check "[S11] diff --plot with stdout on /dev/full: the plot kept" \
	    "$([ $rc -eq 1 ] && [ "$(cat m.svg)" = OLD ]; echo $?)" "$(what)"
else
	ok "[S11] skipped: no /dev/full"
fi

# [A13] the filters and board under a file-size limit: a write error, exit 1
yes '1 2 3' | head -2000 >p3.txt
(ulimit -f 1; W project ref.yaml p3.txt >fx1.txt 2>err)
rc=$?
check "[A13] project under ulimit -f: exit 1, a write error" "$([ $rc -eq 1 ]; echo $?)" "$(what)"
(ulimit -f 1; W board 100x100 --square 1 >fx2.txt 2>err)
rc=$?
check "[A13] board under ulimit -f: exit 1" "$([ $rc -eq 1 ]; echo $?)" "$(what)"

# [A16] a filter whose standard output is its input file
yes '400 300' | head -20000 >px.txt
timeout 10 "$CAMCAL" unproject ref.yaml px.txt >>px.txt 2>err
rc=$?
check "[A16] unproject ... px.txt >> px.txt: refused, not an endless loop" \
    "$([ $rc -eq 2 ] && [ "$(wc -l <px.txt)" -eq 20000 ]; echo $?)" "$(what)"
yes '0 0 0' | head -20000 >p0.txt
timeout 10 "$CAMCAL" project ref.yaml <p0.txt >>p0.txt 2>err
rc=$?
check "[A16] project ref.yaml < p0.txt >> p0.txt: refused" "$([ $rc -eq 2 ]; echo $?)" "$(what)"

# [P5] an over-long name is refused up front, not after the work
long=$(awk 'BEGIN { while (length(s) < 256) s = s "c"; print s }')
W calibrate -o "$long" "$SAMPLE" >out 2>err
rc=$?
check "[P5] a 256-byte file name: usage error, not a write error" \
    "$([ $rc -eq 2 ] && grep -qi 'too long' err && ! grep -q 'write error' err; echo $?)" "$(what)"

# [P15] two outputs that are one file, however spelled
W calibrate -o /dev/stdout --residuals - "$SAMPLE" >a 2>err
rc=$?
check "[P15] -o /dev/stdout --residuals -: refused" "$([ $rc -eq 2 ] && [ ! -s a ]; echo $?)" "$(what)"
W calibrate --residuals b "$SAMPLE" >b 2>err
rc=$?
check "[P15] --residuals F with the camera on stdout > F: refused" "$([ $rc -eq 2 ]; echo $?)" "$(what)"
W calibrate -o c.yaml --residuals /dev/stdout "$SAMPLE" >out 2>err
rc=$?
check "[P15] -o FILE --residuals /dev/stdout: fine" \
    "$([ $rc -eq 0 ] && cmp -s c.yaml ref.yaml && [ -s out ]; echo $?)" "$(what)"

# [P16] standard input read twice
awk '!/^#/ && $1 == 0' "$SAMPLE" >vx.txt
W calibrate --joint - - <vx.txt >out 2>err
rc=$?
check "[P16] --joint - -: usage error" "$([ $rc -eq 2 ] && grep -q 'read once' err; echo $?)" "$(what)"
mkfifo ff
timeout 10 "$CAMCAL" calibrate --joint ff ./ff >out 2>err </dev/null
rc=$?
check "[P16] one FIFO under two names: usage error, no hang" "$([ $rc -eq 2 ]; echo $?)" "$(what)"

# [P20] an output that is the input FIFO: refused, not a hang
timeout 10 "$CAMCAL" calibrate -o ff ff >out 2>err </dev/null
rc=$?
check "[P20] -o FIFO FIFO: refused at once" "$([ $rc -eq 2 ]; echo $?)" "$(what)"

# [P17] -O: two outputs that are one file through a link in the directory
mkdir d
cp "$SAMPLE" a.txt
awk 'NR % 2 == 0 || /^#/' "$SAMPLE" >b.txt
ln -s b.yaml d/a.yaml
W calibrate -O d a.txt b.txt >out 2>err
rc=$?
check "[P17] -O with DIR/a.yaml a link to DIR/b.yaml: refused" \
    "$([ $rc -eq 2 ] && [ ! -e d/b.yaml ]; echo $?)" "$(what)"

# [P32] the same, among many inputs (the check sorts rather than compares
# every pair): DIR/f150.yaml a link to input 30, then to DIR/f3.yaml
mkdir d4 big
i=0
while [ $i -lt 200 ]; do
	cp a.txt big/f$i.txt
	i=$((i + 1))
done
ln -s ../big/f30.txt d4/f150.yaml
W calibrate -O d4 big/f*.txt >out 2>err
rc=$?
check "[P32] -O, 200 inputs, DIR/f150.yaml a link to input 30: refused" \
    "$([ $rc -eq 2 ] && grep -q 'is the input big/f30.txt' err && cmp -s a.txt big/f30.txt && [ ! -e d4/f0.yaml ]; echo $?)" "$(what)"
rm d4/f150.yaml
ln -s f3.yaml d4/f199.yaml
W calibrate -O d4 big/f*.txt >out 2>err
rc=$?
check "[P32] -O, 200 inputs, DIR/f199.yaml a link to DIR/f3.yaml: refused" \
    "$([ $rc -eq 2 ] && grep -q 'name the same file' err && [ ! -e d4/f3.yaml ]; echo $?)" "$(what)"

# [P12] closed standard error: messages never go into the camera file
# (run directly: valgrind cannot start without its standard error)
cat "$SAMPLE" "$SAMPLE" >dup.txt
"$CAMCAL" calibrate -o e.yaml -v dup.txt 2>&- >out
rc=$?
check "[P12] stderr closed, -v and a warning: the camera file is YAML only" \
    "$([ $rc -eq 0 ] && ! grep -q 'warning\|points, nonlinear fit' e.yaml && W info e.yaml >/dev/null 2>&1; echo $?)" "exit $rc, $(head -n 1 e.yaml)"
mkdir d2
"$CAMCAL" calibrate -O d2 -v "$SAMPLE" 2>&- >out
check "[P12] stderr closed, -O -v: the camera file is YAML only" \
    "$(! grep -q 'nonlinear fit' d2/sample.yaml && W info d2/sample.yaml >/dev/null 2>&1; echo $?)" "$(head -n 1 d2/sample.yaml)"

# [P3] file names are escaped on stderr: one message, one line
nl=$(printf 'a\nb\033[31m')
W calibrate "$nl.txt" >out 2>err
rc=$?
check "[P3] a missing file with a newline and ESC in its name: one escaped line" \
    "$([ $rc -eq 1 ] && [ "$(wc -l <err)" -eq 1 ] && grep -q 'a\\nb\\x1B\[31m.txt' err; echo $?)" "$(what)"

# [P4] a file-size limit fails the write; other fatal signals clean up
(ulimit -f 2; W calibrate -o big.yaml --residuals big.res "$SAMPLE") >out 2>err
rc=$?
check "[P4] ulimit -f: a write error, exit 1, no temporary left" \
    "$([ $rc -eq 1 ] && [ -z "$(temps)" ] && [ ! -e big.yaml ] && [ ! -e big.res ]; echo $?)" "exit $rc, left '$(temps)'"
awk 'BEGIN { srand(7); for (i = 0; i < 1000000; i++)
	printf "%.4f %.4f %.4f %.3f %.3f\n", rand(), rand(), rand() + 5, rand() * 640, rand() * 480 }' >big.txt
for sig in USR1 ALRM; do
	rm -f s.yaml s.res
	env --default-signal="$sig" "$CAMCAL" calibrate --linear -o s.yaml \
	    --residuals s.res big.txt >/dev/null 2>&1 &
	pid=$!
	sleep 0.3
	kill -"$sig" "$pid" 2>/dev/null
	wait "$pid"
	rc=$?
	check "[P4] SIG$sig: no temporary left" \
	    "$([ -z "$(temps)" ] && [ ! -e s.yaml ]; echo $?)" "exit $rc, left '$(temps)'"
done

# [P8] modes: set-id bits kept; a write-protected file is not replaced
if [ "$(id -u)" -eq 0 ]; then
	touch su.yaml
	chmod 4755 su.yaml
	W calibrate -o su.yaml "$SAMPLE" >out 2>err
	check "[P8] a 4755 file stays 4755 (root)" "$([ "$(stat -c %a su.yaml)" = 4755 ]; echo $?)" "mode $(stat -c %a su.yaml)"
else
	ok "[P8] skipped: set-id bits need root"
fi
nobody=""
if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null 2>&1; then
	nobody="setpriv --reuid=65534 --regid=65534 --clear-groups"
fi
mkdir -p ro
cp "$SAMPLE" ro/s.txt
touch ro/ro.yaml
chmod 444 ro/ro.yaml
chmod 777 ro
chmod 755 "$T" # the other user must reach ro/
# ... and run camcal where it is (not under a private home directory)
if [ -n "$nobody" ] && ! (cd ro && $nobody "$CAMCAL" --version) >/dev/null 2>&1; then
	nobody=""
	ok "[P8] skipped: the other user cannot run $CAMCAL here"
elif [ -n "$nobody" ] || [ "$(id -u)" -ne 0 ]; then
	$nobody "$CAMCAL" calibrate -o ro/ro.yaml ro/s.txt >out 2>err
	rc=$?
	check "[P8] a write-protected (0444) file is not replaced" \
	    "$([ $rc -ne 0 ] && [ ! -s ro/ro.yaml ] && grep -q 'ermission denied' err; echo $?)" "$(what)"
else
	ok "[P8] skipped: no unprivileged user to test with"
fi

# [P31] names a YAML 1.1 reader would take for null, a boolean or a number
for name in yes Off null '~' 007 0x1F 12:30 .inf '<<' =; do
	W calibrate --format ros --image-size 768x576 --camera-name "$name" \
	    -o n.yaml "$SAMPLE" >out 2>err
	W convert --format ros n.yaml >out 2>err
	check "[P31] --camera-name '$name': written quoted, read back the same" \
	    "$(grep -qx "camera_name: \"$name\"" n.yaml && cmp -s out n.yaml; echo $?)" "$(grep camera_name n.yaml)"
done

# [P28] the hint for a ROS file without an image size names an option
# that convert has
W calibrate --distortion brown --zero-skew -o ns.yaml "$SAMPLE" >out 2>err
W convert --format ros ns.yaml >out 2>err
rc=$?
hint=$(grep -o 'use --image-size' err)
W convert --format ros --image-size 768x576 ns.yaml >out 2>err
rc2=$?
W convert --format ros --image-size 640x480 out >out2 2>err
rc3=$?
check "[P28] convert --format ros: the hint's --image-size works; a different size is refused" \
    "$([ $rc -eq 1 ] && [ -n "$hint" ] && [ $rc2 -eq 0 ] && grep -q '^image_width: 768' out && [ $rc3 -eq 1 ]; echo $?)" "exit $rc $rc2 $rc3"

# [P24] a batch's progress line on a terminal is cleared before a message
if command -v script >/dev/null 2>&1; then
	mkdir -p d3
	printf '1 2 3\n' >bad.txt
	script -qc "\"$CAMCAL\" calibrate -O d3 \"$SAMPLE\" bad.txt >/dev/null" /dev/null >tty.out 2>&1
	check "[P24] batch on a terminal: a message starts its own line" \
	    "$(grep -q 'bad.txt:1:' tty.out && ! sed 's/\x1b\[K//g' tty.out | grep -q 'txtcamcal:'; echo $?)" "$(od -c tty.out | head -3)"
else
	ok "[P24] skipped: no script(1)"
fi

# [P27] project and unproject answer a line from a pipe as it comes
for cmd in project unproject; do
	rm -f pin
	mkfifo pin
	{ if [ $cmd = project ]; then printf '0 0 0\n'; else printf '300 200\n'; fi
	  sleep 6; } >pin &
	wpid=$!
	line=$(timeout 4 "$CAMCAL" $cmd ref.yaml pin | timeout 4 head -n 1)
	kill $wpid 2>/dev/null
	wait $wpid 2>/dev/null
	check "[P27] $cmd from a pipe: the answer before the writer is done" \
	    "$([ -n "$line" ]; echo $?)" "got '$line'"
done

# [A14] another user's file in a sticky directory cannot be renamed over:
# refused before the work, not a write error after it
if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null 2>&1 &&
   (cd ro && setpriv --reuid=65534 --regid=65534 --clear-groups "$CAMCAL" --version) >/dev/null 2>&1; then
	mkdir st
	chmod 1777 st
	echo old >st/shared.yaml
	chmod 666 st/shared.yaml
	{ sleep 3; cat "$SAMPLE"; } | setpriv --reuid=65534 --regid=65534 --clear-groups \
	    "$CAMCAL" calibrate -o st/shared.yaml >out 2>err &
	pid=$!
	sleep 1
	early=$(kill -0 $pid 2>/dev/null && echo running || echo done)
	wait $pid
	rc=$?
	check "[A14] another user's file in a sticky directory: refused at once" \
	    "$([ $rc -eq 1 ] && [ $early = done ] && grep -q sticky err && [ "$(cat st/shared.yaml)" = old ]; echo $?)" "$(what), $early"
else
	ok "[A14] skipped: needs root, setpriv and a reachable binary"
fi

echo "$PASS passed, $FAILN failed"
[ "$FAILN" -eq 0 ]

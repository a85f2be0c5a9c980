#!/bin/sh
# tests/hostile.sh - table-driven tests of hostile inputs to the camcal CLI.
#
#   sh tests/hostile.sh ./camcal
#   CAMCAL_WRAP="valgrind -q --error-exitcode=99" sh tests/hostile.sh ./camcal
#
# Written from the man pages, README.md and the usage text.  Each row of the
# table at the bottom names a case, the generator that makes its input
# (awk, printf, fixed byte patterns; awk's srand(N) with a fixed N where a
# pseudo-random pattern is wanted: nothing here is really random), the
# expected exit status, key words that must appear in stderr, how the
# output is directed, and the camcal command.  For every case the runner
# checks:
#   - it finishes (timeout) and within the time limit; the wall time is
#     printed on the case's line;
#   - no crash (signal) and, under valgrind, no memory error (status 99);
#   - the exit status;
#   - the key words in stderr (case-insensitive; "a/b" = a or b, "~" = a
#     space; on success "-" means stderr must be empty);
#   - on failure: a "camcal: " message on stderr, nothing on stdout, no
#     -o target created, an existing target left byte-identical;
#   - on success: the output exists (stdout, or the -o file with stdout
#     empty);
#   - no temporary file (.NAME.XXXXXX) left behind anywhere in the test
#     tree (nor beside a device target).
# Every line is "ok - NAME [T s]", "FAIL - NAME [T s]: DETAIL" or
# "ok - NAME # SKIP REASON"; the last line is "N passed, N failed".
#
# Limits: timeout 10 s and 5 s per case by default.  Under a CAMCAL_WRAP
# (valgrind is 20-50 times slower) they default to 300 s and 120 s; set
# HOSTILE_TIMEOUT / HOSTILE_LIMIT (seconds) to change either.
# HOSTILE_VERBOSE=1 prints each case's exit status and first stderr line.

CAMCAL=${1:-./camcal}
case $CAMCAL in
	/*) ;;
	*) CAMCAL=$(pwd)/$CAMCAL ;;
esac
CAMCAL_WRAP=${CAMCAL_WRAP-}

ROOT=$(cd "$(dirname "$0")/.." && pwd)
SAMPLE=$ROOT/data/sample.txt

if [ ! -x "$CAMCAL" ]; then
	echo "FAIL - setup: $CAMCAL is not an executable"
	echo "0 passed, 1 failed"
	exit 1
fi
if [ ! -r "$SAMPLE" ]; then
	echo "FAIL - setup: $SAMPLE is not readable"
	echo "0 passed, 1 failed"
	exit 1
fi

if [ -n "$CAMCAL_WRAP" ]; then
	TIMEOUT=${HOSTILE_TIMEOUT:-300}
	LIMIT=${HOSTILE_LIMIT:-120}
else
	TIMEOUT=${HOSTILE_TIMEOUT:-10}
	LIMIT=${HOSTILE_LIMIT:-5}
fi
TMO=
if command -v timeout >/dev/null 2>&1; then
	TMO="timeout $TIMEOUT"
else
	echo "# no timeout(1): cases run without a time-out (the time limit is still checked)"
fi
echo "# time-out ${TIMEOUT} s, limit ${LIMIT} s per case${CAMCAL_WRAP:+ (under CAMCAL_WRAP=$CAMCAL_WRAP)}"

T=$(mktemp -d "${TMPDIR:-/tmp}/camcal-hostile.XXXXXX") || exit 1
cleanup() { chmod -R u+rwx "$T" 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
trap 'cleanup; exit 1' HUP INT TERM
D=$T/d		# inputs, made by the generators
W=$T/w		# per-case outputs
mkdir "$D" "$W" || exit 1
cd "$W" || exit 1	# camcal runs here: a stray temporary file lands in $T

PASS=0
FAILN=0
SKIPN=0
IS_ROOT=no
[ "$(id -u)" = 0 ] && IS_ROOT=yes

# Milliseconds since the epoch (GNU date's %N; whole seconds otherwise).
now_ms() {
	_n=$(date +%s%N 2>/dev/null)
	case $_n in
	*N* | '') echo $(($(date +%s) * 1000)) ;;
	*) echo $((_n / 1000000)) ;;
	esac
}
secs() { awk -v m="$1" 'BEGIN { printf "%.2f", m / 1000 }'; }

firstline() { head -n 1 "$1" | cut -c 1-200; }

# ---------------------------------------------------------------------------
# Shared data.

setup_fail() {
	echo "FAIL - setup: $1"
	echo "0 passed, 1 failed"
	exit 1
}

grep -v '^#' "$SAMPLE" | grep -v '^[[:space:]]*$' >"$D/pts.txt"
NPTS=$(wc -l <"$D/pts.txt" | tr -d ' ')
awk '{ print $1, $2, $3 }' "$D/pts.txt" >"$D/p3.txt"

# The good rig's camera file, and the plain run's stdout for comparisons.
$CAMCAL_WRAP "$CAMCAL" calibrate "$SAMPLE" -o "$D/cam.yaml" </dev/null >/dev/null 2>"$T/setup.err" ||
	setup_fail "calibrate data/sample.txt -o cam.yaml: $(firstline "$T/setup.err")"
$CAMCAL_WRAP "$CAMCAL" calibrate "$SAMPLE" </dev/null >"$D/ref.yaml" 2>"$T/setup.err" ||
	setup_fail "calibrate data/sample.txt: $(firstline "$T/setup.err")"
grep -q '^camcal: 1' "$D/cam.yaml" || setup_fail "cam.yaml is not a camcal file"
# The camera centre, "X Y Z".
CENTRE=$(sed -n 's/^camera_center: *\[\(.*\)\]/\1/p' "$D/cam.yaml" | tr -d ,)
[ -n "$CENTRE" ] || setup_fail "no camera_center in cam.yaml"

# A private full device (c 1 7) for -o: never aim -o at the system's
# /dev/full when /dev is writable; fall back to it only when it is a
# character device (the case then checks that it still is one).
FULLDEV=
if mknod "$T/fulldev" c 1 7 2>/dev/null && [ -c "$T/fulldev" ] &&
   ! (echo x >"$T/fulldev") 2>/dev/null; then
	FULLDEV=$T/fulldev
elif [ -c /dev/full ]; then
	FULLDEV=/dev/full
fi
FULLBASE=${FULLDEV##*/}

# ---------------------------------------------------------------------------
# Generators.  Each writes its input into $D; one that returns non-zero
# skips the case, with the reason in SKIPWHY.  POST may name a function
# run after the standard checks (it sets PFAIL to a message on failure).

# sample with line 20 (a data line) replaced by TEXT, into $D/NAME
bad20() { awk -v s="$2" 'NR == 20 { print s; next } { print }' "$SAMPLE" >"$D/$1"; }
# N copies of the character C
longstr() { awk -v n="$1" -v c="$2" 'BEGIN { s = c; while (length(s) < n) s = s s; printf "%s", substr(s, 1, n) }'; }
# printf escapes of N bytes from awk's srand(SEED); bytes in [LO, HI]
bytes() {
	awk -v s="$1" -v n="$2" -v lo="${3:-0}" -v hi="${4:-255}" 'BEGIN {
		srand(s)
		for (i = 0; i < n; i++) printf "\\%03o", lo + int(rand() * (hi - lo + 1))
	}'
}
# the sample's points with every K-th (K=1: all) reflected through the
# camera centre: same pixel, on the far side of the camera
behind() {
	awk -v c="$CENTRE" -v k="$1" 'BEGIN { split(c, C, " ") }
	NR % k == 0 { printf "%.9f %.9f %.9f %s %s\n", 2 * C[1] - $1, 2 * C[2] - $2, 2 * C[3] - $3, $4, $5; next }
	{ print }' "$D/pts.txt"
}
# cam.yaml with the line starting "KEY:" (and its block lines) replaced by
# TEXT (passed through a file: it may be far longer than an argument can be)
camrep() {
	printf '%s\n' "$2" >"$T/camrep.txt"
	awk -v k="$1" -v f="$T/camrep.txt" '
	skip && /^[- ]/ { next }
	{ skip = 0 }
	index($0, k ":") == 1 { while ((getline l < f) > 0) if (l != "") print l; close(f); skip = 1; next }
	{ print }' "$D/cam.yaml"
}
# a generated camera file must differ from cam.yaml (a pattern that no
# longer matches would make a case test nothing)
changed() { ! cmp -s "$D/$1" "$D/cam.yaml"; }
# the "billion laughs": 9 levels of 9 aliases each
laughs() {
	awk 'BEGIN {
		print "l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"
		for (i = 1; i <= 9; i++) {
			s = "l" i ": &l" i " ["
			for (j = 0; j < 9; j++) s = s (j ? ", " : "") "*l" (i - 1)
			print s "]"
		}
	}'
}

g_empty() { : >"$D/z0.txt"; }
g_comments() { printf '# X Y Z x y\n#\n   # indented comment\n\n\t\n' >"$D/z1.txt"; }
g_header_only() { printf 'X,Y,Z,x,y\n' >"$D/z1h.txt"; }
g_five() { head -n 5 "$D/pts.txt" >"$D/z2.txt"; }
g_ident() { [ -s "$D/z3.txt" ] || awk 'BEGIN { for (i = 0; i < 1000000; i++) print "1 2 3 4 5" }' >"$D/z3.txt"; }
g_twopts() { awk 'BEGIN { for (i = 0; i < 1000000; i++) print (i % 2 ? "1 2 3 4 5" : "7 -2 30 40 -5") }' >"$D/z4.txt"; }
g_coplanar() { awk '$1 == 0' "$D/pts.txt" >"$D/pl.txt"; }
g_collinear() { awk '{ printf "%d %d %d %s %s\n", NR, NR, NR, $4, $5 }' "$D/pts.txt" >"$D/li.txt"; }
g_nearplane() {
	awk 'BEGIN { srand(7) } $1 == 0 { printf "%.17g %s %s %s %s\n", (rand() - 0.5) * 2e-12, $2, $3, $4, $5 }' \
		"$D/pts.txt" >"$D/np.txt"
}
g_nan() { bad20 n1.txt "0.000000 20.000000 240.000000 nan 54.440959"; }
g_inf() { bad20 n2.txt "0.000000 20.000000 240.000000 462.426983 -inf"; }
g_pinf() { bad20 n3.txt "0.000000 +INF 240.000000 462.426983 54.440959"; }
g_big() { bad20 n4.txt "0.000000 20.000000 1e400 462.426983 54.440959"; }
g_digits() { bad20 n5.txt "0.000000 20.000000 240.000000 1$(longstr 400 0) 54.440959"; }
g_denorm() { bad20 n6.txt "1e-310 20.000000 240.000000 462.426983 54.440959"; }
g_denorm2() { bad20 n7.txt "-4.9e-324 20.000000 240.000000 462.426983 54.440959"; }
g_hexf() { bad20 n8.txt "0.000000 20.000000 0x1.ep7 462.426983 54.440959"; }
g_hexi() { bad20 n9.txt "-0X0 20.000000 240.000000 462.426983 54.440959"; }
g_junk() { bad20 j1.txt "0.000000 20.000000 240.000000 462.426983 54.440959;"; }
g_junkf() { bad20 j2.txt "0.000000 20.000000 240.000000 462.426983 54.440959 xyz"; }
g_expo() { bad20 j3.txt "0.000000 20.000000 240e 462.426983 54.440959"; }
g_dcomma() { bad20 j4.txt "0.000000,20.000000,,240.000000,462.426983,54.440959"; }
g_three() { bad20 k1.txt "0.000000 20.000000 240.000000"; }
g_hundred() { bad20 k2.txt "$(awk 'BEGIN { for (i = 0; i < 100; i++) printf "%s%d", (i ? " " : ""), i }')"; }
g_crlone() { awk '{ printf "%s\r", $0 }' "$D/pts.txt" >"$D/k3.txt"; }
g_long() { { longstr 10485760 "1 "; echo; cat "$D/pts.txt"; } >"$D/l1.txt"; }
g_longend() { { cat "$D/pts.txt"; longstr 10485760 "7"; } >"$D/l2.txt"; }
g_longcomment() { { printf '#'; longstr 10485760 x; echo; cat "$D/pts.txt"; } >"$D/l3.txt"; }
g_bin() { { printf '\000\377\376'; printf "$(bytes 42 4096)"; } >"$D/b1.bin"; }
g_bin2() {	# no NUL, no digits: bytes 128-255, a newline every 64
	{ for i in 1 2 3 4 5 6 7 8; do printf "$(bytes "$i" 64 128 255)"; echo; done; } >"$D/b2.bin"
}
g_nulline() {
	{ head -n 19 "$SAMPLE"; printf '0.000000 20.000000 240.0\000 462.426983 54.440959\n'; tail -n +21 "$SAMPLE"; } >"$D/b3.txt"
}
g_bom() { { printf '\357\273\277'; cat "$SAMPLE"; } >"$D/u1.txt"; POST=same_ref; }
g_bomhdr() { { printf '\357\273\277X,Y,Z,x,y\n'; cat "$D/pts.txt"; } | awk '{ printf "%s\r\n", $0 }' >"$D/u2.txt"; POST=same_ref; }
g_bommid() { awk 'NR == 20 { printf "\357\273\277" } { print }' "$SAMPLE" >"$D/u3.txt"; }
# FILE's first N lines (all: 0) as UTF-16LE, as PowerShell's > writes
# them; BOM=1 puts the byte-order mark first (ASCII input: each byte, a NUL)
utf16le() {
	awk -v n="$2" -v bom="$3" 'BEGIN { if (bom) printf "\\377\\376" }
	n && NR > n { exit }
	{ for (i = 1; i <= length($0); i++) printf "%s\\000", substr($0, i, 1); printf "\\n\\000" }' "$1"
}
g_u16() { printf "$(utf16le "$D/pts.txt" 40 1)" >"$D/u4.txt"; }
g_u16nobom() { printf "$(utf16le "$D/pts.txt" 40 0)" >"$D/u5.txt"; }
g_y16() {	# the escapes must be the only backslashes and percents
	grep -q '[%\\]' "$D/cam.yaml" && { SKIPWHY="cam.yaml holds % or \\"; return 1; }
	printf "$(utf16le "$D/cam.yaml" 0 1)" >"$D/y25.yaml"
}
# the points after a first line TEXT, into $D/NAME
first() { { printf '%s\n' "$2"; cat "$D/pts.txt"; } >"$D/$1"; }
g_hquoted() { first h1.txt '"X","Y","Z","x","y"'; POST=same_ref; }
g_hunits() { first h2.txt 'x_mm y_mm z_mm u_px v_px'; POST=same_ref; }
g_hminus() { first h3.txt "$(printf '\342\210\222')12.5 3 4 5 6"; }
g_hletter() { first h4.txt 'O.5 1 2 3 4'; }
g_hqnum() { first h5.txt '"12.5",1,2,3,4'; }
g_hmixed() { first h6.txt 'X 1 2 3 4'; }
g_twice() { cat "$D/pts.txt" "$D/pts.txt" >"$D/d1.txt"; }
g_mixed() {
	awk '/^#/ { print; next }
	{ s[0] = ","; s[1] = "\t"; s[2] = " , "; s[3] = "  "; s[4] = ",\t"
	  printf "%s%s%s%s%s%s%s%s%s\n", (NR % 2 ? "\t" : ""), $1, s[NR % 5], $2, s[(NR + 1) % 5], $3, s[(NR + 2) % 5], $4, s[(NR + 3) % 5] $5 }' \
		"$SAMPLE" >"$D/s1.txt"
	POST=same_ref
}
g_behind() { behind 10 >"$D/bh.txt"; }
g_allbehind() { behind 1 >"$D/bh2.txt"; POST=mirrored_true; }
g_samepix() { awk '{ print $1, $2, $3, 384, 288 }' "$D/pts.txt" >"$D/px.txt"; }
g_pixline() { awk '{ print $1, $2, $3, $4, 100 }' "$D/pts.txt" >"$D/px2.txt"; }
g_mirror() { awk '/^#/ { next } { printf "%s %s %s %s %.6f\n", $1, $2, $3, $4, 576 - $5 }' "$SAMPLE" >"$D/m1.txt"; POST=mirrored_true; }
g_mirrorx() { awk '/^#/ { next } { printf "%s %s %s %.6f %s\n", $1, $2, $3, 768 - $4, $5 }' "$SAMPLE" >"$D/m2.txt"; POST=mirrored_true; }
g_rot180() { awk '/^#/ { next } { printf "%s %s %s %.6f %.6f\n", $1, $2, $3, 768 - $4, 576 - $5 }' "$SAMPLE" >"$D/m3.txt"; POST=mirrored_false; }

# joint, affine, RANSAC
g_joint2() { g_coplanar; cp "$D/pl.txt" "$D/pl2.txt"; }
g_three_pts() { head -n 3 "$D/pts.txt" >"$D/t3.txt"; }

# camera files
g_ytype() { camrep camcal 'camcal: "one"' >"$D/y01.yaml"; changed y01.yaml; }
g_kscalar() { camrep K 'K: 5' >"$D/y02.yaml"; changed y02.yaml; }
g_tmap() { camrep t 't: {x: 1, y: 2, z: 3}' >"$D/y03.yaml"; changed y03.yaml; }
g_intrlist() { camrep intrinsics 'intrinsics: [1, 2, 3, 4, 5]' >"$D/y04.yaml"; changed y04.yaml; }
g_noR() { camrep R '' >"$D/y05.yaml"; changed y05.yaml; }
g_nodist() { camrep distortion '' >"$D/y06.yaml"; changed y06.yaml; }
g_thuge() { camrep t "$(awk 'BEGIN { printf "t: ["; for (i = 0; i < 100000; i++) printf "%s%d", (i ? ", " : ""), i; printf "]" }')" >"$D/y07.yaml"; changed y07.yaml; }
g_t4() { awk '/^t:/ { sub(/\]$/, ", 1]") } { print }' "$D/cam.yaml" >"$D/y08.yaml"; changed y08.yaml; }
g_is3() { awk '/^K:/ { print "image_size: [768, 576, 1]" } { print }' "$D/cam.yaml" >"$D/y09.yaml"; changed y09.yaml; }
g_krows() { camrep K "$(awk 'BEGIN { print "K:"; for (i = 0; i < 100000; i++) print "- [1]" }')" >"$D/y10r.yaml"; changed y10r.yaml; }
g_khuge() { camrep K "$(awk 'BEGIN { printf "K: ["; for (i = 0; i < 100000; i++) printf "%s%d", (i ? ", " : ""), i % 10; printf "]" }')" >"$D/y10.yaml"; changed y10.yaml; }
g_ragR() {	# the first row of R loses its last number
	awk '/^R:/ { r = 1; print; next } r == 1 { r = 0; sub(/, [^,]*\]$/, "]") } { print }' "$D/cam.yaml" >"$D/y11.yaml"
	changed y11.yaml
}
g_ragK() { awk '/^K:/ { k = 1 } k && /^- \[0, [^0]/ { sub(/\]$/, ", 4]"); k = 0 } { print }' "$D/cam.yaml" >"$D/y12.yaml"; changed y12.yaml; }
g_laughs() { { laughs; cat "$D/cam.yaml"; } >"$D/y13.yaml"; }
g_laughs_t() { { laughs; camrep t 't: *l9'; } >"$D/y14.yaml"; changed y14.yaml; }
g_deep() { { cat "$D/cam.yaml"; printf 'extra: '; longstr 100000 '['; longstr 100000 ']'; echo; } >"$D/y15.yaml"; }
g_trunc_lines() { _n=$(wc -l <"$D/cam.yaml"); head -n $((_n / 3)) "$D/cam.yaml" >"$D/y16.yaml"; }
g_trunc_flow() {	# cut in the middle of the rvec flow list
	_o=$(grep -b '^rvec:' "$D/cam.yaml" | cut -d: -f1)
	head -c $((_o + 20)) "$D/cam.yaml" >"$D/y17.yaml"
}
g_y2mb() { { cat "$D/cam.yaml"; awk 'BEGIN { for (i = 0; i < 30000; i++) printf "# %070d\n", i }'; } >"$D/y18.yaml"; }
g_ybin() { { printf 'camcal: 1\n\000'; printf "$(bytes 9 2048)"; } >"$D/y19.yaml"; }
g_yempty() { : >"$D/y20.yaml"; }
g_twodocs() { { cat "$D/cam.yaml"; printf -- '---\n[unterminated: {\n'; } >"$D/y21.yaml"; }
g_version() { camrep camcal 'camcal: 2' >"$D/y22.yaml"; changed y22.yaml; }
g_dupkey() { { cat "$D/cam.yaml"; echo 't: [1, 2, 3]'; } >"$D/y23.yaml"; changed y23.yaml; }
g_notrot() {	# the first row of R doubled
	awk '/^R:/ { r = 1; print; next }
	r == 1 { r = 0; s = $0; sub(/^- *\[/, "", s); sub(/\].*$/, "", s); n = split(s, v, ",")
	         printf "- [%.17g, %.17g, %.17g]\n", 2 * v[1], 2 * v[2], 2 * v[3]; next }
	{ print }' "$D/cam.yaml" >"$D/y24.yaml"
	changed y24.yaml
}

# paths
g_unreadable() {
	if [ $IS_ROOT = yes ]; then
		SKIPWHY="running as root: chmod 000 does not stop root from reading"
		return 1
	fi
	cp "$D/pts.txt" "$D/r1.txt" && chmod 000 "$D/r1.txt"
}
g_unreadable_cam() {
	if [ $IS_ROOT = yes ]; then
		SKIPWHY="running as root: chmod 000 does not stop root from reading"
		return 1
	fi
	cp "$D/cam.yaml" "$D/r2.yaml" && chmod 000 "$D/r2.yaml"
}
g_dir() { mkdir -p "$D/dir1"; }

# outputs
g_devfull() {
	[ -c /dev/full ] || { SKIPWHY="/dev/full is not a character device"; return 1; }
}
g_fulldev() {
	[ -n "$FULLDEV" ] || { SKIPWHY="no full device (mknod failed, /dev/full not a character device)"; return 1; }
	POST=still_fulldev
}
g_rodir() {
	if [ $IS_ROOT = yes ]; then
		echo "# read-only directory: running as root writes into a chmod 555 directory anyway; using a path under a directory that does not exist instead"
		ROTARGET=$D/no-such-dir/sub/cam.yaml
	else
		mkdir -p "$D/ro" && chmod 555 "$D/ro"
		ROTARGET=$D/ro/cam.yaml
	fi
	POST=no_rotarget
}
g_odir() { mkdir -p "$D/odir"; POST=odir_untouched; }

# ---------------------------------------------------------------------------
# Post-checks.

same_ref() {
	if ! cmp -s "$W/stdout" "$D/ref.yaml"; then
		PFAIL="output differs from the plain sample run: $(diff "$D/ref.yaml" "$W/stdout" | sed -n 2p | cut -c 1-120)"
	fi
}
_mirrored() {	# FILE WANT
	_m=$(sed -n 's/^mirrored: *//p' "$1")
	[ "$_m" = "$2" ] || PFAIL="mirrored: '$_m', expected $2"
}
outfile() { if [ -n "$OUTF" ]; then echo "$OUTF"; else echo "$W/stdout"; fi; }
mirrored_true() { _mirrored "$(outfile)" true; }
mirrored_false() { _mirrored "$(outfile)" false; }
still_fulldev() { [ -c "$FULLDEV" ] || PFAIL="$FULLDEV is no longer a character device: $(ls -l "$FULLDEV" 2>&1)"; }
no_rotarget() {
	[ -e "$ROTARGET" ] && PFAIL="$ROTARGET was created"
	_d=${ROTARGET%/*}
	[ -d "$_d" ] && [ -n "$(ls -A "$_d")" ] && PFAIL="${PFAIL:+$PFAIL; }$_d holds: $(ls -A "$_d" | tr '\n' ' ')"
}
odir_untouched() {
	if [ ! -d "$D/odir" ]; then PFAIL="$D/odir is no longer a directory"
	elif [ -n "$(ls -A "$D/odir")" ]; then PFAIL="$D/odir now holds: $(ls -A "$D/odir" | tr '\n' ' ')"; fi
}

# ---------------------------------------------------------------------------
# The runner.

trim() {	# trim STRING -> $_s
	_s=$1
	while :; do
		case $_s in
		' '* | '	'*) _s=${_s#?} ;;
		*' ' | *'	') _s=${_s%?} ;;
		*) break ;;
		esac
	done
}

# stderr with the test directory's path replaced by "T", so that key words
# cannot match the mktemp name
normerr() {
	awk -v t="$T" '{ while (t != "" && (i = index($0, t)) > 0) $0 = substr($0, 1, i - 1) "T" substr($0, i + length(t)); print }' "$W/stderr"
}

# Hidden files anywhere in the test tree: temporary files left behind.
leftovers() {
	find "$T" -name '.*' ! -name . -print 2>/dev/null | sed "s|^$T/||" | tr '\n' ' '
	if [ "$FULLDEV" = /dev/full ]; then
		ls -A /dev 2>/dev/null | grep '^\.full\.' | tr '\n' ' '
	fi
}

printf 'precious: do not touch\n\000\377 binary tail\n' >"$T/sentinel"
why() { _why="${_why:+$_why; }$1"; }
run_case() {	# name gen exp words omode io cmd
	_name=$1 _gen=$2 _exp=$3 _words=$4 _omode=$5 _io=$6 _cmd=$7
	SKIPWHY= POST= PFAIL= OUTF=
	rm -rf "$W/o"
	mkdir "$W/o"
	rm -f "$W/stdout" "$W/stderr"
	: >"$W/stdout"
	if [ "$_gen" != - ] && ! eval "$_gen"; then
		if [ -n "$SKIPWHY" ]; then
			SKIPN=$((SKIPN + 1))
			echo "ok - $_name # SKIP $SKIPWHY"
		else
			FAILN=$((FAILN + 1))
			echo "FAIL - $_name: generator '$_gen' failed"
		fi
		return
	fi
	eval "set -- $_cmd"
	case $_omode in
	new | keep)
		OUTF=$W/o/cam.yaml
		[ "$_omode" = keep ] && cp "$T/sentinel" "$OUTF"
		_sub=$1
		shift
		set -- "$_sub" -o "$OUTF" "$@"
		;;
	esac
	_t0=$(now_ms)
	case $_io in
	close) $TMO $CAMCAL_WRAP "$CAMCAL" "$@" </dev/null >&- 2>"$W/stderr" ;;
	full) $TMO $CAMCAL_WRAP "$CAMCAL" "$@" </dev/null >/dev/full 2>"$W/stderr" ;;
	in:*)
		eval "_in=${_io#in:}"
		$TMO $CAMCAL_WRAP "$CAMCAL" "$@" <"$_in" >"$W/stdout" 2>"$W/stderr"
		;;
	*) $TMO $CAMCAL_WRAP "$CAMCAL" "$@" </dev/null >"$W/stdout" 2>"$W/stderr" ;;
	esac
	rc=$?
	_t1=$(now_ms)
	_ms=$((_t1 - _t0))
	_tm=$(secs "$_ms")
	_why=
	_err1=$(firstline "$W/stderr")
	eval "_words=\"$_words\""
	_run_ok=no

	if [ $rc -eq 124 ] && [ -n "$TMO" ]; then
		why "timed out after ${TIMEOUT} s"
	elif [ $rc -ge 128 ]; then
		why "killed by signal $((rc - 128)), stderr '$_err1'"
	elif [ $rc -eq 99 ] && [ -n "$CAMCAL_WRAP" ]; then
		why "memory error under $CAMCAL_WRAP: $(grep -m 1 '==[0-9]*==' "$W/stderr" | cut -c 1-200)"
	elif [ $rc -ne "$_exp" ]; then
		why "expected exit $_exp, got $rc, stderr '$_err1'"
	else
		_run_ok=yes
	fi
	[ "$_ms" -gt $((LIMIT * 1000)) ] && why "took $_tm s (limit $LIMIT s)"

	# The remaining checks only make sense with the expected exit status.
	if [ $_run_ok = yes ]; then
		# key words
		if [ "$_words" = - ]; then
			[ -s "$W/stderr" ] && why "stderr not empty: '$_err1'"
		else
			normerr >"$W/stderr.n"
			for _w in $_words; do
				_hit=no
				_alts=$(echo "$_w" | tr '/~' '\n ')
				_oifs=$IFS
				IFS='
'
				for _a in $_alts; do
					grep -Fiq -- "$_a" "$W/stderr.n" && _hit=yes
				done
				IFS=$_oifs
				if [ $_hit = no ]; then
					why "stderr lacks '$(echo "$_w" | tr '~' ' ')': '$(head -n 1 "$W/stderr.n" | cut -c 1-200)'"
				fi
			done
		fi
		if [ "$_exp" -ne 0 ]; then
			# failure: a message (data and I/O errors "camcal: ...";
			# usage errors may come from getopt, prefixed with the
			# command's name), nothing on stdout, the -o target not
			# created or left byte-identical
			if [ "$_exp" -eq 1 ]; then
				case $_err1 in
				"camcal: "*) ;;
				*) why "stderr does not start with 'camcal: ': '$_err1'" ;;
				esac
			elif [ ! -s "$W/stderr" ]; then
				why "no message on stderr"
			fi
			[ -s "$W/stdout" ] && why "stdout not empty on failure: '$(firstline "$W/stdout")'"
			[ "$_omode" = new ] && [ -e "$OUTF" ] && why "-o target created on failure"
			if [ "$_omode" = keep ] && ! cmp -s "$OUTF" "$T/sentinel"; then
				why "existing -o target changed on failure: '$(firstline "$OUTF" 2>/dev/null)'"
			fi
		else
			# success: the output where it belongs
			if [ -n "$OUTF" ]; then
				if [ ! -s "$OUTF" ] || cmp -s "$OUTF" "$T/sentinel"; then
					why "-o target not written"
				fi
				[ -s "$W/stdout" ] && why "stdout not empty with -o: '$(firstline "$W/stdout")'"
			elif [ "$_io" != close ] && [ "$_io" != full ] && [ ! -s "$W/stdout" ]; then
				why "nothing on stdout"
			fi
		fi
		if [ -n "$POST" ]; then
			$POST
			[ -n "$PFAIL" ] && why "$PFAIL"
		fi
	fi
	_left=$(leftovers)
	[ -n "$_left" ] && why "temporary files left behind: $_left"
	# a leftover must not fail every later case
	find "$T" -name '.*' ! -name . -exec rm -rf {} + 2>/dev/null

	if [ -z "$_why" ]; then
		PASS=$((PASS + 1))
		echo "ok - $_name [$_tm s]"
	else
		FAILN=$((FAILN + 1))
		echo "FAIL - $_name [$_tm s]: $_why"
	fi
	if [ -n "${HOSTILE_VERBOSE-}" ]; then
		echo "#   exit $rc, stderr: $(normerr | head -n 1 | cut -c 1-160)"
	fi
}

# ---------------------------------------------------------------------------
# The table.
#   name | generator | exit | stderr key words | -o | stdio | command
# -o: new = "-o TARGET" added (must not be created on failure), keep =
# the same onto an existing file (must stay byte-identical on failure),
# - = none.  stdio: - (stdin /dev/null, stdout captured), close (>&-),
# full (>/dev/full), in:FILE (stdin from FILE).
# Commands and key words are expanded by the shell ($D, $FULLDEV, ...).

while IFS='|' read -r f1 f2 f3 f4 f5 f6 f7 <&3; do
	case $f1 in '#'* | '') continue ;; esac
	trim "$f1"; c1=$_s; trim "$f2"; c2=$_s; trim "$f3"; c3=$_s
	trim "$f4"; c4=$_s; trim "$f5"; c5=$_s; trim "$f6"; c6=$_s; trim "$f7"; c7=$_s
	run_case "$c1" "$c2" "$c3" "$c4" "$c5" "$c6" "$c7"
done 3<<'TABLE'
# --- correspondences: sizes and degenerate geometry ---------------------------------
empty file                                 | g_empty        | 1 | z0.txt no~points/0~points/empty/no~data        | new  | -    | calibrate "$D/z0.txt"
only comments and blank lines              | g_comments     | 1 | z1.txt no~points/0~points/empty/no~data        | keep | -    | calibrate "$D/z1.txt"
only a header line                         | g_header_only  | 1 | z1h.txt no~points/0~points/empty/no~data       | -    | -    | calibrate "$D/z1h.txt"
5 points (fewer than 6)                    | g_five         | 1 | z2.txt 5~points 6                               | new  | -    | calibrate "$D/z2.txt"
10^6 identical points: refused quickly     | g_ident        | 1 | z3.txt coincide/degenerate/duplicate           | keep | -    | calibrate "$D/z3.txt"
10^6 identical points, --linear            | g_ident        | 1 | coincide/degenerate/duplicate                  | -    | -    | calibrate --linear "$D/z3.txt"
10^6 lines of two distinct points          | g_twopts       | 1 | z4.txt collinear/coincide/degenerate           | new  | -    | calibrate "$D/z4.txt"
coplanar (the X=0 face of the rig)         | g_coplanar     | 1 | pl.txt coplanar 4-dimensional                  | keep | -    | calibrate "$D/pl.txt"
collinear (X=Y=Z)                          | g_collinear    | 1 | li.txt collinear                               | -    | -    | calibrate "$D/li.txt"
near-coplanar (plane + 1e-12 noise)        | g_nearplane    | 1 | np.txt coplanar                                | new  | -    | calibrate "$D/np.txt"
near-coplanar, --linear --no-normalize     | g_nearplane    | 1 | coplanar                                       | -    | -    | calibrate --linear --no-normalize "$D/np.txt"
# --- correspondences: numbers --------------------------------------------------------
NaN in a pixel column                      | g_nan          | 1 | n1.txt:20: nan                                 | keep | -    | calibrate "$D/n1.txt"
-inf in a pixel column                     | g_inf          | 1 | n2.txt:20: inf                                 | -    | -    | calibrate "$D/n2.txt"
+INF in a world column                     | g_pinf         | 1 | n3.txt:20: inf                                 | new  | -    | calibrate "$D/n3.txt"
1e400 (overflow)                           | g_big          | 1 | n4.txt:20: range/overflow                      | keep | -    | calibrate "$D/n4.txt"
a 401-digit integer (overflow)             | g_digits       | 1 | n5.txt:20: range/overflow                      | -    | -    | calibrate "$D/n5.txt"
denormal 1e-310: accepted                  | g_denorm       | 0 | -                                              | keep | -    | calibrate "$D/n6.txt"
denormal -4.9e-324: accepted               | g_denorm2      | 0 | -                                              | -    | -    | calibrate "$D/n7.txt"
hex float 0x1.ep7: refused                 | g_hexf         | 1 | n8.txt:20: hexadecimal                         | new  | -    | calibrate "$D/n8.txt"
hex integer -0X0: refused                  | g_hexi         | 1 | n9.txt:20: hexadecimal                         | -    | -    | calibrate "$D/n9.txt"
trailing junk after a number (;)           | g_junk         | 1 | j1.txt:20: number                              | keep | -    | calibrate "$D/j1.txt"
trailing junk word after 5 numbers         | g_junkf        | 1 | j2.txt:20:                                     | -    | -    | calibrate "$D/j2.txt"
dangling exponent (240e)                   | g_expo         | 1 | j3.txt:20: number                              | new  | -    | calibrate "$D/j3.txt"
double comma (empty field)                 | g_dcomma       | 1 | j4.txt:20: empty                               | -    | -    | calibrate "$D/j4.txt"
3 columns                                  | g_three        | 1 | k1.txt:20: few columns                         | keep | -    | calibrate "$D/k1.txt"
100 columns                                | g_hundred      | 1 | k2.txt:20: many columns                        | -    | -    | calibrate "$D/k2.txt"
CR-only line ends: one long line           | g_crlone       | 1 | k3.txt:1: columns                              | new  | -    | calibrate "$D/k3.txt"
# --- correspondences: bytes and lines ------------------------------------------------
10 MB single line (first): too long        | g_long         | 1 | l1.txt:1: long                                 | keep | -    | calibrate "$D/l1.txt"
10 MB last line, no newline: too long      | g_longend      | 1 | l2.txt:508: long                               | -    | -    | calibrate "$D/l2.txt"
10 MB comment line: too long               | g_longcomment  | 1 | l3.txt:1: long                                 | new  | -    | calibrate "$D/l3.txt"
binary garbage with NUL (srand 42)         | g_bin          | 1 | b1.bin:1: binary/NUL                           | keep | -    | calibrate "$D/b1.bin"
binary garbage without NUL (bytes 128-255) | g_bin2         | 1 | b2.bin:1: UTF-8                                | -    | -    | calibrate "$D/b2.bin"
binary garbage on stdin                    | g_bin          | 1 | <stdin>:1: binary/NUL                          | -    | in:$D/b1.bin | calibrate -
NUL byte inside line 20                    | g_nulline      | 1 | b3.txt:20: binary/NUL                          | new  | -    | calibrate "$D/b3.txt"
UTF-8 BOM: accepted, same result           | g_bom          | 0 | -                                              | -    | -    | calibrate "$D/u1.txt"
BOM + header + CRLF: accepted, same result | g_bomhdr       | 0 | -                                              | -    | -    | calibrate "$D/u2.txt"
BOM on line 20: refused                    | g_bommid       | 1 | u3.txt:20:                                     | keep | -    | calibrate "$D/u3.txt"
mixed separators: accepted, same result    | g_mixed        | 0 | -                                              | -    | -    | calibrate "$D/s1.txt"
UTF-16LE with BOM: named, with iconv       | g_u16          | 1 | u4.txt:1: UTF-16~text iconv~-f~UTF-16~         | keep | -    | calibrate "$D/u4.txt"
UTF-16LE without BOM: named                | g_u16nobom     | 1 | u5.txt:1: UTF-16~text UTF-16LE                 | new  | -    | calibrate "$D/u5.txt"
UTF-16 on stdin: named                     | g_u16          | 1 | <stdin>:1: UTF-16~text                         | -    | in:$D/u4.txt | calibrate -
# --- correspondences: the header line (only a first line of names) -------------------
header "X","Y","Z","x","y": same result    | g_hquoted      | 0 | -                                              | -    | -    | calibrate "$D/h1.txt"
header x_mm y_mm z_mm u_px v_px: same      | g_hunits       | 0 | -                                              | -    | -    | calibrate "$D/h2.txt"
first line U+2212 minus: refused, named    | g_hminus       | 1 | h3.txt:1: number U+2212                        | keep | -    | calibrate "$D/h3.txt"
first line O.5 (letter O): refused         | g_hletter      | 1 | h4.txt:1: 'O.5' number letter~O                | new  | -    | calibrate "$D/h4.txt"
first line "12.5",1,2,3,4: refused         | g_hqnum        | 1 | h5.txt:1: number quotes                        | -    | -    | calibrate "$D/h5.txt"
first line X 1 2 3 4: refused              | g_hmixed       | 1 | h6.txt:1: number header '1'~is~not~a~name      | keep | -    | calibrate "$D/h6.txt"
# --- correspondences: repeats --------------------------------------------------------
the points twice (cat f f): a warning      | g_twice        | 0 | warning 507~of~1014 point~508~=~point~1        | new  | -    | calibrate "$D/d1.txt"
--joint, view 2 the points twice: warning  | g_twice        | 0 | warning view~2:~507~of~1014                    | -    | -    | calibrate --joint "$D/pts.txt" "$D/d1.txt"
# --- correspondences: cameras that cannot be ------------------------------------------
10% of points behind the camera            | g_behind       | 1 | bh.txt behind                                  | new  | -    | calibrate "$D/bh.txt"
10% behind, --linear                       | g_behind       | 1 | behind                                         | keep | -    | calibrate --linear "$D/bh.txt"
all points reflected through the centre    | g_allbehind    | 0 | mirrored                                       | -    | -    | calibrate "$D/bh2.txt"
all pixels identical                       | g_samepix      | 1 | px.txt pixel identical                         | keep | -    | calibrate "$D/px.txt"
all pixels on one image row                | g_pixline      | 1 | px2.txt camera/degenerate                      | -    | -    | calibrate "$D/px2.txt"
mirrored frame (y flipped): warning        | g_mirror       | 0 | warning mirrored                               | new  | -    | calibrate "$D/m1.txt"
mirrored frame (x flipped): warning        | g_mirrorx      | 0 | warning mirrored                               | -    | -    | calibrate --linear "$D/m2.txt"
both axes flipped (180 deg): not mirrored  | g_rot180       | 0 | -                                              | -    | -    | calibrate "$D/m3.txt"
# --- joint, affine, RANSAC -----------------------------------------------------------
--joint, two identical planar views        | g_joint2       | 1 | planar~views 3                                 | new  | -    | calibrate --joint "$D/pl.txt" "$D/pl2.txt"
--joint --zero-skew, two identical views   | g_joint2       | 1 | parallel                                       | keep | -    | calibrate --joint --zero-skew "$D/pl.txt" "$D/pl2.txt"
--joint, one planar view given 3 times     | g_joint2       | 1 | parallel                                       | -    | -    | calibrate --joint "$D/pl.txt" "$D/pl.txt" "$D/pl2.txt"
--model affine on coplanar points          | g_coplanar     | 1 | pl.txt coplanar                                | new  | -    | calibrate --model affine "$D/pl.txt"
--model affine on 3 points                 | g_three_pts    | 1 | t3.txt 3~points 4                              | -    | -    | calibrate --model affine "$D/t3.txt"
--ransac on 5 points                       | g_five         | 1 | z2.txt points 6                                | keep | -    | calibrate --ransac "$D/z2.txt"
--ransac on 10^6 identical points          | g_ident        | 1 | z3.txt coincide/degenerate/duplicate           | -    | -    | calibrate --ransac "$D/z3.txt"
--ransac on coplanar points                | g_coplanar     | 1 | pl.txt coplanar                                | new  | -    | calibrate --ransac "$D/pl.txt"
# --- camera files --------------------------------------------------------------------
camera: 'camcal' a string                  | g_ytype        | 1 | y01.yaml:1: camcal                             | -    | -    | info "$D/y01.yaml"
camera: K a scalar                         | g_kscalar      | 1 | y02.yaml K                                     | new  | -    | convert --format camcal "$D/y02.yaml"
camera: t a mapping                        | g_tmap         | 1 | y03.yaml 't' list                              | -    | -    | project "$D/y03.yaml" "$D/p3.txt"
camera: intrinsics a list                  | g_intrlist     | 1 | y04.yaml intrinsics                            | -    | -    | info "$D/y04.yaml"
camera: missing key R                      | g_noR          | 1 | y05.yaml missing 'R'                           | -    | -    | project "$D/y05.yaml" "$D/p3.txt"
camera: missing key distortion             | g_nodist       | 1 | y06.yaml missing distortion                    | keep | -    | convert --format camcal "$D/y06.yaml"
camera: t a list of 10^5 numbers           | g_thuge        | 1 | y07.yaml 't'                                   | -    | -    | project "$D/y07.yaml" "$D/p3.txt"
camera: t a list of 4 numbers              | g_t4           | 1 | y08.yaml 't'                                   | -    | -    | info "$D/y08.yaml"
camera: image_size of 3 numbers            | g_is3          | 1 | y09.yaml image_size                            | new  | -    | convert --format camcal "$D/y09.yaml"
camera: K a list of 10^5 numbers          | g_khuge        | 1 | y10.yaml 'K'                                   | keep | -    | convert --format camcal "$D/y10.yaml"
camera: K with 10^5 rows (under the cap)   | g_krows        | 1 | y10r.yaml 'K' rows                             | -    | -    | project "$D/y10r.yaml" "$D/p3.txt"
camera: ragged R (a row of 2)              | g_ragR         | 1 | y11.yaml 'R' rows                              | -    | -    | project "$D/y11.yaml" "$D/p3.txt"
camera: ragged K (a row of 4)              | g_ragK         | 1 | y12.yaml 'K' rows                              | new  | -    | convert --format camcal "$D/y12.yaml"
camera: billion laughs (9x9 aliases)       | g_laughs       | 1 | y13.yaml alias                                 | -    | -    | info "$D/y13.yaml"
camera: billion laughs as t                | g_laughs_t     | 1 | y14.yaml alias                                 | -    | -    | project "$D/y14.yaml" "$D/p3.txt"
camera: lists nested 10^5 deep             | g_deep         | 1 | y15.yaml nested/deep                           | keep | -    | convert --format camcal "$D/y15.yaml"
camera: first third of the lines           | g_trunc_lines  | 1 | y16.yaml missing                               | -    | -    | info "$D/y16.yaml"
camera: cut inside a flow list             | g_trunc_flow   | 1 | y17.yaml yaml                                  | -    | -    | project "$D/y17.yaml" "$D/p3.txt"
camera: a 2 MB file (over the 1 MiB cap)   | g_y2mb         | 1 | y18.yaml larger/size/too~large/big             | new  | -    | convert --format camcal "$D/y18.yaml"
camera: /dev/zero (endless)                | -              | 1 | /dev/zero larger/size/too~large/big/binary     | -    | -    | info /dev/zero
camera: a binary file (NUL, srand 9)       | g_ybin         | 1 | y19.yaml binary/NUL                            | -    | -    | project "$D/y19.yaml" "$D/p3.txt"
camera: an empty file                      | g_yempty       | 1 | y20.yaml empty                                 | keep | -    | convert --format camcal "$D/y20.yaml"
camera: second YAML document broken        | g_twodocs      | 1 | y21.yaml                                       | -    | -    | info "$D/y21.yaml"
camera: version 2                          | g_version      | 1 | y22.yaml:1: version                            | -    | -    | info "$D/y22.yaml"
camera: duplicate key t                    | g_dupkey       | 1 | y23.yaml duplicate                             | -    | -    | project "$D/y23.yaml" "$D/p3.txt"
camera: R not a rotation                   | g_notrot       | 1 | y24.yaml rotation                              | new  | -    | convert --format camcal "$D/y24.yaml"
camera: UTF-16 (PowerShell's >)            | g_y16          | 1 | y25.yaml:1: UTF-16~text iconv                  | -    | -    | info "$D/y25.yaml"
# --- paths ---------------------------------------------------------------------------
missing points file                        | -              | 1 | nope.txt no~such                               | new  | -    | calibrate "$D/nope.txt"
missing points file for project            | -              | 1 | nope3.txt no~such                              | -    | -    | project "$D/cam.yaml" "$D/nope3.txt"
missing camera file                        | -              | 1 | nope.yaml no~such                              | -    | -    | info "$D/nope.yaml"
unreadable points file (chmod 000)         | g_unreadable   | 1 | r1.txt permission                              | keep | -    | calibrate "$D/r1.txt"
unreadable camera file (chmod 000)         | g_unreadable_cam | 1 | r2.yaml permission                           | -    | -    | convert --format camcal "$D/r2.yaml"
a directory as the camera                  | g_dir          | 1 | dir1 directory                                 | -    | -    | info "$D/dir1"
a directory as project's points            | g_dir          | 1 | dir1 directory                                 | -    | -    | project "$D/cam.yaml" "$D/dir1"
/dev/zero as points: refused quickly       | -              | 1 | /dev/zero:1: long/binary                       | new  | -    | calibrate /dev/zero
# --- outputs -------------------------------------------------------------------------
calibrate, stdout /dev/full                | g_devfull      | 1 | write                                          | -    | full | calibrate "$SAMPLE"
info, stdout /dev/full                     | g_devfull      | 1 | write                                          | -    | full | info "$D/cam.yaml"
project, stdout /dev/full                  | g_devfull      | 1 | write                                          | -    | full | project "$D/cam.yaml" "$D/p3.txt"
calibrate -o a full device                 | g_fulldev      | 1 | $FULLBASE write                                | -    | -    | calibrate -o "$FULLDEV" "$SAMPLE"
convert -o a full device                   | g_fulldev      | 1 | $FULLBASE write                                | -    | -    | convert --format camcal -o "$FULLDEV" "$D/cam.yaml"
-o into a read-only directory              | g_rodir        | 1 | cam.yaml                                       | -    | -    | calibrate -o "$ROTARGET" "$SAMPLE"
-o onto a directory                        | g_odir         | 1 | odir directory                                 | -    | -    | calibrate -o "$D/odir" "$SAMPLE"
project, stdout closed                     | -              | 1 | write                                          | -    | close | project "$D/cam.yaml" "$D/p3.txt"
convert, stdout closed                     | -              | 1 | write                                          | -    | close | convert --format camcal "$D/cam.yaml"
info, stdout closed                        | -              | 1 | write                                          | -    | close | info "$D/cam.yaml"
# --- bad option values (usage errors) ------------------------------------------------
--radial 4                                 | -              | 2 | --radial                                       | keep | -    | calibrate --radial 4 "$SAMPLE"
--max-iter 10^20                           | -              | 2 | --max-iter                                     | -    | -    | calibrate --max-iter 99999999999999999999 "$SAMPLE"
--xtol nan                                 | -              | 2 | --xtol                                         | new  | -    | calibrate --xtol nan "$SAMPLE"
--loss foo                                 | -              | 2 | --loss                                         | -    | -    | calibrate --loss foo "$SAMPLE"
--loss-scale 1e400                         | -              | 2 | --loss-scale                                   | -    | -    | calibrate --loss-scale 1e400 "$SAMPLE"
--image-size 0x576                         | -              | 2 | --image-size                                   | keep | -    | calibrate --image-size 0x576 "$SAMPLE"
--seed -1                                  | -              | 2 | --seed                                         | -    | -    | calibrate --seed -1 "$SAMPLE"
--ransac-threshold 0                       | -              | 2 | --ransac-threshold                             | -    | -    | calibrate --ransac --ransac-threshold 0 "$SAMPLE"
--model projective                         | -              | 2 | --model                                        | new  | -    | calibrate --model projective "$SAMPLE"
info --sensor 0x0                          | -              | 2 | --sensor                                       | -    | -    | info --sensor 0x0 "$D/cam.yaml"
convert --format xml                       | -              | 2 | --format                                       | keep | -    | convert --format xml "$D/cam.yaml"
convert, --format without its value        | -              | 2 | format                                         | -    | -    | convert "$D/cam.yaml" --format
TABLE

[ "$SKIPN" -gt 0 ] && echo "# $SKIPN skipped"
echo "$PASS passed, $FAILN failed"
[ "$FAILN" -eq 0 ]

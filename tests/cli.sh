#!/bin/sh
# tests/cli.sh - black-box tests of the camcal command line.
#
#   sh tests/cli.sh ./camcal
#   CAMCAL_WRAP="valgrind -q --error-exitcode=99" sh tests/cli.sh ./camcal
#
# Written from the man pages and the usage text only.  Every case prints
# "ok - NAME" or "FAIL - NAME: DETAIL"; the last line is "N passed, N failed".

CAMCAL=${1:-./camcal}
case $CAMCAL in
	/*) ;;
	*) CAMCAL=$(pwd)/$CAMCAL ;;
esac
CAMCAL_WRAP=${CAMCAL_WRAP-}

# The repository root: where data/sample.txt is.
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SAMPLE=$ROOT/data/sample.txt
TRUTH=$ROOT/data/sample_truth.yaml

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

T=$(mktemp -d "${TMPDIR:-/tmp}/camcal-cli.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
trap 'rm -rf "$T"; exit 1' HUP INT TERM

PASS=0
FAILN=0
SKIPN=0

ok() { PASS=$((PASS + 1)); echo "ok - $1"; }
fail() { FAILN=$((FAILN + 1)); echo "FAIL - $1: $2"; }
skip() { SKIPN=$((SKIPN + 1)); echo "ok - $1 # SKIP $2"; }

# run ARGS... : camcal with stdout in $T/out, stderr in $T/err, status in $rc.
# Standard input is /dev/null unless the caller redirects run's own stdin
# (use runin FILE ARGS...).
run() {
	$CAMCAL_WRAP "$CAMCAL" "$@" >"$T/out" 2>"$T/err" </dev/null
	rc=$?
}
runin() {
	_in=$1
	shift
	$CAMCAL_WRAP "$CAMCAL" "$@" <"$_in" >"$T/out" 2>"$T/err"
	rc=$?
}

# Helpers that describe what happened, for FAIL details.
firstline() { head -n 1 "$1" | cut -c 1-200; }
what() { echo "exit $rc, stderr: '$(firstline "$T/err")'"; }
crashed() { [ "$rc" -ge 98 ]; }	# 99 = valgrind error, >=128 = signal

HAVE_PY=no
if [ -z "${CLI_NO_PY-}" ] && command -v python3 >/dev/null 2>&1 &&
   python3 -c 'import yaml' >/dev/null 2>&1; then
	HAVE_PY=yes
fi

# ---------------------------------------------------------------------------
# YAML access.  yget FILE a.b.0 prints the value (numbers as %.17g, booleans
# as true/false, lists as their length prefixed by "#").  With PyYAML this is
# exact; without it, an awk reader for camcal's own layout (block mappings,
# flow mappings and flow lists up to two levels).
cat >"$T/yflat.py" <<'EOF'
import sys, yaml
try:
    d = yaml.safe_load(open(sys.argv[1]))
except Exception as e:
    sys.exit(3)
def fmt(v):
    if isinstance(v, bool): return "true" if v else "false"
    if isinstance(v, (int, float)): return "%.17g" % v
    if isinstance(v, (list, dict)): return "#%d" % len(v)
    return str(v).replace("\n", " ")
def walk(p, v):
    print("%s\t%s" % (p, fmt(v)))
    if isinstance(v, dict):
        for k, w in v.items(): walk((p + "." if p else "") + str(k), w)
    elif isinstance(v, list):
        for i, w in enumerate(v): walk((p + "." if p else "") + str(i), w)
walk("", d)
EOF

yget_awk() {
	awk -v path="$2" '
	function trim(s) { gsub(/^[ \t]+|[ \t]+$/, "", s); return s }
	function flowget(s, key,   n, parts, i, kv) {
		# s = "{a: 1, b: 2}" or "[1, 2]"
		s = trim(s)
		if (s ~ /^\{/) {
			gsub(/^\{|\}$/, "", s)
			n = split(s, parts, ",")
			for (i = 1; i <= n; i++) {
				kv = trim(parts[i])
				if (index(kv, key ": ") == 1) return trim(substr(kv, length(key) + 3))
			}
			return ""
		}
		if (s ~ /^\[/) {
			gsub(/^\[|\]$/, "", s)
			n = split(s, parts, ",")
			if (key == "") return "#" n
			return trim(parts[key + 1])
		}
		return ""
	}
	BEGIN { np = split(path, P, "."); found = 0; inblk = 0; idx = -1 }
	found { next }
	/^[^ #-]/ {
		inblk = 0
		k = $0; sub(/:.*/, "", k)
		if (k != P[1]) next
		v = $0; sub(/^[^:]*:[ ]?/, "", v); v = trim(v)
		if (np == 1) { print (v == "" ? "#" : (v ~ /^[[{]/ ? flowget(v, "") : v)); found = 1; next }
		if (v != "") { print flowget(v, P[2]); found = 1; next }
		inblk = 1; idx = -1; next
	}
	inblk && /^- / {
		idx++
		if (idx == P[2] + 0 && P[2] ~ /^[0-9]+$/) {
			v = $0; sub(/^- /, "", v)
			print (np >= 3 ? flowget(v, P[3]) : trim(v)); found = 1
		}
		next
	}
	inblk && /^  [^ ]/ {
		k = trim($0); sub(/:.*/, "", k)
		if (k != P[2]) next
		v = $0; sub(/^[^:]*:[ ]?/, "", v); v = trim(v)
		print (np >= 3 ? flowget(v, P[3]) : (v ~ /^\[/ ? flowget(v, "") : v)); found = 1
	}
	' "$1"
}

yget() {
	if [ $HAVE_PY = yes ]; then
		# One python run per distinct file content, then a table lookup.
		_ck=$T/yc.$(cksum <"$1" | tr ' ' _)
		[ -f "$_ck" ] || python3 "$T/yflat.py" "$1" >"$_ck" 2>/dev/null
		awk -F '\t' -v k="$2" '$1 == k { print $2; exit }' "$_ck"
	else
		yget_awk "$1" "$2"
	fi
}

# yaml_ok FILE: parses as a YAML mapping with "camcal: 1".
yaml_ok() {
	if [ $HAVE_PY = yes ]; then
		[ "$(yget "$1" camcal)" = 1 ]
	else
		grep -q '^camcal: 1' "$1" && grep -q '^K:' "$1" &&
		    grep -q '^fit:' "$1"
	fi
}

# pyc NAME ARGS... : a Python check read from stdin, run with the helpers
# below, args = ARGS; it sets "err" to a message on failure.  Skipped
# without PyYAML.
cat >"$T/pre.py" <<'EOF'
import sys, math, yaml
def load(p):
    return yaml.safe_load(open(p))
def dot(a, b): return sum(x * y for x, y in zip(a, b))
def cross(a, b):
    return [a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0]]
def norm(a): return math.sqrt(dot(a, a))
def matmul(A, B):
    return [[sum(A[i][k]*B[k][j] for k in range(len(B))) for j in range(len(B[0]))]
            for i in range(len(A))]
def tr(A): return [list(r) for r in zip(*A)]
def det3(A): return dot(A[0], cross(A[1], A[2]))
def points(p):
    out = []
    for line in open(p):
        f = line.split("#")[0].replace(",", " ").split()
        if len(f) != 5: continue
        try: out.append([float(v) for v in f])
        except ValueError: pass
    return out
def reproj(M, pts):
    e = []
    for X, Y, Z, x, y in pts:
        P = [X, Y, Z, 1.0]
        u, v, w = (dot(M[i], P) for i in range(3))
        e.append(math.hypot(x - u / w, y - v / w))
    return math.sqrt(sum(t * t for t in e) / len(e)), max(e)
def rel(a, b): return abs(a - b) / max(abs(b), 1e-300)
err = None
args = sys.argv[2:]
try:
    exec(open(sys.argv[1]).read())
except Exception as e:
    err = "check raised %s: %s" % (type(e).__name__, e)
if err:
    print(err)
    sys.exit(1)
EOF
pyc() {
	_name=$1
	shift
	cat >"$T/check.py"
	if [ $HAVE_PY = no ]; then
		skip "$_name" "needs python3 with PyYAML"
		return
	fi
	if _msg=$(python3 "$T/pre.py" "$T/check.py" "$@" 2>&1); then
		ok "$_name"
	else
		fail "$_name" "$(echo "$_msg" | tail -n 3 | tr '\n' ' ' | cut -c 1-400)"
	fi
}

# near A B TOL : |A - B| <= TOL
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && d <= t) }'; }
# relnear A B TOL : |A - B| <= TOL |B|
relnear() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; if (b < 0) b = -b; exit !(a != "" && d <= t * b) }'; }
# between A LO HI
between() { awk -v a="$1" -v l="$2" -v h="$3" 'BEGIN { exit !(a != "" && a + 0 >= l + 0 && a + 0 <= h + 0) }'; }

# expect_err NAME CODE REGEX [LINE FILE]: the last run failed with CODE,
# wrote nothing on stdout and one stderr line matching REGEX (grep -Ei);
# with LINE, the line starts "camcal: FILE:LINE:".
expect_err() {
	_n=$1 _c=$2 _re=$3 _line=${4-} _file=${5-}
	if crashed; then fail "$_n" "crashed or memory error: $(what)"; return; fi
	if [ "$rc" -ne "$_c" ]; then fail "$_n" "expected exit $_c, got $(what)"; return; fi
	if [ -s "$T/out" ]; then fail "$_n" "stdout not empty: '$(firstline "$T/out")'"; return; fi
	_nl=$(wc -l <"$T/err" | tr -d ' ')
	if [ "$_c" -eq 1 ] && [ "$_nl" -ne 1 ]; then
		fail "$_n" "expected one stderr line, got $_nl: '$(tr '\n' '|' <"$T/err" | cut -c 1-300)'"
		return
	fi
	if [ "$_c" -eq 2 ] && [ "$_nl" -lt 1 ]; then fail "$_n" "no message on stderr"; return; fi
	if [ -n "$_re" ] && ! grep -Eiq -- "$_re" "$T/err"; then
		fail "$_n" "stderr does not match /$_re/: '$(firstline "$T/err")'"
		return
	fi
	if [ -n "$_line" ]; then
		_pfx="camcal: $_file:$_line:"
		case $(head -n 1 "$T/err") in
		"$_pfx"*) ;;
		*) fail "$_n" "expected stderr to start '$_pfx', got '$(firstline "$T/err")'"; return ;;
		esac
	fi
	ok "$_n"
}

# expect_ok NAME: the last run succeeded, stderr empty, stdout a camcal file.
expect_ok() {
	if crashed; then fail "$1" "crashed or memory error: $(what)"; return 1; fi
	if [ "$rc" -ne 0 ]; then fail "$1" "expected exit 0, got $(what)"; return 1; fi
	if [ -s "$T/err" ]; then fail "$1" "stderr not empty: '$(firstline "$T/err")'"; return 1; fi
	if ! yaml_ok "$T/out"; then fail "$1" "stdout is not a camcal YAML file: '$(firstline "$T/out")'"; return 1; fi
	return 0
}

# same_as REF NAME: the last run succeeded and its stdout equals REF.
same_as() {
	if crashed; then fail "$2" "crashed or memory error: $(what)"; return; fi
	if [ "$rc" -ne 0 ]; then fail "$2" "expected exit 0, got $(what)"; return; fi
	if ! cmp -s "$1" "$T/out"; then
		fail "$2" "output differs from the plain run: $(diff "$1" "$T/out" | sed -n 2p | cut -c 1-160)"
		return
	fi
	ok "$2"
}

# A command that is still being built: skip its cases.

# ---------------------------------------------------------------------------
# Data made inside the script.

# The sample's data lines only (no comments).
grep -v '^#' "$SAMPLE" | grep -v '^[[:space:]]*$' >"$T/pts.txt"
NPTS=$(wc -l <"$T/pts.txt" | tr -d ' ')

# Synthetic noise-free camera: alpha 800, beta 820, theta 89.5 deg,
# x0 330, y0 250; R = Rz(20 deg) Ry(-35 deg) Rx(110 deg); t = (15, -25, 900).
# K (1.14) = [[a, -a cot th, x0], [0, b / sin th, y0], [0, 0, 1]].
# 60 points in a 300 mm cube around the origin (not coplanar).
awk -v truth="$T/syn_truth.txt" 'BEGIN {
	pi = atan2(0, -1)
	a = 800; b = 820; th = 89.5 * pi / 180; x0 = 330; y0 = 250
	k11 = a; k12 = -a * cos(th) / sin(th); k13 = x0
	k22 = b / sin(th); k23 = y0
	ax = 110 * pi / 180; ay = -35 * pi / 180; az = 20 * pi / 180
	# Rx
	X[1,1] = 1; X[1,2] = 0; X[1,3] = 0
	X[2,1] = 0; X[2,2] = cos(ax); X[2,3] = -sin(ax)
	X[3,1] = 0; X[3,2] = sin(ax); X[3,3] = cos(ax)
	Y[1,1] = cos(ay); Y[1,2] = 0; Y[1,3] = sin(ay)
	Y[2,1] = 0; Y[2,2] = 1; Y[2,3] = 0
	Y[3,1] = -sin(ay); Y[3,2] = 0; Y[3,3] = cos(ay)
	Z[1,1] = cos(az); Z[1,2] = -sin(az); Z[1,3] = 0
	Z[2,1] = sin(az); Z[2,2] = cos(az); Z[2,3] = 0
	Z[3,1] = 0; Z[3,2] = 0; Z[3,3] = 1
	for (i = 1; i <= 3; i++) for (j = 1; j <= 3; j++) {
		s = 0; for (k = 1; k <= 3; k++) s += Y[i,k] * X[k,j]; YX[i,j] = s }
	for (i = 1; i <= 3; i++) for (j = 1; j <= 3; j++) {
		s = 0; for (k = 1; k <= 3; k++) s += Z[i,k] * YX[k,j]; R[i,j] = s }
	t[1] = 15; t[2] = -25; t[3] = 900
	printf "%.17g %.17g %.17g %.17g %.17g\n", a, b, 89.5, x0, y0 > truth
	for (i = 1; i <= 3; i++)
		printf "%.17g %.17g %.17g\n", R[i,1], R[i,2], R[i,3] > truth
	printf "%.17g %.17g %.17g\n", t[1], t[2], t[3] > truth
	# deterministic pseudo-random points (no rand(): same on every awk)
	seed = 12345
	for (n = 0; n < 60; n++) {
		for (c = 1; c <= 3; c++) {
			seed = (seed * 1103515245 + 12345) % 2147483648
			P[c] = (seed / 2147483648 - 0.5) * 300
		}
		for (i = 1; i <= 3; i++)
			C[i] = R[i,1] * P[1] + R[i,2] * P[2] + R[i,3] * P[3] + t[i]
		u = C[1] / C[3]; v = C[2] / C[3]
		x = k11 * u + k12 * v + k13; y = k22 * v + k23
		printf "%.17g %.17g %.17g %.17g %.17g\n", P[1], P[2], P[3], x, y
	}
}' >"$T/syn.txt"

# ---------------------------------------------------------------------------
# Help, version, usage errors.

run --help
if [ "$rc" -eq 0 ] && grep -q 'usage' "$T/out" && grep -q 'camcal calibrate' "$T/out"; then
	ok "--help prints usage on stdout, exit 0"
else fail "--help prints usage on stdout, exit 0" "$(what), stdout '$(firstline "$T/out")'"; fi

run -h
if [ "$rc" -eq 0 ] && grep -q 'camcal calibrate' "$T/out"; then ok "-h prints usage, exit 0"
else fail "-h prints usage, exit 0" "$(what)"; fi

run help calibrate
if [ "$rc" -eq 0 ] && grep -q 'camcal calibrate' "$T/out" && grep -q -- '--linear' "$T/out"; then
	ok "help calibrate prints calibrate usage, exit 0"
else fail "help calibrate prints calibrate usage, exit 0" "$(what), stdout '$(firstline "$T/out")'"; fi

run calibrate --help
if [ "$rc" -eq 0 ] && grep -q 'camcal calibrate' "$T/out" && grep -q -- '--linear' "$T/out" &&
   [ ! -s "$T/err" ]; then
	ok "calibrate --help: usage on stdout, exit 0"
else fail "calibrate --help: usage on stdout, exit 0" "$(what), stdout '$(firstline "$T/out")'"; fi

run calibrate -h
if [ "$rc" -eq 0 ] && grep -q -- '--linear' "$T/out"; then ok "calibrate -h: usage, exit 0"
else fail "calibrate -h: usage, exit 0" "$(what)"; fi

run --version
if [ "$rc" -eq 0 ] && grep -Eq '[0-9]+\.[0-9]+' "$T/out"; then ok "--version prints a version"
else fail "--version prints a version" "$(what), stdout '$(firstline "$T/out")'"; fi

run
expect_err "no command: exit 2" 2 ''

run frobnicate
expect_err "unknown command: exit 2" 2 ''

run help frobnicate
expect_err "help of an unknown command: exit 2" 2 ''

run calibrate --bogus "$SAMPLE"
expect_err "calibrate unknown option: exit 2" 2 'bogus|option|usage'

run calibrate --max-iter abc "$SAMPLE"
expect_err "calibrate --max-iter abc: exit 2" 2 ''

run calibrate "$SAMPLE" --max-iter
expect_err "calibrate --max-iter without argument: exit 2" 2 ''

run calibrate --max-iter -5 "$SAMPLE"
expect_err "calibrate --max-iter -5: exit 2" 2 ''

run calibrate --distortion foo "$SAMPLE"
expect_err "calibrate --distortion foo: exit 2" 2 ''

run calibrate --radial -1 "$SAMPLE"
expect_err "calibrate --radial -1: exit 2" 2 ''

run calibrate --format xml "$SAMPLE"
expect_err "calibrate --format xml: exit 2" 2 ''

run calibrate --image-size 768 "$SAMPLE"
expect_err "calibrate --image-size 768 (not WxH): exit 2" 2 ''

run calibrate --xtol 1e-8zz "$SAMPLE"
expect_err "calibrate --xtol with trailing junk: exit 2" 2 ''

run calibrate -o "$T/both.yaml" -O "$T" "$SAMPLE"
expect_err "calibrate -o and -O together: exit 2" 2 ''

# ---------------------------------------------------------------------------
# The bundled sample.

run calibrate "$SAMPLE"
cp "$T/out" "$T/ref.yaml"
cp "$T/err" "$T/ref.err"
rcref=$rc
if expect_ok "sample: exit 0, YAML only on stdout, stderr empty"; then
	ok "sample: exit 0, YAML only on stdout, stderr empty"
fi

N="sample: K near the truth (alpha 1005, beta 1000, x0 390, y0 280 within 5 px)"
a=$(yget "$T/ref.yaml" intrinsics.alpha); b=$(yget "$T/ref.yaml" intrinsics.beta)
x0=$(yget "$T/ref.yaml" intrinsics.x0); y0=$(yget "$T/ref.yaml" intrinsics.y0)
k00=$(yget "$T/ref.yaml" K.0.0); k02=$(yget "$T/ref.yaml" K.0.2); k12=$(yget "$T/ref.yaml" K.1.2)
if near "$a" 1005 5 && near "$b" 1000 5 && near "$x0" 390 5 && near "$y0" 280 5 &&
   near "$k00" 1005 5 && near "$k02" 390 5 && near "$k12" 280 5; then ok "$N"
else fail "$N" "alpha=$a beta=$b x0=$x0 y0=$y0 K00=$k00 K02=$k02 K12=$k12"; fi

N="sample: nonlinear fit, RMS near 0.29 px, 507 points"
m=$(yget "$T/ref.yaml" fit.method); r=$(yget "$T/ref.yaml" fit.rms_px)
p=$(yget "$T/ref.yaml" fit.points); mx=$(yget "$T/ref.yaml" fit.max_px)
if [ "$m" = nonlinear ] && between "$r" 0.27 0.31 && [ "$p" = 507 ] && between "$mx" "$r" 1.2; then ok "$N"
else fail "$N" "method=$m rms=$r max=$mx points=$p"; fi

N="sample: fp distortion with 2 terms, iterations, termination, uncertainty"
dm=$(yget "$T/ref.yaml" distortion.model); dc=$(yget "$T/ref.yaml" distortion.coefficients)
it=$(yget "$T/ref.yaml" fit.iterations); te=$(yget "$T/ref.yaml" fit.termination)
ua=$(yget "$T/ref.yaml" uncertainty.alpha)
if [ "$dm" = fp ] && [ "$dc" = "#2" ] && between "$it" 1 1000 && [ -n "$te" ] &&
   between "$ua" 1e-6 20; then ok "$N"
else fail "$N" "model=$dm coefficients=$dc iterations=$it termination=$te sigma_alpha=$ua"; fi

N="sample: kappa near the truth (0.15, 0.02) and mirrored false"
k1=$(yget "$T/ref.yaml" distortion.coefficients.0); mi=$(yget "$T/ref.yaml" mirrored)
if between "$k1" 0.10 0.20 && [ "$mi" = false ]; then ok "$N"
else fail "$N" "kappa1=$k1 mirrored=$mi"; fi

pyc "sample: keys in the camcal(5) order" "$T/ref.yaml" <<'EOF'
d = load(args[0])
want = ["camcal", "model", "image_size", "K", "intrinsics", "R", "rvec", "t",
        "camera_center", "projection_matrix", "distortion", "mirrored", "fit",
        "uncertainty"]
keys = list(d.keys())
seen = [k for k in keys if k in want]
exp = [k for k in want if k in keys]
miss = [k for k in want if k not in keys and k != "image_size"]
if miss: err = "missing keys %s" % miss
elif seen != exp: err = "order %s, expected %s" % (seen, exp)
elif keys[:len(exp)] != exp: err = "extra keys before the camcal(5) ones: %s" % keys
EOF

pyc "sample: camera self-consistent (R proper, O = -R't, a3 unit, K vs intrinsics, aspect, skew)" "$T/ref.yaml" <<'EOF'
d = load(args[0])
R = d["R"]; t = d["t"]; K = d["K"]; I = d["intrinsics"]; M = d["projection_matrix"]
RRt = matmul(R, tr(R))
o = max(abs(RRt[i][j] - (i == j)) for i in range(3) for j in range(3))
O = [-sum(R[k][i] * t[k] for k in range(3)) for i in range(3)]
th = math.radians(I["theta_deg"])
checks = [
  ("R orthonormal", o < 1e-12, o),
  ("det R = 1", abs(det3(R) - 1) < 1e-12, det3(R)),
  ("camera_center = -R't", max(abs(a - b) for a, b in zip(O, d["camera_center"])) < 1e-6 * norm(O), (O, d["camera_center"])),
  ("|a3| = 1", abs(norm(M[2][:3]) - 1) < 1e-12, norm(M[2][:3])),
  ("M O = 0", max(abs(dot(M[i], O + [1])) for i in range(3)) < 1e-6 * max(abs(v) for v in M[0]), [dot(M[i], O + [1]) for i in range(3)]),
  ("K00 = alpha", rel(K[0][0], I["alpha"]) < 1e-12, (K[0][0], I["alpha"])),
  ("K01 = -alpha cot theta", abs(K[0][1] + I["alpha"] / math.tan(th)) < 1e-6 * I["alpha"], (K[0][1], I["theta_deg"])),
  ("K11 = beta / sin theta", rel(K[1][1], I["beta"] / math.sin(th)) < 1e-12, (K[1][1], I["beta"])),
  ("K02, K12 = x0, y0", K[0][2] == I["x0"] and K[1][2] == I["y0"], (K[0][2], K[1][2])),
  ("K third row", K[1][0] == 0 and K[2] == [0, 0, 1], K),
  ("aspect = alpha/beta", rel(I["aspect_ratio"], I["alpha"] / I["beta"]) < 1e-12, I["aspect_ratio"]),
  ("skew = |theta - 90|", abs(I["skew_deg"] - abs(I["theta_deg"] - 90)) < 1e-9, I["skew_deg"]),
]
bad = ["%s (%s)" % (n, v) for n, c, v in checks if not c]
if bad: err = "; ".join(bad)
EOF

pyc "sample: projection_matrix = K [R | t] with |a3| = 1" "$T/ref.yaml" <<'EOF'
d = load(args[0])
R = d["R"]; t = d["t"]; K = d["K"]; M = d["projection_matrix"]
KRt = matmul(K, [R[i] + [t[i]] for i in range(3)])
s = max(abs(v) for r in M for v in r)
e = max(abs(KRt[i][j] - M[i][j]) for i in range(3) for j in range(4))
if e > 1e-9 * s: err = "max |K[R|t] - M| = %g (scale %g)" % (e, s)
EOF

run calibrate "$SAMPLE"
same_as "$T/ref.yaml" "sample: deterministic (two runs byte-identical)"

run calibrate -v "$SAMPLE"
N="sample -v: same stdout, human summary on stderr"
if [ "$rc" -eq 0 ] && cmp -s "$T/ref.yaml" "$T/out" &&
   grep -q 'K' "$T/err" && grep -qi 'aspect' "$T/err" && grep -qi 'skew' "$T/err" &&
   grep -Eqi 'cent(re|er)' "$T/err" && grep -qi 'rms' "$T/err" && grep -qi 'max' "$T/err"; then ok "$N"
else fail "$N" "$(what); stdout same: $(cmp -s "$T/ref.yaml" "$T/out" && echo yes || echo no)"; fi

runin "$SAMPLE" calibrate
same_as "$T/ref.yaml" "sample on stdin (no FILE): same output"

runin "$SAMPLE" calibrate -
same_as "$T/ref.yaml" "sample on stdin ('-'): same output"

awk '/^#/ { print; next } { gsub(/ /, ","); print }' "$SAMPLE" >"$T/commas.txt"
run calibrate "$T/commas.txt"
same_as "$T/ref.yaml" "sample with commas: same output"

awk '/^#/ { print; next } { gsub(/ /, ", "); print }' "$SAMPLE" >"$T/commasp.txt"
run calibrate "$T/commasp.txt"
same_as "$T/ref.yaml" "sample with ', ' separators: same output"

awk '/^#/ { print; next } { n = split($0, f, " "); s = "\t" f[1]; for (i = 2; i <= n; i++) s = s (i % 2 ? "  " : "\t") f[i]; print s "  " }' "$SAMPLE" >"$T/tabs.txt"
run calibrate "$T/tabs.txt"
same_as "$T/ref.yaml" "sample with tabs, leading and trailing blanks: same output"

awk '{ printf "%s\r\n", $0 }' "$SAMPLE" >"$T/crlf.txt"
run calibrate "$T/crlf.txt"
same_as "$T/ref.yaml" "sample with CRLF line ends: same output"

{ echo "X Y Z x y"; cat "$T/pts.txt"; } >"$T/header.txt"
run calibrate "$T/header.txt"
same_as "$T/ref.yaml" "sample with a header line: same output"

{ echo "# comment first"; echo ""; echo "X,Y,Z,x,y"; cat "$T/pts.txt"; } | awk '{ printf "%s\r\n", $0 }' >"$T/header2.txt"
run calibrate "$T/header2.txt"
same_as "$T/ref.yaml" "header after comments and a blank line, CRLF, commas: same output"

awk 'NR % 7 == 0 { print "# a comment"; print ""; print "   " } NR % 11 == 0 && !/^#/ { print $0 "   # trailing comment"; next } { print }' "$SAMPLE" >"$T/comments.txt"
run calibrate "$T/comments.txt"
same_as "$T/ref.yaml" "comments, blank lines and trailing comments: same output"

printf '%s' "$(cat "$SAMPLE")" >"$T/nonl.txt"
run calibrate "$T/nonl.txt"
same_as "$T/ref.yaml" "last line without a newline: same output"

# longstr N C : a string of N copies of C
longstr() { awk -v n="$1" -v c="$2" 'BEGIN { s = c; while (length(s) < n) s = s s; print substr(s, 1, n) }'; }
{ printf '#'; longstr 60000 x; cat "$SAMPLE"; } >"$T/longline.txt"
run calibrate "$T/longline.txt"
same_as "$T/ref.yaml" "a 60000-character comment line: same output"

{ printf '#'; longstr 200000 x; cat "$SAMPLE"; } >"$T/longline2.txt"
run calibrate "$T/longline2.txt"
N="a 200000-character comment line: over 64 KiB, refused at line 1 (README)"
expect_err "$N" 1 "^camcal: $T/longline2.txt:1: line longer than 65536 bytes"

run calibrate -o "$T/o.yaml" "$SAMPLE"
N="-o FILE: file equals stdout of the plain run, stdout empty"
if [ "$rc" -eq 0 ] && [ ! -s "$T/out" ] && cmp -s "$T/o.yaml" "$T/ref.yaml"; then ok "$N"
else fail "$N" "$(what), stdout bytes $(wc -c <"$T/out"), same file: $(cmp -s "$T/o.yaml" "$T/ref.yaml" && echo yes || echo no)"; fi

mkdir "$T/odir"
run calibrate -o "$T/odir/cam.yaml" "$SAMPLE"
N="-o FILE leaves no temporary files behind"
if [ "$rc" -eq 0 ] && [ "$(ls -A "$T/odir")" = cam.yaml ]; then ok "$N"
else fail "$N" "$(what), directory holds: $(ls -A "$T/odir" | tr '\n' ' ')"; fi

# --linear
run calibrate --linear "$SAMPLE"
cp "$T/out" "$T/lin.yaml"
N="sample --linear: exit 0, method linear, RMS ~0.397, max ~1.45, no distortion, no uncertainty"
if expect_ok "$N"; then
	m=$(yget "$T/lin.yaml" fit.method); r=$(yget "$T/lin.yaml" fit.rms_px)
	mx=$(yget "$T/lin.yaml" fit.max_px); dm=$(yget "$T/lin.yaml" distortion.model)
	u=$(grep -c '^uncertainty:' "$T/lin.yaml")
	if [ "$m" = linear ] && between "$r" 0.38 0.42 && between "$mx" 1.35 1.55 &&
	   [ "$dm" = none ] && [ "$u" = 0 ]; then ok "$N"
	else fail "$N" "method=$m rms=$r max=$mx distortion=$dm uncertainty keys=$u"; fi
fi

pyc "sample --linear: fit.rms_px and max_px are the design §5 figures of projection_matrix" "$T/lin.yaml" "$SAMPLE" <<'EOF'
d = load(args[0])
rms, mx = reproj(d["projection_matrix"], points(args[1]))
f = d["fit"]
if rel(f["rms_px"], rms) > 1e-6 or rel(f["max_px"], mx) > 1e-6:
    err = "file says rms %.9g max %.9g, recomputed %.9g %.9g" % (f["rms_px"], f["max_px"], rms, mx)
EOF

pyc "sample --linear: camera self-consistent (R proper, K[R|t] = M)" "$T/lin.yaml" <<'EOF'
d = load(args[0])
R = d["R"]; t = d["t"]; K = d["K"]; M = d["projection_matrix"]
KRt = matmul(K, [R[i] + [t[i]] for i in range(3)])
s = max(abs(v) for r in M for v in r)
e = max(abs(KRt[i][j] - M[i][j]) for i in range(3) for j in range(4))
o = max(abs(matmul(R, tr(R))[i][j] - (i == j)) for i in range(3) for j in range(3))
if e > 1e-9 * s or o > 1e-12 or abs(det3(R) - 1) > 1e-12:
    err = "K[R|t]-M %g, R R'-I %g, det R %.15g" % (e, o, det3(R))
EOF

run calibrate --linear "$SAMPLE"
same_as "$T/lin.yaml" "sample --linear: deterministic"

run calibrate --linear --no-normalize "$SAMPLE"
N="sample --linear --no-normalize: exit 0, RMS within 0.5 px"
if [ "$rc" -eq 0 ] && between "$(yget "$T/out" fit.rms_px)" 0.38 0.5; then ok "$N"
else fail "$N" "$(what), rms $(yget "$T/out" fit.rms_px)"; fi

# World units carry through to t: scale X, Y, Z by 1000.
awk '/^#/ { next } { printf "%.6f %.6f %.6f %s %s\n", $1 * 1000, $2 * 1000, $3 * 1000, $4, $5 }' "$SAMPLE" >"$T/um.txt"
run calibrate --linear "$T/um.txt"
N="world units x1000: same K and RMS, t x1000 (--linear)"
if [ "$rc" -eq 0 ] &&
   relnear "$(yget "$T/out" intrinsics.alpha)" "$(yget "$T/lin.yaml" intrinsics.alpha)" 1e-6 &&
   relnear "$(yget "$T/out" intrinsics.x0)" "$(yget "$T/lin.yaml" intrinsics.x0)" 1e-6 &&
   relnear "$(yget "$T/out" fit.rms_px)" "$(yget "$T/lin.yaml" fit.rms_px)" 1e-6 &&
   relnear "$(yget "$T/out" t.2)" "$(awk -v v="$(yget "$T/lin.yaml" t.2)" 'BEGIN { printf "%.17g", v * 1000 }')" 1e-6; then ok "$N"
else fail "$N" "$(what): alpha $(yget "$T/out" intrinsics.alpha) vs $(yget "$T/lin.yaml" intrinsics.alpha), t3 $(yget "$T/out" t.2) vs 1000 x $(yget "$T/lin.yaml" t.2)"; fi

# Synthetic noise-free camera.
run calibrate --linear "$T/syn.txt"
cp "$T/out" "$T/syn.yaml"
N="noise-free synthetic camera recovered by --linear to 1e-6"
if [ "$rc" -eq 0 ]; then
	set -- $(sed -n 1p "$T/syn_truth.txt")
	ga=$(yget "$T/syn.yaml" intrinsics.alpha); gb=$(yget "$T/syn.yaml" intrinsics.beta)
	gt=$(yget "$T/syn.yaml" intrinsics.theta_deg)
	gx=$(yget "$T/syn.yaml" intrinsics.x0); gy=$(yget "$T/syn.yaml" intrinsics.y0)
	gr=$(yget "$T/syn.yaml" fit.rms_px)
	if relnear "$ga" "$1" 1e-6 && relnear "$gb" "$2" 1e-6 && near "$gt" "$3" 1e-5 &&
	   relnear "$gx" "$4" 1e-6 && relnear "$gy" "$5" 1e-6 && near "$gr" 0 1e-6; then ok "$N"
	else fail "$N" "got alpha $ga beta $gb theta $gt x0 $gx y0 $gy rms $gr; truth $*"; fi
else fail "$N" "$(what)"; fi

N="noise-free synthetic camera: R and t recovered to 1e-6"
_bad=
for i in 0 1 2; do
	set -- $(sed -n "$((i + 2))p" "$T/syn_truth.txt")
	j=0
	for v in "$@"; do
		g=$(yget "$T/syn.yaml" "R.$i.$j")
		near "$g" "$v" 1e-6 || _bad="$_bad R[$i][$j]=$g (truth $v)"
		j=$((j + 1))
	done
done
set -- $(sed -n 5p "$T/syn_truth.txt")
j=0
for v in "$@"; do
	g=$(yget "$T/syn.yaml" "t.$j")
	near "$g" "$v" 1e-3 || _bad="$_bad t[$j]=$g (truth $v)"
	j=$((j + 1))
done
if [ -z "$_bad" ]; then ok "$N"; else fail "$N" "$_bad"; fi

run calibrate --linear --no-normalize "$T/syn.txt"
N="noise-free synthetic camera recovered by --linear --no-normalize to 1e-4"
set -- $(sed -n 1p "$T/syn_truth.txt")
if [ "$rc" -eq 0 ] && relnear "$(yget "$T/out" intrinsics.alpha)" "$1" 1e-4 &&
   relnear "$(yget "$T/out" intrinsics.beta)" "$2" 1e-4 &&
   relnear "$(yget "$T/out" intrinsics.x0)" "$4" 1e-4; then ok "$N"
else fail "$N" "$(what), alpha $(yget "$T/out" intrinsics.alpha) beta $(yget "$T/out" intrinsics.beta) x0 $(yget "$T/out" intrinsics.x0)"; fi

run calibrate "$T/syn.txt"
N="noise-free synthetic camera, nonlinear: RMS ~0, kappa ~0, K exact"
set -- $(sed -n 1p "$T/syn_truth.txt")
if [ "$rc" -eq 0 ] && near "$(yget "$T/out" fit.rms_px)" 0 1e-5 &&
   near "$(yget "$T/out" distortion.coefficients.0)" 0 1e-6 &&
   relnear "$(yget "$T/out" intrinsics.alpha)" "$1" 1e-6; then ok "$N"
else fail "$N" "$(what), rms $(yget "$T/out" fit.rms_px) kappa1 $(yget "$T/out" distortion.coefficients.0) alpha $(yget "$T/out" intrinsics.alpha)"; fi

head -n 6 "$T/syn.txt" >"$T/six.txt"
run calibrate --linear "$T/six.txt"
N="exactly 6 noise-free points: accepted, camera recovered"
set -- $(sed -n 1p "$T/syn_truth.txt")
if [ "$rc" -eq 0 ] && relnear "$(yget "$T/out" intrinsics.alpha)" "$1" 1e-5 &&
   [ "$(yget "$T/out" fit.points)" = 6 ]; then ok "$N"
else fail "$N" "$(what), alpha $(yget "$T/out" intrinsics.alpha), points $(yget "$T/out" fit.points)"; fi

# Mirrored image y.
awk '/^#/ { next } { printf "%s %s %s %s %.6f\n", $1, $2, $3, $4, 576 - $5 }' "$SAMPLE" >"$T/mirror.txt"
run calibrate "$T/mirror.txt"
cp "$T/out" "$T/mirror.yaml"
N="mirrored y: exit 0, mirrored: true, warning on stderr, RMS still ~0.29"
mi=$(yget "$T/mirror.yaml" mirrored); r=$(yget "$T/mirror.yaml" fit.rms_px)
if [ "$rc" -eq 0 ] && [ "$mi" = true ] && grep -qi 'mirror' "$T/err" && between "$r" 0 0.32; then ok "$N"
else fail "$N" "$(what), mirrored=$mi rms=$r"; fi

N="mirrored y: beta carries the reflection (negative), alpha ~1005"
b=$(yget "$T/mirror.yaml" intrinsics.beta); a=$(yget "$T/mirror.yaml" intrinsics.alpha)
if between "$b" -1010 -990 && near "$a" 1005 5; then ok "$N"
else fail "$N" "alpha=$a beta=$b"; fi

run calibrate --linear "$T/mirror.txt"
cp "$T/out" "$T/mirlin.yaml"
N="mirrored y --linear: mirrored true, same RMS as the unmirrored linear fit"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/mirlin.yaml" mirrored)" = true ] &&
   relnear "$(yget "$T/mirlin.yaml" fit.rms_px)" "$(yget "$T/lin.yaml" fit.rms_px)" 1e-6; then ok "$N"
else fail "$N" "$(what), mirrored $(yget "$T/mirlin.yaml" mirrored), rms $(yget "$T/mirlin.yaml" fit.rms_px) vs $(yget "$T/lin.yaml" fit.rms_px)"; fi

pyc "mirrored y --linear: R proper, camera reproduces its M, RMS recomputes" "$T/mirlin.yaml" "$T/mirror.txt" <<'EOF'
d = load(args[0])
R = d["R"]; t = d["t"]; K = d["K"]; M = d["projection_matrix"]
KRt = matmul(K, [R[i] + [t[i]] for i in range(3)])
s = max(abs(v) for r in M for v in r)
e = max(abs(KRt[i][j] - M[i][j]) for i in range(3) for j in range(4))
rms, mx = reproj(M, points(args[1]))
if abs(det3(R) - 1) > 1e-12 or e > 1e-9 * s or rel(d["fit"]["rms_px"], rms) > 1e-6:
    err = "det R %.15g, |K[R|t]-M| %g, rms file %.9g recomputed %.9g" % (det3(R), e, d["fit"]["rms_px"], rms)
EOF

# Options.
run calibrate --zero-skew "$SAMPLE"
N="--zero-skew: theta exactly 90, K[0][1] = 0"
if [ "$rc" -eq 0 ] && near "$(yget "$T/out" intrinsics.theta_deg)" 90 1e-12 &&
   near "$(yget "$T/out" K.0.1)" 0 1e-9 && between "$(yget "$T/out" fit.rms_px)" 0.27 0.31; then ok "$N"
else fail "$N" "$(what), theta $(yget "$T/out" intrinsics.theta_deg), K01 $(yget "$T/out" K.0.1)"; fi

run calibrate --unit-aspect "$SAMPLE"
N="--unit-aspect: alpha = beta"
if [ "$rc" -eq 0 ] && relnear "$(yget "$T/out" intrinsics.alpha)" "$(yget "$T/out" intrinsics.beta)" 1e-12; then ok "$N"
else fail "$N" "$(what), alpha $(yget "$T/out" intrinsics.alpha) beta $(yget "$T/out" intrinsics.beta)"; fi

# Project decision: a refinement stopped by the iteration cap has not
# converged, so it is an error (exit 1, nothing on stdout) naming the
# reason, never a camera that looks like a success.
run calibrate --max-iter 1 "$SAMPLE"
N="--max-iter 1: non-convergence is an error that names the cap"
if [ "$rc" -eq 1 ] && [ ! -s "$T/out" ] && grep -q 'did not converge' "$T/err" &&
   grep -q 'max_iterations after 1 iterations' "$T/err"; then ok "$N"
else fail "$N" "$(what)"; fi
run calibrate --max-iter 20 "$SAMPLE"
N="--max-iter 20: enough for the sample; fit.iterations <= 20"
if [ "$rc" -eq 0 ] && between "$(yget "$T/out" fit.iterations)" 1 20; then ok "$N"
else fail "$N" "$(what), iterations $(yget "$T/out" fit.iterations)"; fi

run calibrate --image-size 768x576 --linear "$SAMPLE"
N="--image-size 768x576: image_size: [768, 576]"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/out" image_size.0)" = 768 ] && [ "$(yget "$T/out" image_size.1)" = 576 ]; then ok "$N"
else fail "$N" "$(what), image_size $(grep image_size "$T/out")"; fi

run calibrate --distortion brown "$SAMPLE"
N="--distortion brown: model brown, RMS < 0.35"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/out" distortion.model)" = brown ] && between "$(yget "$T/out" fit.rms_px)" 0 0.35; then ok "$N"
else fail "$N" "$(what), model $(yget "$T/out" distortion.model), rms $(yget "$T/out" fit.rms_px)"; fi

run calibrate --distortion brown --zero-skew --format opencv "$SAMPLE"
N="--distortion brown --zero-skew --format opencv: %YAML:1.0, camera_matrix as !!opencv-matrix"
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$T/out")" = "%YAML:1.0" ] &&
   grep -q 'camera_matrix' "$T/out" && grep -q 'opencv-matrix' "$T/out" &&
   grep -q 'distortion_coefficients' "$T/out"; then ok "$N"
else fail "$N" "$(what), first line '$(firstline "$T/out")'"; fi

run calibrate --distortion brown --zero-skew --format ros --image-size 768x576 --camera-name testcam "$SAMPLE"
N="--distortion brown --zero-skew --format ros: camera_info keys"
_miss=
for k in image_width image_height camera_name camera_matrix distortion_model distortion_coefficients rectification_matrix projection_matrix; do
	grep -q "^$k:" "$T/out" || _miss="$_miss $k"
done
if [ "$rc" -eq 0 ] && [ -z "$_miss" ] && grep -q '^image_width: 768' "$T/out" &&
   grep -q 'testcam' "$T/out"; then ok "$N"
else fail "$N" "$(what), missing:$_miss"; fi

run calibrate --linear --format opencv "$SAMPLE"
N="--linear --format opencv of a skewed camera: refused up front (usage), about skew"
expect_err "$N" 2 'skew.*without --linear'


run calibrate --zero-skew --format opencv "$SAMPLE"
N="--format opencv without --distortion: brown calibrated, and said so"
if [ "$rc" -eq 0 ] && grep -q 'calibrating with the brown model (what the layout holds)' "$T/err" &&
   [ "$(head -n 1 "$T/out")" = "%YAML:1.0" ]; then ok "$N"
else fail "$N" "$(what)"; fi

run calibrate --distortion fp --zero-skew --format opencv "$SAMPLE"
N="--format opencv with --distortion fp: refused up front (usage), naming fp and the options"
expect_err "$N" 2 'fp distortion.*--distortion brown'


run calibrate --linear --residuals "$T/res.txt" "$SAMPLE"
N="--residuals FILE: written, one line per point"
if [ "$rc" -eq 0 ] && [ -f "$T/res.txt" ] &&
   [ "$(grep -v '^#' "$T/res.txt" | grep -c .)" -ge "$NPTS" ] &&
   [ "$(grep -v '^#' "$T/res.txt" | grep -c .)" -le "$((NPTS + 1))" ] &&
   cmp -s "$T/out" "$T/lin.yaml"; then ok "$N"
else fail "$N" "$(what), lines $(grep -v '^#' "$T/res.txt" 2>/dev/null | grep -c .)"; fi

# ---------------------------------------------------------------------------
# Input errors.

run calibrate "$T/does-not-exist.txt"
expect_err "missing input file: exit 1, names the file" 1 'does-not-exist'

run calibrate "$T"
expect_err "a directory as input: exit 1" 1 ''

: >"$T/empty.txt"
run calibrate "$T/empty.txt"
expect_err "empty input: exit 1" 1 ''

printf '# only\n# comments\n\n' >"$T/onlyc.txt"
run calibrate "$T/onlyc.txt"
expect_err "only comments: exit 1" 1 ''

head -n 5 "$T/syn.txt" >"$T/five.txt"
run calibrate "$T/five.txt"
expect_err "5 points: refused (need 6)" 1 '6|few|points'

awk '$3 == 0' "$T/pts.txt" >"$T/plane.txt"
run calibrate "$T/plane.txt"
expect_err "coplanar points (one rig plane): refused, says coplanar" 1 'planar'

run calibrate --linear "$T/plane.txt"
expect_err "coplanar points with --linear: refused" 1 'planar'

# A tilted plane, not axis-aligned: X + 2Y + 3Z = 100.
awk '{ printf "%.17g %.17g %.17g %s %s\n", $1, $2, (100 - $1 - 2 * $2) / 3, $4, $5 }' "$T/syn.txt" >"$T/tilt.txt"
run calibrate "$T/tilt.txt"
expect_err "coplanar points on a tilted plane: refused, says coplanar" 1 'planar'

awk '{ printf "%d %d %d %s %s\n", NR, 2 * NR, 3 * NR, $4, $5 }' "$T/syn.txt" >"$T/line.txt"
run calibrate "$T/line.txt"
expect_err "collinear points: refused (exit 1), no crash" 1 ''

awk 'NR <= 10 { print "10 20 30 100 200" }' "$T/syn.txt" >"$T/dup.txt"
run calibrate "$T/dup.txt"
expect_err "one point repeated 10 times: refused (exit 1), no crash" 1 ''

# Malformed lines: the sample file with line 20 replaced.
badline() {	# badline NAME TEXT : $T/NAME.txt = sample with line 20 = TEXT
	awk -v s="$2" 'NR == 20 { print s; next } { print }' "$SAMPLE" >"$T/$1.txt"
}
badline nan "0.000000 20.000000 nan 375.4 250.4"
run calibrate "$T/nan.txt"
expect_err "NaN: refused with file:line" 1 'nan' 20 "$T/nan.txt"

badline nan2 "0.000000 20.000000 20.0 NAN 250.4"
run calibrate "$T/nan2.txt"
expect_err "NAN (upper case) in a pixel column: refused with file:line" 1 'nan' 20 "$T/nan2.txt"

badline inf "0.000000 20.000000 20.0 375.4 inf"
run calibrate "$T/inf.txt"
expect_err "inf: refused with file:line" 1 'inf' 20 "$T/inf.txt"

badline inf2 "0.000000 -Infinity 20.0 375.4 250.4"
run calibrate "$T/inf2.txt"
expect_err "-Infinity: refused with file:line" 1 'inf' 20 "$T/inf2.txt"

badline ovf "0.000000 1e400 20.0 375.4 250.4"
run calibrate "$T/ovf.txt"
expect_err "1e400 overflow: refused with file:line" 1 'overflow|range|large|inf' 20 "$T/ovf.txt"

badline word "0.000000 20.000000 abc 375.4 250.4"
run calibrate "$T/word.txt"
expect_err "not a number: refused with file:line" 1 'number|numeric|abc' 20 "$T/word.txt"

badline junk "0.000000 20.000000 20.5x 375.4 250.4"
run calibrate "$T/junk.txt"
expect_err "number with trailing junk (20.5x): refused with file:line" 1 '' 20 "$T/junk.txt"

badline four "0.000000 20.000000 20.0 375.4"
run calibrate "$T/four.txt"
expect_err "4 columns: refused with file:line, says column" 1 'column|field' 20 "$T/four.txt"

badline sixcol "0.000000 20.000000 20.0 375.4 250.4 1"
run calibrate "$T/sixcol.txt"
expect_err "6 columns: refused with file:line, says column" 1 'column|field' 20 "$T/sixcol.txt"

badline hdr "X Y Z x y"
run calibrate "$T/hdr.txt"
expect_err "header-like line in the middle: refused with file:line" 1 '' 20 "$T/hdr.txt"

{ echo "X Y Z x y"; echo "u v w p q"; cat "$T/pts.txt"; } >"$T/hdr2.txt"
run calibrate "$T/hdr2.txt"
expect_err "two header lines: the second refused at line 2" 1 '' 2 "$T/hdr2.txt"

runin "$T/nan.txt" calibrate
expect_err "error on stdin: named <stdin>:LINE" 1 '' 20 '<stdin>'

awk '{ printf "%s\r\n", $0 }' "$T/four.txt" >"$T/fourcrlf.txt"
run calibrate "$T/fourcrlf.txt"
expect_err "CRLF file, 4 columns: right line number" 1 'column|field' 20 "$T/fourcrlf.txt"

{ printf '#'; longstr 60000 y; cat "$T/four.txt"; } >"$T/longbad.txt"
run calibrate "$T/longbad.txt"
expect_err "error after a 60000-character line: right line number (21)" 1 'column|field' 21 "$T/longbad.txt"

{ cat "$T/pts.txt"; echo "1 2 3 4 nan"; } >"$T/lastbad.txt"
run calibrate "$T/lastbad.txt"
expect_err "error on the last line: still refused (no partial result)" 1 'nan' "$((NPTS + 1))" "$T/lastbad.txt"

# ---------------------------------------------------------------------------
# Output files and write errors.

run calibrate -o "$T/no/such/dir/cam.yaml" "$SAMPLE"
expect_err "-o into a directory that does not exist: exit 1" 1 ''

printf 'precious\n' >"$T/keep.yaml"
cp "$T/keep.yaml" "$T/keep.orig"
run calibrate -o "$T/keep.yaml" "$T/nan.txt"
N="-o onto an existing file, malformed input: file untouched"
if [ "$rc" -eq 1 ] && cmp -s "$T/keep.yaml" "$T/keep.orig" && [ ! -s "$T/out" ]; then ok "$N"
else fail "$N" "$(what), file now '$(firstline "$T/keep.yaml")'"; fi

run calibrate -o "$T/keep.yaml" "$T/plane.txt"
N="-o onto an existing file, coplanar input: file untouched"
if [ "$rc" -eq 1 ] && cmp -s "$T/keep.yaml" "$T/keep.orig"; then ok "$N"
else fail "$N" "$(what), file now '$(firstline "$T/keep.yaml")'"; fi

run calibrate -o "$T/new.yaml" "$T/lastbad.txt"
N="-o FILE on failure: no file created"
if [ "$rc" -eq 1 ] && [ ! -e "$T/new.yaml" ]; then ok "$N"
else fail "$N" "$(what), exists: $([ -e "$T/new.yaml" ] && echo yes || echo no)"; fi

run calibrate --max-iter zz -o "$T/keep.yaml" "$SAMPLE"
N="-o onto an existing file, usage error: exit 2, file untouched"
if [ "$rc" -eq 2 ] && cmp -s "$T/keep.yaml" "$T/keep.orig"; then ok "$N"
else fail "$N" "$(what)"; fi

if [ -c /dev/full ]; then
	$CAMCAL_WRAP "$CAMCAL" calibrate "$SAMPLE" >/dev/full 2>"$T/err"
	rc=$?
	N="stdout to /dev/full: exit 1 with a message"
	if [ "$rc" -eq 1 ] && [ -s "$T/err" ]; then ok "$N"; else fail "$N" "$(what)"; fi

	$CAMCAL_WRAP "$CAMCAL" calibrate --help >/dev/full 2>"$T/err"
	rc=$?
	N="calibrate --help to /dev/full: exit 1"
	if [ "$rc" -eq 1 ]; then ok "$N"; else fail "$N" "$(what)"; fi
else
	skip "stdout to /dev/full: exit 1 with a message" "no /dev/full"
fi

# -o onto a full device.  Never aim -o at the real /dev/full when /dev is
# writable (root): a tool that writes a temporary file and renames it over
# the target would replace the system's device node.  Use a private node.
FULL=
if mknod "$T/full" c 1 7 2>/dev/null && [ -c "$T/full" ] &&
   ! (echo x >"$T/full") 2>/dev/null; then
	FULL=$T/full
elif [ -c /dev/full ] && [ ! -w /dev ]; then
	FULL=/dev/full
fi
N="-o onto a full device: exit 1 with a message, device not replaced"
if [ -n "$FULL" ]; then
	run calibrate -o "$FULL" "$SAMPLE"
	if [ "$rc" -eq 1 ] && [ -s "$T/err" ] && [ -c "$FULL" ]; then ok "$N"
	else fail "$N" "$(what), $FULL still a character device: $([ -c "$FULL" ] && echo yes || echo "no, now: $(ls -l "$FULL")")"; fi
else
	skip "$N" "cannot make a private full device"
fi

# -o /dev/stdout, made safe: a private link like /dev/stdout's.  A tool
# that renames a temporary file over the target replaces the link (and, as
# root, would replace the system's /dev/stdout).
if [ -e /proc/self/fd/1 ]; then
	ln -s /proc/self/fd/1 "$T/stdout-link"
	run calibrate --linear -o "$T/stdout-link" "$SAMPLE"
	N="-o a link to /proc/self/fd/1 (like /dev/stdout): writes stdout, link kept"
	if [ "$rc" -eq 0 ] && [ -L "$T/stdout-link" ] && cmp -s "$T/out" "$T/lin.yaml"; then ok "$N"
	else fail "$N" "$(what), stdout bytes $(wc -c <"$T/out" | tr -d ' '), still a symlink: $([ -L "$T/stdout-link" ] && echo yes || echo "no, now: $(ls -l "$T/stdout-link" | cut -c 1-60)")"; fi
fi

$CAMCAL_WRAP "$CAMCAL" calibrate "$SAMPLE" >&- 2>"$T/err"
rc=$?
N="closed stdout: exit 1"
if [ "$rc" -eq 1 ] && [ -s "$T/err" ]; then ok "$N"; else fail "$N" "$(what)"; fi

# ---------------------------------------------------------------------------
# Batch (-O DIR).

mkdir "$T/in" "$T/batch"
cp "$SAMPLE" "$T/in/a.txt"
cp "$T/nan.txt" "$T/in/b.txt"
cp "$T/commas.txt" "$T/in/c.csv"
cp "$T/syn.txt" "$T/in/d"
run calibrate -O "$T/batch" "$T/in/a.txt" "$T/in/b.txt" "$T/in/c.csv" "$T/in/d"
cp "$T/out" "$T/batch.out"
cp "$T/err" "$T/batch.err"
N="batch with one bad file: exit 1, good outputs written, none for the bad one"
if [ "$rc" -eq 1 ] && [ -s "$T/batch/a.yaml" ] && [ -s "$T/batch/c.yaml" ] &&
   [ -s "$T/batch/d.yaml" ] && [ ! -e "$T/batch/b.yaml" ]; then ok "$N"
else fail "$N" "$(what), directory: $(ls -A "$T/batch" | tr '\n' ' ')"; fi

N="batch: outputs equal the single-file runs"
if cmp -s "$T/batch/a.yaml" "$T/ref.yaml" && cmp -s "$T/batch/c.yaml" "$T/ref.yaml"; then ok "$N"
else fail "$N" "a.yaml same: $(cmp -s "$T/batch/a.yaml" "$T/ref.yaml" && echo yes || echo no), c.yaml same: $(cmp -s "$T/batch/c.yaml" "$T/ref.yaml" && echo yes || echo no)"; fi

N="batch: the bad file's error on stderr with file:line"
if grep -q "^camcal: $T/in/b.txt:20:" "$T/batch.err"; then ok "$N"
else fail "$N" "stderr: '$(tr '\n' '|' <"$T/batch.err" | cut -c 1-300)'"; fi

N="batch: tab-separated header and one line per file, 9 columns, status ok/failed"
_bd=$(awk -F '\t' -v a="$T/in/a.txt" -v b="$T/in/b.txt" -v c="$T/in/c.csv" -v d="$T/in/d" '
	NR == 1 {
		if (NF != 9 || $1 != "file" || $2 != "points" || $3 != "rms_px" || $4 != "max_px" ||
		    $5 != "fx" || $6 != "fy" || $7 != "cx" || $8 != "cy" || $9 != "status")
			print "header: " $0
		next
	}
	{
		if (NF != 9) print "line " NR " has " NF " fields: " $0
		st[$1] = $9; pts[$1] = $2
	}
	END {
		if (NR != 5) print NR " lines (want 5)"
		if (st[a] != "ok" || st[c] != "ok" || st[d] != "ok" || st[b] != "failed")
			print "status a=" st[a] " b=" st[b] " c=" st[c] " d=" st[d]
		if (pts[a] != 507 || pts[d] != 60) print "points a=" pts[a] " d=" pts[d]
	}' "$T/batch.out")
if [ -z "$_bd" ]; then ok "$N"; else fail "$N" "$(echo "$_bd" | tr '\n' ';' | cut -c 1-300)"; fi

N="batch: summary figures agree with the YAML files"
_row=$(awk -F '\t' -v a="$T/in/a.txt" '$1 == a' "$T/batch.out")
_rms=$(echo "$_row" | cut -f 3); _fx=$(echo "$_row" | cut -f 5); _cy=$(echo "$_row" | cut -f 8)
if relnear "$_rms" "$(yget "$T/ref.yaml" fit.rms_px)" 1e-4 &&
   relnear "$_fx" "$(yget "$T/ref.yaml" K.0.0)" 1e-6 &&
   relnear "$_cy" "$(yget "$T/ref.yaml" K.1.2)" 1e-6; then ok "$N"
else fail "$N" "row '$_row' vs rms $(yget "$T/ref.yaml" fit.rms_px) fx $(yget "$T/ref.yaml" K.0.0) cy $(yget "$T/ref.yaml" K.1.2)"; fi

mkdir "$T/batch2"
run calibrate --linear -O "$T/batch2" "$T/in/a.txt" "$T/in/d"
N="batch, all good: exit 0, stderr empty, 3 lines"
if [ "$rc" -eq 0 ] && [ ! -s "$T/err" ] && [ "$(wc -l <"$T/out" | tr -d ' ')" = 3 ] &&
   cmp -s "$T/batch2/a.yaml" "$T/lin.yaml"; then ok "$N"
else fail "$N" "$(what), lines $(wc -l <"$T/out" | tr -d ' ')"; fi

run calibrate -O "$T/no/such/dir" "$T/in/a.txt"
N="batch into a missing directory: refused before any work, nothing created"
expect_err "$N" 1 "$T/no/such/dir: .*(no such|not a) directory"
[ -e "$T/no" ] && fail "$N: $T/no was created" "exists"

# ---------------------------------------------------------------------------
# decompose, project, info, convert.

awk '/^projection_matrix:/ { s = $0; sub(/^[^:]*: */, "", s); gsub(/\[|\]/, "", s);
	n = split(s, v, ","); for (i = 1; i <= 12; i++) printf "%s%s", v[i], (i % 4 ? " " : "\n") }' \
	"$TRUTH" >"$T/M.txt"
run decompose "$T/M.txt"
N="decompose the truth projection matrix: K = truth"
if [ "$rc" -eq 0 ] && near "$(yget "$T/out" intrinsics.alpha)" 1005 1e-6 &&
     near "$(yget "$T/out" intrinsics.beta)" 1000 1e-6 &&
     near "$(yget "$T/out" intrinsics.x0)" 390 1e-6 && near "$(yget "$T/out" intrinsics.y0)" 280 1e-6; then ok "$N"
else fail "$N" "$(what), alpha $(yget "$T/out" intrinsics.alpha)"; fi

awk '{ print $1, $2, $3 }' "$T/syn.txt" >"$T/syn3.txt"
run project "$T/syn.yaml" "$T/syn3.txt"
N="project through the synthetic camera: one line per point, pixels reproduced"
if [ "$rc" -eq 0 ] && [ "$(grep -v '^#' "$T/out" | grep -c .)" = 60 ] &&
     paste "$T/syn.txt" "$T/out" | awk '{ n = NF; if (($4 - $(n-1))^2 + ($5 - $n)^2 > 1e-8) bad = 1 } END { exit bad }'; then ok "$N"
else fail "$N" "$(what), stdout '$(firstline "$T/out")'"; fi

run info "$T/lin.yaml"
N="info CAMERA: format, K's entries as in the file, no distortion, no size"
_fx=$(awk '$1 == "fx:" { print $2 }' "$T/out")
if [ "$rc" -eq 0 ] && [ ! -s "$T/err" ] && grep -qx 'format: camcal' "$T/out" &&
   near "$_fx" "$(yget "$T/lin.yaml" K.0.0)" 1e-9 &&
   grep -qx 'distortion model: none' "$T/out" && grep -qx 'image size: unknown' "$T/out" &&
   grep -q '^field of view: needs the image size' "$T/out"; then ok "$N"
else fail "$N" "$(what), fx '$_fx', stdout '$(tr '\n' '|' <"$T/out" | cut -c 1-200)'"; fi

run calibrate --distortion brown --zero-skew -o "$T/brown.yaml" "$SAMPLE"
run convert --format opencv "$T/brown.yaml"
N="convert --format opencv of a brown zero-skew camera"
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$T/out")" = "%YAML:1.0" ] && grep -q camera_matrix "$T/out"; then ok "$N"
else fail "$N" "$(what), first line '$(firstline "$T/out")'"; fi

run convert --format camcal "$T/ref.yaml"
N="convert --format camcal reads its own file back (same K)"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/out" K.0.0)" = "$(yget "$T/ref.yaml" K.0.0)" ] &&
     [ "$(yget "$T/out" distortion.coefficients.1)" = "$(yget "$T/ref.yaml" distortion.coefficients.1)" ]; then ok "$N"
else fail "$N" "$(what)"; fi

run convert --format ros "$T/ref.yaml"
N="convert an fp camera to ros: refused (convert keeps the model), naming fp"
expect_err "$N" 1 'fp distortion.*recalibrate'


# ---------------------------------------------------------------------------
# Several views (--joint) and affine cameras (--model affine).

# board VIEW AX AY TZ: a noise-free 10 x 7 board (30 mm) seen by the camera
# alpha 820, beta 818, x0 330, y0 245, rotated AX about x then AY about y
# (degrees) and pushed TZ mm away, the board centre on the optical axis.
board() {
	awk -v ax="$2" -v ay="$3" -v tz="$4" 'BEGIN {
		pi = 3.14159265358979; a = ax * pi / 180; b = ay * pi / 180
		# R = Ry(b) Rx(a)
		r11 = cos(b); r12 = sin(b) * sin(a); r13 = sin(b) * cos(a)
		r21 = 0;      r22 = cos(a);          r23 = -sin(a)
		r31 = -sin(b); r32 = cos(b) * sin(a); r33 = cos(b) * cos(a)
		cx = 135; cy = 90
		t1 = -(r11 * cx + r12 * cy); t2 = -(r21 * cx + r22 * cy)
		t3 = tz - (r31 * cx + r32 * cy)
		for (j = 0; j < 70; j++) {
			X = 30 * (j % 10); Y = 30 * int(j / 10)
			x = r11 * X + r12 * Y + t1; y = r21 * X + r22 * Y + t2
			z = r31 * X + r32 * Y + t3
			printf "%.10g %.10g 0 %.12f %.12f\n", X, Y,
			    820 * x / z + 330, 818 * y / z + 245
		}
	}' > "$1"
}
board "$T/v1.txt" 25 0 600
board "$T/v2.txt" 0 30 650
board "$T/v3.txt" -20 -25 700
board "$T/v4.txt" 15 20 550

run calibrate --joint --distortion brown --radial 0 --zero-skew "$T/v1.txt" "$T/v2.txt" "$T/v3.txt" "$T/v4.txt"
N="--joint: 4 noise-free board views recover K to 1e-6"
if [ "$rc" -eq 0 ] && relnear "$(yget "$T/out" intrinsics.alpha)" 820 1e-6 &&
   relnear "$(yget "$T/out" intrinsics.beta)" 818 1e-6 &&
   relnear "$(yget "$T/out" intrinsics.x0)" 330 1e-6 &&
   relnear "$(yget "$T/out" intrinsics.y0)" 245 1e-6; then ok "$N"
else fail "$N" "$(what) alpha $(yget "$T/out" intrinsics.alpha)"; fi
N="--joint: a views list, one entry per file, planar, with its pose"
if [ "$rc" -eq 0 ] && [ "$(grep -c '^- name: ' "$T/out")" -eq 4 ] &&
   [ "$(grep -c '^  planar: true' "$T/out")" -eq 4 ] &&
   grep -q "^- name: $T/v3.txt" "$T/out" && [ "$(grep -c '^  rvec: ' "$T/out")" -eq 4 ]; then ok "$N"
else fail "$N" "$(what)"; fi

run calibrate --joint "$T/v1.txt" "$T/v2.txt"
N="--joint: two board views are too few without --zero-skew"
if [ "$rc" -eq 1 ] && grep -q '3 or more' "$T/err" && [ ! -s "$T/out" ]; then ok "$N"
else fail "$N" "$(what)"; fi

run calibrate "$T/v1.txt"
N="one board view alone: refused, pointing to --joint"
if [ "$rc" -eq 1 ] && grep -q -- '--joint' "$T/err"; then ok "$N"
else fail "$N" "$(what)"; fi

run calibrate --joint -O "$T" "$T/v1.txt"
N="--joint with -O: usage error"
if [ "$rc" -eq 2 ]; then ok "$N"; else fail "$N" "$(what)"; fi

run calibrate --model affine -o "$T/aff.yaml" "$SAMPLE"
N="--model affine: model affine, its matrix and both weak-perspective forms"
if [ "$rc" -eq 0 ] && grep -q '^model: affine$' "$T/aff.yaml" &&
   grep -q '^affine_matrix:' "$T/aff.yaml" && grep -q '^weak_perspective:' "$T/aff.yaml" &&
   grep -q '^weak_perspective_alt:' "$T/aff.yaml"; then ok "$N"
else fail "$N" "$(what)"; fi
awk '!/^#/ && NF { $3 = 0; print }' "$SAMPLE" >"$T/flat.txt"
run calibrate --model affine "$T/flat.txt"
expect_err "--model affine on coplanar points: exit 1, no --joint advice (affine refuses it)" 1 'coplanar'
if grep -q -- '--joint' "$T/err"; then fail "affine coplanar: no --joint hint" "$(firstline "$T/err")"
else ok "affine coplanar: no --joint hint"; fi
run convert --format camcal "$T/aff.yaml"
N="affine camera file: read back and written again byte for byte"
if [ "$rc" -eq 0 ] && cmp -s "$T/out" "$T/aff.yaml"; then ok "$N"; else fail "$N" "$(what)"; fi
run convert --format opencv "$T/aff.yaml"
N="affine camera to OpenCV: refused with a reason"
if [ "$rc" -eq 1 ] && grep -qi 'affine' "$T/err" && [ ! -s "$T/out" ]; then ok "$N"
else fail "$N" "$(what)"; fi
printf '0 0 0\n100 100 100\n' > "$T/p3.txt"
run project "$T/aff.yaml" "$T/p3.txt"
N="project through an affine camera: two lines of x y"
if [ "$rc" -eq 0 ] && [ "$(awk 'NF == 2' "$T/out" | wc -l)" -eq 2 ]; then ok "$N"
else fail "$N" "$(what)"; fi

# ---------------------------------------------------------------------------
# The options not exercised above, one case each.

run calibrate --distortion brown --tangential "$SAMPLE"
N="--tangential: p1, p2 refined (nonzero) and their sigmas reported"
if [ "$rc" -eq 0 ] && grep -q '^  p1: ' "$T/out" && grep -q '^  p2: ' "$T/out" &&
   [ "$(yget "$T/out" distortion.coefficients.2)" != 0 ]; then ok "$N"
else fail "$N" "$(what)"; fi

run calibrate --linear "$SAMPLE"
cp "$T/out" "$T/lin.yaml"
run calibrate --fix-center "$SAMPLE"
N="--fix-center: x0, y0 exactly the linear estimate's, no sigma for them"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/out" intrinsics.x0)" = "$(yget "$T/lin.yaml" intrinsics.x0)" ] &&
   [ "$(yget "$T/out" intrinsics.y0)" = "$(yget "$T/lin.yaml" intrinsics.y0)" ] &&
   ! grep -q '^  x0: ' "$(sed -n '/^uncertainty:/,/^[a-z]/p' "$T/out" > "$T/unc"; echo "$T/unc")"; then ok "$N"
else fail "$N" "$(what)"; fi

run calibrate --ftol 1e-3 --gtol 1e-3 --xtol 1e-3 "$SAMPLE"
N="loose --ftol/--gtol/--xtol stop earlier than the defaults"
it_loose=$(yget "$T/out" fit.iterations)
run calibrate "$SAMPLE"
if [ -n "$it_loose" ] && [ "$it_loose" -lt "$(yget "$T/out" fit.iterations)" ]; then ok "$N"
else fail "$N" "iterations $it_loose vs $(yget "$T/out" fit.iterations)"; fi

run calibrate --distortion brown --zero-skew --image-size 768x576 --format ros --camera-name left_cam "$SAMPLE"
N="--camera-name: the ROS camera_name"
if [ "$rc" -eq 0 ] && grep -q '^camera_name: left_cam$' "$T/out"; then ok "$N"
else fail "$N" "$(what)"; fi

run calibrate --image-size 768x576 --plot "$T/p.svg" -o "$T/pc.yaml" "$SAMPLE"
N="--plot: an SVG with the RMS in its title and one circle per point"
if [ "$rc" -eq 0 ] && grep -q '<svg' "$T/p.svg" && grep -q 'RMS' "$T/p.svg" &&
   [ "$(grep -o '<circle' "$T/p.svg" | wc -l)" -ge 507 ]; then ok "$N"
else fail "$N" "$(what)"; fi

# 50 gross outliers (40 px) on the sample
awk '!/^#/ { n++; if (n % 10 == 0) $4 += 40; print }' "$SAMPLE" > "$T/outl.txt"
run calibrate --reject 4 -v "$T/outl.txt"
N="--reject 4: the 50 displaced points rejected, listed in fit.rejected and on stderr"
if [ "$rc" -eq 0 ] && [ "$(sed -n 's/^  rejected: \[\(.*\)\]$/\1/p' "$T/out" | tr ',' '\n' | grep -c .)" -eq 50 ] &&
   grep -q 'rejected 50 points' "$T/err" && between "$(yget "$T/out" fit.rms_px)" 0 0.32; then ok "$N"
else fail "$N" "$(what)"; fi

run calibrate --ransac --seed 7 --ransac-threshold 3 "$T/outl.txt"
cp "$T/out" "$T/r7.yaml"
run calibrate --ransac --seed 7 --ransac-threshold 3 "$T/outl.txt"
N="--ransac --seed: deterministic; the outliers rejected"
if [ "$rc" -eq 0 ] && cmp -s "$T/out" "$T/r7.yaml" && grep -q '^  ransac_iterations: ' "$T/out" &&
   between "$(yget "$T/out" fit.rms_px)" 0 0.32; then ok "$N"
else fail "$N" "$(what)"; fi

# 4 points in 5 moved 40-110 px (80% outliers): 20000 samples, a few
# tenths of a second, so that a terminal would get RANSAC's progress line.
awk '!/^#/ && NF { n++; if (n % 5) { a = n * 2.39996; d = 40 + (n * 37) % 70
	$4 += d * cos(a); $5 += d * sin(a) } print }' "$SAMPLE" > "$T/outl80.txt"
run calibrate --ransac -o "$T/r80.yaml" "$T/outl80.txt"
N="--ransac, stderr not a terminal: no progress line on it"
if ! crashed && ! grep -q 'RANSAC: samples' "$T/err" &&
   tr -d '\r\033' <"$T/err" | cmp -s - "$T/err"; then ok "$N"
else fail "$N" "$(what)"; fi

# 4 points in 5 replaced by random pixels: the default seed's best consensus
# was one face of the box and 2 stray points, a camera 2.7 times off at 16
# degrees of skew with exit 0.  Either the camera (alpha near the sample's
# 1006, if another awk draws other numbers) or a refusal naming the plane.
awk 'BEGIN { srand(3) } !/^#/ && NF { if (rand() < 0.8)
	printf "%s %s %s %.6f %.6f\n", $1, $2, $3, rand() * 768, rand() * 576
	else print }' "$SAMPLE" > "$T/rand80.txt"
run calibrate --ransac "$T/rand80.txt"
N="--ransac, consensus a plane and 2 points: refused, never a wrong camera"
a=$(yget "$T/out" intrinsics.alpha)
if [ "$rc" -eq 1 ] && grep -q 'is a plane and' "$T/err"; then ok "$N"
elif [ "$rc" -eq 0 ] && awk -v a="$a" 'BEGIN { exit !(a > 990 && a < 1020) }'; then ok "$N"
else fail "$N" "$(what) alpha '$a'"; fi

N="--ransac on a terminal: a progress line, cleared at the end"
if script -qc true /dev/null >/dev/null 2>&1 </dev/null; then
	script -qc "$CAMCAL_WRAP $CAMCAL calibrate --ransac -o $T/r80t.yaml $T/outl80.txt" \
		/dev/null >"$T/tty" 2>&1 </dev/null
	if grep -q 'RANSAC: samples [0-9]*/20000' "$T/tty" &&
	   ! tr '\r' '\n' <"$T/tty" | tail -n 1 | grep -q RANSAC; then ok "$N"
	else fail "$N" "$(tr '\r' '\n' <"$T/tty" | tail -n 2 | head -n 1)"; fi
else
	skip "$N" "no util-linux script(1) for a pseudo-terminal"
fi

run calibrate --loss cauchy --loss-scale 2 "$T/outl.txt"
N="--loss cauchy --loss-scale 2: the scale recorded, K near the truth"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/out" fit.loss_scale_px)" = 2 ] &&
   [ "$(yget "$T/out" fit.loss)" = cauchy ] &&
   between "$(yget "$T/out" intrinsics.alpha)" 1000 1012; then ok "$N"
else fail "$N" "$(what) alpha $(yget "$T/out" intrinsics.alpha)"; fi

run calibrate --distortion brown --zero-skew --image-size 768x576 -o "$T/b.yaml" "$SAMPLE"
run info --sensor 6.4x4.8 "$T/b.yaml"
N="info --sensor: focal length in mm (fx 1006.5 px on 768 px over 6.4 mm: 8.39 mm)"
if [ "$rc" -eq 0 ] && grep -Eq 'focal length.*8\.3[89]' "$T/out"; then ok "$N"
else fail "$N" "$(what) $(grep -i focal "$T/out")"; fi

# ---------------------------------------------------------------------------
# The lens models: rational, thin prism, tilt, fisheye.

run calibrate --distortion rational --zero-skew "$SAMPLE"
N="--distortion rational: model rational, 8 coefficients, RMS no worse than brown's 0.29"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/out" distortion.model)" = rational ] &&
   [ "$(yget "$T/out" distortion.coefficients)" = "#8" ] &&
   between "$(yget "$T/out" fit.rms_px)" 0 0.2881; then ok "$N"
else fail "$N" "$(what) model $(yget "$T/out" distortion.model) n $(yget "$T/out" distortion.coefficients) rms $(yget "$T/out" fit.rms_px)"; fi
cp "$T/out" "$T/rat.yaml"

run calibrate --distortion rational --thin-prism --tilt --zero-skew --image-size 768x576 -o "$T/rat14.yaml" "$SAMPLE"
N="--thin-prism --tilt: 14 coefficients, info names tau_x"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/rat14.yaml" distortion.coefficients)" = "#14" ] &&
   "$CAMCAL" info "$T/rat14.yaml" | grep -q ' tau_x='; then ok "$N"
else fail "$N" "$(what) n $(yget "$T/rat14.yaml" distortion.coefficients)"; fi

run calibrate --distortion brown --radial 3 --tangential --fix k3,p1 "$SAMPLE"
N="--fix k3,p1: those stay exactly 0 and have no sigma, p2 is refined"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/out" distortion.coefficients.4)" = 0 ] &&
   [ "$(yget "$T/out" distortion.coefficients.2)" = 0 ] &&
   [ "$(yget "$T/out" distortion.coefficients.3)" != 0 ] &&
   [ -z "$(yget "$T/out" uncertainty.k3)" ] && [ -n "$(yget "$T/out" uncertainty.p2)" ]; then ok "$N"
else fail "$N" "$(what) $(grep coefficients "$T/out")"; fi

run calibrate --fix k9 "$SAMPLE"
expect_err "--fix k9: exit 2, the model has no such coefficient" 2 'k9'
# a term the run does not refine: fixing it would change nothing (was exit 0)
run calibrate --distortion brown --fix k5 "$SAMPLE"
expect_err "--distortion brown --fix k5: exit 2 (always 0)" 2 'fixing k5 changes nothing'
run calibrate --distortion brown --fix s1 "$SAMPLE"
expect_err "--distortion brown --fix s1 without --thin-prism: exit 2" 2 'fixing s1 changes nothing'
run calibrate --distortion brown --fix tau_x "$SAMPLE"
expect_err "--distortion brown --fix tau_x without --tilt: exit 2" 2 'fixing tau_x changes nothing'
run calibrate --distortion brown --radial 1 --fix k2 "$SAMPLE"
expect_err "--radial 1 --fix k2: exit 2" 2 'fixing k2 changes nothing'
run calibrate --distortion fp --radial 0 --fix kappa1 "$SAMPLE"
expect_err "--distortion fp --radial 0 --fix kappa1: exit 2" 2 'fixing kappa1 changes nothing'
run calibrate --distortion fisheye --tangential "$SAMPLE"
expect_err "--distortion fisheye --tangential: exit 2" 2 'tangential'
run calibrate --thin-prism "$SAMPLE"
expect_err "--thin-prism with fp: exit 2" 2 'thin-prism'
run calibrate --distortion fisheye --linear "$SAMPLE"
expect_err "--distortion fisheye --linear: exit 2 (the DLT)" 2 'fisheye'
run calibrate --distortion brown --radial 4 "$SAMPLE"
expect_err "--radial 4 with brown: exit 2" 2 'radial'
run calibrate --distortion kb8 "$SAMPLE"
expect_err "--distortion kb8: exit 2" 2 'distortion'

run convert --format opencv "$T/rat14.yaml"
N="a 14-term camera in OpenCV's layout: a 1 x 14 vector"
if [ "$rc" -eq 0 ] && grep -q 'cols: 14' "$T/out"; then ok "$N"
else fail "$N" "$(what)"; fi
cp "$T/out" "$T/rat14.cv.yaml"
run convert --format camcal "$T/rat14.cv.yaml"
cp "$T/out" "$T/rat14.back.yaml"
run convert --format opencv "$T/rat14.back.yaml"
N="OpenCV 14 -> camcal -> OpenCV: the same bytes"
if [ "$rc" -eq 0 ] && cmp -s "$T/out" "$T/rat14.cv.yaml"; then ok "$N"
else fail "$N" "$(what)"; fi
run convert --format ros "$T/rat14.yaml"
expect_err "thin prism and tilt in ROS: refused, exit 1" 1 'thin-prism or tilt'
run calibrate --distortion rational --zero-skew --image-size 768x576 --format ros "$SAMPLE"
N="rational in ROS: rational_polynomial with 8 coefficients"
if [ "$rc" -eq 0 ] && grep -q '^distortion_model: rational_polynomial' "$T/out" &&
   grep -A2 '^distortion_coefficients' "$T/out" | grep -q 'cols: 8'; then ok "$N"
else fail "$N" "$(what)"; fi
run info "$T/rat.yaml"
N="info of a rational camera: each coefficient by name, where it folds"
if [ "$rc" -eq 0 ] && grep -q ' k6=' "$T/out" && grep -q 'valid to (normalised radius)' "$T/out"; then ok "$N"
else fail "$N" "$(what) $(grep distortion "$T/out")"; fi

# A fisheye camera (190 degrees), its points projected by camcal itself,
# calibrated back: the camera to 1e-6 (project prints 12 digits).
cat >"$T/fe.yaml" <<'EOF2'
camcal: 1
model: perspective
image_size: [1280, 1024]
K:
- [400, 0, 641.5]
- [0, 401, 509.25]
- [0, 0, 1]
intrinsics: {alpha: 400, beta: 401, theta_deg: 90, x0: 641.5, y0: 509.25}
R:
- [1, 0, 0]
- [0, 1, 0]
- [0, 0, 1]
t: [0.1, -0.2, 0.3]
distortion: {model: fisheye, coefficients: [-0.02, 0.003, -0.0004, 0.00002]}
EOF2
awk 'BEGIN { srand(7); pi = atan2(0, -1)
	for (i = 0; i < 400; i++) {
		c = 1 - rand() * (1 - cos(95 * pi / 180)); th = atan2(sqrt(1 - c * c), c)
		ph = 2 * pi * rand(); d = 1 + 2 * rand()
		printf "%.12g %.12g %.12g\n", d * sin(th) * cos(ph) - 0.1, d * sin(th) * sin(ph) + 0.2, d * cos(th) - 0.3
	} }' >"$T/fe3.txt"
run project "$T/fe.yaml" "$T/fe3.txt"
N="project through a 190-degree fisheye: every point, past 90 degrees too"
if [ "$rc" -eq 0 ] && [ "$(wc -l <"$T/out" | tr -d ' ')" = 400 ]; then ok "$N"
else fail "$N" "$(what)"; fi
paste -d ' ' "$T/fe3.txt" "$T/out" >"$T/fe.txt"
run calibrate --distortion fisheye --zero-skew --image-size 1280x1024 -o "$T/fe.cal.yaml" "$T/fe.txt"
N="--distortion fisheye on a 190-degree rig: the camera back to 1e-6"
if [ "$rc" -eq 0 ] && relnear "$(yget "$T/fe.cal.yaml" intrinsics.alpha)" 400 1e-6 &&
   relnear "$(yget "$T/fe.cal.yaml" intrinsics.y0)" 509.25 1e-6 &&
   near "$(yget "$T/fe.cal.yaml" distortion.coefficients.0)" -0.02 1e-6 &&
   [ "$(yget "$T/fe.cal.yaml" distortion.model)" = fisheye ]; then ok "$N"
else fail "$N" "$(what) alpha $(yget "$T/fe.cal.yaml" intrinsics.alpha) k1 $(yget "$T/fe.cal.yaml" distortion.coefficients.0)"; fi
run convert --format opencv "$T/fe.cal.yaml"
N="fisheye in OpenCV's layout: fisheye_model 1 and a 4 x 1 vector"
if [ "$rc" -eq 0 ] && grep -q '^fisheye_model: 1' "$T/out" &&
   grep -A2 '^distortion_coefficients' "$T/out" | grep -q 'rows: 4'; then ok "$N"
else fail "$N" "$(what)"; fi
cp "$T/out" "$T/fe.cv.yaml"
run convert --format camcal "$T/fe.cv.yaml"
N="OpenCV fisheye -> camcal: read as fisheye, not plumb_bob"
if [ "$rc" -eq 0 ] && [ "$(yget "$T/out" distortion.model)" = fisheye ]; then ok "$N"
else fail "$N" "$(what) $(yget "$T/out" distortion.model)"; fi
run convert --format ros "$T/fe.cal.yaml"
N="fisheye in ROS: equidistant"
if [ "$rc" -eq 0 ] && grep -q '^distortion_model: equidistant' "$T/out"; then ok "$N"
else fail "$N" "$(what)"; fi
run info "$T/fe.cal.yaml"
N="info of a 190-degree fisheye: fields of view through the lens past 180 degrees"
if [ "$rc" -eq 0 ] && between "$(sed -n 's/^diagonal fov (deg): //p' "$T/out")" 180 360 &&
   grep -q 'valid to (deg off axis)' "$T/out"; then ok "$N"
else fail "$N" "$(what) $(grep fov "$T/out")"; fi

# ---------------------------------------------------------------------------
# project --sigma: each pixel's 1-sigma ellipse from the kept covariance.
grep -v '^#' "$SAMPLE" | awk 'NR % 50 == 1 { print $1, $2, $3 }' >"$T/sg.pts"
run calibrate -o "$T/sg.yaml" "$SAMPLE"
run project "$T/sg.yaml" "$T/sg.pts"
cp "$T/out" "$T/sg.plain"
run project --sigma "$T/sg.yaml" "$T/sg.pts"
N="project --sigma: x y sx sy rho, the pixel as without it, sigma > 0, |rho| <= 1"
if [ "$rc" -eq 0 ] && [ ! -s "$T/err" ] &&
   [ "$(wc -l <"$T/out")" -eq "$(wc -l <"$T/sg.pts")" ] &&
   awk '{ print $1, $2 }' "$T/out" | cmp -s - "$T/sg.plain" &&
   awk 'NF != 5 || !($3 > 0) || !($4 > 0) || $5 > 1 || $5 < -1 { bad = 1 } END { exit bad }' "$T/out"
then ok "$N"; else fail "$N" "$(what) $(firstline "$T/out")"; fi
N="project --sigma: 1-sigma below the fit's sigma_px at the calibration points (507 points, 13 parameters)"
if awk -v s="$(yget "$T/sg.yaml" fit.sigma_px)" '!($3 < s && $4 < s) { bad = 1 } END { exit bad }' "$T/out"
then ok "$N"; else fail "$N" "$(firstline "$T/out")"; fi
printf '0 0 -1\n' >"$T/sg.behind"
run project --sigma --nan --camera-frame "$T/sg.yaml" "$T/sg.behind"
N="project --sigma --nan: nan for all five columns"
if [ "$rc" -eq 0 ] && [ "$(cat "$T/out")" = "nan nan nan nan nan" ]; then ok "$N"
else fail "$N" "$(what) $(firstline "$T/out")"; fi
run calibrate --distortion brown --zero-skew --format opencv -o "$T/sg.cv.yaml" "$SAMPLE"
run project --sigma "$T/sg.cv.yaml" "$T/sg.pts"
expect_err "project --sigma of an OpenCV file: refused, the layout holds no covariance" 1 'OpenCV files cannot hold'
run convert --format camcal "$T/sg.cv.yaml"
cp "$T/out" "$T/sg.cv2.yaml"
run project --sigma --camera-frame "$T/sg.cv2.yaml" "$T/sg.pts"
expect_err "project --sigma of a camcal file converted from OpenCV: refused" 1 'no covariance'
run calibrate --linear -o "$T/sg.lin.yaml" "$SAMPLE"
run project --sigma "$T/sg.lin.yaml" "$T/sg.pts"
expect_err "project --sigma of a linear fit: refused, no covariance" 1 'no covariance'
# noisy boards: the joint figure at a board point and far beyond the boards
for v in 1 2 3 4; do
	awk -v s=$v 'BEGIN { srand(s) } { printf "%s %s %s %.6f %.6f\n", $1, $2, $3,
	    $4 + 0.3 * sqrt(12) * (rand() - 0.5), $5 + 0.3 * sqrt(12) * (rand() - 0.5) }' \
	    "$T/v$v.txt" >"$T/sgv$v.txt"
done
run calibrate --joint --distortion brown --zero-skew -o "$T/sg.joint.yaml" "$T/sgv1.txt" "$T/sgv2.txt" "$T/sgv3.txt" "$T/sgv4.txt"
printf '135 90 0\n' | { runin /dev/stdin project --sigma --view 2 "$T/sg.joint.yaml" -; cp "$T/out" "$T/sg.j1"; }
printf '0 0 600\n3000 2000 1000\n' >"$T/sg.cf"
run project --sigma --camera-frame "$T/sg.joint.yaml" "$T/sg.cf"
N="project --sigma of a joint file: a board centre (--view 2) well determined, a ray far off the boards much less"
if [ "$rc" -eq 0 ] && awk 'NR == FNR { c = $3 + $4; next } FNR == 1 { a = $3 + $4 } FNR == 2 { b = $3 + $4 }
    END { exit !(c > 0 && c < 0.3 && a > 0 && b > 5 * a) }' "$T/sg.j1" "$T/out"
then ok "$N"; else fail "$N" "$(what) $(cat "$T/sg.j1") | $(tr '\n' '|' <"$T/out")"; fi

# info --sigma-map: the 1-sigma over the image, a table and a heat map.
run info --sigma-map --grid 9 --image-size 768x576 --plot "$T/sm.svg" --points "$SAMPLE" "$T/sg.yaml"
N="info --sigma-map: a 9 x 9 table, two comment lines, the smallest sigma inside the rig's image, the largest at a corner"
if [ "$rc" -eq 0 ] && [ "$(grep -vc '^#' "$T/out")" -eq 81 ] && [ "$(grep -c '^#' "$T/out")" -eq 2 ] &&
   awk '!/^#/ { if (NF != 6 || !($3 > 0)) bad = 1
	if (min == "" || $3 < min) { min = $3; mu = $1; mv = $2 }
	if (max == "" || $3 > max) { max = $3; xu = $1; xv = $2 } }
	END { exit !(!bad && mu > 150 && mu < 650 && mv > 100 && mv < 500 &&
	    (xu == 0 || xu == 768) && (xv == 0 || xv == 576) && max > 10 * min) }' "$T/out"
then ok "$N"; else fail "$N" "$(what) $(sed -n 3p "$T/out")"; fi
N="info --sigma-map --plot: an SVG with the map's cells and the 507 points"
if [ "$rc" -eq 0 ] && head -c 100 "$T/sm.svg" | grep -q '<?xml' && tail -n 1 "$T/sm.svg" | grep -q '</svg>' &&
   [ "$(grep -c '<circle' "$T/sm.svg")" -eq 507 ] && [ "$(grep -c '<rect x=.*fill="#' "$T/sm.svg")" -ge 81 ]
then ok "$N"; else fail "$N" "$(what)"; fi
run info --sigma-map --grid 9 --image-size 768x576 --depth 2000 "$T/sg.yaml"
cp "$T/out" "$T/sm.far"
run info --sigma-map --grid 9 --image-size 768x576 "$T/sg.yaml"
N="info --sigma-map: the centre is best determined near the points' depth, worse at twice it"
if awk 'NR == FNR { if (!/^#/ && $1 == 384 && $2 == 288) far = $3; next }
	!/^#/ && $1 == 384 && $2 == 288 { near = $3 } END { exit !(near > 0 && far > near) }' "$T/sm.far" "$T/out"
then ok "$N"; else fail "$N" "$(grep '^384 288' "$T/out" "$T/sm.far" | tr '\n' '|')"; fi
run info --sigma-map "$T/sg.yaml"
expect_err "info --sigma-map without the image size: an error naming --image-size" 1 'image-size'
run info --sigma-map --image-size 768x576 "$T/sg.cv.yaml"
expect_err "info --sigma-map of an OpenCV file: no covariance" 1 'covariance'
run info --grid 9 "$T/sg.yaml"
expect_err "info --grid without --sigma-map: usage error" 2 'sigma-map'
run info --sigma-map --grid 1 "$T/sg.yaml"
expect_err "info --sigma-map --grid 1: usage error" 2 'grid'
run info --sigma-map --depth -3 "$T/sg.yaml"
expect_err "info --sigma-map --depth -3: usage error" 2 'depth'
cp "$T/sg.yaml" "$T/sm.keep.yaml"
run info --sigma-map --image-size 768x576 --plot "$T/sm.keep.yaml" "$T/sm.keep.yaml"
N="info --sigma-map --plot CAMERA: refused, the camera file untouched"
if [ "$rc" -eq 2 ] && cmp -s "$T/sg.yaml" "$T/sm.keep.yaml"; then ok "$N"; else fail "$N" "$(what)"; fi
printf 'not a camera\n' >"$T/sm.bad.yaml"
echo keep >"$T/sm.old.svg"
run info --sigma-map --image-size 768x576 --plot "$T/sm.old.svg" "$T/sm.bad.yaml"
N="info --sigma-map of a bad camera file: the old plot kept, no temporary left"
if [ "$rc" -eq 1 ] && [ "$(cat "$T/sm.old.svg")" = keep ] && [ -z "$(find "$T" -name '.sm.old.svg.*')" ]
then ok "$N"; else fail "$N" "$(what)"; fi

# diff: two cameras' projections over the image.
# dcam FILE FX FY CX CY K1: a minimal camcal file, no pose, brown k1 k2.
dcam() {
	cat >"$1" <<EOF2
camcal: 1
model: perspective
image_size: [640, 480]
K: [[$2, 0, $4], [0, $3, $5], [0, 0, 1]]
intrinsics: {alpha: $2, beta: $3, theta_deg: 90, x0: $4, y0: $5}
distortion: {model: brown, coefficients: [$6, 0.05, 0, 0, 0]}
EOF2
}
dget() { sed -n "s/^$2: //p" "$1" | cut -d' ' -f1; }
dcam "$T/dA.yaml" 600 600 320 240 -0.2
dcam "$T/dB.yaml" 600 600 320.5 240 -0.2
dcam "$T/dC.yaml" 600.6 600.6 320 240 -0.2
run diff "$T/dA.yaml" "$T/dA.yaml"
N="diff: a camera against itself differs by nothing (1e-9 px)"
if [ "$rc" -eq 0 ] && near "$(dget "$T/out" 'max (px)')" 0 1e-9 && grep -q '^pixels compared: 256$' "$T/out"
then ok "$N"; else fail "$N" "$(what) $(tr '\n' '|' <"$T/out")"; fi
run diff --no-rotation "$T/dA.yaml" "$T/dB.yaml"
N="diff --no-rotation: x0 + 0.5 px is 0.5 px everywhere"
if [ "$rc" -eq 0 ] && near "$(dget "$T/out" 'rms (px)')" 0.5 1e-9 && near "$(dget "$T/out" 'max (px)')" 0.5 1e-9
then ok "$N"; else fail "$N" "$(what) $(tr '\n' '|' <"$T/out")"; fi
run diff "$T/dA.yaml" "$T/dB.yaml"
N="diff: x0 + 0.5 px is mostly a turn of the frame, fitted away (rms below 0.1 px, a rotation of about 0.5/600 rad about y)"
if [ "$rc" -eq 0 ] && awk -v r="$(dget "$T/out" 'rms (px)')" 'BEGIN { exit !(r > 0 && r < 0.1) }' &&
   relnear "$(dget "$T/out" 'rotation fitted (deg)')" "$(awk 'BEGIN { print 0.5 / 600 * 45 / atan2(1, 1) }')" 0.05
then ok "$N"; else fail "$N" "$(what) $(tr '\n' '|' <"$T/out")"; fi
run diff --grid 9 "$T/dA.yaml" "$T/dC.yaml"
N="diff: f x 1.001 is no rotation: 0.001 |q - c| at each pixel, its rms over the grid, max 0.4 px at a corner"
want=$(awk 'BEGIN { for (j = 0; j < 9; j++) for (i = 0; i < 9; i++) {
	u = 640 * i / 8 - 320; v = 480 * j / 8 - 240; s += (u * u + v * v) * 1e-6 }
	printf "%.17g", sqrt(s / 81) }')
if [ "$rc" -eq 0 ] && relnear "$(dget "$T/out" 'rms (px)')" "$want" 1e-6 && relnear "$(dget "$T/out" 'max (px)')" 0.4 1e-6
then ok "$N"; else fail "$N" "$(what) want $want: $(tr '\n' '|' <"$T/out")"; fi
run diff --plot "$T/d.svg" "$T/dA.yaml" "$T/dC.yaml"
N="diff --plot: an SVG map of the difference"
if [ "$rc" -eq 0 ] && tail -n 1 "$T/d.svg" | grep -q '</svg>' && [ "$(grep -c '<rect x=.*fill="#' "$T/d.svg")" -ge 256 ]
then ok "$N"; else fail "$N" "$(what)"; fi
sed 's/640, 480/800, 600/' "$T/dA.yaml" >"$T/dD.yaml"
run diff "$T/dA.yaml" "$T/dD.yaml"
expect_err "diff of two image sizes: refused, naming --image-size" 1 'image-size'
run diff --image-size 800x600 "$T/dA.yaml" "$T/dD.yaml"
N="diff --image-size: one image for both"
if [ "$rc" -eq 0 ] && grep -q 'over 800 x 600 px' "$T/out"; then ok "$N"; else fail "$N" "$(what)"; fi
run calibrate --image-size 640x480 -o "$T/rp0.yaml" "$SAMPLE"
# rounding left rho = 1.0000000000000002 far off the axis, and the major
# semi-axis overflowed (through squares of squares) where sx, sy did not
run calibrate --image-size 768x576 --distortion brown -o "$T/sg.yaml" "$SAMPLE"
echo "1e6 1e6 1" >"$T/far.txt"
# that point is far past the brown lens's fold: refused, not a pixel
run project --sigma --camera-frame "$T/sg.yaml" "$T/far.txt"
expect_err "project --sigma of a point past the lens's fold: refused" 1 'past the fold'
run calibrate --image-size 768x576 --distortion brown --radial 0 -o "$T/sg0.yaml" "$SAMPLE"
printf '1e6 1e6 1\n1e8 1e8 1\n' >"$T/far.txt"
run project --sigma --camera-frame "$T/sg0.yaml" "$T/far.txt"
N="project --sigma: rho within [-1, 1] far off the axis (a lens without a fold)"
if [ "$rc" -eq 0 ] && awk '{ if (!(NF == 5 && $5 >= -1 && $5 <= 1)) bad = 1 } END { exit bad }' "$T/out"; then ok "$N"; else fail "$N" "$(what) $(cat "$T/out")"; fi
run info --sigma-map --grid 2 --depth 1e-150 "$T/sg.yaml"
N="info --sigma-map: the major semi-axis finite where sx, sy are (depth 1e-150)"
if [ "$rc" -eq 0 ] && awk '!/^#/ { n++; if ($3 == "inf" || $3 + 0 < $4 + 0 || $3 + 0 < $5 + 0) bad = 1 } END { exit !(n == 4 && !bad) }' "$T/out"
then ok "$N"; else fail "$N" "$(what) $(sed -n 3p "$T/out")"; fi
# past the radial fold a brown lens maps a point back inwards: refused
cat >"$T/k1.yaml" <<'EOF2'
%YAML:1.0
---
image_width: 768
image_height: 576
camera_matrix: !!opencv-matrix
  rows: 3
  cols: 3
  dt: d
  data: [800, 0, 384, 0, 800, 288, 0, 0, 1]
distortion_coefficients: !!opencv-matrix
  rows: 1
  cols: 5
  dt: d
  data: [-0.3, 0, 0, 0, 0]
EOF2
printf '1.0 0 1\n2.0 0 1\n' >"$T/fold.txt"
run project --nan "$T/k1.yaml" "$T/fold.txt"
N="project: a point past the brown fold (r 2 > 1.054) is nan, one inside it projects"
if [ "$rc" -eq 0 ] && [ "$(sed -n 2p "$T/out")" = "nan nan" ] && [ "$(sed -n 1p "$T/out")" = "944 288" ]; then ok "$N"; else fail "$N" "$(what) $(cat "$T/out")"; fi
# -v counts every warning the run printed: the command line's own too
run calibrate -v --image-size 640x480 -o "$T/w1.yaml" "$SAMPLE"
N="calibrate -v: a warning of the command line's (--image-size) is counted"
if [ "$rc" -eq 0 ] && grep -q 'warning: .*beyond the 640x480 image' "$T/err" && grep -q '^  warnings: 1, above$' "$T/err"
then ok "$N"; else fail "$N" "$(grep warn "$T/err" | tr '\n' '|')"; fi
awk 'NR % 2' "$SAMPLE" >"$T/half.txt"
run calibrate -v --joint -o "$T/w2.yaml" "$SAMPLE" "$T/half.txt" "$SAMPLE"
N="calibrate -v --joint: a view repeated and named twice: both warnings counted"
if [ "$rc" -eq 0 ] && [ "$(grep -c '^camcal: warning:' "$T/err")" -eq 2 ] && grep -q '^  warnings: 2, above$' "$T/err"
then ok "$N"; else fail "$N" "$(grep warn "$T/err" | tr '\n' '|')"; fi
# --reject: a warning of the first, outlier-laden fit is not the kept camera's
awk '/^#/ || NF < 5 { next } { n++; if (n % 100 == 3) { $4 += 2000; $5 += 1500 } print }' "$SAMPLE" >"$T/far6.txt"
# (its first pass, on the set the outlier-laden linear fit keeps, takes
# more than the 200 iterations allowed: only the kept set must converge)
run calibrate -v --reject 3 -o "$T/w3.yaml" "$T/far6.txt"
N="calibrate -v --reject: no 'no uncertainty' warning for a camera that has its uncertainty"
if [ "$rc" -eq 0 ] && grep -q '^covariance:' "$T/w3.yaml" && ! grep -q 'no uncertainty' "$T/err" && grep -q '^  warnings: none$' "$T/err"
then ok "$N"; else fail "$N" "$(what) $(grep warn "$T/err" | tr '\n' '|')"; fi
# one node with a ray through both (k1 = -3 folds all but the centre):
# one ray leaves the turn about it free, so a fitted rotation and an rms
# of 0 would be arbitrary
dcam "$T/dE.yaml" 300 300 320 240 -3
run diff --grid 3 "$T/dE.yaml" "$T/dA.yaml"
expect_err "diff: one comparable node: the rotation is not determined, exit 1" 1 'rotation between the cameras is not determined'
run diff --grid 3 --no-rotation "$T/dE.yaml" "$T/dA.yaml"
N="diff --no-rotation: one comparable node is compared"
if [ "$rc" -eq 0 ] && grep -q '^pixels compared: 1 (8 without' "$T/out"; then ok "$N"; else fail "$N" "$(what)"; fi
# a closed standard output fails the run; the plot is then left as it was
echo old >"$T/old.svg"
$CAMCAL_WRAP "$CAMCAL" diff --plot "$T/old.svg" "$T/dA.yaml" "$T/dB.yaml" >&- 2>"$T/err"
rc=$?
N="diff --plot with stdout closed: exit 1, the plot file as it was"
if [ "$rc" -eq 1 ] && [ "$(cat "$T/old.svg")" = old ]; then ok "$N"; else fail "$N" "exit $rc, $(head -c 20 "$T/old.svg")"; fi
$CAMCAL_WRAP "$CAMCAL" info --sigma-map --grid 3 --plot "$T/old.svg" "$T/rp0.yaml" >&- 2>"$T/err"
rc=$?
N="info --sigma-map --plot with stdout closed: exit 1, the plot file as it was"
if [ "$rc" -eq 1 ] && [ "$(cat "$T/old.svg")" = old ]; then ok "$N"; else fail "$N" "exit $rc, $(head -c 20 "$T/old.svg") $(head -n 1 "$T/err")"; fi
run diff "$T/dA.yaml"
expect_err "diff with one camera: usage error" 2 'two CAMERA'
$CAMCAL_WRAP "$CAMCAL" diff - - <"$T/dA.yaml" >"$T/out" 2>"$T/err"
rc=$?
expect_err "diff - -: both cameras standard input, a usage error" 2 'cannot both be standard input'
$CAMCAL_WRAP "$CAMCAL" diff /dev/stdin - <"$T/dA.yaml" >"$T/out" 2>"$T/err"
rc=$?
expect_err "diff /dev/stdin -: both cameras standard input, a usage error" 2 'cannot both be standard input'
run diff --plot "$T/dA.yaml" "$T/dA.yaml" "$T/dB.yaml"
expect_err "diff --plot onto an input: refused" 2 'input'

# The report: -v and info show the errors, the worst points, the 1-sigma,
# the conditioning and the warnings together.
run calibrate -v --residuals "$T/rp.res" -o "$T/rp.yaml" "$SAMPLE"
top=$(grep -v '^#' "$T/rp.res" | sort -g -k6 | tail -n 5 | awk '{ print $1 }' | sort -n | tr '\n' ' ')
got=$(sed -n 's/^  worst points: //p' "$T/err" | tr -d ',' | awk '{ for (i = 1; i <= NF; i += 3) print $i }' | sort -n | tr '\n' ' ')
N="calibrate -v: the five worst points are the --residuals file's five largest errors"
if [ "$rc" -eq 0 ] && [ -n "$top" ] && [ "$top" = "$got" ]; then ok "$N"; else fail "$N" "'$top' vs '$got'"; fi
N="calibrate -v: 1-sigma of each parameter, conditioning figures, no warnings"
if grep -q '^  1-sigma: alpha [0-9.]* px, beta .*kappa2 ' "$T/err" &&
   grep -q '^  conditioning: DLT condition [0-9.]*, null-space gap' "$T/err" &&
   grep -q '^  warnings: none$' "$T/err"; then ok "$N"; else fail "$N" "$(tr '\n' '|' <"$T/err")"; fi
N="camcal file: fit.worst, the first the fit's max_px"
if [ "$(yget "$T/rp.yaml" fit.max_px)" = "$(sed -n 's/^  worst: \[\[[0-9]*, \([^]]*\)\].*/\1/p' "$T/rp.yaml")" ]
then ok "$N"; else fail "$N" "$(grep worst "$T/rp.yaml")"; fi
run info "$T/rp.yaml"
N="info: the same worst points, 1-sigma, conditioning and warnings as -v"
if [ "$rc" -eq 0 ] && grep -q "^worst points: $(sed -n 's/^  worst points: //p' "$T/err" 2>/dev/null | head -c 20)" "$T/out" &&
   grep -q '^1-sigma: alpha' "$T/out" && grep -q '^conditioning: DLT condition' "$T/out" && grep -q '^warnings: none$' "$T/out"
then ok "$N"; else fail "$N" "$(what) $(tail -n 4 "$T/out" | tr '\n' '|')"; fi
cat "$SAMPLE" "$SAMPLE" >"$T/rp.twice"
run calibrate -v "$T/rp.twice"
N="calibrate -v: a warning (repeated points) is counted in the summary"
if [ "$rc" -eq 0 ] && grep -q 'warning: .*repeat' "$T/err" && grep -q '^  warnings: 1, above$' "$T/err"
then ok "$N"; else fail "$N" "$(tr '\n' '|' <"$T/err" | cut -c 1-400)"; fi
run calibrate --joint --distortion brown --zero-skew -v -o "$T/rp.joint.yaml" "$T/sgv1.txt" "$T/sgv2.txt" "$T/sgv3.txt" "$T/sgv4.txt"
N="calibrate --joint -v: each view's RMS, max and worst points"
if [ "$rc" -eq 0 ] && [ "$(grep -c '^  view [1-4] (.*sgv[1-4].txt, planar): 70 points, RMS .* px, max .* px; worst [0-9]* (' "$T/err")" -eq 4 ]
then ok "$N"; else fail "$N" "$(what) $(grep view "$T/err" | head -n 1)"; fi
run info "$T/rp.joint.yaml"
N="info of a joint file: each view's RMS, max and worst points"
if [ "$rc" -eq 0 ] && [ "$(grep -c '^view [1-4] (.*sgv[1-4].txt, planar): 70 points, RMS .*; worst ' "$T/out")" -eq 4 ]
then ok "$N"; else fail "$N" "$(what)"; fi
grep -v '^#' "$SAMPLE" | awk '{ print $1, $2, $3, $4, 576 - $5 }' >"$T/rp.flip"
run calibrate -o "$T/rp.flip.yaml" "$T/rp.flip"
run info "$T/rp.flip.yaml"
N="info: what the file's figures warn of (a mirrored frame), no 'warnings: none'"
if [ "$rc" -eq 0 ] && grep -q '^warning: the pixel frame is mirrored' "$T/out" && ! grep -q '^warnings: none' "$T/out"
then ok "$N"; else fail "$N" "$(what) $(tail -n 3 "$T/out" | tr '\n' '|')"; fi
sed 's/^  worst: \[\[[0-9]*,/  worst: [[100000,/' "$T/rp.yaml" >"$T/rp.bad.yaml"
run info "$T/rp.bad.yaml"
expect_err "info: fit.worst with an index past the points: refused, naming the file" 1 'rp.bad.yaml:[0-9]+: .*worst'
sed 's/^  worst: \[\[[0-9]*,/  worst: [[0x10,/' "$T/rp.yaml" >"$T/rp.hex.yaml"
run info "$T/rp.hex.yaml"
expect_err "info: fit.worst with a hexadecimal index: refused" 1 'rp.hex.yaml:[0-9]+: .*worst'

# ---------------------------------------------------------------------------
[ "$SKIPN" -gt 0 ] && echo "# $SKIPN skipped"
echo "$PASS passed, $FAILN failed"
[ "$FAILN" -eq 0 ]

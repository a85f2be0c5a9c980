#!/bin/sh
# Build the libFuzzer targets with clang (ASan + UBSan) and run each for
# the given number of seconds: sh tools/fuzz.sh SECONDS [TARGET ...]
# New corpus entries go to build-fuzz/corpus/NAME; the seeds stay in
# tests/fuzz/corpus/NAME.  A crash leaves its input in build-fuzz/ and
# makes this script fail.
set -eu
secs=${1:-60}
shift || true
targets=${*:-"points camcal opencv ros calibrate"}
cc=${FUZZ_CC:-clang}
command -v "$cc" >/dev/null || { echo "fuzz: $cc is not installed (apt-get install clang)"; exit 1; }
B=build-fuzz
mkdir -p $B/obj
san="-fsanitize=address,undefined -fno-sanitize-recover=all"
cflags="-std=c99 -D_POSIX_C_SOURCE=200809L -g -O1 $san -Iinclude -Isrc $(pkg-config --cflags yaml-0.1)"
libs="$(pkg-config --libs yaml-0.1) -lm"
objs=""
for s in src/status.c src/io.c src/dlt.c src/camera.c src/decompose.c \
         src/model.c src/lm.c src/refine.c src/robust.c src/affine.c \
         src/calib.c src/planar.c src/joint.c src/yaml_util.c \
         src/yaml_camcal.c src/yaml_opencv.c src/yaml_ros.c src/camfile.c \
         src/svg.c src/la.c; do
	o=$B/obj/$(basename "$s" .c).o
	[ "$o" -nt "$s" ] || $cc $cflags -fsanitize=fuzzer-no-link -c "$s" -o "$o"
	objs="$objs $o"
done
build() { # name source extra-flags
	$cc $cflags -fsanitize=fuzzer $3 "tests/fuzz/$2" $objs $libs -o "$B/fuzz_$1"
}
build points fuzz_points.c ""
build camcal fuzz_camfile.c -DFUZZ_FORMAT=CC_FMT_CAMCAL
build opencv fuzz_camfile.c -DFUZZ_FORMAT=CC_FMT_OPENCV
build ros fuzz_camfile.c -DFUZZ_FORMAT=CC_FMT_ROS
build calibrate fuzz_calibrate.c ""
status=0
for t in $targets; do
	mkdir -p "$B/corpus/$t"
	echo "== fuzz_$t for ${secs}s"
	if ! (cd $B && ASAN_OPTIONS=detect_leaks=1 ./fuzz_$t -max_total_time="$secs" \
	        -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
	        "corpus/$t" "../tests/fuzz/corpus/$t" 2>"fuzz_$t.log"); then
		status=1
		echo "fuzz_$t: FAILED, see $B/fuzz_$t.log"
	fi
	grep -E "stat::number_of_executed_units|stat::peak_rss_mb|Done" "$B/fuzz_$t.log" | tail -n 3
done
exit $status

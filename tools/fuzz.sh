#!/bin/sh
# Build the libFuzzer targets with clang (ASan + UBSan) and run each for
# the given number of seconds: sh tools/fuzz.sh SECONDS [TARGET ...]
# New corpus entries go to build-fuzz/corpus/NAME; the seeds stay in
# tests/fuzz/corpus/NAME.  A crash leaves its input in build-fuzz/ and
# makes this script fail.
set -eu
secs=${1:-60}
shift || true
targets=${*:-"points camcal opencv ros calibrate board rig"}
cc=${FUZZ_CC:-clang}
command -v "$cc" >/dev/null || { echo "fuzz: $cc is not installed (apt-get install clang)"; exit 1; }
B=build-fuzz
san="-fsanitize=address,undefined -fno-sanitize-recover=all"
flags="-g -O1 $san -fsanitize=fuzzer-no-link"
# the library's objects, built by the Makefile in a directory of their own
make --no-print-directory -s B=$B CC="$cc" CFLAGS="$flags" LDFLAGS="$san" \
    $B/libinternal.a
cflags="$(make --no-print-directory -s B=$B CC="$cc" CFLAGS="$flags" print-TEST_CFLAGS)"
libs="$(make --no-print-directory -s B=$B CC="$cc" print-LDLIBS)"
objs=$B/libinternal.a
build() { # name source extra-flags
	$cc $cflags -fsanitize=fuzzer $3 "tests/fuzz/$2" $objs $libs -o "$B/fuzz_$1"
}
build points fuzz_points.c ""
build camcal fuzz_camfile.c -DFUZZ_FORMAT=CC_FMT_CAMCAL
build opencv fuzz_camfile.c -DFUZZ_FORMAT=CC_FMT_OPENCV
build ros fuzz_camfile.c -DFUZZ_FORMAT=CC_FMT_ROS
build calibrate fuzz_calibrate.c ""
build board fuzz_board.c ""
build rig fuzz_rigfile.c ""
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

#!/bin/sh
# Calibrate the bundled sample and print the result next to the truth.
set -eu
camcal=$1 sample=$2 truth=$3
out=$(mktemp)
trap 'rm -f "$out"' EXIT
echo "$ $camcal calibrate -v $sample"
"$camcal" calibrate -v --image-size 768x576 -o "$out" "$sample"
echo
echo "camera file written (excerpt):"
sed -n '1,/^fit:/p' "$out" | sed 's/^/    /'
echo
printf '%-12s %16s %12s %16s %12s %8s\n' parameter estimated 1-sigma \
    truth difference sigmas
for key in alpha beta theta_deg x0 y0; do
	est=$(sed -n "/^intrinsics:/,/^[a-z]/s/^  $key: //p" "$out")
	sig=$(sed -n "/^uncertainty:/,/^[a-z]/s/^  $key: //p" "$out")
	tru=$(sed -n "s/.*[{ ]$key: \([^,}]*\).*/\1/p" "$truth" | head -n 1)
	awk -v k="$key" -v e="$est" -v s="$sig" -v t="$tru" 'BEGIN {
	    printf "%-12s %16.6f %12.6f %16.6f %12.6f %8.2f\n", k, e, s, t,
	        e - t, (s > 0 ? (e - t) / s : 0) }'
done
est=$(sed -n 's/^  rms_px: //p' "$out")
tru=$(sed -n 's/.*rms_px: \([^,}]*\).*/\1/p' "$truth")
awk -v e="$est" -v t="$tru" \
    'BEGIN { printf "%-14s %18.6f %18.6f   (truth: the noise added)\n", "rms_px", e, t }'

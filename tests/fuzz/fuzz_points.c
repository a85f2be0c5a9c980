/*
 * fuzz_points.c - libFuzzer target: the correspondence parser.
 */
#include <stdint.h>
#include <stdio.h>

#include "camcal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	cc_points pts = { 0 };
	cc_error err = { 0 };
	FILE *f;

	if (size == 0)
		return 0;
	f = fmemopen((void *)data, size, "r");
	if (f == NULL)
		return 0;
	if (cc_points_read(f, "fuzz", &pts, &err) == CC_OK) {
		/* every value the parser accepts is finite */
		for (size_t i = 0; i < pts.n; i++)
			if (!(pts.p[i].X - pts.p[i].X == 0) ||
			    !(pts.p[i].y - pts.p[i].y == 0))
				__builtin_trap();
	}
	fclose(f);
	cc_points_free(&pts);
	return 0;
}

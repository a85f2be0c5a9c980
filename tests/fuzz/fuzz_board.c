/*
 * fuzz_board.c - libFuzzer target: the detector readers of board.c.
 * The first byte picks the reader (bit 0: corners.vnl, else "x y") and
 * the board (2 to 5 corners a side), so short inputs can match it.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "camcal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static cc_status on_view(const char *image, const cc_corr *pts, size_t n,
                         void *ctx, cc_error *err)
{
	size_t *views = ctx;

	(void)err;
	/* a view is complete, or marked as having no board */
	if (image == NULL || (pts == NULL) != (n == 0))
		__builtin_trap();
	++*views;
	return CC_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	cc_board b = { 2 + (data[0] >> 1) % 4, 2 + (data[0] >> 3) % 4, 0.025 };
	cc_points pts = { 0 };
	cc_error err = { 0 };
	size_t views = 0;
	FILE *f;

	if (size < 1 || size > 65536)
		return 0;
	f = fmemopen((void *)(data + 1), size - 1, "r");
	if (f == NULL)
		return 0;
	if (data[0] & 1)
		(void)cc_board_read_vnl(f, "fuzz", &b, on_view, &views, &err);
	else if (cc_board_read_xy(f, "fuzz", &b, &pts, &err) == CC_OK &&
	         pts.n != (size_t)b.cols * (size_t)b.rows)
		__builtin_trap();
	fclose(f);
	cc_points_free(&pts);
	return 0;
}

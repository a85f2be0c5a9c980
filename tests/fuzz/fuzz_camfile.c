/*
 * fuzz_camfile.c - libFuzzer target: a camera-file reader.  Built once
 * per format (FUZZ_FORMAT = CC_FMT_CAMCAL, CC_FMT_OPENCV, CC_FMT_ROS) with
 * that format's seed corpus; a file the reader accepts is written back in
 * its own format and read again, and must give the same camera.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camcal.h"

#ifndef FUZZ_FORMAT
#define FUZZ_FORMAT CC_FMT_CAMCAL
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/*
 * Bit for bit, but for a skewed camera (OpenCV's fisheye K01): the angle
 * in degrees cannot give back every K01, so there theta and beta, which
 * carry it, must agree to 1e-12 relative (camcal(5), the fisheye layout).
 */
static int close_to(double a, double b)
{
	return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b));
}

static int same_intrinsics(const cc_intrinsics *a, const cc_intrinsics *b)
{
	if (memcmp(a, b, sizeof *a) == 0)
		return 1;
	return a->theta_deg != 90 && a->alpha == b->alpha &&
	       a->x0 == b->x0 && a->y0 == b->y0 &&
	       close_to(a->theta_deg, b->theta_deg) &&
	       close_to(a->beta, b->beta);
}

static void roundtrip(const cc_calib *c, cc_format fmt)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *m = open_memstream(&buf, &len);
	cc_calib *d;
	cc_error err = { 0 };

	if (m == NULL)
		return;
	if (cc_camera_write(m, c, fmt, NULL, &err) != CC_OK) {
		fclose(m);
		free(buf);
		return; /* e.g. ROS without an image size: refused, fine */
	}
	fclose(m);
	d = calloc(1, sizeof *d);
	m = fmemopen(buf, len, "r");
	if (d != NULL && m != NULL) {
		if (cc_camera_read(m, "again", d, NULL, &err) != CC_OK)
			__builtin_trap(); /* we must read what we write */
		if (!same_intrinsics(&d->cam.in, &c->cam.in))
			__builtin_trap();
		/* and the lens, every coefficient to the bit */
		if (d->cam.dist.model != c->cam.dist.model ||
		    memcmp(d->cam.dist.k, c->cam.dist.k, sizeof c->cam.dist.k))
			__builtin_trap();
	}
	if (m != NULL)
		fclose(m);
	free(d);
	free(buf);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	cc_calib *c;
	cc_format fmt;
	cc_error err = { 0 };
	FILE *f;

	if (size == 0)
		return 0;
	f = fmemopen((void *)data, size, "r");
	c = calloc(1, sizeof *c);
	if (f != NULL && c != NULL &&
	    cc_camera_read(f, "fuzz", c, &fmt, &err) == CC_OK &&
	    fmt == FUZZ_FORMAT)
		roundtrip(c, fmt);
	if (f != NULL)
		fclose(f);
	free(c);
	return 0;
}

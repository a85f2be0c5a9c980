/*
 * fuzz_camfile.c - libFuzzer target: a camera-file reader.  Built once
 * per format (FUZZ_FORMAT = CC_FMT_CAMCAL, CC_FMT_OPENCV, CC_FMT_ROS) with
 * that format's seed corpus; a file the reader accepts is written back in
 * its own format and read again, and must give the same camera.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camcal.h"

#ifndef FUZZ_FORMAT
#define FUZZ_FORMAT CC_FMT_CAMCAL
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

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
		if (memcmp(&d->cam.in, &c->cam.in, sizeof c->cam.in) != 0)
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

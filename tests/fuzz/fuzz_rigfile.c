/*
 * fuzz_rigfile.c - libFuzzer target: the rig-file reader.  A file it
 * accepts is written back in its own layout and must be read again; a
 * camcal rig written from that must give the same bytes.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camcal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* r written in fmt into a new buffer (*len bytes); NULL when refused. */
static char *written(const cc_rig *r, cc_format fmt, size_t *len)
{
	char *buf = NULL;
	cc_error err = { 0 };
	FILE *m = open_memstream(&buf, len);

	if (m == NULL)
		return NULL;
	if (cc_rig_write(m, r, fmt, 0, &err) != CC_OK) {
		fclose(m);
		free(buf);
		return NULL;
	}
	fclose(m);
	return buf;
}

static void roundtrip(const cc_rig *r, cc_format fmt)
{
	cc_rig *d = calloc(1, sizeof *d);
	cc_error err = { 0 };
	size_t len = 0, len2 = 0;
	char *buf = written(r, fmt, &len), *buf2 = NULL;
	FILE *m;

	if (buf == NULL)
		__builtin_trap(); /* what was read can be written */
	m = fmemopen(buf, len, "r");
	if (d != NULL && m != NULL) {
		if (cc_rig_read(m, "again", d, NULL, &err) != CC_OK)
			__builtin_trap(); /* we must read what we write */
		if (d->ncams != r->ncams)
			__builtin_trap();
		if (fmt == CC_FMT_CAMCAL) {
			buf2 = written(d, fmt, &len2);
			if (buf2 == NULL || len2 != len || memcmp(buf, buf2, len))
				__builtin_trap(); /* the same bytes again */
		}
	}
	if (m != NULL)
		fclose(m);
	free(buf2);
	free(buf);
	free(d);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	cc_rig *r;
	cc_format fmt;
	cc_error err = { 0 };
	FILE *f;

	if (size == 0)
		return 0;
	f = fmemopen((void *)data, size, "r");
	r = calloc(1, sizeof *r);
	if (f != NULL && r != NULL &&
	    cc_rig_read(f, "fuzz", r, &fmt, &err) == CC_OK)
		roundtrip(r, fmt);
	if (f != NULL)
		fclose(f);
	free(r);
	return 0;
}

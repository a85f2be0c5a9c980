/*
 * fuzz_calibrate.c - libFuzzer target: parse then calibrate (small inputs).
 * The first byte picks the options, so every path gets exercised:
 * linear, fp, brown with tangential, fixed parameters, reject, ransac,
 * robust loss, affine; bits 4-5 switch to the rational model (with thin
 * prism and tilt) or fisheye.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "camcal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static cc_calib_opts options(uint8_t b)
{
	cc_calib_opts o = cc_calib_default_opts();

	o.lm.max_iter = 50;
	switch (b % 8) {
	case 0: o.nonlinear = 0; break;
	case 1: break;
	case 2: o.dist = CC_DIST_BROWN, o.nrad = 3, o.tangential = 1; break;
	case 3: o.fix = CC_FIX_SKEW | CC_FIX_RATIO | CC_FIX_CENTER; break;
	case 4: o.reject = 3; break;
	case 5: o.ransac = 1; break;
	case 6: o.loss = CC_LOSS_CAUCHY; break;
	case 7: o.affine = 1; break;
	}
	if (b & 8)
		o.dlt_flags = CC_DLT_NO_NORMALIZE;
	if (o.nonlinear && !o.affine && (b % 8) != 2)
		switch ((b >> 4) & 3) { /* the lens models of design §3.6-3.8 */
		case 1: cc_calib_opts_dist(&o, CC_DIST_RATIONAL); break;
		case 2:
			cc_calib_opts_dist(&o, CC_DIST_RATIONAL);
			o.dist_flags = CC_DIST_THIN_PRISM | CC_DIST_TILT;
			break;
		case 3: cc_calib_opts_dist(&o, CC_DIST_FISHEYE); break;
		}
	o.lm.max_iter = 50; /* small inputs; cc_calib_opts_dist raises it */
	return o;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	cc_points pts = { 0 };
	cc_error err = { 0 };
	cc_calib *c;
	cc_calib_opts o;
	FILE *f;

	if (size < 2 || size > 20000)
		return 0;
	o = options(data[0]);
	f = fmemopen((void *)(data + 1), size - 1, "r");
	c = malloc(sizeof *c);
	if (f != NULL && c != NULL &&
	    cc_points_read(f, "fuzz", &pts, &err) == CC_OK && pts.n <= 300 &&
	    cc_calibrate(pts.p, pts.n, &o, c, &err) == CC_OK) {
		/* a returned camera is finite and fits as reported */
		if (!isfinite(c->final.rms) || c->final.rms < 0)
			__builtin_trap();
	}
	if (f != NULL)
		fclose(f);
	cc_points_free(&pts);
	free(c);
	return 0;
}

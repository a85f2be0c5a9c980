/*
 * format.c - the camera-file layouts by name, and what each can hold
 * (camcal(5)): the writers refuse a camera their layout cannot hold
 * exactly rather than drop terms.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "format.h"
#include "distort.h"

cc_status cc_format_parse(const char *s, cc_format *fmt)
{
	if (s == NULL)
		return CC_ERR_INVAL;
	if (strcmp(s, "camcal") == 0)
		*fmt = CC_FMT_CAMCAL;
	else if (strcmp(s, "opencv") == 0)
		*fmt = CC_FMT_OPENCV;
	else if (strcmp(s, "ros") == 0)
		*fmt = CC_FMT_ROS;
	else if (strcmp(s, "kalibr") == 0)
		*fmt = CC_FMT_KALIBR;
	else
		return CC_ERR_INVAL;
	return CC_OK;
}

const char *cc_format_name(cc_format fmt)
{
	switch (fmt) {
	case CC_FMT_CAMCAL: return "camcal";
	case CC_FMT_OPENCV: return "opencv";
	case CC_FMT_ROS: return "ros";
	case CC_FMT_KALIBR: return "kalibr";
	}
	return "unknown";
}

static const char *layout_name(cc_format fmt)
{
	return fmt == CC_FMT_OPENCV ? "OpenCV" : "ROS camera_info";
}

/*
 * What an OpenCV or ROS file cannot hold (camcal(5), design §9): an
 * affine camera, skew (OpenCV's fisheye files excepted: cv::fisheye's K
 * carries fx alpha), the fp model with distortion terms (fp without terms
 * is no distortion, written as zeros), and in ROS the thin-prism and tilt
 * terms.  theta_deg is NAN when the skew is free (not yet known); dm and
 * dflags the lens model and its extra terms.  Refused rather than
 * written with terms dropped.
 */
/*
 * What a Kalibr camchain cannot hold (kalibr_yaml.c): an affine camera,
 * skew, the fp model with terms, k3 (radtan is k1 k2 r1 r2), the rational
 * model, thin-prism and tilt terms.  k3 says k3 is free or not 0; the
 * other arguments are holds()'s.  The message says how to get a camera
 * the layout holds.
 */
static cc_status kalibr_holds(int affine, double theta_deg, int fp,
                              cc_dist_model dm, unsigned dflags, int k3,
                              cc_error *err)
{
	const char *what = NULL;
	char buf[96];

	if (affine)
		what = "an affine camera (Kalibr holds pinhole cameras)";
	else if (dm == CC_DIST_RATIONAL)
		what = "the rational model";
	else if (dflags != 0 && dm == CC_DIST_BROWN)
		what = "thin-prism or tilt terms";
	else if (fp)
		what = "fp distortion (the chapter's radial model)";
	else if (dm == CC_DIST_BROWN && k3)
		what = "k3 (radtan is k1 k2 r1 r2)";
	else if (!(theta_deg == 90)) {
		if (theta_deg == theta_deg)
			snprintf(buf, sizeof buf, "skew (theta = %.17g deg)",
			         theta_deg);
		else
			snprintf(buf, sizeof buf, "skew (theta is not fixed at 90 "
			         "deg)");
		what = buf;
	}
	if (what == NULL)
		return CC_OK;
	return cci_fail(err, CC_ERR_UNSUPPORTED, NULL, 0,
	               "the camera has %s, which the Kalibr camchain format "
	               "cannot hold (pinhole with radtan k1 k2 r1 r2, "
	               "equidistant k1..k4 or none, no skew); calibrate with "
	               "--distortion brown --radial 2 --tangential --zero-skew "
	               "or --distortion fisheye --zero-skew for a camera it "
	               "can", what);
}

static cc_status holds(cc_format fmt, int affine, double theta_deg, int fp,
                       cc_dist_model dm, unsigned dflags, cc_error *err)
{
	int skew = !(theta_deg == 90) &&
	           !(dm == CC_DIST_FISHEYE && fmt == CC_FMT_OPENCV);
	char what[160];

	if (fmt == CC_FMT_CAMCAL)
		return CC_OK;
	if (affine)
		return cci_why(err, cci_fail(err, CC_ERR_UNSUPPORTED, NULL, 0,
		               "an affine camera cannot be written in the %s "
		               "format, which holds perspective cameras only",
		               layout_name(fmt)), CC_WHY_LAYOUT);
	/* the command line's advice (brown, zero skew) would not help these */
	if (fmt == CC_FMT_ROS && dflags != 0 &&
	    (dm == CC_DIST_BROWN || dm == CC_DIST_RATIONAL))
		return cci_fail(err, CC_ERR_UNSUPPORTED, NULL, 0,
		               "the camera has thin-prism or tilt terms, which the "
		               "ROS camera_info format cannot hold (plumb_bob, "
		               "rational_polynomial and equidistant only); write "
		               "it in the OpenCV or camcal layout");
	if (!skew && !fp)
		return CC_OK;
	what[0] = '\0';
	if (skew && theta_deg == theta_deg)
		snprintf(what, sizeof what, "skew (theta = %.17g deg)",
		         theta_deg);
	else if (skew)
		snprintf(what, sizeof what, "skew (theta is not fixed at 90 "
		         "deg)");
	if (fp)
		snprintf(what + strlen(what), sizeof what - strlen(what),
		         "%sfp distortion (the chapter's radial model)",
		         skew ? " and " : "");
	if (dm == CC_DIST_RATIONAL || dm == CC_DIST_FISHEYE)
		return cci_fail(err, CC_ERR_UNSUPPORTED, NULL, 0,
		               "the camera has %s, which the %s format cannot "
		               "hold; calibrate with --zero-skew for a camera it "
		               "can", what, layout_name(fmt));
	return cci_why(err, cci_fail(err, CC_ERR_UNSUPPORTED, NULL, 0,
	               "the camera has %s, which the %s format cannot hold; "
	               "calibrate the brown model with zero skew for a "
	               "camera it can", what, layout_name(fmt)),
	               CC_WHY_LAYOUT);
}

/* 1 when the n slots of d->k from j on are all exactly 0. */
static int zero_slots(const cc_distortion *d, int j, int n)
{
	for (int i = j; i < j + n; i++)
		if (d->k[i] != 0)
			return 0;
	return 1;
}

unsigned cci_dist_flags_nonzero(const cc_distortion *d)
{
	unsigned f = d->flags;

	if (d->model != CC_DIST_BROWN && d->model != CC_DIST_RATIONAL)
		return f;
	if ((f & CC_DIST_THIN_PRISM) && zero_slots(d, 8, 4)) /* s1..s4 */
		f &= ~CC_DIST_THIN_PRISM;
	if ((f & CC_DIST_TILT) && zero_slots(d, 12, 2))      /* tau_x, tau_y */
		f &= ~CC_DIST_TILT;
	return f;
}

/*
 * ROS has no slots for thin-prism or tilt terms: a camera whose terms are
 * all 0 there is held exactly by plumb_bob or rational_polynomial; Kalibr
 * likewise, and by radtan a rational camera whose k3..k6 are 0.
 */
cc_status cci_format_check(const cc_calib *c, cc_format fmt,
                           cc_error *err)
{
	const cc_distortion *d = &c->cam.dist;

	if (fmt == CC_FMT_KALIBR) {
		/* terms exactly 0 are not terms radtan would drop: a rational
		   camera with k4 k5 k6 = 0 is brown's, as k3 = 0 is radtan's */
		cc_dist_model dm = d->model == CC_DIST_RATIONAL &&
		                   zero_slots(d, CCI_K4, 3) ? CC_DIST_BROWN
		                                            : d->model;
		return kalibr_holds(c->affine, c->cam.in.theta_deg,
		                    d->model == CC_DIST_FP && d->nrad > 0, dm,
		                    cci_dist_flags_nonzero(d),
		                    dm == CC_DIST_BROWN && d->k[CCI_K3] != 0, err);
	}
	return holds(fmt, c->affine, c->cam.in.theta_deg,
	             d->model == CC_DIST_FP && d->nrad > 0, d->model,
	             fmt == CC_FMT_ROS ? cci_dist_flags_nonzero(d) : d->flags,
	             err);
}

cc_status cc_format_check_opts(cc_format fmt, const cc_calib_opts *o,
                               int width, int height, cc_error *err)
{
	int zero_skew = o->nonlinear && (o->fix & CC_FIX_SKEW);
	cc_status s;

	if (fmt != CC_FMT_CAMCAL && fmt != CC_FMT_OPENCV && fmt != CC_FMT_ROS &&
	    fmt != CC_FMT_KALIBR)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "unknown camera file layout");
	if (fmt == CC_FMT_KALIBR) {
		s = kalibr_holds(o->affine, zero_skew ? 90 : NAN,
		                 o->nonlinear && o->dist == CC_DIST_FP && o->nrad > 0,
		                 o->nonlinear ? o->dist : CC_DIST_NONE,
		                 o->nonlinear ? o->dist_flags : 0,
		                 o->nonlinear && o->dist == CC_DIST_BROWN &&
		                 o->nrad >= 3 && !(o->dist_fix & 1u << CCI_K3),
		                 err);
		if (s == CC_OK && (width <= 0 || height <= 0))
			return cci_why(err, cci_fail(err, CC_ERR_INVAL, NULL, 0,
			               "the Kalibr camchain format needs the image "
			               "size (resolution)"), CC_WHY_IMAGE_SIZE);
		return s;
	}
	s = holds(fmt, o->affine, zero_skew ? 90 : NAN,
	          o->nonlinear && o->dist == CC_DIST_FP && o->nrad > 0,
	          o->nonlinear ? o->dist : CC_DIST_NONE,
	          o->nonlinear ? o->dist_flags : 0, err);
	if (s == CC_OK && fmt == CC_FMT_ROS && (width <= 0 || height <= 0))
		return cci_why(err, cci_fail(err, CC_ERR_INVAL, NULL, 0,
		               "the ROS camera_info format needs the image size"),
		               CC_WHY_IMAGE_SIZE);
	return s;
}

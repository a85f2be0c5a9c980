/*
 * calib.c - calibration from correspondences: the linear estimate
 * (§1.3.1), then the refinement of (1.33) by the LM solver (§1.3.2),
 * optionally inside an outlier-rejection loop or after RANSAC.
 *
 * The refinement itself is refine.c; RANSAC and the robust scale are
 * robust.c.  Every step works on the points whose mask byte is set.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "refine.h"
#include "robust.h"

cc_calib_opts cc_calib_default_opts(void)
{
	cc_calib_opts o;

	memset(&o, 0, sizeof o);
	o.nonlinear = 1;
	o.dist = CC_DIST_FP;
	o.nrad = 2;
	o.lm = cc_lm_default_params();
	/*
	 * The linear start is close: a light initial damping saves three of
	 * ten iterations on typical rigs (the gain ratio is ~1 from the first
	 * step), and Nielsen's rule raises it at once if a step fails.
	 */
	o.lm.tau = 1e-5;
	o.loss_scale = 0; /* automatic */
	o.seed = 1;
	o.ransac_threshold = 2;
	return o;
}

static cc_status check_opts(const cc_calib_opts *o, cc_error *err)
{
	if (o->nrad < 0 || o->nrad > 3)
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "the number of radial terms must be 0 to 3");
	if (o->tangential && o->dist != CC_DIST_BROWN)
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "tangential distortion needs the brown model");
	if (o->loss_scale < 0)
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "the loss scale must be positive");
	if (o->reject < 0 || (o->ransac && !(o->ransac_threshold > 0)))
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "rejection thresholds must be positive");
	return CC_OK;
}

/* One fit on the points of mask (NULL: all): DLT, K R t, LM. */
static cc_status fit(const cc_corr *pts, size_t n, const unsigned char *mask,
                     const cc_calib_opts *o, cc_calib *out, cc_error *err)
{
	cc_status s;

	s = cc_dlt_masked(pts, n, mask, o->dlt_flags, &out->dlt, err);
	if (s == CC_OK)
		s = cc_decompose(out->dlt.M, pts, n, &out->cam, &out->diag, err);
	if (s != CC_OK)
		return s;
	if (out->diag.behind > 0)
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "%zu of %zu points are behind the camera: the "
		               "correspondences are inconsistent",
		               out->diag.behind, n);
	cc_reprojection_M_masked(out->dlt.M, pts, n, mask, &out->linear);
	if (o->nonlinear) {
		cc_view v = { pts, n, mask, &out->cam };
		cc_refine_result rr;
		s = cc_refine(&v, 1, o, &rr, err);
		cc_refine_copy(&rr, out);
		if (s != CC_OK)
			return s;
	}
	cc_reprojection_masked(&out->cam, pts, n, mask, &out->final);
	return CC_OK;
}

/* Every point's error under the fitted camera (or M when linear). */
static void errors(const cc_calib *c, const cc_corr *pts, size_t n,
                   double *e)
{
	for (size_t i = 0; i < n; i++) {
		double r[2];
		if (cc_residual(&c->cam, &pts[i], r) == CC_OK)
			e[i] = hypot(r[0], r[1]);
		else
			e[i] = HUGE_VAL;
	}
}

/*
 * Keep the points within thr; 1 when the mask changed.  Points may come
 * back: each pass judges every point against the current fit.
 */
static int remask(const double *e, size_t n, double thr, unsigned char *mask)
{
	int changed = 0;

	for (size_t i = 0; i < n; i++) {
		unsigned char in = e[i] <= thr;
		changed |= in != mask[i];
		mask[i] = in;
	}
	return changed;
}

/* The threshold of the next pass: fixed (RANSAC) or K robust sigma. */
static double threshold(const cc_calib_opts *o, const double *e, size_t n,
                        const unsigned char *mask, double *tmp)
{
	size_t m = 0;

	if (o->reject <= 0)
		return o->ransac_threshold;
	for (size_t i = 0; i < n; i++)
		if (mask[i])
			tmp[m++] = e[i];
	return o->reject * cc_robust_scale(tmp, m);
}

enum { MAX_PASSES = 50, SCALE_PASSES = 5 };

/*
 * A robust loss with an automatic scale: Huber's c = 1.345 sigma (95%
 * efficiency for Gaussian noise) per coordinate, i.e. 0.95 times the RMS
 * point error (sigma sqrt 2), estimated robustly from the current fit
 * and re-estimated until it settles.
 */
static cc_status fit_loss_auto(const cc_corr *pts, size_t n,
                               const cc_calib_opts *o, cc_calib *out,
                               cc_error *err)
{
	cc_calib_opts oo = *o;
	double *e = malloc((n ? n : 1) * sizeof *e), c;
	cc_status s;

	if (e == NULL)
		return cc_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	oo.loss = CC_LOSS_NONE;
	oo.nonlinear = 0;
	s = fit(pts, n, NULL, &oo, out, err);
	oo = *o;
	for (int pass = 0; s == CC_OK && pass < SCALE_PASSES; pass++) {
		errors(out, pts, n, e);
		c = fmax(0.95 * cc_robust_scale(e, n), 1e-6);
		if (pass > 0 && fabs(c - oo.loss_scale) <= 0.05 * oo.loss_scale)
			break;
		oo.loss_scale = c;
		s = fit(pts, n, NULL, &oo, out, err);
	}
	out->loss_scale = oo.loss_scale;
	free(e);
	return s;
}

/*
 * Fit, judge every point, refit on the kept ones, until stable.  Without
 * RANSAC the first judgement is of the linear fit on all points: the
 * refinement is not asked to converge on data it is about to discard.
 */
static cc_status fit_robust(const cc_corr *pts, size_t n,
                            const cc_calib_opts *o, unsigned char *mask,
                            cc_calib *out, cc_error *err)
{
	double *e = malloc(2 * n * sizeof *e);
	cc_calib_opts lin = *o;
	cc_status s = CC_OK;
	int pass;

	if (e == NULL)
		return cc_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	lin.nonlinear = 0;
	/* the refusals of a plain DLT (too few, coplanar, coincident, ...)
	   hold for RANSAC too, and say why better than "no consensus" */
	if (o->ransac) {
		cc_dlt_result d;
		s = cc_dlt(pts, n, o->dlt_flags, &d, err);
		if (s == CC_ERR_TOOFEW || s == CC_ERR_DEGENERATE ||
		    s == CC_ERR_INVAL) {
			free(e);
			return s;
		}
		s = CC_OK;
	}
	if (o->ransac)
		s = cc_ransac(pts, n, o->seed, o->ransac_threshold, mask,
		              &out->ransac_iterations, err);
	else if (memset(mask, 1, n), o->nonlinear)
		s = fit(pts, n, mask, &lin, out, err);
	if (s == CC_OK && !o->ransac && o->nonlinear) {
		errors(out, pts, n, e);
		remask(e, n, threshold(o, e, n, mask, e + n), mask);
	}
	for (pass = 0; s == CC_OK && pass < MAX_PASSES; pass++) {
		if ((s = fit(pts, n, mask, o, out, err)) != CC_OK)
			break;
		errors(out, pts, n, e);
		if (!remask(e, n, threshold(o, e, n, mask, e + n), mask))
			break;
	}
	free(e);
	if (s == CC_OK && pass == MAX_PASSES)
		cc_warn(err, "outlier rejection did not settle in %d passes",
		        MAX_PASSES);
	return s;
}

/*
 * An affine camera: its least-squares fit already minimises the pixel
 * error (p = A P + b is linear in M), so there is nothing to refine.
 */
static cc_status fit_affine(const cc_corr *pts, size_t n,
                            const cc_calib_opts *o, cc_calib *out,
                            cc_error *err)
{
	cc_status s;

	if (o->reject > 0 || o->ransac || o->loss != CC_LOSS_NONE)
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "outlier rejection and robust losses are for "
		               "perspective cameras");
	s = cc_affine_fit(pts, n, &out->aff, err);
	if (s != CC_OK)
		return s;
	out->affine = 1;
	out->has_pose = 0;
	out->final.n = out->linear.n = n;
	out->final.rms = out->linear.rms = out->aff.rms;
	out->final.max = out->linear.max = out->aff.max;
	out->final.sse = out->linear.sse = out->aff.rms * out->aff.rms * (double)n;
	return CC_OK;
}

cc_status cc_calibrate(const cc_corr *pts, size_t n, const cc_calib_opts *o,
                       cc_calib *out, cc_error *err)
{
	unsigned char *mask = NULL;
	cc_status s;

	if ((pts == NULL && n > 0) || o == NULL || out == NULL)
		return CC_ERR_INVAL;
	memset(out, 0, sizeof *out);
	out->has_pose = 1;
	for (int i = 0; i < CC_P_COUNT; i++)
		out->sigma[i] = -1;
	if ((s = check_opts(o, err)) != CC_OK)
		return s;
	if (o->affine)
		return fit_affine(pts, n, o, out, err);
	if (o->loss != CC_LOSS_NONE && o->loss_scale == 0 && o->nonlinear &&
	    !(o->reject > 0) && !o->ransac) {
		s = fit_loss_auto(pts, n, o, out, err);
	} else if (!(o->reject > 0) && !o->ransac) {
		s = fit(pts, n, NULL, o, out, err);
		out->loss_scale = o->loss_scale;
	} else {
		mask = o->inliers ? o->inliers : malloc(n ? n : 1);
		if (mask == NULL)
			return cc_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
		s = fit_robust(pts, n, o, mask, out, err);
		for (size_t i = 0; i < n; i++)
			out->nrejected += !mask[i];
		out->inliers = o->inliers;
		if (mask != o->inliers)
			free(mask);
	}
	out->loss = o->nonlinear ? o->loss : CC_LOSS_NONE;
	if (out->loss != CC_LOSS_NONE && out->loss_scale == 0)
		out->loss_scale = 1; /* what refine.c used (reject, ransac) */
	if (s == CC_OK && out->cam.mirrored)
		cc_warn(err, "the pixel frame is mirrored relative to the world "
		        "(e.g. image y measured upwards): beta is negative");
	return s;
}

/*
 * calib.c - calibration from correspondences: the linear estimate
 * (§1.3.1, design §2), then the refinement of (1.33) by the LM solver
 * (§1.3.2, design §4), optionally inside the outlier-rejection loop or
 * after RANSAC (design §8).  Also the one place where the options are
 * checked and their defaults resolved, for single-view and joint
 * calibration alike.
 *
 * The refinement itself is refine.c; RANSAC is ransac.c, the rejection
 * loop reject.c.  Every step works on the points whose mask byte is set.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "calib.h"
#include "camera.h"
#include "distort.h"
#include "dlt.h"
#include "fisheye_init.h"
#include "planar.h"
#include "refine.h"
#include "reproj.h"
#include "robust.h"
#include "spread.h"
#include "weak.h"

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

void cc_calib_opts_dist(cc_calib_opts *o, cc_dist_model m)
{
	const cci_dist_desc *t = cci_dist_desc_of(m);

	o->dist = m;
	o->nrad = t != NULL ? t->default_radial : 2;
	o->tangential = t != NULL ? t->default_tangential : 0;
	o->dist_flags = 0;
	o->dist_fix = 0;
	/*
	 * The rational model's numerator and denominator leave a long,
	 * flat valley: 100 to 450 trial steps on typical wide-angle data
	 * (design §4.11), more than the 200 the others never reach.
	 */
	if (m == CC_DIST_RATIONAL && o->lm.max_iter < 1000)
		o->lm.max_iter = 1000;
}

/* The distortion options: each term must belong to the model. */
static cc_status check_dist(const cc_calib_opts *o, cc_error *err)
{
	const cci_dist_desc *t = cci_dist_desc_of(o->dist);
	unsigned all = t != NULL && t->nslots < 32 ? (1u << t->nslots) - 1 : 0;

	if (t == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "unknown distortion model %d", (int)o->dist);
	if (o->nrad < 0 || o->nrad > t->max_radial)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "the number of radial terms must be 0 to %d%s",
		                t->max_radial, t->max_radial == 4 ? " (fisheye)"
		                                                   : "");
	if (o->tangential && t->tangential == 0)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "tangential distortion needs the brown or rational "
		                "model");
	if (o->dist_flags != 0 && (!t->extras ||
	    (o->dist_flags & ~(CC_DIST_THIN_PRISM | CC_DIST_TILT))))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "thin-prism and tilt terms need the brown or "
		                "rational model");
	if (o->dist_fix & ~all)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "a fixed distortion term that the %s model does "
		                "not have", t->name);
	if (o->dist_fix) {
		/* fixing a term the run leaves at 0 anyway would change nothing:
		   a name the user meant for another run (design §3.5) */
		cc_calib_opts u = *o;
		unsigned idle;
		u.dist_fix = 0;
		idle = o->dist_fix & ~cci_dist_free_slots(&u);
		for (int j = 0; idle && j < t->nslots; j++)
			if (idle & (1u << j))
				return cci_fail(err, CC_ERR_INVAL, NULL, 0,
				                "fixing %s changes nothing: this %s "
				                "calibration does not refine it (%s)",
				                t->names[j], t->name,
				                t->fixed & (1u << j)
				                ? "it always stays 0"
				                : "not among the radial, tangential, "
				                  "thin-prism or tilt terms asked for");
	}
	if (o->dist == CC_DIST_FISHEYE && !o->affine &&
	    (!o->nonlinear || o->ransac))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "a fisheye lens breaks the DLT: it is calibrated "
		                "by its own start and the refinement, not linear "
		                "only and not with RANSAC");
	return CC_OK;
}

cc_status cc_calib_check(const cc_calib_opts *o, int nviews, cc_error *err)
{
	int robust = o->reject > 0 || o->ransac || o->loss != CC_LOSS_NONE;
	cc_status s;

	if ((s = check_dist(o, err)) != CC_OK)
		return s;
	if (!(o->loss_scale >= 0) || !isfinite(o->loss_scale))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "the loss scale must be positive");
	if (!(o->reject >= 0) ||
	    (o->ransac && !(o->ransac_threshold > 0)))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "rejection thresholds must be positive");
	if (o->affine && (robust || nviews > 0))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "an affine camera is a linear fit of one view: "
		                "no outlier rejection, robust loss or joint "
		                "calibration");
	if (nviews > 0 && (o->ransac || !o->nonlinear))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "joint calibration is a refinement: not linear "
		                "only, and not with RANSAC");
	if (o->warp_extent[0] != 0 || o->warp_extent[1] != 0) {
		if (nviews <= 0 || o->affine)
			return cci_fail(err, CC_ERR_INVAL, NULL, 0,
			                "a board's warp is refined with the views of "
			                "a joint calibration");
		if (!(o->warp_extent[0] > 0 && o->warp_extent[1] > 0) ||
		    !isfinite(o->warp_extent[0]) || !isfinite(o->warp_extent[1]))
			return cci_fail(err, CC_ERR_INVAL, NULL, 0,
			                "the board's extent must be positive");
	}
	return CC_OK;
}

double cci_loss_scale(const cc_calib_opts *o)
{
	/* given; else 1 px where the automatic scale (cc_calibrate without
	   reject or RANSAC) does not apply */
	if (o->loss == CC_LOSS_NONE)
		return 0;
	return o->loss_scale > 0 ? o->loss_scale : 1;
}

/*
 * Points behind the linear camera.  Plain calibration refuses them: the
 * correspondences are inconsistent.  Reject and RANSAC drop them instead
 * (mask is theirs to change): a point behind the camera is an outlier
 * like any other, only one whose error cannot be measured (design §8.2).
 */
static cc_status behind(const cc_corr *pts, size_t n, unsigned char *mask,
                        const cc_calib_opts *o, cc_calib *out,
                        cc_error *err)
{
	size_t nb = 0, used = 0;

	for (size_t i = 0; i < n; i++) {
		double P[3] = { pts[i].X, pts[i].Y, pts[i].Z };
		int b = cci_dot3(out->cam.R[2], P) + out->cam.t[2] <= 0;
		if (mask && !mask[i])
			continue;
		used++;
		if (b && mask && (o->reject > 0 || o->ransac))
			mask[i] = 0;
		else
			nb += b;
	}
	out->diag.behind = nb;
	if (nb > 0)
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "%zu of %zu points are behind the camera: the "
		                "correspondences are inconsistent", nb, used);
	return CC_OK;
}

/*
 * The linear start: DLT and K R t, or for a fisheye lens (which breaks
 * the DLT) the radial-alignment start of design §3.10.  out->linear
 * gets its errors.
 */
static cc_status start(const cc_corr *pts, size_t n, unsigned char *mask,
                       const cc_calib_opts *o, cc_calib *out, cc_error *err)
{
	cc_status s;

	if (o->dist == CC_DIST_FISHEYE && !o->affine) {
		cci_view v = { pts, n, mask, &out->cam };
		s = cci_fisheye_init(&v, 1, NULL, err);
		if (s == CC_OK)
			cci_reprojection_masked(&out->cam, pts, n, mask,
			                        &out->linear);
		return s;
	}
	s = cci_dlt_masked(pts, n, mask, o->dlt_flags, &out->dlt, err);
	if (s == CC_OK)
		s = cc_decompose(out->dlt.M, pts, n, &out->cam, &out->diag, err);
	if (s != CC_OK)
		return s;
	if ((s = behind(pts, n, mask, o, out, err)) != CC_OK)
		return s;
	cci_reprojection_M_masked(out->dlt.M, pts, n, mask, &out->linear);
	return CC_OK;
}

/* One fit on the points of mask (NULL: all): the start, then the LM. */
static cc_status fit(const cc_corr *pts, size_t n, unsigned char *mask,
                     const cc_calib_opts *o, cc_calib *out, cc_error *err)
{
	cc_status s = start(pts, n, mask, o, out, err);

	if (s != CC_OK)
		return s;
	if (o->nonlinear) {
		cc_calib_opts oo = *o;
		cci_view v = { pts, n, mask, &out->cam };
		cci_refine_result rr;
		oo.loss_scale = cci_loss_scale(o);
		s = cci_refine(&v, 1, &oo, &rr, err);
		cci_refine_copy(&rr, out);
		if (s != CC_OK)
			return s;
	}
	cci_reprojection_masked(&out->cam, pts, n, mask, &out->final);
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

enum { SCALE_PASSES = 5, CCI_MIN_OFF_PLANE = 6 };

/*
 * A robust loss with an automatic scale: Huber's c = 1.345 sigma (95%
 * efficiency for Gaussian noise) per coordinate, i.e. 0.95 times the RMS
 * point error (sigma sqrt 2), estimated robustly from the current fit
 * and re-estimated until it settles (design §8).
 */
static cc_status fit_loss_auto(const cc_corr *pts, size_t n,
                               const cc_calib_opts *o, cc_calib *out,
                               cc_error *err)
{
	cc_calib_opts oo = *o;
	double *e = malloc((n ? n : 1) * sizeof *e), c;
	cc_status s;

	if (e == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	oo.loss = CC_LOSS_NONE;
	oo.nonlinear = 0;
	s = fit(pts, n, NULL, &oo, out, err);
	oo = *o;
	for (int pass = 0; s == CC_OK && pass < SCALE_PASSES; pass++) {
		errors(out, pts, n, e);
		c = fmax(0.95 * cci_robust_scale(e, n), 1e-6);
		if (pass > 0 && fabs(c - oo.loss_scale) <= 0.05 * oo.loss_scale)
			break;
		oo.loss_scale = c;
		s = fit(pts, n, NULL, &oo, out, err);
	}
	out->loss_scale = oo.loss_scale;
	free(e);
	return s;
}

/* The rejection loop's view of a single-view calibration. */
typedef struct {
	const cc_corr *pts;
	size_t n;
	const cc_calib_opts *o;
	cc_calib *out;
} single;

static cc_status single_fit(void *ctx, unsigned char *mask,
                            cc_error *err)
{
	single *x = ctx;

	return fit(x->pts, x->n, mask, x->o, x->out, err);
}

static void single_errors(void *ctx, double *e)
{
	single *x = ctx;

	errors(x->out, x->pts, x->n, e);
}

/*
 * The first kept set: RANSAC's consensus, or every point judged against
 * the linear fit (the refinement is not asked to converge on data it is
 * about to discard).
 */
static cc_status first_set(const cc_corr *pts, size_t n,
                           const cc_calib_opts *o, cci_reject *r,
                           cc_calib *out, cc_error *err)
{
	cc_calib_opts lin = *o;
	cci_ransac_par par = { 0 };
	cci_ransac_stats st;
	cc_dlt_result d;
	double *e;
	cc_status s;

	if (o->ransac) {
		/* the refusals of a plain DLT (too few, coplanar, ...) hold for
		   RANSAC too, and say why better than "no consensus" */
		s = cc_dlt(pts, n, o->dlt_flags, &d, err);
		if (s == CC_ERR_TOOFEW || s == CC_ERR_DEGENERATE ||
		    s == CC_ERR_INVAL)
			return s;
		par.seed = o->seed;
		par.thr = o->ransac_threshold;
		par.progress = o->progress;
		par.progress_ctx = o->progress_ctx;
		s = cci_ransac(pts, n, &par, r->mask, &st, err);
		out->ransac_iterations = (int)st.samples;
		return s;
	}
	memset(r->mask, 1, n);
	if (!o->nonlinear)
		return CC_OK;
	lin.nonlinear = 0;
	if ((s = fit(pts, n, r->mask, &lin, out, err)) != CC_OK)
		return s;
	if ((e = malloc((2 * n + 1) * sizeof *e)) == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	errors(out, pts, n, e);
	cci_reject_judge(r, e, e + n);
	free(e);
	return CC_OK;
}

static cc_status fit_robust(const cc_corr *pts, size_t n,
                            const cc_calib_opts *o, unsigned char *mask,
                            cc_calib *out, cc_error *err)
{
	single x = { pts, n, o, out };
	cci_reject r = { n, mask, o->reject, o->ransac_threshold, single_fit,
	                 single_errors, &x, 0 };
	cc_status s = first_set(pts, n, o, &r, out, err);

	return s == CC_OK ? cci_reject_run(&r, NULL, err) : s;
}

/*
 * An affine camera: its least-squares fit already minimises the pixel
 * error (p = A P + b is linear in M), so there is nothing to refine.
 */
static cc_status fit_affine(const cc_corr *pts, size_t n, cc_calib *out,
                            cc_error *err)
{
	cc_status s;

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

void cci_calib_init(cc_calib *out, size_t n)
{
	memset(out, 0, sizeof *out);
	out->has_pose = 1;
	out->ninput = n;
	for (int i = 0; i < CC_P_COUNT; i++)
		out->sigma[i] = -1;
	out->sigma_fy = -1;
	out->warp_sigma[0] = out->warp_sigma[1] = -1;
}

/*
 * How many kept points lie off the plane that holds most of them (design
 * §8.4): the plane of the kept points, refitted three times on those
 * within 3 x the median distance of the last (at least 1e-9 of the
 * extent); a point is off it beyond CCI_THIN_WARN of the extent.  *kept
 * gets the kept count; -1 when no plane is defined.
 */
static long off_plane(const cc_corr *pts, size_t n, const unsigned char *mask,
                      size_t *kept)
{
	cc_corr *sub = malloc((n ? n : 1) * sizeof *sub);
	double *z = malloc((n ? n : 1) * sizeof *z), *tmp, T[4][4], med = 0;
	double ext = 0;
	size_t m = 0, ms;
	long off = 0;

	*kept = 0;
	if (sub == NULL || z == NULL) {
		free(sub), free(z);
		return -1;
	}
	for (size_t i = 0; i < n; i++)
		if (!mask || mask[i])
			sub[m++] = pts[i];
	*kept = m;
	ms = m;
	for (int it = 0; it < 4; it++) {
		double th, lim;
		size_t k = 0;
		cc_status st = cci_plane_frame(sub, ms, T, &th, NULL);
		if (st != CC_OK && st != CC_ERR_DEGENERATE) {
			off = -1;
			goto out;
		}
		ext = 0;
		for (size_t i = 0, j = 0; i < n; i++) {
			double P[3] = { pts[i].X, pts[i].Y, pts[i].Z };
			if (mask && !mask[i])
				continue;
			z[j] = fabs(cci_dot3(T[2], P) + T[2][3]);
			ext = fmax(ext, hypot(cci_dot3(T[0], P) + T[0][3],
			                      cci_dot3(T[1], P) + T[1][3]));
			j++;
		}
		tmp = malloc(m * sizeof *tmp);
		if (tmp == NULL) {
			off = -1;
			goto out;
		}
		memcpy(tmp, z, m * sizeof *tmp);
		med = cci_robust_scale(tmp, m) / 1.2011224087864498;
		free(tmp);
		if (it == 3)
			break;
		lim = fmax(3 * med, 1e-9 * ext);
		for (size_t i = 0, j = 0; i < n; i++)
			if (!mask || mask[i]) {
				if (z[j] <= lim)
					sub[k++] = pts[i];
				j++;
			}
		if (k < 3)
			break;
		ms = k;
	}
	for (size_t j = 0; j < m; j++)
		off += z[j] > CCI_THIN_WARN * ext;
out:
	free(sub), free(z);
	return off;
}

/* Reject or RANSAC: the mask lives in o->inliers, or here for the call. */
static cc_status calibrate_robust(const cc_corr *pts, size_t n,
                                  const cc_calib_opts *o, cc_calib *out,
                                  cc_error *err)
{
	unsigned char *mask = o->inliers ? o->inliers : malloc(n ? n : 1);
	cc_status s;

	if (mask == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	s = fit_robust(pts, n, o, mask, out, err);
	/*
	 * After a loop that settled the last DLT is of the kept points, and
	 * its gap measures their noise; a failure may have come before any
	 * point was dropped (design §2.4).
	 */
	s = cci_weak_check(s, pts, n, mask, &out->dlt, s == CC_OK, err);
	if (s == CC_OK && o->ransac) {
		/* a consensus of one face and a stray point or two: its DLT is
		   determined, barely, and the camera is not the data's */
		size_t kept;
		long off = off_plane(pts, n, mask, &kept);
		if (off >= 0 && off < CCI_MIN_OFF_PLANE)
			s = cci_fail(err, CC_ERR_DEGENERATE, NULL, 0, "RANSAC's "
			             "consensus (%zu of %zu points) is a plane and "
			             "%ld point%s off it, too few to determine a "
			             "camera: the inliers are not found (try "
			             "another --seed or a larger "
			             "--ransac-threshold)", kept, n, off,
			             off == 1 ? "" : "s");
	}
	if (s == CC_OK && o->dist == CC_DIST_FISHEYE) {
		cci_view v = { pts, n, mask, &out->cam };
		s = cci_fisheye_credible(&v, 1, o->loss != CC_LOSS_NONE, err);
	}
	for (size_t i = 0; i < n; i++)
		out->nrejected += !mask[i];
	out->inliers = o->inliers;
	out->loss_scale = cci_loss_scale(o);
	if (mask != o->inliers)
		free(mask);
	return s;
}

void cci_warn_repeats(const cc_corr *pts, size_t n, int view, cc_error *err)
{
	size_t first = 0, of = 0, k;
	char in[32] = "";

	if (pts == NULL || (k = cci_corr_repeats(pts, n, &first, &of)) == 0)
		return;
	if (view > 0)
		snprintf(in, sizeof in, "view %d: ", view);
	cci_warn(err, "%s%zu of %zu points repeat%s an earlier one exactly "
	         "(the first: point %zu = point %zu); a repeat counts again "
	         "in the fit, so the uncertainties come out too small",
	         in, k, n, k == 1 ? "s" : "", first + 1, of + 1);
}

/*
 * The DLT's gap after the fit, of the pixels the refined lens undistorts
 * (design §2.4): the DLT has no distortion, and a wide-angle lens it
 * cannot follow lifts sigma12 as a second solution would (an exact
 * 127-degree rational rig was refused at gap 0.52).  Only when the raw
 * gap would warn, the fit is nonlinear with a distortion, and every point
 * undistorts; 1 when *ud was made.
 */
static int undistorted_dlt(const cc_corr *pts, size_t n,
                           const unsigned char *mask, const cc_calib_opts *o,
                           const cc_calib *out, cc_dlt_result *ud)
{
	const cc_camera *c = &out->cam;
	cc_corr *q;
	unsigned char *m;
	double K[3][3];
	size_t used = 0, good = 0;
	int ok;

	if (!o->nonlinear || o->affine || !(out->dlt.gap > CCI_GAP_WARN) ||
	    c->dist.model == CC_DIST_NONE || c->dist.model == CC_DIST_FISHEYE ||
	    !out->dlt.normalized)
		return 0;
	q = malloc((n ? n : 1) * sizeof *q);
	m = malloc(n ? n : 1);
	if (q == NULL || m == NULL) {
		free(q), free(m);
		return 0;
	}
	cc_camera_K(&c->in, K);
	for (size_t i = 0; i < n; i++) {
		double p[2] = { pts[i].x, pts[i].y }, xd[2], xn[2];
		q[i] = pts[i];
		m[i] = 0;
		if (mask && !mask[i])
			continue;
		used++;
		cc_camera_ray(&c->in, p, xd);
		if (cc_undistort(&c->dist, xd, xn) != CC_OK)
			continue; /* past a fold: left out */
		q[i].x = K[0][0] * xn[0] + K[0][1] * xn[1] + K[0][2];
		q[i].y = K[1][1] * xn[1] + K[1][2];
		m[i] = 1, good++;
	}
	/* every point but a few at the edge of the lens's domain */
	ok = good >= used - used / 20 &&
	     cci_dlt_masked(q, n, m, o->dlt_flags, ud, NULL) == CC_OK;
	free(q), free(m);
	return ok;
}

/*
 * --fix-center holds the principal point at the linear estimate, which
 * distortion biases (the DLT has none): 32 px off under a strong brown
 * lens, p1 then 4 sigma off in 97 % of draws, without a word.  The fit is
 * made once more with the centre free; when the centre the data put is
 * more than 3 of its sigma from the fixed one, a warning gives the
 * distance (design §3.5).
 */
static void centre_check(const cc_corr *pts, size_t n,
                         const cc_calib_opts *o, const cc_calib *out,
                         cc_error *err)
{
	cc_calib_opts oo = *o;
	cc_calib *fr = malloc(sizeof *fr);
	double dx, dy, sx, sy;

	if (fr == NULL)
		return;
	cci_calib_init(fr, n);
	oo.fix &= ~CC_FIX_CENTER;
	if (fit(pts, n, NULL, &oo, fr, NULL) == CC_OK && fr->lm.cov_ok) {
		dx = fr->cam.in.x0 - out->cam.in.x0;
		dy = fr->cam.in.y0 - out->cam.in.y0;
		sx = fr->sigma[CC_P_X0], sy = fr->sigma[CC_P_Y0];
		if (sx > 0 && sy > 0 && hypot(dx / sx, dy / sy) > 3)
			cci_warn(err, "the fixed principal point (the linear "
			         "estimate) is %.3g px from the one the data put "
			         "(%.1f sigma): fixing it biases the other "
			         "parameters and their sigma do not show it",
			         hypot(dx, dy), hypot(dx / sx, dy / sy));
	}
	cc_calib_free(fr);
	free(fr);
}

cc_status cc_calibrate(const cc_corr *pts, size_t n, const cc_calib_opts *o,
                       cc_calib *out, cc_error *err)
{
	cc_status s;

	if ((pts == NULL && n > 0) || o == NULL || out == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "cc_calibrate: no points, options or result");
	cci_calib_init(out, n);
	if ((s = cc_calib_check(o, 0, err)) != CC_OK ||
	    (s = cci_count_check(n, err)) != CC_OK)
		return s;
	if (o->affine) {
		if ((s = fit_affine(pts, n, out, err)) == CC_OK)
			cci_warn_repeats(pts, n, 0, err);
		return s;
	}
	if (o->reject > 0 || o->ransac) {
		s = calibrate_robust(pts, n, o, out, err);
	} else if (o->loss != CC_LOSS_NONE && o->loss_scale == 0 &&
	           o->nonlinear) {
		s = fit_loss_auto(pts, n, o, out, err);
	} else {
		s = fit(pts, n, NULL, o, out, err);
		out->loss_scale = cci_loss_scale(o);
	}
	/*
	 * Weak configurations (design §2.4).  Under a robust loss the DLT
	 * still holds the outliers the loss discounts, and its gap measures
	 * them rather than the noise.
	 */
	if (!(o->reject > 0 || o->ransac)) {
		cc_dlt_result ud;
		const cc_dlt_result *judged = &out->dlt;
		if (s == CC_OK && undistorted_dlt(pts, n, NULL, o, out, &ud))
			judged = &ud;
		s = cci_weak_check(s, pts, n, NULL, judged,
		                   !o->nonlinear || o->loss == CC_LOSS_NONE, err);
	}
	if (s == CC_OK && !(o->reject > 0 || o->ransac) &&
	    o->dist == CC_DIST_FISHEYE) {
		cci_view v = { pts, n, NULL, &out->cam };
		s = cci_fisheye_credible(&v, 1, o->loss != CC_LOSS_NONE, err);
	}
	out->loss = o->nonlinear ? o->loss : CC_LOSS_NONE;
	if (out->loss == CC_LOSS_NONE)
		out->loss_scale = 0;
	if (s == CC_OK)
		cci_warn_repeats(pts, n, 0, err);
	if (s == CC_OK && out->cam.mirrored)
		cci_warn(err, "the pixel frame is mirrored relative to the world "
		         "(e.g. image y measured upwards): beta is negative");
	if (s == CC_OK && (o->fix & CC_FIX_CENTER) && o->nonlinear &&
	    !(o->reject > 0 || o->ransac) && o->loss == CC_LOSS_NONE)
		centre_check(pts, n, o, out, err);
	return s;
}

/* The blocks a result owns, in a list: each starts with the next one. */
typedef union block {
	union block *next;
	double align;
} block;

void *cci_calib_alloc(cc_calib *c, size_t n)
{
	block *b = calloc(1, sizeof *b + n);

	if (b == NULL)
		return NULL;
	b->next = c->owned;
	c->owned = b;
	return b + 1;
}

void cc_calib_free(cc_calib *c)
{
	block *b;

	if (c == NULL)
		return;
	for (b = c->owned; b != NULL;) {
		block *next = b->next;
		free(b);
		b = next;
	}
	c->owned = NULL;
	c->views = NULL;
	c->view_names = NULL;
	c->inliers = NULL;
	c->nviews = 0;
}

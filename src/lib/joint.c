/*
 * joint.c - several views of one camera: one set of intrinsics and
 * distortion, one pose per view, refined together over the sum of (1.33).
 *
 * Initialisation: a non-planar view gets its own DLT and decomposition
 * (§1.3.1); a planar one (any plane: it is moved to Z = 0 first) gets a
 * homography.  The intrinsics come from the best-conditioned non-planar
 * view, or, when every view is planar, from Zhang's closed form over the
 * homographies; the planar views' poses then follow from K^-1 H.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "calib.h"
#include "dlt.h"
#include "fisheye_init.h"
#include "planar.h"
#include "refine.h"
#include "reproj.h"
#include "robust.h"

typedef struct {
	int planar;
	double T[4][4];   /* world -> plane frame (planar views) */
	double H[3][3];   /* homography plane frame -> pixels */
	double cond;      /* DLT conditioning (non-planar views) */
	cc_camera cam;    /* the view's starting camera */
} init_view;

static cc_status view_error(cc_error *err, int k, cc_status s)
{
	char msg[sizeof err->msg];

	if (err == NULL)
		return s;
	snprintf(msg, sizeof msg, "view %d: %.480s", k + 1, err->msg);
	memcpy(err->msg, msg, sizeof msg);
	return s;
}

/* Classify one view and make its own linear estimate. */
static cc_status init_one(const cc_view_data *v, const cc_calib_opts *o,
                          init_view *iv, cc_error *err)
{
	double thick, rms;
	cc_dlt_result d;
	cc_status s;

	memset(iv, 0, sizeof *iv);
	s = cci_plane_frame(v->pts, v->n, iv->T, &thick, err);
	if (s == CC_OK) {
		iv->planar = 1;
		return cci_homography(v->pts, v->n, iv->T, iv->H, &rms, err);
	}
	if (s != CC_ERR_DEGENERATE || !(thick >= CCI_PLANE_TOL))
		return s; /* collinear, coincident, ... */
	s = cc_dlt(v->pts, v->n, o->dlt_flags, &d, err);
	if (s == CC_OK)
		s = cc_decompose(d.M, v->pts, v->n, &iv->cam, NULL, err);
	iv->cond = d.cond;
	return s;
}

/*
 * The 3D views' DLTs each tell whether their pixel frame is mirrored
 * (beta < 0, design §2.6); views of one camera share one frame, so a
 * view mirrored against another is refused by name: a joint fit of both
 * finds a camera neither has (fx 1387 for 600 at 13 px).  Planar views
 * cannot tell (§7.3).
 */
static cc_status same_handedness(const init_view *iv, int nv, cc_error *err)
{
	int first = -1;

	for (int k = 0; k < nv; k++) {
		if (iv[k].planar)
			continue;
		if (first < 0)
			first = k;
		else if (iv[k].cam.mirrored != iv[first].cam.mirrored)
			return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
			                "view %d's pixel frame is mirrored against "
			                "view %d's (image y measured the other way "
			                "in one of them): the views are not of one "
			                "camera", k + 1, first + 1);
	}
	return CC_OK;
}

/*
 * Planar views only (design §7.5): are the boards nearly parallel?
 * Parallel planes give Zhang's constraints of one plane, and the focal
 * length then rests on foreshortening alone.  The angle between two
 * views' normals (camera frame, from the refined poses) scales with the
 * fx that the fit found (a longer fx explains the same foreshortening by
 * larger tilts), so the figure is the largest angle times the boards'
 * angular extent, their pixels' RMS distance from each view's centroid
 * over |fx|: the projective difference between the views, which the
 * estimate does not inflate.  Below CCI_PARALLEL the sigma and the
 * minimum are not to be trusted (3 boards 2.4 degrees apart, figure
 * 0.006: fx 1350 +- 300 for 600 in one run of 8, rms z 2.8 unwarned;
 * 6 degrees, 0.016: honest sigma).
 */
#define CCI_PARALLEL 0.01
enum { CCI_MAX_PARALLEL = 64 };
static void parallel_check(const cc_view_data *d, const cci_view *v,
                           int nv, cc_error *err)
{
	double n[CCI_MAX_PARALLEL][3], worst = 0, ext = 0, fx;
	int m = 0;

	for (int k = 0; k < nv; k++) {
		double T[4][4], th, c[2] = { 0, 0 }, r2 = 0;
		if (cci_plane_frame(d[k].pts, d[k].n, T, &th, NULL) != CC_OK)
			return; /* a 3D view fixes the intrinsics */
		if (m >= CCI_MAX_PARALLEL || d[k].n == 0)
			continue;
		for (int i = 0; i < 3; i++)
			n[m][i] = cci_dot3(v[k].cam->R[i], T[2]);
		for (size_t i = 0; i < d[k].n; i++)
			c[0] += d[k].pts[i].x, c[1] += d[k].pts[i].y;
		c[0] /= (double)d[k].n, c[1] /= (double)d[k].n;
		for (size_t i = 0; i < d[k].n; i++)
			r2 += (d[k].pts[i].x - c[0]) * (d[k].pts[i].x - c[0]) +
			      (d[k].pts[i].y - c[1]) * (d[k].pts[i].y - c[1]);
		ext += sqrt(r2 / (double)d[k].n);
		m++;
	}
	fx = fabs(v[0].cam->in.alpha);
	if (m < 2 || !(fx > 0))
		return;
	ext /= m * fx;
	for (int a = 0; a < m; a++)
		for (int b = a + 1; b < m; b++) {
			double c[3];
			cci_cross3(n[a], n[b], c);
			worst = fmax(worst, atan2(sqrt(cci_dot3(c, c)),
			                          fabs(cci_dot3(n[a], n[b]))));
		}
	if (worst * ext < CCI_PARALLEL)
		cci_warn(err, "the %d boards are nearly parallel (normals at most "
		         "%.2g degrees apart over an extent of %.2g rad: %.2g, "
		         "below %g): the focal length and principal point are "
		         "poorly determined and their sigma not to be trusted; "
		         "tilt the target 20-45 degrees in different directions",
		         m, worst * 180 / CC_PI, ext, worst * ext, CCI_PARALLEL);
}

/* The shared intrinsics: best non-planar view, else Zhang. */
static cc_status init_intrinsics(init_view *iv, int nv, const cc_calib_opts *o,
                                 cc_intrinsics *in, cc_error *err)
{
	int best = -1, np = 0;
	double (*H)[3][3];
	cc_status s;

	for (int k = 0; k < nv; k++) {
		if (!iv[k].planar && (best < 0 || iv[k].cond < iv[best].cond))
			best = k;
		np += iv[k].planar;
	}
	if (best >= 0) {
		*in = iv[best].cam.in;
		return CC_OK;
	}
	if (np < 3 && !(np == 2 && (o->fix & CC_FIX_SKEW)))
		return cci_fail(err, CC_ERR_TOOFEW, NULL, 0,
		               "%d planar views: Zhang's method needs 3 or more "
		               "(2 with --zero-skew)", np);
	H = malloc((size_t)np * sizeof *H);
	if (H == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	for (int k = 0, j = 0; k < nv; k++)
		if (iv[k].planar)
			memcpy(H[j++], iv[k].H, sizeof *H);
	s = cci_zhang_K(H, np, (o->fix & CC_FIX_SKEW) != 0, in, NULL, err);
	free(H);
	return s;
}

/* Each view's starting pose, under the shared intrinsics. */
static cc_status init_poses(init_view *iv, int nv, const cc_intrinsics *in,
                            cc_error *err)
{
	for (int k = 0; k < nv; k++) {
		cc_camera *c = &iv[k].cam;
		if (iv[k].planar) {
			double R[3][3], t[3];
			cc_status s = cci_planar_pose(in, iv[k].H, R, t, err);
			if (s != CC_OK)
				return view_error(err, k, s);
			cci_planar_pose_world(R, t, iv[k].T, c->R, c->t);
		}
		c->in = *in;
		c->mirrored = in->beta < 0;
	}
	return CC_OK;
}

/* A fisheye lens: every view starts from design §3.10 together. */
static cc_status init_fisheye(const cc_view_data *d, int nv, init_view *iv,
                              cc_error *err)
{
	cci_view *v = calloc((size_t)nv, sizeof *v);
	int *planar = calloc((size_t)nv, sizeof *planar);
	cc_status s;

	if (v == NULL || planar == NULL) {
		free(v), free(planar);
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	}
	for (int k = 0; k < nv; k++) {
		memset(&iv[k], 0, sizeof iv[k]);
		v[k].pts = d[k].pts, v[k].n = d[k].n, v[k].cam = &iv[k].cam;
	}
	s = cci_fisheye_init(v, nv, planar, err);
	for (int k = 0; s == CC_OK && k < nv; k++)
		iv[k].planar = planar[k];
	free(v), free(planar);
	return s;
}

/* The rejection loop's view of a joint calibration. */
typedef struct {
	cci_view *v;
	int nv;
	const cc_calib_opts *o;
	cci_refine_result *rr;
} joint_fit;

static cc_status joint_refine(void *ctx, unsigned char *mask,
                              cc_error *err)
{
	joint_fit *x = ctx;

	(void)mask; /* the views' masks are slices of it */
	return cci_refine(x->v, x->nv, x->o, x->rr, err);
}

/* Every point of every view, in order, against the current fit (the
   board warped by it, when refined). */
static void joint_errors(void *ctx, double *e)
{
	joint_fit *x = ctx;
	int warp = x->o->warp_extent[0] > 0;
	size_t i = 0;

	for (int k = 0; k < x->nv; k++)
		for (size_t j = 0; j < x->v[k].n; j++, i++) {
			cc_corr c = x->v[k].pts[j];
			double r[2];
			if (warp)
				cc_board_warp(x->o->warp_extent, x->rr->warp, &c, 1);
			e[i] = cc_residual(x->v[k].cam, &c, r) == CC_OK
			               ? hypot(r[0], r[1]) : HUGE_VAL;
		}
}

static cc_status refine_views(cci_view *v, int nv, unsigned char *mask,
                              size_t total, const cc_calib_opts *o,
                              cci_refine_result *rr, cc_error *err)
{
	joint_fit x = { v, nv, o, rr };
	cci_reject r = { total, mask, o->reject, 0, joint_refine,
	                 joint_errors, &x, 0 };

	if (!(o->reject > 0))
		return cci_refine(v, nv, o, rr, err);
	return cci_reject_run(&r, NULL, err);
}

/* The starting cameras' errors over all views (fit.linear_rms_px). */
static void initial_fit(init_view *iv, const cc_view_data *d, int nv,
                        cc_reproj *out)
{
	memset(out, 0, sizeof *out);
	for (int k = 0; k < nv; k++) {
		cc_reproj r;
		cc_reprojection(&iv[k].cam, d[k].pts, d[k].n, &r);
		out->n += r.n;
		out->failed += r.failed;
		out->sse += r.sse;
		out->max = fmax(out->max, r.max);
	}
	out->rms = out->n > out->failed
	                   ? sqrt(out->sse / (double)(out->n - out->failed)) : 0;
}

/* A view's figures under its camera: of the warped board, when refined
   (wp: room for the view's points). */
static void view_fit(const cci_view *v, const cc_calib_opts *o,
                     const cci_refine_result *rr, cc_corr *wp,
                     cc_reproj *fit)
{
	const cc_corr *pts = v->pts;

	if (wp != NULL) {
		memcpy(wp, v->pts, v->n * sizeof *wp);
		cc_board_warp(o->warp_extent, rr->warp, wp, v->n);
		pts = wp;
	}
	cci_reprojection_masked(v->cam, pts, v->n, v->mask, fit);
}

static cc_status results(cci_view *v, int nv, const cc_calib_opts *o,
                         const cci_refine_result *rr,
                         cc_calib *out, cc_view_result *vr, cc_error *err)
{
	double sse = 0, mx = 0;
	size_t n = 0, bad = 0, most = 0;
	cc_corr *wp = NULL;

	for (int k = 0; k < nv; k++)
		most = v[k].n > most ? v[k].n : most;
	if (o->warp_extent[0] > 0) {
		if ((wp = malloc((most ? most : 1) * sizeof *wp)) == NULL)
			return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
		out->warp = 1;
		memcpy(out->warp_k, rr->warp, sizeof out->warp_k);
		memcpy(out->warp_sigma, rr->warp_sigma, sizeof out->warp_sigma);
		memcpy(out->warp_extent, o->warp_extent, sizeof out->warp_extent);
	}
	out->nviews = nv;
	out->views = vr;
	out->loss = o->loss;
	out->loss_scale = cci_loss_scale(o);
	cci_refine_copy(rr, out);
	out->cam = *v[0].cam;
	for (int k = 0; k < nv; k++) {
		vr[k].cam = *v[k].cam;
		vr[k].n = v[k].n;
		vr[k].inliers = o->inliers && v[k].mask ? v[k].mask : NULL;
		view_fit(&v[k], o, rr, wp, &vr[k].fit);
		sse += vr[k].fit.sse;
		mx = fmax(mx, vr[k].fit.max);
		n += vr[k].fit.n;
		bad += vr[k].fit.failed;
		for (size_t j = 0; v[k].mask && j < v[k].n; j++)
			out->nrejected += !v[k].mask[j];
		out->ninput += v[k].n;
	}
	out->final.n = n;
	out->final.failed = bad;
	out->final.sse = sse;
	out->final.max = mx;
	out->final.rms = n > bad ? sqrt(sse / (double)(n - bad)) : 0;
	free(wp);
	return CC_OK;
}

/* The refinement's views, with a mask each when rejecting. */
static cc_status make_views(const cc_view_data *d, int nv, init_view *iv,
                            const cc_calib_opts *o, cci_view *v,
                            unsigned char **mask, size_t *total)
{
	size_t off = 0;

	*total = 0;
	for (int k = 0; k < nv; k++)
		*total += d[k].n;
	*mask = o->inliers;
	if (o->reject > 0 && *mask == NULL &&
	    (*mask = malloc(*total ? *total : 1)) == NULL)
		return CC_ERR_NOMEM;
	if (*mask != NULL)
		memset(*mask, 1, *total);
	for (int k = 0; k < nv; off += d[k].n, k++) {
		v[k].pts = d[k].pts;
		v[k].n = d[k].n;
		v[k].mask = o->reject > 0 ? *mask + off : NULL;
		v[k].cam = &iv[k].cam;
	}
	return CC_OK;
}

/*
 * Points behind a view's starting camera: rejected when rejecting (they
 * are outliers whose error cannot be measured), else an error naming the
 * view (design §8.2).
 */
static cc_status drop_behind(cci_view *v, int nv, const cc_calib_opts *o,
                             cc_error *err)
{
	for (int k = 0; k < nv; k++) {
		const cc_camera *c = v[k].cam;
		size_t nb = 0;
		for (size_t j = 0; j < v[k].n; j++) {
			double P[3] = { v[k].pts[j].X, v[k].pts[j].Y, v[k].pts[j].Z };
			if (cci_dot3(c->R[2], P) + c->t[2] > 0)
				continue;
			if (o->reject > 0)
				((unsigned char *)v[k].mask)[j] = 0;
			else
				nb++;
		}
		if (nb > 0)
			return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
			                "view %d: %zu of %zu points are behind the "
			                "camera: the correspondences are "
			                "inconsistent", k + 1, nb, v[k].n);
	}
	return CC_OK;
}

/* The views' points together, at most CC_MAX_POINTS (views may share
   their points, so no memory bounds the sum). */
static cc_status count_points(const cc_view_data *views, int nviews,
                              cc_error *err)
{
	size_t total = 0;

	for (int k = 0; k < nviews; k++)
		if (cci_add_size(&total, views[k].n) ||
		    total > CC_MAX_POINTS)
			return cci_fail(err, CC_ERR_LIMIT, NULL, 0, "views 1 to "
			               "%d: more than the %zu points one "
			               "calibration takes", k + 1, CC_MAX_POINTS);
	return CC_OK;
}

/* 1 when views a and b hold the same points, all five coordinates. */
static int same_view(const cc_view_data *a, const cc_view_data *b)
{
	if (a->n != b->n || a->n == 0)
		return 0;
	for (size_t i = 0; i < a->n; i++) {
		const cc_corr *p = &a->pts[i], *q = &b->pts[i];
		if (p->x != q->x || p->y != q->y || p->X != q->X ||
		    p->Y != q->Y || p->Z != q->Z)
			return 0;
	}
	return 1;
}

/*
 * A view that repeats an earlier one point for point (a file given twice,
 * a corners.vnl concatenated with itself) weighs twice in the fit, as a
 * repeated point does: the uncertainties shrink (by sqrt 2 when all are
 * doubled).  Kept, with a warning naming the first few.
 */
static void warn_view_repeats(const cc_view_data *views, int nviews,
                              cc_error *err)
{
	char list[160] = "";
	size_t used = 0;
	int count = 0;

	for (int k = 1; k < nviews; k++)
		for (int j = 0; j < k; j++) {
			if (!same_view(&views[j], &views[k]))
				continue;
			if (++count <= 4 && used < sizeof list)
				used += (size_t)snprintf(list + used, sizeof list - used,
				                         "%sview %d = view %d",
				                         count > 1 ? ", " : "", k + 1,
				                         j + 1);
			break;
		}
	if (count > 0)
		cci_warn(err, "%d of %d views repeat%s an earlier view exactly "
		         "(%s%s); a repeat counts again in the fit, so the "
		         "uncertainties come out too small", count, nviews,
		         count == 1 ? "s" : "", list, count > 4 ? ", ..." : "");
}

cc_status cc_calibrate_joint(const cc_view_data *views, int nviews,
                             const cc_calib_opts *o, cc_calib *out,
                             cc_view_result *vres, cc_error *err)
{
	init_view *iv;
	cci_view *v;
	unsigned char *mask = NULL;
	cc_intrinsics in;
	cci_refine_result rr;
	cc_calib_opts oo;
	size_t total = 0;
	cc_status s;

	if (views == NULL || nviews < 1 || o == NULL || out == NULL ||
	    vres == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "cc_calibrate_joint: no views, options or result");
	cci_calib_init(out, 0);
	if ((s = cc_calib_check(o, nviews, err)) != CC_OK ||
	    (s = count_points(views, nviews, err)) != CC_OK)
		return s;
	oo = *o;
	oo.loss_scale = cci_loss_scale(o);
	iv = calloc((size_t)nviews, sizeof *iv);
	v = calloc((size_t)nviews, sizeof *v);
	if (iv == NULL || v == NULL) {
		s = cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
		goto out;
	}
	if (o->dist == CC_DIST_FISHEYE) {
		s = init_fisheye(views, nviews, iv, err);
	} else {
		for (int k = 0; k < nviews && s == CC_OK; k++)
			if ((s = init_one(&views[k], o, &iv[k], err)) != CC_OK)
				s = view_error(err, k, s);
		if (s == CC_OK)
			s = same_handedness(iv, nviews, err);
		if (s == CC_OK)
			s = init_intrinsics(iv, nviews, o, &in, err);
		if (s == CC_OK)
			s = init_poses(iv, nviews, &in, err);
	}
	if (s == CC_OK && (s = make_views(views, nviews, iv, o, v, &mask,
	                                  &total)) != CC_OK)
		s = cci_fail(err, s, NULL, 0, "out of memory");
	if (s == CC_OK)
		initial_fit(iv, views, nviews, &out->linear);
	/* a fisheye lens sees beyond 90 degrees: Z <= 0 is in its view */
	if (s == CC_OK && o->dist != CC_DIST_FISHEYE)
		s = drop_behind(v, nviews, o, err);
	if (s == CC_OK)
		s = refine_views(v, nviews, mask, total, &oo, &rr, err);
	if (s == CC_OK)
		s = results(v, nviews, o, &rr, out, vres, err);
	if (s == CC_OK && o->dist == CC_DIST_FISHEYE)
		s = cci_fisheye_credible(v, nviews, o->loss != CC_LOSS_NONE, err);
	if (s == CC_OK)
		parallel_check(views, v, nviews, err);
	for (int k = 0; s == CC_OK && k < nviews; k++) {
		vres[k].planar = iv[k].planar;
		cci_warn_repeats(views[k].pts, views[k].n, k + 1, err);
	}
	if (s == CC_OK)
		warn_view_repeats(views, nviews, err);
	out->inliers = o->inliers;
	if (s == CC_OK && out->cam.mirrored)
		cci_warn(err, "the pixel frame is mirrored relative to the world "
		         "(e.g. image y measured upwards): beta is negative");
out:
	if (mask != o->inliers)
		free(mask);
	free(iv);
	free(v);
	return s;
}

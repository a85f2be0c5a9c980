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
#include "planar.h"
#include "refine.h"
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
	s = cc_plane_frame(v->pts, v->n, iv->T, &thick, err);
	if (s == CC_OK) {
		iv->planar = 1;
		return cc_homography(v->pts, v->n, iv->T, iv->H, &rms, err);
	}
	if (s != CC_ERR_DEGENERATE || !(thick >= CC_PLANE_TOL))
		return s; /* collinear, coincident, ... */
	s = cc_dlt(v->pts, v->n, o->dlt_flags, &d, err);
	if (s == CC_OK)
		s = cc_decompose(d.M, v->pts, v->n, &iv->cam, NULL, err);
	iv->cond = d.cond;
	return s;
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
		return cc_fail(err, CC_ERR_TOOFEW, NULL, 0,
		               "%d planar views: Zhang's method needs 3 or more "
		               "(2 with --zero-skew)", np);
	H = malloc((size_t)np * sizeof *H);
	if (H == NULL)
		return cc_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	for (int k = 0, j = 0; k < nv; k++)
		if (iv[k].planar)
			memcpy(H[j++], iv[k].H, sizeof *H);
	s = cc_zhang_K(H, np, (o->fix & CC_FIX_SKEW) != 0, in, NULL, err);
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
			cc_status s = cc_planar_pose(in, iv[k].H, R, t, err);
			if (s != CC_OK)
				return view_error(err, k, s);
			cc_planar_pose_world(R, t, iv[k].T, c->R, c->t);
		}
		c->in = *in;
		c->mirrored = in->beta < 0;
	}
	return CC_OK;
}

/* Judge every point of every view against the current fit. */
static int remask_views(cc_view *v, int nv, double K, double *e,
                        size_t total)
{
	size_t m = 0, i = 0;
	double thr;
	int changed = 0;

	for (int k = 0; k < nv; k++)
		for (size_t j = 0; j < v[k].n; j++) {
			double r[2];
			e[i] = cc_residual(v[k].cam, &v[k].pts[j], r) == CC_OK
			               ? hypot(r[0], r[1]) : HUGE_VAL;
			if (v[k].mask[j])
				e[total + m++] = e[i];
			i++;
		}
	thr = K * cc_robust_scale(e + total, m);
	for (int k = 0, i2 = 0; k < nv; k++)
		for (size_t j = 0; j < v[k].n; j++, i2++) {
			unsigned char in = e[i2] <= thr;
			changed |= in != v[k].mask[j];
			((unsigned char *)v[k].mask)[j] = in;
		}
	return changed;
}

static cc_status refine_views(cc_view *v, int nv, size_t total,
                              const cc_calib_opts *o, cc_refine_result *rr,
                              cc_error *err)
{
	double *e;
	cc_status s = cc_refine(v, nv, o, rr, err);

	if (s != CC_OK || !(o->reject > 0))
		return s;
	e = malloc(2 * total * sizeof *e);
	if (e == NULL)
		return cc_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	for (int pass = 0; s == CC_OK && pass < 50; pass++) {
		if (!remask_views(v, nv, o->reject, e, total))
			break;
		s = cc_refine(v, nv, o, rr, err);
	}
	free(e);
	return s;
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

static void results(cc_view *v, int nv, const cc_calib_opts *o,
                    const cc_refine_result *rr,
                    cc_calib *out, cc_view_result *vr)
{
	double sse = 0, mx = 0;
	size_t n = 0, bad = 0;

	out->nviews = nv;
	out->views = vr;
	out->loss = o->loss;
	out->loss_scale = o->loss_scale > 0 ? o->loss_scale : 1;
	cc_refine_copy(rr, out);
	out->cam = *v[0].cam;
	for (int k = 0; k < nv; k++) {
		vr[k].cam = *v[k].cam;
		cc_reprojection_masked(v[k].cam, v[k].pts, v[k].n, v[k].mask,
		                       &vr[k].fit);
		sse += vr[k].fit.sse;
		mx = fmax(mx, vr[k].fit.max);
		n += vr[k].fit.n;
		bad += vr[k].fit.failed;
		for (size_t j = 0; v[k].mask && j < v[k].n; j++)
			out->nrejected += !v[k].mask[j];
	}
	out->final.n = n;
	out->final.failed = bad;
	out->final.sse = sse;
	out->final.max = mx;
	out->final.rms = n > bad ? sqrt(sse / (double)(n - bad)) : 0;
}

static cc_status check_joint_opts(int nviews, const cc_calib_opts *o,
                                  cc_error *err)
{
	if (nviews < 1)
		return cc_fail(err, CC_ERR_INVAL, NULL, 0, "no views");
	if (o->affine || o->ransac || !o->nonlinear)
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "joint calibration is a perspective refinement: "
		               "not with --model affine, --ransac or --linear");
	return CC_OK;
}

/* The refinement's views, with a mask each when rejecting. */
static cc_status make_views(const cc_view_data *d, int nv, init_view *iv,
                            const cc_calib_opts *o, cc_view *v,
                            unsigned char **mask, size_t *total)
{
	*total = 0;
	for (int k = 0; k < nv; k++)
		*total += d[k].n;
	*mask = NULL;
	if (o->reject > 0) {
		*mask = malloc(*total ? *total : 1);
		if (*mask == NULL)
			return CC_ERR_NOMEM;
		memset(*mask, 1, *total);
	}
	for (int k = 0, off = 0; k < nv; off += (int)d[k].n, k++) {
		v[k].pts = d[k].pts;
		v[k].n = d[k].n;
		v[k].mask = *mask ? *mask + off : NULL;
		v[k].cam = &iv[k].cam;
	}
	return CC_OK;
}

cc_status cc_calibrate_joint(const cc_view_data *views, int nviews,
                             const cc_calib_opts *o, cc_calib *out,
                             cc_view_result *vres, cc_error *err)
{
	init_view *iv;
	cc_view *v;
	unsigned char *mask = NULL;
	cc_intrinsics in;
	cc_refine_result rr;
	size_t total = 0;
	cc_status s;

	memset(out, 0, sizeof *out);
	out->has_pose = 1;
	if ((s = check_joint_opts(nviews, o, err)) != CC_OK)
		return s;
	iv = calloc((size_t)nviews, sizeof *iv);
	v = calloc((size_t)nviews, sizeof *v);
	if (iv == NULL || v == NULL) {
		s = cc_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
		goto out;
	}
	for (int k = 0; k < nviews && s == CC_OK; k++)
		if ((s = init_one(&views[k], o, &iv[k], err)) != CC_OK)
			s = view_error(err, k, s);
	if (s == CC_OK)
		s = init_intrinsics(iv, nviews, o, &in, err);
	if (s == CC_OK)
		s = init_poses(iv, nviews, &in, err);
	if (s == CC_OK && (s = make_views(views, nviews, iv, o, v, &mask,
	                                  &total)) != CC_OK)
		s = cc_fail(err, s, NULL, 0, "out of memory");
	if (s == CC_OK)
		initial_fit(iv, views, nviews, &out->linear);
	if (s == CC_OK)
		s = refine_views(v, nviews, total, o, &rr, err);
	if (s == CC_OK)
		results(v, nviews, o, &rr, out, vres);
	for (int k = 0; s == CC_OK && k < nviews; k++)
		vres[k].planar = iv[k].planar;
out:
	free(mask);
	free(iv);
	free(v);
	return s;
}

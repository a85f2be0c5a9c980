/*
 * rig_yaml.c - camcal's rig file (camcal(5) RIG FILES): every camera with
 * the keys of a camcal camera file, its transform from the reference
 * camera, its baseline, sigma and covariance; the stereo rectification;
 * the fit of the whole rig.  Read back to the same doubles, so that
 * writing a rig read from a file gives the same bytes.
 */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "emit.h"
#include "reader.h"
#include "rigfile.h"

static const char *const POSE[6] = { "rx", "ry", "rz", "tx", "ty", "tz" };

/* Derived figures (the baseline) agree with the primary ones to this. */
#define TOL 1e-9

static void put_size(cci_ye *y, int w, int h)
{
	double sz[2] = { w, h };

	if (w > 0 && h > 0)
		cci_ye_str(y, "image_size"), cci_ye_vec(y, sz, 2);
}

static void put_sigma(cci_ye *y, const char *key, double s)
{
	if (s >= 0)
		cci_ye_str(y, key), cci_ye_num(y, s);
}

/* The camera's fit over its views, when it has one. */
static void put_camera_fit(cci_ye *y, const cc_reproj *f)
{
	if (f->n == 0)
		return;
	cci_ye_str(y, "fit");
	cci_ye_map(y, 0);
	cci_ye_str(y, "points"), cci_ye_int(y, (long)f->n);
	cci_ye_str(y, "rms_px"), cci_ye_num(y, f->rms);
	cci_ye_str(y, "max_px"), cci_ye_num(y, f->max);
	cci_put_worst(y, f);
	cci_ye_map_end(y);
}

/* The 1-sigma of the intrinsics and distortion, the pose, the baseline. */
static void put_uncertainty(cci_ye *y, const cc_rig_camera *rc,
                            const cc_calib *c)
{
	int any = rc->sigma_fy >= 0 || rc->sigma_baseline >= 0;

	for (int i = 0; i < CC_P_COUNT; i++)
		any |= rc->sigma[i] >= 0;
	for (int i = 0; i < 6; i++)
		any |= rc->sigma_pose[i] >= 0;
	if (!any)
		return;
	cci_ye_str(y, "uncertainty");
	cci_ye_map(y, 0);
	cci_put_sigmas(y, c);
	for (int i = 0; i < 6; i++)
		put_sigma(y, POSE[i], rc->sigma_pose[i]);
	put_sigma(y, "baseline", rc->sigma_baseline);
	cci_ye_map_end(y);
}

static void put_camera(cci_ye *y, const cc_rig *r, int k)
{
	const cc_rig_camera *rc = &r->cams[k];
	cc_calib c;

	cc_rig_camera_calib(r, k, &c);
	cci_ye_map(y, 0);
	cci_ye_str(y, "name"), cci_ye_str(y, rc->name);
	put_size(y, rc->cam.width, rc->cam.height);
	cci_put_geometry(y, &rc->cam, 1);
	cci_ye_str(y, "baseline"), cci_ye_num(y, rc->baseline);
	cci_ye_str(y, "instants"), cci_ye_int(y, rc->nviews);
	cci_ye_str(y, "planar"), cci_ye_bool(y, rc->planar);
	put_camera_fit(y, &rc->fit);
	put_uncertainty(y, rc, &c);
	cci_put_covariance(y, &c);
	cci_ye_map_end(y);
}

static void put_rect(cci_ye *y, const cc_stereo_rect *q)
{
	cci_ye_str(y, "rectification");
	cci_ye_map(y, 0);
	cci_ye_str(y, "alpha"), cci_ye_num(y, q->alpha);
	put_size(y, q->width, q->height);
	cci_ye_str(y, "vertical"), cci_ye_bool(y, q->vertical);
	cci_ye_str(y, "R1"), cci_ye_mat(y, &q->R1[0][0], 3, 3);
	cci_ye_str(y, "R2"), cci_ye_mat(y, &q->R2[0][0], 3, 3);
	cci_ye_str(y, "P1"), cci_ye_mat(y, &q->P1[0][0], 3, 4);
	cci_ye_str(y, "P2"), cci_ye_mat(y, &q->P2[0][0], 3, 4);
	cci_ye_str(y, "Q"), cci_ye_mat(y, &q->Q[0][0], 4, 4);
	cci_ye_str(y, "E"), cci_ye_mat(y, &q->E[0][0], 3, 3);
	cci_ye_str(y, "F"), cci_ye_mat(y, &q->F[0][0], 3, 3);
	cci_ye_map_end(y);
}

static void put_fit(cci_ye *y, const cc_rig *r)
{
	if (r->final.n == 0) {
		/* read from an OpenCV stereo file: the RMS is all it has */
		if (r->final.rms > 0) {
			cci_ye_str(y, "fit");
			cci_ye_map(y, 0);
			cci_ye_str(y, "rms_px"), cci_ye_num(y, r->final.rms);
			cci_ye_map_end(y);
		}
		return;
	}
	cci_ye_str(y, "fit");
	cci_ye_map(y, 0);
	cci_ye_str(y, "points"), cci_ye_int(y, (long)r->final.n);
	cci_ye_str(y, "rms_px"), cci_ye_num(y, r->final.rms);
	cci_ye_str(y, "max_px"), cci_ye_num(y, r->final.max);
	cci_ye_str(y, "sigma_px"), cci_ye_num(y, r->sigma_hat);
	cci_ye_str(y, "iterations"), cci_ye_int(y, r->lm.iterations);
	cci_ye_str(y, "termination"), cci_ye_str(y, cc_lm_reason_str(r->lm.reason));
	cci_ye_str(y, "instants"), cci_ye_int(y, r->ninstants);
	cci_ye_str(y, "free_parameters"), cci_ye_int(y, r->nfree);
	cci_ye_map_end(y);
}

cc_status cci_rig_write_camcal(FILE *f, const cc_rig *r, cc_error *err)
{
	cci_ye y;

	if (cci_ye_begin(&y, f, 0) != 0)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "YAML emitter failed");
	cci_ye_str(&y, "camcal"), cci_ye_int(&y, 1);
	cci_ye_str(&y, "model"), cci_ye_str(&y, "rig");
	cci_ye_str(&y, "reference"), cci_ye_str(&y, r->cams[0].name);
	cci_ye_str(&y, "cameras");
	cci_ye_seq(&y, 0);
	for (int k = 0; k < r->ncams; k++)
		put_camera(&y, r, k);
	cci_ye_seq_end(&y);
	if (r->rectified)
		put_rect(&y, &r->rect);
	put_fit(&y, r);
	if (cci_ye_end(&y) != 0)
		return cci_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		                strerror(errno));
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* Reading                                                             */

/* A figure of m (in: its name) that must not be negative. */
static cc_status nonneg(cci_yr *r, yaml_node_t *m, const char *in,
                        const char *key, double *v, cc_error *err)
{
	cc_status s = cci_rd_num(r, m, in, key, v, err);

	if (s == CC_OK && !(*v >= 0))
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_at(r, m, key),
		                "'%s.%s' must not be negative", in, key);
	return s;
}

/* image_size of m, when present: two integers 1 to CC_MAX_SIDE. */
static cc_status get_size(cci_yr *r, yaml_node_t *m, const char *in, int *w,
                          int *h, cc_error *err)
{
	double sz[2];
	cc_status s;

	if (cci_yr_get(r, m, "image_size") == NULL)
		return CC_OK;
	if ((s = cci_rd_vec(r, m, in, "image_size", sz, 2, err)))
		return s;
	for (int i = 0; i < 2; i++)
		if (sz[i] != floor(sz[i]) || sz[i] < 1 || sz[i] > CC_MAX_SIDE)
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			                cci_rd_at(r, m, "image_size"), "'%s.image_size' "
			                "must be two integers from 1 to %d", in,
			                CC_MAX_SIDE);
	*w = (int)sz[0], *h = (int)sz[1];
	return CC_OK;
}

/* camcal: 1, model: rig, and reference naming the first camera. */
static cc_status get_header(cci_yr *r, yaml_node_t *root, yaml_node_t **ref,
                            cc_error *err)
{
	yaml_node_t *n;
	double v;
	cc_status s;

	if ((s = cci_rd_num(r, root, NULL, "camcal", &v, err)))
		return s;
	n = cci_yr_get(r, root, "camcal");
	if (v != 1)
		return cci_fail(err, v == floor(v) && v > 1 ? CC_ERR_UNSUPPORTED
		                                           : CC_ERR_FORMAT,
		                r->name, cci_rd_line(n), "camcal file version %s: "
		                "this camcal reads version 1", cci_yr_text(n));
	if ((s = cci_rd_get(r, root, NULL, "model", YAML_SCALAR_NODE, 1, &n,
	                    err)))
		return s;
	if (strcmp(cci_yr_text(n), "rig") != 0)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(n),
		                "'model' of a rig file must be rig");
	return cci_rd_get(r, root, NULL, "reference", YAML_SCALAR_NODE, 1, ref,
	                  err);
}

/* The camera's fit, when it has one. */
static cc_status get_camera_fit(cci_yr *r, yaml_node_t *m, cc_reproj *fit,
                                cc_error *err)
{
	yaml_node_t *f;
	long pts;
	cc_status s;

	if ((s = cci_rd_get(r, m, "cameras", "fit", YAML_MAPPING_NODE, 0, &f,
	                    err)) || f == NULL)
		return s;
	if ((s = cci_rd_int(r, f, "fit", "points", 0, (long)CC_MAX_POINTS,
	                    &pts, err)) ||
	    (s = nonneg(r, f, "fit", "rms_px", &fit->rms, err)) ||
	    (s = nonneg(r, f, "fit", "max_px", &fit->max, err)))
		return s;
	fit->n = (size_t)pts;
	return cci_read_worst(r, f, "fit", fit->n, fit, err);
}

/* The pose's and the baseline's 1-sigma (the rest: the camera reader). */
static cc_status get_pose_sigma(cci_yr *r, yaml_node_t *m, cc_rig_camera *rc,
                                cc_error *err)
{
	yaml_node_t *u = cci_yr_get(r, m, "uncertainty");
	cc_status s;

	for (int i = 0; i < 7; i++) {
		const char *key = i < 6 ? POSE[i] : "baseline";
		double *v = i < 6 ? &rc->sigma_pose[i] : &rc->sigma_baseline;
		if (cci_yr_get(r, u, key) != NULL &&
		    (s = nonneg(r, u, "uncertainty", key, v, err)))
			return s;
	}
	return CC_OK;
}

/* Whether the covariance of m names the pose (rx ..). */
static int cov_has_pose(cci_yr *r, yaml_node_t *m)
{
	yaml_node_t *n = cci_yr_get(r, cci_yr_get(r, m, "covariance"), "names");
	yaml_node_item_t *it;

	if (n == NULL || n->type != YAML_SEQUENCE_NODE)
		return 0;
	for (it = n->data.sequence.items.start; it < n->data.sequence.items.top;
	     it++) {
		const char *t = cci_yr_text(yaml_document_get_node(&r->doc, *it));
		if (t != NULL && strcmp(t, "rx") == 0)
			return 1;
	}
	return 0;
}

/*
 * The baseline's 1-sigma, sqrt(t' C_t t) / |t| of the covariance's rows
 * of t, as the solver gives it: the figure the file has must be that.
 */
static cc_status baseline_sigma(cci_yr *r, yaml_node_t *u, const cc_calib *c,
                                const cc_rig_camera *rc, cc_error *err)
{
	const cc_covariance *cv = &c->cov;
	double b = cci_norm3(c->cam.t), v = 0, d = -1;
	int at[3];

	if (!(rc->sigma_baseline >= 0))
		return CC_OK;
	for (int i = 0; i < 3; i++) {
		at[i] = 0;
		while (at[i] < cv->n && cv->idx[at[i]] != CC_P_TX + i)
			at[i]++;
	}
	if (b > 0 && at[0] < cv->n && at[1] < cv->n && at[2] < cv->n) {
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				v += c->cam.t[i] * c->cam.t[j] *
				     cv->C[at[i] * cv->n + at[j]];
		d = sqrt(fmax(v, 0)) / b;
	}
	if (d < 0)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, u, "baseline"), "'uncertainty."
		                "baseline' is %.17g, but 'covariance' has no rows "
		                "of t%s to give it", rc->sigma_baseline,
		                b > 0 ? "" : " (or t is 0)");
	if (!(fabs(rc->sigma_baseline - d) <= 1e-4 * d))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, u, "baseline"), "'uncertainty."
		                "baseline' is %.17g, but 'covariance' gives %.17g: "
		                "it is sqrt(t' C t) / |t| of the rows of t",
		                rc->sigma_baseline, d);
	return CC_OK;
}

/*
 * The covariance (its pose rows when it names them: the reference has
 * none) and the pose's 1-sigma as its diagonal, as camcal_cov.c checks
 * the intrinsics'.
 */
static cc_status get_cov(cci_yr *r, yaml_node_t *m, cc_calib *c,
                         cc_rig_camera *rc, cc_error *err)
{
	yaml_node_t *u = cci_yr_get(r, m, "uncertainty");
	cc_status s;

	c->has_pose = cov_has_pose(r, m);
	s = cci_read_covariance(r, m, c, err);
	c->has_pose = 1;
	if (s != CC_OK || c->cov.n == 0)
		return s;
	for (int i = 0; i < 6; i++) {
		int a = 0;
		double d;
		if (!(rc->sigma_pose[i] >= 0))
			continue;
		while (a < c->cov.n && c->cov.idx[a] != CC_P_RX + i)
			a++;
		d = a < c->cov.n ? sqrt(c->cov.C[a * c->cov.n + a]) : -1;
		if (!(fabs(rc->sigma_pose[i] - d) <= 1e-4 * d))
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			                cci_rd_at(r, u, POSE[i]), "'uncertainty.%s' "
			                "is %.17g, but 'covariance' gives %.17g: the "
			                "uncertainty is the covariance's diagonal",
			                POSE[i], rc->sigma_pose[i], d);
	}
	return baseline_sigma(r, u, c, rc, err);
}

/* The reference's frame is the rig's: R = I, t = 0 exactly. */
static cc_status check_reference(cci_yr *r, yaml_node_t *m,
                                 const cc_camera *cam, cc_error *err)
{
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			if (cam->R[i][j] != (i == j) || cam->t[i] != 0)
				return cci_fail(err, CC_ERR_FORMAT, r->name,
				                cci_rd_at(r, m, cam->t[i] != 0 ? "t" : "R"),
				                "the first camera is the reference: its "
				                "'R' must be I and its 't' 0");
	return CC_OK;
}

/* The baseline, |t|: the distance of the camera's centre from the
   reference's (written from the solver's figure, checked against t). */
static cc_status get_baseline(cci_yr *r, yaml_node_t *m, cc_rig_camera *rc,
                              cc_error *err)
{
	double b = cci_norm3(rc->cam.t);
	cc_status s = nonneg(r, m, "cameras", "baseline", &rc->baseline, err);

	if (s == CC_OK && !(fabs(rc->baseline - b) <= TOL * b))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, m, "baseline"), "'baseline' is %.17g "
		                "but |t| is %.17g: the file was edited?",
		                rc->baseline, b);
	return s;
}

/* Camera k, mapping m. */
static cc_status get_camera(cci_yr *r, yaml_node_t *m, cc_rig *rig, int k,
                            cc_error *err)
{
	cc_rig_camera *rc = &rig->cams[k];
	cc_calib c;
	yaml_node_t *n;
	long inst;
	cc_status s;

	if (m->type != YAML_MAPPING_NODE)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(m),
		                "each of 'cameras' must be a mapping");
	memset(&c, 0, sizeof c);
	c.cam = rc->cam;
	memcpy(c.sigma, rc->sigma, sizeof c.sigma);
	c.sigma_fy = -1;
	if ((s = cci_rd_get(r, m, "cameras", "name", YAML_SCALAR_NODE, 1, &n,
	                    err)) ||
	    (s = cci_rig_name(r, cci_rd_line(n), cci_yr_text(n), rig, k, err)) ||
	    (s = get_size(r, m, "cameras", &c.cam.width, &c.cam.height, err)) ||
	    (s = cci_read_camcal_camera(r, m, &c, err)))
		return s;
	if (!c.has_pose)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(m),
		                "missing key 'R' and 't' of camera '%s': its "
		                "transform from the reference", rc->name);
	rc->cam = c.cam;
	if ((k == 0 && (s = check_reference(r, m, &c.cam, err))) ||
	    (s = get_baseline(r, m, rc, err)) ||
	    (s = cci_rd_int(r, m, "cameras", "instants", 0, 1000000000L, &inst,
	                    err)) ||
	    (s = cci_rd_bool(r, m, "cameras", "planar", &rc->planar, err)) ||
	    (s = get_camera_fit(r, m, &rc->fit, err)) ||
	    (s = get_pose_sigma(r, m, rc, err)) ||
	    (s = get_cov(r, m, &c, rc, err)))
		return s;
	if (inst > rig->ninstants)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, m, "instants"), "'instants' is %ld, "
		                "more than the rig's 'fit.instants' (%d): the file "
		                "was edited?", inst, rig->ninstants);
	rc->nviews = (int)inst;
	memcpy(rc->sigma, c.sigma, sizeof c.sigma);
	rc->sigma_fy = c.sigma_fy;
	rc->cov = c.cov;
	return CC_OK;
}

static cc_status get_cameras(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                             cc_error *err)
{
	yaml_node_t *list;
	yaml_node_item_t *it;
	long n;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "cameras", YAML_SEQUENCE_NODE, 1,
	                    &list, err)))
		return s;
	n = (long)(list->data.sequence.items.top -
	           list->data.sequence.items.start);
	if (n < 2 || n > CC_RIG_MAXCAMS)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, root, "cameras"), "'cameras' lists "
		                "%ld: a rig has 2 to %d cameras", n, CC_RIG_MAXCAMS);
	for (it = list->data.sequence.items.start;
	     it < list->data.sequence.items.top; it++) {
		int k = (int)(it - list->data.sequence.items.start);
		const char *nm = rig->cams[k].name; /* set once it is read */
		if ((s = get_camera(r, yaml_document_get_node(&r->doc, *it), rig,
		                    k, err)) == CC_OK)
			continue;
		if (err != NULL && s == CC_ERR_FORMAT)
			cci_fail(err, s, r->name, err->line, "camera %d%s%s%s: %s",
			         k, nm[0] ? " ('" : "", nm, nm[0] ? "')" : "",
			         err->msg);
		return s;
	}
	rig->ncams = (int)n;
	return CC_OK;
}

static cc_status get_rect(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                          cc_error *err)
{
	static const char *const in = "rectification";
	cc_stereo_rect *q = &rig->rect;
	yaml_node_t *m;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, in, YAML_MAPPING_NODE, 0, &m, err)) ||
	    m == NULL)
		return s;
	if ((s = cci_rd_num(r, m, in, "alpha", &q->alpha, err)) ||
	    (s = get_size(r, m, in, &q->width, &q->height, err)) ||
	    (s = cci_rd_bool(r, m, in, "vertical", &q->vertical, err)) ||
	    (s = cci_rd_rows(r, m, in, "R1", &q->R1[0][0], 3, 3, err)) ||
	    (s = cci_rd_rotation(r, cci_rd_at(r, m, "R1"), "rectification.R1",
	                         q->R1, err)) ||
	    (s = cci_rd_rows(r, m, in, "R2", &q->R2[0][0], 3, 3, err)) ||
	    (s = cci_rd_rotation(r, cci_rd_at(r, m, "R2"), "rectification.R2",
	                         q->R2, err)) ||
	    (s = cci_rd_rows(r, m, in, "P1", &q->P1[0][0], 3, 4, err)) ||
	    (s = cci_rd_rows(r, m, in, "P2", &q->P2[0][0], 3, 4, err)) ||
	    (s = cci_rd_rows(r, m, in, "Q", &q->Q[0][0], 4, 4, err)) ||
	    (s = cci_rd_rows(r, m, in, "E", &q->E[0][0], 3, 3, err)) ||
	    (s = cci_rd_rows(r, m, in, "F", &q->F[0][0], 3, 3, err)))
		return s;
	if (!(q->alpha == -1 || (q->alpha >= 0 && q->alpha <= 1)))
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_at(r, m, "alpha"),
		                "'rectification.alpha' must be -1 or from 0 to 1");
	rig->rectified = 1;
	return CC_OK;
}

/* The rig's fit, when it has one. */
static cc_status get_fit(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                         cc_error *err)
{
	yaml_node_t *m, *n;
	long pts, it, inst, nfree;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "fit", YAML_MAPPING_NODE, 0, &m,
	                    err)) || m == NULL)
		return s;
	if ((s = nonneg(r, m, "fit", "rms_px", &rig->final.rms, err)))
		return s;
	if (cci_yr_get(r, m, "points") == NULL)
		return CC_OK; /* a rig converted from OpenCV: the RMS only */
	/* a fit of no point is not written: it would pass for OpenCV's */
	if ((s = cci_rd_int(r, m, "fit", "points", 1, (long)CC_MAX_POINTS,
	                    &pts, err)) ||
	    (s = nonneg(r, m, "fit", "max_px", &rig->final.max, err)) ||
	    (s = nonneg(r, m, "fit", "sigma_px", &rig->sigma_hat, err)) ||
	    (s = cci_rd_int(r, m, "fit", "iterations", 0, 1000000000L, &it,
	                    err)) ||
	    (s = cci_rd_get(r, m, "fit", "termination", YAML_SCALAR_NODE, 1, &n,
	                    err)) ||
	    (s = cci_rd_int(r, m, "fit", "instants", 0, 1000000000L, &inst,
	                    err)) ||
	    (s = cci_rd_int(r, m, "fit", "free_parameters", 0, 1000000000L,
	                    &nfree, err)))
		return s;
	if (pts > 0 && inst < 1)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, m, "instants"), "'fit.instants' is "
		                "%ld, but the cameras saw %ld points: at least one "
		                "instant (the file was edited?)", inst, pts);
	rig->final.n = rig->used = (size_t)pts;
	rig->lm.iterations = (int)it;
	rig->ninstants = (int)inst;
	rig->nfree = (int)nfree;
	for (int i = 0; i <= CC_LM_NUMERIC; i++)
		if (strcmp(cci_yr_text(n), cc_lm_reason_str((cc_lm_reason)i)) == 0) {
			rig->lm.reason = (cc_lm_reason)i;
			rig->lm.converged = i <= CC_LM_ZERO_RESIDUAL;
			return CC_OK;
		}
	return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(n),
	                "'fit.termination' is not a known reason: '%.40s'",
	                cci_yr_text(n));
}

/* The rig's points are its cameras'. */
static cc_status check_points(cci_yr *r, yaml_node_t *root, const cc_rig *rig,
                              cc_error *err)
{
	yaml_node_t *m = cci_yr_get(r, root, "fit");
	size_t n = 0;

	for (int k = 0; k < rig->ncams; k++)
		n += rig->cams[k].fit.n;
	if (n == rig->final.n)
		return CC_OK;
	return cci_fail(err, CC_ERR_FORMAT, r->name,
	                cci_yr_get(r, m, "points") != NULL
	                ? cci_rd_at(r, m, "points")
	                : cci_rd_line(m != NULL ? m : root),
	                "'fit.points' is %zu, but the cameras' fits have %zu "
	                "points in all: the rig's fit is over its cameras' "
	                "points (the file was edited?)", rig->final.n, n);
}

/*
 * How far a of the file is from b, the cameras' (n entries, in rows of
 * cols): the largest difference of an entry relative to the largest
 * entry of its row of b (of the matrix's, for a row of nothing but
 * rounding), at *at.
 */
static double rect_diff(const double *a, const double *b, int n, int cols,
                        int *at)
{
	double big = 0, worst = 0;

	for (int i = 0; i < n; i++)
		big = fmax(big, fabs(b[i]));
	*at = 0;
	for (int i = 0; i < n; i += cols) {
		double row = 0;
		for (int j = 0; j < cols; j++)
			row = fmax(row, fabs(b[i + j]));
		row = fmax(row, 1e-6 * big);
		for (int j = 0; j < cols; j++) {
			double d = fabs(a[i + j] - b[i + j]);
			d = d == 0 ? 0 : row > 0 ? d / row : HUGE_VAL;
			if (!(d <= worst))
				worst = d, *at = i + j;
		}
	}
	return worst;
}

/*
 * F and G as directions, F / |F| and G / |G| of one sign: F is F22 = 1
 * by a division by F22, which is a difference of products (0 for a pair
 * without rotation), so that its scale has the rounding of that
 * difference and its direction not.
 */
static void unit_F(const double *F, const double *G, double u[9],
                   double v[9])
{
	double nf = 0, ng = 0, dot = 0;

	for (int i = 0; i < 9; i++)
		nf += F[i] * F[i], ng += G[i] * G[i], dot += F[i] * G[i];
	nf = sqrt(nf) * (dot < 0 ? -1 : 1), ng = sqrt(ng);
	for (int i = 0; i < 9; i++) {
		u[i] = nf != 0 ? F[i] / nf : 0;
		v[i] = ng != 0 ? G[i] / ng : 0;
	}
}

/*
 * The rectification of a rig camcal fitted is cc_stereo_rectify's of
 * its first two cameras (alpha and the image size as the file has
 * them): recomputed, it must agree to the rounding of another platform's
 * libm and undistortion (RECT_TOL).  A rig converted from OpenCV (no
 * points in its fit) has OpenCV's, single precision and of an unknown
 * alpha: it is kept as it is, as the OpenCV stereo reader keeps it.
 */
#define RECT_TOL 1e-9

static cc_status check_rect(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                            cc_error *err)
{
	static const char *const keys[] = { "R1", "R2", "P1", "P2", "Q", "E",
	                                    "F" };
	static const int rows[] = { 3, 3, 3, 3, 4, 3, 3 },
	                 cols[] = { 3, 3, 4, 4, 4, 3, 3 };
	yaml_node_t *m = cci_yr_get(r, root, "rectification");
	cc_stereo_rect *q = &rig->rect, want;
	cc_error e;
	const double *a[7], *b[7];
	double fa[9], fb[9];

	if (!rig->rectified || rig->final.n == 0)
		return CC_OK;
	memset(&e, 0, sizeof e);
	if (cc_stereo_rectify(&rig->cams[0].cam, &rig->cams[1].cam,
	                      (const double (*)[3])rig->cams[1].cam.R,
	                      rig->cams[1].cam.t, q->alpha, q->width,
	                      q->height, &want, &e) != CC_OK)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(m),
		                "'rectification' is not of the cameras '%s' and "
		                "'%s': they cannot be rectified (%.200s)",
		                rig->cams[0].name, rig->cams[1].name, e.msg);
	if (q->vertical != want.vertical)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, m, "vertical"), "'rectification."
		                "vertical' is %s, but the cameras are %s (the file "
		                "was edited?)", q->vertical ? "true" : "false",
		                want.vertical ? "one above the other"
		                              : "side by side");
	a[0] = &q->R1[0][0], a[1] = &q->R2[0][0], a[2] = &q->P1[0][0];
	a[3] = &q->P2[0][0], a[4] = &q->Q[0][0], a[5] = &q->E[0][0];
	b[0] = &want.R1[0][0], b[1] = &want.R2[0][0], b[2] = &want.P1[0][0];
	b[3] = &want.P2[0][0], b[4] = &want.Q[0][0], b[5] = &want.E[0][0];
	unit_F(&q->F[0][0], &want.F[0][0], fa, fb);
	a[6] = fa, b[6] = fb;
	for (int i = 0; i < 7; i++) {
		int at, n = rows[i] * cols[i];
		double d = rect_diff(a[i], b[i], n, cols[i], &at);
		if (i == 6 && !(q->F[2][2] == 1 || q->F[2][2] == 0))
			d = HUGE_VAL, at = 8;
		if (d <= RECT_TOL)
			continue;
		if (i == 6)
			a[6] = &q->F[0][0], b[6] = &want.F[0][0];
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, m, keys[i]), "'rectification.%s' is "
		                "not the rectification of the cameras (the file "
		                "was edited?): %s[%d][%d] is %.17g, the cameras "
		                "give %.17g", keys[i], keys[i], at / cols[i],
		                at % cols[i], a[i][at], b[i][at]);
	}
	if (q->width == 0) /* no image_size: the cameras' */
		q->width = want.width, q->height = want.height;
	return CC_OK;
}

cc_status cci_rig_read_camcal(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                              cc_error *err)
{
	yaml_node_t *ref;
	cc_status s;

	/* the fit first: a camera's instants are at most the rig's */
	if ((s = get_header(r, root, &ref, err)) ||
	    (s = get_fit(r, root, rig, err)) ||
	    (s = get_cameras(r, root, rig, err)) ||
	    (s = check_points(r, root, rig, err)) ||
	    (s = get_rect(r, root, rig, err)) ||
	    (s = check_rect(r, root, rig, err)))
		return s;
	if (strcmp(cci_yr_text(ref), rig->cams[0].name) != 0)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(ref),
		                "'reference' is '%.40s' but the first camera is "
		                "'%s': the reference comes first", cci_yr_text(ref),
		                rig->cams[0].name);
	return CC_OK;
}

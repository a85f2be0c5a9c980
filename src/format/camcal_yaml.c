/*
 * camcal_yaml.c - camcal's own camera file (camcal(5)): the writer, and the
 * reader that gives back every value the writer used, so that reading a
 * file and writing it again reproduces it byte for byte.
 */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "emit.h"
#include "format.h"
#include "reader.h"

static const char *dist_name(cc_dist_model m)
{
	const char *s = cc_dist_name(m);

	return s != NULL ? s : "none";
}

static void put_intrinsics(cci_ye *y, const cc_intrinsics *in)
{
	double deg = in->theta_deg;

	cci_ye_str(y, "intrinsics");
	cci_ye_map(y, 0);
	cci_ye_str(y, "alpha"), cci_ye_num(y, in->alpha);
	cci_ye_str(y, "beta"), cci_ye_num(y, in->beta);
	cci_ye_str(y, "theta_deg"), cci_ye_num(y, deg);
	cci_ye_str(y, "x0"), cci_ye_num(y, in->x0);
	cci_ye_str(y, "y0"), cci_ye_num(y, in->y0);
	cci_ye_str(y, "aspect_ratio"), cci_ye_num(y, in->alpha / in->beta);
	cci_ye_str(y, "skew_deg"), cci_ye_num(y, fabs(deg - 90));
	cci_ye_map_end(y);
}

void cci_put_geometry(cci_ye *y, const cc_camera *cam, int pose)
{
	double K[3][3], M[3][4], w[3], O[3];

	cc_camera_K(&cam->in, K);
	cc_camera_M(cam, M);
	cc_rotation_log(&cam->R[0][0], w);
	cc_camera_center(cam, O);
	cci_ye_str(y, "K"), cci_ye_mat(y, &K[0][0], 3, 3);
	put_intrinsics(y, &cam->in);
	if (pose) { /* a camera read from an OpenCV or ROS file has none */
		cci_ye_str(y, "R"), cci_ye_mat(y, &cam->R[0][0], 3, 3);
		cci_ye_str(y, "rvec"), cci_ye_vec(y, w, 3);
		cci_ye_str(y, "t"), cci_ye_vec(y, cam->t, 3);
		cci_ye_str(y, "camera_center"), cci_ye_vec(y, O, 3);
		cci_ye_str(y, "projection_matrix"), cci_ye_mat(y, &M[0][0], 3, 4);
	}
	cci_ye_str(y, "distortion");
	cci_ye_map(y, 0);
	cci_ye_str(y, "model"), cci_ye_str(y, dist_name(cam->dist.model));
	cci_ye_str(y, "coefficients");
	cci_ye_vec(y, cam->dist.k, cc_dist_count(&cam->dist));
	cci_ye_map_end(y);
	cci_ye_str(y, "mirrored"), cci_ye_bool(y, cam->mirrored);
}

/* The robust options' record: loss, RANSAC, the rejected points. */
static void put_robust(cci_ye *y, const cc_calib *c)
{
	if (c->inliers != NULL && c->nviews == 0) {
		cci_ye_str(y, "rejected");
		cci_ye_seq(y, 1);
		for (size_t i = 0; i < c->ninput; i++)
			if (!c->inliers[i])
				cci_ye_int(y, (long)i);
		cci_ye_seq_end(y);
	}
	if (c->loss != CC_LOSS_NONE) {
		cci_ye_str(y, "loss");
		cci_ye_str(y, c->loss == CC_LOSS_HUBER ? "huber" : "cauchy");
		cci_ye_str(y, "loss_scale_px"), cci_ye_num(y, c->loss_scale);
	}
	if (c->ransac_iterations > 0) {
		cci_ye_str(y, "ransac_iterations");
		cci_ye_int(y, c->ransac_iterations);
	}
}

/* The worst points of a fit, [index, error] pairs, when there are any. */
void cci_put_worst(cci_ye *y, const cc_reproj *f)
{
	if (f->nworst <= 0)
		return;
	cci_ye_str(y, "worst");
	cci_ye_seq(y, 1);
	for (int k = 0; k < f->nworst; k++) {
		cci_ye_seq(y, 1);
		cci_ye_int(y, (long)f->worst[k].index);
		cci_ye_num(y, f->worst[k].err);
		cci_ye_seq_end(y);
	}
	cci_ye_seq_end(y);
}

/* Joint calibration: each view's pose and errors. */
static void put_views(cci_ye *y, const cc_calib *c)
{
	cci_ye_str(y, "views");
	cci_ye_seq(y, 0);
	for (int k = 0; k < c->nviews; k++) {
		const cc_view_result *v = &c->views[k];
		double w[3];
		char name[32];
		snprintf(name, sizeof name, "view %d", k + 1);
		cc_rotation_log(&v->cam.R[0][0], w);
		cci_ye_map(y, 0);
		cci_ye_str(y, "name");
		cci_ye_str(y, c->view_names ? c->view_names[k] : name);
		cci_ye_str(y, "planar"), cci_ye_bool(y, v->planar);
		cci_ye_str(y, "R"), cci_ye_mat(y, &v->cam.R[0][0], 3, 3);
		cci_ye_str(y, "rvec"), cci_ye_vec(y, w, 3);
		cci_ye_str(y, "t"), cci_ye_vec(y, v->cam.t, 3);
		cci_ye_str(y, "points"), cci_ye_int(y, (long)v->fit.n);
		cci_ye_str(y, "rms_px"), cci_ye_num(y, v->fit.rms);
		cci_ye_str(y, "max_px"), cci_ye_num(y, v->fit.max);
		cci_put_worst(y, &v->fit);
		if (v->inliers != NULL) {
			cci_ye_str(y, "rejected");
			cci_ye_seq(y, 1);
			for (size_t i = 0; i < v->n; i++)
				if (!v->inliers[i])
					cci_ye_int(y, (long)i);
			cci_ye_seq_end(y);
		}
		cci_ye_map_end(y);
	}
	cci_ye_seq_end(y);
}

static void put_fit(cci_ye *y, const cc_calib *c)
{
	if (c->final.n == 0) {
		/* read from an OpenCV file: the RMS is all that is known */
		if (c->final.rms > 0) {
			cci_ye_str(y, "fit");
			cci_ye_map(y, 0);
			cci_ye_str(y, "rms_px"), cci_ye_num(y, c->final.rms);
			cci_ye_map_end(y);
		}
		return;
	}
	cci_ye_str(y, "fit");
	cci_ye_map(y, 0);
	cci_ye_str(y, "points"), cci_ye_int(y, (long)c->final.n);
	cci_ye_str(y, "rms_px"), cci_ye_num(y, c->final.rms);
	cci_ye_str(y, "max_px"), cci_ye_num(y, c->final.max);
	if (c->nviews == 0)
		cci_put_worst(y, &c->final);
	cci_ye_str(y, "method"), cci_ye_str(y, c->nonlinear ? "nonlinear" : "linear");
	if (c->nonlinear) {
		cci_ye_str(y, "iterations"), cci_ye_int(y, c->lm.iterations);
		cci_ye_str(y, "termination");
		cci_ye_str(y, cc_lm_reason_str(c->lm.reason));
		cci_ye_str(y, "linear_rms_px"), cci_ye_num(y, c->linear.rms);
		cci_ye_str(y, "sigma_px"), cci_ye_num(y, c->sigma_hat);
	}
	put_robust(y, c);
	cci_ye_map_end(y);
}

static void put_sigma(cci_ye *y, const char *name, double s, double scale)
{
	if (s < 0)
		return;
	cci_ye_str(y, name);
	cci_ye_num(y, s * scale);
}

void cci_put_sigmas(cci_ye *y, const cc_calib *c)
{
	const double *s = c->sigma;
	const cc_distortion *d = &c->cam.dist;

	put_sigma(y, "alpha", s[CC_P_ALPHA], 1);
	put_sigma(y, "beta", s[CC_P_BETA], 1);
	put_sigma(y, "theta_deg", s[CC_P_THETA], 180 / CC_PI);
	put_sigma(y, "x0", s[CC_P_X0], 1);
	put_sigma(y, "y0", s[CC_P_Y0], 1);
	put_sigma(y, "fx", s[CC_P_ALPHA], 1);
	put_sigma(y, "fy", c->sigma_fy, 1);
	put_sigma(y, "cx", s[CC_P_X0], 1);
	put_sigma(y, "cy", s[CC_P_Y0], 1);
	for (int j = 0; j < cc_dist_count(d); j++)
		put_sigma(y, cc_dist_coef_name(d->model, j), s[CC_P_D0 + j], 1);
}

static void put_uncertainty(cci_ye *y, const cc_calib *c)
{
	cci_ye_str(y, "uncertainty");
	cci_ye_map(y, 0);
	cci_put_sigmas(y, c);
	cci_ye_map_end(y);
}

/* A board's warp (design §4.12): k, the extent it applies to, 1 sigma. */
static void put_warp(cci_ye *y, const cc_calib *c)
{
	cci_ye_str(y, "board_warp");
	cci_ye_map(y, 0);
	cci_ye_str(y, "kx"), cci_ye_num(y, c->warp_k[0]);
	cci_ye_str(y, "ky"), cci_ye_num(y, c->warp_k[1]);
	cci_ye_str(y, "extent"), cci_ye_vec(y, c->warp_extent, 2);
	put_sigma(y, "sigma_kx", c->warp_sigma[0], 1);
	put_sigma(y, "sigma_ky", c->warp_sigma[1], 1);
	cci_ye_map_end(y);
}

static void put_linear(cci_ye *y, const cc_calib *c)
{
	cci_ye_str(y, "dlt");
	cci_ye_map(y, 0);
	cci_ye_str(y, "normalized"), cci_ye_bool(y, c->dlt.normalized);
	cci_ye_str(y, "singular_values"), cci_ye_vec(y, c->dlt.sv, 12);
	cci_ye_str(y, "condition"), cci_ye_num(y, c->dlt.cond);
	cci_ye_str(y, "null_space_gap"), cci_ye_num(y, c->dlt.gap);
	cci_ye_str(y, "planarity"), cci_ye_num(y, c->dlt.planarity);
	cci_ye_str(y, "projection_matrix"), cci_ye_mat(y, &c->dlt.M[0][0], 3, 4);
	cci_ye_map_end(y);
}

static void put_diagnostics(cci_ye *y, const cc_diag *d)
{
	cci_ye_str(y, "diagnostics");
	cci_ye_map(y, 0);
	cci_ye_str(y, "det_a"), cci_ye_num(y, d->det_a);
	cci_ye_str(y, "skew_residual"), cci_ye_num(y, d->skew_resid);
	cci_ye_str(y, "aspect_residual"), cci_ye_num(y, d->aspect_resid);
	cci_ye_str(y, "points_behind"), cci_ye_int(y, (long)d->behind);
	cci_ye_map_end(y);
}

/* One weak-perspective form of (1.22): M = scale [k s; 0 1] (R2 t2). */
static void put_wp(cci_ye *y, const char *key, const cc_affine_wp *w)
{
	cci_ye_str(y, key);
	cci_ye_map(y, 0);
	cci_ye_str(y, "k"), cci_ye_num(y, w->k);
	cci_ye_str(y, "s"), cci_ye_num(y, w->s);
	cci_ye_str(y, "scale"), cci_ye_num(y, w->scale);
	cci_ye_str(y, "R2"), cci_ye_mat(y, &w->R[0][0], 2, 3);
	cci_ye_str(y, "t2"), cci_ye_vec(y, w->t2, 2);
	cci_ye_map_end(y);
}

/* design §6: the 2x4 matrix and both signs of Theorem 2. */
static void put_affine(cci_ye *y, const cc_calib *c)
{
	const cc_affine *a = &c->aff;

	cci_ye_str(y, "affine_matrix"), cci_ye_mat(y, &a->M[0][0], 2, 4);
	put_wp(y, "weak_perspective", &a->wp);
	put_wp(y, "weak_perspective_alt", &a->wp_alt);
	put_fit(y, c);
	cci_ye_str(y, "affine_fit");
	cci_ye_map(y, 0);
	cci_ye_str(y, "singular_values"), cci_ye_vec(y, a->sv, 2);
	cci_ye_str(y, "planarity"), cci_ye_num(y, a->planarity);
	cci_ye_str(y, "rebuild"), cci_ye_num(y, a->rebuild);
	cci_ye_map_end(y);
}

static void put_perspective(cci_ye *y, const cc_calib *c)
{
	cci_put_geometry(y, &c->cam, c->has_pose);
	put_fit(y, c);
	if (c->nonlinear)
		put_uncertainty(y, c);
	if (c->warp)
		put_warp(y, c);
	cci_put_covariance(y, c);
	if (c->dlt.sv[0] > 0)
		put_linear(y, c);
	/* Theorem 1 of the DLT's M, or of the matrix `decompose` was given */
	if (c->dlt.sv[0] > 0 || c->diag.det_a != 0)
		put_diagnostics(y, &c->diag);
	if (c->nviews > 0)
		put_views(y, c);
}

cc_status cc_yaml_write_camcal(FILE *f, const cc_calib *c, cc_error *err)
{
	cci_ye y;

	if (cci_ye_begin(&y, f, 0) != 0)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "YAML emitter failed");
	cci_ye_str(&y, "camcal"), cci_ye_int(&y, 1);
	cci_ye_str(&y, "model");
	cci_ye_str(&y, c->affine ? "affine" : "perspective");
	if (c->cam.width > 0 && c->cam.height > 0) {
		double sz[2] = { c->cam.width, c->cam.height };
		cci_ye_str(&y, "image_size"), cci_ye_vec(&y, sz, 2);
	}
	if (c->affine)
		put_affine(&y, c);
	else
		put_perspective(&y, c);
	if (c->camera_name[0] != '\0')
		cci_ye_str(&y, "camera_name"), cci_ye_str(&y, c->camera_name);
	if (cci_ye_end(&y) != 0)
		return cci_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		               strerror(errno));
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* Reading                                                             */

/* Tolerances of the consistency checks: far above the rounding of the
   %.17g values the writer derives, far below any real disagreement. */
#define K_RTOL 1e-9
#define R_TOL 1e-9

/* camcal: 1 and model: perspective, the image size when given. */
static cc_status get_header(cci_yr *r, yaml_node_t *root, cc_calib *c,
                            cc_error *err)
{
	yaml_node_t *n;
	double v, sz[2];
	cc_status s;

	if ((s = cci_rd_num(r, root, NULL, "camcal", &v, err)) != CC_OK)
		return s;
	n = cci_yr_get(r, root, "camcal");
	if (v != 1)
		return cci_fail(err, v == floor(v) && v > 1 ? CC_ERR_UNSUPPORTED
		                                           : CC_ERR_FORMAT,
		               r->name, cci_rd_line(n), "camcal file version "
		               "%s: this camcal reads version 1", cci_yr_text(n));
	if ((s = cci_rd_get(r, root, NULL, "model", YAML_SCALAR_NODE, 1, &n,
	                        err)) != CC_OK)
		return s;
	c->affine = strcmp(cci_yr_text(n), "affine") == 0;
	if (strcmp(cci_yr_text(n), "rig") == 0)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(n),
		               "a rig file (model: rig) of several cameras, not a "
		               "camera file: read it as a rig");
	if (!c->affine && strcmp(cci_yr_text(n), "perspective") != 0)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(n),
		               "'model' must be perspective or affine");
	if (cci_yr_get(r, root, "image_size") == NULL)
		return CC_OK;
	if ((s = cci_rd_vec(r, root, NULL, "image_size", sz, 2, err)))
		return s;
	for (int i = 0; i < 2; i++)
		if (sz[i] != floor(sz[i]) || sz[i] < 1 || sz[i] > CC_MAX_SIDE)
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			               cci_rd_at(r, root, "image_size"),
			               "'image_size' must be two integers from 1 "
			               "to %d", CC_MAX_SIDE);
	c->cam.width = (int)sz[0], c->cam.height = (int)sz[1];
	return CC_OK;
}

/* K must be the calibration matrix of the intrinsics, entry by entry,
   relative to the magnitudes of its rows (K01 is 0 without skew). */
static cc_status check_K(cci_yr *r, long at, const double *Kf,
                         const cc_intrinsics *in, cc_error *err)
{
	double K[3][3], scale = fmax(fabs(in->alpha), fabs(in->beta));

	cc_camera_K(in, K);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double tol = K_RTOL * fmax(fabs(K[i][j]), i < 2 ? scale : 1);
			if (!(fabs(Kf[3 * i + j] - K[i][j]) <= tol))
				return cci_fail(err, CC_ERR_FORMAT, r->name,
				               at, "K[%d][%d] = %.17g "
				               "disagrees with the intrinsics, which "
				               "give %.17g", i, j, Kf[3 * i + j],
				               K[i][j]);
		}
	return CC_OK;
}

static cc_status get_intrinsics(cci_yr *r, yaml_node_t *root, cc_calib *c,
                                cc_error *err)
{
	static const char *const names[] = { "alpha", "beta", "theta_deg",
	                                     "x0", "y0" };
	cc_intrinsics *in = &c->cam.in;
	double *dst[] = { &in->alpha, &in->beta, &in->theta_deg, &in->x0,
	                  &in->y0 };
	double Kf[9];
	yaml_node_t *m;
	cc_status s;

	if ((s = cci_rd_rows(r, root, NULL, "K", Kf, 3, 3, err)) ||
	    (s = cci_rd_get(r, root, NULL, "intrinsics", YAML_MAPPING_NODE,
	                        1, &m, err)))
		return s;
	for (int i = 0; i < 5; i++)
		if ((s = cci_rd_num(r, m, "intrinsics", names[i], dst[i],
		                        err)) != CC_OK)
			return s;
	if (!(in->alpha > 0) || in->beta == 0 || !(in->theta_deg > 0) ||
	    !(in->theta_deg < 180))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, root, "intrinsics"),
		               "the intrinsics need alpha > 0, beta != 0 and "
		               "0 < theta_deg < 180");
	return check_K(r, cci_rd_at(r, root, "K"), Kf, in, err);
}

/* R and t, both or neither; R a proper rotation. */
static cc_status get_pose(cci_yr *r, yaml_node_t *root, cc_calib *c,
                          cc_error *err)
{
	double (*R)[3] = c->cam.R;
	cc_status s;

	if (cci_yr_get(r, root, "R") == NULL && cci_yr_get(r, root, "t") == NULL)
		return CC_OK;
	if ((s = cci_rd_rows(r, root, NULL, "R", &R[0][0], 3, 3, err)) ||
	    (s = cci_rd_vec(r, root, NULL, "t", c->cam.t, 3, err)))
		return s;
	if ((s = cci_rd_rotation(r, cci_rd_at(r, root, "R"), "R", R, err)))
		return s;
	c->has_pose = 1;
	return CC_OK;
}

static cc_status get_distortion(cci_yr *r, yaml_node_t *root, cc_calib *c,
                                cc_error *err)
{
	cc_distortion *d = &c->cam.dist;
	yaml_node_t *m, *model;
	cc_dist_model dm;
	double k[CC_DIST_MAXK];
	int n;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "distortion", YAML_MAPPING_NODE,
	                        1, &m, err)) ||
	    (s = cci_rd_get(r, m, "distortion", "model", YAML_SCALAR_NODE,
	                        1, &model, err)) ||
	    (s = cci_rd_seq(r, m, "distortion", "coefficients", k,
	                        CC_DIST_MAXK, &n, err)))
		return s;
	if (cc_dist_parse(cci_yr_text(model), &dm) != CC_OK)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(model),
		               "distortion model '%s': expected none, fp, brown, "
		               "rational or fisheye", cci_yr_text(model));
	if ((s = cci_rd_dist_as(r, cci_rd_line(model), dm, k, n, d, err)))
		return s;
	return CC_OK;
}

/* An error figure of fit m, in pixels: not negative. */
static cc_status pixels(cci_yr *r, yaml_node_t *m, const char *key, double *v,
                        cc_error *err)
{
	cc_status s = cci_rd_num(r, m, "fit", key, v, err);

	if (s == CC_OK && *v < 0)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_at(r, m, key),
		               "'fit.%s' must not be negative", key);
	return s;
}

/* The extra figures of a nonlinear fit. */
static cc_status get_nonlinear(cci_yr *r, yaml_node_t *m, cc_calib *c,
                               cc_error *err)
{
	yaml_node_t *n;
	long it;
	cc_status s;

	if ((s = cci_rd_int(r, m, "fit", "iterations", 0, 1000000000L, &it,
	                        err)) ||
	    (s = cci_rd_get(r, m, "fit", "termination", YAML_SCALAR_NODE, 1,
	                        &n, err)) ||
	    (s = pixels(r, m, "linear_rms_px", &c->linear.rms, err)) ||
	    (s = pixels(r, m, "sigma_px", &c->sigma_hat, err)))
		return s;
	c->nonlinear = 1;
	c->lm.iterations = (int)it;
	for (int i = 0; i <= CC_LM_NUMERIC; i++)
		if (strcmp(cci_yr_text(n), cc_lm_reason_str((cc_lm_reason)i)) == 0) {
			c->lm.reason = (cc_lm_reason)i;
			c->lm.converged = i <= CC_LM_ZERO_RESIDUAL;
			return CC_OK;
		}
	return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(n),
	               "'fit.termination' is not a known reason: '%s'",
	               cci_yr_text(n));
}

static cc_status get_fit(cci_yr *r, yaml_node_t *root, cc_calib *c,
                         cc_error *err)
{
	yaml_node_t *m, *method;
	long pts = 0;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "fit", YAML_MAPPING_NODE, 0, &m,
	                        err)) || m == NULL)
		return s;
	if ((s = pixels(r, m, "rms_px", &c->final.rms, err)))
		return s;
	if (cci_yr_get(r, m, "points") == NULL)
		return CC_OK; /* a camera converted from OpenCV: the RMS only */
	if ((s = cci_rd_int(r, m, "fit", "points", 0, (long)CC_MAX_POINTS,
	                        &pts, err)) ||
	    (s = pixels(r, m, "max_px", &c->final.max, err)) ||
	    (s = cci_rd_get(r, m, "fit", "method", YAML_SCALAR_NODE, 0,
	                        &method, err)))
		return s;
	c->final.n = c->ninput = (size_t)pts;
	/* "linear", or another word such as the sample truth's "truth" */
	if (method != NULL && strcmp(cci_yr_text(method), "nonlinear") == 0 &&
	    (s = get_nonlinear(r, m, c, err)) != CC_OK)
		return s;
	return cci_read_robust(r, m, c, err);
}

/*
 * The sigma s whose writing as s * k gives exactly v, when there is one
 * (there is for every value the writer wrote): v / k may be one ulp off.
 */
static double unscale(double v, double k)
{
	double s0 = v / k, up = s0, down = s0;

	if (s0 * k == v)
		return s0;
	for (int i = 0; i < 3; i++) {
		up = nextafter(up, HUGE_VAL);
		down = nextafter(down, -HUGE_VAL);
		if (up * k == v)
			return up;
		if (down * k == v)
			return down;
	}
	return s0;
}

/* One optional 1-sigma, >= 0. */
static cc_status get_sigma(cci_yr *r, yaml_node_t *m, const char *key,
                           double *v, cc_error *err)
{
	cc_status s;

	if (cci_yr_get(r, m, key) == NULL)
		return CC_OK;
	if ((s = cci_rd_num(r, m, "uncertainty", key, v, err)) != CC_OK)
		return s;
	if (!(*v >= 0))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, m, key),
		               "'uncertainty.%s' must not be negative", key);
	return CC_OK;
}

static cc_status get_uncertainty(cci_yr *r, yaml_node_t *root, cc_calib *c,
                                 cc_error *err)
{
	static const char *const in_names[] = { "alpha", "beta", "theta_deg",
	                                        "x0", "y0" };
	const cc_distortion *d = &c->cam.dist;
	yaml_node_t *m;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "uncertainty", YAML_MAPPING_NODE,
	                        0, &m, err)) || m == NULL)
		return s;
	for (int i = 0; i < 5; i++)
		if ((s = get_sigma(r, m, in_names[i], &c->sigma[i], err)))
			return s;
	if (c->sigma[CC_P_THETA] >= 0) /* written in degrees */
		c->sigma[CC_P_THETA] = unscale(c->sigma[CC_P_THETA], 180 / CC_PI);
	if ((s = get_sigma(r, m, "fy", &c->sigma_fy, err)))
		return s;
	for (int j = 0; j < cc_dist_count(d); j++)
		if ((s = get_sigma(r, m, cc_dist_coef_name(d->model, j),
		                   &c->sigma[CC_P_D0 + j], err)))
			return s;
	return CC_OK;
}

/* board_warp, when the file has one. */
static cc_status get_warp(cci_yr *r, yaml_node_t *root, cc_calib *c,
                          cc_error *err)
{
	static const char *const sk[2] = { "sigma_kx", "sigma_ky" };
	yaml_node_t *m;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "board_warp", YAML_MAPPING_NODE, 0,
	                    &m, err)) || m == NULL)
		return s;
	if ((s = cci_rd_num(r, m, "board_warp", "kx", &c->warp_k[0], err)) ||
	    (s = cci_rd_num(r, m, "board_warp", "ky", &c->warp_k[1], err)) ||
	    (s = cci_rd_vec(r, m, "board_warp", "extent", c->warp_extent, 2,
	                    err)))
		return s;
	if (!(c->warp_extent[0] > 0 && c->warp_extent[1] > 0))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, m, "extent"),
		               "'board_warp.extent' must be positive");
	for (int i = 0; i < 2; i++) {
		if (cci_yr_get(r, m, sk[i]) == NULL)
			continue;
		if ((s = cci_rd_num(r, m, "board_warp", sk[i], &c->warp_sigma[i],
		                    err)))
			return s;
		if (!(c->warp_sigma[i] >= 0))
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			               cci_rd_at(r, m, sk[i]),
			               "'board_warp.%s' must not be negative", sk[i]);
	}
	c->warp = 1;
	return CC_OK;
}

static cc_status get_linear(cci_yr *r, yaml_node_t *root, cc_calib *c,
                            cc_error *err)
{
	cc_dlt_result *d = &c->dlt;
	yaml_node_t *m;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "dlt", YAML_MAPPING_NODE, 0, &m,
	                        err)) || m == NULL)
		return s;
	if ((s = cci_rd_bool(r, m, "dlt", "normalized", &d->normalized, err)) ||
	    (s = cci_rd_vec(r, m, "dlt", "singular_values", d->sv, 12,
	                        err)) ||
	    (s = cci_rd_num(r, m, "dlt", "condition", &d->cond, err)) ||
	    (s = cci_rd_num(r, m, "dlt", "null_space_gap", &d->gap, err)) ||
	    (s = cci_rd_num(r, m, "dlt", "planarity", &d->planarity, err)) ||
	    (s = cci_rd_rows(r, m, "dlt", "projection_matrix", &d->M[0][0],
	                         3, 4, err)))
		return s;
	return CC_OK;
}

static cc_status get_diagnostics(cci_yr *r, yaml_node_t *root, cc_calib *c,
                                 cc_error *err)
{
	cc_diag *d = &c->diag;
	yaml_node_t *m;
	long behind;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "diagnostics", YAML_MAPPING_NODE,
	                        0, &m, err)) || m == NULL)
		return s;
	if ((s = cci_rd_num(r, m, "diagnostics", "det_a", &d->det_a, err)) ||
	    (s = cci_rd_num(r, m, "diagnostics", "skew_residual",
	                        &d->skew_resid, err)) ||
	    (s = cci_rd_num(r, m, "diagnostics", "aspect_residual",
	                        &d->aspect_resid, err)) ||
	    (s = cci_rd_int(r, m, "diagnostics", "points_behind", 0,
	                        (long)CC_MAX_POINTS, &behind, err)))
		return s;
	d->behind = (size_t)behind;
	return CC_OK;
}

/* mirrored (default: beta < 0) and camera_name. */
static cc_status get_extras(cci_yr *r, yaml_node_t *root, cc_calib *c,
                            cc_error *err)
{
	cc_status s;

	c->cam.mirrored = c->cam.in.beta < 0;
	if (cci_yr_get(r, root, "mirrored") != NULL &&
	    (s = cci_rd_bool(r, root, NULL, "mirrored", &c->cam.mirrored, err)))
		return s;
	return cci_rd_name(r, root, c, err);
}

/*
 * The intrinsics are primary: K, rvec, camera_center and the projection
 * matrix are derived from them and R, t; K is checked against them, the
 * others are left to the writer to derive again.
 */
/*
 * An affine camera: the matrix is primary, its weak-perspective forms are
 * derived from it again (they are written for the reader's benefit).
 */
static cc_status get_affine(cci_yr *r, yaml_node_t *root, cc_calib *c,
                            cc_error *err)
{
	cc_affine *a = &c->aff;
	double M[2][4];
	yaml_node_t *f;
	cc_status s;

	if ((s = cci_rd_rows(r, root, NULL, "affine_matrix", &M[0][0], 2, 4,
	                         err)) != CC_OK)
		return s;
	memcpy(a->M, M, sizeof M);
	s = cc_affine_decompose(M, &a->wp, &a->wp_alt, &a->rebuild, err);
	if (s != CC_OK)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, root, "affine_matrix"),
		               "'affine_matrix' is not an affine camera: %s",
		               err ? err->msg : cc_strerror(s));
	c->has_pose = 0;
	if ((s = get_fit(r, root, c, err)) != CC_OK ||
	    (s = cci_rd_get(r, root, NULL, "affine_fit", YAML_MAPPING_NODE,
	                        0, &f, err)) != CC_OK)
		return s;
	if (f != NULL &&
	    ((s = cci_rd_vec(r, f, "affine_fit", "singular_values", a->sv, 2,
	                         err)) != CC_OK ||
	     (s = cci_rd_num(r, f, "affine_fit", "planarity", &a->planarity,
	                         err)) != CC_OK ||
	     (s = cci_rd_num(r, f, "affine_fit", "rebuild", &a->rebuild,
	                         err)) != CC_OK))
		return s;
	a->rms = c->final.rms, a->max = c->final.max;
	return cci_rd_name(r, root, c, err);
}

cc_status cci_read_camcal_camera(cci_yr *r, yaml_node_t *m, cc_calib *c,
                                 cc_error *err)
{
	cc_status s;

	if ((s = get_intrinsics(r, m, c, err)) ||
	    (s = get_pose(r, m, c, err)) ||
	    (s = get_distortion(r, m, c, err)) ||
	    (s = get_extras(r, m, c, err)) ||
	    (s = cci_check_derived(r, m, c, err)))
		return s;
	return get_uncertainty(r, m, c, err);
}

cc_status cci_read_camcal(cci_yr *r, yaml_node_t *root, cc_calib *c,
                              cc_error *err)
{
	cc_status s;

	if ((s = get_header(r, root, c, err)) != CC_OK)
		return s;
	if (c->affine)
		return get_affine(r, root, c, err);
	if (
	    (s = get_intrinsics(r, root, c, err)) ||
	    (s = get_pose(r, root, c, err)) ||
	    (s = get_distortion(r, root, c, err)) ||
	    (s = get_fit(r, root, c, err)) ||
	    (s = get_warp(r, root, c, err)) ||
	    (s = get_linear(r, root, c, err)) ||
	    (s = get_diagnostics(r, root, c, err)) ||
	    (s = get_extras(r, root, c, err)) ||
	    (s = cci_check_derived(r, root, c, err)) ||
	    (s = cci_read_views(r, root, c, err)))
		return s;
	/* uncertainty names depend on the distortion model, read above */
	if (c->nonlinear && (s = get_uncertainty(r, root, c, err)))
		return s;
	return cci_read_covariance(r, root, c, err);
}

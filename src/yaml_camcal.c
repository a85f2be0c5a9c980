/*
 * yaml_camcal.c - camcal's own camera file (SPEC §7).
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "yaml_util.h"

static const char *dist_name(cc_dist_model m)
{
	return m == CC_DIST_FP ? "fp" : m == CC_DIST_BROWN ? "brown" : "none";
}

/* Names of the distortion slots, in file order, for each model. */
static const char *const fp_names[] = { "kappa1", "kappa2", "kappa3" };
static const char *const brown_names[] = { "k1", "k2", "p1", "p2", "k3" };

/* Number of coefficients written for a model (brown: always all five). */
static int dist_count(const cc_distortion *d)
{
	return d->model == CC_DIST_FP ? d->nrad : d->model == CC_DIST_BROWN ? 5 : 0;
}

static void put_intrinsics(cc_ye *y, const cc_intrinsics *in)
{
	double deg = in->theta_deg;

	cc_ye_str(y, "intrinsics");
	cc_ye_map(y, 0);
	cc_ye_str(y, "alpha"), cc_ye_num(y, in->alpha);
	cc_ye_str(y, "beta"), cc_ye_num(y, in->beta);
	cc_ye_str(y, "theta_deg"), cc_ye_num(y, deg);
	cc_ye_str(y, "x0"), cc_ye_num(y, in->x0);
	cc_ye_str(y, "y0"), cc_ye_num(y, in->y0);
	cc_ye_str(y, "aspect_ratio"), cc_ye_num(y, in->alpha / in->beta);
	cc_ye_str(y, "skew_deg"), cc_ye_num(y, fabs(deg - 90));
	cc_ye_map_end(y);
}

static void put_geometry(cc_ye *y, const cc_camera *cam, int pose)
{
	double K[3][3], M[3][4], w[3], O[3];

	cc_camera_K(&cam->in, K);
	cc_camera_M(cam, M);
	cc_rotation_log(&cam->R[0][0], w);
	cc_camera_center(cam, O);
	cc_ye_str(y, "K"), cc_ye_mat(y, &K[0][0], 3, 3);
	put_intrinsics(y, &cam->in);
	if (pose) { /* a camera read from an OpenCV or ROS file has none */
		cc_ye_str(y, "R"), cc_ye_mat(y, &cam->R[0][0], 3, 3);
		cc_ye_str(y, "rvec"), cc_ye_vec(y, w, 3);
		cc_ye_str(y, "t"), cc_ye_vec(y, cam->t, 3);
		cc_ye_str(y, "camera_center"), cc_ye_vec(y, O, 3);
		cc_ye_str(y, "projection_matrix"), cc_ye_mat(y, &M[0][0], 3, 4);
	}
	cc_ye_str(y, "distortion");
	cc_ye_map(y, 0);
	cc_ye_str(y, "model"), cc_ye_str(y, dist_name(cam->dist.model));
	cc_ye_str(y, "coefficients");
	cc_ye_vec(y, cam->dist.k, dist_count(&cam->dist));
	cc_ye_map_end(y);
	cc_ye_str(y, "mirrored"), cc_ye_bool(y, cam->mirrored);
}

static void put_fit(cc_ye *y, const cc_calib *c)
{
	cc_ye_str(y, "fit");
	cc_ye_map(y, 0);
	cc_ye_str(y, "points"), cc_ye_int(y, (long)c->final.n);
	cc_ye_str(y, "rms_px"), cc_ye_num(y, c->final.rms);
	cc_ye_str(y, "max_px"), cc_ye_num(y, c->final.max);
	cc_ye_str(y, "method"), cc_ye_str(y, c->nonlinear ? "nonlinear" : "linear");
	if (c->nonlinear) {
		cc_ye_str(y, "iterations"), cc_ye_int(y, c->lm.iterations);
		cc_ye_str(y, "termination");
		cc_ye_str(y, cc_lm_reason_str(c->lm.reason));
		cc_ye_str(y, "linear_rms_px"), cc_ye_num(y, c->linear.rms);
		cc_ye_str(y, "sigma_px"), cc_ye_num(y, c->sigma_hat);
	}
	cc_ye_map_end(y);
}

static void put_sigma(cc_ye *y, const char *name, double s, double scale)
{
	if (s < 0)
		return;
	cc_ye_str(y, name);
	cc_ye_num(y, s * scale);
}

static void put_uncertainty(cc_ye *y, const cc_calib *c)
{
	const double *s = c->sigma;
	const cc_distortion *d = &c->cam.dist;

	cc_ye_str(y, "uncertainty");
	cc_ye_map(y, 0);
	put_sigma(y, "alpha", s[CC_P_ALPHA], 1);
	put_sigma(y, "beta", s[CC_P_BETA], 1);
	put_sigma(y, "theta_deg", s[CC_P_THETA], 180 / CC_PI);
	put_sigma(y, "x0", s[CC_P_X0], 1);
	put_sigma(y, "y0", s[CC_P_Y0], 1);
	put_sigma(y, "fx", s[CC_P_ALPHA], 1);
	put_sigma(y, "fy", c->sigma_fy, 1);
	put_sigma(y, "cx", s[CC_P_X0], 1);
	put_sigma(y, "cy", s[CC_P_Y0], 1);
	for (int j = 0; j < dist_count(d); j++)
		put_sigma(y, d->model == CC_DIST_FP ? fp_names[j] : brown_names[j],
		          s[CC_P_D0 + j], 1);
	cc_ye_map_end(y);
}

static void put_linear(cc_ye *y, const cc_calib *c)
{
	cc_ye_str(y, "dlt");
	cc_ye_map(y, 0);
	cc_ye_str(y, "normalized"), cc_ye_bool(y, c->dlt.normalized);
	cc_ye_str(y, "singular_values"), cc_ye_vec(y, c->dlt.sv, 12);
	cc_ye_str(y, "condition"), cc_ye_num(y, c->dlt.cond);
	cc_ye_str(y, "null_space_gap"), cc_ye_num(y, c->dlt.gap);
	cc_ye_str(y, "planarity"), cc_ye_num(y, c->dlt.planarity);
	cc_ye_str(y, "projection_matrix"), cc_ye_mat(y, &c->dlt.M[0][0], 3, 4);
	cc_ye_map_end(y);
}

static void put_diagnostics(cc_ye *y, const cc_diag *d)
{
	cc_ye_str(y, "diagnostics");
	cc_ye_map(y, 0);
	cc_ye_str(y, "det_a"), cc_ye_num(y, d->det_a);
	cc_ye_str(y, "skew_residual"), cc_ye_num(y, d->skew_resid);
	cc_ye_str(y, "aspect_residual"), cc_ye_num(y, d->aspect_resid);
	cc_ye_str(y, "points_behind"), cc_ye_int(y, (long)d->behind);
	cc_ye_map_end(y);
}

cc_status cc_yaml_write_camcal(FILE *f, const cc_calib *c, cc_error *err)
{
	cc_ye y;

	if (cc_ye_begin(&y, f, 0) != 0)
		return cc_fail(err, CC_ERR_NOMEM, NULL, 0, "YAML emitter failed");
	cc_ye_str(&y, "camcal"), cc_ye_int(&y, 1);
	cc_ye_str(&y, "model"), cc_ye_str(&y, "perspective");
	if (c->cam.width > 0 && c->cam.height > 0) {
		double sz[2] = { c->cam.width, c->cam.height };
		cc_ye_str(&y, "image_size"), cc_ye_vec(&y, sz, 2);
	}
	put_geometry(&y, &c->cam, c->has_pose);
	put_fit(&y, c);
	if (c->nonlinear)
		put_uncertainty(&y, c);
	if (c->dlt.sv[0] > 0)
		put_linear(&y, c);
	put_diagnostics(&y, &c->diag);
	if (cc_ye_end(&y) != 0)
		return cc_fail(err, CC_ERR_IO, NULL, 0, "write error");
	return CC_OK;
}

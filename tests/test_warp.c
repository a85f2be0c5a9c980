/*
 * test_warp.c - a board's warp (cc_board_warp, design §4.12): the
 * residual's Jacobian in the warp against central differences, a bowed
 * board's warp and camera recovered within their sigmas, and a flat
 * board's camera unchanged by refining a warp it does not have.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "testutil.h"
#include "suite_main.h"

#define PI 3.14159265358979323846

enum { GX = 10, GY = 7, NB = GX * GY, NV = 12 };
static const double SQ = 30, EXT[2] = { 30.0 * (GX - 1), 30.0 * (GY - 1) };

/*
 * dr/dk of cci_model_residual_warp against central differences, with a
 * view frame (c, s) like the refinement's and every lens model: h = 1e-4
 * world units on a warp of 1 unit, the residual's curvature in k below
 * 1e-2 px per unit squared, so the difference is exact to ~1e-10 px; the
 * tolerance 1e-6 px per unit leaves room for rounding at 1e6 px.
 */
START_TEST(warp_jacobian)
{
	static const cc_dist_model dm[] = { CC_DIST_NONE, CC_DIST_BROWN,
	                                    CC_DIST_RATIONAL, CC_DIST_FISHEYE };
	double intr[CC_NI] = { 800, 790, PI / 2 + 0.01, 330, 245 };
	double dist[CC_ND] = { -0.2, 0.05, 0.001, -0.002, 0.01, 0.1, 0.02, 0.01 };
	double pose[CC_NPOSE], R0[3][3], k[2];
	tu_rng r;
	cci_model_view v;

	tu_seed(&r, 500 + (unsigned)_i);
	if (dm[_i % 4] == CC_DIST_FISHEYE)
		dist[0] = -0.02, dist[1] = 0.003, dist[2] = dist[3] = 0;
	tu_rotation(&r, R0);
	for (int i = 0; i < 3; i++)
		pose[i] = tu_uniform(&r, -0.1, 0.1);
	pose[3] = tu_uniform(&r, -0.2, 0.2), pose[4] = tu_uniform(&r, -0.2, 0.2);
	pose[5] = 3;
	cci_model_prepare(dm[_i % 4], 0, intr, dist, pose, &R0[0][0], &v);
	v.c[0] = 135, v.c[1] = 90, v.c[2] = 0.5, v.s = 1.0 / 128;
	k[0] = tu_uniform(&r, -1, 1), k[1] = tu_uniform(&r, -1, 1);
	for (int j = 0; j < NB; j++) {
		cc_corr c = { SQ * (j % GX), SQ * (j / GX), 0, 300, 200 };
		double rr[2], J[2][CC_NVIEW], Jw[2][2], h = 1e-4;
		ck_assert_int_eq(cci_model_residual_warp(&v, EXT, k, &c, rr, J, Jw),
		                 0);
		for (int q = 0; q < 2; q++) {
			double kp[2] = { k[0], k[1] }, km[2] = { k[0], k[1] };
			double rp[2], rm[2];
			kp[q] += h, km[q] -= h;
			ck_assert_int_eq(cci_model_residual_warp(&v, EXT, kp, &c, rp,
			                                         NULL, NULL), 0);
			ck_assert_int_eq(cci_model_residual_warp(&v, EXT, km, &c, rm,
			                                         NULL, NULL), 0);
			for (int i = 0; i < 2; i++)
				ck_assert_msg(fabs((rp[i] - rm[i]) / (2 * h) - Jw[i][q]) <
				              1e-6, "model %d point %d: dr%d/dk%d %.12g vs "
				              "%.12g", _i % 4, j, i, q,
				              (rp[i] - rm[i]) / (2 * h), Jw[i][q]);
		}
		/* the corners do not move: b = 0 there */
		if ((j % GX == 0 || j % GX == GX - 1) &&
		    (j / GX == 0 || j / GX == GY - 1))
			ck_assert(Jw[0][0] == 0 && Jw[1][1] == 0);
	}
}
END_TEST

/* cc_board_warp is the definition: the centre of a 3 x 3 board rises by
   k0 + k1, an edge's middle by one of them, the corners stay. */
START_TEST(warp_definition)
{
	double ext[2] = { 2, 4 }, k[2] = { 0.25, -0.5 };
	cc_corr p[9];

	for (int j = 0; j < 9; j++) {
		memset(&p[j], 0, sizeof p[j]);
		p[j].X = j % 3, p[j].Y = 2.0 * (j / 3);
	}
	cc_board_warp(ext, k, p, 9);
	ck_assert_double_eq(p[4].Z, -0.25);  /* centre: 0.25 - 0.5 */
	ck_assert_double_eq(p[1].Z, 0.25);   /* middle of the first row */
	ck_assert_double_eq(p[3].Z, -0.5);   /* middle of the first column */
	ck_assert_double_eq(p[0].Z, 0);
	ck_assert_double_eq(p[8].Z, 0);
}
END_TEST

/*
 * NV views of a 10 x 7 board, 30 units a square, bowed by k (the
 * truth's), seen 500-800 units away at 15-45 degrees by an 800 px brown
 * camera, with sigma px of noise; the files' points are the flat board's.
 */
static void bowed_views(unsigned seed, const double k[2], double sigma,
                        cc_corr (*pts)[NB], cc_camera *K)
{
	tu_rng r;

	tu_seed(&r, seed);
	memset(K, 0, sizeof *K);
	K->in.alpha = tu_uniform(&r, 700, 900);
	K->in.beta = K->in.alpha * tu_uniform(&r, 0.98, 1.02);
	K->in.theta_deg = 90;
	K->in.x0 = 320 + tu_uniform(&r, -20, 20);
	K->in.y0 = 240 + tu_uniform(&r, -20, 20);
	K->dist.model = CC_DIST_BROWN;
	K->dist.nrad = 2;
	K->dist.k[0] = -0.2, K->dist.k[1] = 0.05;
	for (int v = 0; v < NV; v++) {
		double w[3], a = tu_uniform(&r, 0, 2 * PI), c[3] = { 135, 90, 0 };
		double ang = tu_uniform(&r, 15, 45) * PI / 180;
		cc_camera pose = *K;
		w[0] = ang * cos(a), w[1] = ang * sin(a);
		w[2] = tu_uniform(&r, -0.5, 0.5);
		cc_rodrigues(w, pose.R);
		for (int i = 0; i < 3; i++)
			pose.t[i] = (i == 2 ? tu_uniform(&r, 500, 800)
			                    : tu_uniform(&r, -30, 30)) -
			            (pose.R[i][0] * c[0] + pose.R[i][1] * c[1] +
			             pose.R[i][2] * c[2]);
		for (int j = 0; j < NB; j++) {
			cc_corr q = { SQ * (j % GX), SQ * (j / GX), 0, 0, 0 };
			double P[3], p[2];
			cc_board_warp(EXT, k, &q, 1);
			P[0] = q.X, P[1] = q.Y, P[2] = q.Z;
			ck_assert_int_eq(cc_project(&pose, P, p), CC_OK);
			pts[v][j].X = q.X, pts[v][j].Y = q.Y, pts[v][j].Z = 0;
			pts[v][j].x = p[0] + sigma * tu_gauss(&r);
			pts[v][j].y = p[1] + sigma * tu_gauss(&r);
		}
	}
}

typedef struct {
	cc_calib c;
	cc_view_result vr[NV];
} fit;

static void calibrate(cc_corr (*pts)[NB], int warp, fit *f)
{
	cc_view_data d[NV];
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	o.dist = CC_DIST_BROWN, o.nrad = 2;
	o.fix |= CC_FIX_SKEW;
	if (warp)
		o.warp_extent[0] = EXT[0], o.warp_extent[1] = EXT[1];
	for (int v = 0; v < NV; v++)
		d[v].pts = pts[v], d[v].n = NB;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate_joint(d, NV, &o, &f->c, f->vr, &err) == CC_OK,
	              "%s", err.msg);
	ck_assert_int_eq(f->c.warp, warp);
}

/* The camera's figures of a fit: fx, fy, cx, cy, k1, k2. */
static void camera_of(const fit *f, double v[6], double s[6])
{
	static const int slot[6] = { CC_P_ALPHA, CC_P_BETA, CC_P_X0, CC_P_Y0,
	                             CC_P_D0, CC_P_D0 + 1 };
	const cc_camera *c = &f->c.cam;

	v[0] = c->in.alpha, v[1] = c->in.beta, v[2] = c->in.x0;
	v[3] = c->in.y0, v[4] = c->dist.k[0], v[5] = c->dist.k[1];
	for (int i = 0; i < 6; i++)
		s[i] = f->c.sigma[slot[i]];
}

/*
 * A board bowed by 0.02 S along its rows and -0.01 S along its columns
 * (0.6 and -0.3 units), 0.2 px of noise, 8 seeds: every recovered warp
 * and camera figure within 3.5 sigma of the truth (P > 0.999 each), their
 * squared errors in sigmas averaging 1 (0.5 to 1.8: 48 values, the mean
 * of chi-square(1) has a standard deviation of 0.2): the sigmas are the
 * spread.  And each fit's RMS below the flat board's.
 */
START_TEST(warp_recovered)
{
	static cc_corr pts[NV][NB];
	double k[2] = { 0.02 * SQ, -0.01 * SQ }, z2 = 0;
	int nz = 0;
	fit *fw = malloc(sizeof *fw), *ff = malloc(sizeof *ff);

	ck_assert_ptr_nonnull(fw);
	ck_assert_ptr_nonnull(ff);
	for (unsigned seed = 0; seed < 8; seed++) {
		cc_camera K;
		double v[6], s[6], t[6];
		bowed_views(700 + seed, k, 0.2, pts, &K);
		calibrate(pts, 1, fw);
		calibrate(pts, 0, ff);
		t[0] = K.in.alpha, t[1] = K.in.beta, t[2] = K.in.x0;
		t[3] = K.in.y0, t[4] = K.dist.k[0], t[5] = K.dist.k[1];
		camera_of(fw, v, s);
		for (int i = 0; i < 6; i++) {
			double z = (v[i] - t[i]) / s[i];
			ck_assert_msg(fabs(z) < 3.5, "seed %u figure %d: %.3g sigma",
			              seed, i, z);
			z2 += z * z, nz++;
		}
		for (int i = 0; i < 2; i++) {
			double z = (fw->c.warp_k[i] - k[i]) / fw->c.warp_sigma[i];
			ck_assert_msg(fabs(z) < 3.5, "seed %u k%d %.6g (%.3g), truth "
			              "%.6g: %.3g sigma", seed, i, fw->c.warp_k[i],
			              fw->c.warp_sigma[i], k[i], z);
		}
		ck_assert_msg(fw->c.final.rms < ff->c.final.rms,
		              "seed %u: rms %.6g with warp, %.6g without", seed,
		              fw->c.final.rms, ff->c.final.rms);
	}
	ck_assert_msg(z2 / nz > 0.5 && z2 / nz < 1.8, "mean z^2 %.3g", z2 / nz);
	free(fw);
	free(ff);
}
END_TEST

/*
 * A flat board: refining a warp it does not have finds it within 3 sigma
 * of 0, and moves the camera by no more than the precision the two more
 * parameters cost.  The bow correlates with the focal length (rho ~ 0.35
 * on these views: sigma_fx grows by 6-10 %), so the camera moves by up
 * to ~0.5 of its flat sigma; the difference of the two estimates has the
 * variance sigma_warp^2 - sigma_flat^2 (the nested estimators' Hausman
 * test): 3 of its sigmas, plus 0.1 flat sigma for what is not linear.
 */
START_TEST(warp_flat_board)
{
	static cc_corr pts[NV][NB];
	double k0[2] = { 0, 0 };
	fit *fw = malloc(sizeof *fw), *ff = malloc(sizeof *ff);
	cc_camera K;
	double vw[6], sw[6], vf[6], sf[6];

	ck_assert_ptr_nonnull(fw);
	ck_assert_ptr_nonnull(ff);
	bowed_views(800 + (unsigned)_i, k0, 0.2, pts, &K);
	calibrate(pts, 1, fw);
	calibrate(pts, 0, ff);
	camera_of(fw, vw, sw);
	camera_of(ff, vf, sf);
	for (int i = 0; i < 6; i++) {
		double lost = sqrt(fmax(sw[i] * sw[i] - sf[i] * sf[i], 0));
		ck_assert_msg(fabs(vw[i] - vf[i]) < 3 * lost + 0.1 * sf[i],
		              "figure %d: %.3g sigma apart, the warp's sigma %.4g "
		              "times the flat one's", i, (vw[i] - vf[i]) / sf[i],
		              sw[i] / sf[i]);
	}
	for (int i = 0; i < 2; i++)
		ck_assert_msg(fabs(fw->c.warp_k[i]) < 3 * fw->c.warp_sigma[i],
		              "k%d %.3g, sigma %.3g", i, fw->c.warp_k[i],
		              fw->c.warp_sigma[i]);
	free(fw);
	free(ff);
}
END_TEST

/* The options: a warp needs views and a positive extent. */
START_TEST(warp_options)
{
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	o.warp_extent[0] = 270, o.warp_extent[1] = 180;
	ck_assert_int_eq(cc_calib_check(&o, 0, &err), CC_ERR_INVAL);
	ck_assert_int_eq(cc_calib_check(&o, 3, &err), CC_OK);
	o.warp_extent[1] = 0;
	ck_assert_int_eq(cc_calib_check(&o, 3, &err), CC_ERR_INVAL);
	o.warp_extent[1] = NAN;
	ck_assert_int_eq(cc_calib_check(&o, 3, &err), CC_ERR_INVAL);
}
END_TEST

static Suite *warp_suite(void)
{
	Suite *s = suite_create("warp");
	TCase *t = tcase_create("warp");

	tcase_add_loop_test(t, warp_jacobian, 0, 8);
	tcase_add_test(t, warp_definition);
	tcase_add_test(t, warp_recovered);
	tcase_add_loop_test(t, warp_flat_board, 0, 4);
	tcase_add_test(t, warp_options);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(warp_suite)

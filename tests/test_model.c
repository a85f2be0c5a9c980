/*
 * test_model.c - the camera model: analytic Jacobians against central
 * differences, projection against residuals, rotations.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "model.h"
#include "normal.h"
#include "testutil.h"
#include "suite_main.h"

/* A lens: a model and its extra terms. */
typedef struct {
	cc_dist_model dm;
	unsigned flags;
} lens;

static const lens FP = { CC_DIST_FP, 0 }, NONE = { CC_DIST_NONE, 0 };

/* Coefficients of each slot a lens has: of the size real lenses have. */
static void random_dist(tu_rng *r, lens L, double d[CC_ND])
{
	/* brown and rational: k1 k2 p1 p2 k3 k4 k5 k6 s1..s4 tau_x tau_y */
	static const double cv[CC_ND] = { 0.2, 0.1, 0.01, 0.01, 0.05, 0.2,
	                                  0.1, 0.05, 0.01, 0.005, 0.01, 0.005,
	                                  0.05, 0.05 };
	static const double fe[4] = { 0.05, 0.01, 0.002, 0.0005 };

	for (int j = 0; j < CC_ND; j++)
		d[j] = 0;
	if (L.dm == CC_DIST_FP)
		for (int j = 0; j < 3; j++)
			d[j] = tu_uniform(r, -0.2, 0.2);
	/* a fisheye that folds past 120 degrees: the points go to 100 */
	for (int tries = 0; L.dm == CC_DIST_FISHEYE && tries < 100; tries++) {
		cc_distortion cd = { CC_DIST_FISHEYE, 4, 0, { 0 }, 0 };
		double fold;
		for (int j = 0; j < 4; j++)
			d[j] = cd.k[j] = tu_uniform(r, -fe[j], fe[j]);
		ck_assert_int_eq(cc_dist_fold(&cd, &fold), CC_OK);
		if (fold > 120 * 3.14159265358979323846 / 180)
			break;
	}
	if (L.dm != CC_DIST_BROWN && L.dm != CC_DIST_RATIONAL)
		return;
	for (int j = 0; j < CC_ND; j++) {
		int on = j < 5 || (j < 8 && L.dm == CC_DIST_RATIONAL) ||
		         (j >= 8 && j < 12 && (L.flags & CC_DIST_THIN_PRISM)) ||
		         (j >= 12 && (L.flags & CC_DIST_TILT));
		if (on)
			d[j] = tu_uniform(r, -cv[j], cv[j]);
	}
}

/* A random parameter set: intrinsics, distortion and pose. */
static void random_params(tu_rng *r, lens L, double in[CC_NI],
                          double d[CC_ND], double pose[CC_NPOSE], double R0[9],
                          int mirrored)
{
	double R[3][3];

	in[0] = tu_uniform(r, 400, 2000);
	in[1] = in[0] * tu_uniform(r, 0.8, 1.25) * (mirrored ? -1 : 1);
	in[2] = tu_uniform(r, 80, 100) * 3.14159265358979323846 / 180;
	in[3] = tu_uniform(r, 250, 400);
	in[4] = tu_uniform(r, 200, 300);
	random_dist(r, L, d);
	for (int j = 0; j < 3; j++) {
		pose[j] = tu_uniform(r, -0.5, 0.5);
		pose[3 + j] = tu_uniform(r, -0.2, 0.2);
	}
	pose[5] = tu_uniform(r, 4, 8);
	tu_rotation(r, R);
	for (int i = 0; i < 9; i++)
		R0[i] = R[i / 3][i % 3];
}

/*
 * A fisheye point: a direction up to 100 degrees off the axis (past the
 * camera plane) at depth 1-5, taken back to the world of the pose.
 */
static void fisheye_world(tu_rng *r, const double *pose, const double *R0,
                          double P[3])
{
	double th = tu_uniform(r, 0, 100) * 3.14159265358979323846 / 180;
	double ph = tu_uniform(r, 0, 2 * 3.14159265358979323846);
	double d = tu_uniform(r, 1, 5), Xc[3], Rw[3][3], Y[3], w[3];

	Xc[0] = d * sin(th) * cos(ph), Xc[1] = d * sin(th) * sin(ph);
	Xc[2] = d * cos(th);
	for (int i = 0; i < 3; i++)
		w[i] = -pose[i];
	cc_rodrigues(w, Rw); /* exp(-[w]x), the inverse rotation */
	for (int i = 0; i < 3; i++)
		Y[i] = Rw[i][0] * (Xc[0] - pose[3]) + Rw[i][1] * (Xc[1] - pose[4]) +
		       Rw[i][2] * (Xc[2] - pose[5]);
	for (int i = 0; i < 3; i++)
		P[i] = R0[i] * Y[0] + R0[3 + i] * Y[1] + R0[6 + i] * Y[2];
}

/* A point in the model's domain (camera frame depth 2-10, or a wide
   fisheye direction), observed near its projection. */
static int random_point(tu_rng *r, lens L, const double *in,
                        const double *d, const double *pose, const double *R0,
                        cc_corr *c)
{
	double res[2];

	for (int tries = 0; tries < 100; tries++) {
		double P[3];
		if (L.dm == CC_DIST_FISHEYE) {
			fisheye_world(r, pose, R0, P);
		} else {
			for (int i = 0; i < 3; i++)
				P[i] = tu_uniform(r, -1, 1);
		}
		c->X = P[0], c->Y = P[1], c->Z = P[2];
		c->x = c->y = 0;
		if (cci_model_residual(L.dm, L.flags, in, d, pose, R0, c, res,
		                       NULL) != 0)
			continue;
		/* observed = predicted + a few pixels */
		c->x = -res[0] + tu_uniform(r, -3, 3);
		c->y = -res[1] + tu_uniform(r, -3, 3);
		return 0;
	}
	return -1;
}

/*
 * Step for parameter j: relative for the scales (pixels, translation),
 * absolute for the dimensionless ones (angles, distortion).
 */
static double step(const double *v, int j)
{
	if (j >= CC_J_DIST && j < CC_J_POSE)
		return 1e-4; /* small coefficients: a larger step, less noise */
	if (j == 2 || (j >= CC_J_POSE && j < CC_J_POSE + 3))
		return 1e-6;
	return 1e-6 * fmax(fabs(v[j]), 1);
}

/* Central difference of the residual w.r.t. parameter j of the view. */
static void numeric_column(lens L, double *v, const double *R0,
                           const cc_corr *c, int j, double col[2])
{
	double save = v[j], h = step(v, j), rp[2], rm[2];

	v[j] = save + h;
	ck_assert_int_eq(cci_model_residual(L.dm, L.flags, v, v + CC_NI,
	                 v + CC_NI + CC_ND, R0, c, rp, NULL), 0);
	v[j] = save - h;
	ck_assert_int_eq(cci_model_residual(L.dm, L.flags, v, v + CC_NI,
	                 v + CC_NI + CC_ND, R0, c, rm, NULL), 0);
	v[j] = save;
	col[0] = (rp[0] - rm[0]) / (2 * h);
	col[1] = (rp[1] - rm[1]) / (2 * h);
}

/* The distortion columns a lens has (cc_dist_count's slots). */
static int slots(lens L)
{
	cc_distortion d = { L.dm, 3, 0, { 0 }, L.flags };

	return cc_dist_count(&d);
}

/*
 * Worst ratio of |analytic - numeric| to the tolerance 1e-6 |numeric| +
 * the rounding noise of the difference, 100 eps |pixel| / h (the residual
 * is pixels of hundreds, so each evaluation carries that much rounding).
 * A ratio below 1 passes; a wrong term gives ratios of 1e3 and more.
 * The distortion columns past the lens's slots are not the model's.
 */
static double jacobian_error(lens L, unsigned seed, int mirrored)
{
	tu_rng r;
	double v[CC_NVIEW], R0[9], worst = 0;
	int nk = slots(L);

	tu_seed(&r, seed);
	random_params(&r, L, v, v + CC_NI, v + CC_NI + CC_ND, R0, mirrored);
	for (int k = 0; k < 20; k++) {
		cc_corr c;
		double res[2], J[2][CC_NVIEW];
		ck_assert_int_eq(random_point(&r, L, v, v + CC_NI,
		                              v + CC_NI + CC_ND, R0, &c), 0);
		ck_assert_int_eq(cci_model_residual(L.dm, L.flags, v, v + CC_NI,
		                 v + CC_NI + CC_ND, R0, &c, res, J), 0);
		for (int j = 0; j < CC_NVIEW; j++) {
			double col[2];
			double noise = 100 * 2.2e-16 * (fabs(c.x) + fabs(c.y) + 1) /
			               step(v, j);
			if (j >= CC_J_DIST + nk && j < CC_J_POSE)
				continue;
			numeric_column(L, v, R0, &c, j, col);
			for (int i = 0; i < 2; i++) {
				double tol = 1e-6 * fabs(col[i]) + noise;
				worst = fmax(worst, fabs(J[i][j] - col[i]) / tol);
			}
		}
	}
	return worst;
}

START_TEST(test_jacobian_fp)
{
	double e = jacobian_error(FP, 100 + (unsigned)_i, _i % 2);
	ck_assert_msg(e < 1, "fp Jacobian error ratio %.3g (seed %d)", e, _i);
}
END_TEST

START_TEST(test_jacobian_brown)
{
	lens L = { CC_DIST_BROWN, 0 };
	double e = jacobian_error(L, 200 + (unsigned)_i, _i % 2);
	ck_assert_msg(e < 1, "brown Jacobian error ratio %.3g (seed %d)", e, _i);
}
END_TEST

START_TEST(test_jacobian_none)
{
	double e = jacobian_error(NONE, 300 + (unsigned)_i, _i % 2);
	ck_assert_msg(e < 1, "pinhole Jacobian error ratio %.3g (seed %d)", e,
	              _i);
}
END_TEST

/* Every combination of rational or brown with thin prism and tilt. */
START_TEST(test_jacobian_rational)
{
	lens L = { _i % 2 ? CC_DIST_RATIONAL : CC_DIST_BROWN,
	           (unsigned)(_i / 2) % 4 };
	double e;

	if (L.dm == CC_DIST_BROWN && L.flags == 0)
		L.dm = CC_DIST_RATIONAL;
	e = jacobian_error(L, 400 + (unsigned)_i, (_i / 8) % 2);
	ck_assert_msg(e < 1, "%s flags %u Jacobian error ratio %.3g (seed %d)",
	              cc_dist_name(L.dm), L.flags, e, _i);
}
END_TEST

/* Fisheye points up to 100 degrees off the axis, past the camera plane. */
START_TEST(test_jacobian_fisheye)
{
	lens L = { CC_DIST_FISHEYE, 0 };
	double e = jacobian_error(L, 500 + (unsigned)_i, _i % 2);

	ck_assert_msg(e < 1, "fisheye Jacobian error ratio %.3g (seed %d)", e,
	              _i);
}
END_TEST

/* At w = 0 exactly the rotation Jacobian takes its Taylor branch. */
START_TEST(test_jacobian_zero_rotation)
{
	tu_rng r;
	double v[CC_NVIEW], R0[9], res[2], J[2][CC_NVIEW];
	cc_corr c;

	tu_seed(&r, 7);
	random_params(&r, FP, v, v + CC_NI, v + CC_NI + CC_ND, R0, 0);
	v[CC_J_POSE] = v[CC_J_POSE + 1] = v[CC_J_POSE + 2] = 0;
	ck_assert_int_eq(random_point(&r, FP, v, v + CC_NI,
	                              v + CC_J_POSE, R0, &c), 0);
	cci_model_residual(CC_DIST_FP, 0, v, v + CC_NI, v + CC_J_POSE, R0, &c, res, J);
	for (int j = CC_J_POSE; j < CC_J_POSE + 3; j++) {
		double col[2];
		numeric_column(FP, v, R0, &c, j, col);
		for (int i = 0; i < 2; i++)
			ck_assert_double_eq_tol(J[i][j], col[i],
			                        1e-6 * (fabs(col[i]) + 10));
	}
}
END_TEST

/* Points behind the camera are outside the model's domain. */
START_TEST(test_behind)
{
	double in[CC_NI] = { 1000, 1000, 3.14159265358979323846 / 2, 320, 240 };
	double d[CC_ND] = { 0 }, pose[CC_NPOSE] = { 0, 0, 0, 0, 0, -5 };
	double R0[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, r[2];
	cc_corr c = { 0, 0, 1, 320, 240 };

	ck_assert_int_ne(cci_model_residual(CC_DIST_NONE, 0, in, d, pose, R0, &c, r,
	                                   NULL), 0);
}
END_TEST

/* Projecting with cc_project and observing there gives a zero residual:
   the fp inverse (Newton on the radius) matches the forward model. */
START_TEST(test_project_consistent)
{
	tu_rng r;
	cc_camera cam;

	tu_seed(&r, 11 + (unsigned)_i);
	tu_camera(&r, _i % 2 ? TU_SKEW : 0, 1, &cam);
	cam.dist.model = _i < 4 ? CC_DIST_FP : CC_DIST_BROWN;
	cam.dist.nrad = 3;
	cam.dist.k[0] = 0.15, cam.dist.k[1] = -0.05, cam.dist.k[2] = 0.01;
	if (cam.dist.model == CC_DIST_BROWN)
		cam.dist.k[2] = 0.001, cam.dist.k[3] = -0.002, cam.dist.k[4] = 0.01;
	for (int k = 0; k < 50; k++) {
		double P[3], p[2], res[2];
		cc_corr c;
		for (int j = 0; j < 3; j++)
			P[j] = tu_uniform(&r, -1, 1);
		ck_assert_int_eq(cc_project(&cam, P, p), CC_OK);
		c.X = P[0], c.Y = P[1], c.Z = P[2], c.x = p[0], c.y = p[1];
		ck_assert_int_eq(cc_residual(&cam, &c, res), CC_OK);
		ck_assert_double_lt(hypot(res[0], res[1]), 1e-9);
	}
}
END_TEST

/* Strong pincushion in the fp model has no inverse past its fold. */
START_TEST(test_fp_no_inverse)
{
	double kap[3] = { -1, 0, 0 }, rd;

	/* r (1 - r^2) peaks at 2 / (3 sqrt 3) ~ 0.385 */
	ck_assert_int_eq(cci_fp_undistort_radius(kap, 0.3, &rd), 0);
	ck_assert_double_eq_tol(rd * (1 - rd * rd), 0.3, 1e-14);
	ck_assert_int_ne(cci_fp_undistort_radius(kap, 0.5, &rd), 0);
}
END_TEST

START_TEST(test_rotation_roundtrip)
{
	tu_rng r;
	/* angles near 0, ordinary, and near pi, where log() changes branch */
	double angles[] = { 0, 1e-9, 1e-5, 0.3, 2, 3.0, 3.1, 3.14, 3.1415926 };

	tu_seed(&r, 5);
	for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++)
		for (int k = 0; k < 10; k++) {
			double w[3], w2[3], R[3][3], R2[3][3], n;
			for (int j = 0; j < 3; j++)
				w[j] = tu_gauss(&r);
			n = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
			for (int j = 0; j < 3; j++)
				w[j] *= angles[a] / n;
			cc_rodrigues(w, R);
			cc_rotation_log(&R[0][0], w2);
			cc_rodrigues(w2, R2);
			for (int i = 0; i < 9; i++)
				ck_assert_double_eq_tol(R[i / 3][i % 3],
				                        R2[i / 3][i % 3], 1e-12);
			if (angles[a] < 3.1)
				for (int j = 0; j < 3; j++)
					ck_assert_double_eq_tol(w[j], w2[j], 1e-9);
		}
}
END_TEST

/*
 * cc_unproject inverts cc_project: a world point's pixel comes back as
 * the point's unit ray in the camera frame to 1e-12, for every model,
 * over a grid of pixels that covers the 640 x 480 image and a quarter of
 * it again on each side.  The lens is of the size real lenses have
 * (random_dist) on an 800 px camera, so that nothing folds inside the
 * grid; loop index: the model (8 of them), skew and mirror (4 each).
 * fisheye: a 190-degree lens, its rays past 90 degrees too (Z < 0).
 */
START_TEST(test_unproject_inverts)
{
	static const lens L[] = {
		{ CC_DIST_NONE, 0 }, { CC_DIST_FP, 0 }, { CC_DIST_BROWN, 0 },
		{ CC_DIST_BROWN, CC_DIST_TILT }, { CC_DIST_RATIONAL, 0 },
		{ CC_DIST_RATIONAL, CC_DIST_THIN_PRISM },
		{ CC_DIST_RATIONAL, CC_DIST_THIN_PRISM | CC_DIST_TILT },
		{ CC_DIST_FISHEYE, 0 }
	};
	lens l = L[_i % 8];
	double worst = 0, d[CC_ND], behind = 0;
	tu_rng r;
	cc_camera cam;
	int fe = l.dm == CC_DIST_FISHEYE;

	tu_seed(&r, 2100 + (unsigned)_i);
	if (fe) {
		tu_fisheye_camera(&r, &cam);
	} else {
		tu_camera(&r, (unsigned)(_i / 8) % 4, 1, &cam);
		cam.in.alpha = 800 * (cam.in.alpha < 0 ? -1 : 1);
		cam.in.beta = 810 * (cam.in.beta < 0 ? -1 : 1);
		random_dist(&r, l, d);
		cam.dist.model = l.dm;
		cam.dist.flags = l.flags;
		cam.dist.nrad = 3;
		cam.dist.tangential = 1;
		for (int j = 0; j < CC_ND; j++)
			cam.dist.k[j] = d[j];
	}
	for (int k = 0; k < 2000; k++) {
		double X[3], P[3], p[2], ray[3], n, O[3];
		if (fe) { /* up to 95 degrees off the axis */
			double th = tu_uniform(&r, 0, 95 * 3.14159265358979 / 180);
			double ph = tu_uniform(&r, 0, 2 * 3.14159265358979);
			X[0] = sin(th) * cos(ph), X[1] = sin(th) * sin(ph);
			X[2] = cos(th);
		} else { /* the ideal ray of a pixel of the grid */
			double q[2] = { tu_uniform(&r, -160, 800),
			                tu_uniform(&r, -120, 600) };
			cc_camera_ray(&cam.in, q, X);
			X[2] = 1;
		}
		n = sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]);
		for (int j = 0; j < 3; j++)
			X[j] /= n;
		/* P = R^T (s X - t) at a distance s of 0.5 to 5 */
		n = tu_uniform(&r, 0.5, 5);
		cc_camera_center(&cam, O);
		for (int j = 0; j < 3; j++)
			P[j] = O[j] + n * (cam.R[0][j] * X[0] + cam.R[1][j] * X[1] +
			                   cam.R[2][j] * X[2]);
		ck_assert_int_eq(cc_project(&cam, P, p), CC_OK);
		ck_assert_msg(cc_unproject(&cam, p, ray) == CC_OK,
		              "lens %d: pixel (%g, %g)", _i % 8, p[0], p[1]);
		for (int j = 0; j < 3; j++)
			worst = fmax(worst, fabs(ray[j] - X[j]));
		behind += ray[2] < 0;
	}
	ck_assert_msg(worst <= 1e-12, "lens %d flags %u: worst %.3g", _i % 8,
	              l.flags, worst);
	if (fe) /* 5 of 95 degrees, uniform in the angle: about 5 % */
		ck_assert_double_gt(behind, 20);
}
END_TEST

/* Pixels without a ray: not finite, past a fold. */
START_TEST(test_unproject_fails)
{
	cc_camera cam;
	tu_rng r;
	double p[2] = { NAN, 240 }, ray[3], fold, xd;

	tu_seed(&r, 77);
	tu_camera(&r, 0, 1, &cam);
	ck_assert_int_eq(cc_unproject(&cam, p, ray), CC_ERR_NUMERIC);
	p[0] = INFINITY;
	ck_assert_int_eq(cc_unproject(&cam, p, ray), CC_ERR_NUMERIC);
	/* brown with k1 = -0.5 folds at r = sqrt(2/3): the largest distorted
	   radius is r (1 - r^2 / 2) there; a pixel 1 % beyond it has no ray */
	cam.dist.model = CC_DIST_BROWN;
	cam.dist.nrad = 1;
	cam.dist.k[0] = -0.5;
	ck_assert_int_eq(cc_dist_fold(&cam.dist, &fold), CC_OK);
	xd = fold * (1 - 0.5 * fold * fold);
	cam.in.theta_deg = 90;
	p[0] = cam.in.x0 + cam.in.alpha * xd * 1.01, p[1] = cam.in.y0;
	ck_assert_int_eq(cc_unproject(&cam, p, ray), CC_ERR_NUMERIC);
	p[0] = cam.in.x0 + cam.in.alpha * xd * 0.99;
	ck_assert_int_eq(cc_unproject(&cam, p, ray), CC_OK);
}
END_TEST

/*
 * normal.c's blocks against the per-point model: J^T J, J^T r and the
 * cost of a view's points, for each lens the blocks take (fp with one to
 * three terms, brown, rational; mirrored, in a shifted and scaled view
 * frame, some points masked, a last block part full).  model.c's
 * Jacobian is checked against central differences above, so this checks
 * the blocks' against them too.
 */
START_TEST(test_normal_blocks)
{
	static const lens lenses[] = { { CC_DIST_FP, 0 }, { CC_DIST_BROWN, 0 },
	                               { CC_DIST_RATIONAL, 0 } };
	lens L = lenses[_i % 3];
	enum { N = 37, LD = 32 };
	cc_corr pts[N];
	unsigned char mask[N];
	double v[CC_NVIEW], R0[9], A[LD * CC_NVIEW] = { 0 }, g[CC_NVIEW] = { 0 };
	double Ar[CC_NVIEW][CC_NVIEW] = { { 0 } }, gr[CC_NVIEW] = { 0 };
	double cost = 0, cost_ref = 0, scale = 0;
	int col[CC_NVIEW], m = 0, nk;
	cci_model_view mv;
	tu_rng r;

	tu_seed(&r, 900 + (unsigned)_i);
	random_params(&r, L, v, v + CC_NI, v + CC_NI + CC_ND, R0, _i % 2);
	if (L.dm == CC_DIST_FP && _i >= 3)
		v[CC_NI + 2] = 0, v[CC_NI + 1] *= _i >= 6 ? 0 : 1;
	for (int k = 0; k < N; k++) {
		ck_assert_int_eq(random_point(&r, L, v, v + CC_NI,
		                              v + CC_NI + CC_ND, R0, &pts[k]), 0);
		mask[k] = k % 7 != 3;
	}
	cci_model_prepare(L.dm, L.flags, v, v + CC_NI, v + CC_NI + CC_ND, R0,
	                  &mv);
	ck_assert(cci_normal_fast(&mv));
	/* a view frame: P' = s (P - c), the same camera points */
	mv.c[0] = 0.25, mv.c[1] = -0.5, mv.c[2] = 0.125, mv.s = 0.5;
	for (int k = 0; k < N; k++) {
		pts[k].X = pts[k].X / mv.s + mv.c[0];
		pts[k].Y = pts[k].Y / mv.s + mv.c[1];
		pts[k].Z = pts[k].Z / mv.s + mv.c[2];
	}
	nk = mv.d.nk;
	for (int j = 0; j < CC_NVIEW; j++)
		if (j < CC_J_DIST + nk || j >= CC_J_POSE)
			col[m++] = j;
	ck_assert_int_eq(cci_normal_view(&mv, pts, mask, N, m, col, LD, A, g,
	                                 &cost), 0);
	for (int k = 0; k < N; k++) {
		double res[2], J[2][CC_NVIEW];
		if (!mask[k])
			continue;
		ck_assert_int_eq(cci_model_residual_v(&mv, &pts[k], res, J), 0);
		cost_ref += res[0] * res[0] + res[1] * res[1];
		for (int b = 0; b < m; b++) {
			gr[b] += J[0][col[b]] * res[0] + J[1][col[b]] * res[1];
			for (int a = 0; a <= b; a++)
				Ar[a][b] += J[0][col[a]] * J[0][col[b]] +
				            J[1][col[a]] * J[1][col[b]];
		}
	}
	ck_assert_double_le(fabs(cost - cost_ref), 1e-12 * cost_ref);
	for (int b = 0; b < m; b++) {
		double sb = sqrt(Ar[b][b]);
		ck_assert_double_le(fabs(g[b] - gr[b]), 1e-10 * sb * sqrt(cost_ref));
		for (int a = 0; a <= b; a++) {
			double e = fabs(A[a + LD * b] - Ar[a][b]) /
			           (sqrt(Ar[a][a]) * sb);
			scale = fmax(scale, e);
		}
	}
	ck_assert_msg(scale < 1e-10, "%s: J^T J differs by %.3g", 
	              cc_dist_name(L.dm), scale);
	/* the cost alone is the same cost */
	{
		double c2 = 0;
		ck_assert_int_eq(cci_normal_view(&mv, pts, mask, N, m, col, LD,
		                                 NULL, NULL, &c2), 0);
		ck_assert_double_eq(c2, cost);
	}
	/* a point behind the camera: outside the domain, as for model.c */
	{
		double Xc[3] = { 0.1, -0.2, -5 }, res[2];
		for (int i = 0; i < 3; i++) {
			double Pv = 0;
			for (int j = 0; j < 3; j++)
				Pv += mv.R[j][i] * (Xc[j] - mv.t[j]); /* R^T (Xc - t) */
			(&pts[N - 1].X)[i] = Pv / mv.s + mv.c[i];
		}
		ck_assert_int_ne(cci_model_residual_v(&mv, &pts[N - 1], res, NULL),
		                 0);
		ck_assert_int_eq(cci_normal_view(&mv, pts, NULL, N, m, col, LD, A,
		                                 g, &cost), -1);
	}
}
END_TEST

/* The blocks take only the models they compute. */
START_TEST(test_normal_models)
{
	double v[CC_NVIEW] = { 800, 800, 3.14159265358979323846 / 2, 320, 240 };
	double R0[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
	static const lens no[] = { { CC_DIST_BROWN, CC_DIST_THIN_PRISM },
	                           { CC_DIST_RATIONAL, CC_DIST_TILT },
	                           { CC_DIST_FISHEYE, 0 }, { CC_DIST_NONE, 0 } };
	cci_model_view mv;

	v[CC_NI + CC_ND + 5] = 5;
	for (size_t i = 0; i < sizeof no / sizeof no[0]; i++) {
		cci_model_prepare(no[i].dm, no[i].flags, v, v + CC_NI,
		                  v + CC_NI + CC_ND, R0, &mv);
		ck_assert(!cci_normal_fast(&mv));
	}
}
END_TEST

static Suite *model_suite(void)
{
	Suite *s = suite_create("model");
	TCase *j = tcase_create("jacobian");
	TCase *p = tcase_create("projection");

	tcase_add_loop_test(j, test_jacobian_fp, 0, 20);
	tcase_add_loop_test(j, test_jacobian_brown, 0, 20);
	tcase_add_loop_test(j, test_jacobian_none, 0, 6);
	tcase_add_loop_test(j, test_jacobian_rational, 0, 16);
	tcase_add_loop_test(j, test_jacobian_fisheye, 0, 20);
	tcase_add_test(j, test_jacobian_zero_rotation);
	tcase_add_loop_test(j, test_normal_blocks, 0, 12);
	tcase_add_test(j, test_normal_models);
	tcase_add_test(p, test_behind);
	tcase_add_loop_test(p, test_project_consistent, 0, 8);
	tcase_add_test(p, test_fp_no_inverse);
	tcase_add_test(p, test_rotation_roundtrip);
	tcase_add_loop_test(p, test_unproject_inverts, 0, 32);
	tcase_add_test(p, test_unproject_fails);
	suite_add_tcase(s, j);
	suite_add_tcase(s, p);
	return s;
}

SUITE_MAIN(model_suite)

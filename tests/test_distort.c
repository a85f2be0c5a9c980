/*
 * test_distort.c - the lens models' table (distort.c): names and slots,
 * the forward maps against their written definitions, the inverse
 * against the forward map, and the folds.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "distort.h"
#include "poly.h"
#include "testutil.h"
#include "suite_main.h"

#define PI 3.14159265358979323846

static cc_distortion lens(cc_dist_model m, unsigned flags)
{
	cc_distortion d;

	memset(&d, 0, sizeof d);
	d.model = m;
	d.flags = flags;
	d.nrad = m == CC_DIST_FP ? 3 : 0;
	return d;
}

START_TEST(names_and_slots)
{
	cc_distortion d = lens(CC_DIST_RATIONAL, 0);
	cc_dist_model m;

	ck_assert_str_eq(cc_dist_name(CC_DIST_FISHEYE), "fisheye");
	ck_assert_ptr_null(cc_dist_name((cc_dist_model)99));
	ck_assert_int_eq(cc_dist_parse("rational", &m), CC_OK);
	ck_assert_int_eq(m, CC_DIST_RATIONAL);
	ck_assert_int_eq(cc_dist_parse("equidistant", &m), CC_ERR_INVAL);
	ck_assert_int_eq(cc_dist_count(&d), 8);
	d.flags = CC_DIST_THIN_PRISM;
	ck_assert_int_eq(cc_dist_count(&d), 12);
	d.flags |= CC_DIST_TILT;
	ck_assert_int_eq(cc_dist_count(&d), 14);
	d = lens(CC_DIST_BROWN, CC_DIST_TILT);
	ck_assert_int_eq(cc_dist_count(&d), 14);
	d = lens(CC_DIST_FISHEYE, CC_DIST_TILT); /* no extras for fisheye */
	ck_assert_int_eq(cc_dist_count(&d), 4);
	d = lens(CC_DIST_FP, 0);
	d.nrad = 2;
	ck_assert_int_eq(cc_dist_count(&d), 2);
	ck_assert_str_eq(cc_dist_coef_name(CC_DIST_RATIONAL, 12), "tau_x");
	ck_assert_str_eq(cc_dist_coef_name(CC_DIST_FP, 0), "kappa1");
	ck_assert_ptr_null(cc_dist_coef_name(CC_DIST_FISHEYE, 4));
	ck_assert_int_eq(cc_dist_coef_index(CC_DIST_BROWN, "p2"), 3);
	ck_assert_int_eq(cc_dist_coef_index(CC_DIST_FISHEYE, "p1"), -1);
}
END_TEST

/* The forward maps are OpenCV's formulas, written out here again. */
START_TEST(forward_definitions)
{
	cc_distortion d = lens(CC_DIST_RATIONAL, CC_DIST_THIN_PRISM);
	double k[14] = { -0.3, 0.1, 0.002, -0.003, -0.02, 0.1, 0.05, 0.01,
	                 0.004, -0.002, 0.003, 0.001, 0, 0 };
	double x = 0.31, y = -0.22, r2 = x * x + y * y, xd[2], xn[2] = { x, y };
	double rad = (1 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2) /
	             (1 + k[5] * r2 + k[6] * r2 * r2 + k[7] * r2 * r2 * r2);
	double u = x * rad + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x) +
	           k[8] * r2 + k[9] * r2 * r2;
	double v = y * rad + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y +
	           k[10] * r2 + k[11] * r2 * r2;
	double th = atan(sqrt(r2)), t2 = th * th, kf[4] = { -0.01, 0.002, -3e-4,
	                                                   2e-5 };
	double thd = th * (1 + kf[0] * t2 + kf[1] * t2 * t2 +
	                   kf[2] * t2 * t2 * t2 + kf[3] * t2 * t2 * t2 * t2);

	memcpy(d.k, k, sizeof k);
	ck_assert_int_eq(cc_distort(&d, xn, xd), CC_OK);
	ck_assert_double_eq_tol(xd[0], u, 1e-15);
	ck_assert_double_eq_tol(xd[1], v, 1e-15);
	d = lens(CC_DIST_FISHEYE, 0);
	memcpy(d.k, kf, sizeof kf);
	ck_assert_int_eq(cc_distort(&d, xn, xd), CC_OK);
	ck_assert_double_eq_tol(xd[0], thd / sqrt(r2) * x, 1e-15);
	ck_assert_double_eq_tol(xd[1], thd / sqrt(r2) * y, 1e-15);
}
END_TEST

/*
 * The tilt: OpenCV's computeTiltProjectionMatrix, T = P(R) R with
 * R = Ry(tau_y) Rx(tau_x), applied to (u, v, 1) and projected.  The
 * matrix product is written out here, apart from radial.c's.
 */
START_TEST(tilt_definition)
{
	cc_distortion d = lens(CC_DIST_BROWN, CC_DIST_TILT);
	double tx = 0.05, ty = -0.03, x = 0.2, y = 0.1, xd[2], xn[2] = { x, y };
	double Rx[3][3] = { { 1, 0, 0 }, { 0, cos(tx), sin(tx) },
	                    { 0, -sin(tx), cos(tx) } };
	double Ry[3][3] = { { cos(ty), 0, -sin(ty) }, { 0, 1, 0 },
	                    { sin(ty), 0, cos(ty) } };
	double R[3][3] = { { 0 } }, w[3];

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			for (int m = 0; m < 3; m++)
				R[i][j] += Ry[i][m] * Rx[m][j];
	{
		double P[3][3] = { { R[2][2], 0, -R[0][2] }, { 0, R[2][2], -R[1][2] },
		                   { 0, 0, 1 } }, T[3][3] = { { 0 } };
		double q[3] = { x, y, 1 };
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				for (int m = 0; m < 3; m++)
					T[i][j] += P[i][m] * R[m][j];
		for (int i = 0; i < 3; i++)
			w[i] = T[i][0] * q[0] + T[i][1] * q[1] + T[i][2] * q[2];
	}
	d.k[12] = tx, d.k[13] = ty;
	ck_assert_int_eq(cc_distort(&d, xn, xd), CC_OK);
	ck_assert_double_eq_tol(xd[0], w[0] / w[2], 1e-15);
	ck_assert_double_eq_tol(xd[1], w[1] / w[2], 1e-15);
}
END_TEST

/* Random coefficients of a lens that does not fold in the unit disc. */
static void random_lens(tu_rng *r, cc_distortion *d)
{
	static const double cv[14] = { 0.2, 0.05, 0.003, 0.003, 0.01, 0.2,
	                               0.05, 0.01, 0.003, 0.001, 0.003, 0.001,
	                               0.03, 0.03 };

	for (int j = 0; j < cc_dist_count(d); j++)
		d->k[j] = d->model == CC_DIST_FISHEYE
		          ? tu_uniform(r, -0.02, 0.02) / (j + 1)
		          : d->model == CC_DIST_FP ? tu_uniform(r, -0.1, 0.1)
		          : (d->model == CC_DIST_BROWN && j >= 5 && j < 8) ? 0
		          : tu_uniform(r, -cv[j], cv[j]);
}

/*
 * cc_undistort inverts cc_distort: the normalised point comes back to
 * 1e-13 (the Newton iteration's 1e-12 in the distorted point, through a
 * Jacobian near 1) for every model, out to 55 degrees off the axis or
 * 0.9 of the radius where the model folds.
 */
START_TEST(undistort_inverts)
{
	static const cc_dist_model m[] = { CC_DIST_NONE, CC_DIST_FP,
	                                   CC_DIST_BROWN, CC_DIST_RATIONAL,
	                                   CC_DIST_FISHEYE };
	tu_rng r;
	cc_distortion d = lens(m[_i % 5], (unsigned)(_i / 5) % 4);
	double worst = 0, fold;

	tu_seed(&r, 900 + (unsigned)_i);
	random_lens(&r, &d);
	ck_assert_int_eq(cc_dist_fold(&d, &fold), CC_OK);
	if (d.model == CC_DIST_FISHEYE)
		fold = tan(fmin(fold, 1.5));
	for (int k = 0; k < 500; k++) {
		double a = tu_uniform(&r, 0, 2 * PI);
		double rr = tu_uniform(&r, 0, fmin(1.4, 0.9 * fold));
		double xn[2] = { rr * cos(a), rr * sin(a) }, xd[2], back[2], ray[3];
		ck_assert_int_eq(cc_distort(&d, xn, xd), CC_OK);
		ck_assert_msg(cc_undistort(&d, xd, back) == CC_OK, "%s at r %.3f",
		              cc_dist_name(d.model), rr);
		worst = fmax(worst, hypot(back[0] - xn[0], back[1] - xn[1]));
		ck_assert_int_eq(cc_undistort_ray(&d, xd, ray), CC_OK);
		ck_assert_double_eq_tol(ray[0] / ray[2], xn[0], 1e-12);
		ck_assert_double_eq_tol(ray[0] * ray[0] + ray[1] * ray[1] +
		                        ray[2] * ray[2], 1, 1e-15);
	}
	ck_assert_msg(worst < 1e-13, "%s flags %u: worst %.3g",
	              cc_dist_name(d.model), d.flags, worst);
}
END_TEST

/*
 * A fisheye past 90 degrees: rays behind the camera plane distort and
 * come back as rays (no normalised point exists for them).
 */
START_TEST(fisheye_past_90)
{
	cc_distortion d = lens(CC_DIST_FISHEYE, 0);
	double fold;

	d.k[0] = -0.02, d.k[1] = 0.001;
	ck_assert_int_eq(cc_dist_fold(&d, &fold), CC_OK);
	ck_assert_double_eq(fold, PI); /* theta_d increases up to pi */
	for (double th = 0.05; th < 3.1; th += 0.05) {
		double X[3] = { sin(th) * 0.6, sin(th) * 0.8, cos(th) }, xd[2];
		double ray[3], xn[2];
		ck_assert_int_eq(cc_distort_ray(&d, X, xd), CC_OK);
		ck_assert_int_eq(cc_undistort_ray(&d, xd, ray), CC_OK);
		for (int i = 0; i < 3; i++)
			ck_assert_double_eq_tol(ray[i], X[i], 1e-12);
		ck_assert_int_eq(cc_undistort(&d, xd, xn),
		                 th < PI / 2 ? CC_OK : CC_ERR_NUMERIC);
	}
}
END_TEST

/*
 * A rational lens whose fold is the pole of its denominator: the pole's
 * root, found to the last bit, may lie an ulp past it, where r rad(r) has
 * the wrong sign; the inverse still starts inside (a point 0.36 of the
 * way to the fold, which the bracket used to refuse).
 */
START_TEST(rational_pole_start)
{
	cc_distortion d = lens(CC_DIST_RATIONAL, 0);
	static const double k[8] = {
		-0.074647988176440944, -0.060097784462632503,
		-0.0040068891073352653, -0.0079032851638450377,
		0.030501381572862418, -0.10680164357472842,
		-0.068586933375324649, -0.0072302307058744048 };
	double xd[2] = { -0.54615377595984727, -0.29318683076187851 };
	double xn[2], back[2], fold;

	memcpy(d.k, k, sizeof k);
	d.nrad = 3, d.tangential = 1;
	ck_assert_int_eq(cc_dist_fold(&d, &fold), CC_OK);
	ck_assert_double_lt(fold, 2); /* the pole, not a maximum */
	ck_assert_int_eq(cc_undistort(&d, xd, xn), CC_OK);
	ck_assert_int_eq(cc_distort(&d, xn, back), CC_OK);
	ck_assert_double_le(hypot(back[0] - xd[0], back[1] - xd[1]), 1e-12);
}
END_TEST

/*
 * A fisheye point's pixel depends on its ray only: the same ray scaled
 * from 1e-300 to 1e300 maps to the same distorted point (to 1e-15), its
 * Jacobian in X scaling as 1 / s (checked against central differences at
 * each scale).  rho^2 used to overflow past 1e154 (the principal point)
 * and underflow below 1e-154 (0.76 px off at 1e-160, refused at 1e-170).
 * A brown map that overflows is refused, not CC_OK with NaN.
 */
START_TEST(fisheye_scale_free)
{
	cc_distortion d = lens(CC_DIST_FISHEYE, 0), b = lens(CC_DIST_BROWN, 0);
	const double u[3] = { 0.3, -0.5, 0.8 };
	double ref[2], xd[2];
	cci_dist cd;

	d.k[0] = -0.02, d.k[1] = 0.001, d.k[2] = 0.0005;
	ck_assert_int_eq(cc_distort_ray(&d, u, ref), CC_OK);
	ck_assert_int_eq(cci_dist_prepare_of(&d, &cd), 0);
	for (int e = -300; e <= 300; e += 10) {
		double s = pow(10, e), X[3] = { u[0] * s, u[1] * s, u[2] * s };
		double J[2][3], dk[2][CC_ND];
		ck_assert_int_eq(cc_distort_ray(&d, X, xd), CC_OK);
		ck_assert_msg(fabs(xd[0] - ref[0]) < 1e-15 &&
		              fabs(xd[1] - ref[1]) < 1e-15, "scale 1e%d: %.17g %.17g",
		              e, xd[0], xd[1]);
		ck_assert_int_eq(cd.desc->forward_ray(&cd, X, xd, J, dk), 0);
		for (int j = 0; j < 3; j++) {
			double h = 1e-6 * s, Xp[3], Xm[3], xp[2], xm[2];
			memcpy(Xp, X, sizeof Xp), memcpy(Xm, X, sizeof Xm);
			Xp[j] += h, Xm[j] -= h;
			ck_assert_int_eq(cd.desc->forward_ray(&cd, Xp, xp, NULL, NULL), 0);
			ck_assert_int_eq(cd.desc->forward_ray(&cd, Xm, xm, NULL, NULL), 0);
			for (int i = 0; i < 2; i++)
				ck_assert_msg(fabs((xp[i] - xm[i]) / (2 * h) - J[i][j]) <
				              1e-6 / s, "scale 1e%d: dX[%d][%d]", e, i, j);
		}
	}
	b.k[0] = -0.5;
	ck_assert_int_eq(cc_distort(&b, (double[2]){ 1e200, 0 }, xd),
	                 CC_ERR_NUMERIC);
}
END_TEST

/*
 * Where a model folds, its inverse reports it.  fisheye with k1 = -0.2:
 * d theta_d / d theta = 1 - 0.6 theta^2 vanishes at 1/sqrt(0.6).
 */
START_TEST(folds_reported)
{
	cc_distortion d = lens(CC_DIST_FISHEYE, 0);
	double fold, xd[2], ray[3], X[3];

	d.k[0] = -0.2;
	ck_assert_int_eq(cc_dist_fold(&d, &fold), CC_OK);
	ck_assert_double_eq_tol(fold, 1 / sqrt(0.6), 1e-15);
	/* the largest theta_d there is theta_d(fold) */
	xd[0] = fold * (1 - 0.2 * fold * fold) * 1.001, xd[1] = 0;
	ck_assert_int_eq(cc_undistort_ray(&d, xd, ray), CC_ERR_NUMERIC);
	xd[0] *= 0.99 / 1.001;
	ck_assert_int_eq(cc_undistort_ray(&d, xd, ray), CC_OK);
	X[0] = sin(fold * 1.01), X[1] = 0, X[2] = cos(fold * 1.01);
	ck_assert_int_eq(cc_distort_ray(&d, X, xd), CC_ERR_NUMERIC);
	/* brown with k1 = -0.5: r (1 - 0.5 r^2) folds at r^2 = 2/3 */
	d = lens(CC_DIST_BROWN, 0);
	d.k[0] = -0.5;
	ck_assert_int_eq(cc_dist_fold(&d, &fold), CC_OK);
	ck_assert_double_eq_tol(fold, sqrt(2.0 / 3), 1e-15);
	xd[0] = fold * (1 - 0.5 * fold * fold) * 1.0001, xd[1] = 0;
	ck_assert_int_eq(cc_undistort(&d, xd, X), CC_ERR_NUMERIC);
	/* rational: the pole of 1 - 4 r^2 at r = 1/2 comes first */
	d = lens(CC_DIST_RATIONAL, 0);
	d.k[5] = -4;
	ck_assert_int_eq(cc_dist_fold(&d, &fold), CC_OK);
	ck_assert_double_eq_tol(fold, 0.5, 1e-15);
	X[0] = 0.5, X[1] = 0; /* on the pole: no image at all */
	ck_assert_int_eq(cc_distort(&d, X, xd), CC_ERR_NUMERIC);
	/* no fold: HUGE_VAL */
	d = lens(CC_DIST_BROWN, 0);
	d.k[0] = 0.1;
	ck_assert_int_eq(cc_dist_fold(&d, &fold), CC_OK);
	ck_assert(fold == HUGE_VAL);
}
END_TEST

/* The root isolation behind the folds, on polynomials with known roots. */
START_TEST(poly_roots)
{
	/* (t - 1)(t - 2)(t - 3) = t^3 - 6 t^2 + 11 t - 6 */
	double c[4] = { -6, 11, -6, 1 }, r[8];
	/* (t - 0.5)(t + 4); a constant has none */
	double d2[3] = { -2, 3.5, 1 }, q[2] = { 1, 0 };

	ck_assert_int_eq(cci_poly_roots(c, 3, 0, 10, r), 3);
	for (int i = 0; i < 3; i++)
		ck_assert_double_eq_tol(r[i], i + 1, 1e-14);
	ck_assert_int_eq(cci_poly_roots(c, 3, 1.5, 2.5, r), 1);
	ck_assert_double_eq_tol(cci_poly_first_positive(c, 3), 1, 1e-14);
	ck_assert_double_eq_tol(cci_poly_first_positive(d2, 2), 0.5, 1e-15);
	ck_assert(cci_poly_first_positive(q, 1) == HUGE_VAL);
}
END_TEST

static Suite *distort_suite(void)
{
	Suite *s = suite_create("distort");
	TCase *t = tcase_create("distort");

	tcase_add_test(t, names_and_slots);
	tcase_add_test(t, forward_definitions);
	tcase_add_test(t, tilt_definition);
	tcase_add_loop_test(t, undistort_inverts, 0, 20);
	tcase_add_test(t, rational_pole_start);
	tcase_add_test(t, fisheye_past_90);
	tcase_add_test(t, fisheye_scale_free);
	tcase_add_test(t, folds_reported);
	tcase_add_test(t, poly_roots);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(distort_suite)

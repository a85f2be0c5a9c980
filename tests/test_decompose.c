/*
 * test_decompose.c - K, R, t from M by (1.27)-(1.30), the mirrored case,
 * and Theorem 1's diagnostics.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "suite_main.h"

static double rel(double a, double b)
{
	return fabs(a - b) / fmax(fabs(b), 1);
}

static void assert_proper(double R[3][3])
{
	double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
	             R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
	             R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);

	ck_assert_double_eq_tol(det, 1, 1e-12);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double d = R[i][0] * R[j][0] + R[i][1] * R[j][1] +
			           R[i][2] * R[j][2];
			ck_assert_double_eq_tol(d, i == j, 1e-12);
		}
}

/*
 * Round trip: M = s K (R t) with a random scale s of either sign gives
 * back K, R, t.  Noise-free, so only rounding separates them: 1e-10
 * relative is ample for focal lengths up to 3000 px.
 */
START_TEST(test_roundtrip)
{
	unsigned flags = (_i % 2 ? TU_SKEW : 0) | (_i % 4 >= 2 ? TU_MIRROR : 0);
	tu_rng r;
	cc_camera cam, got;
	cc_diag d;
	double M[3][4], s;
	cc_corr pts[20];

	tu_seed(&r, 40 + (unsigned)_i);
	tu_camera(&r, flags, 10, &cam);
	ck_assert_int_eq(tu_points(&r, &cam, 10, 20, 0, pts), 0);
	cc_camera_M(&cam, M);
	s = tu_uniform(&r, 0.01, 100) * (_i % 3 == 0 ? -1 : 1);
	for (int i = 0; i < 12; i++)
		M[i / 4][i % 4] *= s;
	ck_assert_int_eq(cc_decompose(M, pts, 20, &got, &d, NULL), CC_OK);
	ck_assert_int_eq(got.mirrored, cam.mirrored);
	ck_assert_double_lt(rel(got.in.alpha, cam.in.alpha), 1e-10);
	ck_assert_double_lt(rel(got.in.beta, cam.in.beta), 1e-10);
	ck_assert_double_lt(rel(got.in.theta_deg, cam.in.theta_deg), 1e-10);
	ck_assert_double_lt(rel(got.in.x0, cam.in.x0), 1e-10);
	ck_assert_double_lt(rel(got.in.y0, cam.in.y0), 1e-10);
	for (int i = 0; i < 9; i++)
		ck_assert_double_lt(fabs(got.R[i / 3][i % 3] - cam.R[i / 3][i % 3]),
		                    1e-10);
	for (int i = 0; i < 3; i++)
		ck_assert_double_lt(rel(got.t[i], cam.t[i]), 1e-10);
	assert_proper(got.R);
	ck_assert_uint_eq(d.behind, 0);
	ck_assert_int_eq(d.det_a > 0, (s > 0) != cam.mirrored);
}
END_TEST

/* The camera centre is the null vector of M. */
START_TEST(test_center)
{
	tu_rng r;
	cc_camera cam;
	double M[3][4], O[3];

	tu_seed(&r, 3);
	tu_camera(&r, TU_SKEW, 1, &cam);
	cc_camera_M(&cam, M);
	cc_camera_center(&cam, O);
	for (int i = 0; i < 3; i++)
		ck_assert_double_lt(fabs(M[i][0] * O[0] + M[i][1] * O[1] +
		                         M[i][2] * O[2] + M[i][3]), 1e-9);
}
END_TEST

/* Without points, the world origin is taken to be in front. */
START_TEST(test_no_points)
{
	tu_rng r;
	cc_camera cam, got;
	double M[3][4];

	tu_seed(&r, 8);
	tu_camera(&r, 0, 1, &cam);
	cc_camera_M(&cam, M);
	for (int i = 0; i < 12; i++)
		M[i / 4][i % 4] *= -3;
	ck_assert_int_eq(cc_decompose(M, NULL, 0, &got, NULL, NULL), CC_OK);
	ck_assert_double_gt(got.t[2], 0);
	ck_assert_double_lt(rel(got.in.alpha, cam.in.alpha), 1e-10);
}
END_TEST

START_TEST(test_diagnostics)
{
	tu_rng r;
	cc_camera cam;
	cc_diag d;
	double M[3][4];

	tu_seed(&r, 9);
	tu_camera(&r, 0, 1, &cam);
	cam.in.beta = cam.in.alpha; /* zero skew, unit aspect */
	cc_camera_M(&cam, M);
	cc_diagnose(M, &d);
	ck_assert_double_lt(fabs(d.skew_resid), 1e-12);
	ck_assert_double_lt(fabs(d.aspect_resid), 1e-12);
	cam.in.theta_deg = 89;
	cc_camera_M(&cam, M);
	cc_diagnose(M, &d);
	/* (a1 x a3).(a2 x a3) / norms = -cos(theta) */
	ck_assert_double_eq_tol(d.skew_resid, -cos(89 * 3.14159265358979 / 180),
	                        1e-12);
}
END_TEST

START_TEST(test_not_a_camera)
{
	double M[3][4] = { { 1, 2, 3, 4 }, { 2, 4, 6, 1 }, { 0, 0, 1, 5 } };
	double Z[3][4] = { { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 0, 1 } };
	cc_camera cam;
	cc_error err;

	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_decompose(M, NULL, 0, &cam, NULL, &err),
	                 CC_ERR_DEGENERATE);
	ck_assert_ptr_nonnull(strstr(err.msg, "det A"));
	ck_assert_int_eq(cc_decompose(Z, NULL, 0, &cam, NULL, &err),
	                 CC_ERR_DEGENERATE);
}
END_TEST

/* Points behind the camera are counted. */
START_TEST(test_behind)
{
	tu_rng r;
	cc_camera cam, got;
	cc_diag d;
	double M[3][4];
	cc_corr pts[10];

	tu_seed(&r, 10);
	tu_camera(&r, 0, 1, &cam);
	ck_assert_int_eq(tu_points(&r, &cam, 1, 10, 0, pts), 0);
	/* move three points behind the camera centre */
	for (int i = 0; i < 3; i++) {
		double O[3];
		cc_camera_center(&cam, O);
		pts[i].X = O[0] - 10 * cam.R[2][0];
		pts[i].Y = O[1] - 10 * cam.R[2][1];
		pts[i].Z = O[2] - 10 * cam.R[2][2];
	}
	cc_camera_M(&cam, M);
	ck_assert_int_eq(cc_decompose(M, pts, 10, &got, &d, NULL), CC_OK);
	ck_assert_uint_eq(d.behind, 3);
}
END_TEST

static Suite *decompose_suite(void)
{
	Suite *s = suite_create("decompose");
	TCase *t = tcase_create("decompose");

	tcase_add_loop_test(t, test_roundtrip, 0, 40);
	tcase_add_test(t, test_center);
	tcase_add_test(t, test_no_points);
	tcase_add_test(t, test_diagnostics);
	tcase_add_test(t, test_not_a_camera);
	tcase_add_test(t, test_behind);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(decompose_suite)

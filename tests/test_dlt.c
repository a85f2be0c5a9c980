/*
 * test_dlt.c - the linear estimate of M (§1.3.1) and its refusals.
 */
#include <check.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "suite_main.h"

/* max |A - B| / max |B| over the 3x4 entries */
static double mat_err(double A[3][4], double B[3][4])
{
	double d = 0, m = 0;

	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 4; c++) {
			d = fmax(d, fabs(A[r][c] - B[r][c]));
			m = fmax(m, fabs(B[r][c]));
		}
	return d / m;
}

static cc_corr *synthetic(unsigned seed, unsigned flags, size_t n,
                          double sigma, cc_camera *cam)
{
	tu_rng r;
	cc_corr *p = malloc(n * sizeof *p);

	tu_seed(&r, seed);
	tu_camera(&r, flags, 100, cam);
	ck_assert_int_eq(tu_points(&r, cam, 100, n, sigma, p), 0);
	return p;
}

/*
 * Noise-free data give M exactly: the error is rounding only, a few
 * units of 1e-16 times the conditioning of the normalised system (< 1e3).
 */
START_TEST(test_exact_recovery)
{
	unsigned flags = (_i % 2 ? TU_SKEW : 0) | (_i % 3 == 0 ? TU_MIRROR : 0);
	cc_camera cam;
	cc_corr *p = synthetic(1000 + (unsigned)_i, flags, 6 + 10 * _i, 0, &cam);
	cc_dlt_result res;
	cc_error err;
	double M[3][4];

	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_dlt(p, 6 + 10 * (size_t)_i, 0, &res, &err), CC_OK);
	cc_camera_M(&cam, M);
	ck_assert_msg(mat_err(res.M, M) < 1e-10, "M error %.3g",
	              mat_err(res.M, M));
	ck_assert_double_lt(res.gap, 1e-10);
	ck_assert(res.normalized);
	free(p);
}
END_TEST

/* The chapter's raw system, solved by a plain SVD of the full matrix. */
static void plain_svd_dlt(const cc_corr *p, size_t n, double M[3][4],
                          double sv[12])
{
	size_t m = 2 * n;
	double *A = calloc(m * 12, sizeof *A), Vt[144], s[12], sup[11];

	for (size_t i = 0; i < n; i++) {
		double P[4] = { p[i].X, p[i].Y, p[i].Z, 1 };
		for (int j = 0; j < 4; j++) {
			A[2 * i + m * j] = P[j];
			A[2 * i + m * (8 + j)] = -p[i].x * P[j];
			A[2 * i + 1 + m * (4 + j)] = P[j];
			A[2 * i + 1 + m * (8 + j)] = -p[i].y * P[j];
		}
	}
	ck_assert_int_eq(LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', (int)m, 12,
	                                A, (int)m, s, NULL, 1, Vt, 12, sup), 0);
	for (int j = 0; j < 12; j++) {
		M[j / 4][j % 4] = Vt[11 + 12 * j];
		sv[j] = s[j];
	}
	free(A);
}

/* Same direction up to sign and scale: normalise ||a3|| and compare. */
static void canonical(double M[3][4], double sign_ref)
{
	double a3 = sqrt(M[2][0] * M[2][0] + M[2][1] * M[2][1] +
	                 M[2][2] * M[2][2]);
	double s = (M[2][3] * sign_ref < 0 ? -1 : 1) / a3;

	for (int i = 0; i < 12; i++)
		M[i / 4][i % 4] *= s;
}

START_TEST(test_raw_equals_plain_svd)
{
	cc_camera cam;
	size_t n = 40;
	cc_corr *p = synthetic(77 + (unsigned)_i, TU_SKEW, n, 0.5, &cam);
	cc_dlt_result res;
	double M[3][4], sv[12];

	ck_assert_int_eq(cc_dlt(p, n, CC_DLT_NO_NORMALIZE, &res, NULL), CC_OK);
	ck_assert(!res.normalized);
	plain_svd_dlt(p, n, M, sv);
	canonical(M, res.M[2][3]);
	ck_assert_msg(mat_err(res.M, M) < 1e-9, "raw DLT vs plain SVD: %.3g",
	              mat_err(res.M, M));
	/* the QR reduction keeps the singular values */
	ck_assert_double_lt(tu_reldiff(res.sv, sv, 12, sv[0] * 1e-14), 1e-9);
	free(p);
}
END_TEST

/* Normalisation matters with noise: it never does worse here. */
START_TEST(test_normalised_better)
{
	cc_camera cam;
	size_t n = 200;
	cc_corr *p = synthetic(500 + (unsigned)_i, 0, n, 1.0, &cam);
	cc_dlt_result a, b;
	cc_reproj ra, rb;

	ck_assert_int_eq(cc_dlt(p, n, 0, &a, NULL), CC_OK);
	ck_assert_int_eq(cc_dlt(p, n, CC_DLT_NO_NORMALIZE, &b, NULL), CC_OK);
	cc_reprojection_M(a.M, p, n, &ra);
	cc_reprojection_M(b.M, p, n, &rb);
	/* sigma = 1 px per coordinate: per-point RMS about sqrt(2) */
	ck_assert_double_lt(ra.rms, 1.6);
	ck_assert_double_le(ra.rms, rb.rms * 1.01);
	ck_assert_double_lt(a.cond, b.cond);
	free(p);
}
END_TEST

static void expect_refusal(const cc_corr *p, size_t n, cc_status want,
                           const char *word)
{
	cc_dlt_result res;
	cc_error err;

	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_dlt(p, n, 0, &res, &err), want);
	ck_assert_msg(strstr(err.msg, word) != NULL, "'%s' lacks '%s'",
	              err.msg, word);
}

START_TEST(test_refusals)
{
	cc_camera cam;
	size_t n = 50;
	cc_corr *p = synthetic(9, 0, n, 0, &cam), *q = malloc(n * sizeof *q);
	tu_rng r;

	expect_refusal(p, 5, CC_ERR_TOOFEW, "at least 6");
	/* coplanar: Z = 0 exactly, then 1e-12 noise (relative 1e-14) */
	memcpy(q, p, n * sizeof *q);
	for (size_t i = 0; i < n; i++)
		q[i].Z = 0;
	expect_refusal(q, n, CC_ERR_DEGENERATE, "coplanar");
	tu_seed(&r, 1);
	for (size_t i = 0; i < n; i++)
		q[i].Z = 1e-12 * tu_gauss(&r);
	expect_refusal(q, n, CC_ERR_DEGENERATE, "coplanar");
	/* a tilted plane is a plane too */
	for (size_t i = 0; i < n; i++)
		q[i].Z = 0.3 * q[i].X - 0.7 * q[i].Y + 5;
	expect_refusal(q, n, CC_ERR_DEGENERATE, "planar target");
	/* collinear and coincident */
	for (size_t i = 0; i < n; i++)
		q[i].Y = q[i].Z = 2 * q[i].X;
	expect_refusal(q, n, CC_ERR_DEGENERATE, "collinear");
	for (size_t i = 0; i < n; i++)
		q[i].X = q[i].Y = q[i].Z = 1;
	expect_refusal(q, n, CC_ERR_DEGENERATE, "coincide");
	/* all pixels identical */
	memcpy(q, p, n * sizeof *q);
	for (size_t i = 0; i < n; i++)
		q[i].x = 100, q[i].y = 200;
	expect_refusal(q, n, CC_ERR_DEGENERATE, "identical");
	/* non-finite from a library caller */
	memcpy(q, p, n * sizeof *q);
	q[3].y = NAN;
	expect_refusal(q, n, CC_ERR_INVAL, "finite");
	free(p);
	free(q);
}
END_TEST

/* Nearly coplanar (thickness 1e-4 of the extent) is solved with a warning. */
START_TEST(test_near_planar_warns)
{
	cc_camera cam;
	size_t n = 100;
	cc_corr *p = synthetic(12, 0, n, 0, &cam);
	cc_dlt_result res;
	cc_error err;

	for (size_t i = 0; i < n; i++) {
		double P[3], x[2];
		p[i].Z = (i % 2 ? 1e-2 : -1e-2);
		P[0] = p[i].X, P[1] = p[i].Y, P[2] = p[i].Z;
		ck_assert_int_eq(cc_project(&cam, P, x), CC_OK);
		p[i].x = x[0], p[i].y = x[1];
	}
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_dlt(p, n, 0, &res, &err), CC_OK);
	ck_assert_ptr_nonnull(strstr(err.warn, "nearly coplanar"));
	free(p);
}
END_TEST

/* Six points on a line plus one more: rank deficient, refused. */
START_TEST(test_rank_deficient)
{
	cc_camera cam;
	size_t n = 12;
	cc_corr *p = synthetic(21, 0, n, 0, &cam);

	/* two parallel lines span only a plane */
	for (size_t i = 0; i < n; i++) {
		double P[3], x[2];
		p[i].X = (double)i, p[i].Y = (double)(i % 2), p[i].Z = 0.5 * i;
		P[0] = p[i].X, P[1] = p[i].Y, P[2] = p[i].Z;
		ck_assert_int_eq(cc_project(&cam, P, x), CC_OK);
		p[i].x = x[0], p[i].y = x[1];
	}
	expect_refusal(p, n, CC_ERR_DEGENERATE, "coplanar");
	free(p);
}
END_TEST

/* Seven correspondences of five distinct points: rank 10, null space 2. */
START_TEST(test_duplicates_rank)
{
	cc_camera cam;
	cc_corr *p = synthetic(22, 0, 7, 0, &cam);

	p[5] = p[0];
	p[6] = p[1];
	expect_refusal(p, 7, CC_ERR_DEGENERATE, "null space");
	free(p);
}
END_TEST

static Suite *dlt_suite(void)
{
	Suite *s = suite_create("dlt");
	TCase *t = tcase_create("dlt");

	tcase_add_loop_test(t, test_exact_recovery, 0, 30);
	tcase_add_loop_test(t, test_raw_equals_plain_svd, 0, 5);
	tcase_add_loop_test(t, test_normalised_better, 0, 5);
	tcase_add_test(t, test_refusals);
	tcase_add_test(t, test_near_planar_warns);
	tcase_add_test(t, test_rank_deficient);
	tcase_add_test(t, test_duplicates_rank);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(dlt_suite)

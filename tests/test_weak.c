/*
 * test_weak.c - configurations close to a degenerate one (design §2.4):
 * points on a twisted cubic, a cubic or a plane and a line through the
 * camera centre warn or are refused with the figure; good rigs, the
 * sample, a tripod and joint board views are left alone.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "spread.h"
#include "weak.h"
#include "testutil.h"
#include "suite_main.h"

#define CUBIC_WARN "lie close to one twisted cubic (quadric spread"
#define GAP_WARN "close to a degenerate configuration (DLT null-space gap"
#define GAP_REFUSE "too close to a degenerate configuration"

/* The camera at C looking at T, focal length f px, rolled about its axis. */
static void look_at(const double C[3], const double T[3], double f,
                    double roll, cc_camera *cam)
{
	double z[3], x[3], y[3], up[3] = { 0, 0, 1 }, n;

	memset(cam, 0, sizeof *cam);
	for (int i = 0; i < 3; i++)
		z[i] = T[i] - C[i];
	n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
	for (int i = 0; i < 3; i++)
		z[i] /= n;
	if (fabs(z[2]) > 0.9)
		up[0] = 1, up[2] = 0;
	x[0] = z[1] * up[2] - z[2] * up[1];
	x[1] = z[2] * up[0] - z[0] * up[2];
	x[2] = z[0] * up[1] - z[1] * up[0];
	n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
	for (int i = 0; i < 3; i++)
		x[i] /= n;
	y[0] = z[1] * x[2] - z[2] * x[1];
	y[1] = z[2] * x[0] - z[0] * x[2];
	y[2] = z[0] * x[1] - z[1] * x[0];
	for (int i = 0; i < 3; i++) {
		cam->R[0][i] = cos(roll) * x[i] + sin(roll) * y[i];
		cam->R[1][i] = -sin(roll) * x[i] + cos(roll) * y[i];
		cam->R[2][i] = z[i];
	}
	for (int i = 0; i < 3; i++)
		cam->t[i] = -(cam->R[i][0] * C[0] + cam->R[i][1] * C[1] +
		              cam->R[i][2] * C[2]);
	cam->in.alpha = cam->in.beta = f;
	cam->in.theta_deg = 90;
	cam->in.x0 = 320, cam->in.y0 = 240;
}

/* The pixels of p[0..n) through cam, with sigma px of Gaussian noise. */
static void observe(tu_rng *r, const cc_camera *cam, double sigma, size_t n,
                    cc_corr *p)
{
	for (size_t i = 0; i < n; i++) {
		double P[3] = { p[i].X, p[i].Y, p[i].Z }, x[2];
		ck_assert_int_eq(cc_project(cam, P, x), CC_OK);
		ck_assert_double_gt(cam->R[2][0] * P[0] + cam->R[2][1] * P[1] +
		                    cam->R[2][2] * P[2] + cam->t[2], 0);
		p[i].x = x[0] + sigma * tu_gauss(r);
		p[i].y = x[1] + sigma * tu_gauss(r);
	}
}

/*
 * n points on the twisted cubic Q(t) = A (t, t^2, t^3), t spread over
 * [-1, 1] (A a rotation with its axes scaled by 1, 0.5-1 and 0.3-1), each
 * moved off the curve by eps times the extent.  The camera is at the
 * centroid plus far extents in a random direction (not on the cubic),
 * with f = 1000 px; or, with far = 0, on the cubic itself at t = 2
 * (with f giving an image about 500 px across).  sigma px of noise.
 */
static void cubic_rig(uint64_t seed, size_t n, double far, double eps,
                      double sigma, cc_camera *cam, cc_corr *p)
{
	double A[3][3], R[3][3], c[3] = { 0 }, C[3], u[3], lo = 1e300,
	       hi = -1e300, s[3], nu;
	tu_rng r;

	tu_seed(&r, seed);
	tu_rotation(&r, R);
	s[0] = 1, s[1] = tu_uniform(&r, 0.5, 1), s[2] = tu_uniform(&r, 0.3, 1);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			A[i][j] = R[i][j] * s[j];
	for (size_t i = 0; i < n; i++) {
		double t = -1 + 2.0 * (double)i / (double)(n - 1) +
		           0.6 / (double)n * tu_uniform(&r, -1, 1);
		double m[3] = { t, t * t, t * t * t }, *P = &p[i].X;
		for (int k = 0; k < 3; k++) {
			P[k] = A[k][0] * m[0] + A[k][1] * m[1] + A[k][2] * m[2];
			c[k] += P[k] / (double)n;
			lo = fmin(lo, P[k]), hi = fmax(hi, P[k]);
		}
	}
	for (size_t i = 0; i < n; i++) {
		p[i].X += eps * (hi - lo) * tu_gauss(&r);
		p[i].Y += eps * (hi - lo) * tu_gauss(&r);
		p[i].Z += eps * (hi - lo) * tu_gauss(&r);
	}
	for (int k = 0; k < 3; k++)
		u[k] = tu_gauss(&r);
	nu = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
	if (far > 0) {
		for (int k = 0; k < 3; k++)
			C[k] = c[k] + far * (hi - lo) * u[k] / nu;
		look_at(C, c, 1000, tu_uniform(&r, -1, 1), cam);
	} else {
		double m[3] = { 2, 4, 8 }, w = 0;
		for (int k = 0; k < 3; k++)
			C[k] = A[k][0] * m[0] + A[k][1] * m[1] + A[k][2] * m[2];
		look_at(C, c, 1, 0, cam);
		for (size_t i = 0; i < n; i++) {
			double P[3] = { p[i].X, p[i].Y, p[i].Z }, x[2];
			ck_assert_int_eq(cc_project(cam, P, x), CC_OK);
			w = fmax(w, fmax(fabs(x[0] - 320), fabs(x[1] - 240)));
		}
		look_at(C, c, 250 / w, tu_uniform(&r, -1, 1), cam);
	}
	observe(&r, cam, sigma, n, p);
}

/* The figure that follows "= " or "is " after what in text. */
static double figure(const char *text, const char *what)
{
	const char *s = strstr(text, what), *eq, *is;

	ck_assert_msg(s != NULL, "'%s' lacks '%s'", text, what);
	eq = strstr(s, " = ");
	is = strstr(s, " is ");
	if (eq == NULL || (is != NULL && is < eq))
		eq = is;
	ck_assert_ptr_nonnull(eq);
	return strtod(eq + 3 + (eq == is), NULL);
}

/*
 * The review's case: 39 points on one twisted cubic that does not pass
 * through the camera, 0.14 px noise.  Without the warning this seed gives
 * alpha = 633 +- 28 for a true 1000 (13 sigma off), exit 0; any 6 points
 * lie on one twisted cubic, and 39 on one constrain the camera little
 * better.
 */
START_TEST(test_review_cubic)
{
	cc_camera cam;
	cc_corr p[39];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	cubic_rig(910, 39, 2, 0, 0.14, &cam, p);
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 39, &o, c, &err) == CC_OK, "%s", err.msg);
	printf("review cubic: alpha %.1f +- %.1f (true %.0f), warning: %s\n",
	       c->cam.in.alpha, c->sigma[CC_P_ALPHA], cam.in.alpha, err.warn);
	/* the points are on the cubic (to 1e-9): the figure is rounding */
	ck_assert_double_lt(figure(err.warn, CUBIC_WARN), 1e-6);
	ck_assert_ptr_null(strstr(err.warn, GAP_WARN));
	/* the figure is of the points, whatever the model */
	o.nonlinear = 0;
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate(p, 39, &o, c, &err), CC_OK);
	ck_assert_ptr_nonnull(strstr(err.warn, CUBIC_WARN));
	free(c);
}
END_TEST

/*
 * More seeds of the review's rig, off the cubic by 0.1% of the extent
 * (sigma8/sigma1 about 2e-3): every one warns, once, also through the
 * robust paths (they judge the points they keep).
 */
START_TEST(test_near_cubic_warns)
{
	cc_camera cam;
	cc_corr p[40];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;
	const char *w;

	cubic_rig(100 + (uint64_t)_i, 40, 2, 1e-3, 0.14, &cam, p);
	if (_i % 3 == 1)
		o.reject = 3;
	else if (_i % 3 == 2)
		o.loss = CC_LOSS_CAUCHY;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 40, &o, c, &err) == CC_OK, "%s", err.msg);
	ck_assert_double_lt(figure(err.warn, CUBIC_WARN), 5e-3);
	w = strstr(err.warn, CUBIC_WARN);
	ck_assert_ptr_null(strstr(w + 1, CUBIC_WARN));
	free(c);
}
END_TEST

/*
 * The critical configuration of §1.3.1: a twisted cubic through the camera
 * centre.  Noise lifts the second null vector above the rank test, and
 * the DLT's gap says it is noise: refused with the figure (before, the
 * fit failed on "points behind the camera").  With the points 0.1% of
 * the extent off that cubic it warns.
 */
START_TEST(test_cubic_through_centre)
{
	cc_camera cam;
	cc_corr p[39];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	cubic_rig(300 + (uint64_t)_i, 39, 0, 0, 0.14, &cam, p);
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate(p, 39, &o, c, &err), CC_ERR_DEGENERATE);
	ck_assert_double_gt(figure(err.msg, GAP_REFUSE), 0.2);
	cubic_rig(300 + (uint64_t)_i, 39, 0, 1e-3, 0.14, &cam, p);
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 39, &o, c, &err) == CC_OK, "%s", err.msg);
	ck_assert_msg(strstr(err.warn, CUBIC_WARN) || strstr(err.warn, GAP_WARN),
	              "'%s'", err.warn);
	free(c);
}
END_TEST

/*
 * The other critical configuration: a plane and a line through the
 * camera centre (34 points on Z = 0, 6 on a line to the centre; the 6 are
 * one pixel).  Refused; in 9 of these 10 seeds with the gap (the tenth
 * fails on points behind the camera, its gap 0.1-0.2).
 */
START_TEST(test_plane_and_line)
{
	enum { N = 40, SEEDS = 10 };
	cc_corr p[N];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	int by_gap = 0;

	for (int k = 0; k < SEEDS; k++) {
		tu_rng r;
		cc_camera cam;
		cc_error err;
		double O[3], A[3] = { 0.3, -0.2, 0.7 }, d[3], nd;

		tu_seed(&r, 400 + (uint64_t)k);
		tu_camera(&r, 0, 1, &cam);
		cc_camera_center(&cam, O);
		for (int j = 0; j < 3; j++)
			d[j] = O[j] - A[j];
		nd = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
		for (int i = 0; i < N; i++) {
			double s = tu_uniform(&r, 0, 0.5);
			if (i < N - 6) {
				p[i].X = tu_uniform(&r, -1, 1);
				p[i].Y = tu_uniform(&r, -1, 1), p[i].Z = 0;
			} else {
				p[i].X = A[0] + s * d[0] / nd;
				p[i].Y = A[1] + s * d[1] / nd;
				p[i].Z = A[2] + s * d[2] / nd;
			}
		}
		observe(&r, &cam, 0.3, N, p);
		memset(&err, 0, sizeof err);
		ck_assert_int_eq(cc_calibrate(p, N, &o, c, &err),
		                 CC_ERR_DEGENERATE);
		printf("plane and line %d: %.100s\n", k, err.msg);
		if (strstr(err.msg, GAP_REFUSE)) {
			ck_assert_double_gt(figure(err.msg, GAP_REFUSE), 0.2);
			by_gap++;
		}
	}
	ck_assert_int_ge(by_gap, SEEDS - 1);
	free(c);
}
END_TEST

/*
 * Three concurrent lines (the edges of a corner, a tripod) also lie on
 * three quadrics, but calibrate well (their straight images fix the
 * distortion): no warning.  The quadrics' common vertex tells them apart.
 */
START_TEST(test_tripod_quiet)
{
	enum { N = 60 };
	tu_rng r;
	cc_camera cam;
	cc_corr p[N];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	tu_seed(&r, 500 + (uint64_t)_i);
	tu_camera(&r, 0, 1, &cam);
	for (int i = 0; i < N; i++) {
		double *P = &p[i].X;
		P[0] = P[1] = P[2] = -0.5;
		P[i % 3] = 2 * tu_uniform(&r, 0, 1) - 0.5;
	}
	observe(&r, &cam, 0.3, N, p);
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, N, &o, c, &err) == CC_OK, "%s", err.msg);
	ck_assert_msg(err.warn[0] == '\0', "%s", err.warn);
	free(c);
}
END_TEST

/*
 * Good rigs (testutil's random cameras and points in a box): 6 to 1000
 * points, 0.1 to 1 px of noise, never a warning or a refusal from 8 points
 * on.  With 6 or 7 points and 1 px of noise (up to 1% of the image) some
 * sets are by chance near the critical cubic through the centre (6 points
 * always lie on a twisted cubic): a warning there must be a true alarm,
 * the camera more than 5% off (design §2.4 has the counts).
 */
START_TEST(test_good_rigs_quiet)
{
	static const size_t ns[] = { 6, 7, 8, 10, 12, 20, 50, 200, 1000 };
	static const double noise[] = { 0.1, 0.3, 1 };
	cc_corr *p = malloc(1000 * sizeof *p);
	cc_calib *c = malloc(sizeof *c);

	for (size_t k = 0; k < sizeof ns / sizeof *ns; k++)
		for (int j = 0; j < 3; j++) {
			tu_rng r;
			cc_camera cam;
			cc_calib_opts o = cc_calib_default_opts();
			cc_error err;
			cc_status s;
			size_t n = ns[k];
			double da;

			tu_seed(&r, 7000 + 100 * (uint64_t)_i + 10 * k + (uint64_t)j);
			tu_camera(&r, _i % 2 ? TU_SKEW : 0, 1, &cam);
			ck_assert_int_eq(tu_points(&r, &cam, 1, n, noise[j], p), 0);
			/* 6 points cannot carry 13 parameters: linear only */
			o.nonlinear = n > 6;
			memset(&err, 0, sizeof err);
			s = cc_calibrate(p, n, &o, c, &err);
			da = fabs(c->cam.in.alpha / cam.in.alpha - 1);
			if (strstr(s == CC_OK ? err.warn : err.msg, "degenerate conf")) {
				ck_assert_msg(n < 8 && (s != CC_OK || da > 0.05),
				              "seed %d, %zu points, %.1f px: %s",
				              _i, n, noise[j], err.warn);
				printf("good rig %d, %zu points, %.1f px: alpha %.0f%% "
				       "off: %.60s...\n", _i, n, noise[j], 100 * da,
				       s == CC_OK ? err.warn : err.msg);
				continue;
			}
			ck_assert_msg(strstr(err.warn, "twisted cubic") == NULL,
			              "%s", err.warn);
		}
	free(p);
	free(c);
}
END_TEST

/* The bundled sample: no warning. */
START_TEST(test_sample_quiet)
{
	cc_points pts = { 0 };
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_points_load("data/sample.txt", &pts, &err), CC_OK);
	ck_assert_int_eq(cc_calibrate(pts.p, pts.n, &o, c, &err), CC_OK);
	ck_assert_msg(err.warn[0] == '\0', "%s", err.warn);
	cc_points_free(&pts);
	free(c);
}
END_TEST

/* Joint calibration of board views (a plane each): no warning. */
START_TEST(test_joint_boards_quiet)
{
	enum { NV = 5, NB = 10 * 7 };
	tu_rng r;
	cc_camera cam, pose;
	cc_corr *p = malloc(NV * NB * sizeof *p);
	cc_view_data v[NV];
	cc_view_result vr[NV];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	tu_seed(&r, 600 + (uint64_t)_i);
	tu_camera(&r, 0, 1, &cam);
	for (int k = 0; k < NV; k++) {
		double C[3] = { tu_uniform(&r, -2, 2), tu_uniform(&r, -2, 2),
		                tu_uniform(&r, 3, 5) }, T[3] = { 0.5, 0.35, 0 };
		cc_corr *q = p + k * NB;
		look_at(C, T, cam.in.alpha, tu_uniform(&r, -0.5, 0.5), &pose);
		pose.in = cam.in;
		for (int i = 0; i < NB; i++)
			q[i].X = 0.1 * (i % 10), q[i].Y = 0.1 * (i / 10), q[i].Z = 0;
		observe(&r, &pose, 0.3, NB, q);
		v[k].pts = q, v[k].n = NB;
	}
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate_joint(v, NV, &o, c, vr, &err) == CC_OK,
	              "%s", err.msg);
	ck_assert_msg(err.warn[0] == '\0', "%s", err.warn);
	free(p);
	free(c);
}
END_TEST

/*
 * The quadric spread against a plain computation of its definition
 * (design §2.4): the scatter of the terms (x^2, y^2, z^2, sqrt 2 xy,
 * sqrt 2 xz, sqrt 2 yz, x, y, z, 1) of the normalised points, its third
 * smallest over its largest eigenvalue, square-rooted; 100 points, some
 * masked (the scatter goes by blocks of 32).
 */
START_TEST(test_quadric_spread_value)
{
	enum { N = 100, Q = 10 };
	cc_corr pts[N];
	unsigned char mask[N];
	double S[Q * Q] = { 0 }, ev[Q], spread, vertex, want;
	const double r2 = 1.4142135623730951;
	cci_spread w;
	tu_rng r;

	tu_seed(&r, 31 + (uint64_t)_i);
	for (int i = 0; i < N; i++) {
		pts[i].X = tu_uniform(&r, -2, 3);
		pts[i].Y = tu_uniform(&r, -1, 1);
		pts[i].Z = tu_uniform(&r, 5, 6);
		pts[i].x = pts[i].y = 0;
		mask[i] = i % 9 != 4;
	}
	ck_assert_int_eq(cci_weak_quadric(pts, N, mask, &spread, &vertex), 0);
	ck_assert_int_eq(cci_spread_of(pts, N, mask, CCI_WORLD, NULL, &w), 0);
	for (int i = 0; i < N; i++) {
		double x = w.scale * (pts[i].X - w.c[0]);
		double y = w.scale * (pts[i].Y - w.c[1]);
		double z = w.scale * (pts[i].Z - w.c[2]);
		double q[Q] = { x * x, y * y, z * z, r2 * x * y, r2 * x * z,
		                r2 * y * z, x, y, z, 1 };
		if (!mask[i])
			continue;
		for (int a = 0; a < Q; a++)
			for (int b = 0; b < Q; b++)
				S[a + Q * b] += q[a] * q[b];
	}
	ck_assert_int_eq(LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', Q, S, Q, ev),
	                 0);
	want = sqrt(fmax(ev[2], 0) / ev[Q - 1]);
	ck_assert_msg(fabs(spread - want) <= 1e-9 * want,
	              "spread %.17g, from its definition %.17g", spread, want);
}
END_TEST

static Suite *weak_suite(void)
{
	Suite *s = suite_create("weak");
	TCase *t = tcase_create("weak");

	tcase_set_timeout(t, 60);
	tcase_add_test(t, test_review_cubic);
	tcase_add_loop_test(t, test_near_cubic_warns, 0, 30);
	tcase_add_loop_test(t, test_cubic_through_centre, 0, 10);
	tcase_add_test(t, test_plane_and_line);
	tcase_add_loop_test(t, test_tripod_quiet, 0, 10);
	tcase_add_loop_test(t, test_good_rigs_quiet, 0, 300);
	tcase_add_test(t, test_sample_quiet);
	tcase_add_loop_test(t, test_joint_boards_quiet, 0, 5);
	tcase_add_loop_test(t, test_quadric_spread_value, 0, 4);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(weak_suite)

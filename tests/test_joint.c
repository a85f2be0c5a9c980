/*
 * test_joint.c - several views of one camera: planar targets (Zhang's
 * initialisation), 3D rigs, uncertainty, degenerate view sets.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "suite_main.h"

enum { GX = 10, GY = 7, NB = GX * GY, MAXV = 20 };

static double rel(double a, double b)
{
	return fabs(a - b) / fabs(b);
}

/* A zero-skew camera with focal ~800 px and optional brown distortion. */
static void board_camera(tu_rng *r, int distort, cc_camera *cam)
{
	memset(cam, 0, sizeof *cam);
	cam->in.alpha = tu_uniform(r, 700, 900);
	cam->in.beta = cam->in.alpha * tu_uniform(r, 0.98, 1.02);
	cam->in.theta_deg = 90;
	cam->in.x0 = 320 + tu_uniform(r, -20, 20);
	cam->in.y0 = 240 + tu_uniform(r, -20, 20);
	if (distort) {
		cam->dist.model = CC_DIST_BROWN;
		cam->dist.nrad = 2;
		cam->dist.k[0] = -0.2, cam->dist.k[1] = 0.05;
	}
}

/*
 * View k of a 10 x 7 board (30 mm pitch, world Z = 0 or, with tilted, a
 * plane through the world), tilted 15-45 degrees, 500-800 mm away.
 */
static void board_view(tu_rng *r, const cc_camera *K, int tilted,
                       double sigma, cc_corr *pts, cc_camera *pose)
{
	double w[3], ang = tu_uniform(r, 15, 45) * 3.14159265358979 / 180;
	double c[3] = { 135, 90, 0 }, a = tu_uniform(r, 0, 6.2831853);

	*pose = *K;
	w[0] = ang * cos(a), w[1] = ang * sin(a), w[2] = tu_uniform(r, -0.5, 0.5);
	cc_rodrigues(w, pose->R);
	for (int i = 0; i < 3; i++)
		pose->t[i] = (i == 2 ? tu_uniform(r, 500, 800) : tu_uniform(r, -30, 30)) -
		             (pose->R[i][0] * c[0] + pose->R[i][1] * c[1] + pose->R[i][2] * c[2]);
	for (int j = 0; j < NB; j++) {
		double P[3] = { 30.0 * (j % GX), 30.0 * (j / GX), 0 }, p[2];
		if (tilted) { /* the plane Z = 0.5 X - 0.2 Y + 40 */
			P[2] = 0.5 * P[0] - 0.2 * P[1] + 40;
		}
		ck_assert_int_eq(cc_project(pose, P, p), CC_OK);
		pts[j].X = P[0], pts[j].Y = P[1], pts[j].Z = P[2];
		pts[j].x = p[0] + sigma * tu_gauss(r);
		pts[j].y = p[1] + sigma * tu_gauss(r);
	}
}

typedef struct {
	cc_corr pts[MAXV][NB];
	cc_view_data d[MAXV];
	cc_view_result vr[MAXV];
	cc_camera truth[MAXV];
	cc_calib c;
} board_set;

static board_set *make_set(unsigned seed, int nv, int distort, int tilted,
                           double sigma, cc_camera *K)
{
	board_set *b = calloc(1, sizeof *b);
	tu_rng r;

	tu_seed(&r, seed);
	board_camera(&r, distort, K);
	for (int k = 0; k < nv; k++) {
		board_view(&r, K, tilted, sigma, b->pts[k], &b->truth[k]);
		b->d[k].pts = b->pts[k];
		b->d[k].n = NB;
	}
	return b;
}

static cc_calib_opts board_opts(int distort)
{
	cc_calib_opts o = cc_calib_default_opts();

	o.dist = CC_DIST_BROWN;
	o.nrad = distort ? 2 : 0;
	return o;
}

/* Noise-free boards in 3-20 poses: K to 1e-8. */
START_TEST(test_planar_exact)
{
	int nv[] = { 3, 4, 7, 12, 20 }, v = nv[_i % 5], distort = _i >= 5;
	cc_camera K;
	board_set *b = make_set(300 + (unsigned)_i, v, distort, _i % 2, 0, &K);
	cc_calib_opts o = board_opts(distort);
	cc_error err;

	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate_joint(b->d, v, &o, &b->c, b->vr, &err) ==
	              CC_OK, "%s", err.msg);
	ck_assert_double_lt(rel(b->c.cam.in.alpha, K.in.alpha), 1e-8);
	ck_assert_double_lt(rel(b->c.cam.in.beta, K.in.beta), 1e-8);
	ck_assert_double_lt(rel(b->c.cam.in.x0, K.in.x0), 1e-8);
	ck_assert_double_lt(rel(b->c.cam.in.y0, K.in.y0), 1e-8);
	ck_assert_double_lt(fabs(b->c.cam.in.theta_deg - 90), 1e-8);
	if (distort)
		ck_assert_double_lt(rel(b->c.cam.dist.k[0], K.dist.k[0]), 1e-8);
	for (int k = 0; k < v; k++) {
		ck_assert(b->vr[k].planar);
		for (int i = 0; i < 3; i++)
			ck_assert_double_lt(fabs(b->vr[k].cam.t[i] - b->truth[k].t[i]),
			                    1e-6);
	}
	ck_assert_int_eq(b->c.nviews, v);
	free(b);
}
END_TEST

/* Noisy boards: the truth within 3 reported sigma. */
START_TEST(test_planar_noisy)
{
	int v = _i % 2 ? 20 : 3;
	cc_camera K;
	board_set *b = make_set(400 + (unsigned)_i, v, 1, 0, 0.3, &K);
	cc_calib_opts o = board_opts(1);
	const cc_calib *c = &b->c;

	o.fix = CC_FIX_SKEW;
	ck_assert_int_eq(cc_calibrate_joint(b->d, v, &o, &b->c, b->vr, NULL),
	                 CC_OK);
	printf("joint %2d views: fx %.3f +- %.3f (true %.3f)  fy %.3f +- %.3f "
	       "(%.3f)  cx %.3f +- %.3f (%.3f)  cy %.3f +- %.3f (%.3f)  "
	       "rms %.4f px\n", v, c->cam.in.alpha, c->sigma[CC_P_ALPHA],
	       K.in.alpha, c->cam.in.beta, c->sigma[CC_P_BETA], K.in.beta,
	       c->cam.in.x0, c->sigma[CC_P_X0], K.in.x0, c->cam.in.y0,
	       c->sigma[CC_P_Y0], K.in.y0, c->final.rms);
	ck_assert_double_lt(fabs(c->cam.in.alpha - K.in.alpha), 3 * c->sigma[CC_P_ALPHA]);
	ck_assert_double_lt(fabs(c->cam.in.beta - K.in.beta), 3 * c->sigma[CC_P_BETA]);
	ck_assert_double_lt(fabs(c->cam.in.x0 - K.in.x0), 3 * c->sigma[CC_P_X0]);
	ck_assert_double_lt(fabs(c->cam.in.y0 - K.in.y0), 3 * c->sigma[CC_P_Y0]);
	ck_assert_double_lt(fabs(c->cam.dist.k[0] - K.dist.k[0]), 3 * c->sigma[CC_P_D0]);
	ck_assert_double_le(c->final.rms, c->linear.rms);
	free(b);
}
END_TEST

/*
 * Monte Carlo: 5 views, 120 noise draws; the spread of fx and cx matches
 * the mean reported sigma within 20% (a 120-sample standard deviation
 * itself wanders by about 6.5%).
 */
START_TEST(test_planar_monte_carlo)
{
	enum { TRIALS = 120, V = 5 };
	cc_camera K;
	board_set *clean = make_set(77, V, 1, 0, 0, &K), *b = calloc(1, sizeof *b);
	cc_calib_opts o = board_opts(1);
	double s[2] = { 0 }, s2[2] = { 0 }, rep[2] = { 0 };
	tu_rng r;

	o.fix = CC_FIX_SKEW;
	tu_seed(&r, 5);
	for (int t = 0; t < TRIALS; t++) {
		for (int k = 0; k < V; k++) {
			for (int j = 0; j < NB; j++) {
				b->pts[k][j] = clean->pts[k][j];
				b->pts[k][j].x += 0.3 * tu_gauss(&r);
				b->pts[k][j].y += 0.3 * tu_gauss(&r);
			}
			b->d[k].pts = b->pts[k];
			b->d[k].n = NB;
		}
		ck_assert_int_eq(cc_calibrate_joint(b->d, V, &o, &b->c, b->vr, NULL),
		                 CC_OK);
		s[0] += b->c.cam.in.alpha, s2[0] += b->c.cam.in.alpha * b->c.cam.in.alpha;
		s[1] += b->c.cam.in.x0, s2[1] += b->c.cam.in.x0 * b->c.cam.in.x0;
		rep[0] += b->c.sigma[CC_P_ALPHA] / TRIALS;
		rep[1] += b->c.sigma[CC_P_X0] / TRIALS;
	}
	for (int q = 0; q < 2; q++) {
		double sd = sqrt((s2[q] - s[q] * s[q] / TRIALS) / (TRIALS - 1));
		printf("joint monte carlo (%d trials, %d views): %s spread/sigma "
		       "%.3f\n", TRIALS, V, q ? "cx" : "fx", sd / rep[q]);
		ck_assert_double_gt(sd / rep[q], 0.8);
		ck_assert_double_lt(sd / rep[q], 1.2);
	}
	free(clean);
	free(b);
}
END_TEST

/* Degenerate view sets are refused with a reason. */
START_TEST(test_degenerate_views)
{
	cc_camera K;
	board_set *b = make_set(9, 4, 0, 0, 0, &K);
	cc_calib_opts o = board_opts(0);
	cc_error err;

	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate_joint(b->d, 2, &o, &b->c, b->vr, &err),
	                 CC_ERR_TOOFEW);
	ck_assert_ptr_nonnull(strstr(err.msg, "3 or more"));
	/* parallel planes: the same rotation, moved about */
	for (int k = 1; k < 4; k++)
		for (int j = 0; j < NB; j++) {
			double P[3] = { b->pts[k][j].X, b->pts[k][j].Y, 0 }, p[2];
			cc_camera c = b->truth[0];
			c.t[0] += 20 * k, c.t[2] += 50 * k;
			cc_project(&c, P, p);
			b->pts[k][j].x = p[0], b->pts[k][j].y = p[1];
		}
	memset(&err, 0, sizeof err);
	ck_assert_int_ne(cc_calibrate_joint(b->d, 4, &o, &b->c, b->vr, &err),
	                 CC_OK);
	ck_assert(err.msg[0] != '\0');
	free(b);
}
END_TEST

/* A 3D rig seen from 2 views: lower sigma than either view alone. */
START_TEST(test_rig_two_views)
{
	tu_rng r;
	cc_camera cam, cam2;
	cc_corr *p1 = malloc(200 * sizeof *p1), *p2 = malloc(200 * sizeof *p2);
	cc_view_data d[2] = { { p1, 200 }, { p2, 200 } };
	cc_view_result vr[2];
	cc_calib *j = malloc(sizeof *j), *a = malloc(sizeof *a), *b = malloc(sizeof *b);
	cc_calib_opts o = cc_calib_default_opts();

	tu_seed(&r, 12);
	tu_camera(&r, 0, 1, &cam);
	cam2 = cam;
	tu_rotation(&r, cam2.R);
	ck_assert_int_eq(tu_points(&r, &cam, 1, 200, 0.3, p1), 0);
	ck_assert_int_eq(tu_points(&r, &cam2, 1, 200, 0.3, p2), 0);
	ck_assert_int_eq(cc_calibrate(p1, 200, &o, a, NULL), CC_OK);
	ck_assert_int_eq(cc_calibrate(p2, 200, &o, b, NULL), CC_OK);
	ck_assert_int_eq(cc_calibrate_joint(d, 2, &o, j, vr, NULL), CC_OK);
	ck_assert(!vr[0].planar && !vr[1].planar);
	for (int q = 0; q < 5; q++) {
		ck_assert_double_lt(j->sigma[q], a->sigma[q]);
		ck_assert_double_lt(j->sigma[q], b->sigma[q]);
	}
	free(p1), free(p2), free(j), free(a), free(b);
}
END_TEST

/*
 * Three 3D rigs of one camera, the second's pixels saved with y up: the
 * views are not of one pixel frame, and the joint calibration refuses
 * them (the DLTs' handedness differ; a fisheye's fit is not credible).
 * It used to return fx 1387 for 600 at 13 px with exit 0.
 */
START_TEST(test_rig_mirrored_view)
{
	cc_corr pts[3][150];
	cc_view_data d[3];
	cc_view_result vr[3];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_camera K;
	cc_error err;
	tu_rng r;

	tu_seed(&r, 40 + (unsigned)_i);
	if (_i == 0) {
		tu_camera(&r, 0, 1, &K);
	} else {
		tu_fisheye_camera(&r, &K);
		cc_calib_opts_dist(&o, CC_DIST_FISHEYE);
	}
	for (int k = 0; k < 3; k++) {
		if (k > 0)
			tu_rotation(&r, K.R);
		if (_i == 0)
			ck_assert_int_eq(tu_points(&r, &K, 1, 150, 0.2, pts[k]), 0);
		else
			ck_assert_int_eq(tu_fisheye_points(&r, &K, 160, 150, 0.2,
			                                   pts[k]), 0);
		for (int i = 0; k == 1 && i < 150; i++)
			pts[k][i].y = 2 * K.in.y0 - pts[k][i].y;
		d[k].pts = pts[k], d[k].n = 150;
	}
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate_joint(d, 3, &o, c, vr, &err),
	                 CC_ERR_DEGENERATE);
	ck_assert_ptr_nonnull(strstr(err.msg, _i == 0 ? "mirrored against"
	                                              : "pixels' spread"));
	free(c);
}
END_TEST

/*
 * Three 9 x 6 boards (30 mm) 0.6 m away, each turned 0.02 or _i = 1: 0.1
 * rad off the fronto-parallel pose about a different axis, brown lens,
 * 0.2 px.  Nearly parallel boards leave the focal length to
 * foreshortening: the refinement stopped in a local minimum (fx 4277
 * for 600, the cost above the truth's), and nothing was said.  Now the
 * profile test finds the lower minimum (design §4.7): the cost is at most
 * that of the true cameras; and the set is warned about as nearly
 * parallel (design §7.5).  At 0.1 rad it is not.
 */
START_TEST(test_parallel_boards)
{
	enum { N9 = 54 };
	const double a = _i ? 0.1 : 0.02;
	const double w[3][3] = { { a, 0, 0 }, { 0, a, 0.5 }, { -a, 0.6 * a, 1 } };
	const double tt[3][3] = { { 0, 0, 0.6 }, { 0.02, 0, 0.6 },
	                          { 0, 0.02, 0.6 } };
	cc_corr p[3][N9];
	cc_view_data d[3];
	cc_view_result vr[3];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_camera K, pose;
	cc_error err;
	double sse = 0;
	tu_rng r;

	memset(&K, 0, sizeof K);
	K.in.alpha = K.in.beta = 600, K.in.theta_deg = 90;
	K.in.x0 = 320, K.in.y0 = 240;
	K.dist.model = CC_DIST_BROWN, K.dist.nrad = 2;
	K.dist.k[0] = -0.2, K.dist.k[1] = 0.08;
	tu_seed(&r, 352);
	for (int v = 0; v < 3; v++) {
		pose = K;
		cc_rodrigues(w[v], pose.R);
		for (int i = 0; i < 3; i++) /* the board's centre at tt */
			pose.t[i] = tt[v][i] - (pose.R[i][0] * 0.12 +
			                        pose.R[i][1] * 0.075);
		for (int j = 0; j < N9; j++) {
			double P[3] = { 0.03 * (j % 9), 0.03 * (j / 9), 0 }, x[2], e[2];
			ck_assert_int_eq(cc_project(&pose, P, x), CC_OK);
			p[v][j].X = P[0], p[v][j].Y = P[1], p[v][j].Z = 0;
			p[v][j].x = x[0] + 0.2 * tu_gauss(&r);
			p[v][j].y = x[1] + 0.2 * tu_gauss(&r);
			ck_assert_int_eq(cc_residual(&pose, &p[v][j], e), CC_OK);
			sse += e[0] * e[0] + e[1] * e[1];
		}
		d[v].pts = p[v], d[v].n = N9;
	}
	cc_calib_opts_dist(&o, CC_DIST_BROWN);
	o.fix = CC_FIX_SKEW;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate_joint(d, 3, &o, c, vr, &err) == CC_OK, "%s",
	              err.msg);
	ck_assert_msg(c->final.rms <= sqrt(sse / (3 * N9)), "rms %.6f above "
	              "the truth's %.6f (fx %.1f)", c->final.rms,
	              sqrt(sse / (3 * N9)), c->cam.in.alpha);
	if (_i == 0)
		ck_assert_msg(strstr(err.warn, "nearly parallel") != NULL, "'%s'",
		              err.warn);
	else
		ck_assert_msg(err.warn[0] == '\0', "'%s'", err.warn);
	free(c);
}
END_TEST

/*
 * A view given twice (the same file listed again) counts twice, as a
 * point repeated within a view does: sigma shrinks by sqrt 2 (0.8165 to
 * 0.5735 in the report), now with a warning naming both views.
 */
START_TEST(test_repeated_view_warned)
{
	tu_rng r;
	cc_camera cam, cam2;
	cc_corr *p1 = malloc(100 * sizeof *p1), *p2 = malloc(100 * sizeof *p2);
	cc_view_data d[3] = { { p1, 100 }, { p2, 100 }, { p1, 100 } };
	cc_view_result vr[3];
	cc_calib *j = malloc(sizeof *j);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	tu_seed(&r, 13);
	tu_camera(&r, 0, 1, &cam);
	cam2 = cam;
	tu_rotation(&r, cam2.R);
	ck_assert_int_eq(tu_points(&r, &cam, 1, 100, 0.3, p1), 0);
	ck_assert_int_eq(tu_points(&r, &cam2, 1, 100, 0.3, p2), 0);
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate_joint(d, 2, &o, j, vr, &err), CC_OK);
	ck_assert_ptr_null(strstr(err.warn, "repeats an earlier view"));
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate_joint(d, 3, &o, j, vr, &err), CC_OK);
	ck_assert_msg(strstr(err.warn, "(view 3 = view 1)") != NULL, "'%s'",
	              err.warn);
	free(p1), free(p2), free(j);
}
END_TEST

/* Mixed: a rig view and two board views. */
START_TEST(test_mixed)
{
	tu_rng r;
	cc_camera K;
	board_set *b = make_set(21, 3, 0, 0, 0, &K);
	cc_calib_opts o = board_opts(0);
	cc_corr *rig = malloc(100 * sizeof *rig);

	tu_seed(&r, 22);
	{
		cc_camera c = b->truth[0];
		double O[3] = { 135, 90, 0 };
		(void)O;
		ck_assert_int_eq(tu_points(&r, &c, 100, 100, 0, rig), 0);
	}
	b->d[0].pts = rig;
	b->d[0].n = 100;
	ck_assert_int_eq(cc_calibrate_joint(b->d, 3, &o, &b->c, b->vr, NULL),
	                 CC_OK);
	ck_assert(!b->vr[0].planar && b->vr[1].planar);
	ck_assert_double_lt(rel(b->c.cam.in.alpha, K.in.alpha), 1e-8);
	free(rig);
	free(b);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Fisheye views                                                       */

/*
 * Three 3D rigs around a fisheye of 120, 160 and 190 degrees, one pose
 * each, calibrated jointly: exact data give K and k1..k4 to 1e-8, 0.2 px
 * of noise keeps the truth within 3 sigma.
 */
START_TEST(test_fisheye_views)
{
	static const double fov[] = { 120, 160, 190 };
	double sigma = _i < 3 ? 0 : 0.2;
	cc_corr pts[3][200];
	cc_view_data d[3];
	cc_view_result vr[3];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_camera K;
	cc_error err;
	tu_rng r;

	tu_seed(&r, 500 + (unsigned)_i);
	tu_fisheye_camera(&r, &K);
	for (int k = 0; k < 3; k++) {
		if (k > 0) { /* another pose of the same camera */
			tu_rotation(&r, K.R);
			for (int i = 0; i < 3; i++)
				K.t[i] = tu_uniform(&r, -0.5, 0.5);
		}
		ck_assert_int_eq(tu_fisheye_points(&r, &K, fov[_i % 3], 200, sigma,
		                                   pts[k]), 0);
		d[k].pts = pts[k], d[k].n = 200;
	}
	cc_calib_opts_dist(&o, CC_DIST_FISHEYE);
	o.fix = CC_FIX_SKEW;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate_joint(d, 3, &o, c, vr, &err) == CC_OK, "%s",
	              err.msg);
	if (sigma == 0) {
		ck_assert_double_lt(rel(c->cam.in.alpha, K.in.alpha), 1e-8);
		ck_assert_double_lt(rel(c->cam.in.beta, K.in.beta), 1e-8);
		ck_assert_double_lt(rel(c->cam.in.x0, K.in.x0), 1e-8);
		ck_assert_double_lt(rel(c->cam.in.y0, K.in.y0), 1e-8);
		for (int j = 0; j < 4; j++)
			ck_assert_double_lt(fabs(c->cam.dist.k[j] - K.dist.k[j]), 1e-8);
	} else {
		const double *sg = c->sigma;
		ck_assert_double_lt(fabs(c->cam.in.alpha - K.in.alpha),
		                    3 * sg[CC_P_ALPHA]);
		ck_assert_double_lt(fabs(c->cam.in.x0 - K.in.x0), 3 * sg[CC_P_X0]);
		ck_assert_double_lt(fabs(c->cam.in.y0 - K.in.y0), 3 * sg[CC_P_Y0]);
		for (int j = 0; j < 4; j++)
			ck_assert_double_lt(fabs(c->cam.dist.k[j] - K.dist.k[j]),
			                    3 * sg[CC_P_D0 + j]);
	}
	for (int k = 0; k < 3; k++)
		ck_assert(!vr[k].planar);
	free(c);
}
END_TEST

#define DEG (3.14159265358979323846 / 180)

static void cross3(const double a[3], const double b[3], double c[3])
{
	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
}

/*
 * A 10 x 7 board (30 mm) seen by a fisheye: its centre 250-450 mm away in
 * a direction up to fov/2 - 12 degrees off the axis, facing the camera
 * with a tilt of 10-45 degrees, every corner inside fov/2 (for fov > 180
 * some lie behind the camera plane).
 */
static void fisheye_board(tu_rng *r, const cc_camera *K, double fov,
                          double sigma, cc_corr *pts, cc_camera *pose)
{
	for (;;) {
		double th = tu_uniform(r, 0, fov / 2 - 12) * DEG;
		double ph = tu_uniform(r, 0, 2 * 3.14159265358979323846);
		double d[3] = { sin(th) * cos(ph), sin(th) * sin(ph), cos(th) };
		double e1[3], e2[3], e3[3] = { -d[0], -d[1], -d[2] }, a[3], n;
		double dist = tu_uniform(r, 250, 450), Rt[3][3], w[3], Rf[3][3];
		int ok = 1;
		a[0] = fabs(e3[0]) < 0.9 ? 1 : 0, a[1] = 1 - a[0], a[2] = 0;
		cross3(a, e3, e1); /* a frame with e3 towards the camera */
		n = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
		for (int i = 0; i < 3; i++)
			e1[i] /= n;
		cross3(e3, e1, e2);
		for (int i = 0; i < 3; i++)
			Rf[i][0] = e1[i], Rf[i][1] = e2[i], Rf[i][2] = e3[i];
		ph = tu_uniform(r, 0, 2 * 3.14159265358979323846);
		th = tu_uniform(r, 10, 45) * DEG; /* the tilt, in the board */
		w[0] = th * cos(ph), w[1] = th * sin(ph), w[2] = 0;
		cc_rodrigues(w, Rt);
		*pose = *K;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				pose->R[i][j] = Rf[i][0] * Rt[0][j] + Rf[i][1] * Rt[1][j] +
				                Rf[i][2] * Rt[2][j];
		for (int i = 0; i < 3; i++)
			pose->t[i] = dist * d[i] - (pose->R[i][0] * 135 +
			                            pose->R[i][1] * 90);
		for (int j = 0; j < NB && ok; j++) {
			double P[3] = { 30.0 * (j % GX), 30.0 * (j / GX), 0 }, X[3], p[2];
			for (int i = 0; i < 3; i++)
				X[i] = pose->R[i][0] * P[0] + pose->R[i][1] * P[1] +
				       pose->t[i];
			ok = atan2(hypot(X[0], X[1]), X[2]) <= fov / 2 * DEG &&
			     cc_project(pose, P, p) == CC_OK;
			pts[j].X = P[0], pts[j].Y = P[1], pts[j].Z = 0;
			pts[j].x = p[0] + sigma * tu_gauss(r);
			pts[j].y = p[1] + sigma * tu_gauss(r);
		}
		if (ok)
			return;
	}
}

/*
 * 12 boards around a fisheye of 120, 160 and 190 degrees: Zhang's closed
 * form would not start them (a fisheye bends the board's lines); the
 * radial alignment does.  Exact data: K and k1..k4 to 1e-8; 0.2 px of
 * noise: the truth within 3 sigma.
 */
START_TEST(test_fisheye_boards)
{
	static const double fov[] = { 120, 160, 190 };
	int nv = 12;
	double sigma = _i < 3 ? 0 : 0.2;
	board_set *b = calloc(1, sizeof *b);
	cc_calib_opts o = cc_calib_default_opts();
	const double *sg = b->c.sigma;
	cc_camera K;
	cc_error err;
	tu_rng r;

	tu_seed(&r, 500 + (unsigned)_i);
	tu_fisheye_camera(&r, &K);
	for (int k = 0; k < nv; k++) {
		fisheye_board(&r, &K, fov[_i % 3], sigma, b->pts[k], &b->truth[k]);
		b->d[k].pts = b->pts[k];
		b->d[k].n = NB;
	}
	cc_calib_opts_dist(&o, CC_DIST_FISHEYE);
	o.fix = CC_FIX_SKEW;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate_joint(b->d, nv, &o, &b->c, b->vr, &err) ==
	              CC_OK, "%s", err.msg);
	for (int k = 0; k < nv; k++)
		ck_assert(b->vr[k].planar);
	if (sigma == 0) {
		ck_assert_double_lt(b->c.final.rms, 1e-8);
		ck_assert_double_lt(rel(b->c.cam.in.alpha, K.in.alpha), 1e-8);
		ck_assert_double_lt(rel(b->c.cam.in.beta, K.in.beta), 1e-8);
		ck_assert_double_lt(rel(b->c.cam.in.x0, K.in.x0), 1e-8);
		ck_assert_double_lt(rel(b->c.cam.in.y0, K.in.y0), 1e-8);
		for (int j = 0; j < 4; j++)
			ck_assert_double_lt(fabs(b->c.cam.dist.k[j] - K.dist.k[j]), 1e-8);
	} else {
		ck_assert_double_lt(fabs(b->c.cam.in.alpha - K.in.alpha),
		                    3 * sg[CC_P_ALPHA]);
		ck_assert_double_lt(fabs(b->c.cam.in.beta - K.in.beta),
		                    3 * sg[CC_P_BETA]);
		ck_assert_double_lt(fabs(b->c.cam.in.x0 - K.in.x0), 3 * sg[CC_P_X0]);
		ck_assert_double_lt(fabs(b->c.cam.in.y0 - K.in.y0), 3 * sg[CC_P_Y0]);
		for (int j = 0; j < 4; j++)
			ck_assert_double_lt(fabs(b->c.cam.dist.k[j] - K.dist.k[j]),
			                    3 * sg[CC_P_D0 + j]);
	}
	free(b);
}
END_TEST

/* A rational camera from noise-free boards: K to 1e-8. */
START_TEST(test_rational_boards)
{
	cc_camera K;
	board_set *b = make_set(600 + (unsigned)_i, 12, 1, 0, 0, &K);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	/* a rational lens with the thin-prism terms */
	K.dist.model = CC_DIST_RATIONAL, K.dist.flags = CC_DIST_THIN_PRISM;
	K.dist.k[5] = 0.1, K.dist.k[6] = -0.02, K.dist.k[8] = 0.002;
	K.dist.k[10] = -0.001;
	for (int k = 0; k < 12; k++) {
		for (int j = 0; j < NB; j++) {
			double P[3] = { b->pts[k][j].X, b->pts[k][j].Y, b->pts[k][j].Z };
			double p[2];
			b->truth[k].dist = K.dist;
			ck_assert_int_eq(cc_project(&b->truth[k], P, p), CC_OK);
			b->pts[k][j].x = p[0], b->pts[k][j].y = p[1];
		}
	}
	cc_calib_opts_dist(&o, CC_DIST_RATIONAL);
	o.dist_flags = CC_DIST_THIN_PRISM;
	o.fix = CC_FIX_SKEW;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate_joint(b->d, 12, &o, &b->c, b->vr, &err) ==
	              CC_OK, "%s", err.msg);
	ck_assert_double_lt(b->c.final.rms, 1e-8);
	ck_assert_double_lt(rel(b->c.cam.in.alpha, K.in.alpha), 1e-8);
	ck_assert_double_lt(rel(b->c.cam.in.x0, K.in.x0), 1e-8);
	free(b);
}
END_TEST

/*
 * A view with exact repeats is warned about by its number (item 19 of
 * the "trust" issue): ten points of view 3 given again, one with -0 for
 * 0; the other views, and the same board in every view, are not.
 */
START_TEST(test_repeats_warned)
{
	cc_camera K;
	board_set *b = make_set(19, 4, 0, 0, 0.1, &K);
	cc_calib_opts o = board_opts(0);
	cc_error err;

	memcpy(b->pts[2] + 20, b->pts[2], 10 * sizeof b->pts[2][0]);
	b->pts[2][20].X = -0.0; /* point 1 has X = 0 */
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate_joint(b->d, 4, &o, &b->c, b->vr, &err) ==
	              CC_OK, "%s", err.msg);
	ck_assert_msg(strstr(err.warn, "view 3: 10 of 70 points repeat an "
	                     "earlier one exactly (the first: point 21 = "
	                     "point 1)") != NULL, "%s", err.warn);
	ck_assert_msg(strstr(err.warn, "view 1") == NULL &&
	              strstr(err.warn, "view 2") == NULL &&
	              strstr(err.warn, "view 4") == NULL, "%s", err.warn);
	free(b);
}
END_TEST

static Suite *joint_suite(void)
{
	Suite *s = suite_create("joint");
	TCase *t = tcase_create("joint");

	tcase_add_loop_test(t, test_planar_exact, 0, 10);
	tcase_add_loop_test(t, test_planar_noisy, 0, 4);
	tcase_add_test(t, test_planar_monte_carlo);
	tcase_add_test(t, test_degenerate_views);
	tcase_add_test(t, test_rig_two_views);
	tcase_add_loop_test(t, test_rig_mirrored_view, 0, 2);
	tcase_add_loop_test(t, test_parallel_boards, 0, 2);
	tcase_add_test(t, test_repeated_view_warned);
	tcase_add_test(t, test_mixed);
	tcase_add_test(t, test_repeats_warned);
	tcase_add_loop_test(t, test_fisheye_views, 0, 6);
	tcase_add_loop_test(t, test_fisheye_boards, 0, 6);
	tcase_add_loop_test(t, test_rational_boards, 0, 2);
	tcase_set_timeout(t, 60);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(joint_suite)

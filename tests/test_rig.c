/*
 * test_rig.c - several cameras on one rig (design §4.15): the chained
 * Jacobian against central differences, exact recovery from noise-free
 * views, the 1 sigma of the intrinsics and of the transform against a
 * Monte Carlo spread, instants seen by only some cameras, refusals.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rig.h"
#include "testutil.h"
#include "suite_main.h"

enum { COLS = 9, ROWS = 6, NB = COLS * ROWS, MAXI = 24, MAXC = 3 };

typedef struct {
	int ncams, ninst;
	cc_camera cam[MAXC];      /* intrinsics; R, t from the reference */
	double R[MAXI][3][3], t[MAXI][3]; /* the board in the reference */
	cc_corr pts[MAXC][MAXI][NB];
	cc_view_data views[MAXC][MAXI];
	cc_rig_input in[MAXC];
} scene;

static double dot(const double *a, const double *b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* row a of A times column b of B */
static double rowcol(const double *a, double B[3][3], int b)
{
	return a[0] * B[0][b] + a[1] * B[1][b] + a[2] * B[2][b];
}

static void rot(double ax, double ay, double az, double R[3][3])
{
	double w[3] = { ax, ay, az };

	cc_rodrigues(w, R);
}

static void lens(cc_camera *c, double f, double k1, double k2)
{
	memset(c, 0, sizeof *c);
	c->in.alpha = f, c->in.beta = f * 1.002, c->in.theta_deg = 90;
	c->in.x0 = 322, c->in.y0 = 243;
	c->dist.model = CC_DIST_BROWN;
	c->dist.nrad = 2;
	c->dist.k[0] = k1, c->dist.k[1] = k2;
	c->width = 640, c->height = 480;
}

/* A board of 30 mm squares seen at ninst instants by the cameras. */
static void make_scene(scene *s, int ncams, int ninst, double sigma,
                       uint64_t seed, unsigned skip)
{
	tu_rng r;

	tu_seed(&r, 7);
	memset(s, 0, sizeof *s);
	s->ncams = ncams, s->ninst = ninst;
	lens(&s->cam[0], 600, -0.21, 0.06);
	rot(0, 0, 0, s->cam[0].R);
	lens(&s->cam[1], 640, -0.18, 0.04);
	s->cam[1].in.x0 = 318;
	rot(0.01, -0.06, 0.005, s->cam[1].R);
	s->cam[1].t[0] = -120, s->cam[1].t[1] = 1.5, s->cam[1].t[2] = 2;
	lens(&s->cam[2], 580, -0.25, 0.08);
	rot(0.07, 0.02, -0.01, s->cam[2].R);
	s->cam[2].t[0] = -60, s->cam[2].t[1] = -90, s->cam[2].t[2] = 4;
	for (int i = 0; i < ninst; i++) {
		double R[3][3], c[3] = { 120, 75, 0 };
		rot(tu_uniform(&r, -0.5, 0.5), tu_uniform(&r, -0.5, 0.5),
		    tu_uniform(&r, -0.3, 0.3), R);
		memcpy(s->R[i], R, sizeof R);
		/* the board's centre at (dx, dy, z) in the reference */
		s->t[i][0] = tu_uniform(&r, -60, 0);
		s->t[i][1] = tu_uniform(&r, -30, 60);
		s->t[i][2] = tu_uniform(&r, 420, 600);
		for (int k = 0; k < 3; k++)
			s->t[i][k] -= dot(R[k], c);
	}
	tu_seed(&r, seed);
	for (int c = 0; c < ncams; c++) {
		s->in[c].name = c == 0 ? "left" : c == 1 ? "right" : "top";
		s->in[c].views = s->views[c];
		s->in[c].opts = cc_calib_default_opts();
		cc_calib_opts_dist(&s->in[c].opts, CC_DIST_BROWN);
		s->in[c].opts.fix |= CC_FIX_SKEW;
		s->in[c].width = 640, s->in[c].height = 480;
		for (int i = 0; i < ninst; i++) {
			cc_camera v = s->cam[c];
			if (c > 0 && (skip >> i & 1) && i % ncams == c - 1)
				continue; /* this camera missed the instant */
			for (int a = 0; a < 3; a++) {
				for (int b = 0; b < 3; b++)
					v.R[a][b] = rowcol(s->cam[c].R[a], s->R[i], b);
				v.t[a] = dot(s->cam[c].R[a], s->t[i]) +
				         s->cam[c].t[a];
			}
			for (int k = 0; k < NB; k++) {
				double P[3] = { 30.0 * (k % COLS), 30.0 * (k / COLS), 0 }, p[2];
				cc_corr *q = &s->pts[c][i][k];
				ck_assert_int_eq(cc_project(&v, P, p), CC_OK);
				q->X = P[0], q->Y = P[1], q->Z = P[2];
				q->x = p[0] + sigma * tu_gauss(&r);
				q->y = p[1] + sigma * tu_gauss(&r);
			}
			s->views[c][i].pts = s->pts[c][i];
			s->views[c][i].n = NB;
		}
	}
}

static double rel(double a, double b)
{
	return fabs(a - b) / fmax(fabs(b), 1e-12);
}

/* The chained Jacobian (design §4.15) against central differences. */
START_TEST(test_gradient)
{
	static scene s;
	double e;

	make_scene(&s, 3, 8, 0.2, 1, 0);
	e = cci_rig_gradient_error(s.in, 3, 8, 1e-3);
	ck_assert_msg(e >= 0 && e < 1e-6, "gradient error %g", e);
	/* another model on the third camera: fp with three terms */
	cc_calib_opts_dist(&s.in[2].opts, CC_DIST_FP);
	s.in[2].opts.nrad = 3;
	e = cci_rig_gradient_error(s.in, 3, 8, 1e-3);
	ck_assert_msg(e >= 0 && e < 1e-6, "gradient error (fp) %g", e);
	/* two cameras, skew free */
	s.in[0].opts.fix = s.in[1].opts.fix = 0;
	e = cci_rig_gradient_error(s.in, 2, 8, 1e-3);
	ck_assert_msg(e >= 0 && e < 1e-6, "gradient error (2 cameras) %g", e);
}
END_TEST

/* Noise-free views: the rig comes back exactly. */
START_TEST(test_exact)
{
	static scene s;
	static cc_rig r;
	double board[8][3][4];
	cc_error err = { 0 };

	make_scene(&s, 3, 8, 0, 1, 0);
	ck_assert_msg(cc_calibrate_rig(s.in, 3, 8, &r, board, &err) == CC_OK,
	              "%s", err.msg);
	ck_assert_int_eq(r.ncams, 3);
	ck_assert(r.final.rms < 1e-6);
	for (int c = 0; c < 3; c++) {
		const cc_camera *a = &r.cams[c].cam, *b = &s.cam[c];
		ck_assert_str_eq(r.cams[c].name, s.in[c].name);
		ck_assert(rel(a->in.alpha, b->in.alpha) < 1e-8);
		ck_assert(rel(a->in.beta, b->in.beta) < 1e-8);
		ck_assert(fabs(a->in.x0 - b->in.x0) < 1e-5);
		ck_assert(fabs(a->in.y0 - b->in.y0) < 1e-5);
		ck_assert(fabs(a->dist.k[0] - b->dist.k[0]) < 1e-7);
		for (int i = 0; i < 3; i++) {
			ck_assert(fabs(a->t[i] - b->t[i]) < 1e-5);
			for (int j = 0; j < 3; j++)
				ck_assert(fabs(a->R[i][j] - b->R[i][j]) < 1e-9);
		}
		ck_assert_int_eq(r.cams[c].nviews, 8);
		ck_assert(r.cams[c].fit.n == 8 * NB);
	}
	ck_assert(rel(r.cams[1].baseline, sqrt(dot(s.cam[1].t, s.cam[1].t))) <
	          1e-9);
	ck_assert(r.cams[0].sigma_baseline < 0 && r.cams[0].sigma_pose[0] < 0);
	for (int i = 0; i < 8; i++)
		for (int k = 0; k < 3; k++)
			ck_assert(fabs(board[i][k][3] - s.t[i][k]) < 1e-5);
}
END_TEST

/* Instants seen by only some cameras. */
START_TEST(test_partial)
{
	static scene s;
	static cc_rig r;
	cc_error err = { 0 };

	make_scene(&s, 3, 12, 0.1, 3, 0xfff);
	ck_assert(s.views[1][0].n == 0 && s.views[2][1].n == 0);
	ck_assert_msg(cc_calibrate_rig(s.in, 3, 12, &r, NULL, &err) == CC_OK,
	              "%s", err.msg);
	ck_assert_int_eq(r.cams[0].nviews, 12);
	ck_assert_int_eq(r.cams[1].nviews, 8);
	ck_assert_int_eq(r.cams[2].nviews, 8);
	ck_assert(fabs(r.cams[1].cam.t[0] - s.cam[1].t[0]) <
	          5 * r.cams[1].sigma_pose[3] + 1e-9);
	ck_assert(r.final.rms < 0.2);
}
END_TEST

/*
 * The 1 sigma of an intrinsic, of the baseline and of the transform's
 * rotation against the spread of 200 redraws of the noise.
 */
START_TEST(test_monte_carlo)
{
	enum { N = 200 };
	static scene s;
	static cc_rig r;
	double sum[5] = { 0 }, sq[5] = { 0 }, sig[5];
	cc_error err = { 0 };

	make_scene(&s, 2, 10, 0.3, 11, 0);
	ck_assert(cc_calibrate_rig(s.in, 2, 10, &r, NULL, &err) == CC_OK);
	ck_assert_msg(r.lm.cov_ok, "%s", err.warn);
	sig[0] = r.cams[1].sigma[CC_P_ALPHA];
	sig[1] = r.cams[0].sigma[CC_P_X0];
	sig[2] = r.cams[1].sigma_baseline;
	sig[3] = r.cams[1].sigma_pose[1];
	sig[4] = r.cams[1].sigma_pose[5];
	for (int k = 0; k < N; k++) {
		double v[5], w[3], Rd[3][3];
		make_scene(&s, 2, 10, 0.3, 100 + (uint64_t)k, 0);
		ck_assert_msg(cc_calibrate_rig(s.in, 2, 10, &r, NULL, &err) ==
		              CC_OK, "%s", err.msg);
		/* the rotation's error on the left: R = exp([r]x) R_true */
		for (int a = 0; a < 3; a++)
			for (int b = 0; b < 3; b++)
				Rd[a][b] = dot(r.cams[1].cam.R[a], s.cam[1].R[b]);
		cc_rotation_log(&Rd[0][0], w);
		v[0] = r.cams[1].cam.in.alpha;
		v[1] = r.cams[0].cam.in.x0;
		v[2] = r.cams[1].baseline;
		v[3] = w[1];
		v[4] = r.cams[1].cam.t[2];
		for (int j = 0; j < 5; j++)
			sum[j] += v[j], sq[j] += v[j] * v[j];
	}
	for (int j = 0; j < 5; j++) {
		double m = sum[j] / N, sd = sqrt((sq[j] - N * m * m) / (N - 1));
		ck_assert_msg(sd / sig[j] > 0.85 && sd / sig[j] < 1.15,
		              "parameter %d: spread %g, sigma %g (ratio %.3f)", j,
		              sd, sig[j], sd / sig[j]);
	}
}
END_TEST

/*
 * A translation of the target's coordinates (a site frame, mm from a far
 * origin) changes the instants' poses only: each turns about its own
 * view's centroid (design §4.15).
 */
START_TEST(test_offset)
{
	static scene s;
	static cc_rig a, b;
	cc_error err = { 0 };

	make_scene(&s, 2, 8, 0.2, 21, 0);
	ck_assert(cc_calibrate_rig(s.in, 2, 8, &a, NULL, &err) == CC_OK);
	for (int c = 0; c < 2; c++)
		for (int i = 0; i < 8; i++)
			for (int k = 0; k < NB; k++)
				s.pts[c][i][k].X += 1e7, s.pts[c][i][k].Y -= 3e6;
	ck_assert_msg(cc_calibrate_rig(s.in, 2, 8, &b, NULL, &err) == CC_OK,
	              "%s", err.msg);
	ck_assert(b.lm.iterations <= a.lm.iterations + 3);
	ck_assert(rel(b.cams[1].baseline, a.cams[1].baseline) < 1e-7);
	ck_assert(rel(b.cams[1].cam.in.alpha, a.cams[1].cam.in.alpha) < 1e-7);
	ck_assert(rel(b.cams[1].sigma_baseline, a.cams[1].sigma_baseline) < 1e-4);
}
END_TEST

START_TEST(test_refusals)
{
	static scene s;
	static cc_rig r;
	cc_error err = { 0 };

	make_scene(&s, 2, 6, 0.1, 5, 0);
	ck_assert_int_eq(cc_calibrate_rig(s.in, 1, 6, &r, NULL, &err),
	                 CC_ERR_INVAL);
	s.in[1].name = "left";
	ck_assert_int_eq(cc_calibrate_rig(s.in, 2, 6, &r, NULL, &err),
	                 CC_ERR_INVAL);
	ck_assert(strstr(err.msg, "two cameras are called left") != NULL);
	s.in[1].name = "right";
	s.in[1].opts.reject = 3;
	ck_assert_int_eq(cc_calibrate_rig(s.in, 2, 6, &r, NULL, &err),
	                 CC_ERR_INVAL);
	s.in[1].opts.reject = 0;
	/* the right camera sees only the instants the left one missed */
	for (int i = 0; i < 3; i++)
		s.views[0][i].n = 0;
	for (int i = 3; i < 6; i++)
		s.views[1][i].n = 0;
	ck_assert_int_eq(cc_calibrate_rig(s.in, 2, 6, &r, NULL, &err),
	                 CC_ERR_DEGENERATE);
	ck_assert_msg(strstr(err.msg, "camera right saw the target at no "
	                     "instant the reference camera left saw") != NULL,
	              "%s", err.msg);
	/* a camera's own calibration fails: named */
	for (int i = 0; i < 6; i++)
		s.views[1][i].n = i == 0 ? NB : 0;
	for (int i = 0; i < 6; i++)
		s.views[0][i].n = NB;
	ck_assert(cc_calibrate_rig(s.in, 2, 6, &r, NULL, &err) != CC_OK);
	ck_assert_msg(strncmp(err.msg, "camera right: ", 14) == 0, "%s",
	              err.msg);
}
END_TEST

static Suite *rig_suite(void)
{
	Suite *s = suite_create("rig");
	TCase *t = tcase_create("rig");

	tcase_add_test(t, test_gradient);
	tcase_add_test(t, test_exact);
	tcase_add_test(t, test_partial);
	tcase_add_test(t, test_monte_carlo);
	tcase_add_test(t, test_offset);
	tcase_add_test(t, test_refusals);
	tcase_set_timeout(t, 300);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(rig_suite)

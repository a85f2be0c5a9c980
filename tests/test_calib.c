/*
 * test_calib.c - calibration end to end: linear then LM, with distortion,
 * fixed parameters, uncertainty against Monte Carlo, failure reporting.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "suite_main.h"

static double rel(double a, double b)
{
	return fabs(a - b) / fmax(fabs(b), 1e-300);
}

/* A synthetic rig of n points seen by cam (distortion set by caller). */
static cc_corr *rig(tu_rng *r, const cc_camera *cam, size_t n, double sigma)
{
	cc_corr *p = malloc(n * sizeof *p);

	ck_assert_int_eq(tu_points(r, cam, 1, n, sigma, p), 0);
	return p;
}

static void fp_camera(tu_rng *r, unsigned flags, cc_camera *cam)
{
	tu_camera(r, flags, 1, cam);
	cam->dist.model = CC_DIST_FP;
	cam->dist.nrad = 2;
	cam->dist.k[0] = 0.12;
	cam->dist.k[1] = -0.03;
}

static void brown_camera(tu_rng *r, cc_camera *cam)
{
	tu_camera(r, 0, 1, cam);
	cam->dist.model = CC_DIST_BROWN;
	cam->dist.nrad = 3;
	cam->dist.tangential = 1;
	cam->dist.k[0] = -0.2, cam->dist.k[1] = 0.08, cam->dist.k[4] = -0.01;
	cam->dist.k[2] = 0.001, cam->dist.k[3] = -0.0015;
}

static void assert_intrinsics(const cc_camera *a, const cc_camera *b,
                              double tol)
{
	ck_assert_msg(rel(a->in.alpha, b->in.alpha) < tol, "alpha %.17g %.17g",
	              a->in.alpha, b->in.alpha);
	ck_assert_msg(rel(a->in.beta, b->in.beta) < tol, "beta");
	ck_assert_msg(rel(a->in.theta_deg, b->in.theta_deg) < tol, "theta");
	ck_assert_msg(rel(a->in.x0, b->in.x0) < tol, "x0");
	ck_assert_msg(rel(a->in.y0, b->in.y0) < tol, "y0");
}

/* Noise-free with distortion: the LM reaches the truth (1e-7 relative). */
START_TEST(test_exact_fp)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	tu_seed(&r, 600 + (unsigned)_i);
	fp_camera(&r, _i % 2 ? TU_SKEW : 0, &cam);
	p = rig(&r, &cam, 300, 0);
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 300, &o, c, &err) == CC_OK, "%s", err.msg);
	ck_assert(c->lm.converged);
	assert_intrinsics(&c->cam, &cam, 1e-7);
	ck_assert_double_lt(rel(c->cam.dist.k[0], cam.dist.k[0]), 1e-7);
	ck_assert_double_lt(rel(c->cam.dist.k[1], cam.dist.k[1]), 1e-7);
	ck_assert_double_lt(c->final.rms, 1e-6);
	free(p);
	free(c);
}
END_TEST

START_TEST(test_exact_brown)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();

	tu_seed(&r, 700 + (unsigned)_i);
	brown_camera(&r, &cam);
	p = rig(&r, &cam, 400, 0);
	o.dist = CC_DIST_BROWN;
	o.nrad = 3;
	o.tangential = 1;
	ck_assert_int_eq(cc_calibrate(p, 400, &o, c, NULL), CC_OK);
	assert_intrinsics(&c->cam, &cam, 1e-7);
	for (int j = 0; j < 5; j++)
		ck_assert_msg(rel(c->cam.dist.k[j], cam.dist.k[j]) < 1e-6,
		              "k[%d] %.17g vs %.17g", j, c->cam.dist.k[j],
		              cam.dist.k[j]);
	free(p);
	free(c);
}
END_TEST

/* Linear only, noise-free, many cameras: K, R, t to 1e-8. */
START_TEST(test_exact_linear)
{
	unsigned flags = (_i % 2 ? TU_SKEW : 0) | (_i % 5 == 0 ? TU_MIRROR : 0);
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();

	tu_seed(&r, 800 + (unsigned)_i);
	tu_camera(&r, flags, 1, &cam);
	p = rig(&r, &cam, 50, 0);
	o.nonlinear = 0;
	ck_assert_int_eq(cc_calibrate(p, 50, &o, c, NULL), CC_OK);
	assert_intrinsics(&c->cam, &cam, 1e-8);
	ck_assert_int_eq(c->cam.mirrored, cam.mirrored);
	for (int i = 0; i < 9; i++)
		ck_assert_double_lt(fabs(c->cam.R[i / 3][i % 3] -
		                         cam.R[i / 3][i % 3]), 1e-8);
	for (int i = 0; i < 3; i++)
		ck_assert_double_lt(rel(c->cam.t[i], cam.t[i]), 1e-8);
	ck_assert_int_eq(c->nonlinear, 0);
	free(p);
	free(c);
}
END_TEST

/* Noisy: the truth lies within 3 reported sigma; RMS never worse. */
START_TEST(test_noisy_within_sigma)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	const cc_intrinsics *e;

	tu_seed(&r, 900 + (unsigned)_i);
	fp_camera(&r, 0, &cam);
	p = rig(&r, &cam, 500, 0.3);
	ck_assert_int_eq(cc_calibrate(p, 500, &o, c, NULL), CC_OK);
	e = &c->cam.in;
	ck_assert_double_lt(fabs(e->alpha - cam.in.alpha), 3 * c->sigma[CC_P_ALPHA]);
	ck_assert_double_lt(fabs(e->beta - cam.in.beta), 3 * c->sigma[CC_P_BETA]);
	ck_assert_double_lt(fabs(e->x0 - cam.in.x0), 3 * c->sigma[CC_P_X0]);
	ck_assert_double_lt(fabs(e->y0 - cam.in.y0), 3 * c->sigma[CC_P_Y0]);
	ck_assert_double_lt(fabs(c->cam.dist.k[0] - cam.dist.k[0]),
	                    3 * c->sigma[CC_P_D0]);
	ck_assert_double_le(c->final.rms, c->linear.rms);
	/* per coordinate sigma 0.3: sigma_hat estimates it */
	ck_assert_double_eq_tol(c->sigma_hat, 0.3, 0.03);
	free(p);
	free(c);
}
END_TEST

/*
 * Monte Carlo: one camera and rig, 150 noise draws.  The spread of the
 * estimated focal lengths matches the mean reported 1 sigma within 20%
 * (the spread of a 150-sample standard deviation is about 6%).
 */
START_TEST(test_monte_carlo)
{
	enum { TRIALS = 150, N = 300 };
	tu_rng r;
	cc_camera cam;
	cc_corr *clean, *p = malloc(N * sizeof *p);
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	double sa = 0, sa2 = 0, sb = 0, sb2 = 0, rep_a = 0, rep_b = 0;

	tu_seed(&r, 42);
	fp_camera(&r, 0, &cam);
	clean = rig(&r, &cam, N, 0);
	for (int k = 0; k < TRIALS; k++) {
		for (int i = 0; i < N; i++) {
			p[i] = clean[i];
			p[i].x += 0.5 * tu_gauss(&r);
			p[i].y += 0.5 * tu_gauss(&r);
		}
		ck_assert_int_eq(cc_calibrate(p, N, &o, c, NULL), CC_OK);
		sa += c->cam.in.alpha, sa2 += c->cam.in.alpha * c->cam.in.alpha;
		sb += c->cam.in.beta, sb2 += c->cam.in.beta * c->cam.in.beta;
		rep_a += c->sigma[CC_P_ALPHA] / TRIALS;
		rep_b += c->sigma[CC_P_BETA] / TRIALS;
	}
	{
		double va = (sa2 - sa * sa / TRIALS) / (TRIALS - 1);
		double vb = (sb2 - sb * sb / TRIALS) / (TRIALS - 1);
		double ra = sqrt(va) / rep_a, rb = sqrt(vb) / rep_b;
		printf("monte carlo (%d trials): alpha spread/sigma %.3f, "
		       "beta %.3f\n", TRIALS, ra, rb);
		ck_assert_double_gt(ra, 0.8);
		ck_assert_double_lt(ra, 1.2);
		ck_assert_double_gt(rb, 0.8);
		ck_assert_double_lt(rb, 1.2);
	}
	free(clean);
	free(p);
	free(c);
}
END_TEST

/* Fixed parameters stay exactly fixed; tied ones stay exactly tied. */
START_TEST(test_fixed)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *lin = malloc(sizeof *lin), *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	double K[3][3];

	tu_seed(&r, 31);
	fp_camera(&r, TU_SKEW, &cam);
	p = rig(&r, &cam, 200, 0.2);
	o.nonlinear = 0;
	ck_assert_int_eq(cc_calibrate(p, 200, &o, lin, NULL), CC_OK);
	o = cc_calib_default_opts();
	o.fix = CC_FIX_SKEW | CC_FIX_CENTER;
	ck_assert_int_eq(cc_calibrate(p, 200, &o, c, NULL), CC_OK);
	ck_assert(c->cam.in.theta_deg == 90);
	cc_camera_K(&c->cam.in, K);
	ck_assert(K[0][1] == 0);
	ck_assert(c->cam.in.x0 == lin->cam.in.x0);
	ck_assert(c->cam.in.y0 == lin->cam.in.y0);
	ck_assert(c->sigma[CC_P_THETA] < 0 && c->sigma[CC_P_X0] < 0);
	ck_assert(c->sigma[CC_P_ALPHA] > 0);
	o.fix = CC_FIX_RATIO;
	ck_assert_int_eq(cc_calibrate(p, 200, &o, c, NULL), CC_OK);
	ck_assert(c->cam.in.alpha == fabs(c->cam.in.beta));
	ck_assert(c->sigma[CC_P_ALPHA] == c->sigma[CC_P_BETA]);
	ck_assert_int_eq(c->nfree, 5 - 1 + 2 + 6);
	/* no distortion at all: radial 0 */
	o = cc_calib_default_opts();
	o.nrad = 0;
	ck_assert_int_eq(cc_calibrate(p, 200, &o, c, NULL), CC_OK);
	ck_assert(c->cam.dist.k[0] == 0 && c->cam.dist.k[1] == 0);
	free(p);
	free(lin);
	free(c);
}
END_TEST

START_TEST(test_no_convergence)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	tu_seed(&r, 32);
	fp_camera(&r, 0, &cam);
	p = rig(&r, &cam, 200, 0.2);
	o.lm.max_iter = 1;
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate(p, 200, &o, c, &err), CC_ERR_NOCONV);
	ck_assert_ptr_nonnull(strstr(err.msg, "did not converge"));
	ck_assert(!c->lm.converged);
	free(p);
	free(c);
}
END_TEST

/* A mirrored pixel frame refines like any other. */
START_TEST(test_mirrored_nonlinear)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	tu_seed(&r, 33);
	fp_camera(&r, TU_MIRROR, &cam);
	p = rig(&r, &cam, 300, 0);
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate(p, 300, &o, c, &err), CC_OK);
	ck_assert(c->cam.mirrored && c->cam.in.beta < 0);
	ck_assert_ptr_nonnull(strstr(err.warn, "mirrored"));
	assert_intrinsics(&c->cam, &cam, 1e-7);
	free(p);
	free(c);
}
END_TEST

/*
 * Exact repeats (a file concatenated with itself) are warned about, with
 * their count and the first: each weighs twice, so every sigma shrinks
 * by sqrt 2 with nothing in the data to support it.  Guards the "trust"
 * issue, item 19: the shrink used to pass without a word.
 */
START_TEST(test_repeats_warned)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p = malloc(600 * sizeof *p);
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;
	double s1;

	tu_seed(&r, 19);
	fp_camera(&r, 0, &cam);
	ck_assert_int_eq(tu_points(&r, &cam, 1, 300, 0.3, p), 0);
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate(p, 300, &o, c, &err), CC_OK);
	ck_assert_msg(strstr(err.warn, "repeat") == NULL, "%s", err.warn);
	s1 = c->sigma[CC_P_ALPHA];
	memcpy(p + 300, p, 300 * sizeof *p);
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate(p, 600, &o, c, &err), CC_OK);
	ck_assert_msg(strstr(err.warn, "300 of 600 points repeat an earlier "
	                     "one exactly (the first: point 301 = point 1)") !=
	              NULL, "%s", err.warn);
	/* what the warning is about: about 1/sqrt 2 (sigma_hat's degrees of
	   freedom move it by well under 1%) */
	ck_assert_double_eq_tol(c->sigma[CC_P_ALPHA] / s1, sqrt(0.5), 0.01);
	/* one repeat, -0 for 0, in the linear, RANSAC and affine paths too */
	p[0].X = 0, p[300] = p[0], p[300].X = -0.0;
	o.nonlinear = 0;
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate(p, 301, &o, c, &err), CC_OK);
	ck_assert_msg(strstr(err.warn, "1 of 301 points repeats an earlier "
	                     "one exactly (the first: point 301 = point 1)") !=
	              NULL, "%s", err.warn);
	o = cc_calib_default_opts();
	o.ransac = 1;
	memset(&err, 0, sizeof err);
	cc_calibrate(p, 301, &o, c, &err);
	ck_assert_ptr_nonnull(strstr(err.warn, "1 of 301 points repeats"));
	o = cc_calib_default_opts();
	o.affine = 1, o.nonlinear = 0;
	memset(&err, 0, sizeof err);
	cc_calibrate(p, 301, &o, c, &err);
	ck_assert_ptr_nonnull(strstr(err.warn, "1 of 301 points repeats"));
	free(p);
	free(c);
}
END_TEST

START_TEST(test_options_checked)
{
	cc_corr p[6] = { { 0 } };
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();

	o.nrad = 4;
	ck_assert_int_eq(cc_calibrate(p, 6, &o, c, NULL), CC_ERR_INVAL);
	o = cc_calib_default_opts();
	o.tangential = 1;
	ck_assert_int_eq(cc_calibrate(p, 6, &o, c, NULL), CC_ERR_INVAL);
	free(c);
}
END_TEST

/*
 * Gross outliers: 10% and 30% of 500 points moved 30-80 px in a random
 * direction.  Each robust option must give a camera within 3 sigma of the
 * calibration of the inliers alone, and --reject / --ransac must reject
 * exactly the outliers.
 */
enum { ON = 500 };

static void outlier_set(unsigned seed, double frac, cc_corr *p,
                        unsigned char *is_out, cc_camera *cam)
{
	tu_rng r;
	cc_corr *q;

	tu_seed(&r, seed);
	fp_camera(&r, 0, cam);
	q = rig(&r, cam, ON, 0.25);
	memcpy(p, q, ON * sizeof *p);
	free(q);
	for (int i = 0; i < ON; i++) {
		double a = tu_uniform(&r, 0, 2 * 3.14159265358979), d;
		is_out[i] = i < frac * ON; /* the first ones, scattered below */
		if (!is_out[i])
			continue;
		d = tu_uniform(&r, 30, 80);
		p[i].x += d * cos(a);
		p[i].y += d * sin(a);
	}
}

static void robust_case(double frac, int variant)
{
	cc_corr p[ON], clean[ON];
	unsigned char is_out[ON], kept[ON];
	cc_camera cam;
	cc_calib *ref = malloc(sizeof *ref), *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	size_t m = 0;
	cc_error err;

	outlier_set(77, frac, p, is_out, &cam);
	for (int i = 0; i < ON; i++)
		if (!is_out[i])
			clean[m++] = p[i];
	/*
	 * Huber is tested with the brown model: in the fp model lambda comes
	 * from the observed pixel, so a loss that is not redescending lets an
	 * outlier's displaced position (outwards or inwards) leak into the
	 * distortion: a bias of 3-7 sigma at 30% outliers, measured over 30
	 * seeds, against under 3 sigma for brown.  Cauchy is immune (weights
	 * go to 0).  The man page says so.
	 */
	if (variant == 2)
		o.dist = CC_DIST_BROWN;
	ck_assert_int_eq(cc_calibrate(clean, m, &o, ref, NULL), CC_OK);
	/*
	 * K = 4: a point error over K times the RMS error has probability
	 * exp(-K^2) for Gaussian noise, 1.2e-4 at K = 3 (a 6% chance that one
	 * of 450 inliers goes too: this seed has one at 2.96 RMS) and 1e-7 at
	 * K = 4, while the outliers sit at 80-230 RMS.
	 */
	if (variant == 0)
		o.reject = 4;
	else if (variant == 1)
		o.ransac = 1;
	else
		o.loss = variant == 2 ? CC_LOSS_HUBER : CC_LOSS_CAUCHY;
	o.inliers = kept;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, ON, &o, c, &err) == CC_OK, "%s", err.msg);
	ck_assert_double_lt(fabs(c->cam.in.alpha - ref->cam.in.alpha),
	                    3 * ref->sigma[CC_P_ALPHA]);
	ck_assert_double_lt(fabs(c->cam.in.beta - ref->cam.in.beta),
	                    3 * ref->sigma[CC_P_BETA]);
	ck_assert_double_lt(fabs(c->cam.in.x0 - ref->cam.in.x0),
	                    3 * ref->sigma[CC_P_X0]);
	ck_assert_double_lt(fabs(c->cam.in.y0 - ref->cam.in.y0),
	                    3 * ref->sigma[CC_P_Y0]);
	ck_assert_double_lt(fabs(c->cam.dist.k[0] - ref->cam.dist.k[0]),
	                    3 * ref->sigma[CC_P_D0]);
	if (variant <= 1) {
		for (int i = 0; i < ON; i++)
			ck_assert_msg(kept[i] == !is_out[i], "point %d (%s) %s", i,
			              is_out[i] ? "outlier" : "inlier",
			              kept[i] ? "kept" : "rejected");
		ck_assert_uint_eq(c->nrejected, ON - m);
		ck_assert_ptr_eq(c->inliers, kept);
	}
	free(ref);
	free(c);
}

START_TEST(test_outliers)
{
	robust_case(_i < 4 ? 0.1 : 0.3, _i % 4);
}
END_TEST

/* Without outliers, --reject keeps every point of a clean set. */
START_TEST(test_reject_clean)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	unsigned char kept[300];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();

	tu_seed(&r, 78);
	fp_camera(&r, 0, &cam);
	p = rig(&r, &cam, 300, 0.2);
	o.reject = 4;
	o.inliers = kept;
	ck_assert_int_eq(cc_calibrate(p, 300, &o, c, NULL), CC_OK);
	ck_assert_uint_eq(c->nrejected, 0);
	free(p);
	free(c);
}
END_TEST

/*
 * A tight --reject on clean data (0.3 px, no outliers) keeps about the
 * share of Gaussian errors within its threshold, 1 - exp(-K^2) (76 % at
 * K = 1.2, 89 % at 1.5), and says that clean points go too.  The kept
 * points' plain median scale shrank with each cut: K = 1.2 kept 11-62 of
 * 200 (design §8.2).  20 draws each; the least kept over the draws must
 * stay within 0.25 of the share (so tight a cut need not settle: the kept
 * set swings by 10 % from pass to pass).
 */
START_TEST(test_reject_tight)
{
	const double K = _i ? 1.5 : 1.2, share = 1 - exp(-K * K);
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	double least = 1;
	cc_error err;

	tu_seed(&r, 79 + (unsigned)_i);
	brown_camera(&r, &cam);
	cc_calib_opts_dist(&o, CC_DIST_BROWN);
	o.fix = CC_FIX_SKEW;
	o.reject = K;
	for (int k = 0; k < 20; k++) {
		p = rig(&r, &cam, 200, 0.3);
		memset(&err, 0, sizeof err);
		ck_assert_msg(cc_calibrate(p, 200, &o, c, &err) == CC_OK, "%s",
		              err.msg);
		ck_assert_ptr_nonnull(strstr(err.warn, "drops clean points"));
		least = fmin(least, 1 - (double)c->nrejected / 200);
		free(p);
	}
	ck_assert_msg(least > share - 0.25, "kept %.3f, Gaussian share %.3f",
	              least, share);
	free(c);
}
END_TEST

/*
 * Monte Carlo of a robust loss with 20 % outliers: one brown rig of 200
 * points, 0.3 px, a fifth of the points moved by up to 50 px (new ones
 * each draw), 60 draws under Huber (_i = 0) and Cauchy with scale 1 px.
 * The spread of fx, cx, cy over the mean reported sigma is 0.75 to 1.33.
 * The sigma were scaled by sum w r^2 / (2 sum w - p), in which outliers
 * grow: Huber's came out 4 times the spread (design §4.8).
 */
START_TEST(test_loss_sigma)
{
	enum { N = 200, TRIALS = 60 };
	tu_rng r;
	cc_camera cam;
	cc_corr *clean, *p = malloc(N * sizeof *p);
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	double sum[3] = { 0 }, sum2[3] = { 0 }, rep[3] = { 0 };
	const int idx[3] = { CC_P_ALPHA, CC_P_X0, CC_P_Y0 };
	cc_error err;

	tu_seed(&r, 4000 + (unsigned)_i);
	brown_camera(&r, &cam);
	clean = rig(&r, &cam, N, 0);
	cc_calib_opts_dist(&o, CC_DIST_BROWN);
	o.fix = CC_FIX_SKEW;
	o.loss = _i ? CC_LOSS_CAUCHY : CC_LOSS_HUBER;
	o.loss_scale = 1;
	for (int k = 0; k < TRIALS; k++) {
		for (int i = 0; i < N; i++) {
			p[i] = clean[i];
			p[i].x += 0.3 * tu_gauss(&r), p[i].y += 0.3 * tu_gauss(&r);
			if (tu_uniform(&r, 0, 1) < 0.2)
				p[i].x += tu_uniform(&r, -50, 50),
				p[i].y += tu_uniform(&r, -50, 50);
		}
		memset(&err, 0, sizeof err);
		ck_assert_msg(cc_calibrate(p, N, &o, c, &err) == CC_OK, "%s",
		              err.msg);
		for (int j = 0; j < 3; j++) {
			double v = idx[j] == CC_P_ALPHA ? c->cam.in.alpha
			         : idx[j] == CC_P_X0 ? c->cam.in.x0 : c->cam.in.y0;
			sum[j] += v, sum2[j] += v * v;
			rep[j] += c->sigma[idx[j]] / TRIALS;
		}
	}
	for (int j = 0; j < 3; j++) {
		double sd = sqrt((sum2[j] - sum[j] * sum[j] / TRIALS) / (TRIALS - 1));
		printf("loss %s: %s spread/sigma %.3f\n", _i ? "cauchy" : "huber",
		       (const char *[]){ "fx", "cx", "cy" }[j], sd / rep[j]);
		ck_assert_double_gt(sd / rep[j], 0.75);
		ck_assert_double_lt(sd / rep[j], 1.33);
	}
	free(clean), free(p), free(c);
}
END_TEST

/*
 * --fix-center holds the linear estimate, which a strong lens biases: a
 * brown rig (k1 -0.2) is calibrated with a warning giving the distance to
 * the centre the data put; a pinhole rig (no distortion: the linear
 * centre is unbiased) without one.  Nothing was said before (design
 * §3.5).
 */
START_TEST(test_fix_center_biased)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	tu_seed(&r, 90 + (unsigned)_i);
	brown_camera(&r, &cam);
	if (_i == 1)
		memset(&cam.dist, 0, sizeof cam.dist);
	p = rig(&r, &cam, 300, 0.3);
	cc_calib_opts_dist(&o, CC_DIST_BROWN);
	o.fix = CC_FIX_SKEW | CC_FIX_CENTER;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 300, &o, c, &err) == CC_OK, "%s", err.msg);
	if (_i == 0)
		ck_assert_msg(strstr(err.warn, "fixed principal point") != NULL,
		              "'%s'", err.warn);
	else
		ck_assert_msg(err.warn[0] == '\0', "'%s'", err.warn);
	free(p);
	free(c);
}
END_TEST

/*
 * A wide-angle rational lens (monotonic to r = 3), 400 exact points in a
 * cone out to r = 2.5 or 3 (136 and 143 degrees): the DLT cannot follow
 * the distortion and its raw gap is above 0.5, which refused the exact
 * camera.  The gap is now judged on the pixels the refined lens
 * undistorts (design §2.4): the camera comes back exactly.
 */
START_TEST(test_wide_rational_exact)
{
	static const double k[8] = { -0.1, 0.02, 0.001, 0.001, 0, 0.3, 0.01, 0 };
	const double maxr = _i ? 3.0 : 2.5;
	tu_rng r;
	cc_camera cam;
	cc_corr p[400];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	double w[3] = { 0.2, 0.4, -0.3 };
	cc_error err;

	memset(&cam, 0, sizeof cam);
	cam.in.alpha = cam.in.beta = 400, cam.in.theta_deg = 90;
	cam.in.x0 = 640, cam.in.y0 = 480;
	cam.dist.model = CC_DIST_RATIONAL, cam.dist.nrad = 3;
	cam.dist.tangential = 1;
	memcpy(cam.dist.k, k, sizeof k);
	cc_rodrigues(w, cam.R);
	cam.t[0] = 0.5, cam.t[1] = 0.2, cam.t[2] = 1;
	tu_seed(&r, 1400 + (unsigned)_i);
	for (int i = 0; i < 400; i++) {
		double rr = sqrt(tu_uniform(&r, 0, 1)) * maxr;
		double ph = tu_uniform(&r, 0, 6.283185307179586);
		double z = tu_uniform(&r, 1, 3), Xc[3], P[3], x[2];
		Xc[0] = rr * cos(ph) * z, Xc[1] = rr * sin(ph) * z, Xc[2] = z;
		for (int a = 0; a < 3; a++) /* P = R^T (Xc - t) */
			P[a] = cam.R[0][a] * (Xc[0] - cam.t[0]) +
			       cam.R[1][a] * (Xc[1] - cam.t[1]) +
			       cam.R[2][a] * (Xc[2] - cam.t[2]);
		ck_assert_int_eq(cc_project(&cam, P, x), CC_OK);
		p[i].X = P[0], p[i].Y = P[1], p[i].Z = P[2];
		p[i].x = x[0], p[i].y = x[1];
	}
	cc_calib_opts_dist(&o, CC_DIST_RATIONAL);
	o.fix = CC_FIX_SKEW;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 400, &o, c, &err) == CC_OK, "%s", err.msg);
	ck_assert_msg(c->final.rms < 1e-8, "rms %.3g", c->final.rms);
	assert_intrinsics(&c->cam, &cam, 1e-8);
	free(c);
}
END_TEST

/*
 * Regression (found by fuzz_calibrate, a 10 s input): RANSAC on 6 or 7
 * points drew 20000 samples of a set that has 1 or 7 distinct ones.
 */
START_TEST(test_ransac_few_points)
{
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	tu_seed(&r, 79);
	tu_camera(&r, 0, 1, &cam);
	/* 1 px of noise against a 1e-9 px threshold: no sample ever fits */
	p = rig(&r, &cam, 7, 1.0);
	o.ransac = 1;
	o.nonlinear = 0;
	o.ransac_threshold = 1e-9;
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate(p, 6, &o, c, &err), CC_ERR_DEGENERATE);
	ck_assert_int_eq(c->ransac_iterations, 1);
	ck_assert_int_eq(cc_calibrate(p, 7, &o, c, &err), CC_ERR_DEGENERATE);
	ck_assert_int_le(c->ransac_iterations, 7);
	free(p);
	free(c);
}
END_TEST

/* ------------------------------------------------------------------ */
/* The lens models of OpenCV and the fisheye                            */

/*
 * A wide-angle camera (f 550-650 px, the rig 1.8-2 sizes away, so that
 * the points reach 55 degrees off the axis: nearer the axis the rational
 * model's numerator and denominator are not told apart) with lens L's
 * coefficients.
 */
static void lens_camera(tu_rng *r, cc_dist_model m, unsigned flags,
                        cc_camera *cam)
{
	/* brown's terms, and a rational lens whose denominator matters */
	static const double kb[5] = { -0.25, 0.08, 0.001, -0.0015, -0.01 };
	static const double k[CC_DIST_MAXK] = { 0.5, 0.1, 0.001, -0.0015, 0,
	                                        0.9, 0.2, 0.02, 0.002,
	                                        -0.0005, -0.0015, 0.0003, 0.01,
	                                        -0.008 };
	cc_distortion d = { m, 3, 1, { 0 }, flags };

	tu_camera(r, 0, 1, cam);
	cam->in.alpha = tu_uniform(r, 550, 650);
	cam->in.beta = cam->in.alpha * tu_uniform(r, 0.98, 1.02);
	cam->t[2] = tu_uniform(r, 1.8, 2);
	for (int j = 0; j < cc_dist_count(&d); j++)
		d.k[j] = (m == CC_DIST_BROWN && j >= 5 && j < 8) ||
		         (flags == CC_DIST_TILT && j >= 8 && j < 12) ? 0
		       : m == CC_DIST_BROWN && j < 5 ? kb[j] : k[j];
	cam->dist = d;
}

static cc_calib_opts lens_opts(cc_dist_model m, unsigned flags)
{
	cc_calib_opts o = cc_calib_default_opts();

	cc_calib_opts_dist(&o, m);
	o.nrad = m == CC_DIST_FISHEYE ? 4 : 3;
	o.tangential = m != CC_DIST_FISHEYE;
	o.dist_flags = flags;
	o.fix = CC_FIX_SKEW;
	return o;
}

/* The truth within 3 sigma for every free parameter (theta fixed). */
static void within_sigma(const cc_calib *c, const cc_camera *t, double n)
{
	const double in[5] = { c->cam.in.alpha - t->in.alpha,
	                       c->cam.in.beta - t->in.beta, 0,
	                       c->cam.in.x0 - t->in.x0, c->cam.in.y0 - t->in.y0 };

	for (int i = 0; i < CC_P_COUNT; i++) {
		double e = i < 5 ? in[i] : c->cam.dist.k[i - 5] - t->dist.k[i - 5];
		if (c->sigma[i] < 0)
			continue;
		ck_assert_msg(fabs(e) < n * c->sigma[i], "parameter %d: error %.3g, "
		              "sigma %.3g", i, e, c->sigma[i]);
	}
}

/*
 * Noise-free rigs: every OpenCV model comes back exactly.  The rational
 * coefficients are poorly conditioned (numerator against denominator:
 * their sigma is 1e3 times that of k1 in brown), so 1e-5; K to 1e-8.
 */
START_TEST(test_exact_opencv_models)
{
	static const struct { cc_dist_model m; unsigned f; } L[] = {
		{ CC_DIST_RATIONAL, 0 }, { CC_DIST_RATIONAL, CC_DIST_THIN_PRISM },
		{ CC_DIST_RATIONAL, CC_DIST_THIN_PRISM | CC_DIST_TILT },
		{ CC_DIST_BROWN, CC_DIST_TILT }, { CC_DIST_BROWN, CC_DIST_THIN_PRISM },
	};
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = lens_opts(L[_i % 5].m, L[_i % 5].f);
	cc_error err;

	tu_seed(&r, 1000 + (unsigned)_i);
	lens_camera(&r, L[_i % 5].m, L[_i % 5].f, &cam);
	p = rig(&r, &cam, 500, 0);
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 500, &o, c, &err) == CC_OK, "%s", err.msg);
	ck_assert_msg(c->final.rms < 1e-8, "rms %.3g", c->final.rms);
	assert_intrinsics(&c->cam, &cam, 1e-8);
	for (int j = 0; j < CC_DIST_MAXK; j++)
		ck_assert_msg(fabs(c->cam.dist.k[j] - cam.dist.k[j]) < 1e-5,
		              "%s: %.17g vs %.17g", cc_dist_coef_name(cam.dist.model, j),
		              c->cam.dist.k[j], cam.dist.k[j]);
	ck_assert_int_eq(c->cam.dist.model, cam.dist.model);
	ck_assert_uint_eq(c->cam.dist.flags, cam.dist.flags);
	free(p);
	free(c);
}
END_TEST

/*
 * A fisheye rig over 120, 160 and 190 degrees (the last one reaches
 * behind the camera plane): exact data give the camera to 1e-8, noisy
 * data hold the truth within 3 sigma.  The DLT would not start these.
 */
START_TEST(test_fisheye_rig)
{
	static const double fov[] = { 120, 160, 190 };
	tu_rng r;
	cc_camera cam;
	cc_corr p[400];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = lens_opts(CC_DIST_FISHEYE, 0);
	double sigma = _i < 3 ? 0 : 0.3;
	cc_error err;

	tu_seed(&r, 1100 + (unsigned)_i);
	tu_fisheye_camera(&r, &cam);
	ck_assert_int_eq(tu_fisheye_points(&r, &cam, fov[_i % 3], 400, sigma, p),
	                 0);
	o.fix = 0; /* skew free too: cv::fisheye's alpha */
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 400, &o, c, &err) == CC_OK, "%s", err.msg);
	ck_assert_int_eq(c->cam.dist.model, CC_DIST_FISHEYE);
	if (sigma == 0) {
		ck_assert_msg(c->final.rms < 1e-8, "rms %.3g", c->final.rms);
		assert_intrinsics(&c->cam, &cam, 1e-8);
		for (int j = 0; j < 4; j++)
			ck_assert_double_eq_tol(c->cam.dist.k[j], cam.dist.k[j], 1e-8);
	} else {
		ck_assert_double_lt(fabs(c->cam.in.theta_deg - 90),
		                    3 * c->sigma[CC_P_THETA] * 180 / 3.14159265358979);
		within_sigma(c, &cam, 3);
	}
	free(c);
}
END_TEST

/* A fisheye rig from one plane cannot be calibrated (and says why). */
START_TEST(test_fisheye_planar_refused)
{
	tu_rng r;
	cc_camera cam;
	cc_corr p[100];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = lens_opts(CC_DIST_FISHEYE, 0);
	cc_error err;

	tu_seed(&r, 1200);
	tu_fisheye_camera(&r, &cam);
	ck_assert_int_eq(tu_fisheye_points(&r, &cam, 120, 100, 0, p), 0);
	for (int i = 0; i < 100; i++)
		p[i].Z = 0; /* not seen so, but planar: refused before the fit */
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_calibrate(p, 100, &o, c, &err), CC_ERR_DEGENERATE);
	ck_assert_ptr_nonnull(strstr(err.msg, "coplanar"));
	ck_assert_int_eq(err.why, CC_WHY_COPLANAR);
	free(c);
}
END_TEST

/*
 * The fisheye start does not depend on the world frame: the same rig with
 * its world rotated and its origin moved 1e2, 1e3 or 1e6 extents away
 * gives the camera of the rig's own frame.  Fisheye data at 160 degrees
 * and brown (pinhole) data, both with 0.3 px of noise.  The start used to
 * undo the points' normalisation before taking the pose, and the left
 * block's departure from a rotation, times the offset, went into t:
 * 1e2 gave fx 73 for 800 (rms 168 px) on the brown rig, exit 0.
 */
START_TEST(test_fisheye_world_origin)
{
	static const double off[] = { 1e2, 1e3, 1e6 };
	tu_rng r;
	cc_camera cam;
	cc_corr p[300], q[300];
	cc_calib *c0 = malloc(sizeof *c0), *c = malloc(sizeof *c);
	cc_calib_opts o = lens_opts(CC_DIST_FISHEYE, 0);
	double Rw[3][3], d = off[_i % 3];
	cc_error err;

	/* both to the bottom of the minimum: the default tolerances stop
	   where the last steps are too small to matter, and two frames of
	   the same data stop at two such points (fisheye coefficients of
	   pinhole data, a flat direction, 1e-6 apart on arm64) */
	o.lm.xtol = o.lm.ftol = o.lm.gtol = 0;
	tu_seed(&r, 1250 + (unsigned)_i);
	if (_i < 3) {
		tu_fisheye_camera(&r, &cam);
		ck_assert_int_eq(tu_fisheye_points(&r, &cam, 160, 300, 0.3, p), 0);
	} else {
		brown_camera(&r, &cam);
		ck_assert_int_eq(tu_points(&r, &cam, 1, 300, 0.3, p), 0);
	}
	tu_rotation(&r, Rw);
	for (int i = 0; i < 300; i++) {
		double P[3] = { p[i].X, p[i].Y, p[i].Z };
		q[i] = p[i];
		double w[3];
		for (int a = 0; a < 3; a++)
			w[a] = Rw[a][0] * P[0] + Rw[a][1] * P[1] + Rw[a][2] * P[2];
		q[i].X = w[0] + d, q[i].Y = w[1] + 2 * d, q[i].Z = w[2] - d;
	}
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 300, &o, c0, &err) == CC_OK, "%s", err.msg);
	ck_assert_msg(cc_calibrate(q, 300, &o, c, &err) == CC_OK, "%s", err.msg);
	fprintf(stderr, "world origin %d: dk %.3g dfx %.3g drms %.3g\n", _i,
	        fabs(c->cam.dist.k[0] - c0->cam.dist.k[0]),
	        fabs(c->cam.in.alpha - c0->cam.in.alpha) / c0->cam.in.alpha,
	        rel(c->final.rms, c0->final.rms));
	ck_assert_msg(rel(c->final.rms, c0->final.rms) < 1e-6, "rms %.17g vs "
	              "%.17g", c->final.rms, c0->final.rms);
	assert_intrinsics(&c->cam, &c0->cam, 1e-6);
	for (int j = 0; j < 4; j++)
		ck_assert_double_eq_tol(c->cam.dist.k[j], c0->cam.dist.k[j], 1e-6);
	free(c0), free(c);
}
END_TEST

/*
 * A fisheye rig seen in a mirrored pixel frame (image y measured
 * upwards): the start tries both signs of beta, so the exact data come
 * back exactly, with beta < 0, mirrored set and the warning.  It used to
 * start from beta > 0 only: fx 1048 for 300, rms 78 px, exit 0.
 */
START_TEST(test_fisheye_mirrored)
{
	tu_rng r;
	cc_camera cam, mir;
	cc_corr p[300];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = lens_opts(CC_DIST_FISHEYE, 0);
	cc_error err;

	tu_seed(&r, 1260 + (unsigned)_i);
	tu_fisheye_camera(&r, &cam);
	ck_assert_int_eq(tu_fisheye_points(&r, &cam, _i ? 190 : 140, 300, 0, p),
	                 0);
	mir = cam;
	mir.in.beta = -cam.in.beta;
	mir.in.y0 = 1024 - cam.in.y0;
	mir.mirrored = 1;
	for (int i = 0; i < 300; i++)
		p[i].y = 1024 - p[i].y;
	o.fix = 0;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 300, &o, c, &err) == CC_OK, "%s", err.msg);
	ck_assert_msg(c->final.rms < 1e-8, "rms %.3g", c->final.rms);
	ck_assert(c->cam.mirrored && c->cam.in.beta < 0);
	ck_assert_ptr_nonnull(strstr(err.warn, "mirrored"));
	assert_intrinsics(&c->cam, &mir, 1e-8);
	for (int j = 0; j < 4; j++)
		ck_assert_double_eq_tol(c->cam.dist.k[j], cam.dist.k[j], 1e-8);
	free(c);
}
END_TEST

/*
 * A fisheye fit must explain its points (design §3.10), as the DLT's gap
 * makes the pinhole fits do: random correspondences, and a lens whose
 * points run 15 degrees past its fold (k1 = -0.3 folds at 60.4 degrees;
 * the points reach 75), are refused with the figure; a rig with 8 px of
 * noise is calibrated with a warning; one within 6 degrees of the axis
 * (0.2 px) with the narrow-field warning.  All three used to give exit 0
 * without a word (rms 260 px, 23 px).
 */
START_TEST(test_fisheye_not_credible)
{
	tu_rng r;
	cc_camera cam;
	cc_corr p[400];
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = lens_opts(CC_DIST_FISHEYE, 0);
	cc_status want = _i < 2 ? CC_ERR_DEGENERATE : CC_OK;
	cc_error err;

	tu_seed(&r, 1270 + (unsigned)_i);
	for (int i = 0; i < 400; i++) {
		if (_i == 0) { /* random */
			p[i].X = tu_uniform(&r, -1, 1), p[i].Y = tu_uniform(&r, -1, 1);
			p[i].Z = tu_uniform(&r, -1, 1);
			p[i].x = tu_uniform(&r, 0, 640), p[i].y = tu_uniform(&r, 0, 480);
		} else if (_i == 1) { /* past the fold, camera frame shifted */
			double th = sqrt(tu_uniform(&r, 0, 1)) * 75 * 3.14159265358979 /
			            180, ph = tu_uniform(&r, 0, 2 * 3.14159265358979);
			double d = tu_uniform(&r, 1, 3), td = th * (1 - 0.3 * th * th);
			p[i].X = d * sin(th) * cos(ph) + 0.1;
			p[i].Y = d * sin(th) * sin(ph) + 0.2;
			p[i].Z = d * cos(th) + 0.3;
			p[i].x = 640 + 300 * td * cos(ph);
			p[i].y = 480 + 300 * td * sin(ph);
		}
	}
	if (_i >= 2) {
		tu_fisheye_camera(&r, &cam);
		ck_assert_int_eq(tu_fisheye_points(&r, &cam, _i == 2 ? 160 : 12,
		                                   400, _i == 2 ? 8 : 0.2, p), 0);
	}
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, 400, &o, c, &err) == want, "%s", err.msg);
	ck_assert_msg(strstr(want == CC_OK ? err.warn : err.msg, _i == 3
	                     ? "degrees off the axis" : "of the pixels' spread")
	              != NULL, "'%s' '%s'", err.msg, err.warn);
	free(c);
}
END_TEST

/*
 * The sigma are warned about where the linearisation cannot hold (design
 * §4.7), and only there: a brown rig of 300 points is quiet; the rational
 * model on one rig (the scaled normal matrix's condition ~1e11: at 0.3 px
 * k1 came 60 sigma from the truth in most draws) and brown on 10 points
 * (8 degrees of freedom: |z| > 3 in 13 % of draws) are warned about.
 * Neither was before.
 */
START_TEST(test_sigma_warned)
{
	static const char *const want[] = { NULL, "nearly dependent",
	                                    "degrees of freedom" };
	static const size_t npts[] = { 300, 300, 10 };
	tu_rng r;
	cc_camera cam;
	cc_corr *p;
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = lens_opts(_i == 1 ? CC_DIST_RATIONAL : CC_DIST_BROWN, 0);
	cc_error err;

	tu_seed(&r, 1290 + (unsigned)_i);
	lens_camera(&r, _i == 1 ? CC_DIST_RATIONAL : CC_DIST_BROWN, 0, &cam);
	p = rig(&r, &cam, npts[_i], 0.3);
	if (_i == 2)
		o.nrad = 2, o.tangential = 0;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, npts[_i], &o, c, &err) == CC_OK, "%s",
	              err.msg);
	ck_assert(c->lm.cov_ok);
	if (want[_i] == NULL)
		ck_assert_msg(err.warn[0] == '\0', "'%s'", err.warn);
	else
		ck_assert_msg(strstr(err.warn, want[_i]) != NULL, "'%s'", err.warn);
	free(p);
	free(c);
}
END_TEST

/*
 * Monte Carlo of every free coefficient: one camera and rig, 150 noise
 * draws; the spread of each estimate matches its mean reported sigma
 * within 20% (a 150-sample standard deviation scatters by about 6%).
 * The rational model's coefficients are so poorly conditioned that
 * realistic noise takes them far out of the range where a linearised
 * sigma holds: at 0.05 px on this rig k1 (0.5) scatters by 100 and its
 * reported sigma is 45, which rightly says it is not determined.  At
 * 0.001 px (sigma(k1) 0.09) the estimates are in that range and the check
 * means what it says.  The thin-prism and tilt terms are checked with
 * brown's (at 0.01 px: with the rational denominator as well, 14 terms on
 * one rig leave J^T J too close to singular for a covariance in some
 * draws), the fisheye at 0.1 px.
 */
START_TEST(test_monte_carlo_lens)
{
	enum { TRIALS = 150, N = 400 };
	static const struct {
		cc_dist_model m;
		unsigned f;
		double fov, noise;
	} L[] = {
		{ CC_DIST_RATIONAL, 0, 0, 0.001 }, { CC_DIST_FISHEYE, 0, 160, 0.1 },
		{ CC_DIST_BROWN, CC_DIST_THIN_PRISM | CC_DIST_TILT, 0, 0.01 },
	};
	tu_rng r;
	cc_camera cam;
	cc_corr *clean = malloc(N * sizeof *clean), *p = malloc(N * sizeof *p);
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = lens_opts(L[_i].m, L[_i].f);
	double sum[CC_P_COUNT] = { 0 }, sum2[CC_P_COUNT] = { 0 };
	double rep[CC_P_COUNT] = { 0 }, v[CC_P_COUNT];
	cc_error err;

	tu_seed(&r, 1300 + (unsigned)_i);
	if (L[_i].m == CC_DIST_FISHEYE) {
		tu_fisheye_camera(&r, &cam);
		ck_assert_int_eq(tu_fisheye_points(&r, &cam, L[_i].fov, N, 0,
		                                   clean), 0);
	} else {
		lens_camera(&r, L[_i].m, L[_i].f, &cam);
		ck_assert_int_eq(tu_points(&r, &cam, 1, N, 0, clean), 0);
	}
	for (int k = 0; k < TRIALS; k++) {
		for (int i = 0; i < N; i++) {
			p[i] = clean[i];
			p[i].x += L[_i].noise * tu_gauss(&r);
			p[i].y += L[_i].noise * tu_gauss(&r);
		}
		memset(&err, 0, sizeof err);
		ck_assert_msg(cc_calibrate(p, N, &o, c, &err) == CC_OK, "trial %d: %s",
		              k, err.msg);
		ck_assert_msg(c->lm.cov_ok, "trial %d: no covariance", k);
		v[CC_P_ALPHA] = c->cam.in.alpha, v[CC_P_BETA] = c->cam.in.beta;
		v[CC_P_THETA] = 0, v[CC_P_X0] = c->cam.in.x0, v[CC_P_Y0] = c->cam.in.y0;
		for (int j = 0; j < CC_DIST_MAXK; j++)
			v[CC_P_D0 + j] = c->cam.dist.k[j];
		for (int i = 0; i < CC_P_COUNT; i++) {
			sum[i] += v[i], sum2[i] += v[i] * v[i];
			rep[i] += c->sigma[i] / TRIALS;
		}
	}
	for (int i = 0; i < CC_P_COUNT; i++) {
		double sd, ratio;
		if (c->sigma[i] < 0)
			continue;
		sd = sqrt((sum2[i] - sum[i] * sum[i] / TRIALS) / (TRIALS - 1));
		ratio = sd / rep[i];
		printf("monte carlo %s%s: %s spread/sigma %.3f\n",
		       cc_dist_name(L[_i].m), L[_i].f ? "+prism+tilt" : "",
		       i < 5 ? (const char *[]){ "alpha", "beta", "theta", "x0",
		                                 "y0" }[i]
		             : cc_dist_coef_name(L[_i].m, i - 5), ratio);
		ck_assert_double_gt(ratio, 0.8);
		ck_assert_double_lt(ratio, 1.2);
	}
	free(clean), free(p), free(c);
}
END_TEST

static Suite *calib_suite(void)
{
	Suite *s = suite_create("calib");
	TCase *t = tcase_create("calib");

	tcase_add_loop_test(t, test_exact_fp, 0, 6);
	tcase_add_loop_test(t, test_exact_brown, 0, 4);
	tcase_add_loop_test(t, test_exact_linear, 0, 20);
	tcase_add_loop_test(t, test_noisy_within_sigma, 0, 6);
	tcase_add_test(t, test_monte_carlo);
	tcase_add_test(t, test_fixed);
	tcase_add_test(t, test_no_convergence);
	tcase_add_test(t, test_mirrored_nonlinear);
	tcase_add_test(t, test_repeats_warned);
	tcase_add_test(t, test_options_checked);
	tcase_add_loop_test(t, test_outliers, 0, 8);
	tcase_add_test(t, test_reject_clean);
	tcase_add_loop_test(t, test_loss_sigma, 0, 2);
	tcase_add_loop_test(t, test_fix_center_biased, 0, 2);
	tcase_add_loop_test(t, test_wide_rational_exact, 0, 2);
	tcase_add_loop_test(t, test_reject_tight, 0, 2);
	tcase_add_test(t, test_ransac_few_points);
	tcase_add_loop_test(t, test_exact_opencv_models, 0, 10);
	tcase_add_loop_test(t, test_fisheye_rig, 0, 6);
	tcase_add_test(t, test_fisheye_planar_refused);
	tcase_add_loop_test(t, test_fisheye_world_origin, 0, 6);
	tcase_add_loop_test(t, test_fisheye_mirrored, 0, 2);
	tcase_add_loop_test(t, test_fisheye_not_credible, 0, 4);
	tcase_add_loop_test(t, test_sigma_warned, 0, 3);
	tcase_add_loop_test(t, test_monte_carlo_lens, 0, 3);
	tcase_set_timeout(t, 60);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(calib_suite)

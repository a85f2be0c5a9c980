/*
 * test_ransac.c - RANSAC with its sequential test (design §8.4): the same
 * consensus as scoring every sample on every point, the planted inliers
 * of a large set with 80% outliers, determinism, the corrected stopping
 * rule at 70% outliers, and the progress callback.  Correctness and work
 * counts only: nothing here is timed (make bench times it).
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "robust.h"
#include "testutil.h"
#include "suite_main.h"

/*
 * n points of a random camera with 0.3 px of noise, a fraction frac of
 * them moved at least 10 px (is_out marks them): a 2 px threshold keeps
 * every inlier (an error over 2 px is a 6.7 sigma event for 0.3 px per
 * coordinate, probability exp(-22)) and no outlier.
 */
static cc_corr *planted(unsigned seed, size_t n, double frac,
                        unsigned char *is_out)
{
	cc_corr *p = malloc(n * sizeof *p);
	cc_camera cam;
	tu_rng r;

	ck_assert_ptr_nonnull(p);
	tu_seed(&r, seed);
	tu_camera(&r, 0, 1, &cam);
	ck_assert_int_eq(tu_points(&r, &cam, 1, n, 0.3, p), 0);
	tu_outliers(&r, p, n, frac, 10, is_out);
	return p;
}

static size_t count(const unsigned char *m, size_t n)
{
	size_t c = 0;

	for (size_t i = 0; i < n; i++)
		c += m[i] != 0;
	return c;
}

static cc_status ransac(const cc_corr *p, size_t n, unsigned long seed,
                        int full, unsigned char *mask, cci_ransac_stats *st)
{
	cci_ransac_par par = { seed, 2, full, NULL, NULL };

	return cci_ransac(p, n, &par, mask, st, NULL);
}

/*
 * Against the reference (every sample scored on every point, the
 * algorithm before the test; par.full) with the same seed, over 30-80%
 * outliers: the test draws the same samples and keeps, with probability
 * 1 - 1/A at least, every one that raises the best consensus to 3% of the
 * points or more.  So the consensus must be at least the reference's.
 * The one allowed exception is a reference consensus below 3%: no
 * all-inlier sample was drawn (28% of the runs at 80% outliers, 20000
 * samples), the reference's best is a model of a few outliers, and the
 * test drops such models (an error, or another such model, instead of a
 * camera that fits 6-10 points).  Over 400 sets (300 and 2000 points,
 * seeds 1-50, each fraction below) the consensus was the same, point for
 * point, in all but 6, each at 80% outliers and 2000 points, where the
 * reference's was a model of 6-10 points.
 */
static const double FRACS[] = { 0.3, 0.5, 0.7, 0.8 };

START_TEST(test_same_as_full_scoring)
{
	enum { N = 300 };
	double frac = FRACS[_i % 4];
	unsigned seed = 100 + (unsigned)_i;
	unsigned char is_out[N], m0[N], m1[N];
	cc_corr *p = planted(seed, N, frac, is_out);
	cci_ransac_stats s0, s1;
	cc_status e0 = ransac(p, N, seed, 0, m0, &s0);
	cc_status e1 = ransac(p, N, seed, 1, m1, &s1);
	size_t c0 = e0 == CC_OK ? count(m0, N) : 0;
	size_t c1 = e1 == CC_OK ? count(m1, N) : 0;

	ck_assert_msg(c0 >= c1 || c1 < CCI_SPRT_EPS_MIN * N,
	              "%.0f%% outliers, seed %u: consensus %zu, %zu without "
	              "the test", 100 * frac, seed, c0, c1);
	if (c0 == c1 && c1 >= CCI_SPRT_EPS_MIN * N)
		ck_assert_mem_eq(m0, m1, N);
	/* the corrected rule draws at least as many samples */
	if (c0 == c1)
		ck_assert_int_ge(s0.samples, s1.samples);
	free(p);
}
END_TEST

/*
 * 20000 points, 80% outliers: the planted inliers, every one and nothing
 * else, through cc_calibrate; and the test at work: a few point errors a
 * sample (the reference evaluates 20000), a few samples scored in full.
 * Seed 1 draws all-inlier samples (20000 samples find one with
 * probability 1 - exp(-20000 x 0.2^6) = 72%: the cap, design §8.4).
 */
START_TEST(test_planted_20000)
{
	enum { N = 20000 };
	unsigned char *is_out = malloc(N), *kept = malloc(N);
	cc_corr *p = planted(8, N, 0.8, is_out);
	cc_calib_opts o = cc_calib_default_opts();
	cc_calib *c = malloc(sizeof *c);
	cci_ransac_stats st;
	cc_error err;

	ck_assert_ptr_nonnull(c);
	o.ransac = 1;
	o.inliers = kept;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, N, &o, c, &err) == CC_OK, "%s", err.msg);
	for (int i = 0; i < N; i++)
		ck_assert_msg(kept[i] == !is_out[i], "point %d (%s) %s", i,
		              is_out[i] ? "outlier" : "inlier",
		              kept[i] ? "kept" : "rejected");
	ck_assert_int_eq(c->ransac_iterations, CC_RANSAC_MAX);
	ck_assert_int_eq(ransac(p, N, 1, 0, kept, &st), CC_OK);
	ck_assert_int_eq(st.samples, CC_RANSAC_MAX);
	ck_assert_int_lt(st.scored, 20);
	/* every point once for the mask, a few hundred a sample besides */
	ck_assert_int_lt(st.checks, 2 * N + 500L * st.samples);
	free(p), free(is_out), free(kept), free(c);
}
END_TEST

/* The same seed, the same samples, test draws, consensus and counts. */
START_TEST(test_deterministic)
{
	enum { N = 2000 };
	unsigned char is_out[N], m0[N], m1[N];
	cc_corr *p = planted(9, N, 0.6, is_out);
	cci_ransac_stats s0, s1;

	for (unsigned long seed = 1; seed <= 3; seed++) {
		ck_assert_int_eq(ransac(p, N, seed, 0, m0, &s0), CC_OK);
		ck_assert_int_eq(ransac(p, N, seed, 0, m1, &s1), CC_OK);
		ck_assert_mem_eq(m0, m1, N);
		ck_assert_int_eq(s0.samples, s1.samples);
		ck_assert_int_eq(s0.scored, s1.scored);
		ck_assert_int_eq(s0.checks, s1.checks);
		ck_assert(s0.delta == s1.delta);
	}
	free(p);
}
END_TEST

/*
 * 70% outliers: the stopping rule, corrected for the good samples the
 * test drops, still draws enough samples: ln(1e-3)/ln(1 - w^6) = 9473 at
 * w = 0.3 without the correction, and one all-inlier sample kept with
 * 99.9% confidence, so every seed finds the planted inliers (through
 * the refit loop, design §8.2).  RANSAC stops at the corrected count
 * for its own consensus, or at the sample that found it when that came
 * later.
 */
START_TEST(test_stopping_70)
{
	enum { N = 1000 };
	unsigned char is_out[N], kept[N];
	unsigned long seed = 1 + (unsigned long)_i;
	cc_corr *p = planted(200 + (unsigned)_i, N, 0.7, is_out);
	cc_calib_opts o = cc_calib_default_opts();
	cc_calib *c = malloc(sizeof *c);
	cci_ransac_stats st;
	double w, need;
	cc_error err;

	ck_assert_ptr_nonnull(c);
	ck_assert_int_eq(ransac(p, N, seed, 0, kept, &st), CC_OK);
	w = (double)count(kept, N) / N;
	need = ceil(log(1e-3) / log1p(-pow(w, 6) * (1 - 1 / CCI_SPRT_A)));
	ck_assert_int_ge(st.samples, (long)fmin(need, CC_RANSAC_MAX));
	ck_assert_int_gt(need, ceil(log(1e-3) / log1p(-pow(w, 6))));
	o.ransac = 1;
	o.seed = seed;
	o.inliers = kept;
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_calibrate(p, N, &o, c, &err) == CC_OK, "%s", err.msg);
	for (int i = 0; i < N; i++)
		ck_assert_msg(kept[i] == !is_out[i],
		              "seed %lu: point %d (%s) %s", seed, i, is_out[i] ? "outlier" : "inlier",
		              kept[i] ? "kept" : "rejected");
	free(p), free(c);
}
END_TEST

/* What the progress callback sees (camcal.h). */
typedef struct {
	long calls, last_done, last_total, bad;
} seen;

/*
 * A consensus of one face and a stray point or two does not determine a
 * camera: a box face of 60 points and 2 (or _i = 1: 30) points off it,
 * 0.2 px, through --ransac.  With 2 off the plane it is refused; with 30
 * it is the camera.  (cli.sh holds the case the plane-and-points check
 * was made for: 80 % outliers on the sample, whose consensus is a face
 * and 2 stray points.)
 */
START_TEST(test_plane_plus_two)
{
	size_t noff = _i ? 30 : 2, n = 60 + noff;
	tu_rng r;
	cc_camera cam;
	cc_corr *p = malloc(n * sizeof *p);
	cc_calib *c = malloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	tu_seed(&r, 4100 + (unsigned)_i);
	tu_camera(&r, 0, 1, &cam);
	ck_assert_int_eq(tu_points(&r, &cam, 1, n, 0.2, p), 0);
	for (size_t i = 0; i < 60; i++) { /* onto the face Z = -1 */
		double P[3], x[2];
		P[0] = p[i].X, P[1] = p[i].Y, P[2] = -1;
		ck_assert_int_eq(cc_project(&cam, P, x), CC_OK);
		p[i].Z = -1;
		p[i].x = x[0] + 0.2 * tu_gauss(&r), p[i].y = x[1] + 0.2 * tu_gauss(&r);
	}
	o.ransac = 1;
	memset(&err, 0, sizeof err);
	if (_i == 0) {
		ck_assert_int_eq(cc_calibrate(p, n, &o, c, &err), CC_ERR_DEGENERATE);
	} else {
		ck_assert_msg(cc_calibrate(p, n, &o, c, &err) == CC_OK, "%s",
		              err.msg);
	}
	free(p);
	free(c);
}
END_TEST

static void progress(void *ctx, long done, long total)
{
	seen *s = ctx;

	/* done grows, never past total; done == total only at the end */
	if (done < s->last_done || done > total || s->last_total == -1 ||
	    total > CC_RANSAC_MAX)
		s->bad++;
	if (done == total)
		s->last_total = -1;
	else
		s->last_total = total;
	s->last_done = done;
	s->calls++;
}

START_TEST(test_progress)
{
	enum { N = 2000 };
	unsigned char is_out[N], kept[N];
	cc_corr *p = planted(10, N, 0.8, is_out);
	cc_calib_opts o = cc_calib_default_opts();
	cc_calib *c = malloc(sizeof *c);
	seen s = { 0, 0, 0, 0 };

	ck_assert_ptr_nonnull(c);
	o.ransac = 1;
	o.inliers = kept;
	o.progress = progress;
	o.progress_ctx = &s;
	ck_assert_int_eq(cc_calibrate(p, N, &o, c, NULL), CC_OK);
	ck_assert_int_eq(s.bad, 0);
	ck_assert_int_eq(s.last_total, -1);
	ck_assert_int_eq(s.last_done, c->ransac_iterations);
	/* every 64 samples, and after each scored one: a few hundred */
	ck_assert_int_ge(s.calls, c->ransac_iterations / 64);
	ck_assert_int_le(s.calls, c->ransac_iterations / 64 + 200);
	/* a failure ends with done == total too; no RANSAC, no calls */
	s.calls = s.last_done = s.last_total = s.bad = 0;
	o.ransac_threshold = 1e-9;
	o.nonlinear = 0;
	ck_assert_int_eq(cc_calibrate(p, 50, &o, c, NULL), CC_ERR_DEGENERATE);
	ck_assert_int_eq(s.last_total, -1);
	ck_assert_int_eq(s.bad, 0);
	s.calls = 0;
	o.ransac = 0;
	(void)cc_calibrate(p, N, &o, c, NULL);
	ck_assert_int_eq(s.calls, 0);
	free(p), free(c);
}
END_TEST

static Suite *ransac_suite(void)
{
	Suite *s = suite_create("ransac");
	TCase *t = tcase_create("ransac");

	tcase_add_loop_test(t, test_same_as_full_scoring, 0, 24);
	tcase_add_test(t, test_planted_20000);
	tcase_add_loop_test(t, test_plane_plus_two, 0, 2);
	tcase_add_test(t, test_deterministic);
	tcase_add_loop_test(t, test_stopping_70, 0, 6);
	tcase_add_test(t, test_progress);
	tcase_set_timeout(t, 120);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(ransac_suite)

/*
 * test_nist.c - the Levenberg-Marquardt solver (src/lm.c) on the 27 NIST
 * StRD nonlinear regression problems, both starting points each.
 *
 * Accuracy is counted as NIST does, in log relative error (LRE): the
 * number of significant digits an estimate shares with the certified
 * value.  Data are read from tests/data/nist/ relative to the directory
 * the test runs in (the repository top), or from $CAMCAL_NIST_DIR.
 */
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camcal.h"
#include "nist.h"
#include "suite_main.h"

#define DATA_DIR "tests/data/nist/"
#define LRE_CAP 11.0   /* NIST certifies about 11 digits */
#define MIN_LRE 6.0    /* digits required of parameters and RSS */
#define MIN_SD_LRE 3.0 /* digits required of the standard deviations */
#define DERIV_TOL 1e-6 /* analytic vs central-difference derivatives */

/*
 * Runs the solver cannot do, with why.  A run on this list is reported,
 * not failed; one that then passes is reported as an unexpected pass so
 * the list can be shortened.
 */
typedef struct {
	const char *name;
	int start; /* 1 or 2 */
	const char *why;
} xfail;

static const xfail xfails[] = {
	/*
	 * Empty: every run passes.  BoxBOD from start 1 used to be here: its
	 * first steps pushed b2 to ~115, where 1 - exp(-b2 x) is 1 for every
	 * x and b2 has no effect (a plateau, SSE 9771.5).  The step bound
	 * (cc_lm_params.max_step) keeps it on course.
	 */
	{ NULL, 0, NULL }
};

/* ------------------------------------------------------------------ */
/* Helpers                                                             */

static const xfail *find_xfail(const char *name, int start)
{
	const xfail *x;

	for (x = xfails; x->name != NULL; x++)
		if (strcmp(x->name, name) == 0 && x->start == start)
			return x;
	return NULL;
}

/* Significant digits v shares with the certified c, in [0, LRE_CAP]. */
static double lre(double v, double c)
{
	double e, l;

	if (!isfinite(v))
		return 0.0;
	e = c != 0.0 ? fabs(v - c) / fabs(c) : fabs(v);
	if (e == 0.0)
		return LRE_CAP;
	l = -log10(e);
	return l <= 0.0 ? 0.0 : (l > LRE_CAP ? LRE_CAP : l);
}

static double min_lre(const double *v, const double *c, int k)
{
	double worst = LRE_CAP;
	int j;

	for (j = 0; j < k; j++) {
		double l = lre(v[j], c[j]);

		if (l < worst)
			worst = l;
	}
	return worst;
}

/* Load problem pi's file; fails the test when it cannot. */
static void load(int pi, nist_data *d)
{
	const nist_problem *p = &nist_problems[pi];
	const char *dir = getenv("CAMCAL_NIST_DIR");
	char path[1024], msg[512];
	size_t len;

	if (dir == NULL || *dir == '\0')
		dir = DATA_DIR;
	len = strlen(dir);
	snprintf(path, sizeof path, "%s%s%s.dat", dir,
	         dir[len - 1] == '/' ? "" : "/", p->name);
	ck_assert_msg(nist_load(path, p->nx, d, msg, sizeof msg) == 0,
	              "%s (run from the repository top, or set "
	              "CAMCAL_NIST_DIR)", msg);
	ck_assert_int_eq(d->k, p->k);
}

static const double *obs_x(const nist_data *d, int i)
{
	return d->x + (size_t)d->nx * (size_t)i;
}

/* ------------------------------------------------------------------ */
/* The files and the models                                            */

/* The parsed summary agrees with itself (NIST's own cross-checks). */
START_TEST(test_parse)
{
	const nist_problem *p = &nist_problems[_i];
	nist_data d;
	double rsd;

	load(_i, &d);
	ck_assert_int_eq(d.n, d.nobs);
	ck_assert_int_gt(d.n, d.k);
	/* Rat43's file says 9 degrees of freedom for 15 - 4 (README). */
	if (strcmp(p->name, "Rat43") != 0)
		ck_assert_int_eq(d.dof, d.n - d.k);
	rsd = sqrt(d.rss / (d.n - d.k));
	ck_assert_msg(fabs(rsd - d.rsd) <= 1e-9 * d.rsd,
	              "%s: residual sd %.10e, sqrt(RSS/(N-K)) %.10e", p->name,
	              d.rsd, rsd);
	nist_free(&d);
}
END_TEST

/* The model at the certified values reproduces the certified RSS. */
START_TEST(test_model_rss)
{
	const nist_problem *p = &nist_problems[_i];
	nist_data d;
	double rss;

	load(_i, &d);
	rss = nist_rss(p, &d, d.cert);
	if (strcmp(p->name, "Lanczos1") == 0)
		/* Certified 1.43e-25 is out of reach from 11 printed digits;
		 * the printed values give about 4e-21 (README). */
		ck_assert_msg(rss < 1e-20, "Lanczos1: RSS %.3e", rss);
	else
		ck_assert_msg(fabs(rss - d.rss) <= 1e-9 * d.rss,
		              "%s: RSS %.10e at the certified values, "
		              "certified %.10e", p->name, rss, d.rss);
	nist_free(&d);
}
END_TEST

/*
 * Worst disagreement (beyond rounding noise) between the analytic and a
 * central-difference derivative d f / d b_j at b, over all observations,
 * relative to the column's largest derivative (single entries can be near 0 by
 * cancellation, a column cannot unless the parameter has no effect).
 */
static double deriv_err(const nist_problem *p, const nist_data *d,
                        const double *b, int j)
{
	double bp[NIST_MAX_K], bm[NIST_MAX_K], g[NIST_MAX_K];
	double h = cbrt(DBL_EPSILON) * (b[j] != 0.0 ? fabs(b[j]) : 1.0);
	double maxg = 0.0, maxe = 0.0, maxf = 0.0;
	int i;

	memcpy(bp, b, sizeof bp);
	memcpy(bm, b, sizeof bm);
	bp[j] += h;
	bm[j] -= h;
	for (i = 0; i < d->n; i++) {
		double num = (p->f(bp, obs_x(d, i), NULL)
		              - p->f(bm, obs_x(d, i), NULL)) / (bp[j] - bm[j]);
		double f = p->f(b, obs_x(d, i), g);

		ck_assert_msg(f == p->f(b, obs_x(d, i), NULL),
		              "%s: value depends on grad", p->name);
		maxg = fmax(maxg, fmax(fabs(g[j]), fabs(num)));
		maxe = fmax(maxe, fabs(g[j] - num));
		maxf = fmax(maxf, fabs(f));
	}
	/*
	 * A central difference cannot resolve better than the rounding of
	 * f over the step, ~eps |f| / h.  That matters where a column is
	 * tiny against f (MGH17's b5 at start 1, exp(-20) at the first
	 * x > 0), so it is allowed for on top of the relative tolerance.
	 */
	maxe = fmax(0.0, maxe - 64.0 * DBL_EPSILON * maxf / h);
	return maxg > 0.0 ? maxe / maxg : 0.0;
}

static void check_derivs(const nist_problem *p, const nist_data *d,
                         const double *b, const char *where)
{
	int j;

	for (j = 0; j < p->k; j++) {
		double e = deriv_err(p, d, b, j);

		ck_assert_msg(e <= DERIV_TOL,
		              "%s at %s: d f / d b%d off by %.2e (relative)",
		              p->name, where, j + 1, e);
	}
}

START_TEST(test_derivatives)
{
	const nist_problem *p = &nist_problems[_i];
	nist_data d;

	load(_i, &d);
	check_derivs(p, &d, d.cert, "the certified values");
	check_derivs(p, &d, d.start[0], "start 1");
	nist_free(&d);
}
END_TEST

/* ------------------------------------------------------------------ */
/* The solver                                                          */

typedef struct {
	const nist_problem *p;
	const nist_data *d;
} fit_ctx;

/* r_i = y_i - f(b, x_i); J = dr/db = -df/db, column-major. */
static int residual(const double *b, double *r, double *J, void *ctx)
{
	const fit_ctx *c = ctx;
	int m = c->d->n, i, j;
	double g[NIST_MAX_K];

	for (i = 0; i < m; i++) {
		double f = c->p->f(b, obs_x(c->d, i), J ? g : NULL);

		r[i] = nist_response(c->p, c->d->y[i]) - f;
		if (!isfinite(r[i]))
			return 1; /* outside the model's domain */
		for (j = 0; J != NULL && j < c->p->k; j++)
			J[i + (size_t)m * j] = -g[j];
	}
	return 0;
}

/*
 * Solver settings.  max_iter: MGH17 from start 1 takes ~580 trial steps,
 * Bennett5 ~300, MGH10 ~7700, well past the default 200.  Tolerances: with the
 * defaults (xtol 1e-10, ftol 1e-14) every run off the xfail list passes,
 * but ENSO stops at 6.2 digits - where the SSE is flat a relative SSE change
 * of 1e-14 still leaves the weakly determined b8 moving in its 7th
 * digit - and several others at 7-8.  xtol 1e-15 and ftol 1e-16 (a few
 * units of rounding) cost ~10 extra steps and lift ENSO to 7.1 and most
 * runs to 8-11 digits, so the 6-digit bar is not met by a hair.
 * gtol stays at its default: 1e-15 gained nothing that matters.
 */
static cc_lm_params test_params(void)
{
	cc_lm_params par = cc_lm_default_params();

	/*
	 * MGH10 from start 1: nearly every step is accepted but short, the
	 * solver crawling down the curved valley b1 exp(b2/(x+b3)) with b1
	 * falling to ~1e-51 and climbing back; it reaches the certified point
	 * after ~7700 trial steps (16 data points: milliseconds).
	 */
	par.max_iter = 20000;
	par.xtol = 1e-15;
	par.ftol = 1e-16;
	return par;
}

/* What one run reached. */
typedef struct {
	cc_lm_info info;
	double lre_b, lre_rss, lre_sd; /* lre_sd < 0: no covariance */
	double rss;
} run_result;

static void run_one(const nist_problem *p, const nist_data *d, int s,
                    run_result *res)
{
	fit_ctx ctx = { p, d };
	cc_lm_problem pb = { p->k, d->n, residual, NULL, &ctx, 0, 0 };
	cc_lm_params par = test_params();
	double b[NIST_MAX_K], cov[NIST_MAX_K * NIST_MAX_K], sd[NIST_MAX_K];
	int j;

	memcpy(b, d->start[s], sizeof b);
	ck_assert_int_eq(cc_lm_solve(&pb, b, &par, NULL, cov, &res->info),
	                 CC_OK);
	res->lre_b = min_lre(b, d->cert, p->k);
	res->rss = nist_rss(p, d, b);
	/* info.sse must describe the returned point, converged or not. */
	ck_assert_msg(fabs(res->info.sse - res->rss) <= 1e-12 * res->rss,
	              "%s start %d: info.sse %.15e, SSE at the returned "
	              "point %.15e", p->name, s + 1, res->info.sse, res->rss);
	res->lre_rss = lre(res->rss, d->rss);
	res->lre_sd = -1.0;
	if (res->info.cov_ok) {
		for (j = 0; j < p->k; j++)
			sd[j] = sqrt(cov[j + p->k * j]);
		res->lre_sd = min_lre(sd, d->cert_sd, p->k);
	}
}

/*
 * Parameters to 6 digits, RSS to 6 and standard deviations to 3.
 * Lanczos1's certified RSS (1.43e-25) is below what double precision
 * reproduces from the printed parameters (README), and its standard
 * deviations scale with sqrt(RSS), so only its parameters are tested; the
 * solver still gets its RSS and deviations to about 3 digits.
 */
static int run_passes(const nist_problem *p, const run_result *r)
{
	int lanczos1 = strcmp(p->name, "Lanczos1") == 0;
	int rss_ok = lanczos1 || r->lre_rss >= MIN_LRE;
	int sd_ok = lanczos1 || r->lre_sd >= MIN_SD_LRE;

	return r->info.converged && r->lre_b >= MIN_LRE && rss_ok && sd_ok;
}

/* Runs once, in the parent, before the solve case's rows. */
static void print_header(void)
{
	printf("%-9s %5s %4s %-17s %6s %6s %6s %5s  %s\n", "problem",
	       "start", "conv", "reason", "LRE_b", "LRE_ss", "LRE_sd",
	       "iter", "note");
	fflush(stdout);
}

static void print_row(const nist_problem *p, int s, const run_result *r,
                      const char *note, const char *why)
{
	char sd[16];

	if (r->lre_sd < 0.0)
		snprintf(sd, sizeof sd, "-");
	else
		snprintf(sd, sizeof sd, "%.1f", r->lre_sd);
	printf("%-9s %5d %4s %-17s %6.1f %6.1f %6s %5d  %s %s\n", p->name,
	       s + 1, r->info.converged ? "yes" : "no",
	       cc_lm_reason_str(r->info.reason), r->lre_b, r->lre_rss, sd,
	       r->info.iterations, note, why);
	/* Rows come from forked children; flush before the child exits. */
	fflush(stdout);
}

/* An unexpected pass is news (shorten the list), not a failure. */
static const char *run_note(const xfail *x, int ok)
{
	if (x == NULL)
		return ok ? "" : "FAIL";
	return ok ? "UNEXPECTED PASS (on the xfail list)" : "expected failure:";
}

START_TEST(test_solve)
{
	const nist_problem *p = &nist_problems[_i];
	nist_data d;
	int s, bad = 0;

	load(_i, &d);
	for (s = 0; s < 2; s++) {
		const xfail *x = find_xfail(p->name, s + 1);
		run_result r;
		int ok;

		run_one(p, &d, s, &r);
		ok = run_passes(p, &r);
		print_row(p, s, &r, run_note(x, ok), x && !ok ? x->why : "");
		if (!ok && x == NULL)
			bad |= 1 << s;
	}
	nist_free(&d);
	ck_assert_msg(bad == 0, "%s: start(s) %s%s failed", p->name,
	              bad & 1 ? "1 " : "", bad & 2 ? "2" : "");
}
END_TEST

/* ------------------------------------------------------------------ */

static Suite *nist_suite(void)
{
	Suite *s = suite_create("nist");
	TCase *files = tcase_create("files");
	TCase *models = tcase_create("models");
	TCase *solve = tcase_create("solve");

	tcase_add_loop_test(files, test_parse, 0, NIST_NPROBLEMS);
	tcase_add_loop_test(models, test_model_rss, 0, NIST_NPROBLEMS);
	tcase_add_loop_test(models, test_derivatives, 0, NIST_NPROBLEMS);
	tcase_add_loop_test(solve, test_solve, 0, NIST_NPROBLEMS);
	tcase_add_unchecked_fixture(solve, print_header, NULL);
	tcase_set_timeout(solve, 60);
	suite_add_tcase(s, files);
	suite_add_tcase(s, models);
	suite_add_tcase(s, solve);
	return s;
}

SUITE_MAIN(nist_suite)

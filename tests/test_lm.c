/*
 * test_lm.c - the generic LM solver beyond the NIST exam: both problem
 * forms, stopping reasons, covariance, failure reporting.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "suite_main.h"

/* Rosenbrock as least squares: r = (10 (p1 - p0^2), 1 - p0). */
static int rosen(const double *p, double *r, double *J, void *ctx)
{
	(void)ctx;
	r[0] = 10 * (p[1] - p[0] * p[0]);
	r[1] = 1 - p[0];
	if (J) {
		J[0] = -20 * p[0], J[1] = -1;
		J[2] = 10, J[3] = 0;
	}
	return 0;
}

/* The same problem in normal-equation form. */
static int rosen_normal(const double *p, double *sse, double *JtJ,
                        double *Jtr, void *ctx)
{
	double r[2], J[4];

	rosen(p, r, J, ctx);
	*sse = r[0] * r[0] + r[1] * r[1];
	if (JtJ) {
		for (int a = 0; a < 2; a++) {
			Jtr[a] += J[2 * a] * r[0] + J[2 * a + 1] * r[1];
			for (int b = 0; b < 2; b++)
				JtJ[a + 2 * b] += J[2 * a] * J[2 * b] +
				                  J[2 * a + 1] * J[2 * b + 1];
		}
	}
	return 0;
}

START_TEST(test_rosenbrock_both_forms)
{
	cc_lm_problem dense = { 2, 2, rosen, NULL, NULL, 0, 0 };
	cc_lm_problem normal = { 2, 2, NULL, rosen_normal, NULL, 0, 0 };
	double p[2] = { -1.2, 1 }, q[2] = { -1.2, 1 };
	cc_lm_info a, b;

	ck_assert_int_eq(cc_lm_solve(&dense, p, NULL, NULL, NULL, &a), CC_OK);
	ck_assert_int_eq(cc_lm_solve(&normal, q, NULL, NULL, NULL, &b), CC_OK);
	ck_assert(a.converged && b.converged);
	ck_assert_double_eq_tol(p[0], 1, 1e-10);
	ck_assert_double_eq_tol(p[1], 1, 1e-10);
	ck_assert_double_eq_tol(q[0], 1, 1e-10);
	ck_assert_double_eq_tol(q[1], 1, 1e-10);
	ck_assert_double_le(a.sse, a.sse0);
}
END_TEST

/*
 * Straight-line regression y = b0 + b1 x: one step is exact, and the
 * covariance must equal sigma^2 (X^T X)^-1 in closed form.
 */
typedef struct {
	double x[20], y[20];
} line_data;

static int line(const double *p, double *r, double *J, void *ctx)
{
	const line_data *d = ctx;

	for (int i = 0; i < 20; i++) {
		r[i] = d->y[i] - (p[0] + p[1] * d->x[i]);
		if (J) {
			J[i] = -1;
			J[i + 20] = -d->x[i];
		}
	}
	return 0;
}

START_TEST(test_line_covariance)
{
	line_data d;
	tu_rng r;
	double p[2] = { 0, 0 }, cov[4], sx = 0, sxx = 0, det, s2;
	cc_lm_problem pb = { 2, 20, line, NULL, &d, 0, 0 };
	cc_lm_info info;

	tu_seed(&r, 4);
	for (int i = 0; i < 20; i++) {
		d.x[i] = i;
		d.y[i] = 3 + 0.5 * i + 0.1 * tu_gauss(&r);
		sx += d.x[i];
		sxx += d.x[i] * d.x[i];
	}
	ck_assert_int_eq(cc_lm_solve(&pb, p, NULL, NULL, cov, &info), CC_OK);
	ck_assert(info.converged && info.cov_ok);
	s2 = info.sse / 18;
	det = 20 * sxx - sx * sx;
	ck_assert_double_eq_tol(cov[0], s2 * sxx / det, 1e-12 * cov[0]);
	ck_assert_double_eq_tol(cov[3], s2 * 20 / det, 1e-12 * cov[3]);
	ck_assert_double_eq_tol(cov[1], -s2 * sx / det, 1e-12 * fabs(cov[1]));
}
END_TEST

/* An iteration cap reached is reported, not called convergence. */
START_TEST(test_max_iter)
{
	cc_lm_problem pb = { 2, 2, rosen, NULL, NULL, 0, 0 };
	cc_lm_params par = cc_lm_default_params();
	double p[2] = { -1.2, 1 };
	cc_lm_info info;

	par.max_iter = 3;
	ck_assert_int_eq(cc_lm_solve(&pb, p, &par, NULL, NULL, &info), CC_OK);
	ck_assert(!info.converged);
	ck_assert_int_eq(info.reason, CC_LM_MAX_ITER);
	ck_assert_int_eq(info.iterations, 3);
	ck_assert_str_eq(cc_lm_reason_str(info.reason), "max_iterations");
}
END_TEST

static int fails(const double *p, double *r, double *J, void *ctx)
{
	(void)p, (void)r, (void)J, (void)ctx;
	return -1;
}

/* Outside the model's domain past x = 0.5: steps there are rejected. */
static int domain(const double *p, double *r, double *J, void *ctx)
{
	(void)ctx;
	if (p[0] > 0.5)
		return -1;
	r[0] = p[0] - 2;
	r[1] = 0.1 * (p[0] - 2);
	if (J)
		J[0] = 1, J[1] = 0.1;
	return 0;
}

START_TEST(test_failures)
{
	cc_lm_problem bad = { 1, 2, fails, NULL, NULL, 0, 0 };
	cc_lm_problem dom = { 1, 2, domain, NULL, NULL, 0, 0 };
	cc_lm_problem inval = { 3, 2, rosen, NULL, NULL, 0, 0 };
	double p[3] = { 0, 0, 0 };
	cc_lm_info info;

	ck_assert_int_eq(cc_lm_solve(&bad, p, NULL, NULL, NULL, &info), CC_OK);
	ck_assert_int_eq(info.reason, CC_LM_BAD_START);
	ck_assert(!info.converged);
	/* the minimum is outside the domain: the solver must stop at its
	   edge without ever accepting a point outside */
	p[0] = 0;
	ck_assert_int_eq(cc_lm_solve(&dom, p, NULL, NULL, NULL, &info), CC_OK);
	ck_assert_double_le(p[0], 0.5);
	ck_assert_int_eq(cc_lm_solve(&inval, p, NULL, NULL, NULL, &info),
	                 CC_ERR_INVAL);
	ck_assert_uint_eq(cc_lm_worksize(&inval), 0);
}
END_TEST

/* A caller-owned workspace gives the same answer as the solver's own. */
START_TEST(test_workspace)
{
	cc_lm_problem pb = { 2, 2, rosen, NULL, NULL, 0, 0 };
	double p[2] = { -1.2, 1 }, q[2] = { -1.2, 1 };
	size_t sz = cc_lm_worksize(&pb);
	double *w = malloc(sz);
	cc_lm_info a, b;

	ck_assert_uint_gt(sz, 0);
	cc_lm_solve(&pb, p, NULL, w, NULL, &a);
	cc_lm_solve(&pb, q, NULL, NULL, NULL, &b);
	ck_assert(p[0] == q[0] && p[1] == q[1]);
	ck_assert_int_eq(a.iterations, b.iterations);
	free(w);
}
END_TEST

/*
 * An arrow-structured problem: two shared parameters (s0, s1) and three
 * per group, r = y - exp(s0 x) (c0 + c1 x + c2 x^2) - s1 * x.
 */
enum { GROUPS = 5, PER = 12 };

static int arrow_normal(const double *p, double *sse, double *JtJ,
                        double *Jtr, void *ctx)
{
	int n = 2 + 3 * GROUPS;
	double s = 0;

	(void)ctx;
	for (int g = 0; g < GROUPS; g++)
		for (int i = 0; i < PER; i++) {
			double x = 0.1 * i, e = exp(p[0] * x), J[17] = { 0 };
			const double *c = p + 2 + 3 * g;
			double poly = c[0] + c[1] * x + c[2] * x * x;
			double y = exp(0.3 * x) * (g + 1 + 0.5 * x - 0.2 * g * x * x) +
			           0.7 * x + 0.01 * sin(13.0 * i + g);
			double r = y - e * poly - p[1] * x;
			s += r * r;
			if (!JtJ)
				continue;
			J[0] = -x * e * poly, J[1] = -x;
			J[2 + 3 * g] = -e, J[3 + 3 * g] = -e * x;
			J[4 + 3 * g] = -e * x * x;
			for (int a = 0; a < n; a++) {
				Jtr[a] += J[a] * r;
				for (int b = 0; b < n; b++)
					JtJ[a + n * b] += J[a] * J[b];
			}
		}
	*sse = s;
	return 0;
}

/* The Schur-complement step gives the dense solution. */
START_TEST(test_arrow_equals_dense)
{
	enum { N = 2 + 3 * GROUPS };
	cc_lm_problem dense = { N, GROUPS * PER, NULL, arrow_normal, NULL, 0, 0 };
	cc_lm_problem arr = { N, GROUPS * PER, NULL, arrow_normal, NULL, 2, 3 };
	double p[N] = { 0 }, q[N] = { 0 }, cp[N * N], cq[N * N];
	cc_lm_info a, b;

	ck_assert_int_eq(cc_lm_solve(&dense, p, NULL, NULL, cp, &a), CC_OK);
	ck_assert_int_eq(cc_lm_solve(&arr, q, NULL, NULL, cq, &b), CC_OK);
	ck_assert(a.converged && b.converged);
	for (int j = 0; j < N; j++)
		ck_assert_double_eq_tol(p[j], q[j], 1e-9 * (fabs(p[j]) + 1));
	/* the shared block of the covariance, the rest left zero */
	for (int j = 0; j < N; j++)
		for (int i = 0; i < N; i++) {
			if (i < 2 && j < 2)
				ck_assert_double_eq_tol(cq[i + N * j], cp[i + N * j],
				                        1e-6 * fabs(cp[i + N * j]));
			else
				ck_assert(cq[i + N * j] == 0);
		}
}
END_TEST

static Suite *lm_suite(void)
{
	Suite *s = suite_create("lm");
	TCase *t = tcase_create("lm");

	tcase_add_test(t, test_rosenbrock_both_forms);
	tcase_add_test(t, test_line_covariance);
	tcase_add_test(t, test_max_iter);
	tcase_add_test(t, test_failures);
	tcase_add_test(t, test_workspace);
	tcase_add_test(t, test_arrow_equals_dense);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(lm_suite)

/*
 * lm.c - a generic Levenberg-Marquardt least-squares solver.
 *
 * Minimises sum r(p)^2.  The damped step solves
 *     (J^T J + mu D^2) dp = -J^T r
 * with Marquardt's scaling D = max over iterations of the column norms of J
 * (as MINPACK's lmder does), which makes the solver invariant to the units
 * of the parameters.  The damping follows Nielsen's rule (Madsen, Nielsen
 * and Tingleff, "Methods for non-linear least squares problems", 2004):
 * on a successful step mu *= max(1/3, 1 - (2 rho - 1)^3), on a failed one
 * mu *= nu, nu *= 2.
 *
 * Two problem forms share the iteration:
 *   dense:  the caller fills J (m x n); the step comes from a QR of J and
 *           a QR of the small augmented system [R; sqrt(mu) D], so the
 *           conditioning of J is never squared (the hard NIST problems
 *           need this);
 *   normal: the caller accumulates J^T J and J^T r itself (no stored J,
 *           memory independent of m); the step is a Cholesky solve.
 *
 * All memory is one workspace sized up front, LAPACK's included (the
 * _work variants of LAPACKE); the loop allocates nothing.
 */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "internal.h"
#include "lm.h"

typedef struct {
	const cc_lm_problem *pb;
	int n, m, dense;
	double *pnew, *dp, *D, *g, *A, *F;
	double *A2, *g2; /* normal form: the trial point's A and g */
	/* dense only */
	double *r, *rnew, *J, *tau, *qtr, *aug, *rhs, *tau2;
	double *lwork; /* LAPACK's workspace, nlwork doubles; dlansy's too */
	int nlwork;
} lm_ws;

cc_lm_params cc_lm_default_params(void)
{
	cc_lm_params p;

	p.max_iter = 200;
	p.xtol = 1e-10;
	p.ftol = 1e-14;
	p.gtol = 1e-12;
	p.tau = 1e-3;
	p.max_step = 10;
	return p;
}

const char *cc_lm_reason_str(cc_lm_reason r)
{
	switch (r) {
	case CC_LM_SMALL_STEP: return "small_step";
	case CC_LM_SMALL_COST_CHANGE: return "small_cost_change";
	case CC_LM_SMALL_GRADIENT: return "small_gradient";
	case CC_LM_ZERO_RESIDUAL: return "zero_residual";
	case CC_LM_MAX_ITER: return "max_iterations";
	case CC_LM_NO_PROGRESS: return "no_progress";
	case CC_LM_BAD_START: return "bad_start";
	case CC_LM_NUMERIC: return "numerical_failure";
	}
	return "unknown";
}

/*
 * LAPACK's workspace for the dense form's QRs (optimal sizes, queried),
 * at least n for dlansy.
 */
static int lapack_work(int n, int m, int dense)
{
	double q[4] = { 0 }, a = 0, t = 0;
	int lw = n;

	if (!dense)
		return lw;
	LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, m, n, &a, m, &t, &q[0], -1);
	LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', 'T', m, 1, n, &a, m, &t, &a,
	                    m, &q[1], -1);
	LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, 2 * n, n, &a, 2 * n, &t, &q[2],
	                    -1);
	LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', 'T', 2 * n, 1, n, &a, 2 * n,
	                    &t, &a, 2 * n, &q[3], -1);
	for (int i = 0; i < 4; i++)
		if (q[i] > lw && q[i] < 1e9)
			lw = (int)q[i];
	return lw;
}

/*
 * The workspace in doubles, or 0 when its bytes do not fit in size_t:
 * J's m x n alone passes 2^32 bytes on a 32-bit system at m n = 2^29, and
 * 2 n^2 passes 2^64 at n = 2^30 anywhere.  (4n and 2m fit: n <= INT_MAX/2
 * and m <= INT_MAX.)
 */
static size_t ws_doubles(int n, int m, int dense, int nlwork)
{
	size_t nn, d = 0;

	if (cci_mul_size((size_t)n, (size_t)n, &nn) ||
	    cci_add_size(&d, 4 * (size_t)n) || cci_add_size(&d, nn) ||
	    cci_add_size(&d, nn) || cci_add_size(&d, (size_t)nlwork))
		return 0;
	if (dense) {
		size_t mn, n5;
		if (cci_mul_size((size_t)m, (size_t)n, &mn) ||
		    cci_mul_size(5, (size_t)n, &n5) ||
		    cci_add_size(&d, 2 * (size_t)m) || cci_add_size(&d, mn) ||
		    cci_add_size(&d, n5) || cci_add_size(&d, nn) ||
		    cci_add_size(&d, nn))
			return 0;
	} else if (cci_add_size(&d, nn) || cci_add_size(&d, (size_t)n)) {
		return 0; /* the trial point's normal equations */
	}
	return d <= SIZE_MAX / sizeof(double) ? d : 0;
}

/* The arrow structure is one the solver can use, or absent. */
static int arrow_valid(const cc_lm_problem *pb)
{
	if (pb->arrow_block == 0 && pb->arrow_shared == 0)
		return 1;
	return pb->normal != NULL && pb->arrow_block > 0 &&
	       pb->arrow_shared >= 0 && pb->arrow_shared < pb->n &&
	       (pb->n - pb->arrow_shared) % pb->arrow_block == 0;
}

/* n <= INT_MAX / 2: the dense form's 2n x n augmented system has an int
   leading dimension (LAPACK's) */
static int problem_valid(const cc_lm_problem *pb)
{
	return pb != NULL && pb->n > 0 && pb->n <= INT_MAX / 2 &&
	       pb->m >= pb->n &&
	       (pb->residual == NULL) != (pb->normal == NULL) &&
	       arrow_valid(pb);
}

size_t cc_lm_worksize(const cc_lm_problem *pb)
{
	int dense;
	size_t d;

	if (!problem_valid(pb))
		return 0;
	dense = pb->residual != NULL;
	d = ws_doubles(pb->n, pb->m, dense, lapack_work(pb->n, pb->m, dense));
	return d * sizeof(double);
}

static void ws_carve(lm_ws *w, const cc_lm_problem *pb, double *base)
{
	size_t n = (size_t)pb->n, m = (size_t)pb->m, nn = n * n;

	w->pb = pb;
	w->n = pb->n;
	w->m = pb->m;
	w->dense = pb->residual != NULL;
	w->nlwork = lapack_work(pb->n, pb->m, w->dense);
	w->pnew = base, base += n;
	w->dp = base, base += n;
	w->D = base, base += n;
	w->g = base, base += n;
	w->A = base, base += nn;
	w->F = base, base += nn;
	w->lwork = base, base += (size_t)w->nlwork;
	if (!w->dense) {
		w->A2 = base, base += nn;
		w->g2 = base;
		return;
	}
	w->r = base, base += m;
	w->rnew = base, base += m;
	w->J = base, base += m * n;
	w->tau = base, base += n;
	w->qtr = base, base += n;
	w->rhs = base, base += 2 * n;
	w->tau2 = base, base += n;
	w->aug = base; /* 2n x n */
}

/* Cholesky of the upper triangle, and the solve with its factor. */
static int potrf(int n, double *a, int lda)
{
	return LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'U', n, a, lda);
}

static int potrs(int n, int nrhs, const double *a, int lda, double *b,
                 int ldb)
{
	return LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'U', n, nrhs, a, lda, b,
	                           ldb);
}

static double sumsq(const double *v, int n)
{
	double s = 0;

	for (int i = 0; i < n; i++)
		s += v[i] * v[i];
	return s;
}

/* SSE at p; returns 0 on success. */
static int eval_sse(lm_ws *w, const double *p, double *r, double *sse)
{
	if (w->dense) {
		if (w->pb->residual(p, r, NULL, w->pb->ctx) != 0)
			return 1;
		*sse = sumsq(r, w->m);
	} else if (w->pb->normal(p, sse, NULL, NULL, w->pb->ctx) != 0) {
		return 1;
	}
	return isfinite(*sse) ? 0 : 1;
}

static int arrow(const lm_ws *w)
{
	const cc_lm_problem *pb = w->pb;

	/* two blocks at least: the elimination's scratch lives in F */
	return !w->dense && pb->arrow_block > 0 && pb->arrow_shared >= 0 &&
	       w->n - pb->arrow_shared >= 2 * pb->arrow_block &&
	       (w->n - pb->arrow_shared) % pb->arrow_block == 0;
}

/*
 * Zero the normal matrix a before the callback accumulates into it.  With
 * arrow structure only the shared rows and columns and the diagonal
 * blocks: the rest was zeroed once (cci_lm_solve) and the callback never
 * writes there, and at a thousand views the rest is 99% of the matrix.
 */
static void clear_normal(const lm_ws *w, double *a)
{
	int n = w->n, ns = w->pb->arrow_shared, b = w->pb->arrow_block;

	if (!arrow(w)) {
		memset(a, 0, sizeof(double) * (size_t)n * (size_t)n);
		return;
	}
	memset(a, 0, sizeof(double) * (size_t)n * (size_t)ns);
	for (int o = ns; o < n; o += b)
		for (int j = o; j < o + b; j++) {
			memset(&CM(a, n, 0, j), 0, sizeof(double) * (size_t)ns);
			memset(&CM(a, n, o, j), 0, sizeof(double) * (size_t)b);
		}
}

/*
 * Linearise at p: g = J^T r, diag(A) (and A itself in normal form; in
 * dense form the QR of J is kept in w->J / w->tau with qtr = Q^T r).
 */
static int linearise(lm_ws *w, const double *p, double *sse)
{
	int n = w->n, m = w->m;

	if (!w->dense) {
		clear_normal(w, w->A);
		memset(w->g, 0, sizeof(double) * (size_t)n);
		if (w->pb->normal(p, sse, w->A, w->g, w->pb->ctx) != 0)
			return 1;
		return isfinite(*sse) ? 0 : 1;
	}
	if (w->pb->residual(p, w->r, w->J, w->pb->ctx) != 0)
		return 1;
	*sse = sumsq(w->r, m);
	for (size_t i = 0; i < (size_t)m * (size_t)n; i++)
		if (!isfinite(w->J[i]))
			return 1;
	memcpy(w->rnew, w->r, sizeof(double) * (size_t)m);
	if (LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, m, n, w->J, m, w->tau,
	                        w->lwork, w->nlwork) != 0 ||
	    LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', 'T', m, 1, n, w->J, m,
	                        w->tau, w->rnew, m, w->lwork, w->nlwork) != 0)
		return 1;
	memcpy(w->qtr, w->rnew, sizeof(double) * (size_t)n);
	/* g = R^T qtr and A = R^T R (only used for its diagonal and dp^T A dp) */
	for (int j = 0; j < n; j++) {
		double s = 0;
		for (int i = 0; i <= j; i++)
			s += CM(w->J, m, i, j) * w->qtr[i];
		w->g[j] = s;
	}
	for (int j = 0; j < n; j++)
		for (int k = 0; k < n; k++) {
			double s = 0;
			int top = j < k ? j : k;
			for (int i = 0; i <= top; i++)
				s += CM(w->J, m, i, j) * CM(w->J, m, i, k);
			CM(w->A, n, j, k) = s;
		}
	return isfinite(*sse) ? 0 : 1;
}

/*
 * Eliminate the diagonal blocks of (A + mu D^2): S = U - sum W_k V_k^-1
 * W_k^T into w->F (ns x ns, leading dimension n), and the reduced right
 * side -g_s + sum W_k V_k^-1 g_k into w->dp.  The factor of each V_k and
 * V_k^-1 W_k^T are kept in the rest of F for the back substitution.
 */
static int schur_reduce(lm_ws *w, double mu)
{
	int n = w->n, ns = w->pb->arrow_shared, b = w->pb->arrow_block;
	double *Vk = w->F + (size_t)n * ns, *X = Vk + b * b;

	for (int i = 0; i < ns; i++) {
		for (int j = 0; j < ns; j++)
			CM(w->F, n, i, j) = CM(w->A, n, i, j);
		CM(w->F, n, i, i) += mu * w->D[i] * w->D[i];
		w->dp[i] = -w->g[i];
	}
	for (int o = ns; o < n; o += b) {
		for (int i = 0; i < b; i++) {
			for (int j = 0; j < b; j++)
				Vk[i + b * j] = CM(w->A, n, o + i, o + j);
			Vk[i + b * i] += mu * w->D[o + i] * w->D[o + i];
			for (int j = 0; j < ns; j++)
				X[i + b * j] = CM(w->A, n, o + i, j); /* W_k^T */
			X[i + b * ns] = w->g[o + i];
		}
		if (potrf(b, Vk, b) != 0 || potrs(b, ns + 1, Vk, b, X, b) != 0)
			return 1;
		/* S -= W_k (V_k^-1 W_k^T); rhs += W_k V_k^-1 g_k */
		for (int i = 0; i < ns; i++) {
			for (int j = 0; j < ns; j++) {
				double s = 0;
				for (int q = 0; q < b; q++)
					s += CM(w->A, n, o + q, i) * X[q + b * j];
				CM(w->F, n, i, j) -= s;
			}
			for (int q = 0; q < b; q++)
				w->dp[i] += CM(w->A, n, o + q, i) * X[q + b * ns];
		}
	}
	return 0;
}

/* Arrow-structured step: reduce, solve for the shared part, back-solve. */
static int solve_arrow(lm_ws *w, double mu)
{
	int n = w->n, ns = w->pb->arrow_shared, b = w->pb->arrow_block;
	double *Vk = w->F + (size_t)n * ns, *y = Vk + b * b;

	if (schur_reduce(w, mu) != 0)
		return 1;
	if (ns > 0 && (potrf(ns, w->F, n) != 0 ||
	               potrs(ns, 1, w->F, n, w->dp, n) != 0))
		return 1;
	for (int o = ns; o < n; o += b) {
		/* V_k dp_k = -g_k - W_k^T dp_s, V_k refactored (cheap: b = 6) */
		for (int i = 0; i < b; i++) {
			double s = -w->g[o + i];
			for (int j = 0; j < b; j++)
				Vk[i + b * j] = CM(w->A, n, o + i, o + j);
			Vk[i + b * i] += mu * w->D[o + i] * w->D[o + i];
			for (int j = 0; j < ns; j++)
				s -= CM(w->A, n, o + i, j) * w->dp[j];
			y[i] = s;
		}
		if (potrf(b, Vk, b) != 0 || potrs(b, 1, Vk, b, y, b) != 0)
			return 1;
		memcpy(w->dp + o, y, sizeof(double) * (size_t)b);
	}
	return 0;
}

/* Solve (A + mu D^2) dp = -g; returns 0 on success. */
static int solve_step(lm_ws *w, double mu)
{
	int n = w->n, m = w->m;
	double smu = sqrt(mu);

	if (arrow(w))
		return solve_arrow(w, mu);
	if (!w->dense) {
		memcpy(w->F, w->A, sizeof(double) * (size_t)n * (size_t)n);
		for (int j = 0; j < n; j++) {
			CM(w->F, n, j, j) += mu * w->D[j] * w->D[j];
			w->dp[j] = -w->g[j];
		}
		if (potrf(n, w->F, n) != 0)
			return 1;
		return potrs(n, 1, w->F, n, w->dp, n) != 0;
	}
	/* min || [R; sqrt(mu) D] dp + [qtr; 0] || by a QR of the 2n x n stack */
	memset(w->aug, 0, sizeof(double) * 2 * (size_t)n * (size_t)n);
	for (int j = 0; j < n; j++) {
		for (int i = 0; i <= j; i++)
			CM(w->aug, 2 * n, i, j) = CM(w->J, m, i, j);
		CM(w->aug, 2 * n, n + j, j) = smu * w->D[j];
		w->rhs[j] = -w->qtr[j];
		w->rhs[n + j] = 0;
	}
	if (LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, 2 * n, n, w->aug, 2 * n,
	                        w->tau2, w->lwork, w->nlwork) != 0 ||
	    LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', 'T', 2 * n, 1, n, w->aug,
	                        2 * n, w->tau2, w->rhs, 2 * n, w->lwork,
	                        w->nlwork) != 0 ||
	    LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'U', 'N', 'N', n, 1, w->aug,
	                        2 * n, w->rhs, 2 * n) != 0)
		return 1;
	memcpy(w->dp, w->rhs, sizeof(double) * (size_t)n);
	return 0;
}

/* Scaled norm ||D v||. */
static double dnorm(const double *D, const double *v, int n)
{
	double s = 0;

	for (int j = 0; j < n; j++)
		s += (D[j] * v[j]) * (D[j] * v[j]);
	return sqrt(s);
}

/*
 * Predicted reduction of the SSE for the step dp: -2 dp.g - dp^T A dp,
 * over the nonzero blocks only when A has arrow structure.
 */
static double predicted(const lm_ws *w)
{
	int n = w->n, ns = 0, b = 0;
	double lin = 0, quad = 0;

	if (w->pb->arrow_block > 0) { /* valid: normal form (arrow_valid) */
		ns = w->pb->arrow_shared;
		b = w->pb->arrow_block;
	}
	for (int j = 0; j < n; j++) {
		double s = 0;
		/* row j: all columns if shared or dense; else the shared ones
		   and its own block */
		int lo = 0, hi = n;
		lin += w->dp[j] * w->g[j];
		if (b > 0 && j >= ns) {
			lo = ns + (j - ns) / b * b;
			hi = lo + b;
			for (int k = 0; k < ns; k++)
				s += CM(w->A, n, j, k) * w->dp[k];
		}
		for (int k = lo; k < hi; k++)
			s += CM(w->A, n, j, k) * w->dp[k];
		quad += w->dp[j] * s;
	}
	return -2 * lin - quad;
}

/* MINPACK's gradient test: the largest cosine between r and a column. */
static double grad_cosine(const lm_ws *w, double sse)
{
	double worst = 0;

	for (int j = 0; j < w->n; j++) {
		double cn = sqrt(CM(w->A, w->n, j, j));
		if (cn > 0) {
			double c = fabs(w->g[j]) / (cn * sqrt(sse));
			if (c > worst)
				worst = c;
		}
	}
	return worst;
}

/*
 * Arrow structure: the shared block of A^-1 is S^-1, S the Schur
 * complement of the blocks, so the covariance of the shared parameters
 * costs no more than a step.  The rest of cov is left zero.
 */
static int covariance_arrow(lm_ws *w, double *cov, double s2)
{
	int n = w->n, ns = w->pb->arrow_shared;

	memset(cov, 0, sizeof(double) * (size_t)n * (size_t)n);
	if (ns == 0)
		return 0;
	if (schur_reduce(w, 0) != 0 || potrf(ns, w->F, n) != 0 ||
	    LAPACKE_dpotri_work(LAPACK_COL_MAJOR, 'U', ns, w->F, n) != 0)
		return 1;
	for (int j = 0; j < ns; j++)
		for (int i = 0; i < ns; i++)
			CM(cov, n, i, j) = s2 * (i <= j ? CM(w->F, n, i, j)
			                                : CM(w->F, n, j, i));
	for (int j = 0; j < ns; j++)
		if (!(CM(cov, n, j, j) > 0) || !isfinite(CM(cov, n, j, j)))
			return 1;
	return 0;
}

/*
 * cov = s2 A^-1, A = J^T J at p, through a Jacobi-scaled Cholesky so that
 * badly scaled but well-posed problems still invert.
 */
static int covariance(lm_ws *w, const double *p, double *cov, double s2)
{
	int n = w->n;
	double sse, anorm = 0, ainv, rcond = 0;

	/* normal form: A is already that of p (the last accepted point, or
	   the start); the dense form's QR has replaced J^T J, so remake it */
	if (w->dense && linearise(w, p, &sse) != 0)
		return 1;
	if (arrow(w))
		return covariance_arrow(w, cov, s2);
	for (int j = 0; j < n; j++) {
		double d = CM(w->A, n, j, j);
		if (!(d > 0))
			return 1;
		w->pnew[j] = 1 / sqrt(d);
	}
	for (int j = 0; j < n; j++) {
		double col = 0;
		for (int i = 0; i < n; i++) {
			CM(w->F, n, i, j) =
				CM(w->A, n, i, j) * w->pnew[i] * w->pnew[j];
			col += fabs(CM(w->F, n, i, j));
		}
		if (col > anorm)
			anorm = col;
	}
	if (potrf(n, w->F, n) != 0 ||
	    LAPACKE_dpotri_work(LAPACK_COL_MAJOR, 'U', n, w->F, n) != 0)
		return 1;
	/* 1 / (|A|_1 |A^-1|_1), exactly: dpocon would estimate it */
	ainv = LAPACKE_dlansy_work(LAPACK_COL_MAJOR, '1', 'U', n, w->F, n,
	                           w->lwork);
	rcond = anorm > 0 && ainv > 0 && isfinite(anorm * ainv)
	                ? 1 / (anorm * ainv) : 0;
	if (!(rcond >= 1e3 * DBL_EPSILON))
		return 1;
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double f = i <= j ? CM(w->F, n, i, j) : CM(w->F, n, j, i);
			CM(cov, n, i, j) = s2 * f * w->pnew[i] * w->pnew[j];
		}
	return 0;
}

static void update_scale(lm_ws *w)
{
	for (int j = 0; j < w->n; j++) {
		double c = sqrt(CM(w->A, w->n, j, j));
		if (c > w->D[j])
			w->D[j] = c;
		if (w->D[j] == 0)
			w->D[j] = 1;
	}
}

/*
 * The trial point's cost.  In normal form its J^T J and J^T r are made in
 * the same pass (into A2, g2): most steps are accepted, and the pass over
 * the data is the expensive part.
 */
static int trial(lm_ws *w, double *sse)
{
	int n = w->n;

	if (w->dense)
		return eval_sse(w, w->pnew, w->rnew, sse);
	clear_normal(w, w->A2);
	memset(w->g2, 0, sizeof(double) * (size_t)n);
	if (w->pb->normal(w->pnew, sse, w->A2, w->g2, w->pb->ctx) != 0)
		return 1;
	return isfinite(*sse) ? 0 : 1;
}

/* Move to the accepted point: its linearisation is made (normal form)
   or made now (dense form). */
static int accept(lm_ws *w, const double *p, double *sse)
{
	double *t;

	if (w->dense)
		return linearise(w, p, sse);
	t = w->A, w->A = w->A2, w->A2 = t;
	t = w->g, w->g = w->g2, w->g2 = t;
	return 0;
}

/*
 * The cost has stopped changing: actual and predicted reductions both
 * within ftol of the SSE, and the step's model trustworthy (rho <= 2, as
 * MINPACK asks) -- unless the predicted reduction is below the rounding
 * of the SSE itself (a sum of many squares is good to ~NOISE relative),
 * where the actual one is noise and rho means nothing.  ftol below that
 * level (even 0) means machine precision: MINPACK's info 6.
 */
#define NOISE (10 * DBL_EPSILON)

static int cost_settled(const cc_lm_params *par, double sse, double act,
                        double pred, double rho)
{
	double ft = fmax(par->ftol, NOISE);

	return fabs(act) <= ft * sse && pred <= ft * sse &&
	       (rho <= 2 || pred <= NOISE * sse);
}

static int is_converged(cc_lm_reason r)
{
	return r == CC_LM_SMALL_STEP || r == CC_LM_SMALL_COST_CHANGE ||
	       r == CC_LM_SMALL_GRADIENT || r == CC_LM_ZERO_RESIDUAL;
}

/* The iteration proper; returns the reason for stopping. */
static cc_lm_reason iterate(lm_ws *w, double *p, const cc_lm_params *par,
                            cc_lm_info *info)
{
	int n = w->n;
	double sse, mu = par->tau, nu = 2;

	if (linearise(w, p, &sse) != 0)
		return CC_LM_BAD_START;
	info->jacobians = 1;
	info->sse0 = info->sse = sse;
	memset(w->D, 0, sizeof(double) * (size_t)n);
	update_scale(w);
	for (;;) {
		double sse_new, pred, act, rho, step, pn;

		if (sse <= DBL_MIN)
			return CC_LM_ZERO_RESIDUAL;
		if (grad_cosine(w, sse) <= par->gtol)
			return CC_LM_SMALL_GRADIENT;
		if (info->iterations >= par->max_iter)
			return CC_LM_MAX_ITER;
		info->iterations++;
		if (solve_step(w, mu) != 0) {
			/* J^T J + mu D^2 not positive definite in floating point
			   (an ill-conditioned J at small mu): a failed step, more
			   damping, as for a step whose evaluation fails */
			mu *= nu;
			nu *= 2;
			if (!isfinite(mu) || mu > 1e100)
				return CC_LM_NUMERIC;
			continue;
		}
		for (int j = 0; j < n; j++)
			w->pnew[j] = p[j] + w->dp[j];
		step = dnorm(w->D, w->dp, n);
		pn = dnorm(w->D, p, n);
		pred = predicted(w);
		/* a nearly undamped step that cannot lower the cost beyond the
		   rounding of the SSE: converged, and its trial point would only
		   measure noise (design §4.6) */
		if (pred <= NOISE * sse && mu <= 1e-3)
			return CC_LM_SMALL_COST_CHANGE;
		/* a step far longer than the parameters themselves is taken as a
		   failed one: more damping, a shorter step (MINPACK bounds its
		   first step the same way) */
		if (par->max_step > 0 && step > par->max_step * (pn > 0 ? pn : 1))
			sse_new = HUGE_VAL;
		else if (trial(w, &sse_new) != 0)
			sse_new = HUGE_VAL;
		act = sse - sse_new;
		rho = pred > 0 ? act / pred : -1;
		if (rho > 1e-4) {
			double c = 2 * rho - 1;
			memcpy(p, w->pnew, sizeof(double) * (size_t)n);
			mu *= fmax(1.0 / 3, 1 - c * c * c);
			nu = 2;
			info->sse = sse = sse_new;
			if (accept(w, p, &sse) != 0)
				return CC_LM_NUMERIC;
			info->jacobians++;
			update_scale(w);
		} else {
			mu *= nu;
			nu *= 2;
			if (!isfinite(mu) || mu > 1e100)
				return CC_LM_NO_PROGRESS;
		}
		if (cost_settled(par, info->sse, act, pred, rho))
			return CC_LM_SMALL_COST_CHANGE;
		if (step <= par->xtol * (pn + par->xtol) ||
		    step <= DBL_EPSILON * pn)
			return CC_LM_SMALL_STEP;
	}
}

cc_status cc_lm_solve(const cc_lm_problem *pb, double *p,
                      const cc_lm_params *par, void *work, double *cov,
                      cc_lm_info *info)
{
	return cci_lm_solve(pb, p, par, work, cov, NULL, info);
}

/* Declared in lm.h. */
cc_status cci_lm_solve(const cc_lm_problem *pb, double *p,
                       const cc_lm_params *par, void *work, double *cov,
                       double *A, cc_lm_info *info)
{
	cc_lm_params def = cc_lm_default_params();
	cc_lm_info dummy;
	void *own = NULL;
	size_t bytes;
	lm_ws w;

	if (info == NULL)
		info = &dummy;
	memset(info, 0, sizeof *info);
	if (p == NULL || !problem_valid(pb))
		return CC_ERR_INVAL;
	if (par == NULL)
		par = &def;
	if ((bytes = cc_lm_worksize(pb)) == 0)
		return CC_ERR_LIMIT; /* more bytes than size_t can count */
	if (work == NULL && (own = work = malloc(bytes)) == NULL)
		return CC_ERR_NOMEM;
	ws_carve(&w, pb, work);
	if (arrow(&w)) { /* clear_normal() zeroes only the blocks */
		memset(w.A, 0, sizeof(double) * (size_t)w.n * (size_t)w.n);
		memset(w.A2, 0, sizeof(double) * (size_t)w.n * (size_t)w.n);
	}
	info->reason = iterate(&w, p, par, info);
	info->converged = is_converged(info->reason);
	if (A != NULL && !w.dense && info->reason != CC_LM_BAD_START)
		memcpy(A, w.A, sizeof(double) * (size_t)w.n * (size_t)w.n);
	if (cov != NULL && info->reason != CC_LM_BAD_START) {
		double s2 = pb->m > pb->n ? info->sse / (pb->m - pb->n) : 0;
		info->cov_ok = covariance(&w, p, cov, s2) == 0;
	}
	free(own);
	return CC_OK;
}

/*
 * test_la.c - the dense kernels of la.c against LAPACKE's counterparts on
 * random matrices of the shapes camcal uses and a few it does not, well-
 * and ill-conditioned, rank-deficient and zero, plus the identities each
 * factorisation must satisfy and LAPACK's failure codes.
 *
 * Tolerances are in units of DBL_EPSILON (eps = 2.2e-16) and justified
 * where they are set; all data come from a fixed-seed splitmix64.
 */
#include <check.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "la.h"
#include "suite_main.h"

#define EPS DBL_EPSILON

/* ---- data ---- */

static uint64_t rng_state;

static void seed(uint64_t s)
{
	rng_state = s;
}

/* splitmix64 (Steele, Lea and Flood, 2014) */
static uint64_t next64(void)
{
	uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
	return z ^ (z >> 31);
}

static double uniform(double lo, double hi)
{
	return lo + (hi - lo) * ((double)(next64() >> 11) / 9007199254740992.0);
}

static double gauss(void)
{
	double u = uniform(1e-300, 1), v = uniform(0, 1);

	return sqrt(-2 * log(u)) * cos(2 * CC_PI * v);
}

static double *alloc(long n)
{
	double *p = calloc((size_t)(n > 0 ? n : 1), sizeof *p);

	ck_assert_ptr_nonnull(p);
	return p;
}

static void fill_gauss(int m, int n, double *a, int lda)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++)
			CM(a, lda, i, j) = gauss();
}

static void copy(int m, int n, const double *a, int lda, double *b, int ldb)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++)
			CM(b, ldb, i, j) = CM(a, lda, i, j);
}

/* c (m x n) := op(a) op(b), op = transpose when the flag is set */
static void gemm(int ta, int tb, int m, int n, int k, const double *a,
                 int lda, const double *b, int ldb, double *c, int ldc)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++) {
			long double s = 0;
			for (int l = 0; l < k; l++)
				s += (long double)(ta ? CM(a, lda, l, i) : CM(a, lda, i, l)) *
				     (tb ? CM(b, ldb, j, l) : CM(b, ldb, l, j));
			CM(c, ldc, i, j) = (double)s;
		}
}

/* |a|_F, scaled so that it neither overflows nor underflows */
static double frob(int m, int n, const double *a, int lda)
{
	double s = 0, big = 0;

	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++)
			big = fmax(big, fabs(CM(a, lda, i, j)));
	if (big == 0)
		return 0;
	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++)
			s += (CM(a, lda, i, j) / big) * (CM(a, lda, i, j) / big);
	return big * sqrt(s);
}

/* |a - b|_F */
static double frob_diff(int m, int n, const double *a, int lda,
                        const double *b, int ldb)
{
	double *d = alloc((long)m * n), r;

	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++)
			CM(d, m, i, j) = CM(a, lda, i, j) - CM(b, ldb, i, j);
	r = frob(m, n, d, m);
	free(d);
	return r;
}

/* |Q^T Q - I|_max for the m x n q */
static double orth_error(int m, int n, const double *q, int ldq)
{
	double e = 0;

	for (int j = 0; j < n; j++)
		for (int i = 0; i <= j; i++) {
			double s = 0;
			for (int l = 0; l < m; l++)
				s += CM(q, ldq, l, i) * CM(q, ldq, l, j);
			e = fmax(e, fabs(s - (i == j)));
		}
	return e;
}

/* m x n (m >= n) with orthonormal columns, from LAPACK's QR of a Gaussian */
static void rand_orth(int m, int n, double *q)
{
	double *tau = alloc(n);

	fill_gauss(m, n, q, m);
	ck_assert_int_eq(LAPACKE_dgeqrf(LAPACK_COL_MAJOR, m, n, q, m, tau), 0);
	ck_assert_int_eq(LAPACKE_dorgqr(LAPACK_COL_MAJOR, m, n, n, q, m, tau),
	                 0);
	free(tau);
}

enum spectrum { WELL, ILL, RANKDEF, ZERO, NSPECTRA };

/*
 * The q = min(m, n) singular values of a spectrum, descending: WELL spans
 * 1..0.1, ILL 1..1e-12 (log-spaced), RANKDEF has rank ceil(q / 2) with
 * values in 1..0.1, ZERO none.
 */
static void spectrum_values(enum spectrum k, int q, double *s)
{
	int r = (q + 1) / 2;

	for (int i = 0; i < q; i++) {
		double f = q > 1 ? (double)i / (q - 1) : 0;
		switch (k) {
		case WELL: s[i] = pow(10, -f); break;
		case ILL: s[i] = pow(10, -12 * f); break;
		case RANKDEF:
			s[i] = i < r ? pow(10, -(r > 1 ? (double)i / (r - 1) : 0)) : 0;
			break;
		default: s[i] = 0; break;
		}
	}
}

/* a (m x n, lda) := U diag(s) V^T with random orthonormal U, V */
static void svd_matrix(int m, int n, const double *s, double *a, int lda)
{
	int q = m < n ? m : n;
	double *u = alloc((long)m * q), *v = alloc((long)n * q);

	rand_orth(m, q, u);
	rand_orth(n, q, v);
	for (int j = 0; j < q; j++)
		for (int i = 0; i < m; i++)
			CM(u, m, i, j) *= s[j];
	gemm(0, 1, m, n, q, u, m, v, n, a, lda);
	free(u);
	free(v);
}

/* symmetric n x n := Q diag(lambda) Q^T, full storage */
static void sym_matrix(int n, const double *lambda, double *a)
{
	double *q = alloc((long)n * n), *ql = alloc((long)n * n);

	rand_orth(n, n, q);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			CM(ql, n, i, j) = CM(q, n, i, j) * lambda[j];
	gemm(0, 1, n, n, n, ql, n, q, n, a, n);
	free(q), free(ql);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < j; i++)
			CM(a, n, i, j) = CM(a, n, j, i) =
				(CM(a, n, i, j) + CM(a, n, j, i)) / 2;
}

/* ---- QR ---- */

typedef struct {
	int m, n;
} shape;

static const shape shapes[] = {
	{ 1, 1 }, { 3, 3 }, { 12, 12 }, { 140, 12 }, { 250, 9 }, { 18, 9 },
	{ 2, 3 }, { 3, 2 }, { 30, 30 }, { 9, 18 }, { 12, 140 }, { 1, 4 },
	{ 4, 1 },
};
#define NSHAPES ((int)(sizeof shapes / sizeof shapes[0]))

/*
 * Our QR of a against LAPACK's and against itself: R and the reflectors
 * agree entrywise when A is well conditioned (the same algorithm; only
 * the summation order differs), and always Q R = A, Q^T Q = I.
 */
static void check_qr(int m, int n, const double *a0, int lda, int well)
{
	int k = m < n ? m : n;
	double *a = alloc((long)lda * n), *ref = alloc((long)lda * n);
	double *tau = alloc(k), *tref = alloc(k), *qt = alloc((long)m * m);
	double *r = alloc((long)m * n), *qr = alloc((long)m * n);
	double an = frob(m, n, a0, lda);

	copy(m, n, a0, lda, a, lda);
	copy(m, n, a0, lda, ref, lda);
	ck_assert_int_eq(cc_la_geqrf(m, n, a, lda, tau), 0);
	ck_assert_int_eq(LAPACKE_dgeqrf(LAPACK_COL_MAJOR, m, n, ref, lda, tref),
	                 0);
	if (well) {
		/* R: 20 eps of |A|; v, tau: 20 eps (both are O(1)) */
		for (int j = 0; j < n; j++)
			for (int i = 0; i < m; i++) {
				double d = fabs(CM(a, lda, i, j) - CM(ref, lda, i, j));
				ck_assert_double_le(d, 20 * EPS * (i <= j ? an : 1));
			}
		for (int i = 0; i < k; i++)
			ck_assert_double_le(fabs(tau[i] - tref[i]), 20 * EPS);
	}
	/* Q^T = Q^T I by ormqr, then Q R = A */
	for (int i = 0; i < m; i++)
		CM(qt, m, i, i) = 1;
	ck_assert_int_eq(cc_la_ormqr_lt(m, m, k, a, lda, tau, qt, m), 0);
	for (int j = 0; j < n; j++)
		for (int i = 0; i <= j && i < m; i++)
			CM(r, m, i, j) = CM(a, lda, i, j);
	gemm(1, 0, m, n, m, qt, m, r, m, qr, m);
	/* backward error of Householder QR: ~ k eps |A|; 1e-14 is 45 eps */
	ck_assert_double_le(frob_diff(m, n, qr, m, a0, lda), 1e-14 * an);
	ck_assert_double_le(orth_error(m, m, qt, m), 1e-14);
	free(a), free(ref), free(tau), free(tref), free(qt), free(r), free(qr);
}

START_TEST(test_geqrf)
{
	int m = shapes[_i].m, n = shapes[_i].n, q = m < n ? m : n;
	double *a = alloc((long)(m + 2) * n), *s = alloc(q);

	seed(100 + (uint64_t)_i);
	fill_gauss(m, n, a, m + 2); /* lda > m */
	check_qr(m, n, a, m + 2, 1);
	for (int k = 0; k < NSPECTRA; k++) {
		spectrum_values((enum spectrum)k, q, s);
		svd_matrix(m, n, s, a, m);
		check_qr(m, n, a, m, k == WELL);
	}
	/*
	 * Near the ends of the range (dnrm2's scaling, dlarfg's rescaling)
	 * QR commutes with scaling by 2^e, so the scaled factors must be the
	 * unscaled ones to rounding.  LAPACK is no reference there: OpenBLAS's
	 * x87 dnrm2 relies on the extended exponent range, which valgrind does
	 * not emulate.  Moderate scales are compared with LAPACK.
	 */
	for (int e = -1000; e <= 1000; e += 2000) {
		double *b = alloc((long)m * n), *tb = alloc(q), *ta = alloc(q), bn;
		fill_gauss(m, n, b, m);
		bn = frob(m, n, b, m);
		for (long i = 0; i < (long)m * n; i++)
			a[i] = ldexp(b[i], e);
		check_qr(m, n, a, m, 0);
		ck_assert_int_eq(cc_la_geqrf(m, n, a, m, ta), 0);
		ck_assert_int_eq(cc_la_geqrf(m, n, b, m, tb), 0);
		for (int j = 0; j < n; j++)
			for (int i = 0; i < m; i++) {
				double r = ldexp(CM(a, m, i, j), i <= j ? -e : 0);
				ck_assert_double_le(fabs(r - CM(b, m, i, j)),
				                    20 * EPS * (i <= j ? bn : 1));
			}
		for (int i = 0; i < q; i++)
			ck_assert_double_le(fabs(ta[i] - tb[i]), 20 * EPS);
		fill_gauss(m, n, a, m);
		for (long i = 0; i < (long)m * n; i++)
			a[i] = ldexp(a[i], e < 0 ? -27 : 27);
		check_qr(m, n, a, m, 1);
		free(b), free(tb), free(ta);
	}
	free(a), free(s);
}
END_TEST

/* H = I when the column below the diagonal is zero: tau = 0, as dlarfg. */
START_TEST(test_geqrf_trivial)
{
	double a[9] = { 2, 0, 0, 1, -3, 0, 4, 5, -6 }, tau[3];
	double b[9] = { -2, 0, 0, 1, 3, 0, 4, 5, 6 }, taub[3];

	ck_assert_int_eq(cc_la_geqrf(3, 3, a, 3, tau), 0);
	ck_assert_int_eq(LAPACKE_dgeqrf(LAPACK_COL_MAJOR, 3, 3, b, 3, taub), 0);
	ck_assert(tau[0] == 0 && tau[1] == 0 && tau[2] == 0);
	ck_assert(taub[0] == 0 && taub[1] == 0 && taub[2] == 0);
	ck_assert(CM(a, 3, 0, 0) == 2 && CM(a, 3, 1, 1) == -3);
	/* a zero matrix: every tau is 0 */
	memset(a, 0, sizeof a);
	ck_assert_int_eq(cc_la_geqrf(3, 3, a, 3, tau), 0);
	ck_assert(tau[0] == 0 && tau[1] == 0 && tau[2] == 0 && a[0] == 0);
	/* the sign convention: beta = -sign(alpha) |x| */
	double c[2] = { 3, 4 }, d[2] = { -3, 4 }, t;
	ck_assert_int_eq(cc_la_geqrf(2, 1, c, 2, &t), 0);
	ck_assert_double_eq_tol(c[0], -5, 1e-15);
	ck_assert_double_eq_tol(t, 1.6, 1e-15);
	ck_assert_int_eq(cc_la_geqrf(2, 1, d, 2, &t), 0);
	ck_assert_double_eq_tol(d[0], 5, 1e-15);
	/* empty shapes are quick returns */
	ck_assert_int_eq(cc_la_geqrf(0, 3, a, 1, tau), 0);
	ck_assert_int_eq(cc_la_geqrf(3, 0, a, 3, tau), 0);
}
END_TEST

/* C := Q^T C against dormqr, with k < n reflectors too. */
START_TEST(test_ormqr)
{
	int m = shapes[_i].m, n = shapes[_i].n, q = m < n ? m : n;
	double *a = alloc((long)m * n), *tau = alloc(q);
	double *c = alloc((long)m * 3), *ref = alloc((long)m * 3);

	seed(200 + (uint64_t)_i);
	fill_gauss(m, n, a, m);
	ck_assert_int_eq(cc_la_geqrf(m, n, a, m, tau), 0);
	for (int k = q; k >= 0 && k >= q - 1; k--)
		for (int nrhs = 1; nrhs <= 3; nrhs += 2) {
			fill_gauss(m, nrhs, c, m);
			copy(m, nrhs, c, m, ref, m);
			ck_assert_int_eq(cc_la_ormqr_lt(m, nrhs, k, a, m, tau, c, m),
			                 0);
			ck_assert_int_eq(LAPACKE_dormqr(LAPACK_COL_MAJOR, 'L', 'T',
			                                m, nrhs, k, a, m, tau, ref,
			                                m), 0);
			/* orthogonal transformations: 20 eps of |C| */
			ck_assert_double_le(frob_diff(m, nrhs, c, m, ref, m),
			                    20 * EPS * frob(m, nrhs, ref, m));
		}
	free(a), free(tau), free(c), free(ref);
}
END_TEST

/* ---- triangular solve ---- */

START_TEST(test_trtrs)
{
	static const int sizes[] = { 1, 2, 3, 12, 30 };
	int n = sizes[_i], ld = n + 1;
	double *a = alloc((long)ld * n), *b = alloc((long)ld * 2);
	double *ref = alloc((long)ld * 2), *x = alloc((long)n * 2);

	seed(300 + (uint64_t)_i);
	fill_gauss(n, n, a, ld);
	for (int i = 0; i < n; i++)
		CM(a, ld, i, i) = copysign(2 + fabs(CM(a, ld, i, i)),
		                           CM(a, ld, i, i));
	for (int j = 0; j < n; j++) /* the lower part must not be read */
		for (int i = j + 1; i < n; i++)
			CM(a, ld, i, j) = NAN;
	fill_gauss(n, 2, b, ld);
	copy(n, 2, b, ld, ref, ld);
	copy(n, 2, b, ld, x, n);
	ck_assert_int_eq(cc_la_trtrs_un(n, 2, a, ld, x, n), 0);
	ck_assert_int_eq(LAPACKE_dtrtrs(LAPACK_COL_MAJOR, 'U', 'N', 'N', n, 2,
	                                a, ld, ref, ld), 0);
	/* the same substitution: a few eps relative (|U^-1| is moderate) */
	ck_assert_double_le(frob_diff(n, 2, x, n, ref, ld),
	                    64 * EPS * frob(n, 2, ref, ld));
	/* a zero on the diagonal: its 1-based index, b untouched */
	if (n >= 2) {
		CM(a, ld, n - 1, n - 1) = 0;
		CM(a, ld, n / 2, n / 2) = 0;
		copy(n, 2, b, ld, x, n);
		ck_assert_int_eq(cc_la_trtrs_un(n, 2, a, ld, x, n), n / 2 + 1);
		ck_assert_int_eq(LAPACKE_dtrtrs(LAPACK_COL_MAJOR, 'U', 'N', 'N',
		                                n, 2, a, ld, ref, ld), n / 2 + 1);
		ck_assert(memcmp(x, b, sizeof *x * (size_t)n) == 0);
	}
	free(a), free(b), free(ref), free(x);
}
END_TEST

/* ---- Cholesky ---- */

/*
 * potrf, potrs, potri, rcond on an SPD matrix with eigenvalues spanning
 * 1..10^-decades, against LAPACK and the identities.
 */
static void check_chol(int n, int decades)
{
	int ld = n + 2;
	double *a = alloc((long)n * n), *f = alloc((long)ld * n);
	double *ref = alloc((long)ld * n), *lam = alloc(n);
	double *b = alloc((long)n * 2), *x = alloc((long)n * 2);
	double *y = alloc((long)n * 2), *utu = alloc((long)n * n);
	double *inv = alloc((long)n * n), *prod = alloc((long)n * n);
	double cond = pow(10, decades), an, rc, rcref, rcest, inorm;

	for (int i = 0; i < n; i++)
		lam[i] = pow(10, -decades * (n > 1 ? (double)i / (n - 1) : 0));
	sym_matrix(n, lam, a);
	an = frob(n, n, a, n);
	for (long i = 0; i < (long)ld * n; i++)
		f[i] = ref[i] = 7; /* a sentinel in the lower triangle */
	for (int j = 0; j < n; j++)
		for (int i = 0; i <= j; i++)
			CM(f, ld, i, j) = CM(ref, ld, i, j) = CM(a, n, i, j);
	ck_assert_int_eq(cc_la_potrf_u(n, f, ld), 0);
	ck_assert_int_eq(LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', n, ref, ld), 0);
	for (int j = 0; j < n; j++)
		for (int i = j + 1; i < n; i++)
			ck_assert(CM(f, ld, i, j) == 7);
	/* U: |dU| <= cond^(1/2) eps-ish (Sun's bound); 32 eps sqrt(cond) */
	for (int j = 0; j < n; j++)
		for (int i = 0; i <= j; i++)
			ck_assert_double_le(fabs(CM(f, ld, i, j) - CM(ref, ld, i, j)),
			                    32 * EPS * sqrt(cond));
	/* U^T U = A: the backward error, ~ n eps |A| */
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			CM(prod, n, i, j) = i <= j ? CM(f, ld, i, j) : 0;
	gemm(1, 0, n, n, n, prod, n, prod, n, utu, n);
	ck_assert_double_le(frob_diff(n, n, utu, n, a, n), 4 * n * EPS * an);

	/* potrs: x = A^-1 b to cond eps, relative */
	fill_gauss(n, 2, b, n);
	copy(n, 2, b, n, x, n);
	copy(n, 2, b, n, y, n);
	ck_assert_int_eq(cc_la_potrs_u(n, 2, f, ld, x, n), 0);
	ck_assert_int_eq(LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', n, 2, ref, ld,
	                                y, n), 0);
	ck_assert_double_le(frob_diff(n, 2, x, n, y, n),
	                    8 * n * cond * EPS * frob(n, 2, y, n));

	/* potri: A A^-1 = I to cond eps; agrees with LAPACK to cond eps */
	ck_assert_int_eq(cc_la_potri_u(n, f, ld), 0);
	ck_assert_int_eq(LAPACKE_dpotri(LAPACK_COL_MAJOR, 'U', n, ref, ld), 0);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			CM(inv, n, i, j) = i <= j ? CM(f, ld, i, j) : CM(f, ld, j, i);
			if (i <= j)
				ck_assert_double_le(
					fabs(CM(f, ld, i, j) - CM(ref, ld, i, j)),
					8 * n * cond * EPS * fabs(CM(ref, ld, j, j)) +
					8 * n * cond * EPS);
			if (i > j)
				ck_assert(CM(f, ld, i, j) == 7);
		}
	gemm(0, 0, n, n, n, a, n, inv, n, prod, n);
	for (int i = 0; i < n; i++)
		CM(prod, n, i, i) -= 1;
	ck_assert_double_le(frob(n, n, prod, n), 8 * n * cond * EPS);

	/* rcond: exactly 1 / (|A|_1 |A^-1|_1), at or below dpocon's estimate */
	rc = cc_la_rcond_u(n, a, n, f, ld);
	inorm = cc_la_norm1_sym_u(n, ref, ld);
	rcref = 1 / (cc_la_norm1_sym_u(n, a, n) * inorm);
	ck_assert_double_le(fabs(rc - rcref), 8 * n * cond * EPS * rcref);
	ck_assert(rc == cc_la_rcond_anorm_u(n, cc_la_norm1_sym_u(n, a, n), f,
	                                    ld));
	copy(n, n, a, n, prod, n);
	ck_assert_int_eq(LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', n, prod, n), 0);
	ck_assert_int_eq(LAPACKE_dpocon(LAPACK_COL_MAJOR, 'U', n, prod, n,
	                                cc_la_norm1_sym_u(n, a, n), &rcest), 0);
	ck_assert_double_le(rc, rcest * (1 + 8 * n * cond * EPS));
	free(a), free(f), free(ref), free(lam), free(b), free(x), free(y);
	free(utu), free(inv), free(prod);
}

START_TEST(test_cholesky)
{
	static const int sizes[] = { 1, 2, 3, 5, 12, 30 };

	seed(400 + (uint64_t)_i);
	for (int decades = 0; decades <= 10; decades += 5)
		check_chol(sizes[_i], decades);
}
END_TEST

/* info = the order of the first leading minor that is not PD, as dpotrf */
START_TEST(test_potrf_fail)
{
	double d[25] = { 0 }, c[9] = { 2, 1, 1, 1, 2, 1, 1, 1, -5 }, z[4] = { 0 };
	double nan[4] = { 1, 0, 0, NAN };

	for (int i = 0; i < 5; i++)
		CM(d, 5, i, i) = i == 3 ? -1 : i + 1;
	ck_assert_int_eq(cc_la_potrf_u(5, d, 5), 4);
	ck_assert_int_eq(cc_la_potrf_u(3, c, 3), 3);
	ck_assert_int_eq(cc_la_potrf_u(2, z, 2), 1);
	ck_assert_int_eq(cc_la_potrf_u(2, nan, 2), 2);
	/* random indefinite matrices: the same index as LAPACK */
	seed(450);
	for (int t = 0; t < 200; t++) {
		int n = 1 + t % 12;
		double a[144], b[144];
		fill_gauss(n, n, a, n);
		for (int i = 0; i < n; i++)
			CM(a, n, i, i) += 2.5; /* often PD for a few rows */
		memcpy(b, a, sizeof a);
		ck_assert_int_eq(cc_la_potrf_u(n, a, n),
		                 LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', n, b, n));
	}
	/* a singular factor for potri */
	double u[4] = { 1, 0, 2, 0 };
	ck_assert_int_eq(cc_la_potri_u(2, u, 2), 2);
	ck_assert(cc_la_rcond_u(0, u, 1, u, 1) == 1);
	memset(z, 0, sizeof z);
	ck_assert(cc_la_rcond_u(2, z, 2, c, 3) == 0);
}
END_TEST

/* ---- SVD ---- */

/* |x - sign y| for the n-vectors x, y (strides incx, incy) */
static double vec_dist(int n, const double *x, int incx, const double *y,
                       int incy)
{
	double dot = 0, s = 0;

	for (int i = 0; i < n; i++)
		dot += x[(size_t)i * incx] * y[(size_t)i * incy];
	for (int i = 0; i < n; i++) {
		double d = x[(size_t)i * incx] - copysign(1, dot) * y[(size_t)i * incy];
		s += d * d;
	}
	return sqrt(s);
}

/*
 * The largest |P - Pref|, P = Q Q^T the projector on the columns j0..j1-1
 * of q (rows x ?, stride between entries inc, between columns ldq).
 */
static double proj_diff(int rows, const double *q, const double *qref,
                        int inc, int ldq, int j0, int j1)
{
	double e = 0;

	for (int a = 0; a < rows; a++)
		for (int b = 0; b < rows; b++) {
			double p = 0, pr = 0;
			for (int j = j0; j < j1; j++) {
				p += q[(size_t)a * inc + (size_t)j * ldq] *
				     q[(size_t)b * inc + (size_t)j * ldq];
				pr += qref[(size_t)a * inc + (size_t)j * ldq] *
				      qref[(size_t)b * inc + (size_t)j * ldq];
			}
			e = fmax(e, fabs(p - pr));
		}
	return e;
}

typedef struct {
	int m, n, q, lda;
	double *a0, *s, *u, *vt, *sref, *uref, *vtref, *work;
} svd_case;

/* LAPACK's SVD of c->a0 into the ref arrays */
static void svd_reference(svd_case *c)
{
	double *a = alloc((long)c->lda * c->n), *super = alloc(c->q);

	copy(c->m, c->n, c->a0, c->lda, a, c->lda);
	ck_assert_int_eq(LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'S', 'A', c->m, c->n,
	                                a, c->lda, c->sref, c->uref, c->m,
	                                c->vtref, c->n, super), 0);
	free(a), free(super);
}

/* ours, with u and vt only when asked for */
static void svd_run(svd_case *c, int want_u, int want_vt)
{
	double *a = alloc((long)c->lda * c->n);

	copy(c->m, c->n, c->a0, c->lda, a, c->lda);
	ck_assert_int_eq(cc_la_gesvd(c->m, c->n, a, c->lda, c->s,
	                             want_u ? c->u : NULL, c->m,
	                             want_vt ? c->vt : NULL, c->n, c->work), 0);
	free(a);
}

/* A = U S V^T, U^T U = I, V^T V = I for our factors */
static void svd_identities(const svd_case *c)
{
	int m = c->m, n = c->n, q = c->q;
	double *us = alloc((long)m * q), *rec = alloc((long)m * n);
	double s0 = c->sref[0];

	for (int j = 0; j < q; j++)
		for (int i = 0; i < m; i++)
			CM(us, m, i, j) = CM(c->u, m, i, j) * c->s[j];
	gemm(0, 0, m, n, q, us, m, c->vt, n, rec, m);
	/*
	 * 1e-14 (45 eps) at the DLT's 12 x 12 (worst seen: 14 eps), growing
	 * as the square root of the order: the rounding of the rotations adds
	 * up like a random walk (worst seen at 30 x 30: 29 eps in the
	 * backward error, 34 eps in the orthogonality of V).
	 */
	double tol = 1e-14 * fmax(1, sqrt((m > n ? m : n) / 12.0));
	ck_assert_double_le(frob_diff(m, n, rec, m, c->a0, c->lda),
	                    tol * fmax(s0, frob(m, n, c->a0, c->lda)));
	ck_assert_double_le(orth_error(m, q, c->u, m), tol);
	ck_assert_double_le(orth_error(n, n, c->vt, n), tol);
	free(us), free(rec);
}

/*
 * The values against LAPACK: 1e-13 relative when well conditioned, else
 * 1e-14 of s[0] (both are backward stable, so ~ p(m, n) eps s[0]).  The
 * vectors: their error is ~ eps s[0] / gap, so |u_i -+ u_i'| <= 1e-13 s0
 * / gap_i; a zero block is compared as the subspace it spans.
 */
static void svd_compare(const svd_case *c, enum spectrum k, int want_u,
                        int want_vt)
{
	int m = c->m, n = c->n, q = c->q;
	double s0 = c->sref[0];

	for (int i = 0; i < q; i++) {
		ck_assert_double_ge(c->s[i], 0);
		if (i > 0)
			ck_assert_double_le(c->s[i], c->s[i - 1]);
		ck_assert_double_le(fabs(c->s[i] - c->sref[i]), 1e-14 * s0);
		if (k == WELL)
			ck_assert_double_le(fabs(c->s[i] - c->sref[i]),
			                    1e-13 * c->sref[i]);
	}
	if (k == ZERO) {
		for (int i = 0; i < q; i++)
			ck_assert(c->s[i] == 0);
		if (want_u)
			ck_assert_double_le(orth_error(m, q, c->u, m), 1e-14);
		if (want_vt)
			ck_assert_double_le(orth_error(n, n, c->vt, n), 1e-14);
		return;
	}
	int r = k == RANKDEF ? (q + 1) / 2 : q;
	for (int i = 0; i < r; i++) {
		/* the gap includes 0 on the side (u or v) with a null space */
		double gap = HUGE_VAL, gu, gv;
		for (int j = 0; j < q; j++)
			if (j != i)
				gap = fmin(gap, fabs(c->sref[i] - c->sref[j]));
		gap = fmin(gap, s0);
		gu = m > q ? fmin(gap, c->sref[i]) : gap;
		gv = n > q ? fmin(gap, c->sref[i]) : gap;
		if (want_u)
			ck_assert_double_le(vec_dist(m, c->u + (size_t)m * i, 1,
			                             c->uref + (size_t)m * i, 1),
			                    fmin(1e-13 * s0 / gu, 1));
		if (want_vt)
			ck_assert_double_le(vec_dist(n, c->vt + i, n, c->vtref + i,
			                             n), fmin(1e-13 * s0 / gv, 1));
	}
	/*
	 * The null spaces, the complements of the spaces compared above (in u
	 * only when its columns span all of R^m), separated from them by
	 * s[r - 1].
	 */
	if (want_u && r < q && q == m)
		ck_assert_double_le(proj_diff(m, c->u, c->uref, 1, m, r, q),
		                    1e-13 * s0 / c->sref[r - 1]);
	if (want_vt && r < n)
		ck_assert_double_le(proj_diff(n, c->vt, c->vtref, n, 1, r, n),
		                    1e-13 * s0 / c->sref[r - 1]);
}

START_TEST(test_gesvd)
{
	svd_case c;
	int m = shapes[_i].m, n = shapes[_i].n, q = m < n ? m : n;
	double *strue = alloc(q);

	c.m = m, c.n = n, c.q = q, c.lda = m + (_i % 2);
	c.a0 = alloc((long)c.lda * n);
	c.s = alloc(q), c.sref = alloc(q);
	c.u = alloc((long)m * q), c.uref = alloc((long)m * q);
	c.vt = alloc((long)n * n), c.vtref = alloc((long)n * n);
	c.work = alloc(cc_la_gesvd_worksize(m, n));
	seed(500 + (uint64_t)_i);
	for (int k = 0; k <= NSPECTRA; k++)
		for (int rep = 0; rep < 3; rep++) {
			/* the spectra, then plain Gaussian matrices (as WELL) */
			enum spectrum kind = k < NSPECTRA ? (enum spectrum)k : WELL;
			if (k < NSPECTRA) {
				spectrum_values(kind, q, strue);
				svd_matrix(m, n, strue, c.a0, c.lda);
			} else {
				fill_gauss(m, n, c.a0, c.lda);
			}
			svd_reference(&c);
			/* without vectors: the very same values as with both */
			svd_run(&c, 0, 0);
			memcpy(strue, c.s, sizeof *strue * (size_t)q);
			svd_compare(&c, kind, 0, 0);
			for (int want = 1; want <= 3; want++) {
				svd_run(&c, want & 1, want & 2);
				svd_compare(&c, kind, want & 1, want & 2);
			}
			ck_assert(memcmp(strue, c.s, sizeof *strue * (size_t)q) == 0);
			svd_identities(&c);
		}
	free(strue), free(c.a0), free(c.s), free(c.sref), free(c.u);
	free(c.uref), free(c.vt), free(c.vtref), free(c.work);
}
END_TEST

/* Exact cases: diagonal, repeated columns, scaling by powers of two. */
START_TEST(test_gesvd_exact)
{
	double a[12], s[3], u[12], vt[9], work[64], b[12], s2[3];

	/* diag(-3, 5, 0) padded to 4 x 3: |values|, sorted, vectors signed */
	memset(a, 0, sizeof a);
	CM(a, 4, 0, 0) = -3, CM(a, 4, 1, 1) = 5;
	ck_assert_int_eq(cc_la_gesvd(4, 3, a, 4, s, u, 4, vt, 3, work), 0);
	ck_assert(s[0] == 5 && s[1] == 3 && s[2] == 0);
	ck_assert_double_eq_tol(fabs(CM(u, 4, 1, 0)), 1, 1e-15);
	ck_assert_double_eq_tol(CM(u, 4, 0, 1) * CM(vt, 3, 1, 0), -1, 1e-15);
	ck_assert_double_le(orth_error(4, 3, u, 4), 1e-15);
	ck_assert_double_le(orth_error(3, 3, vt, 3), 1e-15);
	/* two equal columns: rank 1 exactly */
	for (int i = 0; i < 4; i++)
		CM(a, 4, i, 0) = CM(a, 4, i, 1) = CM(a, 4, i, 2) = i + 1;
	ck_assert_int_eq(cc_la_gesvd(4, 3, a, 4, s, u, 4, vt, 3, work), 0);
	ck_assert_double_eq_tol(s[0], sqrt(90), 1e-14);
	ck_assert_double_le(s[1], 1e-14);
	ck_assert_double_le(orth_error(4, 3, u, 4), 1e-14);
	ck_assert_double_le(orth_error(3, 3, vt, 3), 1e-14);
	/* scaling by 2^k scales the values exactly, near both ends */
	seed(600);
	for (int e = -1060; e <= 1000; e += 265) {
		fill_gauss(4, 3, b, 4);
		memcpy(a, b, sizeof a);
		ck_assert_int_eq(cc_la_gesvd(4, 3, a, 4, s, NULL, 1, NULL, 1, work),
		                 0);
		for (int i = 0; i < 12; i++)
			a[i] = ldexp(b[i], e);
		ck_assert_int_eq(cc_la_gesvd(4, 3, a, 4, s2, u, 4, vt, 3, work), 0);
		for (int i = 0; i < 3; i++)
			ck_assert(ldexp(s[i], e) == s2[i] || e < -1021);
		ck_assert_double_le(orth_error(4, 3, u, 4), 1e-14);
	}
	/* 1 x 1 */
	a[0] = -2;
	ck_assert_int_eq(cc_la_gesvd(1, 1, a, 1, s, u, 1, vt, 1, work), 0);
	ck_assert(s[0] == 2 && u[0] * vt[0] == -1);
}
END_TEST

START_TEST(test_gesvd_bad)
{
	double a[6] = { 1, 2, 3, 4, 5, 6 }, s[2], u[4], vt[9], work[64];

	ck_assert_int_eq(cc_la_gesvd(-1, 2, a, 2, s, u, 2, vt, 3, work), -1);
	ck_assert_int_eq(cc_la_gesvd(2, -1, a, 2, s, u, 2, vt, 3, work), -2);
	ck_assert_int_eq(cc_la_gesvd(2, 3, a, 1, s, u, 2, vt, 3, work), -4);
	ck_assert_int_eq(cc_la_gesvd(2, 3, a, 2, s, u, 1, vt, 3, work), -7);
	ck_assert_int_eq(cc_la_gesvd(2, 3, a, 2, s, u, 2, vt, 2, work), -9);
	ck_assert_int_eq(cc_la_gesvd(2, 3, a, 2, s, u, 2, vt, 3, NULL), -10);
	ck_assert_int_eq(cc_la_gesvd(0, 3, a, 1, s, u, 1, vt, 3, work), 0);
	a[3] = NAN;
	ck_assert_int_eq(cc_la_gesvd(2, 3, a, 2, s, u, 2, vt, 3, work), -3);
	a[3] = -INFINITY;
	ck_assert_int_eq(cc_la_gesvd(3, 2, a, 3, s, u, 3, vt, 2, work), -3);
	ck_assert_int_eq(cc_la_gesvd_worksize(12, 12), 12 * 13);
	ck_assert_int_eq(cc_la_gesvd_worksize(2, 3), 2 * 3 + 2 * 3);
	ck_assert_int_eq(cc_la_gesvd_worksize(-1, 3), 0);
}
END_TEST

/* ---- symmetric eigenvalues ---- */

static void check_syev(int n, const double *a0)
{
	double a[900], ref[900], w[30], wref[30], wmax = 0;

	ck_assert_int_le(n, 30);
	/* the lower triangle must not be read */
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			CM(a, n, i, j) = i <= j ? CM(a0, n, i, j) : NAN;
	memcpy(ref, a0, sizeof *ref * (size_t)n * n);
	ck_assert_int_eq(cc_la_syev_n(n, a, n, w), 0);
	ck_assert_int_eq(LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', n, ref, n,
	                               wref), 0);
	for (int i = 0; i < n; i++)
		wmax = fmax(wmax, fabs(wref[i]));
	/* both backward stable: ~ p(n) eps |A|_2; 1e-14 is 45 eps */
	for (int i = 0; i < n; i++) {
		ck_assert_double_le(fabs(w[i] - wref[i]), 1e-14 * wmax);
		if (i > 0)
			ck_assert_double_le(w[i - 1], w[i]);
	}
}

START_TEST(test_syev)
{
	static const int sizes[] = { 1, 2, 3, 5, 12, 30 };
	int n = sizes[_i];
	double a[900], lam[30] = { 0 };

	seed(700 + (uint64_t)_i);
	for (int rep = 0; rep < 5; rep++) {
		fill_gauss(n, n, a, n); /* indefinite */
		for (int j = 0; j < n; j++)
			for (int i = 0; i < j; i++)
				CM(a, n, j, i) = CM(a, n, i, j);
		check_syev(n, a);
	}
	for (int i = 0; i < n; i++) /* PD, ill-conditioned */
		lam[i] = pow(10, -12 * (n > 1 ? (double)i / (n - 1) : 0));
	sym_matrix(n, lam, a);
	check_syev(n, a);
	for (int i = 0; i < n; i++) /* repeated, of both signs */
		lam[i] = i % 3 == 0 ? -1 : 2;
	sym_matrix(n, lam, a);
	check_syev(n, a);
	memset(a, 0, sizeof a); /* zero */
	check_syev(n, a);
	for (int i = 0; i < n; i++) /* diagonal, unsorted */
		CM(a, n, i, i) = (i * 7) % 5 - 2.5;
	check_syev(n, a);
}
END_TEST

START_TEST(test_syev_exact)
{
	double a[4] = { 0, 7, 1, 0 }, w[3], b[9] = { 2, 0, 0, 1, 2, 0, 0, 0, 3 };

	/* [[0 1] [1 0]] (7 in the unread lower triangle) */
	ck_assert_int_eq(cc_la_syev_n(2, a, 2, w), 0);
	ck_assert_double_eq_tol(w[0], -1, 1e-15);
	ck_assert_double_eq_tol(w[1], 1, 1e-15);
	/* [[2 1 0] [1 2 0] [0 0 3]]: 1, 3, 3 */
	ck_assert_int_eq(cc_la_syev_n(3, b, 3, w), 0);
	ck_assert_double_eq_tol(w[0], 1, 1e-15);
	ck_assert_double_eq_tol(w[1], 3, 1e-15);
	ck_assert_double_eq_tol(w[2], 3, 1e-15);
	ck_assert_int_eq(cc_la_syev_n(0, b, 1, w), 0);
	b[3] = NAN;
	ck_assert_int_eq(cc_la_syev_n(3, b, 3, w), -2);
	ck_assert_int_eq(cc_la_syev_n(-1, b, 3, w), -1);
	ck_assert_int_eq(cc_la_syev_n(3, b, 2, w), -3);
}
END_TEST

/* ---- arguments ---- */

START_TEST(test_bad_arguments)
{
	double a[16] = { 1 }, t[4];

	ck_assert_int_eq(cc_la_geqrf(-1, 2, a, 2, t), -1);
	ck_assert_int_eq(cc_la_geqrf(2, -1, a, 2, t), -2);
	ck_assert_int_eq(cc_la_geqrf(3, 2, a, 2, t), -4);
	ck_assert_int_eq(cc_la_ormqr_lt(-1, 1, 0, a, 1, t, a, 1), -1);
	ck_assert_int_eq(cc_la_ormqr_lt(2, -1, 0, a, 2, t, a, 2), -2);
	ck_assert_int_eq(cc_la_ormqr_lt(2, 1, 3, a, 2, t, a, 2), -3);
	ck_assert_int_eq(cc_la_ormqr_lt(2, 1, 1, a, 1, t, a, 2), -5);
	ck_assert_int_eq(cc_la_ormqr_lt(2, 1, 1, a, 2, t, a, 1), -8);
	ck_assert_int_eq(cc_la_trtrs_un(-1, 1, a, 1, a, 1), -1);
	ck_assert_int_eq(cc_la_trtrs_un(2, -1, a, 2, a, 2), -2);
	ck_assert_int_eq(cc_la_trtrs_un(2, 1, a, 1, a, 2), -4);
	ck_assert_int_eq(cc_la_trtrs_un(2, 1, a, 2, a, 1), -6);
	ck_assert_int_eq(cc_la_potrf_u(-1, a, 1), -1);
	ck_assert_int_eq(cc_la_potrf_u(2, a, 1), -3);
	ck_assert_int_eq(cc_la_potrs_u(-1, 1, a, 1, a, 1), -1);
	ck_assert_int_eq(cc_la_potrs_u(2, -1, a, 2, a, 2), -2);
	ck_assert_int_eq(cc_la_potrs_u(2, 1, a, 1, a, 2), -4);
	ck_assert_int_eq(cc_la_potrs_u(2, 1, a, 2, a, 1), -6);
	ck_assert_int_eq(cc_la_potri_u(-1, a, 1), -1);
	ck_assert_int_eq(cc_la_potri_u(2, a, 1), -3);
	/* n = 0 is a quick return everywhere */
	ck_assert_int_eq(cc_la_potrf_u(0, a, 1), 0);
	ck_assert_int_eq(cc_la_potri_u(0, a, 1), 0);
	ck_assert_int_eq(cc_la_trtrs_un(0, 1, a, 1, a, 1), 0);
}
END_TEST

static Suite *la_suite(void)
{
	Suite *s = suite_create("la");
	TCase *t = tcase_create("la");

	tcase_add_loop_test(t, test_geqrf, 0, NSHAPES);
	tcase_add_test(t, test_geqrf_trivial);
	tcase_add_loop_test(t, test_ormqr, 0, NSHAPES);
	tcase_add_loop_test(t, test_trtrs, 0, 5);
	tcase_add_loop_test(t, test_cholesky, 0, 6);
	tcase_add_test(t, test_potrf_fail);
	tcase_add_loop_test(t, test_gesvd, 0, NSHAPES);
	tcase_add_test(t, test_gesvd_exact);
	tcase_add_test(t, test_gesvd_bad);
	tcase_add_loop_test(t, test_syev, 0, 6);
	tcase_add_test(t, test_syev_exact);
	tcase_add_test(t, test_bad_arguments);
	/* the large shapes take a while under valgrind */
	tcase_set_timeout(t, 300);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(la_suite)

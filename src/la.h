/*
 * la.h - small dense linear algebra with LAPACK's semantics; not installed.
 *
 * The problems camcal solves are small (a 12 x 12 SVD, the QR of 140 x 12
 * blocks, Cholesky of order <= ~30), so these unblocked kernels replace
 * LAPACKE/OpenBLAS and the cost of loading them.  Every matrix is
 * column-major with a leading dimension (CM() in internal.h), exactly as
 * the LAPACK routine named in each comment would take it; nothing here
 * allocates, prints or exits.
 *
 * Return values, as LAPACK's info: 0 success; -i when argument i (counting
 * from 1 in the C signature) is invalid; > 0 a numerical status given with
 * each function.
 */
#ifndef CC_LA_H
#define CC_LA_H

/*
 * dgeqrf: A = Q R for the m x n matrix a (lda >= max(1, m)).  On return R
 * is in the upper triangle; below the diagonal column i holds the
 * Householder vector v_i (v_i[i] = 1 implied), and tau[min(m, n)] the
 * scalars, so H_i = I - tau_i v_i v_i^T and Q = H_0 H_1 ... H_{k-1}.
 * dlarfg's conventions: beta = -sign(alpha) * norm, tau = 0 (H = I) when
 * the column below the diagonal is already zero; norms are computed
 * without overflow or underflow as dnrm2 does.
 */
int cc_la_geqrf(int m, int n, double *a, int lda, double *tau);

/*
 * dormqr('L', 'T'): c := Q^T c for the m x nrhs matrix c (ldc >= max(1, m)),
 * Q = H_0 ... H_{k-1} from the first k (0 <= k <= m) reflectors of
 * cc_la_geqrf in a (m rows, lda >= max(1, m)) and tau.
 */
int cc_la_ormqr_lt(int m, int nrhs, int k, const double *a, int lda,
                   const double *tau, double *c, int ldc);

/*
 * dtrtrs('U', 'N', 'N'): b := U^-1 b, U the upper triangle of the n x n a,
 * b n x nrhs.  Returns i > 0, b untouched, if U(i-1, i-1) == 0 (the first
 * such i; 1-based as LAPACK).
 */
int cc_la_trtrs_un(int n, int nrhs, const double *a, int lda, double *b,
                   int ldb);

/*
 * dpotrf('U'): A = U^T U for the symmetric n x n a, only its upper
 * triangle read; U overwrites it (the strict lower triangle is not
 * touched).  Returns i > 0 if the leading minor of order i is not positive
 * definite (or holds a NaN); the factorisation is then incomplete.
 */
int cc_la_potrf_u(int n, double *a, int lda);

/* dpotrs('U'): b := A^-1 b from the factor U of cc_la_potrf_u; b n x nrhs. */
int cc_la_potrs_u(int n, int nrhs, const double *a, int lda, double *b,
                  int ldb);

/*
 * dpotri('U'): the upper triangle of A^-1 = U^-1 U^-T overwrites the factor
 * U in a (the strict lower triangle is not touched).  Returns i > 0 if
 * U(i-1, i-1) == 0.
 */
int cc_la_potri_u(int n, double *a, int lda);

/*
 * dlansy('1', 'U'): the 1-norm (= infinity norm) of the symmetric n x n a
 * whose upper triangle is stored.  0 for n <= 0.
 */
double cc_la_norm1_sym_u(int n, const double *a, int lda);

/*
 * The reciprocal condition number in the 1-norm, 1 / (|A|_1 |A^-1|_1),
 * computed exactly (dpocon estimates it, from below in |A^-1|, so this is
 * <= dpocon's rcond).  a is the symmetric A, inv its inverse from
 * cc_la_potri_u; only the upper triangles are read.  1 for n == 0 (as
 * dpocon), 0 when either norm is zero or not finite.
 */
double cc_la_rcond_u(int n, const double *a, int lda, const double *inv,
                     int ldi);

/*
 * The same from |A|_1 already known (as dpocon's anorm argument), for when
 * A itself has been overwritten by its factor.
 */
double cc_la_rcond_anorm_u(int n, double anorm, const double *inv, int ldi);

/*
 * The length of the workspace cc_la_gesvd needs, in doubles:
 * q (q + 1) + (m < n ? m n : 0) with q = min(m, n).  0 for a bad size.
 */
long cc_la_gesvd_worksize(int m, int n);

/*
 * dgesvd('S', 'A') by one-sided Jacobi: A = U diag(s) V^T for the m x n a.
 * s[min(m, n)] receives the singular values, descending.  u (m x min(m, n),
 * ldu >= max(1, m)) receives the left singular vectors, vt (n x n,
 * ldvt >= max(1, n)) the right ones transposed (rows min(m, n).. of vt span
 * the null space when m < n); either may be NULL when not wanted (ldu,
 * ldvt are then ignored).  work has cc_la_gesvd_worksize(m, n) doubles.
 * a is overwritten.
 *
 * Hestenes' method on the columns of A (of A^T when m < n), swept until
 * every pair is orthogonal to sqrt(rows) * eps relative to the product of
 * their norms (LAPACK dgesvj's test), so the singular values are accurate
 * to a few eps relative to s[0] and often better.  Singular vectors for
 * values below ~1e-146 s[0] (including exact zeros) are completed to an
 * orthonormal basis rather than taken from the columns.
 *
 * Returns 1 if the sweeps did not converge (outputs then approximate), -3
 * if a holds a NaN or an infinity.
 */
int cc_la_gesvd(int m, int n, double *a, int lda, double *s, double *u,
                int ldu, double *vt, int ldvt, double *work);

/*
 * dsyev('N', 'U'): the eigenvalues of the symmetric n x n a, ascending, in
 * w[n], by cyclic Jacobi; only the upper triangle is read, and all of a is
 * overwritten.  For small n (the cost is ~ n^3 per sweep).  Returns 1 if
 * the sweeps did not converge, -2 if a holds a NaN or an infinity.
 */
int cc_la_syev_n(int n, double *a, int lda, double *w);

/*
 * Fold rows [nc, nc + k) of W (leading dimension ld, nc <= 16 columns)
 * into the upper triangle kept in its first nc rows: the QR of the stack,
 * R kept, the reflectors dropped.  Least-squares systems are reduced this
 * way a block at a time, so their memory does not grow with their rows.
 */
static inline int cc_la_fold(double *W, int ld, int nc, int k)
{
	double tau[16];

	if (nc > 16 || cc_la_geqrf(nc + k, nc, W, ld, tau) != 0)
		return -1;
	for (int j = 0; j < nc; j++)
		for (int i = j + 1; i < nc; i++)
			W[i + (size_t)ld * j] = 0;
	return 0;
}

#endif

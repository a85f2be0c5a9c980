/*
 * la_lapacke.c - the la.h kernels through LAPACKE/OpenBLAS, for
 * `make LA=lapacke`: the same calls, LAPACK's own implementations.  The
 * default build uses la.c (no library to load at start-up); the test
 * suite checks la.c against LAPACKE, and passes with either backend.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

#include "internal.h"
#include "la.h"

int cc_la_geqrf(int m, int n, double *a, int lda, double *tau)
{
	return LAPACKE_dgeqrf(LAPACK_COL_MAJOR, m, n, a, lda, tau);
}

int cc_la_ormqr_lt(int m, int nrhs, int k, const double *a, int lda,
                   const double *tau, double *c, int ldc)
{
	return LAPACKE_dormqr(LAPACK_COL_MAJOR, 'L', 'T', m, nrhs, k, a, lda,
	                      tau, c, ldc);
}

int cc_la_trtrs_un(int n, int nrhs, const double *a, int lda, double *b,
                   int ldb)
{
	return LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'U', 'N', 'N', n, nrhs, a,
	                           lda, b, ldb);
}

int cc_la_potrf_u(int n, double *a, int lda)
{
	return LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'U', n, a, lda);
}

int cc_la_potrs_u(int n, int nrhs, const double *a, int lda, double *b,
                  int ldb)
{
	return LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'U', n, nrhs, a, lda, b,
	                           ldb);
}

int cc_la_potri_u(int n, double *a, int lda)
{
	return LAPACKE_dpotri_work(LAPACK_COL_MAJOR, 'U', n, a, lda);
}

double cc_la_norm1_sym_u(int n, const double *a, int lda)
{
	return n <= 0 ? 0 : LAPACKE_dlansy(LAPACK_COL_MAJOR, '1', 'U', n, a, lda);
}

double cc_la_rcond_anorm_u(int n, double anorm, const double *inv, int ldi)
{
	double ni = cc_la_norm1_sym_u(n, inv, ldi);

	if (n == 0)
		return 1;
	return anorm > 0 && ni > 0 && isfinite(anorm * ni) ? 1 / (anorm * ni)
	                                                   : 0;
}

double cc_la_rcond_u(int n, const double *a, int lda, const double *inv,
                     int ldi)
{
	return cc_la_rcond_anorm_u(n, cc_la_norm1_sym_u(n, a, lda), inv, ldi);
}

long cc_la_gesvd_worksize(int m, int n)
{
	int q = m < n ? m : n;

	return m < 1 || n < 1 ? 0 : (long)q * (q + 1) + (m < n ? (long)m * n : 0);
}

int cc_la_gesvd(int m, int n, double *a, int lda, double *s, double *u,
                int ldu, double *vt, int ldvt, double *work)
{
	int q = m < n ? m : n;
	double *sup = malloc((size_t)(q > 1 ? q : 2) * sizeof *sup), dummy = 0;
	int info;

	(void)work;
	if (sup == NULL)
		return -1;
	info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, u ? 'S' : 'N', vt ? 'A' : 'N', m,
	                      n, a, lda, s, u ? u : &dummy, u ? ldu : 1,
	                      vt ? vt : &dummy, vt ? ldvt : 1, sup);
	free(sup);
	return info;
}

int cc_la_syev_n(int n, double *a, int lda, double *w)
{
	return LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', n, a, lda, w);
}

/*
 * linalg.c - the shared dense steps, through LAPACKE (see linalg.h).
 *
 * Workspaces are fixed-size arrays on the stack, large enough for the
 * blocked algorithms at these sizes: LAPACK takes its unblocked path when
 * lwork is below its optimum, so a short workspace would only be slower.
 */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "linalg.h"

enum {
	LD = CCI_LA_MAX + CCI_FOLD_ROWS,
	WORK = 64 * CCI_LA_MAX /* dgeqrf wants n nb; dgesvd 3n + 2n nb */
};

void cci_red_init(cci_reducer *r, int nc)
{
	r->nc = nc;
	r->k = 0;
	/* the triangle starts at zero; the rows below it are written before
	   they are read (fold() refuses an nc out of range) */
	for (int j = 0; j < nc && j < CCI_LA_MAX; j++)
		memset(&r->W[LD * j], 0, (size_t)nc * sizeof r->W[0]);
}

static int fold(cci_reducer *r)
{
	double tau[CCI_LA_MAX], work[WORK];
	int nc = r->nc, info;

	if (r->k == 0)
		return 0;
	if (nc < 1 || nc > CCI_LA_MAX)
		return -1;
	info = LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, nc + r->k, nc, r->W, LD,
	                           tau, work, WORK);
	if (info != 0)
		return info;
	/* R stays; below it the reflectors, overwritten by the next rows */
	for (int j = 0; j < nc; j++)
		for (int i = j + 1; i < nc; i++)
			r->W[i + LD * j] = 0;
	r->k = 0;
	return 0;
}

int cci_red_add(cci_reducer *r, const double *row)
{
	for (int j = 0; j < r->nc; j++)
		r->W[r->nc + r->k + LD * j] = row[j];
	return ++r->k == CCI_FOLD_ROWS ? fold(r) : 0;
}

int cci_red_triangle(cci_reducer *r, double *R)
{
	int nc = r->nc, info = fold(r);

	if (info != 0 || R == NULL)
		return info;
	for (int j = 0; j < nc; j++)
		for (int i = 0; i < nc; i++)
			R[i + nc * j] = r->W[i + LD * j];
	return 0;
}

int cci_red_equilibrate(cci_reducer *r, double *d)
{
	int info = fold(r);

	if (info != 0)
		return info;
	for (int j = 0; j < r->nc; j++) {
		double s = 0;
		for (int i = 0; i <= j; i++)
			s = hypot(s, r->W[i + LD * j]);
		if (!(s > 0))
			return -1;
		d[j] = 1 / s;
		for (int i = 0; i <= j; i++)
			r->W[i + LD * j] *= d[j];
	}
	return 0;
}

int cci_red_svd(cci_reducer *r, double *sv, double *Vt)
{
	double A[CCI_LA_MAX * CCI_LA_MAX];
	int nc = r->nc, info = cci_red_triangle(r, A);

	if (info != 0)
		return info;
	return cci_svd(nc, nc, A, nc, sv, NULL, 1, Vt, nc);
}

int cci_svd(int m, int n, double *a, int lda, double *s, double *u, int ldu,
            double *vt, int ldvt)
{
	double work[WORK], dummy = 0;

	if (m < 1 || n < 1 || m > CCI_LA_MAX || n > CCI_LA_MAX)
		return -1;
	return LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, u ? 'S' : 'N',
	                           vt ? 'A' : 'N', m, n, a, lda, s,
	                           u ? u : &dummy, u ? ldu : 1,
	                           vt ? vt : &dummy, vt ? ldvt : 1, work, WORK);
}

int cci_sym_eig(int n, double *a, int lda, double *w)
{
	double work[WORK];

	if (n < 1 || n > CCI_LA_MAX)
		return -1;
	return LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'V', 'U', n, a, lda, w, work,
	                          WORK);
}

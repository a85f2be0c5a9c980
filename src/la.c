/*
 * la.c - unblocked dense kernels with LAPACK's semantics (see la.h).
 *
 * QR and Cholesky follow the reference LAPACK routines line for line in
 * their unblocked forms (dgeqr2/dlarfg/dlarf, dpotf2, dtrti2/dlauu2), so
 * the results agree with LAPACK's to rounding.  The SVD and the symmetric
 * eigenvalues use Jacobi methods instead of bidiagonal/tridiagonal QR:
 * a few dozen lines, accurate, and fast enough at these sizes.
 */
#include <float.h>
#include <math.h>
#include <stddef.h>

#include "internal.h"
#include "la.h"

enum { MAX_SWEEPS = 60 };

static int imax1(int a)
{
	return a > 1 ? a : 1;
}

/*
 * x . y with four partial sums: the dependency chain of one sum would cost
 * a floating-point add latency per element.
 */
static double dot(int n, const double *x, const double *y)
{
	double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
	int i = 0;

	for (; i + 4 <= n; i += 4) {
		s0 += x[i] * y[i];
		s1 += x[i + 1] * y[i + 1];
		s2 += x[i + 2] * y[i + 2];
		s3 += x[i + 3] * y[i + 3];
	}
	for (; i < n; i++)
		s0 += x[i] * y[i];
	return (s0 + s2) + (s1 + s3);
}

/*
 * dnrm2 by Blue's algorithm (as LAPACK 3.10's dnrm2.f90): the squares are
 * summed in three ranges so that none overflows or underflows.  The
 * thresholds are those of dnrm2 for IEEE double.
 */
static double nrm2(int n, const double *x, int inc)
{
	const double tsml = 0x1p-511, tbig = 0x1p486;
	const double ssml = 0x1p537, sbig = 0x1p-538;
	double asml = 0, amed = 0, abig = 0;
	int notbig = 1;

	for (int i = 0; i < n; i++) {
		double ax = fabs(x[(size_t)i * (size_t)inc]);
		if (ax > tbig) {
			abig += (ax * sbig) * (ax * sbig);
			notbig = 0;
		} else if (ax < tsml) {
			if (notbig)
				asml += (ax * ssml) * (ax * ssml);
		} else {
			amed += ax * ax;
		}
	}
	if (abig > 0) {
		if (amed > 0 || isnan(amed))
			abig += (amed * sbig) * sbig;
		return sqrt(abig) / sbig;
	}
	if (asml > 0) {
		if (amed > 0 || isnan(amed)) {
			double lo = sqrt(asml) / ssml, hi = sqrt(amed), r;
			if (lo > hi) {
				r = lo, lo = hi, hi = r;
			}
			r = lo / hi;
			return hi * sqrt(1 + r * r);
		}
		return sqrt(asml) / ssml;
	}
	return sqrt(amed);
}

/* dlapy2: sqrt(x^2 + y^2) without needless overflow. */
static double lapy2(double x, double y)
{
	double w = fmax(fabs(x), fabs(y)), z = fmin(fabs(x), fabs(y));

	if (isnan(x) || isnan(y))
		return isnan(y) ? y : x;
	if (z == 0 || w > DBL_MAX)
		return w;
	z /= w;
	return w * sqrt(1 + z * z);
}

/*
 * dlarfg: the reflector H = I - tau v v^T with H (alpha; x) = (beta; 0),
 * v = (1; x'), for the n-vector (*alpha; x) (x has n - 1 entries, stride
 * inc).  *alpha becomes beta and x becomes x'.
 */
static double larfg(int n, double *alpha, double *x, int inc)
{
	/* dlamch('S') / dlamch('E'), dlamch's eps being 2^-53 */
	const double safmin = DBL_MIN / 0x1p-53;
	double xnorm, beta, tau, a = *alpha, r;
	int knt = 0;

	if (n <= 1)
		return 0;
	xnorm = nrm2(n - 1, x, inc);
	if (xnorm == 0)
		return 0;
	beta = -copysign(lapy2(a, xnorm), a);
	if (fabs(beta) < safmin) {
		/* xnorm and beta may be inaccurate: rescale and recompute */
		do {
			knt++;
			for (int i = 0; i < n - 1; i++)
				x[(size_t)i * (size_t)inc] /= safmin;
			beta /= safmin;
			a /= safmin;
		} while (fabs(beta) < safmin && knt < 20);
		xnorm = nrm2(n - 1, x, inc);
		beta = -copysign(lapy2(a, xnorm), a);
	}
	tau = (beta - a) / beta;
	r = 1 / (a - beta);
	for (int i = 0; i < n - 1; i++)
		x[(size_t)i * (size_t)inc] *= r;
	for (int j = 0; j < knt; j++)
		beta *= safmin;
	*alpha = beta;
	return tau;
}

/*
 * dlarf('L'): c := (I - tau v v^T) c for the len x ncols c, v = (1; vt)
 * with vt the len - 1 entries after v[0] (v[0] itself is not read).
 */
static void larf_left(int len, const double *v, double tau, double *c,
                      int ldc, int ncols)
{
	if (tau == 0)
		return;
	for (int j = 0; j < ncols; j++) {
		double *cj = c + (size_t)ldc * (size_t)j;
		double w = tau * (cj[0] + dot(len - 1, v + 1, cj + 1));

		cj[0] -= w;
		for (int i = 1; i < len; i++)
			cj[i] -= w * v[i];
	}
}

int cc_la_geqrf(int m, int n, double *a, int lda, double *tau)
{
	int k = m < n ? m : n;

	if (m < 0)
		return -1;
	if (n < 0)
		return -2;
	if (lda < imax1(m))
		return -4;
	for (int i = 0; i < k; i++) {
		double *aii = &CM(a, lda, i, i);
		tau[i] = larfg(m - i, aii, aii + 1, 1);
		if (i + 1 < n)
			larf_left(m - i, aii, tau[i], aii + lda, lda, n - i - 1);
	}
	return 0;
}

int cc_la_ormqr_lt(int m, int nrhs, int k, const double *a, int lda,
                   const double *tau, double *c, int ldc)
{
	if (m < 0)
		return -1;
	if (nrhs < 0)
		return -2;
	if (k < 0 || k > m)
		return -3;
	if (lda < imax1(m))
		return -5;
	if (ldc < imax1(m))
		return -8;
	/* Q^T = H_{k-1} ... H_0: H_0 is applied first */
	for (int i = 0; i < k; i++)
		larf_left(m - i, &CM(a, lda, i, i), tau[i], &CM(c, ldc, i, 0),
		          ldc, nrhs);
	return 0;
}

/* b := U^-1 b, column by column as dtrsm('L', 'U', 'N', 'N'). */
static void trsm_un(int n, int nrhs, const double *a, int lda, double *b,
                    int ldb)
{
	for (int j = 0; j < nrhs; j++) {
		double *bj = b + (size_t)ldb * (size_t)j;
		for (int k = n - 1; k >= 0; k--) {
			const double *ak = a + (size_t)lda * (size_t)k;
			if (bj[k] == 0)
				continue;
			bj[k] /= ak[k];
			for (int i = 0; i < k; i++)
				bj[i] -= bj[k] * ak[i];
		}
	}
}

/* b := U^-T b, as dtrsm('L', 'U', 'T', 'N'). */
static void trsm_ut(int n, int nrhs, const double *a, int lda, double *b,
                    int ldb)
{
	for (int j = 0; j < nrhs; j++) {
		double *bj = b + (size_t)ldb * (size_t)j;
		for (int i = 0; i < n; i++) {
			const double *ai = a + (size_t)lda * (size_t)i;
			bj[i] = (bj[i] - dot(i, ai, bj)) / ai[i];
		}
	}
}

int cc_la_trtrs_un(int n, int nrhs, const double *a, int lda, double *b,
                   int ldb)
{
	if (n < 0)
		return -1;
	if (nrhs < 0)
		return -2;
	if (lda < imax1(n))
		return -4;
	if (ldb < imax1(n))
		return -6;
	for (int i = 0; i < n; i++)
		if (CM(a, lda, i, i) == 0)
			return i + 1;
	trsm_un(n, nrhs, a, lda, b, ldb);
	return 0;
}

int cc_la_potrf_u(int n, double *a, int lda)
{
	if (n < 0)
		return -1;
	if (lda < imax1(n))
		return -3;
	/* dpotf2: row j of U from the rows above it */
	for (int j = 0; j < n; j++) {
		double *aj = a + (size_t)lda * (size_t)j;
		double ajj = aj[j] - dot(j, aj, aj);
		if (!(ajj > 0)) {
			aj[j] = ajj;
			return j + 1;
		}
		ajj = sqrt(ajj);
		aj[j] = ajj;
		for (int c = j + 1; c < n; c++) {
			double *ac = a + (size_t)lda * (size_t)c;
			ac[j] = (ac[j] - dot(j, aj, ac)) / ajj;
		}
	}
	return 0;
}

int cc_la_potrs_u(int n, int nrhs, const double *a, int lda, double *b,
                  int ldb)
{
	if (n < 0)
		return -1;
	if (nrhs < 0)
		return -2;
	if (lda < imax1(n))
		return -4;
	if (ldb < imax1(n))
		return -6;
	trsm_ut(n, nrhs, a, lda, b, ldb);
	trsm_un(n, nrhs, a, lda, b, ldb);
	return 0;
}

/* dtrti2('U', 'N'): U := U^-1 in place; U has no zero on its diagonal. */
static void trti2_un(int n, double *a, int lda)
{
	for (int j = 0; j < n; j++) {
		double *aj = a + (size_t)lda * (size_t)j, ajj;
		aj[j] = 1 / aj[j];
		ajj = -aj[j];
		/* column j above the diagonal := U^-1(0:j, 0:j) * it (dtrmv) */
		for (int k = 0; k < j; k++) {
			const double *ak = a + (size_t)lda * (size_t)k;
			double t = aj[k];
			if (t == 0)
				continue;
			for (int i = 0; i < k; i++)
				aj[i] += t * ak[i];
			aj[k] = t * ak[k];
		}
		for (int i = 0; i < j; i++)
			aj[i] *= ajj;
	}
}

/* dlauu2('U'): the upper triangle of U U^T overwrites U. */
static void lauu2_u(int n, double *a, int lda)
{
	for (int i = 0; i < n; i++) {
		double *ai = a + (size_t)lda * (size_t)i, aii = ai[i];
		double t = 0;
		for (int c = i; c < n; c++)
			t += CM(a, lda, i, c) * CM(a, lda, i, c);
		ai[i] = t;
		for (int r = 0; r < i; r++) {
			double sum = aii * ai[r];
			for (int c = i + 1; c < n; c++)
				sum += CM(a, lda, r, c) * CM(a, lda, i, c);
			ai[r] = sum;
		}
	}
}

int cc_la_potri_u(int n, double *a, int lda)
{
	if (n < 0)
		return -1;
	if (lda < imax1(n))
		return -3;
	for (int i = 0; i < n; i++)
		if (CM(a, lda, i, i) == 0)
			return i + 1;
	trti2_un(n, a, lda);
	lauu2_u(n, a, lda);
	return 0;
}

double cc_la_norm1_sym_u(int n, const double *a, int lda)
{
	double norm = 0;

	/* column j of the full matrix: rows 0..j of column j, then row j */
	for (int j = 0; j < n; j++) {
		double s = 0;
		for (int i = 0; i <= j; i++)
			s += fabs(CM(a, lda, i, j));
		for (int c = j + 1; c < n; c++)
			s += fabs(CM(a, lda, j, c));
		if (s > norm || isnan(s))
			norm = s;
	}
	return norm;
}

double cc_la_rcond_anorm_u(int n, double anorm, const double *inv, int ldi)
{
	double inorm;

	if (n <= 0)
		return 1;
	inorm = cc_la_norm1_sym_u(n, inv, ldi);
	if (!(anorm > 0 && inorm > 0) || !isfinite(anorm) || !isfinite(inorm))
		return 0;
	return 1 / anorm / inorm;
}

double cc_la_rcond_u(int n, const double *a, int lda, const double *inv,
                     int ldi)
{
	return cc_la_rcond_anorm_u(n, cc_la_norm1_sym_u(n, a, lda), inv, ldi);
}

/* ---- one-sided Jacobi SVD ---- */

/*
 * Squared column norms below this (after scaling max |a| into [0.5, 1))
 * are treated as zero: their rotations would work on subnormal numbers.
 */
#define TINY (DBL_MIN / DBL_EPSILON)

/* (x, y) := (c x - s y, s x + c y) */
static void rot(int n, double *x, double *y, double c, double s)
{
	for (int i = 0; i < n; i++) {
		double xi = x[i], yi = y[i];
		x[i] = c * xi - s * yi;
		y[i] = s * xi + c * yi;
	}
}

static void swap_cols(int n, double *x, double *y)
{
	for (int i = 0; i < n; i++) {
		double t = x[i];
		x[i] = y[i];
		y[i] = t;
	}
}

/*
 * Orthogonalise columns p and q of x (r rows) by one rotation if they are
 * not yet orthogonal to tol; the same rotation goes to columns p and q of
 * v (nv rows) when v is not NULL.  d holds the squared column norms, kept
 * up to date (de Rijk's update, recomputed where it would cancel).
 * Returns 1 if it rotated.
 */
static int jacobi_pair(int r, double *x, int ldx, double *v, int ldv,
                       int nv, double *d, int p, int q, double tol)
{
	double *xp = x + (size_t)ldx * (size_t)p, *xq = x + (size_t)ldx * (size_t)q;
	double al = d[p], be = d[q], g, zeta, t, c;

	if (al < TINY || be < TINY)
		return 0;
	g = dot(r, xp, xq);
	if (!(fabs(g) > tol * sqrt(al) * sqrt(be)))
		return 0;
	/* tan of the smaller angle that zeroes the inner product */
	zeta = (be - al) / (2 * g);
	if (fabs(zeta) > 1e150)
		t = 0.5 / zeta;
	else
		t = copysign(1, zeta) / (fabs(zeta) + sqrt(1 + zeta * zeta));
	c = 1 / sqrt(1 + t * t);
	rot(r, xp, xq, c, c * t);
	if (v)
		rot(nv, v + (size_t)ldv * (size_t)p, v + (size_t)ldv * (size_t)q,
		    c, c * t);
	d[p] = al - t * g;
	d[q] = be + t * g;
	if (d[p] < 0.5 * al)
		d[p] = dot(r, xp, xp);
	if (d[q] < 0.5 * be)
		d[q] = dot(r, xq, xq);
	return 1;
}

/* Move the longest of columns p.. of x (and v) to p: de Rijk's pivoting. */
static void pivot(int r, int c, double *x, int ldx, double *v, int ldv,
                  double *d, int p)
{
	int k = p;
	double t;

	for (int q = p + 1; q < c; q++)
		if (d[q] > d[k])
			k = q;
	if (k == p)
		return;
	t = d[p], d[p] = d[k], d[k] = t;
	swap_cols(r, x + (size_t)ldx * (size_t)p, x + (size_t)ldx * (size_t)k);
	if (v)
		swap_cols(c, v + (size_t)ldv * (size_t)p,
		          v + (size_t)ldv * (size_t)k);
}

/*
 * Hestenes: rotate the columns of the r x c x (r >= c) until they are
 * mutually orthogonal, accumulating the rotations into v (c x c) unless it
 * is NULL.  Row-cyclic sweeps, each pivot column first made the longest
 * of those left (de Rijk, 1989), which saves a sweep or two on random
 * matrices and more on graded ones.  d[c] is workspace.  Returns 0, or 1
 * after MAX_SWEEPS sweeps.
 */
static int hestenes(int r, int c, double *x, int ldx, double *v, int ldv,
                    double *d)
{
	const double tol = sqrt((double)r) * DBL_EPSILON;

	for (int sweep = 0; sweep < MAX_SWEEPS; sweep++) {
		int rotated = 0;
		for (int j = 0; j < c; j++) {
			const double *xj = x + (size_t)ldx * (size_t)j;
			d[j] = dot(r, xj, xj);
		}
		for (int p = 0; p + 1 < c; p++) {
			pivot(r, c, x, ldx, v, ldv, d, p);
			for (int q = p + 1; q < c; q++)
				rotated += jacobi_pair(r, x, ldx, v, ldv, c, d, p, q,
				                       tol);
		}
		if (!rotated)
			return 0;
	}
	return 1;
}

/*
 * The singular values as the column norms of x (r x c), sorted descending
 * together with the columns of x and of v (c x c, may be NULL).
 */
static void sort_columns(int r, int c, double *x, int ldx, double *v,
                         int ldv, double *s)
{
	for (int j = 0; j < c; j++)
		s[j] = nrm2(r, x + (size_t)ldx * (size_t)j, 1);
	for (int j = 0; j + 1 < c; j++) {
		int k = j;
		for (int i = j + 1; i < c; i++)
			if (s[i] > s[k])
				k = i;
		if (k == j)
			continue;
		double t = s[j];
		s[j] = s[k];
		s[k] = t;
		swap_cols(r, x + (size_t)ldx * (size_t)j, x + (size_t)ldx * (size_t)k);
		if (v)
			swap_cols(c, v + (size_t)ldv * (size_t)j,
			          v + (size_t)ldv * (size_t)k);
	}
}

/*
 * Fill each all-zero column of the r x c q (r >= c, the other columns
 * orthonormal) with a unit vector orthogonal to all the others: the
 * canonical vector least represented in the columns, orthogonalised twice
 * (Gram-Schmidt twice is enough).
 */
static void complete_basis(int r, int c, double *q, int ldq)
{
	for (int j = 0; j < c; j++) {
		double *qj = q + (size_t)ldq * (size_t)j, best = HUGE_VAL, nrm;
		int zero = 1, k = 0;

		for (int i = 0; i < r && zero; i++)
			zero = qj[i] == 0;
		if (!zero)
			continue;
		for (int i = 0; i < r; i++) {
			double w = 0;
			for (int l = 0; l < c; l++)
				w += CM(q, ldq, i, l) * CM(q, ldq, i, l);
			if (w < best)
				best = w, k = i;
		}
		qj[k] = 1;
		for (int pass = 0; pass < 2; pass++)
			for (int l = 0; l < c; l++) {
				const double *ql = q + (size_t)ldq * (size_t)l;
				double h;
				if (l == j)
					continue;
				h = dot(r, ql, qj);
				for (int i = 0; i < r; i++)
					qj[i] -= h * ql[i];
			}
		nrm = nrm2(r, qj, 1);
		for (int i = 0; i < r; i++)
			qj[i] /= nrm;
	}
}

/*
 * q (r x c, ld ldq, r >= c) := the columns of x divided by s, those whose
 * s is too small for that (their directions are noise) completed to an
 * orthonormal set instead.
 */
static void normalise_columns(int r, int c, const double *x, int ldx,
                              const double *s, double *q, int ldq)
{
	for (int j = 0; j < c; j++) {
		const double *xj = x + (size_t)ldx * (size_t)j;
		double *qj = q + (size_t)ldq * (size_t)j;
		int small = s[j] * s[j] < TINY;
		for (int i = 0; i < r; i++)
			qj[i] = small ? 0 : xj[i] / s[j];
	}
	complete_basis(r, c, q, ldq);
}

/* The exponent e with max |a| = f 2^e, f in [0.5, 1); -1 if not finite. */
static int scale_exponent(int m, int n, const double *a, int lda, int *e)
{
	double amax = 0;

	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++) {
			double t = fabs(CM(a, lda, i, j));
			if (!(t <= DBL_MAX))
				return -1;
			if (t > amax)
				amax = t;
		}
	frexp(amax, e);
	return 0;
}

static void transpose_square(int n, double *a, int lda)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < j; i++) {
			double t = CM(a, lda, i, j);
			CM(a, lda, i, j) = CM(a, lda, j, i);
			CM(a, lda, j, i) = t;
		}
}

long cc_la_gesvd_worksize(int m, int n)
{
	long q = m < n ? m : n;

	if (m < 0 || n < 0)
		return 0;
	return q * (q + 1) + (m < n ? (long)m * n : 0);
}

/* m >= n: Jacobi on the columns of a itself, V accumulated in work. */
static int gesvd_tall(int m, int n, double *a, int lda, double *s, double *u,
                      int ldu, double *vt, int ldvt, double *work)
{
	double *v = vt ? work : NULL, *d = work + (size_t)n * (size_t)n;
	int info;

	if (v)
		for (int j = 0; j < n; j++)
			for (int i = 0; i < n; i++)
				CM(v, n, i, j) = i == j;
	info = hestenes(m, n, a, lda, v, n, d);
	sort_columns(m, n, a, lda, v, n, s);
	if (u)
		normalise_columns(m, n, a, lda, s, u, ldu);
	if (vt)
		for (int j = 0; j < n; j++)
			for (int i = 0; i < n; i++)
				CM(vt, ldvt, j, i) = CM(v, n, i, j);
	return info;
}

/*
 * m <= n: Jacobi on the columns of A^T = V S U^T, copied into work scaled
 * by 2^-e (a is not touched), U accumulated only if wanted; V's last
 * n - m columns complete the basis.
 */
static int gesvd_wide(int m, int n, const double *a, int lda, int e,
                      double *s, double *u, int ldu, double *vt, int ldvt,
                      double *work)
{
	double *x = work, *d = work + (size_t)m * (size_t)n, *w = d + m;
	int info;

	for (int j = 0; j < m; j++)
		for (int i = 0; i < n; i++)
			CM(x, n, i, j) = ldexp(CM(a, lda, j, i), -e);
	if (!u)
		w = NULL;
	if (w)
		for (int j = 0; j < m; j++)
			for (int i = 0; i < m; i++)
				CM(w, m, i, j) = i == j;
	info = hestenes(n, m, x, n, w, m, d);
	sort_columns(n, m, x, n, w, m, s);
	if (u)
		for (int j = 0; j < m; j++)
			for (int i = 0; i < m; i++)
				CM(u, ldu, i, j) = CM(w, m, i, j);
	if (vt) {
		/* V by columns in vt, then transposed in place */
		normalise_columns(n, m, x, n, s, vt, ldvt);
		for (int j = m; j < n; j++)
			for (int i = 0; i < n; i++)
				CM(vt, ldvt, i, j) = 0;
		complete_basis(n, n, vt, ldvt);
		transpose_square(n, vt, ldvt);
	}
	return info;
}

int cc_la_gesvd(int m, int n, double *a, int lda, double *s, double *u,
                int ldu, double *vt, int ldvt, double *work)
{
	int q = m < n ? m : n, e, info;

	if (m < 0)
		return -1;
	if (n < 0)
		return -2;
	if (lda < imax1(m))
		return -4;
	if (u && ldu < imax1(m))
		return -7;
	if (vt && ldvt < imax1(n))
		return -9;
	if (q == 0)
		return 0;
	if (!s)
		return -5;
	if (!work)
		return -10;
	if (scale_exponent(m, n, a, lda, &e) != 0)
		return -3;
	/*
	 * An exact scaling keeps the squares of the entries in range.  The
	 * vectors taken from the columns need no accumulated rotations: a
	 * square A goes by its transpose when only V is wanted.
	 */
	if (m > n || (m == n && (u || !vt))) {
		for (int j = 0; j < n; j++)
			for (int i = 0; i < m; i++)
				CM(a, lda, i, j) = ldexp(CM(a, lda, i, j), -e);
		info = gesvd_tall(m, n, a, lda, s, u, ldu, vt, ldvt, work);
	} else {
		info = gesvd_wide(m, n, a, lda, e, s, u, ldu, vt, ldvt, work);
	}
	for (int j = 0; j < q; j++)
		s[j] = ldexp(s[j], e);
	return info;
}

/* ---- symmetric eigenvalues by cyclic Jacobi ---- */

/*
 * Zero a(p, q) of the full symmetric a by the rotation in the (p, q)
 * plane, with Rutishauser's updates (Golub & Van Loan, sec. 8.5.2).
 */
static void sym_rotate(int n, double *a, int lda, int p, int q)
{
	double apq = CM(a, lda, p, q), theta, t, c, s, tau;

	theta = (CM(a, lda, q, q) - CM(a, lda, p, p)) / (2 * apq);
	if (fabs(theta) > 1e150)
		t = 0.5 / theta;
	else
		t = copysign(1, theta) / (fabs(theta) + sqrt(1 + theta * theta));
	c = 1 / sqrt(1 + t * t);
	s = t * c;
	tau = s / (1 + c);
	CM(a, lda, p, p) -= t * apq;
	CM(a, lda, q, q) += t * apq;
	CM(a, lda, p, q) = CM(a, lda, q, p) = 0;
	for (int r = 0; r < n; r++) {
		double g, h;
		if (r == p || r == q)
			continue;
		g = CM(a, lda, r, p);
		h = CM(a, lda, r, q);
		CM(a, lda, r, p) = CM(a, lda, p, r) = g - s * (h + g * tau);
		CM(a, lda, r, q) = CM(a, lda, q, r) = h + s * (g - h * tau);
	}
}

int cc_la_syev_n(int n, double *a, int lda, double *w)
{
	const double eps = DBL_EPSILON;
	double amax = 0;
	int e, info = 1;

	if (n < 0)
		return -1;
	if (lda < imax1(n))
		return -3;
	if (n == 0)
		return 0;
	for (int j = 0; j < n; j++)
		for (int i = 0; i <= j; i++) {
			double t = fabs(CM(a, lda, i, j));
			if (!(t <= DBL_MAX))
				return -2;
			if (t > amax)
				amax = t;
		}
	/* the upper triangle, scaled exactly, mirrored into the lower */
	frexp(amax, &e);
	for (int j = 0; j < n; j++)
		for (int i = 0; i <= j; i++)
			CM(a, lda, j, i) = CM(a, lda, i, j) =
				ldexp(CM(a, lda, i, j), -e);
	/*
	 * Rotate while an off-diagonal entry is not negligible against its
	 * two diagonal entries (Demmel and Veselic's test, stricter than one
	 * against |A|): the errors stay ~ eps |A| as dsyev's, and smaller
	 * for the small eigenvalues of graded definite matrices.
	 */
	for (int sweep = 0; sweep < MAX_SWEEPS && info; sweep++) {
		info = 0;
		for (int p = 0; p + 1 < n; p++)
			for (int q = p + 1; q < n; q++) {
				double apq = fabs(CM(a, lda, p, q));
				if (apq <= TINY ||
				    apq <= eps * sqrt(fabs(CM(a, lda, p, p))) *
				           sqrt(fabs(CM(a, lda, q, q))))
					continue;
				sym_rotate(n, a, lda, p, q);
				info = 1;
			}
	}
	for (int i = 0; i < n; i++) {
		double d = ldexp(CM(a, lda, i, i), e);
		int k = i;
		for (; k > 0 && w[k - 1] > d; k--)
			w[k] = w[k - 1];
		w[k] = d;
	}
	return info;
}

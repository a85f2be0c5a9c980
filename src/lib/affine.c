/*
 * affine.c - affine projection matrices (1.21) and their weak-perspective
 * form (1.22), Theorem 2.
 *
 * The fit solves p = A P + b for the eight entries of M = (A b) by linear
 * least squares.  As in dlt.c, the n x 6 system [X Y Z 1 | x y] (Hartley
 * normalised) is never stored: its rows are folded, a block at a time, into
 * a 6 x 6 upper triangle by Householder QR.  The triangle's leading 4 x 4
 * block R11 and its next two columns R12 give the solution R11 Theta = R12
 * (QR of the augmented matrix), and its leading 3 x 3 block has the
 * singular values of the centred points, which decides planarity.
 */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "internal.h"

#include "linalg.h"
#include "spread.h"

/* Why a coplanar rig cannot do (design §2.1). */
#define COPLANAR \
	"the affine camera needs 4 non-coplanar points (section 1.2.5); " \
	"views of a plane calibrate a perspective camera jointly"

enum {
	NC = 6,  /* columns: X Y Z 1 (unknowns) | x y (right-hand sides) */
	NU = 4   /* unknowns per image coordinate */
};

/* A below this (sigma2 / sigma1) has rank < 2: not an affine camera. */
#define RANK_TOL 1e-10


/* Fold the normalised system into the NC x NC triangle T (col-major). */
static int reduce(const cc_corr *pts, size_t n, const cci_hartley *h,
                  double T[NC * NC])
{
	cci_reducer r;

	cci_red_init(&r, NC);
	for (size_t i = 0; i < n; i++) {
		double row[NC] = { h->s3 * (pts[i].X - h->c3[0]),
		                   h->s3 * (pts[i].Y - h->c3[1]),
		                   h->s3 * (pts[i].Z - h->c3[2]), 1,
		                   h->s2 * (pts[i].x - h->c2[0]),
		                   h->s2 * (pts[i].y - h->c2[1]) };
		if (cci_red_add(&r, row) != 0)
			return -1;
	}
	return cci_red_triangle(&r, T);
}

/*
 * R11 Theta = R12, then undo the normalisation: with P' = s3 (P - c3) and
 * p' = s2 (p - c2), p' = A' P' + b' becomes A = (s3 / s2) A' and
 * b = c2 + b' / s2 - A c3.
 */
static cc_status solve(const double T[NC * NC], const cci_hartley *h,
                       double M[2][4], cc_error *err)
{
	double B[NU * 2];

	for (int r = 0; r < 2; r++)
		for (int j = 0; j < NU; j++)
			CM(B, NU, j, r) = CM(T, NC, j, NU + r);
	if (LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'U', 'N', 'N', NU, 2, T, NC,
	                        B, NU) != 0)
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the affine least-squares triangle is singular");
	for (int r = 0; r < 2; r++) {
		for (int j = 0; j < 3; j++)
			M[r][j] = CM(B, NU, j, r) * h->s3 / h->s2;
		M[r][3] = h->c2[r] + CM(B, NU, 3, r) / h->s2 -
		          cci_dot3(M[r], h->c3);
	}
	return CC_OK;
}

/* Singular values of the 2 x 3 block A of M, descending. */
static int singular_values(double M[2][4], double sv[2])
{
	double A[6];

	for (int r = 0; r < 2; r++)
		for (int j = 0; j < 3; j++)
			CM(A, 2, r, j) = M[r][j];
	return cci_svd(2, 3, A, 2, sv, NULL, 1, NULL, 1);
}

void cc_affine_wp_M(const cc_affine_wp *w, double M[2][4])
{
	for (int j = 0; j < 3; j++) {
		M[0][j] = w->scale * (w->k * w->R[0][j] + w->s * w->R[1][j]);
		M[1][j] = w->scale * w->R[1][j];
	}
	M[0][3] = w->scale * (w->k * w->t2[0] + w->s * w->t2[1]);
	M[1][3] = w->scale * w->t2[1];
}

/*
 * How well w rebuilds M, relative to the size of the terms summed: a row
 * of A against its norm (|a1| >= |s a2|, so that bounds both terms), b1
 * against max(|b1|, |s b2|), b2 against itself.
 */
static double rebuild_error(double M[2][4], const cc_affine_wp *w)
{
	double N[2][4], e = 0;

	cc_affine_wp_M(w, N);
	for (int r = 0; r < 2; r++) {
		double na = cci_norm3(M[r]);
		double nb = fmax(fabs(M[r][3]), r == 0 ? fabs(w->s * M[1][3]) : 0);
		for (int j = 0; j < 3; j++)
			e = fmax(e, fabs(N[r][j] - M[r][j]) / na);
		if (N[r][3] != M[r][3])
			e = fmax(e, fabs(N[r][3] - M[r][3]) / nb);
	}
	return e;
}

/*
 * Derivation of (1.22) from M (Theorem 2).  With a1, a2 the rows of A,
 * r1, r2 the (orthonormal) rows of R2 and sigma = 1/Z_r, (1.22) reads
 *     a2 = sigma r2,    a1 = sigma (k r1 + s r2),
 *     b  = sigma (k t2x + s t2y, t2y),
 * i.e. A A^T = sigma^2 K2 K2^T = sigma^2 [k^2 + s^2, s; s, 1]: a
 * Cholesky-like factorisation of A A^T by an upper triangle whose (2, 2)
 * entry is pulled out as the scale.  Reading it off,
 *     sigma^2 = |a2|^2,   s = a1.a2 / |a2|^2,
 *     k^2 sigma^2 = |a1 - s a2|^2   (= |a1 x a2|^2 / |a2|^2),
 * and R2 = K2^-1 A / sigma, t2 = K2^-1 b / sigma:
 *     r2 = a2 / sigma,   r1 = (a1 - s a2) / (k sigma),
 *     t2y = b2 / sigma,  t2x = (b1 - s b2) / (k sigma).
 * r1 is orthogonal to r2 by construction (a1 - s a2 is the part of a1
 * orthogonal to a2), and rank A = 2 makes k != 0.
 *
 * The signs: only sigma^2 and k^2 are fixed.  k > 0 is imposed (the
 * aspect ratio; k < 0 would be a mirrored pixel axis, the role alpha > 0
 * plays in (1.14)).  Then sigma = eps |a2|, and A = sigma K2 R2 with K2
 * fixed by A A^T forces R2 to carry eps: the two solutions are
 *     (sigma, k, s, r1, r2, t2)  and  (-sigma, k, s, -r1, -r2, -t2),
 * both rebuilding M exactly.  r3 = r1 x r2 is the same for both, so both
 * R are proper: R_alt = diag(-1, -1, 1) R, the camera turned by pi about
 * its optical axis with the reference depth Z_r negated.
 */
static void weak_perspective(double M[2][4], cc_affine_wp *w)
{
	double u[3], na2 = cci_norm3(M[1]), nu, c;

	w->scale = na2;
	w->s = cci_dot3(M[0], M[1]) / (na2 * na2);
	for (int j = 0; j < 3; j++)
		u[j] = M[0][j] - w->s * M[1][j];
	/* a second Gram-Schmidt pass makes r1.r2 rounding-small even when
	   a1 is nearly parallel to a2; s absorbs the correction so that
	   a1 = u + s a2 still holds */
	c = cci_dot3(u, M[1]) / (na2 * na2);
	w->s += c;
	for (int j = 0; j < 3; j++)
		u[j] -= c * M[1][j];
	nu = cci_norm3(u);
	w->k = nu / na2;
	for (int j = 0; j < 3; j++) {
		w->R[0][j] = u[j] / nu;
		w->R[1][j] = M[1][j] / na2;
	}
	cci_cross3(w->R[0], w->R[1], w->R[2]);
	w->t2[1] = M[1][3] / na2;
	w->t2[0] = (M[0][3] - w->s * M[1][3]) / nu;
}

/* The other sign of Theorem 2 (see above). */
static void other_sign(const cc_affine_wp *w, cc_affine_wp *alt)
{
	*alt = *w;
	alt->scale = -w->scale;
	for (int j = 0; j < 3; j++) {
		alt->R[0][j] = -w->R[0][j];
		alt->R[1][j] = -w->R[1][j];
	}
	alt->t2[0] = -w->t2[0];
	alt->t2[1] = -w->t2[1];
}

cc_status cc_affine_decompose(double M[2][4], cc_affine_wp *wp,
                              cc_affine_wp *alt, double *rebuild,
                              cc_error *err)
{
	double sv[2], e;
	cc_affine_wp other;

	if (M == NULL || wp == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "cc_affine_decompose: no matrix or result");
	for (int i = 0; i < 8; i++)
		if (!isfinite(M[i / 4][i % 4]))
			return cci_fail(err, CC_ERR_INVAL, NULL, 0,
			               "the affine matrix is not finite");
	if (singular_values(M, sv) != 0)
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the SVD of the affine matrix did not converge");
	if (!(sv[1] > RANK_TOL * sv[0]))
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the affine matrix A has rank below 2 "
		               "(sigma2/sigma1 = %.3g): the image points are "
		               "collinear, so they do not determine an affine "
		               "camera", sv[0] > 0 ? sv[1] / sv[0] : 0.0);
	weak_perspective(M, wp);
	other_sign(wp, &other);
	e = fmax(rebuild_error(M, wp), rebuild_error(M, &other));
	if (rebuild != NULL)
		*rebuild = e;
	if (!(e <= CC_AFFINE_TOL))
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the weak-perspective form does not reproduce the "
		               "affine matrix (relative difference %.3g)", e);
	if (alt != NULL)
		*alt = other;
	return CC_OK;
}

void cc_affine_project(const cc_affine *a, const double P[3], double p[2])
{
	for (int r = 0; r < 2; r++)
		p[r] = cci_dot3(a->M[r], P) + a->M[r][3];
}

void cc_affine_reprojection(const cc_affine *a, const cc_corr *pts,
                            size_t n, double *rms, double *max)
{
	double sse = 0, worst = 0;

	for (size_t i = 0; i < n; i++) {
		double P[3] = { pts[i].X, pts[i].Y, pts[i].Z }, p[2], d;
		cc_affine_project(a, P, p);
		d = hypot(pts[i].x - p[0], pts[i].y - p[1]);
		sse += d * d;
		worst = fmax(worst, d);
	}
	if (rms != NULL)
		*rms = n > 0 ? sqrt(sse / (double)n) : 0;
	if (max != NULL)
		*max = worst;
}

cc_status cc_affine_fit(const cc_corr *pts, size_t n, cc_affine *a,
                        cc_error *err)
{
	double T[NC * NC];
	cci_hartley h;
	cc_status s;

	if ((pts == NULL && n > 0) || a == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "cc_affine_fit: no points or no result");
	memset(a, 0, sizeof *a);
	if (n < 4)
		return cci_fail(err, CC_ERR_TOOFEW, NULL, 0,
		               "%zu points: the affine camera needs at least 4",
		               n);
	if (!cci_corr_finite(pts, n))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		               "a coordinate is not finite");
	if ((s = cci_rig_check(pts, n, NULL, "an affine camera", COPLANAR, &h,
	                       &a->planarity, err)) != CC_OK) {
		/* not the --joint advice: an affine camera is one view's fit */
		if (err != NULL && err->why == CC_WHY_COPLANAR)
			err->why = CC_WHY_NONE;
		return s;
	}
	if (reduce(pts, n, &h, T) != 0)
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		                "the QR reduction of the affine system failed");
	if ((s = solve(T, &h, a->M, err)) != CC_OK)
		return s;
	if (singular_values(a->M, a->sv) != 0)
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the SVD of the affine matrix did not converge");
	s = cc_affine_decompose(a->M, &a->wp, &a->wp_alt, &a->rebuild, err);
	if (s != CC_OK)
		return s;
	cc_affine_reprojection(a, pts, n, &a->rms, &a->max);
	return CC_OK;
}

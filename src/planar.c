/*
 * planar.c - closed-form calibration from views of a planar target
 * (Zhang, PAMI 2000); see planar.h.  Equation numbers (n) are Zhang's.
 *
 * Every least-squares system here (the spread of a view's points, the
 * homography DLT, Zhang's V b = 0) is folded, a block of rows at a time,
 * into a small upper triangle by Householder QR, as in dlt.c: the
 * triangle has the singular values and right singular vectors of the
 * whole system, and memory does not grow with points or views.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "la.h"
#include "planar.h"

enum { NMAX = 9, BLK = 64, LD = NMAX + BLK };

/* A system of nc <= NMAX columns: rows [0, nc) of W hold the triangle,
   the k rows below it wait to be folded in. */
typedef struct {
	int nc, k;
	double W[LD * NMAX]; /* column-major, leading dimension LD */
} reducer;

static void red_init(reducer *r, int nc)
{
	r->nc = nc;
	r->k = 0;
	memset(r->W, 0, sizeof r->W);
}

static int red_fold(reducer *r)
{
	if (r->k == 0)
		return 0;
	/* the folded rows are refilled before they are read again */
	if (cc_la_fold(r->W, LD, r->nc, r->k) != 0)
		return -1;
	r->k = 0;
	return 0;
}

static int red_add(reducer *r, const double *row)
{
	for (int j = 0; j < r->nc; j++)
		CM(r->W, LD, r->nc + r->k, j) = row[j];
	return ++r->k == BLK ? red_fold(r) : 0;
}

/*
 * Scale the columns to unit norm, d[j] = 1 / old norm (Q^T keeps column
 * norms, so this is the equilibration of the whole system).  Returns -1
 * when a column is zero: that unknown is not constrained at all.
 */
static int red_equilibrate(reducer *r, double *d)
{
	if (red_fold(r) != 0)
		return -1;
	for (int j = 0; j < r->nc; j++) {
		double s = 0;
		for (int i = 0; i <= j; i++)
			s = hypot(s, CM(r->W, LD, i, j));
		if (!(s > 0))
			return -1;
		d[j] = 1 / s;
		for (int i = 0; i <= j; i++)
			CM(r->W, LD, i, j) *= d[j];
	}
	return 0;
}

/* Singular values (descending) and V^T (nc x nc, column-major). */
static int red_svd(reducer *r, double *sv, double *Vt)
{
	double A[NMAX * NMAX], work[NMAX * (NMAX + 1)];
	int nc = r->nc;

	if (red_fold(r) != 0)
		return -1;
	for (int j = 0; j < nc; j++)
		for (int i = 0; i < nc; i++)
			A[i + nc * j] = CM(r->W, LD, i, j);
	return cc_la_gesvd(nc, nc, A, nc, sv, NULL, 1, Vt, nc, work) != 0 ? -1
	                                                                  : 0;
}

static void mul3(double A[3][3], double B[3][3], double C[3][3])
{
	double P[3][3];

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			P[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] +
			          A[i][2] * B[2][j];
	memcpy(C, P, sizeof P);
}

/* ------------------------------------------------------------------ */
/* The plane of a view                                                 */

/* T from the right singular vectors: rows e1, e2 in the plane, e3 = e1 x e2
   (rather than the third singular vector) so that det T_R = +1. */
static void frame_from(const double *Vt, const double c[3], double T[4][4])
{
	double e[3][3];

	for (int j = 0; j < 3; j++) {
		e[0][j] = Vt[0 + 3 * j];
		e[1][j] = Vt[1 + 3 * j];
	}
	cc_cross3(e[0], e[1], e[2]);
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 3; j++)
			T[i][j] = e[i][j];
		T[i][3] = -cc_dot3(e[i], c);
		T[3][i] = 0;
	}
	T[3][3] = 1;
}

cc_status cc_plane_frame(const cc_corr *pts, size_t n, double T[4][4],
                         double *thickness, cc_error *err)
{
	double c[3] = { 0 }, sv[3], Vt[9], cmax, th;
	reducer r;

	if ((pts == NULL && n > 0) || T == NULL)
		return CC_ERR_INVAL;
	if (thickness != NULL)
		*thickness = 1;
	if (n < 3)
		return cc_fail(err, CC_ERR_TOOFEW, NULL, 0,
		               "%zu points: a plane needs at least 3", n);
	if (!cc_corr_finite(pts, n))
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "a coordinate is not finite");
	for (size_t i = 0; i < n; i++)
		c[0] += pts[i].X, c[1] += pts[i].Y, c[2] += pts[i].Z;
	for (int k = 0; k < 3; k++)
		c[k] /= (double)n;
	red_init(&r, 3);
	for (size_t i = 0; i < n; i++) {
		double d[3] = { pts[i].X - c[0], pts[i].Y - c[1],
		                pts[i].Z - c[2] };
		if (red_add(&r, d) != 0)
			return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
			               "the QR of the centred points failed");
	}
	if (red_svd(&r, sv, Vt) != 0)
		return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the SVD of the centred points failed");
	/* coincident to rounding: the spread is lost in the centroid's ulp */
	cmax = fmax(fabs(c[0]), fmax(fabs(c[1]), fabs(c[2])));
	if (!(sv[0] > 1e-12 * sqrt((double)n) * cmax) || !(sv[0] > 0))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "all 3D points of the view coincide");
	if (sv[1] < CC_PLANE_TOL * sv[0])
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the 3D points of the view are collinear: they "
		               "do not fix a plane");
	th = sv[2] / sv[0];
	frame_from(Vt, c, T);
	if (thickness != NULL)
		*thickness = th;
	if (!(th < CC_PLANE_TOL))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the 3D points of the view are not planar "
		               "(thickness %.3g of their extent): calibrate "
		               "this view with the DLT", th);
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* Homography of a view, (2) and Appendix A (the linear part)          */

/* Plane coordinates q = T P (T NULL: P). */
static void to_plane(double T[4][4], const cc_corr *c, double q[3])
{
	double P[3] = { c->X, c->Y, c->Z };

	if (T == NULL) {
		memcpy(q, P, sizeof P);
		return;
	}
	for (int i = 0; i < 3; i++)
		q[i] = T[i][0] * P[0] + T[i][1] * P[1] + T[i][2] * P[2] +
		       T[i][3];
}

/* A 2D point set: centroid, Hartley scale (mean |s (p - c)| = sqrt 2),
   and its spread as the scatter's largest and smallest eigenvalues. */
typedef struct {
	double c[2], s;
	double ev_max, ev_min;
	double sum[2], dist, S[3]; /* accumulators: sum p; sum |p - c|;
	                              scatter xx, xy, yy */
} spread2;

static void spread_finish(spread2 *a, size_t n)
{
	double m = (a->S[0] + a->S[2]) / 2;
	double r = hypot((a->S[0] - a->S[2]) / 2, a->S[1]);

	a->ev_max = m + r;
	a->ev_min = fmax(m - r, 0);
	a->s = a->dist > 0 ? sqrt(2.0) * (double)n / a->dist : 1;
}

static void spread_add(spread2 *a, double x, double y)
{
	double dx = x - a->c[0], dy = y - a->c[1];

	a->dist += hypot(dx, dy);
	a->S[0] += dx * dx, a->S[1] += dx * dy, a->S[2] += dy * dy;
}

/* Two passes over the view: centroids, then spreads and |Z'|. */
static void hom_stats(const cc_corr *pts, size_t n, double T[4][4],
                      spread2 *q, spread2 *p, double *off)
{
	double q3[3], z2 = 0;

	memset(q, 0, sizeof *q);
	memset(p, 0, sizeof *p);
	for (size_t i = 0; i < n; i++) {
		to_plane(T, &pts[i], q3);
		q->sum[0] += q3[0], q->sum[1] += q3[1];
		p->sum[0] += pts[i].x, p->sum[1] += pts[i].y;
	}
	for (int k = 0; k < 2; k++) {
		q->c[k] = q->sum[k] / (double)n;
		p->c[k] = p->sum[k] / (double)n;
	}
	for (size_t i = 0; i < n; i++) {
		to_plane(T, &pts[i], q3);
		spread_add(q, q3[0], q3[1]);
		spread_add(p, pts[i].x, pts[i].y);
		z2 += q3[2] * q3[2];
	}
	spread_finish(q, n);
	spread_finish(p, n);
	/* comparable to cc_plane_frame's thickness sigma3 / sigma1 */
	*off = q->ev_max > 0 ? sqrt(z2 / q->ev_max) : 0;
}

/* No spread beyond the rounding of the centroid (as cc_plane_frame). */
static int coincident(const spread2 *a, size_t n)
{
	double cmax = fmax(fabs(a->c[0]), fabs(a->c[1]));

	return !(a->ev_max > 0) ||
	       !(sqrt(a->ev_max / (double)n) > 1e-12 * cmax);
}

/* The refusals that can be read off the point sets themselves. */
static cc_status hom_check(const spread2 *q, const spread2 *p, size_t n,
                           double off, cc_error *err)
{
	double tol2 = CC_PLANE_TOL * CC_PLANE_TOL;

	if (coincident(q, n))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "all plane points of the view coincide");
	if (q->ev_min < tol2 * q->ev_max)
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the plane points of the view are collinear: "
		               "a homography needs 4 points, no 3 collinear");
	if (!(off < CC_PLANE_TOL))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the points are off the plane Z = 0 of the "
		               "frame (%.3g of their extent)", off);
	if (coincident(p, n))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "all pixels of the view coincide");
	if (p->ev_min < tol2 * p->ev_max)
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the pixels of the view are collinear: the "
		               "plane is seen edge-on (it contains the camera "
		               "centre)");
	return CC_OK;
}

/* The normalised 2n x 9 DLT system, folded; h the null vector. */
static cc_status hom_solve(const cc_corr *pts, size_t n, double T[4][4],
                           const spread2 *q, const spread2 *p, double h[9],
                           cc_error *err)
{
	double sv[9], Vt[81];
	reducer r;

	red_init(&r, 9);
	for (size_t i = 0; i < n; i++) {
		double q3[3], a[3], x, y, row[9];
		to_plane(T, &pts[i], q3);
		a[0] = q->s * (q3[0] - q->c[0]);
		a[1] = q->s * (q3[1] - q->c[1]);
		a[2] = 1;
		x = p->s * (pts[i].x - p->c[0]);
		y = p->s * (pts[i].y - p->c[1]);
		/* x (h3 . a) = h1 . a and y (h3 . a) = h2 . a */
		for (int j = 0; j < 3; j++)
			row[j] = a[j], row[3 + j] = 0, row[6 + j] = -x * a[j];
		if (red_add(&r, row) != 0)
			goto numeric;
		for (int j = 0; j < 3; j++)
			row[j] = 0, row[3 + j] = a[j], row[6 + j] = -y * a[j];
		if (red_add(&r, row) != 0)
			goto numeric;
	}
	if (red_svd(&r, sv, Vt) != 0)
		goto numeric;
	/* the normalised system has sv[0] ~ n: 1e-10 is far above rounding
	   and far below any real second singular value */
	if (!(sv[7] > 1e-10 * sv[0]))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the homography is not unique (sigma8/sigma1 = "
		               "%.3g): the view needs 4 points, no 3 of them "
		               "collinear", sv[7] / sv[0]);
	for (int j = 0; j < 9; j++)
		h[j] = Vt[8 + 9 * j];
	return CC_OK;
numeric:
	return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
	               "the factorisation of the homography system failed");
}

static double det3(double A[3][3])
{
	return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
	       A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
	       A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

/* H = Np^-1 Hn Nq, ||H||_F = 1, the points in front (h3 . q > 0). */
static cc_status hom_denorm(const double h[9], const spread2 *q,
                            const spread2 *p, const cc_corr *pts, size_t n,
                            double T[4][4], double H[3][3], cc_error *err)
{
	double Hn[3][3], f = 0;
	double Pi[3][3] = { { 1 / p->s, 0, p->c[0] }, { 0, 1 / p->s, p->c[1] },
	                    { 0, 0, 1 } };
	double Nq[3][3] = { { q->s, 0, -q->s * q->c[0] },
	                    { 0, q->s, -q->s * q->c[1] }, { 0, 0, 1 } };
	size_t front = 0;

	memcpy(Hn, h, sizeof Hn);
	/* in normalised units Hn is well scaled: |det| / ||Hn||^3 is a
	   scale-free test of a plane through the camera centre */
	if (!(fabs(det3(Hn)) > 1e-12))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the homography is singular: the plane is seen "
		               "edge-on");
	mul3(Pi, Hn, H);
	mul3(H, Nq, H);
	for (int i = 0; i < 9; i++)
		f = hypot(f, H[i / 3][i % 3]);
	for (size_t i = 0; i < n; i++) {
		double q3[3];
		to_plane(T, &pts[i], q3);
		front += H[2][0] * q3[0] + H[2][1] * q3[1] + H[2][2] > 0;
	}
	if (2 * front < n)
		f = -f;
	for (int i = 0; i < 9; i++)
		H[i / 3][i % 3] /= f;
	return CC_OK;
}

static cc_status hom_rms(const cc_corr *pts, size_t n, double T[4][4],
                         double H[3][3], double *rms, cc_error *err)
{
	double sse = 0;

	for (size_t i = 0; i < n; i++) {
		double q3[3], m[3];
		to_plane(T, &pts[i], q3);
		for (int r = 0; r < 3; r++)
			m[r] = H[r][0] * q3[0] + H[r][1] * q3[1] + H[r][2];
		sse += pow(pts[i].x - m[0] / m[2], 2) +
		       pow(pts[i].y - m[1] / m[2], 2);
	}
	if (!isfinite(sse))
		return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the homography maps a point to infinity");
	*rms = sqrt(sse / (double)n);
	return CC_OK;
}

cc_status cc_homography(const cc_corr *pts, size_t n, double T[4][4],
                        double H[3][3], double *rms, cc_error *err)
{
	spread2 q, p;
	double off, h[9], e = 0;
	cc_status s;

	if ((pts == NULL && n > 0) || H == NULL)
		return CC_ERR_INVAL;
	if (n < 4)
		return cc_fail(err, CC_ERR_TOOFEW, NULL, 0,
		               "%zu points: a homography needs at least 4", n);
	if (!cc_corr_finite(pts, n))
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "a coordinate is not finite");
	hom_stats(pts, n, T, &q, &p, &off);
	if ((s = hom_check(&q, &p, n, off, err)) != CC_OK)
		return s;
	if ((s = hom_solve(pts, n, T, &q, &p, h, err)) != CC_OK)
		return s;
	if ((s = hom_denorm(h, &q, &p, pts, n, T, H, err)) != CC_OK)
		return s;
	if ((s = hom_rms(pts, n, T, H, &e, err)) != CC_OK)
		return s;
	if (rms != NULL)
		*rms = e;
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* Intrinsics from the homographies, §3.1 and Appendix B               */

/* v_ij of (7): h_i^T B h_j = v_ij . b, h_i the i-th column of H. */
static void vij(double H[3][3], int i, int j, double v[6])
{
	v[0] = H[0][i] * H[0][j];
	v[1] = H[0][i] * H[1][j] + H[1][i] * H[0][j];
	v[2] = H[1][i] * H[1][j];
	v[3] = H[2][i] * H[0][j] + H[0][i] * H[2][j];
	v[4] = H[2][i] * H[1][j] + H[1][i] * H[2][j];
	v[5] = H[2][i] * H[2][j];
}

/*
 * The pixel shift c: the mean image of the plane origins (the targets'
 * centroids with cc_plane_frame), a stand-in for the principal point.
 * The algebraic least squares of (9) depends on the pixel frame, and in
 * the shifted frame it does better: with 0.3 px noise, the worst errors
 * of alpha and beta over 500 synthetic 20-view sets drop from 4.6% and
 * 6.1% to 3.2% and 3.4% (exact data are exact either way).
 */
static void zhang_centre(double (*H)[3][3], int nviews, double c[2])
{
	int m = 0;

	c[0] = c[1] = 0;
	for (int k = 0; k < nviews; k++) {
		double x = H[k][0][2] / H[k][2][2], y = H[k][1][2] / H[k][2][2];
		if (isfinite(x) && isfinite(y))
			c[0] += x, c[1] += y, m++;
	}
	if (m > 0)
		c[0] /= m, c[1] /= m;
}

/* Fold the two rows (8) of every view, in the shifted pixels, each H
   scaled to unit norm so that the views weigh alike. */
static cc_status zhang_rows(double (*H)[3][3], int nviews, int zero_skew,
                            const double c[2], reducer *r, cc_error *err)
{
	double N[3][3] = { { 1, 0, -c[0] }, { 0, 1, -c[1] }, { 0, 0, 1 } };

	red_init(r, zero_skew ? 5 : 6);
	for (int k = 0; k < nviews; k++) {
		double G[3][3], f = 0, v11[6], v12[6], v22[6], row[2][6];
		mul3(N, H[k], G);
		for (int i = 0; i < 9; i++)
			f = hypot(f, G[i / 3][i % 3]);
		if (!(f > 0) || !isfinite(f))
			return cc_fail(err, CC_ERR_INVAL, NULL, 0,
			               "homography %d is zero or not finite", k);
		for (int i = 0; i < 9; i++)
			G[i / 3][i % 3] /= f;
		vij(G, 0, 1, v12);
		vij(G, 0, 0, v11);
		vij(G, 1, 1, v22);
		for (int j = 0; j < 6; j++)
			row[0][j] = v12[j], row[1][j] = v11[j] - v22[j];
		for (int e = 0; e < 2; e++) {
			/* zero skew: B12 = 0 exactly, its column removed */
			if (zero_skew)
				memmove(&row[e][1], &row[e][2], 4 * sizeof row[e][0]);
			if (red_add(r, row[e]) != 0)
				return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
				               "the QR of Zhang's system failed");
		}
	}
	return CC_OK;
}

/*
 * b from (9).  The unknowns differ in scale by up to alpha^2, so the
 * columns are equilibrated first (for B11 ... B33 this is Hartley's
 * isotropic pixel scaling, without knowing the image size), then
 * b = D b'.  It leaves the estimate nearly as it is, but makes the
 * singular values scale-free: the rank test and info->cond then mean the
 * same for any focal length (unequilibrated, good sets reach
 * sigma5/sigma1 = 5e-8, too close to rounding for a rank test).
 */
static cc_status zhang_solve(reducer *r, int zero_skew, double b[6],
                             cc_zhang_info *info, cc_error *err)
{
	double d[6], sv[6] = { 0 }, Vt[36], x[6];
	int nc = r->nc;

	if (red_equilibrate(r, d) != 0)
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "an entry of B is not constrained by the views");
	if (red_svd(r, sv, Vt) != 0)
		return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the SVD of Zhang's system did not converge");
	memcpy(info->sv, sv, sizeof sv);
	info->gap = sv[nc - 2] > 0 ? sv[nc - 1] / sv[nc - 2] : 1;
	info->cond = sv[nc - 2] > 0 ? sv[0] / sv[nc - 2] : HUGE_VAL;
	/* exact degeneracy leaves sv[nc-2] at rounding level (1e-16) */
	if (!(sv[nc - 2] > 1e-10 * sv[0]))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the views do not determine B (sigma%d/sigma1 "
		               "= %.3g): the planes are all parallel (Zhang "
		               "section 3.3), e.g. one pose translated or "
		               "turned about its normal", nc - 1,
		               sv[nc - 2] / sv[0]);
	for (int j = 0; j < nc; j++)
		x[j] = d[j] * Vt[(nc - 1) + nc * j];
	if (zero_skew) {
		b[0] = x[0], b[1] = 0;
		memcpy(&b[2], &x[1], 4 * sizeof b[0]);
	} else
		memcpy(b, x, 6 * sizeof b[0]);
	return CC_OK;
}

/*
 * Appendix B, with u0 = gamma v0 / beta - B13 alpha^2 / lambda (from
 * B = lambda K^-T K^-1; some printings have / alpha).  Zhang's
 * (alpha, beta, gamma) become camcal's by gamma = -alpha cot(theta),
 * beta_zhang = beta / sin(theta) (1.14).
 */
static cc_status zhang_intrinsics(const double bb[6], int zero_skew,
                                  const double c[2], cc_intrinsics *in,
                                  cc_error *err)
{
	double b[6], d, w, v0, lam, al, be, ga, u0, th;
	double sg = bb[0] < 0 ? -1 : 1; /* b is known up to sign */

	for (int j = 0; j < 6; j++)
		b[j] = sg * bb[j];
	d = b[0] * b[2] - b[1] * b[1];
	w = b[1] * b[3] - b[0] * b[4];
	v0 = w / d;
	lam = b[5] - (b[3] * b[3] + v0 * w) / b[0];
	/* the leading minors of B are b0, d and lambda d */
	if (!(b[0] > 0 && d > 0 && lam > 0))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "B = K^-T K^-1 from the views is not positive "
		               "definite (B11 %.3g, minor %.3g, lambda %.3g): "
		               "the homographies are not of one camera (a "
		               "wrong point order, outliers, or views too "
		               "close to parallel)", b[0], d, lam);
	al = sqrt(lam / b[0]);
	be = sqrt(lam * b[0] / d);
	ga = -b[1] * al * al * be / lam;
	u0 = ga * v0 / be - b[3] * al * al / lam;
	th = zero_skew ? CC_PI / 2 : atan2(al, -ga);
	in->alpha = al;
	in->theta_deg = cc_deg(th);
	in->beta = zero_skew ? be : be * sin(th);
	in->x0 = u0 + c[0];
	in->y0 = v0 + c[1];
	if (!isfinite(in->alpha) || !isfinite(in->beta) ||
	    !isfinite(in->theta_deg) || !isfinite(in->x0) || !isfinite(in->y0))
		return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the intrinsics are not finite");
	return CC_OK;
}

cc_status cc_zhang_K(double (*H)[3][3], int nviews, int zero_skew,
                     cc_intrinsics *in, cc_zhang_info *info, cc_error *err)
{
	int need = zero_skew ? 2 : 3;
	double c[2], b[6] = { 0 };
	cc_zhang_info tmp;
	reducer r;
	cc_status s;

	if (H == NULL || in == NULL || nviews < 0)
		return CC_ERR_INVAL;
	if (info == NULL)
		info = &tmp;
	memset(info, 0, sizeof *info);
	/* (8): two constraints a view; b has 6 unknowns up to scale, 5 with
	   B12 = 0 */
	if (nviews < need)
		return cc_fail(err, CC_ERR_TOOFEW, NULL, 0,
		               "%d view%s: Zhang's closed form needs at least "
		               "%d views of the plane%s", nviews,
		               nviews == 1 ? "" : "s", need,
		               zero_skew ? "" : " (2 with zero skew)");
	zhang_centre(H, nviews, c);
	if ((s = zhang_rows(H, nviews, zero_skew, c, &r, err)) != CC_OK)
		return s;
	info->nunknown = r.nc;
	info->nrows = 2 * nviews;
	if ((s = zhang_solve(&r, zero_skew, b, info, err)) != CC_OK)
		return s;
	if ((s = zhang_intrinsics(b, zero_skew, c, in, err)) != CC_OK)
		return s;
	/*
	 * Noise lifts an exactly degenerate system above the rank test, so
	 * near-parallel views can still give a (meaningless) camera.  On
	 * synthetic 0.3 px data, good view sets (3-20 views, 15-55 degree
	 * tilts) stay below cond 4e3 / gap 0.15 (95%: 350 / 0.03), while
	 * most parallel sets exceed cond 1e3 or gap 0.1.
	 */
	if (info->cond > 1e3 || info->gap > 0.1)
		cc_warn(err, "Zhang's system is poorly conditioned (cond %.3g, "
		        "gap %.3g): the views are close to parallel or not of "
		        "one camera (skew with zero skew imposed?); the "
		        "intrinsics may be far off", info->cond, info->gap);
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* Poses, §3.1 and Appendix C                                          */

/* x = K^-1 h by back substitution (K upper triangular). */
static void k_solve(double K[3][3], const double h[3], double x[3])
{
	x[2] = h[2];
	x[1] = (h[1] - K[1][2] * x[2]) / K[1][1];
	x[0] = (h[0] - K[0][1] * x[1] - K[0][2] * x[2]) / K[0][0];
}

/* The rotation nearest Q in Frobenius norm, U diag(1, 1, det) V^T
   (Appendix C, with the det fixed so that R is proper). */
static cc_status nearest_rotation(double Q[3][3], double R[3][3],
                                  cc_error *err)
{
	double A[9], U[9], Vt[9], sv[3], work[64], dU, dV;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			A[i + 3 * j] = Q[i][j];
	if (cc_la_gesvd(3, 3, A, 3, sv, U, 3, Vt, 3, work) != 0)
		return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the SVD of the rotation estimate failed");
	{
		double Um[3][3], Vm[3][3];
		for (int i = 0; i < 9; i++) {
			Um[i % 3][i / 3] = U[i];
			Vm[i % 3][i / 3] = Vt[i];
		}
		dU = det3(Um), dV = det3(Vm);
	}
	for (int j = 0; j < 3; j++)
		U[j + 3 * 2] *= dU * dV < 0 ? -1 : 1;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			R[i][j] = U[i] * Vt[3 * j] + U[i + 3] * Vt[1 + 3 * j] +
			          U[i + 6] * Vt[2 + 3 * j];
	return CC_OK;
}

cc_status cc_planar_pose(const cc_intrinsics *in, double H[3][3],
                         double R[3][3], double t[3], cc_error *err)
{
	double K[3][3], x[3][3], r3[3], Q[3][3], n1, l;
	int finite = 1;

	if (in == NULL || H == NULL || R == NULL || t == NULL)
		return CC_ERR_INVAL;
	cc_camera_K(in, K);
	for (int i = 0; i < 9; i++)
		finite &= isfinite(K[i / 3][i % 3]) != 0;
	if (!finite || K[0][0] == 0 || K[1][1] == 0)
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "the intrinsics give a singular K");
	/* x[c] = K^-1 h_c, h_c the c-th column of H */
	for (int c = 0; c < 3; c++) {
		double h[3] = { H[0][c], H[1][c], H[2][c] };
		k_solve(K, h, x[c]);
	}
	n1 = sqrt(cc_dot3(x[0], x[0]));
	if (!(n1 > 0) || !isfinite(n1) || !(fabs(det3(H)) > 0))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the homography is singular");
	/* H = K (r1 r2 t) / l (2): l from ||r1|| = 1, its sign from the
	   plane origin being in front (t3 = l h33 > 0) */
	l = (x[2][2] < 0 ? -1 : 1) / n1;
	for (int c = 0; c < 3; c++)
		for (int r = 0; r < 3; r++)
			x[c][r] *= l;
	cc_cross3(x[0], x[1], r3);
	for (int r = 0; r < 3; r++) {
		Q[r][0] = x[0][r];
		Q[r][1] = x[1][r];
		Q[r][2] = r3[r];
		t[r] = x[2][r];
	}
	return nearest_rotation(Q, R, err);
}

void cc_planar_pose_world(double R[3][3], const double t[3], double T[4][4],
                          double Rw[3][3], double tw[3])
{
	double A[3][3], b[3];

	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 3; j++)
			A[i][j] = T == NULL ? R[i][j]
			                    : R[i][0] * T[0][j] + R[i][1] * T[1][j] +
			                      R[i][2] * T[2][j];
		b[i] = t[i] + (T == NULL ? 0
		                         : R[i][0] * T[0][3] + R[i][1] * T[1][3] +
		                           R[i][2] * T[2][3]);
	}
	memcpy(Rw, A, sizeof A);
	memcpy(tw, b, sizeof b);
}

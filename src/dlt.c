/*
 * dlt.c - the linear estimate of the projection matrix (§1.3.1).
 *
 * The 2n x 12 system (1.24) is never stored: its rows are reduced, a block
 * at a time, into a 12 x 12 upper triangle R by Householder QR.  R has the
 * singular values and right singular vectors of the whole system, so the
 * SVD of R gives m, and memory stays constant in n.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "la.h"

enum { NP = 12, BLK = 128 /* rows per block, an even number */ };

/* Hartley normalisation: p' = s (p - c). */
typedef struct {
	double c3[3], s3; /* world points */
	double c2[2], s2; /* pixels */
} hartley;

/* Planarity tests on the centred 3D points (SPEC §2.1). */
static cc_status check_geometry(const cc_corr *pts, size_t n,
                                const unsigned char *mask, size_t m,
                                hartley *h, double *planarity, cc_error *err)
{
	double S[9] = { 0 }, ev[3], d3 = 0, d2 = 0;

	for (size_t i = 0; i < n; i++) {
		if (mask && !mask[i])
			continue;
		double d[3] = { pts[i].X - h->c3[0], pts[i].Y - h->c3[1],
		                pts[i].Z - h->c3[2] };
		double e[2] = { pts[i].x - h->c2[0], pts[i].y - h->c2[1] };
		for (int a = 0; a < 3; a++)
			for (int b = 0; b < 3; b++)
				S[a + 3 * b] += d[a] * d[b];
		d3 += sqrt(cc_dot3(d, d));
		d2 += hypot(e[0], e[1]);
	}
	if (cc_la_syev_n(3, S, 3, ev) != 0)
		return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "eigenvalues of the point scatter failed");
	/* ev ascending; singular values of the centred points are sqrt(ev) */
	if (!(ev[2] > 0) || d3 == 0)
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "all 3D points coincide");
	*planarity = sqrt(fmax(ev[0], 0) / ev[2]);
	if (sqrt(fmax(ev[1], 0) / ev[2]) < 1e-6)
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the 3D points are collinear: a camera needs "
		               "points spread in three dimensions");
	if (*planarity < 1e-6)
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the 3D points are coplanar (thickness %.3g of "
		               "their extent): one view of a planar target "
		               "leaves a 4-dimensional null space (section 1.3.1); "
		               "use a non-coplanar rig, or 3 or more views of the "
		               "plane with --joint", *planarity);
	if (*planarity < 1e-3)
		cc_warn(err, "the 3D points are nearly coplanar (thickness %.3g "
		        "of their extent): the camera is poorly determined",
		        *planarity);
	if (d2 == 0)
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "all pixel positions are identical");
	h->s3 = sqrt(3.0) * (double)m / d3;
	h->s2 = sqrt(2.0) * (double)m / d2;
	return CC_OK;
}

static void centroids(const cc_corr *pts, size_t n, const unsigned char *mask,
                      size_t m, hartley *h)
{
	double c[5] = { 0 };

	for (size_t i = 0; i < n; i++) {
		if (mask && !mask[i])
			continue;
		c[0] += pts[i].X, c[1] += pts[i].Y, c[2] += pts[i].Z;
		c[3] += pts[i].x, c[4] += pts[i].y;
	}
	for (int k = 0; k < 3; k++)
		h->c3[k] = c[k] / (double)m;
	h->c2[0] = c[3] / (double)m;
	h->c2[1] = c[4] / (double)m;
}

/* Append the two rows of (1.24) for one point at row r of W (ld rows). */
static void put_rows(double *W, int ld, int r, const double P[4], double x,
                     double y)
{
	for (int j = 0; j < 4; j++) {
		CM(W, ld, r, j) = P[j];
		CM(W, ld, r, 4 + j) = 0;
		CM(W, ld, r, 8 + j) = -x * P[j];
		CM(W, ld, r + 1, j) = 0;
		CM(W, ld, r + 1, 4 + j) = P[j];
		CM(W, ld, r + 1, 8 + j) = -y * P[j];
	}
}

/* Reduce the (normalised) system to the 12 x 12 triangle R (col-major). */
static int reduce(const cc_corr *pts, size_t n, const unsigned char *mask,
                  const hartley *h, double R[NP * NP])
{
	enum { LD = NP + BLK };
	double W[LD * NP];
	int k = 0;

	memset(W, 0, sizeof W);
	for (size_t i = 0; i < n; i++) {
		if (mask && !mask[i])
			continue;
		double P[4] = { h->s3 * (pts[i].X - h->c3[0]),
		                h->s3 * (pts[i].Y - h->c3[1]),
		                h->s3 * (pts[i].Z - h->c3[2]), 1 };
		put_rows(W, LD, NP + k, P, h->s2 * (pts[i].x - h->c2[0]),
		         h->s2 * (pts[i].y - h->c2[1]));
		k += 2;
		if (k == BLK) {
			if (cc_la_fold(W, LD, NP, k) != 0)
				return -1;
			k = 0;
		}
	}
	if (k > 0 && cc_la_fold(W, LD, NP, k) != 0)
		return -1;
	for (int j = 0; j < NP; j++)
		for (int i = 0; i < NP; i++)
			CM(R, NP, i, j) = CM(W, LD, i, j);
	return 0;
}

/* M = T2^-1 Mn T3, then scaled to ||a3|| = 1. */
static void denormalise(const double m[NP], const hartley *h, double M[3][4])
{
	double Mn[3][4], a3;

	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 4; c++)
			Mn[r][c] = m[4 * r + c];
	for (int r = 0; r < 3; r++) {
		/* row r of T2^-1 Mn: rows 0, 1 are Mn_r / s2 + c2_r Mn_2 */
		double row[4];
		for (int c = 0; c < 4; c++)
			row[c] = r < 2 ? Mn[r][c] / h->s2 + h->c2[r] * Mn[2][c]
			               : Mn[2][c];
		/* times T3 = [s3 I, -s3 c3; 0 1] */
		for (int c = 0; c < 3; c++)
			M[r][c] = row[c] * h->s3;
		M[r][3] = row[3] - h->s3 * (row[0] * h->c3[0] +
		                            row[1] * h->c3[1] + row[2] * h->c3[2]);
	}
	a3 = sqrt(cc_dot3(M[2], M[2]));
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 4; c++)
			M[r][c] /= a3;
}

/* Sign of M: the majority of the points in front (a3.P + b3 > 0). */
static void orient(const cc_corr *pts, size_t n, const unsigned char *mask,
                   size_t m, double M[3][4])
{
	size_t front = 0;

	for (size_t i = 0; i < n; i++)
		if (!mask || mask[i])
			front += M[2][0] * pts[i].X + M[2][1] * pts[i].Y +
		         M[2][2] * pts[i].Z + M[2][3] > 0;
	if (2 * front < m)
		for (int r = 0; r < 3; r++)
			for (int c = 0; c < 4; c++)
				M[r][c] = -M[r][c];
}

static cc_status solve(const double R[NP * NP], cc_dlt_result *res,
                       double m[NP], cc_error *err)
{
	double A[NP * NP], Vt[NP * NP], work[NP * (NP + 1)];

	memcpy(A, R, sizeof A);
	if (cc_la_gesvd(NP, NP, A, NP, res->sv, NULL, 1, Vt, NP, work) != 0)
		return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the SVD of the DLT system did not converge");
	for (int j = 0; j < NP; j++)
		m[j] = CM(Vt, NP, NP - 1, j);
	res->cond = res->sv[10] > 0 ? res->sv[0] / res->sv[10] : HUGE_VAL;
	res->gap = res->sv[10] > 0 ? res->sv[11] / res->sv[10] : 1;
	return CC_OK;
}

cc_status cc_dlt(const cc_corr *pts, size_t n, unsigned flags,
                 cc_dlt_result *res, cc_error *err)
{
	return cc_dlt_masked(pts, n, NULL, flags, res, err);
}

cc_status cc_dlt_masked(const cc_corr *pts, size_t n,
                        const unsigned char *mask, unsigned flags,
                        cc_dlt_result *res, cc_error *err)
{
	double R[NP * NP], m[NP];
	hartley h;
	cc_status s;
	size_t used = n;
	/* sigma_11 / sigma_1 below this: a null space of dimension > 1 */
	double rank_tol;

	if ((pts == NULL && n > 0) || res == NULL)
		return CC_ERR_INVAL;
	memset(res, 0, sizeof *res);
	if (mask != NULL)
		for (size_t i = used = 0; i < n; i++)
			used += mask[i] != 0;
	if (used < 6)
		return cc_fail(err, CC_ERR_TOOFEW, NULL, 0,
		               "%zu points: the linear method needs at least 6",
		               used);
	if (!cc_corr_finite(pts, n))
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "a coordinate is not finite");
	centroids(pts, n, mask, used, &h);
	s = check_geometry(pts, n, mask, used, &h, &res->planarity, err);
	if (s != CC_OK)
		return s;
	res->normalized = !(flags & CC_DLT_NO_NORMALIZE);
	if (!res->normalized) {
		memset(&h, 0, sizeof h);
		h.s2 = h.s3 = 1;
	}
	if (reduce(pts, n, mask, &h, R) != 0)
		return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the QR reduction of the DLT system failed");
	s = solve(R, res, m, err);
	if (s != CC_OK)
		return s;
	rank_tol = res->normalized ? 1e-10 : 1e-15;
	if (!(res->sv[10] > rank_tol * res->sv[0]))
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the DLT system has a null space of dimension "
		               "above one (sigma11/sigma1 = %.3g): the points "
		               "do not determine the camera (coplanar, or on a "
		               "twisted cubic through the camera centre, "
		               "section 1.3.1)", res->sv[10] / res->sv[0]);
	denormalise(m, &h, res->M);
	orient(pts, n, mask, used, res->M);
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 4; c++)
			if (!isfinite(res->M[r][c]))
				return cc_fail(err, CC_ERR_NUMERIC, NULL, 0,
				               "the projection matrix is not finite");
	return CC_OK;
}

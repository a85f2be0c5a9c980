/*
 * dlt.c - the linear estimate of the projection matrix (§1.3.1 of the
 * chapter, design §2).
 *
 * The 2n x 12 system (1.24) is never stored: its rows are folded, a block
 * at a time, into a 12 x 12 upper triangle R by Householder QR (linalg.c;
 * each of the two kinds of row apart, reduce()).
 * R has the singular values and right singular vectors of the whole
 * system, so the SVD of R gives m, and memory stays constant in n.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "camera.h"
#include "dlt.h"
#include "linalg.h"
#include "spread.h"

/* Why a coplanar rig cannot do (design §2.1). */
#define COPLANAR \
	"one view of a planar target leaves a 4-dimensional null space " \
	"(section 1.3.1); use a non-coplanar rig, or calibrate 3 or more " \
	"views of the plane jointly"

enum { NP = 12 };


/*
 * Fold the (normalised) system into R.  The rows of (1.24) are of two
 * kinds, (P, 0, -x P) and (0, P, -y P), each with 8 columns that are
 * not zero: each kind is folded apart, two QRs of n x 8 rows (4/9 of the
 * work of one of 2n x 12), and the two 8 x 8 triangles, put back in their
 * columns, are 16 rows whose fold has the R of the whole system: their
 * R^T R is the system's (orthogonal steps only, nothing squared).
 */
static int reduce(const cc_corr *pts, size_t n, const unsigned char *mask,
                  const cci_hartley *h, cci_reducer *r)
{
	cci_reducer rx, ry;
	double Rx[64], Ry[64];

	cci_red_init(&rx, 8);
	cci_red_init(&ry, 8);
	for (size_t i = 0; i < n; i++) {
		double x, y, a[8], b[8];
		if (mask && !mask[i])
			continue;
		x = h->s2 * (pts[i].x - h->c2[0]);
		y = h->s2 * (pts[i].y - h->c2[1]);
		a[0] = b[0] = h->s3 * (pts[i].X - h->c3[0]);
		a[1] = b[1] = h->s3 * (pts[i].Y - h->c3[1]);
		a[2] = b[2] = h->s3 * (pts[i].Z - h->c3[2]);
		a[3] = b[3] = 1;
		for (int j = 0; j < 4; j++) {
			a[4 + j] = -x * a[j];
			b[4 + j] = -y * b[j];
		}
		if (cci_red_add(&rx, a) != 0 || cci_red_add(&ry, b) != 0)
			return -1;
	}
	if (cci_red_triangle(&rx, Rx) != 0 || cci_red_triangle(&ry, Ry) != 0)
		return -1;
	cci_red_init(r, NP);
	for (int i = 0; i < 8; i++) {
		double a[NP] = { 0 }, b[NP] = { 0 };
		for (int j = 0; j < 4; j++) {
			a[j] = Rx[i + 8 * j], a[8 + j] = Rx[i + 8 * (4 + j)];
			b[4 + j] = Ry[i + 8 * j], b[8 + j] = Ry[i + 8 * (4 + j)];
		}
		if (cci_red_add(r, a) != 0 || cci_red_add(r, b) != 0)
			return -1;
	}
	return cci_red_triangle(r, NULL);
}

/* M = T2^-1 Mn T3, then scaled to ||a3|| = 1 (design §2.5). */
static void denormalise(const double m[NP], const cci_hartley *h, double M[3][4])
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
	a3 = cci_norm3(M[2]);
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 4; c++)
			M[r][c] /= a3;
}

/* m: the right singular vector of the smallest singular value of R. */
static cc_status solve(cci_reducer *r, cc_dlt_result *res, double m[NP],
                       cc_error *err)
{
	double Vt[NP * NP];

	if (cci_red_svd(r, res->sv, Vt) != 0)
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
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
	return cci_dlt_masked(pts, n, NULL, flags, res, err);
}

static cc_status check_args(const cc_corr *pts, size_t n,
                            const unsigned char *mask, size_t *used,
                            cc_error *err)
{
	*used = n;
	if (mask != NULL)
		for (size_t i = *used = 0; i < n; i++)
			*used += mask[i] != 0;
	if (*used < 6)
		return cci_fail(err, CC_ERR_TOOFEW, NULL, 0,
		                "%zu points: the linear method needs at least 6",
		                *used);
	if (!cci_corr_finite(pts, n))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "a coordinate is not finite");
	return CC_OK;
}

cc_status cci_dlt_masked(const cc_corr *pts, size_t n,
                         const unsigned char *mask, unsigned flags,
                         cc_dlt_result *res, cc_error *err)
{
	double m[NP];
	cci_reducer r;
	cci_hartley h;
	cc_status s;
	size_t used;
	/* sigma_11 / sigma_1 below this: a null space of dimension > 1 */
	double rank_tol;

	if ((pts == NULL && n > 0) || res == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "cc_dlt: no points or no result");
	memset(res, 0, sizeof *res);
	if ((s = check_args(pts, n, mask, &used, err)) != CC_OK ||
	    (s = cci_rig_check(pts, n, mask, "a camera", COPLANAR, &h,
	                       &res->planarity, err)) != CC_OK)
		return s;
	res->normalized = !(flags & CC_DLT_NO_NORMALIZE);
	if (!res->normalized) {
		memset(&h, 0, sizeof h);
		h.s2 = h.s3 = 1;
	}
	if (reduce(pts, n, mask, &h, &r) != 0)
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		                "the QR reduction of the DLT system failed");
	if ((s = solve(&r, res, m, err)) != CC_OK)
		return s;
	rank_tol = res->normalized ? 1e-10 : 1e-15;
	if (!(res->sv[10] > rank_tol * res->sv[0]))
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "the DLT system has a null space of dimension "
		                "above one (sigma11/sigma1 = %.3g): the points "
		                "do not determine the camera (coplanar, or on a "
		                "twisted cubic through the camera centre, "
		                "section 1.3.1)", res->sv[10] / res->sv[0]);
	denormalise(m, &h, res->M);
	/* the sign that puts the majority of the points in front */
	if (2 * cci_in_front(res->M[2], pts, n, mask) < used)
		for (int i = 0; i < 12; i++)
			res->M[i / 4][i % 4] = -res->M[i / 4][i % 4];
	for (int i = 0; i < 12; i++)
		if (!isfinite(res->M[i / 4][i % 4]))
			return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
			                "the projection matrix is not finite");
	return CC_OK;
}

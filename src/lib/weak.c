/*
 * weak.c - configurations close to a degenerate one (design §2.4).
 *
 * The DLT refuses an exactly rank-deficient system; noise lifts a
 * degenerate set above that test, and a set near one passes it, with a
 * camera and a first-order uncertainty that can both be far off.  Two
 * figures catch them: the DLT's null-space gap (the smallest singular
 * value that is not noise, against the noise), and the quadric spread of
 * the world points (points on one twisted cubic constrain the camera
 * little better than six points, which always lie on one).
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "spread.h"
#include "weak.h"

enum { NQ = 10 };

/*
 * The quadric terms of a normalised point.  The weights sqrt 2 on the
 * products make the map an isometry of the symmetric matrices P P^T, so
 * the singular values do not depend on how the world is rotated.
 */
static void quadric_row(const double P[3], double q[NQ])
{
	const double r2 = 1.4142135623730951;

	q[0] = P[0] * P[0], q[1] = P[1] * P[1], q[2] = P[2] * P[2];
	q[3] = r2 * P[0] * P[1], q[4] = r2 * P[0] * P[2];
	q[5] = r2 * P[1] * P[2];
	q[6] = P[0], q[7] = P[1], q[8] = P[2], q[9] = 1;
}

/*
 * How far the quadrics of the first three columns of V (eigenvectors) are
 * from a common singular point: the smallest over the largest singular
 * value of their symmetric 4 x 4 matrices stacked.  Three concurrent
 * lines give 0.
 */
static int vertex_figure(const double *V, double *vertex)
{
	const double r2 = 1.4142135623730951;
	double S[12 * 4], sv[4];
	int info;

	for (int k = 0; k < 3; k++) {
		const double *c = V + NQ * k;
		double A[4][4];
		A[0][0] = c[0], A[1][1] = c[1], A[2][2] = c[2], A[3][3] = c[9];
		A[0][1] = A[1][0] = c[3] / r2;
		A[0][2] = A[2][0] = c[4] / r2;
		A[1][2] = A[2][1] = c[5] / r2;
		A[0][3] = A[3][0] = c[6] / 2;
		A[1][3] = A[3][1] = c[7] / 2;
		A[2][3] = A[3][2] = c[8] / 2;
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++)
				CM(S, 12, 4 * k + i, j) = A[i][j];
	}
	if ((info = cci_svd(12, 4, S, 12, sv, NULL, 1, NULL, 1)) != 0)
		return info;
	*vertex = sv[0] > 0 ? sv[3] / sv[0] : 0;
	return 0;
}

/*
 * S (NQ x NQ, upper triangle) += the block's Q^T Q, by tiles of 4 x 4
 * entries that sum the block's rows before they are added: loops of a
 * fixed length, which the compiler vectorises.  Entries below the
 * diagonal of the diagonal tiles are scratch.
 */
enum { QB = 32 };
CCI_CLONES
static void gram_add(double Q[QB][12], int nb, double S[NQ * NQ])
{
	for (int b0 = 0; b0 < NQ; b0 += 4)
		for (int a0 = 0; a0 <= b0; a0 += 4) {
			double t[4][4] = { { 0 } };
			for (int q = 0; q < nb; q++)
				for (int jb = 0; jb < 4; jb++)
					for (int ja = 0; ja < 4; ja++)
						t[jb][ja] += Q[q][a0 + ja] * Q[q][b0 + jb];
			for (int jb = 0; jb < 4 && b0 + jb < NQ; jb++)
				for (int ja = 0; ja < 4 && a0 + ja < NQ; ja++)
					S[a0 + ja + NQ * (b0 + jb)] += t[jb][ja];
		}
}

int cci_weak_quadric(const cc_corr *pts, size_t n, const unsigned char *mask,
                     double *spread, double *vertex)
{
	double S[NQ * NQ] = { 0 }, ev[NQ];
	cci_spread w;

	if (cci_spread_of(pts, n, mask, CCI_WORLD, NULL, &w) != 0)
		return -1;
	if (w.n < CCI_CUBIC_MIN)
		return 1;
	/*
	 * The scatter of the quadric terms, not a QR fold of them (design
	 * §2.3): it costs a third as much, and squaring the system costs
	 * nothing that matters here, sigma8/sigma1 being compared with 5e-3,
	 * far above the 1e-8 that rounding leaves of an exact cubic.
	 */
	for (size_t i = 0; i < n;) {
		double Q[QB][12] = { { 0 } }; /* a block of rows, zero past NQ */
		int nb = 0;
		for (; i < n && nb < QB; i++) {
			double P[3] = { w.scale * (pts[i].X - w.c[0]),
			                w.scale * (pts[i].Y - w.c[1]),
			                w.scale * (pts[i].Z - w.c[2]) };
			if (mask && !mask[i])
				continue;
			quadric_row(P, Q[nb++]);
		}
		gram_add(Q, nb, S);
	}
	/* ascending: the smallest three first, the largest last */
	if (cci_sym_eig(NQ, S, NQ, ev) != 0 || !(ev[NQ - 1] > 0))
		return -1;
	*spread = sqrt(fmax(ev[2], 0) / ev[NQ - 1]);
	if (vertex != NULL && vertex_figure(S, vertex) != 0)
		return -1;
	return 0;
}

/*
 * The warnings of a calibration that succeeded.  A quadric spread that
 * cannot be computed (LAPACK failed) gives none: a figure is not guessed.
 */
static void warnings(const cc_corr *pts, size_t n, const unsigned char *mask,
                 const cc_dlt_result *d, int gap, cc_error *err)
{
	double spread, vertex;

	if (gap && d->gap > CCI_GAP_WARN)
		cci_warn(err, "the points are close to a degenerate configuration "
		         "(DLT null-space gap sigma12/sigma11 = %.2g, above %g: "
		         "the smallest singular value is barely above the "
		         "noise): the camera and its uncertainty are unreliable; "
		         "add points off the plane or curve they are near "
		         "(section 1.3.1)", d->gap, CCI_GAP_WARN);
	/* a thin set has had its warning, and its quadrics are its plane's */
	if (d->planarity < CCI_THIN_WARN ||
	    cci_weak_quadric(pts, n, mask, &spread, &vertex) != 0)
		return;
	if (spread < CCI_CUBIC_WARN && vertex >= CCI_VERTEX_TOL)
		cci_warn(err, "the 3D points lie close to one twisted cubic "
		         "(quadric spread sigma8/sigma1 = %.2g, below %g): they "
		         "constrain the camera little better than six points "
		         "do, and the camera, its distortion and their "
		         "uncertainty are unreliable; add points off this curve",
		         spread, CCI_CUBIC_WARN);
}

cc_status cci_weak_check(cc_status s, const cc_corr *pts, size_t n,
                         const unsigned char *mask, const cc_dlt_result *d,
                         int gap, cc_error *err)
{
	/* a DLT that refused (or was never run) left M zero */
	int solved = cci_norm3(d->M[2]) > 0;
	/*
	 * A fit that failed after a weak DLT (points behind its camera, no
	 * convergence) failed because of it: say so, from the warning level.
	 */
	int failed = s != CC_OK;

	/* the raw system's figures are not scale-free (design §2.4) */
	gap = gap && d->normalized;
	if (!solved || (failed && s != CC_ERR_DEGENERATE && s != CC_ERR_NOCONV))
		return s;
	if (gap && (d->gap > CCI_GAP_REFUSE || (failed && d->gap > CCI_GAP_WARN)))
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "the points are too close to a degenerate "
		                "configuration to determine the camera: the DLT "
		                "null-space gap sigma12/sigma11 is %.2g (above %g%s: "
		                "a second solution fits almost as well as the "
		                "best), as for coplanar points, or a twisted cubic "
		                "or a plane and a line through the camera centre "
		                "(section 1.3.1); add points off the plane or curve "
		                "they are near", d->gap,
		                d->gap > CCI_GAP_REFUSE ? CCI_GAP_REFUSE : CCI_GAP_WARN,
		                d->gap > CCI_GAP_REFUSE ? "" : " and the fit failed");
	if (s == CC_OK)
		warnings(pts, n, mask, d, gap, err);
	return s;
}

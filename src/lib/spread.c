/*
 * spread.c - centroid, Hartley scale and singular values of a point set
 * (design §2.1, §2.2): three passes over the points, the later ones on
 * points scaled exactly by a power of two to an extent near 1; the
 * eigen-decomposition of their scatter by LAPACK (dsyev).
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "spread.h"

/* The coordinates of one correspondence that are spread. */
static void coords(const cc_corr *p, cci_coords which, double T[4][4],
                   double q[3])
{
	if (which == CCI_PIXELS) {
		q[0] = p->x, q[1] = p->y, q[2] = 0;
		return;
	}
	q[0] = p->X, q[1] = p->Y, q[2] = p->Z;
	if (T != NULL) {
		double P[3] = { q[0], q[1], q[2] };
		for (int i = 0; i < 3; i++)
			q[i] = T[i][0] * P[0] + T[i][1] * P[1] + T[i][2] * P[2] +
			       T[i][3];
	}
}

/*
 * A power of two that brings the extent of the points near 1: distances
 * and singular values are computed on the scaled points (exactly scaled,
 * so nothing is lost) where their squares can neither overflow nor
 * underflow.
 */
static double pow2_scale(const double lo[3], const double hi[3], int dim)
{
	double e = 0;
	int ex;

	for (int k = 0; k < dim; k++)
		e = fmax(e, hi[k] - lo[k]);
	if (!(e > 0) || !isfinite(e))
		return 1;
	frexp(e, &ex);
	return ldexp(1, -ex);
}

/*
 * The spread of the centred points along the last of s->V (scaled by u):
 * accurate to rounding even for exactly planar or collinear points.
 */
static double smallest(const cc_corr *pts, size_t n,
                       const unsigned char *mask, cci_coords which,
                       double T[4][4], const cci_spread *s, double u)
{
	const double *v = s->V[s->dim - 1];
	double ss = 0;

	for (size_t i = 0; i < n; i++) {
		double q[3], d = 0;
		if (mask && !mask[i])
			continue;
		coords(&pts[i], which, T, q);
		for (int k = 0; k < s->dim; k++)
			d += u * (q[k] - s->c[k]) * v[k];
		ss += d * d;
	}
	return sqrt(ss);
}

int cci_spread_of(const cc_corr *pts, size_t n, const unsigned char *mask,
                  cci_coords which, double T[4][4], cci_spread *s)
{
	double sum[3] = { 0 }, lo[3], hi[3], dist = 0, z2 = 0, u;
	double S[9] = { 0 }, ev[3];
	int dim = which == CCI_WORLD ? 3 : 2;

	memset(s, 0, sizeof *s);
	s->dim = dim;
	for (size_t i = 0; i < n; i++) {
		double q[3];
		if (mask && !mask[i])
			continue;
		coords(&pts[i], which, T, q);
		for (int k = 0; k < 3; k++) {
			sum[k] += q[k];
			/* comparisons, not fmin/fmax: those are calls, and the
			   coordinates are finite (checked before) */
			lo[k] = s->n == 0 || q[k] < lo[k] ? q[k] : lo[k];
			hi[k] = s->n == 0 || q[k] > hi[k] ? q[k] : hi[k];
		}
		s->n++;
	}
	if (s->n == 0)
		return 0;
	for (int k = 0; k < dim; k++)
		s->c[k] = sum[k] / (double)s->n;
	u = pow2_scale(lo, hi, dim);
	for (size_t i = 0; i < n; i++) {
		double q[3], d[3] = { 0 }, z;
		if (mask && !mask[i])
			continue;
		coords(&pts[i], which, T, q);
		for (int k = 0; k < dim; k++)
			d[k] = u * (q[k] - s->c[k]);
		dist += sqrt(cci_dot3(d, d));
		z = u * q[2];
		z2 += z * z;
		for (int a = 0; a < dim; a++)
			for (int b = a; b < dim; b++)
				S[a + dim * b] += d[a] * d[b];
	}
	/*
	 * The scatter's eigenvalues are the squared singular values of the
	 * centred points, and its eigenvectors theirs.  Squaring costs the
	 * smallest half its digits (an exact plane would show a thickness of
	 * 1e-8), so that one is measured again along its eigenvector.  The
	 * points are scaled to an extent near 1: nothing over- or underflows.
	 */
	if (cci_sym_eig(dim, S, dim, ev) != 0)
		return -1;
	for (int i = 0; i < dim; i++) {
		/* ascending from LAPACK: the largest first here */
		s->sv[i] = sqrt(fmax(ev[dim - 1 - i], 0)) / u;
		for (int j = 0; j < dim; j++)
			s->V[i][j] = S[j + dim * (dim - 1 - i)];
	}
	s->sv[dim - 1] = smallest(pts, n, mask, which, T, s, u) / u;
	s->mean = dist / (double)s->n / u;
	s->scale = s->mean > 0 ? sqrt((double)dim) / s->mean : 0;
	if (which == CCI_PLANE)
		s->off = s->sv[0] > 0 ? sqrt(z2) / (u * s->sv[0]) : 0;
	return 0;
}

int cci_spread_coincident(const cci_spread *s)
{
	double cmax = 0;

	for (int k = 0; k < s->dim; k++)
		cmax = fmax(cmax, fabs(s->c[k]));
	return !(s->sv[0] > 0) || !(s->mean > 0) ||
	       !(s->sv[0] > 1e-12 * sqrt((double)s->n) * cmax);
}

double cci_spread_thickness(const cci_spread *s)
{
	return s->sv[0] > 0 ? s->sv[s->dim - 1] / s->sv[0] : 0;
}

cc_status cci_rig_check(const cc_corr *pts, size_t n,
                        const unsigned char *mask, const char *model,
                        const char *coplanar, cci_hartley *h,
                        double *planarity, cc_error *err)
{
	cci_spread w, p;

	if (cci_spread_of(pts, n, mask, CCI_WORLD, NULL, &w) != 0 ||
	    cci_spread_of(pts, n, mask, CCI_PIXELS, NULL, &p) != 0)
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		                "the SVD of the point spread failed");
	if (cci_spread_coincident(&w))
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "all 3D points coincide");
	*planarity = cci_spread_thickness(&w);
	if (w.sv[1] < CCI_PLANE_TOL * w.sv[0])
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "the 3D points are collinear: %s needs points "
		                "spread in three dimensions", model);
	if (*planarity < CCI_PLANE_TOL)
		return cci_why(err, cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "the 3D points are coplanar (thickness %.3g of "
		               "their extent): %s", *planarity, coplanar),
		               CC_WHY_COPLANAR);
	if (*planarity < CCI_THIN_WARN)
		cci_warn(err, "the 3D points are nearly coplanar (thickness %.3g "
		         "of their extent): %s is poorly determined",
		         *planarity, model);
	if (cci_spread_coincident(&p))
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "all pixel positions are identical");
	memcpy(h->c3, w.c, sizeof h->c3);
	memcpy(h->c2, p.c, sizeof h->c2);
	h->s3 = w.scale;
	h->s2 = p.scale;
	return CC_OK;
}

/*
 * radial.c - OpenCV's polynomial lens models on the ideal normalised
 * point n = (x, y) (design §3.4, §3.6, §3.7): brown (plumb_bob), the
 * rational model, the thin-prism terms and the tilted sensor, with
 * cv::projectPoints' definitions and coefficient order
 * (k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4 tau_x tau_y):
 *
 *   rad = (1 + k1 r2 + k2 r4 + k3 r6) / (1 + k4 r2 + k5 r4 + k6 r6)
 *   u   = x rad + 2 p1 x y + p2 (r2 + 2 x^2) + s1 r2 + s2 r4
 *   v   = y rad + p1 (r2 + 2 y^2) + 2 p2 x y + s3 r2 + s4 r4
 *   xd  = the projection of T (u, v, 1), T the tilt matrix.
 *
 * brown has no denominator (it is not evaluated, so brown's figures are
 * those of the five-coefficient model bit for bit); the thin-prism terms
 * and the tilt are added only with their flags.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "distort.h"
#include "poly.h"
#include "radial.h"

/*
 * xd = (w0 / w2, w1 / w2) with w = T (u, v, 1): the tilt's Jacobian by
 * (u, v) is G, and tau's columns come from dT.
 */
static int tilt(const cci_dist *d, const double u[2], double xd[2],
                double G[2][2], double dk[2][CC_ND])
{
	const double (*T)[3] = d->T;
	double w[3], iw;

	for (int i = 0; i < 3; i++)
		w[i] = T[i][0] * u[0] + T[i][1] * u[1] + T[i][2];
	if (!(w[2] > 0))
		return -1; /* behind the tilted sensor's projection centre */
	iw = 1 / w[2];
	xd[0] = w[0] * iw, xd[1] = w[1] * iw;
	for (int i = 0; i < 2; i++)
		for (int j = 0; j < 2; j++)
			G[i][j] = (T[i][j] - xd[i] * T[2][j]) * iw;
	if (dk == NULL)
		return 0;
	for (int t = 0; t < 2; t++) {
		const double (*D)[3] = d->dT[t];
		double dw[3];
		for (int i = 0; i < 3; i++)
			dw[i] = D[i][0] * u[0] + D[i][1] * u[1] + D[i][2];
		for (int i = 0; i < 2; i++)
			dk[i][CCI_TX + t] = (dw[i] - xd[i] * dw[2]) * iw;
	}
	return 0;
}

int cci_radial_forward(const cci_dist *d, const double n[2], double xd[2],
                       double dn[2][2], double dk[2][CC_ND])
{
	double u[2], J0[2][2], G[2][2], J[2][2];

	if (!(d->flags & CC_DIST_TILT))
		return cci_radial_point(d, n[0], n[1], xd, dn != NULL ? dn : J0, dk);
	if (cci_radial_point(d, n[0], n[1], u, J0, dk) != 0 || tilt(d, u, xd, G, dk) != 0)
		return -1;
	for (int i = 0; i < 2; i++)
		for (int j = 0; j < 2; j++)
			J[i][j] = G[i][0] * J0[0][j] + G[i][1] * J0[1][j];
	if (dn != NULL)
		memcpy(dn, J, sizeof J);
	for (int j = 0; dk != NULL && j < CCI_TX; j++) {
		double a = dk[0][j], b = dk[1][j];
		dk[0][j] = G[0][0] * a + G[0][1] * b;
		dk[1][j] = G[1][0] * a + G[1][1] * b;
	}
	return 0;
}

void cci_radial_tilt(double tx, double ty, cci_dist *d)
{
	double cx = cos(tx), sx = sin(tx), cy = cos(ty), sy = sin(ty);
	/* R = Ry Rx and its derivatives; P = projection along z (OpenCV) */
	double R[3][3] = { { cy, sy * sx, -sy * cx }, { 0, cx, sx },
	                   { sy, -cy * sx, cy * cx } };
	double dR[2][3][3] = {
		{ { 0, sy * cx, sy * sx }, { 0, -sx, cx }, { 0, -cy * cx, -cy * sx } },
		{ { -sy, cy * sx, -cy * cx }, { 0, 0, 0 }, { cy, sy * sx, -sy * cx } }
	};
	double P[3][3] = { { R[2][2], 0, -R[0][2] }, { 0, R[2][2], -R[1][2] },
	                   { 0, 0, 1 } };
	double inv = 1 / R[2][2];
	double Pi[3][3] = { { inv, 0, inv * R[0][2] }, { 0, inv, inv * R[1][2] },
	                    { 0, 0, 1 } };

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			d->T[i][j] = P[i][0] * R[0][j] + P[i][1] * R[1][j] +
			             P[i][2] * R[2][j];
			/* T^-1 = R^T P^-1 */
			d->Ti[i][j] = R[0][i] * Pi[0][j] + R[1][i] * Pi[1][j] +
			              R[2][i] * Pi[2][j];
		}
	for (int t = 0; t < 2; t++) {
		double (*D)[3] = dR[t];
		double dP[3][3] = { { D[2][2], 0, -D[0][2] }, { 0, D[2][2], -D[1][2] },
		                    { 0, 0, 0 } };
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				d->dT[t][i][j] = P[i][0] * D[0][j] + P[i][1] * D[1][j] +
				                 P[i][2] * D[2][j] + dP[i][0] * R[0][j] +
				                 dP[i][1] * R[1][j] + dP[i][2] * R[2][j];
	}
}

double cci_radial_pole(const cci_dist *d)
{
	const double *k = d->k;
	double den[4] = { 1, k[CCI_K4], k[CCI_K5], k[CCI_K6] };

	if (d->desc->model != CC_DIST_RATIONAL)
		return HUGE_VAL;
	return cci_poly_first_positive(den, 3);
}

/*
 * The radius where r rad(r) stops increasing, with s = r^2:
 * d(r N/D)/dr = (N D + 2 s (N' D - N D')) / D^2, N and D cubics in s;
 * or the pole, whichever comes first.
 */
double cci_radial_fold(const cci_dist *d)
{
	const double *k = d->k;
	double N[4] = { 1, k[CCI_K1], k[CCI_K2], k[CCI_K3] }, D[4] = { 1, 0, 0, 0 };
	double dN[3] = { N[1], 2 * N[2], 3 * N[3] }, dD[3], P[7] = { 0 };
	double s;

	if (d->desc->model == CC_DIST_RATIONAL)
		D[1] = k[CCI_K4], D[2] = k[CCI_K5], D[3] = k[CCI_K6];
	dD[0] = D[1], dD[1] = 2 * D[2], dD[2] = 3 * D[3];
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			P[i + j] += N[i] * D[j];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 4; j++)
			P[i + j + 1] += 2 * (dN[i] * D[j] - N[j] * dD[i]);
	s = fmin(cci_poly_first_positive(P, 6), cci_radial_pole(d));
	return s == HUGE_VAL ? HUGE_VAL : sqrt(s);
}

/* The radial part g(r) = r rad(r^2) and g'(r). */
static double radial_g(const cci_dist *d, double r, double *dg)
{
	const double *k = d->k;
	double s = r * r, N = 1 + s * (k[CCI_K1] + s * (k[CCI_K2] + s * k[CCI_K3]));
	double dN = k[CCI_K1] + s * (2 * k[CCI_K2] + 3 * s * k[CCI_K3]);
	double D = 1, dD = 0;

	if (d->desc->model == CC_DIST_RATIONAL) {
		D = 1 + s * (k[CCI_K4] + s * (k[CCI_K5] + s * k[CCI_K6]));
		dD = k[CCI_K4] + s * (2 * k[CCI_K5] + 3 * s * k[CCI_K6]);
	}
	*dg = N / D + 2 * s * (dN * D - N * dD) / (D * D);
	return r * N / D;
}

/*
 * Without a fold g increases on [0, inf): a bracket [lo, hi] of rho,
 * g(lo) <= rho < g(hi), grown by doubling from max(rho, 1) and, far out
 * where g(rho) > rho already (a pincushion, or k2 r^5 at 1e9 pixels),
 * shrunk by halving, so that Newton starts within a factor 2 (from rho
 * itself a quintic needs a step for each 20% of the distance).  g(hi) >
 * rho strictly: the identity (every radial term 0) has g(rho) == rho.
 */
static void radial_bracket(const cci_dist *d, double rho, double *lo,
                           double *hi)
{
	double dg;

	*hi = fmax(rho, 1);
	if (radial_g(d, *hi, &dg) <= rho) {
		while (radial_g(d, *hi, &dg) <= rho && *hi < 1e150)
			*lo = *hi, *hi *= 2;
		return;
	}
	/* g > rho, or not finite (r^2 overflows past 1e154) */
	while (*hi > 1 && !(radial_g(d, *hi / 2, &dg) <= rho))
		*hi /= 2;
	if (*hi > 1)
		*lo = *hi / 2;
}

/* 1 when terms other than the radial ones move points: p1 p2, s1..s4. */
static int tangential(const cci_dist *d)
{
	const double *k = d->k;
	int prism = (d->flags & CC_DIST_THIN_PRISM) &&
	            (k[CCI_S1] != 0 || k[CCI_S2] != 0 || k[CCI_S3] != 0 ||
	             k[CCI_S4] != 0);

	return k[CCI_P1] != 0 || k[CCI_P2] != 0 || prism;
}

/*
 * The start of the Newton iteration: the radial part inverted exactly on
 * [0, fold) (it increases there), in the direction of u.  Starting from
 * u itself fails for a strong pincushion, whose u can lie past the fold.
 * -1 when |u| is past the largest radius the branch reaches.
 */
static int radial_start(const cci_dist *d, const double u[2], double x[2])
{
	double rho = hypot(u[0], u[1]), lo = 0, hi = cci_radial_fold(d), r, g, dg;

	if (rho == 0) {
		x[0] = x[1] = 0;
		return 0;
	}
	if (hi == HUGE_VAL)
		radial_bracket(d, rho, &lo, &hi);
	/* a fold at a rational pole is its root to the last bit, which may
	   lie a bit past the pole (g of the wrong sign there): step inside */
	g = radial_g(d, hi, &dg);
	for (int j = 0; j < 4 && !(g > rho); j++)
		g = radial_g(d, hi = nextafter(hi, 0), &dg);
	if (!(g > rho) && hi < HUGE_VAL && tangential(d)) {
		/* past the radial part's maximum, the tangential or prism
		   terms may still reach u: start just inside the fold, and
		   newton() decides (converged, det > 0, inside the fold) */
		r = hi * (1 - 1e-6);
		x[0] = u[0] * r / rho, x[1] = u[1] * r / rho;
		return 0;
	}
	if (!(g > rho))
		return -1;
	r = fmin(rho, hi / 2);
	for (int it = 0; it < 200 && hi - lo > 4 * DBL_EPSILON * hi; it++) {
		double rn;
		g = radial_g(d, r, &dg) - rho;
		if (g == 0)
			break;
		if (g > 0)
			hi = r;
		else
			lo = r;
		rn = r - g / dg;
		r = rn > lo && rn < hi ? rn : lo + (hi - lo) / 2;
	}
	x[0] = u[0] * r / rho, x[1] = u[1] * r / rho;
	return 0;
}

/* Solve (u, v) = the map before the tilt, by damped Newton. */
static int newton(const cci_dist *d, const double u[2], double x[2])
{
	double f[2], J[2][2], e[2], en;

	if (radial_start(d, u, x) != 0 ||
	    cci_radial_point(d, x[0], x[1], f, J, NULL) != 0)
		return -1;
	e[0] = f[0] - u[0], e[1] = f[1] - u[1];
	en = hypot(e[0], e[1]);
	for (int it = 0; it < 100 && en > 0; it++) {
		double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
		double s[2], t[2], h = 1, tn = HUGE_VAL;
		if (!(det > 0))
			return -1; /* past a fold */
		s[0] = (J[1][1] * e[0] - J[0][1] * e[1]) / det;
		s[1] = (J[0][0] * e[1] - J[1][0] * e[0]) / det;
		for (int half = 0; half < 40; half++, h /= 2) {
			t[0] = x[0] - h * s[0], t[1] = x[1] - h * s[1];
			if (cci_radial_point(d, t[0], t[1], f, J, NULL) == 0 &&
			    (tn = hypot(f[0] - u[0], f[1] - u[1])) < en)
				break;
		}
		if (!(tn < en))
			break; /* no step lowers the error: as close as it gets */
		x[0] = t[0], x[1] = t[1];
		e[0] = f[0] - u[0], e[1] = f[1] - u[1];
		en = tn;
		if (h * hypot(s[0], s[1]) <= 4 * DBL_EPSILON * hypot(x[0], x[1]))
			break;
	}
	if (cci_radial_point(d, x[0], x[1], f, J, NULL) != 0)
		return -1;
	return hypot(f[0] - u[0], f[1] - u[1]) <=
	       CCI_INVERSE_TOL * fmax(1, hypot(u[0], u[1])) &&
	       J[0][0] * J[1][1] - J[0][1] * J[1][0] > 0 ? 0 : -1;
}

int cci_radial_inverse(const cci_dist *d, const double xd[2], double ray[3])
{
	double u[2] = { xd[0], xd[1] }, x[2];

	if (d->flags & CC_DIST_TILT) {
		const double (*Ti)[3] = d->Ti;
		double w[3];
		for (int i = 0; i < 3; i++)
			w[i] = Ti[i][0] * xd[0] + Ti[i][1] * xd[1] + Ti[i][2];
		if (!(w[2] > 0))
			return -1;
		u[0] = w[0] / w[2], u[1] = w[1] / w[2];
	}
	if (newton(d, u, x) != 0)
		return -1;
	/* on the branch that starts at the axis: inside the radial fold */
	if (!(hypot(x[0], x[1]) < cci_radial_fold(d)))
		return -1;
	ray[0] = x[0], ray[1] = x[1], ray[2] = 1;
	return 0;
}

/*
 * fisheye.c - the Kannala-Brandt (equidistant) fisheye model of
 * cv::fisheye (design §3.8), on the direction X of the camera frame:
 *
 *   theta   = atan2(rho, Z), rho = |(X, Y)|   (the angle off the axis)
 *   theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
 *   xd      = (theta_d / rho) (X, Y)
 *
 * For Z > 0 this is OpenCV's theta = atan(r), r = |(X/Z, Y/Z)|; atan2
 * carries it past 90 degrees, up to the fold: the first angle where
 * theta_d stops increasing (at most pi), beyond which a pixel would have
 * two rays.  Points at or past the fold are outside the model.
 */
#include <float.h>
#include <math.h>

#include "internal.h"
#include "distort.h"
#include "poly.h"

static double theta_d(const double *k, double th, double *dth)
{
	double t2 = th * th;

	if (dth != NULL)
		*dth = 1 + t2 * (3 * k[0] + t2 * (5 * k[1] + t2 * (7 * k[2] +
		       9 * t2 * k[3])));
	return th * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

double cci_fisheye_fold(const double *k)
{
	/* d theta_d / d theta as a polynomial in t = theta^2 */
	double q[5] = { 1, 3 * k[0], 5 * k[1], 7 * k[2], 9 * k[3] };
	double r[CCI_POLY_MAXDEG];
	int n = cci_poly_roots(q, 4, 0, CC_PI * CC_PI, r);

	for (int i = 0; i < n; i++)
		if (r[i] > 0)
			return sqrt(r[i]);
	return CC_PI;
}

static int fisheye_scaled(const cci_dist *d, const double X[3], double xd[2],
                          double dX[2][3], double dk[2][CC_ND]);

/* On the axis (rho tiny against Z > 0): the pinhole's n = X / Z. */
static void on_axis(const double X[3], double xd[2], double dX[2][3],
                    double dk[2][CC_ND])
{
	double iz = 1 / X[2];

	xd[0] = X[0] * iz, xd[1] = X[1] * iz;
	if (dX != NULL) {
		dX[0][0] = iz, dX[0][1] = 0, dX[0][2] = -xd[0] * iz;
		dX[1][0] = 0, dX[1][1] = iz, dX[1][2] = -xd[1] * iz;
	}
	for (int j = 0; dk != NULL && j < 4; j++)
		dk[0][j] = dk[1][j] = 0; /* theta^(2j+3) / rho: below 1e-200 */
}

/*
 * The map depends on the ray only: X is first scaled by a power of two
 * (exactly) to a largest component in [0.5, 1), so that rho^2 neither
 * overflows past 1e154 (every point would land on the principal point)
 * nor underflows below 1e-154; the derivatives in X take the scale back.
 */
int cci_fisheye_forward(const cci_dist *d, const double X0[3], double xd[2],
                        double dX[2][3], double dk[2][CC_ND])
{
	double m = fmax(fabs(X0[0]), fmax(fabs(X0[1]), fabs(X0[2])));
	int e = 0;
	double X[3], sc;

	if (!(m > 0) || !isfinite(m))
		return -1;
	frexp(m, &e);
	for (int i = 0; i < 3; i++)
		X[i] = ldexp(X0[i], -e);
	sc = ldexp(1, -e); /* d X / d X0 */
	if (fisheye_scaled(d, X, xd, dX, dk) != 0)
		return -1;
	for (int i = 0; dX != NULL && i < 2; i++)
		for (int j = 0; j < 3; j++)
			dX[i][j] *= sc;
	return 0;
}

static int fisheye_scaled(const cci_dist *d, const double X[3], double xd[2],
                          double dX[2][3], double dk[2][CC_ND])
{
	double rho2 = X[0] * X[0] + X[1] * X[1], rho = sqrt(rho2), Z = X[2];
	double th = atan2(rho, Z), dth, thd, g, q2, a, gz, p;

	if (!(th < d->fold) || !(rho2 + Z * Z > 0))
		return -1;
	if (rho <= 1e-100 * Z) {
		on_axis(X, xd, dX, dk);
		return 0;
	}
	thd = theta_d(d->k, th, &dth);
	g = thd / rho;
	xd[0] = g * X[0], xd[1] = g * X[1];
	if (dX != NULL) {
		/* dtheta/drho = Z / q2, dtheta/dZ = -rho / q2 */
		q2 = rho2 + Z * Z;
		a = (dth * Z / q2 - g) / rho2; /* (dg/drho) / rho */
		gz = -dth * rho / q2 / rho;    /* dg/dZ */
		for (int i = 0; i < 2; i++) {
			dX[i][0] = a * X[i] * X[0] + (i == 0 ? g : 0);
			dX[i][1] = a * X[i] * X[1] + (i == 1 ? g : 0);
			dX[i][2] = gz * X[i];
		}
	}
	p = th * th * th / rho; /* d theta_d / d k1, over rho */
	for (int j = 0; dk != NULL && j < 4; j++, p *= th * th) {
		dk[0][j] = p * X[0];
		dk[1][j] = p * X[1];
	}
	return 0;
}

/*
 * theta with theta_d(theta) = target on [0, fold): theta_d increases
 * there, so Newton is kept inside a bracket, bisecting when it leaves.
 */
static int solve_theta(const cci_dist *d, double target, double *th)
{
	double lo = 0, hi = d->fold, t = fmin(target, hi / 2), f, df;

	if (!(target < theta_d(d->k, hi, NULL)))
		return -1; /* no ray inside the fold maps there */
	for (int it = 0; it < 200; it++) {
		double tn;
		f = theta_d(d->k, t, &df) - target;
		if (f == 0)
			break;
		if (f > 0)
			hi = t;
		else
			lo = t;
		tn = t - f / df;
		if (!(tn > lo && tn < hi))
			tn = lo + (hi - lo) / 2;
		if (fabs(tn - t) <= 2 * DBL_EPSILON * t) {
			t = tn;
			break;
		}
		t = tn;
	}
	*th = t;
	return fabs(theta_d(d->k, t, NULL) - target) <=
	       CCI_INVERSE_TOL * fmax(1, target) ? 0 : -1;
}

int cci_fisheye_inverse(const cci_dist *d, const double xd[2], double ray[3])
{
	double r = hypot(xd[0], xd[1]), th, s;

	if (r == 0) {
		ray[0] = ray[1] = 0, ray[2] = 1;
		return 0;
	}
	if (solve_theta(d, r, &th) != 0)
		return -1;
	s = sin(th) / r;
	ray[0] = s * xd[0], ray[1] = s * xd[1], ray[2] = cos(th);
	return 0;
}

/*
 * decompose.c - intrinsic and extrinsic parameters from a projection
 * matrix, (1.27)-(1.30), with Theorem 1's diagnostics (design §2.6, §2.7).
 *
 * The chapter takes alpha, beta > 0.  When the pixel frame is mirrored
 * against the world (image y up, say) no proper rotation with both
 * positive reproduces M; then sign(beta) = epsilon sign(det A) is negative,
 * r1 takes that sign, and cos(theta) flips with it.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "camera.h"

static double det3(const double a[3], const double b[3], const double c[3])
{
	double x[3];

	cci_cross3(b, c, x);
	return cci_dot3(a, x);
}

void cc_diagnose(double M[3][4], cc_diag *d)
{
	double c13[3], c23[3], n3 = sqrt(cci_dot3(M[2], M[2])), n13, n23;

	memset(d, 0, sizeof *d);
	if (!(n3 > 0))
		return;
	cci_cross3(M[0], M[2], c13);
	cci_cross3(M[1], M[2], c23);
	n13 = sqrt(cci_dot3(c13, c13));
	n23 = sqrt(cci_dot3(c23, c23));
	{
		/* a zero row a1 or a2: det A is 0 itself, not the ratio 0/0 */
		double den = n3 * sqrt(cci_dot3(M[0], M[0])) *
		             sqrt(cci_dot3(M[1], M[1]));
		d->det_a = den > 0 ? det3(M[0], M[1], M[2]) / den : 0;
	}
	if (n13 > 0 && n23 > 0) {
		d->skew_resid = cci_dot3(c13, c23) / (n13 * n23);
		d->aspect_resid = (n13 - n23) / (n13 + n23);
	}
}

/* Largest |entry| of a 3x4 matrix. */
static double maxabs(double M[3][4])
{
	double m = 0;

	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 4; c++)
			m = fmax(m, fabs(M[r][c]));
	return m;
}

/* epsilon: the points (or, without points, the world origin) in front. */
static double choose_epsilon(double M[3][4], const cc_corr *pts, size_t n)
{
	if (pts == NULL || n == 0)
		return M[2][3] >= 0 ? 1 : -1;
	return 2 * cci_in_front(M[2], pts, n, NULL) >= n ? 1 : -1;
}

/* The camera must give back M (to rounding): never emit another one. */
static cc_status verify(const cc_camera *cam, double M[3][4],
                        double rho, cc_error *err)
{
	double Mc[3][4], scale = maxabs(M), worst = 0;

	cc_camera_M(cam, Mc);
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 4; c++)
			worst = fmax(worst, fabs(Mc[r][c] - rho * M[r][c]));
	if (!(worst <= 1e-9 * scale))
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the decomposition does not reproduce the "
		               "projection matrix (relative error %.3g)",
		               worst / scale);
	return CC_OK;
}

static void rotation_rows(const double r3[3], const double c23[3],
                          double n23, double sb, double R[3][3])
{
	double d;

	for (int c = 0; c < 3; c++) {
		R[2][c] = r3[c];
		R[0][c] = sb * c23[c] / n23;
	}
	/* c23 is orthogonal to a3 in exact arithmetic; make it so in floating */
	d = cci_dot3(R[0], R[2]);
	for (int c = 0; c < 3; c++)
		R[0][c] -= d * R[2][c];
	d = sqrt(cci_dot3(R[0], R[0]));
	for (int c = 0; c < 3; c++)
		R[0][c] /= d;
	cci_cross3(R[2], R[0], R[1]);
}

/*
 * M / ||a3||, with a norm that neither overflows nor underflows (M times
 * 1e155 is the same camera; world units of 1e-200 or 1e160 make a3 tiny
 * or huge against b).  0, or -1 when a3 is zero or M is not finite.
 */
static int canonical(double Min[3][4], double M[3][4])
{
	double n3 = cci_norm3(Min[2]);

	if (!(n3 > 0) || !isfinite(n3))
		return -1;
	for (int r = 0; r < 3; r++)
		for (int c = 0; c < 4; c++)
			if (!isfinite(M[r][c] = Min[r][c] / n3))
				return -1;
	return 0;
}

cc_status cc_decompose(double Min[3][4], const cc_corr *pts, size_t n,
                       cc_camera *cam, cc_diag *d, cc_error *err)
{
	double M[3][4], K[3][3], c13[3], c23[3], n13, n23, eps, rho, sb, cth;
	double det, b[3];
	cc_diag dd;

	if (d == NULL)
		d = &dd;
	if (cam == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "cc_decompose: no camera to fill");
	memset(cam, 0, sizeof *cam);
	if (canonical(Min, M) != 0)
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "not a camera: the first three entries of the "
		                "third row are zero, or an entry is not finite");
	cc_diagnose(M, d);
	det = det3(M[0], M[1], M[2]);
	cci_cross3(M[0], M[2], c13);
	cci_cross3(M[1], M[2], c23);
	n13 = sqrt(cci_dot3(c13, c13));
	n23 = sqrt(cci_dot3(c23, c23));
	if (!(fabs(d->det_a) > 1e-12) || !(n13 > 0) || !(n23 > 0))
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "not a perspective camera: det A = %.3g "
		                "(Theorem 1)", d->det_a);
	/* (1.27): rho = eps / ||a3|| (= eps here), r3 = rho a3,
	   x0 = rho^2 a1.a3, y0 = rho^2 a2.a3 */
	eps = choose_epsilon(M, pts, n);
	rho = eps;
	cam->in.x0 = cci_dot3(M[0], M[2]);
	cam->in.y0 = cci_dot3(M[1], M[2]);
	/* (1.28), (1.29): theta from the cross products, alpha and beta from
	   their norms; beta takes the sign of eps det A (a mirrored frame) */
	sb = eps * det > 0 ? 1 : -1;
	cth = -sb * cci_dot3(c13, c23) / (n13 * n23);
	cth = cth > 1 ? 1 : cth < -1 ? -1 : cth;
	cam->in.theta_deg = cci_deg(acos(cth));
	cam->in.alpha = n13 * sqrt(1 - cth * cth);
	cam->in.beta = sb * n23 * sqrt(1 - cth * cth);
	{
		/* (1.30): r1 = (a2 x a3) / ||a2 x a3||, r2 = r3 x r1 */
		double r3[3] = { rho * M[2][0], rho * M[2][1], rho * M[2][2] };
		rotation_rows(r3, c23, n23, sb, cam->R);
	}
	/* t = rho K^-1 b, after (1.30) */
	cc_camera_K(&cam->in, K);
	for (int r = 0; r < 3; r++)
		b[r] = rho * M[r][3];
	cci_K_solve(&K[0][0], b, cam->t);
	cam->mirrored = sb < 0;
	cam->dist.model = CC_DIST_NONE;
	if (pts != NULL)
		for (size_t i = 0; i < n; i++) {
			double P[3] = { pts[i].X, pts[i].Y, pts[i].Z };
			d->behind += cci_dot3(cam->R[2], P) + cam->t[2] <= 0;
		}
	return verify(cam, M, rho, err);
}

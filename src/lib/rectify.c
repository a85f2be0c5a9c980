/*
 * rectify.c - stereo rectification of two cameras (design §11), as
 * OpenCV's stereoRectify defines it with CALIB_ZERO_DISPARITY: the
 * rotation halved between the cameras, then turned so that the baseline
 * is the rectified x axis (y for a vertical pair); one focal length, the
 * principal points from the image corners, and with alpha >= 0 the scale
 * between the rectangles inside and around each camera's rectified image.
 *
 * The lens is undone by the library's own inverse (cc_undistort_ray, any
 * model), converged to 1e-12.  OpenCV takes the corners and the 9 x 9
 * grid of the rectangles in single precision and undistorts them by five
 * fixed-point steps, so cx, cy and the alpha scale agree with it only to
 * that precision (the undistortion's, not the float's, where the lens is
 * strong: 1e-4 px and 1.5e-6 relative for a common lens, 5e-6 px and
 * 1.2e-7 without one); R1, R2, the focal length at alpha = -1, E and F
 * to rounding.  The grid (x w / 8, y h / 8) and the sides W - cx of the
 * scale are OpenCV 4.6's (later releases take w - 1 and W - 1).
 */
#include <math.h>
#include <string.h>

#include "internal.h"

/* C = A B, or A B^T when bt; A, B row-major 3 x 3 (&M[0][0]). */
static void mul3(const double *A, const double *B, int bt, double C[3][3])
{
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double s = 0;
			for (int k = 0; k < 3; k++)
				s += A[3 * i + k] * (bt ? B[3 * j + k] : B[3 * k + j]);
			C[i][j] = s;
		}
}

/* y = A x, A row-major 3 x 3. */
static void mulv3(const double *A, const double x[3], double y[3])
{
	for (int i = 0; i < 3; i++)
		y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
}

/* Each entry of the n doubles at a is finite. */
static int finite_all(const double *a, int n)
{
	for (int i = 0; i < n; i++)
		if (!isfinite(a[i]))
			return 0;
	return 1;
}

/*
 * The rotations R1 = wR r^T, R2 = wR r with r = exp(-log(R) / 2) and wR
 * the turn of t = r T onto the axis idx (x, or y when |t_y| >= |t_x|);
 * tp = R2 T, the baseline in the rectified frames.
 */
static int rotations(const double R[3][3], const double T[3], double R1[3][3],
                     double R2[3][3], double tp[3])
{
	double om[3], r[3][3], t[3], uu[3] = { 0, 0, 0 }, ww[3], wR[3][3];
	double c, nt, nw;
	int idx;

	cc_rotation_log(&R[0][0], om);
	for (int i = 0; i < 3; i++)
		om[i] *= -0.5;
	cc_rodrigues(om, r);
	mulv3(&r[0][0], T, t);
	idx = fabs(t[0]) > fabs(t[1]) ? 0 : 1;
	c = t[idx];
	nt = cci_norm3(t);
	uu[idx] = c > 0 ? 1 : -1;
	cci_cross3(t, uu, ww);
	nw = cci_norm3(ww);
	/* acos as OpenCV, to match its last digits: the angle is off by
	   about 1e-16 / its sine, 1e-14 rad at a degree */
	if (nw > 0)
		for (int i = 0; i < 3; i++)
			ww[i] *= acos(fmin(1, fabs(c) / nt)) / nw;
	cc_rodrigues(ww, wR);
	mul3(&wR[0][0], &r[0][0], 1, R1);
	mul3(&wR[0][0], &r[0][0], 0, R2);
	mulv3(&R2[0][0], T, tp);
	return idx;
}

/*
 * Pixel (u, v) of camera k (1 or 2), or where its line to the principal
 * point meets the lens's fold when (u, v) is past it (a fitted lens that
 * folds before the image's corners, where no point was seen: the fold is
 * as far as the model reaches; *folded is then set): its ray, or
 * CC_ERR_INVAL when even the principal point has none.
 */
static cc_status pixel_ray(const cc_camera *c, double u, double v,
                           double ray[3], int *folded)
{
	double p[2] = { u, v }, xd[2], lo = 0, hi = 1;
	cc_status s;

	cc_camera_ray(&c->in, p, xd);
	if ((s = cc_undistort_ray(&c->dist, xd, ray)) != CC_ERR_NUMERIC)
		return s;
	for (int it = 0; it < 60; it++) {
		double t = (lo + hi) / 2;
		p[0] = c->in.x0 + t * (u - c->in.x0);
		p[1] = c->in.y0 + t * (v - c->in.y0);
		cc_camera_ray(&c->in, p, xd);
		if (cc_undistort_ray(&c->dist, xd, ray) == CC_OK)
			lo = t;
		else
			hi = t;
	}
	p[0] = c->in.x0 + lo * (u - c->in.x0);
	p[1] = c->in.y0 + lo * (v - c->in.y0);
	cc_camera_ray(&c->in, p, xd);
	if (lo == 0 || cc_undistort_ray(&c->dist, xd, ray) != CC_OK)
		return CC_ERR_NUMERIC;
	*folded = 1;
	return CC_OK;
}

/*
 * The rectified normalised point of pixel (u, v) of camera k (1 or 2):
 * its ray through the lens (pixel_ray), turned by Rk, divided by its
 * depth.
 */
static cc_status rect_point(const cc_camera *c, int k, const double *Rk,
                            double u, double v, double xy[2], int *folded,
                            cc_error *err)
{
	double ray[3], X[3];
	cc_status s = pixel_ray(c, u, v, ray, folded);

	if (s == CC_ERR_INVAL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: camera %d's lens model "
		                "is not valid", k);
	if (s != CC_OK)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: pixel (%.17g, %.17g) of "
		                "camera %d has no ray (past its lens model's fold)",
		                u, v, k);
	mulv3(Rk, ray, X);
	if (!(X[2] > 0))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: pixel (%.17g, %.17g) of "
		                "camera %d looks behind the rectified camera",
		                u, v, k);
	xy[0] = X[0] / X[2];
	xy[1] = X[1] / X[2];
	if (!isfinite(xy[0]) || !isfinite(xy[1]))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: pixel (%.17g, %.17g) of "
		                "camera %d is not finite once rectified", u, v, k);
	return CC_OK;
}

/*
 * The principal point that centres camera k's four corners (0, 0),
 * (w-1, 0), (0, h-1), (w-1, h-1) in a rectified image of focal length fc.
 */
static cc_status centre(const cc_camera *c, int k, const double *Rk,
                        double fc, double cc[2], int *folded, cc_error *err)
{
	int w = c->width, h = c->height;
	double m[2] = { 0, 0 }, xy[2];

	for (int i = 0; i < 4; i++) {
		cc_status s = rect_point(c, k, Rk, (i % 2) * (w - 1.0),
		                         (i / 2) * (h - 1.0), xy, folded, err);
		if (s != CC_OK)
			return s;
		m[0] += fc * xy[0] / 4;
		m[1] += fc * xy[1] / 4;
	}
	cc[0] = (w - 1) / 2.0 - m[0];
	cc[1] = (h - 1) / 2.0 - m[1];
	return CC_OK;
}

/* A rectangle [x0, x1] x [y0, y1] of the rectified image. */
typedef struct {
	double x0, x1, y0, y1;
} rect;

/*
 * The rectangles inside (in) and around (out) camera k's image, the 9 x 9
 * pixels (x w / 8, y h / 8) rectified with Rk and focal length fc,
 * principal point cc: in takes the innermost of the outer rows and
 * columns, out the extremes of all.
 */
static cc_status rectangles(const cc_camera *c, int k, const double *Rk,
                            double fc, const double cc[2], rect *in,
                            rect *out, int *folded, cc_error *err)
{
	const int N = 9;
	double xy[2];

	in->x0 = in->y0 = -HUGE_VAL, in->x1 = in->y1 = HUGE_VAL;
	out->x0 = out->y0 = HUGE_VAL, out->x1 = out->y1 = -HUGE_VAL;
	for (int y = 0; y < N; y++)
		for (int x = 0; x < N; x++) {
			cc_status s = rect_point(c, k, Rk,
			                         (double)x * c->width / (N - 1),
			                         (double)y * c->height / (N - 1),
			                         xy, folded, err);
			double u = fc * xy[0] + cc[0], v = fc * xy[1] + cc[1];

			if (s != CC_OK)
				return s;
			out->x0 = fmin(out->x0, u), out->x1 = fmax(out->x1, u);
			out->y0 = fmin(out->y0, v), out->y1 = fmax(out->y1, v);
			if (x == 0)
				in->x0 = fmax(in->x0, u);
			if (x == N - 1)
				in->x1 = fmin(in->x1, u);
			if (y == 0)
				in->y0 = fmax(in->y0, v);
			if (y == N - 1)
				in->y1 = fmin(in->y1, v);
		}
	return CC_OK;
}

/*
 * The scale of fc that maps rectangle r of principal point c0 onto the
 * new image (W x H, principal point c1): the largest of the four sides'
 * (inner: every new pixel valid) or the smallest (outer: every old pixel
 * kept).
 */
static double side_scale(const rect *r, const double c0[2],
                         const double c1[2], int W, int H, int largest)
{
	double q[4] = { c1[0] / (c0[0] - r->x0), c1[1] / (c0[1] - r->y0),
	                (W - c1[0]) / (r->x1 - c0[0]),
	                (H - c1[1]) / (r->y1 - c0[1]) };
	double s = q[0];

	for (int i = 1; i < 4; i++)
		s = largest ? fmax(s, q[i]) : fmin(s, q[i]);
	return s;
}

/* alpha's scale: s0 (1 - alpha) + s1 alpha over both cameras. */
static cc_status alpha_scale(const cc_camera *c[2], double *Rk[2],
                             double fc, double cc0[2][2], double cc1[2][2],
                             int W, int H, double alpha, double *s,
                             int *folded, cc_error *err)
{
	double s0 = -HUGE_VAL, s1 = HUGE_VAL;

	for (int k = 0; k < 2; k++) {
		rect in, out;
		cc_status st = rectangles(c[k], k + 1, Rk[k],
		                          fc, cc0[k], &in, &out, folded, err);
		if (st != CC_OK)
			return st;
		s0 = fmax(s0, side_scale(&in, cc0[k], cc1[k], W, H, 1));
		s1 = fmin(s1, side_scale(&out, cc0[k], cc1[k], W, H, 0));
	}
	*s = s0 * (1 - alpha) + s1 * alpha;
	if (!(*s > 0) || !isfinite(*s))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: alpha %.17g gives the "
		                "scale %.17g (the rectified images do not "
		                "overlap the new one)", alpha, *s);
	return CC_OK;
}

/* E = [T]x R, F = K2^-T E K1^-1 with F[2][2] = 1 when it is not 0. */
static void epipolar(const cc_camera *c1, const cc_camera *c2,
                     const double R[3][3], const double T[3], double E[3][3],
                     double F[3][3])
{
	double Tx[3][3] = { { 0, -T[2], T[1] }, { T[2], 0, -T[0] },
	                    { -T[1], T[0], 0 } };
	double K1[3][3], K2[3][3], A[3][3];

	mul3(&Tx[0][0], &R[0][0], 0, E);
	cc_camera_K(&c1->in, K1);
	cc_camera_K(&c2->in, K2);
	/* A = K2^-T E: K2^T A = E, K2^T lower triangular */
	for (int j = 0; j < 3; j++) {
		A[0][j] = E[0][j] / K2[0][0];
		A[1][j] = (E[1][j] - K2[0][1] * A[0][j]) / K2[1][1];
		A[2][j] = E[2][j] - K2[0][2] * A[0][j] - K2[1][2] * A[1][j];
	}
	/* F = A K1^-1: F K1 = A, K1 upper triangular */
	for (int i = 0; i < 3; i++) {
		F[i][0] = A[i][0] / K1[0][0];
		F[i][1] = (A[i][1] - F[i][0] * K1[0][1]) / K1[1][1];
		F[i][2] = A[i][2] - F[i][0] * K1[0][2] - F[i][1] * K1[1][2];
	}
	if (F[2][2] != 0) {
		double f = F[2][2];
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				F[i][j] /= f;
	}
}

/* The refusals of cc_stereo_rectify's arguments. */
static cc_status check_args(const cc_camera *c1, const cc_camera *c2,
                            const double R[3][3], const double T[3],
                            double alpha, int width, int height,
                            cc_error *err)
{
	double RtR[3][3];

	if (!finite_all(&R[0][0], 9))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: R is not finite");
	for (int k = 0; k < 2; k++) {
		double K[3][3];
		cc_camera_K(k == 0 ? &c1->in : &c2->in, K);
		if (!finite_all(&K[0][0], 9) || K[0][0] == 0 || K[1][1] == 0)
			return cci_fail(err, CC_ERR_INVAL, NULL, 0,
			                "stereo rectification: camera %d's "
			                "intrinsics are not a camera's", k + 1);
	}
	if (c1->width <= 0 || c1->height <= 0)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification needs the image size");
	if ((c2->width != 0 || c2->height != 0) &&
	    (c2->width != c1->width || c2->height != c1->height))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: the second camera's image "
		                "is %dx%d, the first's %dx%d", c2->width,
		                c2->height, c1->width, c1->height);
	if (alpha != -1 && !(alpha >= 0 && alpha <= 1))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: alpha %.17g is neither -1 "
		                "nor in [0, 1]", alpha);
	if (width < 0 || height < 0 || (width == 0) != (height == 0))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: the new image size %dx%d "
		                "is not a size (0x0 keeps the input's)", width,
		                height);
	if (!finite_all(T, 3) || cci_norm3(T) == 0)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: the translation (%.17g, "
		                "%.17g, %.17g) is %s", T[0], T[1], T[2],
		                finite_all(T, 3) ? "zero" : "not finite");
	mul3(&R[0][0], &R[0][0], 1, RtR);
	for (int i = 0; i < 9; i++)
		if (!(fabs((&RtR[0][0])[i] - (i % 4 == 0)) <= 1e-9))
			return cci_fail(err, CC_ERR_INVAL, NULL, 0,
			                "stereo rectification: R is not a rotation");
	if (!(R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
	      R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
	      R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]) > 0))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: R is a reflection");
	return CC_OK;
}

/* P = [fc 0 cx 0; 0 fc cy 0; 0 0 1 0]. */
static void camera_P(double fc, const double cc[2], double P[3][4])
{
	memset(P, 0, 12 * sizeof P[0][0]);
	P[0][0] = P[1][1] = fc;
	P[0][2] = cc[0];
	P[1][2] = cc[1];
	P[2][2] = 1;
}

/*
 * P1, P2 and Q of focal length fc, principal points cc (scaled to the new
 * image), baseline tp (idx its axis) and the term p23 of P2.
 */
static void cameras(double fc, double cc[2][2], const double tp[3], int idx,
                    double p23, cc_stereo_rect *r)
{
	camera_P(fc, cc[0], r->P1);
	camera_P(fc, cc[1], r->P2);
	r->P2[idx][3] = p23;
	memset(r->Q, 0, sizeof r->Q);
	r->Q[0][0] = r->Q[1][1] = 1;
	r->Q[0][3] = -cc[0][0];
	r->Q[1][3] = -cc[0][1];
	r->Q[2][3] = fc;
	r->Q[3][2] = -1 / tp[idx];
	r->Q[3][3] = (cc[0][idx] - cc[1][idx]) / tp[idx];
}

cc_status cc_stereo_rectify(const cc_camera *c1, const cc_camera *c2,
                            const double R[3][3], const double T[3],
                            double alpha, int width, int height,
                            cc_stereo_rect *out, cc_error *err)
{
	const cc_camera *c[2] = { c1, c2 };
	double *Rk[2], K1[3][3], K2[3][3], tp[3], cc0[2][2], cc1[2][2];
	double fc, s = 1;
	int idx, w, h, W, H, folded = 0;
	cc_stereo_rect r;
	cc_status st;

	if (c1 == NULL || c2 == NULL || R == NULL || T == NULL || out == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: a NULL argument");
	st = check_args(c1, c2, R, T, alpha, width, height, err);
	if (st != CC_OK)
		return st;
	w = c1->width, h = c1->height;
	W = width != 0 ? width : w, H = height != 0 ? height : h;
	Rk[0] = &r.R1[0][0], Rk[1] = &r.R2[0][0];
	idx = rotations(R, T, r.R1, r.R2, tp);

	/* fy's mean for a horizontal pair, fx's for a vertical one, by the
	   new size's ratio along that axis */
	cc_camera_K(&c1->in, K1);
	cc_camera_K(&c2->in, K2);
	fc = (K1[idx ^ 1][idx ^ 1] + K2[idx ^ 1][idx ^ 1]) *
	     (idx == 1 ? (double)W / w : (double)H / h) / 2;
	for (int k = 0; k < 2; k++) {
		st = centre(c[k], k + 1, Rk[k], fc, cc0[k], &folded, err);
		if (st != CC_OK)
			return st;
	}
	/* zero disparity at infinity: one principal point for both */
	for (int i = 0; i < 2; i++)
		cc0[0][i] = cc0[1][i] = (cc0[0][i] + cc0[1][i]) * 0.5;
	for (int k = 0; k < 2; k++) {
		cc1[k][0] = W * cc0[k][0] / w;
		cc1[k][1] = H * cc0[k][1] / h;
	}
	if (alpha >= 0) {
		st = alpha_scale(c, Rk, fc, cc0, cc1, W, H, alpha, &s, &folded,
		                 err);
		if (st != CC_OK)
			return st;
	}
	/* P2's term as OpenCV rounds it: t' fc, then times s */
	cameras(fc * s, cc1, tp, idx, s * (tp[idx] * fc), &r);
	epipolar(c1, c2, R, T, r.E, r.F);
	if (!finite_all(&r.P1[0][0], 12) || !finite_all(&r.P2[0][0], 12) ||
	    !finite_all(&r.Q[0][0], 16) || !finite_all(&r.F[0][0], 9) ||
	    r.P1[0][0] == 0)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "stereo rectification: the rectified cameras are "
		                "not finite (focal length %.17g)", r.P1[0][0]);
	r.alpha = alpha;
	r.width = W, r.height = H;
	r.vertical = idx;
	r.folded = folded;
	*out = r;
	return CC_OK;
}

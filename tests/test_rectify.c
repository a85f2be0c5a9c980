/*
 * test_rectify.c - stereo rectification (design §11): for every lens
 * model, horizontal and vertical pairs, the rectified frames differ by
 * the baseline alone along their x (y) axis, a point's two pixels land
 * on one row (column), Q gives the point back, F holds for the ideal
 * pixels; alpha 0 keeps only valid pixels and 1 all of them; the
 * refusals, which leave the result alone.  cv2.stereoRectify itself is in tests/rectify_opencv.py.
 */
#include <check.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "suite_main.h"

enum { W = 640, H = 480 };

/* Camera k (0, 1) of a pair with lens model m. */
static void lens_camera(int m, int k, cc_camera *c)
{
	static const double brown[2][8] = {
		{ -0.21, 0.065, 0.0012, -0.0008, -0.01, 0.02, 0.003, -0.001 },
		{ -0.19, 0.05, -0.0006, 0.0009, 0.004, 0.01, -0.002, 0.0005 } };
	static const double fisheye[2][4] = { { 0.05, -0.01, 0.002, -0.0003 },
	                                      { 0.04, -0.008, 0.001, 0 } };

	memset(c, 0, sizeof *c);
	c->in.alpha = k ? 798 : 812;
	c->in.beta = k ? 801 : 806;
	c->in.theta_deg = 90;
	c->in.x0 = k ? 318.75 : 331.5;
	c->in.y0 = k ? 236.5 : 243.25;
	c->width = W, c->height = H;
	c->R[0][0] = c->R[1][1] = c->R[2][2] = 1;
	c->dist.model = (cc_dist_model)m;
	switch (m) {
	case CC_DIST_FP:
		c->dist.nrad = 2;
		c->dist.k[0] = k ? -0.04 : -0.05, c->dist.k[1] = 0.01;
		break;
	case CC_DIST_BROWN:
	case CC_DIST_RATIONAL:
		c->dist.nrad = 3, c->dist.tangential = 1;
		memcpy(c->dist.k, brown[k], (m == CC_DIST_BROWN ? 5 : 8) *
		       sizeof(double));
		break;
	case CC_DIST_FISHEYE:
		c->in.alpha = c->in.beta = k ? 402 : 398; /* about 75 degrees */
		c->dist.nrad = 4;
		memcpy(c->dist.k, fisheye[k], sizeof fisheye[k]);
		break;
	default:
		break;
	}
}

/* The pair's R, T (x2 = R x1 + T): 12 cm apart, a few degrees turned. */
static void pair_pose(int vertical, double R[3][3], double T[3])
{
	double wh[3] = { 0.012, -0.035, 0.021 }, wv[3] = { -0.02, 0.015, 0.03 };

	cc_rodrigues(vertical ? wv : wh, R);
	T[0] = vertical ? 0.0018 : -0.12;
	T[1] = vertical ? 0.118 : 0.0021;
	T[2] = vertical ? 0.0025 : -0.0013;
}

static void matv(double A[3][3], const double x[3], double y[3])
{
	for (int i = 0; i < 3; i++)
		y[i] = A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
}

/* |A B^T - I| (or |A B - I| when !bt), largest entry. */
static double off_identity(double A[3][3], double B[3][3],
                           int bt)
{
	double e = 0;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double s = 0;
			for (int k = 0; k < 3; k++)
				s += A[i][k] * (bt ? B[j][k] : B[k][j]);
			e = fmax(e, fabs(s - (i == j)));
		}
	return e;
}

static double det3(double R[3][3])
{
	return R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
	       R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
	       R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
}

/* Pixel p of camera c rectified with Rk and Pk; 0, or -1 without a ray. */
static int rectify_pixel(const cc_camera *c, double Rk[3][3],
                         double Pk[3][4], const double p[2],
                         double q[2])
{
	double xd[2], ray[3], X[3];

	cc_camera_ray(&c->in, p, xd);
	if (cc_undistort_ray(&c->dist, xd, ray) != CC_OK)
		return -1;
	matv(Rk, ray, X);
	q[0] = Pk[0][0] * X[0] / X[2] + Pk[0][2];
	q[1] = Pk[1][1] * X[1] / X[2] + Pk[1][2];
	return 0;
}

/* The source pixel of rectified pixel q of camera c (Rk, Pk); 0 or -1. */
static int source_pixel(const cc_camera *c, double Rk[3][3],
                        double Pk[3][4], const double q[2],
                        double p[2])
{
	double x[3] = { (q[0] - Pk[0][2]) / Pk[0][0],
	                (q[1] - Pk[1][2]) / Pk[1][1], 1 }, X[3], xd[2], K[3][3];

	for (int i = 0; i < 3; i++)
		X[i] = Rk[0][i] * x[0] + Rk[1][i] * x[1] + Rk[2][i] * x[2];
	if (cc_distort_ray(&c->dist, X, xd) != CC_OK)
		return -1;
	cc_camera_K(&c->in, K);
	p[0] = K[0][0] * xd[0] + K[0][1] * xd[1] + K[0][2];
	p[1] = K[1][1] * xd[1] + K[1][2];
	return 0;
}

static const char *model_name[] = { "none", "fp", "brown", "rational",
                                    "fisheye" };

/*
 * Loop i: lens model i / 2, i odd a vertical pair.  The geometry of the
 * rectification holds to rounding: 1e-12 for the rotations, 1e-9 px for
 * the pixels (the lens inverse converges to 1e-12 in normalised units,
 * 1e-9 px at 800 px; Newton's last step leaves far less).
 */
START_TEST(test_geometry)
{
	int m = _i / 2, vertical = _i % 2, a = vertical, b = 1 - vertical;
	double R[3][3], T[3], tp[3], K1[3][3], K2[3][3];
	cc_camera c1, c2, c2w;
	cc_stereo_rect r;
	cc_error err;
	tu_rng g;

	memset(&err, 0, sizeof err);
	lens_camera(m, 0, &c1);
	lens_camera(m, 1, &c2);
	pair_pose(vertical, R, T);
	c2w = c2; /* camera 2 posed in camera 1's frame */
	memcpy(c2w.R, R, sizeof R);
	memcpy(c2w.t, T, sizeof c2w.t);
	ck_assert_msg(cc_stereo_rectify(&c1, &c2, (const double (*)[3])R, T, -1,
	                                0, 0, &r, &err) == CC_OK,
	              "%s: %s", model_name[m], err.msg);
	ck_assert_int_eq(r.vertical, vertical);
	ck_assert_int_eq(r.width, W);
	ck_assert_int_eq(r.height, H);
	ck_assert(off_identity(r.R1, r.R1, 1) < 1e-14);
	ck_assert(off_identity(r.R2, r.R2, 1) < 1e-14);
	ck_assert(fabs(det3(r.R1) - 1) < 1e-14 && fabs(det3(r.R2) - 1) < 1e-14);
	/* R2 R = R1: the frames differ by R2 T alone, along axis a */
	{
		double RR[3][3];
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				RR[i][j] = r.R2[i][0] * R[0][j] + r.R2[i][1] * R[1][j] +
				           r.R2[i][2] * R[2][j];
		ck_assert(off_identity(RR, r.R1, 1) < 1e-14);
	}
	matv(r.R2, T, tp);
	ck_assert(fabs(tp[b]) < 1e-15 && fabs(tp[2]) < 1e-15);
	ck_assert(fabs(fabs(tp[a]) - sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]))
	          < 1e-15);
	ck_assert(fabs(r.P2[a][3] - tp[a] * r.P1[0][0]) < 1e-12);
	/* zero disparity: one principal point; fc the mean f of the axis b */
	ck_assert(r.P1[0][2] == r.P2[0][2] && r.P1[1][2] == r.P2[1][2]);
	cc_camera_K(&c1.in, K1);
	cc_camera_K(&c2.in, K2);
	ck_assert(fabs(r.P1[0][0] - (K1[b][b] + K2[b][b]) / 2) < 1e-12);

	tu_seed(&g, 7 + (uint64_t)_i);
	for (int n = 0; n < 50; n++) {
		double X[3] = { tu_uniform(&g, -1, 1), tu_uniform(&g, -0.8, 0.8),
		                tu_uniform(&g, 2, 6) }, p1[2], p2[2], q1[2], q2[2];
		double v[4], Y[3], x1[3], x2[3], l[3];

		ck_assert(cc_project(&c1, X, p1) == CC_OK);
		ck_assert(cc_project(&c2w, X, p2) == CC_OK);
		ck_assert(rectify_pixel(&c1, r.R1, r.P1, p1, q1) == 0);
		ck_assert(rectify_pixel(&c2, r.R2, r.P2, p2, q2) == 0);
		ck_assert_msg(fabs(q1[b] - q2[b]) < 1e-9, "%s %s: %.3g px apart",
		              model_name[m], vertical ? "vertical" : "horizontal",
		              q1[b] - q2[b]);
		/* Q (x, y, d, 1) is the point in rectified frame 1 */
		for (int i = 0; i < 4; i++)
			v[i] = r.Q[i][0] * q1[0] + r.Q[i][1] * q1[1] +
			       r.Q[i][2] * (q1[a] - q2[a]) + r.Q[i][3];
		matv(r.R1, X, Y);
		for (int i = 0; i < 3; i++)
			ck_assert_msg(fabs(v[i] / v[3] - Y[i]) < 1e-9 * fabs(Y[2]),
			              "%s: Q off by %.3g", model_name[m],
			              v[i] / v[3] - Y[i]);
		/* the ideal pixels K (X / Z) of both cameras: x2^T F x1 = 0,
		   as a distance from the epipolar line in pixels */
		matv(R, X, Y);
		for (int i = 0; i < 3; i++)
			Y[i] += T[i];
		for (int i = 0; i < 3; i++) {
			x1[i] = (K1[i][0] * X[0] + K1[i][1] * X[1] + K1[i][2] * X[2]) /
			        X[2];
			x2[i] = (K2[i][0] * Y[0] + K2[i][1] * Y[1] + K2[i][2] * Y[2]) /
			        Y[2];
		}
		matv(r.F, x1, l);
		ck_assert(fabs(x2[0] * l[0] + x2[1] * l[1] + x2[2] * l[2]) /
		          hypot(l[0], l[1]) < 1e-9);
	}
}
END_TEST

/* The 9 x 9 grid's rectangles under the final P (as rectify.c). */
static void grid_rects(const cc_camera *c, double Rk[3][3],
                       double Pk[3][4], double in[4], double out[4])
{
	in[0] = in[2] = -HUGE_VAL, in[1] = in[3] = HUGE_VAL;
	out[0] = out[2] = HUGE_VAL, out[1] = out[3] = -HUGE_VAL;
	for (int y = 0; y < 9; y++)
		for (int x = 0; x < 9; x++) {
			double p[2] = { x * (double)W / 8, y * (double)H / 8 }, q[2];
			ck_assert(rectify_pixel(c, Rk, Pk, p, q) == 0);
			out[0] = fmin(out[0], q[0]), out[1] = fmax(out[1], q[0]);
			out[2] = fmin(out[2], q[1]), out[3] = fmax(out[3], q[1]);
			if (x == 0)
				in[0] = fmax(in[0], q[0]);
			if (x == 8)
				in[1] = fmin(in[1], q[0]);
			if (y == 0)
				in[2] = fmax(in[2], q[1]);
			if (y == 8)
				in[3] = fmin(in[3], q[1]);
		}
}

/*
 * The largest distance outside the source image [0, W] x [0, H] of the
 * source pixels of the new image's border (alpha 0), or of the new
 * image's border outside the source's rectified border (alpha 1: the
 * source border's pixels rectified, outside [0, Wn] x [0, Hn]), every 4 px.
 */
static double border_excess(const cc_camera *c, double Rk[3][3],
                            double Pk[3][4], int Wn, int Hn, int keep)
{
	double e = -HUGE_VAL;
	int sw = keep ? W : Wn, sh = keep ? H : Hn, tw = keep ? Wn : W,
	    th = keep ? Hn : H;

	for (int i = 0; i <= 2 * (sw + sh); i += 4) {
		double q[2], p[2];
		if (i <= sw)
			q[0] = i, q[1] = 0;
		else if (i <= sw + sh)
			q[0] = sw, q[1] = i - sw;
		else if (i <= 2 * sw + sh)
			q[0] = 2 * sw + sh - i, q[1] = sh;
		else
			q[0] = 0, q[1] = 2 * (sw + sh) - i;
		if (keep)
			ck_assert(rectify_pixel(c, Rk, Pk, q, p) == 0);
		else
			ck_assert(source_pixel(c, Rk, Pk, q, p) == 0);
		e = fmax(e, fmax(fmax(-p[0], p[0] - tw), fmax(-p[1], p[1] - th)));
	}
	return e;
}

/*
 * Loop i: lens model i / 2, i odd a vertical pair; new sizes 640 x 480
 * and 800 x 600.  alpha 0: the inner rectangles of the 9 x 9 grid cover
 * the new image, one of them touching its border; alpha 1: the outer
 * ones lie inside it, one touching.  Between the grid's points the
 * image border bends past the rectangles: at alpha 0 the new border's
 * source pixels leave the source image by up to 0.063 px (brown,
 * measured every 4 px), at alpha 1 the source border stays inside the
 * new image to 1e-13 px; BEND is 4 times the larger.
 */
#define BEND 0.25
START_TEST(test_alpha)
{
	int m = _i / 2, vertical = _i % 2;
	double R[3][3], T[3];
	cc_camera c[2];
	cc_error err;

	memset(&err, 0, sizeof err);
	lens_camera(m, 0, &c[0]);
	lens_camera(m, 1, &c[1]);
	pair_pose(vertical, R, T);
	for (int size = 0; size < 2; size++)
		for (int keep = 0; keep < 2; keep++) {
			int Wn = size ? 800 : W, Hn = size ? 600 : H;
			double touch = HUGE_VAL, excess = -HUGE_VAL;
			cc_stereo_rect r;

			ck_assert_msg(cc_stereo_rectify(&c[0], &c[1],
			                                (const double (*)[3])R, T,
			                                keep, Wn, Hn, &r, &err) == CC_OK,
			              "%s", err.msg);
			ck_assert(r.width == Wn && r.height == Hn && r.alpha == keep);
			for (int k = 0; k < 2; k++) {
				double in[4], out[4], d[4];
				double (*Rk)[3] = k ? r.R2 : r.R1;
				double (*Pk)[4] = k ? r.P2 : r.P1;
				grid_rects(&c[k], Rk, Pk, in, out);
				if (keep) /* out inside [0, Wn] x [0, Hn] */
					d[0] = out[0], d[1] = Wn - out[1],
					d[2] = out[2], d[3] = Hn - out[3];
				else      /* in around it */
					d[0] = -in[0], d[1] = in[1] - Wn,
					d[2] = -in[2], d[3] = in[3] - Hn;
				for (int j = 0; j < 4; j++) {
					ck_assert_msg(d[j] > -1e-9, "%s alpha %d: side %d "
					              "%.3g px short", model_name[m], keep, j,
					              d[j]);
					touch = fmin(touch, d[j]);
				}
				excess = fmax(excess, border_excess(&c[k], Rk, Pk, Wn,
				                                    Hn, keep));
			}
			ck_assert_msg(touch < 1e-9, "%s alpha %d: no side touches "
			              "(%.3g px)", model_name[m], keep, touch);
			ck_assert_msg(excess < BEND, "%s alpha %d: the border "
			              "bends %.3g px past the rectangle",
			              model_name[m], keep, excess);
		}
}
END_TEST

/* Each refusal: CC_ERR_INVAL and a message. */
static void refused(const cc_camera *c1, const cc_camera *c2,
                    const double R[3][3], const double T[3], double alpha,
                    int w, int h, const char *what)
{
	cc_stereo_rect r, r0;
	cc_error err;

	memset(&err, 0, sizeof err);
	memset(&r, 0x5a, sizeof r);
	r0 = r;
	ck_assert_msg(cc_stereo_rectify(c1, c2, R, T, alpha, w, h, &r, &err) ==
	              CC_ERR_INVAL, "%s: not refused", what);
	ck_assert_msg(err.msg[0] != 0, "%s: no message", what);
	ck_assert_msg(memcmp(&r, &r0, sizeof r) == 0, "%s: out written", what);
}

START_TEST(test_refusals)
{
	double R[3][3], T[3], Z[3] = { 0, 0, 0 }, N[3] = { NAN, 0, 0 };
	double S[3][3];
	cc_camera c1, c2, bad;
	const double (*Rc)[3] = (const double (*)[3])R;

	lens_camera(CC_DIST_BROWN, 0, &c1);
	lens_camera(CC_DIST_BROWN, 1, &c2);
	pair_pose(0, R, T);
	bad = c1, bad.width = bad.height = 0;
	refused(&bad, &c2, Rc, T, -1, 0, 0, "no image size");
	bad = c2, bad.width = 800;
	refused(&c1, &bad, Rc, T, -1, 0, 0, "another image size");
	refused(&c1, &c2, Rc, T, 1.5, 0, 0, "alpha 1.5");
	refused(&c1, &c2, Rc, T, -0.5, 0, 0, "alpha -0.5");
	refused(&c1, &c2, Rc, T, NAN, 0, 0, "alpha NaN");
	refused(&c1, &c2, Rc, Z, -1, 0, 0, "T = 0");
	refused(&c1, &c2, Rc, N, -1, 0, 0, "T not finite");
	refused(&c1, &c2, Rc, T, -1, 800, 0, "new size 800 x 0");
	refused(&c1, &c2, Rc, T, -1, -800, -600, "new size negative");
	memcpy(S, R, sizeof S);
	S[0][0] *= 1.01;
	refused(&c1, &c2, (const double (*)[3])S, T, -1, 0, 0, "R not a rotation");
	S[0][0] = NAN;
	refused(&c1, &c2, (const double (*)[3])S, T, -1, 0, 0, "R not finite");
	bad = c1, bad.in.alpha = NAN;
	refused(&bad, &c2, Rc, T, -1, 0, 0, "intrinsics not finite");
	/* a lens past its fold at the corners: the corner is taken at the
	   fold, and said (folded) */
	bad = c1;
	memset(bad.dist.k, 0, sizeof bad.dist.k);
	bad.dist.k[0] = -1; /* r - r^3 folds at 0.385, the corner is 0.51 */
	{
		cc_stereo_rect rf;
		cc_error e2;
		memset(&e2, 0, sizeof e2);
		ck_assert_msg(cc_stereo_rectify(&bad, &c2, Rc, T, -1, 0, 0, &rf,
		                                &e2) == CC_OK, "%s", e2.msg);
		ck_assert_int_eq(rf.folded, 1);
		ck_assert(isfinite(rf.P1[0][2]) && isfinite(rf.P1[1][2]));
		ck_assert(cc_stereo_rectify(&c1, &c2, Rc, T, -1, 0, 0, &rf, &e2) ==
		          CC_OK);
		ck_assert_int_eq(rf.folded, 0);
	}
	/* an equidistant fisheye whose corners see 157 degrees off the
	   axis: behind the rectified camera */
	lens_camera(CC_DIST_FISHEYE, 0, &bad);
	memset(bad.dist.k, 0, sizeof bad.dist.k);
	bad.in.alpha = bad.in.beta = 150;
	refused(&bad, &c2, Rc, T, -1, 0, 0, "corner behind the rectified camera");
	refused(NULL, &c2, Rc, T, -1, 0, 0, "no camera");
}
END_TEST

static Suite *rectify_suite(void)
{
	Suite *s = suite_create("rectify");
	TCase *t = tcase_create("core");

	tcase_add_loop_test(t, test_geometry, 0, 10);
	tcase_add_loop_test(t, test_alpha, 0, 10);
	tcase_add_test(t, test_refusals);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(rectify_suite)

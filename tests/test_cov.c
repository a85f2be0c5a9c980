/*
 * test_cov.c - the covariance a calibration keeps and the uncertainty of
 * a projection (design §4.13): the projection's analytic Jacobian
 * against central differences for every lens model, the kept
 * covariance against the solver's 1-sigma (single view and joint), the
 * file's round trip.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "cov.h"
#include "testutil.h"
#include "suite_main.h"

/* Parameter q of c moved by h (theta in radians, the pose on the left). */
static void nudge(cc_calib *c, int q, double h)
{
	cc_camera *cam = &c->cam;

	switch (q) {
	case CC_P_ALPHA: cam->in.alpha += h; return;
	case CC_P_BETA: cam->in.beta += h; return;
	case CC_P_THETA: cam->in.theta_deg += h * 180 / 3.14159265358979323846;
		return;
	case CC_P_X0: cam->in.x0 += h; return;
	case CC_P_Y0: cam->in.y0 += h; return;
	default: break;
	}
	if (q < CC_P_COUNT) {
		cam->dist.k[q - CC_P_D0] += h;
	} else if (q <= CC_P_RZ) {
		double w[3] = { 0, 0, 0 }, E[3][3], R[3][3];
		w[q - CC_P_RX] = h;
		cc_rodrigues(w, E);
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				R[i][j] = E[i][0] * cam->R[0][j] + E[i][1] * cam->R[1][j] +
				          E[i][2] * cam->R[2][j];
		memcpy(cam->R, R, sizeof R);
	} else {
		cam->t[q - CC_P_TX] += h;
	}
}

/* A camera of model m with every parameter of the covariance. */
static void model_camera(int m, cc_calib *c)
{
	static const double k[CC_DIST_MAXK] = { -0.21, 0.06, 0.0011, -0.0007,
		-0.012, 0.03, 0.004, -0.002, 0.0015, -0.0004, 0.0008, 0.0003,
		0.01, -0.008 };
	cc_camera *cam = &c->cam;
	double w[3] = { 0.3, -0.2, 0.1 };

	memset(c, 0, sizeof *c);
	cam->in.alpha = 810, cam->in.beta = 790, cam->in.theta_deg = 89.7;
	cam->in.x0 = 330, cam->in.y0 = 250;
	cc_rodrigues(w, cam->R);
	cam->t[0] = 0.2, cam->t[1] = -0.1, cam->t[2] = 5;
	c->has_pose = 1;
	cam->dist.model = (cc_dist_model)(m > 4 ? CC_DIST_RATIONAL : m);
	cam->dist.nrad = 3;
	cam->dist.tangential = m == CC_DIST_BROWN || m >= CC_DIST_RATIONAL;
	if (m > 4) /* rational with thin prism and tilt */
		cam->dist.flags = CC_DIST_THIN_PRISM | CC_DIST_TILT;
	if (m == CC_DIST_FISHEYE)
		cam->dist.nrad = 4;
	memcpy(cam->dist.k, k, sizeof k);
	if (m == CC_DIST_FP)
		cam->dist.k[0] = -0.05, cam->dist.k[1] = 0.01, cam->dist.k[2] = 0;
	for (int j = cc_dist_count(&cam->dist); j < CC_DIST_MAXK; j++)
		cam->dist.k[j] = 0;
	if (m == CC_DIST_BROWN)
		for (int j = 5; j < 8; j++)
			cam->dist.k[j] = 0;
	if (m == CC_DIST_FISHEYE)
		cam->dist.k[0] = 0.05, cam->dist.k[1] = -0.01,
		cam->dist.k[2] = 0.002, cam->dist.k[3] = -0.0003;
	for (int i = 0; i < CC_P_ALL; i++) {
		int nd = cc_dist_count(&cam->dist);
		if (i >= CC_P_D0 + nd && i < CC_P_COUNT)
			continue;
		c->cov.idx[c->cov.n++] = i;
	}
	for (int a = 0; a < c->cov.n; a++)
		c->cov.C[a * c->cov.n + a] = 1;
}

/*
 * The Jacobian of cc_project_cov against central differences of
 * cc_project, each model, world and camera-frame points near the centre,
 * an edge and a corner.  h = 1e-6 relative: the truncation error is
 * O(h^2) of the second derivatives, the rounding 1e-16/h of the pixel,
 * so agreement to 1e-6 of the column's scale (plus 1e-9 px / h) is expected.
 */
START_TEST(test_jacobian)
{
	static const double pts[][3] = { { 0, 0, 0 }, { 1.5, 0.2, 0.5 },
	                                 { -1.4, -1.1, -0.3 } };
	cc_calib c;
	int m = _i;

	model_camera(m, &c);
	for (int k = 0; k < 3; k++) {
		double p[2], S[3], J[2][CC_P_ALL];
		ck_assert_int_eq(cc_project_cov(&c, pts[k], 0, p, S, J), CC_OK);
		for (int a = 0; a < c.cov.n; a++) {
			int q = c.cov.idx[a];
			double v = q == CC_P_ALPHA || q == CC_P_BETA || q == CC_P_X0 ||
			           q == CC_P_Y0 ? 800 : q >= CC_P_TX ? 5 : 1;
			double h = 1e-6 * v, pp[2], pm[2];
			cc_calib cp = c, cm = c;
			nudge(&cp, q, h);
			nudge(&cm, q, -h);
			ck_assert_int_eq(cc_project(&cp.cam, pts[k], pp), CC_OK);
			ck_assert_int_eq(cc_project(&cm.cam, pts[k], pm), CC_OK);
			for (int i = 0; i < 2; i++) {
				double num = (pp[i] - pm[i]) / (2 * h);
				double tol = 1e-6 * (fabs(num) + 1) + 1e-9 / h;
				ck_assert_msg(fabs(J[i][a] - num) <= tol,
				              "model %d point %d param %d row %d: %.9g vs "
				              "%.9g", m, k, q, i, J[i][a], num);
			}
		}
		/* identity covariance: S is the sum of the squared columns */
		{
			double sxx = 0;
			for (int a = 0; a < c.cov.n; a++)
				sxx += J[0][a] * J[0][a];
			ck_assert_double_lt(fabs(S[0] - sxx), 1e-9 * sxx);
		}
	}
}
END_TEST

/* The kept covariance's diagonal gives back the solver's 1-sigma. */
static void same_sigma(const cc_calib *c)
{
	const cc_covariance *cv = &c->cov;

	ck_assert_int_gt(cv->n, 0);
	for (int a = 0; a < cv->n; a++) {
		int q = cv->idx[a];
		double s = sqrt(cv->C[a * cv->n + a]);
		if (q < CC_P_COUNT)
			ck_assert_msg(fabs(s - c->sigma[q]) <= 1e-6 * c->sigma[q],
			              "param %d: %.17g vs %.17g", q, s, c->sigma[q]);
		for (int b = 0; b < cv->n; b++)
			ck_assert(cv->C[a * cv->n + b] == cv->C[b * cv->n + a]);
	}
}

START_TEST(test_single_view)
{
	enum { N = 300 };
	cc_corr *pts = malloc(N * sizeof *pts);
	cc_camera cam;
	cc_calib c;
	cc_calib_opts o = cc_calib_default_opts();
	tu_rng r;

	tu_seed(&r, 41);
	tu_camera(&r, 0, 1, &cam);
	ck_assert_int_eq(tu_points(&r, &cam, 1, N, 0.3, pts), 0);
	cc_calib_opts_dist(&o, CC_DIST_BROWN);
	ck_assert_int_eq(cc_calibrate(pts, N, &o, &c, NULL), CC_OK);
	same_sigma(&c);
	ck_assert_int_eq(c.cov.n, 5 + 2 + 6);
	ck_assert_int_eq(c.cov.idx[c.cov.n - 1], CC_P_TZ);
	free(pts);
}
END_TEST

/* Unit aspect: alpha and beta both kept, perfectly correlated. */
START_TEST(test_unit_aspect)
{
	enum { N = 200 };
	cc_corr *pts = malloc(N * sizeof *pts);
	cc_camera cam;
	cc_calib c;
	cc_calib_opts o = cc_calib_default_opts();
	tu_rng r;

	tu_seed(&r, 42);
	tu_camera(&r, 0, 1, &cam);
	cam.in.beta = cam.in.alpha;
	ck_assert_int_eq(tu_points(&r, &cam, 1, N, 0.3, pts), 0);
	o.fix = CC_FIX_RATIO | CC_FIX_SKEW;
	ck_assert_int_eq(cc_calibrate(pts, N, &o, &c, NULL), CC_OK);
	same_sigma(&c);
	ck_assert_int_eq(c.cov.idx[0], CC_P_ALPHA);
	ck_assert_int_eq(c.cov.idx[1], CC_P_BETA);
	ck_assert_int_eq(c.cov.idx[2], CC_P_X0);
	ck_assert(c.cov.C[0] == c.cov.C[1]);
	free(pts);
}
END_TEST

/*
 * Joint: the shared block of the kept covariance (formed by blocks from
 * J^T J) is the solver's (its Schur complement's inverse).
 */
/*
 * The kept covariance of a joint calibration: of 4 views, and of 335
 * (2025 free parameters: past the linearity probe's limit, where the
 * refinement does not keep the solver's J^T J and makes it again).
 */
START_TEST(test_joint_block)
{
	enum { VMAX = 335 };
	int V = _i == 0 ? 4 : VMAX, N = _i == 0 ? 150 : 10;
	cc_corr *pts = malloc((size_t)V * (size_t)N * sizeof *pts);
	cc_view_data *d = malloc(VMAX * sizeof *d);
	cc_view_result *vr = malloc(VMAX * sizeof *vr);
	cc_camera cam;
	cc_calib c;
	cc_calib_opts o = cc_calib_default_opts();
	tu_rng r;

	tu_seed(&r, 43);
	tu_camera(&r, 0, 1, &cam);
	for (int v = 0; v < V; v++) {
		double w[3] = { 0.1 * v, -0.05 * v, 0.02 }, R[3][3], Rn[3][3];
		cc_camera cv = cam;
		cc_rodrigues(w, R);
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				Rn[i][j] = cam.R[i][0] * R[0][j] + cam.R[i][1] * R[1][j] +
				           cam.R[i][2] * R[2][j];
		memcpy(cv.R, Rn, sizeof Rn);
		ck_assert_int_eq(tu_points(&r, &cv, 1, N, 0.3, pts + v * N), 0);
		d[v].pts = pts + v * N;
		d[v].n = N;
	}
	cc_calib_opts_dist(&o, CC_DIST_BROWN);
	ck_assert_int_eq(cc_calibrate_joint(d, V, &o, &c, vr, NULL), CC_OK);
	ck_assert_int_eq(c.nfree, 7 + 6 * V); /* fx fy skew cx cy k1 k2, poses */
	same_sigma(&c);
	ck_assert_int_eq(c.cov.idx[c.cov.n - 1], CC_P_TZ);
	free(pts);
	free(d);
	free(vr);
}
END_TEST

/* Written and read back: the same doubles. */
START_TEST(test_round_trip)
{
	enum { N = 200 };
	cc_corr *pts = malloc(N * sizeof *pts);
	cc_camera cam;
	cc_calib c, back;
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;
	char *buf = NULL;
	size_t len = 0;
	FILE *f;
	tu_rng r;

	memset(&err, 0, sizeof err);
	memset(&back, 0, sizeof back);
	tu_seed(&r, 44);
	tu_camera(&r, 0, 1, &cam);
	ck_assert_int_eq(tu_points(&r, &cam, 1, N, 0.3, pts), 0);
	ck_assert_int_eq(cc_calibrate(pts, N, &o, &c, NULL), CC_OK);
	f = open_memstream(&buf, &len);
	ck_assert_int_eq(cc_camera_write(f, &c, CC_FMT_CAMCAL, NULL, NULL),
	                 CC_OK);
	fclose(f);
	f = fmemopen(buf, len, "r");
	ck_assert_msg(cc_camera_read(f, "mem", &back, NULL, &err) == CC_OK,
	              "%s", err.msg);
	fclose(f);
	ck_assert_int_eq(back.cov.n, c.cov.n);
	for (int a = 0; a < c.cov.n; a++)
		ck_assert_int_eq(back.cov.idx[a], c.cov.idx[a]);
	for (int a = 0; a < c.cov.n * c.cov.n; a++)
		ck_assert(back.cov.C[a] == c.cov.C[a]);
	cc_calib_free(&back);
	free(buf);
	free(pts);
}
END_TEST

/*
 * The reader's test and the writer's repair: a 3 x 3 correlation of
 * rank 2 pushed 1e-6 below positive semidefinite is refused; repaired,
 * it is accepted and moved by about that much.
 */
START_TEST(test_validate_repair)
{
	double a[3] = { 1, 2, 3 }, b[3] = { 0.5, -1, 0.2 }, C[9], D[9];
	int bi, bj;
	double eig;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			C[3 * i + j] = a[i] * a[j] + b[i] * b[j] - 1e-6 * (i == j) *
			               (a[i] * a[i] + b[i] * b[i]);
	ck_assert_int_eq(cci_cov_validate(C, 3, &bi, &bj, &eig), 3);
	ck_assert_double_lt(eig, -1e-8);
	memcpy(D, C, sizeof C);
	D[1] += 1e-3;
	ck_assert_int_eq(cci_cov_validate(D, 3, &bi, &bj, &eig), 1);
	memcpy(D, C, sizeof C);   /* a zero variance, its covariances kept */
	D[4] = 0;
	ck_assert_int_eq(cci_cov_validate(D, 3, &bi, &bj, &eig), 4);
	ck_assert_int_eq(bi, 1);
	ck_assert(bj == 0 || bj == 2);
	D[1] = D[3] = D[5] = D[7] = 0;  /* with them zero it is a covariance */
	ck_assert_int_eq(cci_cov_validate(D, 3, &bi, &bj, &eig), 0);
	ck_assert_int_eq(cci_cov_make_psd(C, 3), 0);
	ck_assert_int_eq(cci_cov_validate(C, 3, &bi, &bj, &eig), 0);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			ck_assert_double_lt(fabs(C[3 * i + j] - a[i] * a[j] - b[i] * b[j]),
			                    1e-5 * 14);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Monte Carlo: the reported sigma against the spread of re-calibrations */

/* The test pixels: centre, two edges, two corners, beyond a corner. */
static const double mc_pix[][2] = { { 322, 238 }, { 0, 240 }, { 320, 0 },
                                    { 0, 0 }, { 640, 480 },
                                    { -160, -120 } };
enum { NPIX = sizeof mc_pix / sizeof mc_pix[0] };

typedef struct {
	double s[NPIX][2], s2[NPIX][2]; /* sums of the predicted pixels */
	double rep[NPIX][2];            /* sums of the reported sigma */
	double lens[NPIX][2];           /* and of the lens's share alone */
	int n;
} mc_acc;

/* The camera-frame point at depth z whose true pixel is pix. */
static void mc_point(const cc_camera *truth, const double pix[2], double z,
                     double X[3])
{
	double xd[2], xn[2];

	cc_camera_ray(&truth->in, pix, xd);
	ck_assert_int_eq(cc_undistort(&truth->dist, xd, xn), CC_OK);
	X[0] = xn[0] * z, X[1] = xn[1] * z, X[2] = z;
}

/* c's covariance without its pose rows (the last six): the lens's share. */
static void lens_only(const cc_calib *c, cc_calib *l)
{
	int n = c->cov.n, m = n - 6;

	*l = *c;
	for (int a = 0; a < m; a++)
		for (int b = 0; b < m; b++)
			l->cov.C[a * m + b] = c->cov.C[a * n + b];
	l->cov.n = m;
}

/* Add one re-calibration: predicted pixels q, the reported S of each. */
static void mc_add(mc_acc *a, int k, const double q[2], const double S[3],
                   const double Sl[3])
{
	for (int i = 0; i < 2; i++) {
		a->s[k][i] += q[i];
		a->s2[k][i] += q[i] * q[i];
		a->rep[k][i] += sqrt(S[2 * i]);
		a->lens[k][i] += sqrt(Sl[2 * i]);
	}
}

/*
 * The table (pixel, mean reported sigma, the Monte Carlo spread), and
 * the assertion: within 10 %.  With D draws the spread's own relative
 * standard error is 1/sqrt(2 (D - 1)): 2.2 % at 1000 draws, 2.9 % at
 * 600, so 10 % is 3.4 of them and more; first-order errors beyond the
 * calibrated region come on top.
 */
static void mc_report(const char *what, const mc_acc *a)
{
	printf("%s: %d re-calibrations\n  pixel          reported sx   sy     "
	       "lens only sx  sy     Monte Carlo sx  sy\n", what, a->n);
	for (int k = 0; k < NPIX; k++) {
		double sd[2], rep[2], lens[2];
		for (int i = 0; i < 2; i++) {
			double m = a->s[k][i] / a->n;
			sd[i] = sqrt((a->s2[k][i] - a->n * m * m) / (a->n - 1));
			rep[i] = a->rep[k][i] / a->n;
			lens[i] = a->lens[k][i] / a->n;
		}
		printf("  (%4.0f, %4.0f)   %.4f %.4f     %.4f %.4f     %.4f %.4f\n",
		       mc_pix[k][0], mc_pix[k][1], rep[0], rep[1], lens[0],
		       lens[1], sd[0], sd[1]);
		for (int i = 0; i < 2; i++)
			ck_assert_msg(fabs(sd[i] / rep[i] - 1) < 0.10,
			              "%s pixel %d axis %d: spread %.4g, reported "
			              "%.4g", what, k, i, sd[i], rep[i]);
	}
}

/* The single-view Monte Carlo's camera and its rig of n points. */
static void mc_rig(tu_rng *r, cc_camera *truth, cc_corr *clean, int n)
{
	double w[3] = { 0.2, -0.3, 0.1 };

	memset(truth, 0, sizeof *truth);
	truth->in.alpha = 600, truth->in.beta = 606, truth->in.theta_deg = 90;
	truth->in.x0 = 322, truth->in.y0 = 238;
	truth->width = 640, truth->height = 480;
	truth->dist.model = CC_DIST_BROWN, truth->dist.nrad = 2;
	truth->dist.k[0] = -0.2, truth->dist.k[1] = 0.05;
	cc_rodrigues(w, truth->R);
	truth->t[2] = 4;
	for (int j = 0; j < n; j++) {
		double Q[3] = { tu_uniform(r, -1.5, 1.5), tu_uniform(r, -1.1, 1.1),
		                tu_uniform(r, -1, 1) }, p[2];
		double X[3] = { Q[0], Q[1], Q[2] + 4 }; /* the box, camera axes */
		for (int i = 0; i < 3; i++) /* P = R^T (X - t) */
			Q[i] = truth->R[0][i] * X[0] + truth->R[1][i] * X[1] +
			       truth->R[2][i] * (X[2] - 4);
		ck_assert_int_eq(cc_project(truth, Q, p), CC_OK);
		clean[j].X = Q[0], clean[j].Y = Q[1], clean[j].Z = Q[2];
		clean[j].x = p[0], clean[j].y = p[1];
	}
}

static void mc_noisy(tu_rng *r, const cc_corr *clean, cc_corr *pts, int n)
{
	for (int j = 0; j < n; j++) {
		pts[j] = clean[j];
		pts[j].x += 0.3 * tu_gauss(r);
		pts[j].y += 0.3 * tu_gauss(r);
	}
}

/* One rig, 300 points, 0.3 px, brown k1 k2: world points. */
START_TEST(test_monte_carlo_single)
{
	enum { N = 300, D = 1000 };
	cc_corr *clean = malloc(N * sizeof *clean), *pts = malloc(N * sizeof *pts);
	double P[NPIX][3];
	cc_calib_opts o = cc_calib_default_opts();
	cc_camera truth;
	mc_acc acc;
	tu_rng r;

	memset(&acc, 0, sizeof acc);
	tu_seed(&r, 2026);
	mc_rig(&r, &truth, clean, N);
	for (int k = 0; k < NPIX; k++) {
		double X[3];
		mc_point(&truth, mc_pix[k], 4, X);
		for (int i = 0; i < 3; i++)
			P[k][i] = truth.R[0][i] * X[0] + truth.R[1][i] * X[1] +
			          truth.R[2][i] * (X[2] - 4);
	}
	cc_calib_opts_dist(&o, CC_DIST_BROWN);
	for (int d = 0; d < D; d++) {
		cc_calib c, l;
		mc_noisy(&r, clean, pts, N);
		ck_assert_int_eq(cc_calibrate(pts, N, &o, &c, NULL), CC_OK);
		lens_only(&c, &l);
		for (int k = 0; k < NPIX; k++) {
			double q[2], p[2], S[3], Sl[3];
			ck_assert_int_eq(cc_project(&c.cam, P[k], q), CC_OK);
			ck_assert_int_eq(cc_project_cov(&c, P[k], 0, p, S, NULL), CC_OK);
			ck_assert_int_eq(cc_project_cov(&l, P[k], 0, p, Sl, NULL),
			                 CC_OK);
			mc_add(&acc, k, q, S, Sl);
		}
		acc.n++;
	}
	mc_report("single view, world points at depth 4", &acc);
	free(clean);
	free(pts);
}
END_TEST

/*
 * cc_camera_diff of two calibrations of one camera from independent
 * noise against what their sigma predicts: the mean square difference
 * over a 16 x 16 grid (rays, the rotation fitted away) over 100 pairs,
 * against the mean of sx^2 + sy^2 of both, far away (the rays'
 * uncertainty: translation no longer counts).  The fitted rotation takes
 * out part of what the sigma include (the frame's orientation), so the
 * ratio is at most 1 and, with 13 parameters of which 3 are that
 * rotation, not far below.
 */
START_TEST(test_diff_vs_sigma)
{
	enum { N = 300, PAIRS = 100, G = 16 };
	cc_corr *clean = malloc(N * sizeof *clean), *pts = malloc(N * sizeof *pts);
	double dsum = 0, psum = 0, d[G * G];
	cc_calib_opts o = cc_calib_default_opts();
	cc_camera truth;
	tu_rng r;

	tu_seed(&r, 2028);
	mc_rig(&r, &truth, clean, N);
	cc_calib_opts_dist(&o, CC_DIST_BROWN);
	for (int k = 0; k < PAIRS; k++) {
		cc_calib c[2];
		cc_diff df;
		double pred = 0;
		for (int i = 0; i < 2; i++) {
			mc_noisy(&r, clean, pts, N);
			ck_assert_int_eq(cc_calibrate(pts, N, &o, &c[i], NULL), CC_OK);
			c[i].cam.width = 640, c[i].cam.height = 480;
		}
		ck_assert_int_eq(cc_camera_diff(&c[0].cam, &c[1].cam, G, 1, d, &df,
		                                NULL), CC_OK);
		ck_assert_int_eq(df.n, G * G);
		for (int j = 0; j < G * G; j++)
			for (int i = 0; i < 2; i++) {
				double X[3], p[2], S[3], pix[2] = { 640.0 * (j % G) / (G - 1),
				                                    480.0 * (j / G) / (G - 1) };
				mc_point(&c[i].cam, pix, 1e6, X);
				ck_assert_int_eq(cc_project_cov(&c[i], X, 1, p, S, NULL),
				                 CC_OK);
				pred += (S[0] + S[2]) / (G * G);
			}
		dsum += df.rms * df.rms;
		psum += pred;
	}
	printf("diff of two calibrations, %d pairs: rms %.4f px, the sigma "
	       "predict %.4f px (ratio %.3f)\n", PAIRS, sqrt(dsum / PAIRS),
	       sqrt(psum / PAIRS), sqrt(dsum / psum));
	ck_assert_double_lt(sqrt(dsum / psum), 1.05);
	ck_assert_double_gt(sqrt(dsum / psum), 0.6);
	free(clean);
	free(pts);
}
END_TEST

enum { GX = 10, GY = 7, NB = GX * GY, MAXV = 8 };

/* View k of a 10 x 7 board (30 mm), tilted 15-45 degrees, 500-800 mm. */
static void board_view(tu_rng *r, const cc_camera *K, cc_corr *pts,
                       cc_camera *pose)
{
	double w[3], ang = tu_uniform(r, 15, 45) * 3.14159265358979 / 180;
	double c[3] = { 135, 90, 0 }, a = tu_uniform(r, 0, 6.2831853);

	*pose = *K;
	w[0] = ang * cos(a), w[1] = ang * sin(a), w[2] = tu_uniform(r, -0.5, 0.5);
	cc_rodrigues(w, pose->R);
	for (int i = 0; i < 3; i++)
		pose->t[i] = (i == 2 ? tu_uniform(r, 500, 800)
		                     : tu_uniform(r, -60, 60)) -
		             (pose->R[i][0] * c[0] + pose->R[i][1] * c[1] +
		              pose->R[i][2] * c[2]);
	for (int j = 0; j < NB; j++) {
		double P[3] = { 30.0 * (j % GX), 30.0 * (j / GX), 0 }, p[2];
		ck_assert_int_eq(cc_project(pose, P, p), CC_OK);
		pts[j].X = P[0], pts[j].Y = P[1], pts[j].Z = P[2];
		pts[j].x = p[0], pts[j].y = p[1];
	}
}

/*
 * mrcal's figure of a joint calibration's camera-frame point X: carried
 * into each view's frame by the true pose, back by the fitted one,
 * averaged, projected by the fitted intrinsics.
 */
static void joint_pixel(const cc_calib *c, const cc_view_result *vr,
                        const cc_camera *truth, int nv, const double X[3],
                        double q[2])
{
	double Y[3] = { 0, 0, 0 };
	cc_camera cam = c->cam;

	for (int v = 0; v < nv; v++) {
		double P[3];
		for (int i = 0; i < 3; i++)
			P[i] = truth[v].R[0][i] * (X[0] - truth[v].t[0]) +
			       truth[v].R[1][i] * (X[1] - truth[v].t[1]) +
			       truth[v].R[2][i] * (X[2] - truth[v].t[2]);
		for (int i = 0; i < 3; i++)
			Y[i] += ((vr[v].cam.R[i][0] * P[0] + vr[v].cam.R[i][1] * P[1] + vr[v].cam.R[i][2] * P[2]) + vr[v].cam.t[i]) / nv;
	}
	memset(cam.R, 0, sizeof cam.R);
	memset(cam.t, 0, sizeof cam.t);
	cam.R[0][0] = cam.R[1][1] = cam.R[2][2] = 1;
	ck_assert_int_eq(cc_project(&cam, Y, q), CC_OK);
}

/* Six board views, 0.3 px, brown k1 k2, zero skew: camera-frame points. */
START_TEST(test_monte_carlo_joint)
{
	enum { V = 6, D = 600 };
	static cc_corr clean[V][NB], pts[V][NB];
	cc_camera K, truth[V];
	cc_view_data vd[V];
	cc_view_result vr[V];
	cc_calib_opts o = cc_calib_default_opts();
	double X[NPIX][3];
	mc_acc acc;
	tu_rng r;

	memset(&K, 0, sizeof K);
	memset(&acc, 0, sizeof acc);
	K.in.alpha = 800, K.in.beta = 804, K.in.theta_deg = 90;
	K.in.x0 = 322, K.in.y0 = 238;
	K.dist.model = CC_DIST_BROWN, K.dist.nrad = 2;
	K.dist.k[0] = -0.2, K.dist.k[1] = 0.05;
	tu_seed(&r, 2027);
	for (int v = 0; v < V; v++) {
		board_view(&r, &K, clean[v], &truth[v]);
		vd[v].pts = pts[v], vd[v].n = NB;
	}
	for (int k = 0; k < NPIX; k++)
		mc_point(&K, mc_pix[k], 650, X[k]);
	cc_calib_opts_dist(&o, CC_DIST_BROWN);
	o.fix = CC_FIX_SKEW;
	for (int d = 0; d < D; d++) {
		cc_calib c, l;
		for (int v = 0; v < V; v++)
			for (int j = 0; j < NB; j++) {
				pts[v][j] = clean[v][j];
				pts[v][j].x += 0.3 * tu_gauss(&r);
				pts[v][j].y += 0.3 * tu_gauss(&r);
			}
		ck_assert_int_eq(cc_calibrate_joint(vd, V, &o, &c, vr, NULL), CC_OK);
		lens_only(&c, &l);
		for (int k = 0; k < NPIX; k++) {
			double q[2], p[2], S[3], Sl[3];
			joint_pixel(&c, vr, truth, V, X[k], q);
			ck_assert_int_eq(cc_project_cov(&c, X[k], 1, p, S, NULL), CC_OK);
			ck_assert_int_eq(cc_project_cov(&l, X[k], 1, p, Sl, NULL),
			                 CC_OK);
			mc_add(&acc, k, q, S, Sl);
		}
		acc.n++;
	}
	mc_report("joint, 6 board views, camera-frame points at 650 mm", &acc);
}
END_TEST

/*
 * The arrow solver by blocks against LAPACK's dense Cholesky on random
 * positive definite arrow matrices (J^T J of a random J with the arrow's
 * zeros), and its condition estimate against dpocon's.
 */
START_TEST(test_arrow_blocks)
{
	static const int shape[][2] = { { 0, 2 }, { 3, 2 }, { 6, 5 },
	                                { 12, 9 } };
	int ns = shape[_i][0], nb = shape[_i][1], nf = ns + 6 * nb, nr = 3;
	size_t nn = (size_t)nf * (size_t)nf;
	double *H = calloc(4 * nn + 2 * (size_t)nf * nr, sizeof *H);
	double *D = H + nn, *F = D + nn, *J = F + nn, *B = J + nn;
	double *X = B + (size_t)nf * nr, anorm = 0, rc_arrow, rc_dense;
	tu_rng r;

	ck_assert_ptr_nonnull(H);
	tu_seed(&r, 42 + (uint64_t)_i);
	/* nf rows of J per block, each touching the shared columns and one
	   block's; H = J^T J */
	for (int row = 0; row < nf; row++) {
		double jr[80] = { 0 }; /* nf <= 80 */
		int k = row % (nb > 0 ? nb : 1), o = ns + 6 * k;
		for (int c = 0; c < ns; c++)
			jr[c] = tu_uniform(&r, -1, 1);
		for (int c = 0; c < 6; c++)
			jr[o + c] = tu_uniform(&r, -1, 1) * (1 + 100 * (c == 3));
		for (int a = 0; a < nf; a++)
			for (int b = 0; b < nf; b++)
				H[a + (size_t)nf * b] += jr[a] * jr[b];
	}
	for (int a = 0; a < nf; a++)
		H[a + (size_t)nf * a] += 1e-3; /* well away from singular */
	for (int c = 0; c < nf * nr; c++)
		B[c] = X[c] = tu_uniform(&r, -1, 1);
	memcpy(D, H, nn * sizeof *D);
	memcpy(F, H, nn * sizeof *F);
	for (int j = 0; j < nf; j++) {
		double col = 0;
		for (int i = 0; i < nf; i++)
			col += fabs(H[i + (size_t)nf * j]);
		anorm = fmax(anorm, col);
	}
	ck_assert_int_eq(LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', nf, nr, D, nf, B,
	                               nf), 0);
	ck_assert_int_eq(cci_cov_arrow_factor(F, nf, ns), 0);
	ck_assert_int_eq(cci_cov_arrow_apply(F, nf, ns, X, nr), 0);
	ck_assert_double_le(tu_reldiff(X, B, nf * nr, 1e-12), 1e-10);
	ck_assert_int_eq(LAPACKE_dpocon(LAPACK_COL_MAJOR, 'U', nf, D, nf, anorm,
	                                &rc_dense), 0);
	ck_assert_int_eq(cci_cov_arrow_rcond(F, nf, ns, anorm, &rc_arrow), 0);
	ck_assert(rc_dense > 0);
	/* the same estimator on the same matrix: equal but for rounding */
	ck_assert_double_le(fabs(rc_arrow / rc_dense - 1), 1e-8);
	/* and cci_cov_arrow_solve is the two steps */
	memcpy(F, H, nn * sizeof *F);
	ck_assert_int_eq(cci_cov_arrow_solve(F, nf, ns, X, nr), 0);
	free(H);
}
END_TEST

static Suite *cov_suite(void)
{
	Suite *s = suite_create("cov");
	TCase *t = tcase_create("core");

	tcase_add_loop_test(t, test_jacobian, 0, 6);
	tcase_add_test(t, test_single_view);
	tcase_add_test(t, test_unit_aspect);
	tcase_add_loop_test(t, test_joint_block, 0, 2);
	tcase_add_test(t, test_round_trip);
	tcase_add_test(t, test_validate_repair);
	tcase_add_test(t, test_monte_carlo_single);
	tcase_add_test(t, test_monte_carlo_joint);
	tcase_add_test(t, test_diff_vs_sigma);
	tcase_add_loop_test(t, test_arrow_blocks, 0, 4);
	tcase_set_timeout(t, 120);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(cov_suite)

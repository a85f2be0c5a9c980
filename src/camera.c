/*
 * camera.c - the pinhole camera of (1.14): K, M = K (R t), the centre,
 * rotations, and reprojection errors.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "model.h"

void cc_sincos(double theta, double *s, double *c)
{
	if (theta == CC_PI / 2) {
		*s = 1, *c = 0;
		return;
	}
	*s = sin(theta);
	*c = cos(theta);
}

void cc_camera_K(const cc_intrinsics *in, double K[3][3])
{
	double s, c;

	cc_sincos(cc_rad(in->theta_deg), &s, &c);

	K[0][0] = in->alpha;
	K[0][1] = c == 0 ? 0 : -in->alpha * c / s; /* no "-0" */
	K[0][2] = in->x0;
	K[1][0] = 0;
	K[1][1] = in->beta / s;
	K[1][2] = in->y0;
	K[2][0] = K[2][1] = 0;
	K[2][2] = 1;
}

void cc_camera_M(const cc_camera *cam, double M[3][4])
{
	double K[3][3];

	cc_camera_K(&cam->in, K);
	for (int r = 0; r < 3; r++) {
		for (int c = 0; c < 3; c++)
			M[r][c] = K[r][0] * cam->R[0][c] + K[r][1] * cam->R[1][c] +
			          K[r][2] * cam->R[2][c];
		M[r][3] = K[r][0] * cam->t[0] + K[r][1] * cam->t[1] +
		          K[r][2] * cam->t[2];
	}
	/* the third row is (r3, t3) with ||r3|| = 1: already canonical */
}

void cc_camera_center(const cc_camera *cam, double O[3])
{
	for (int c = 0; c < 3; c++)
		O[c] = -(cam->R[0][c] * cam->t[0] + cam->R[1][c] * cam->t[1] +
		         cam->R[2][c] * cam->t[2]);
}

void cc_rodrigues(const double w[3], double R[3][3])
{
	double th2 = cc_dot3(w, w), th = sqrt(th2), a, b;
	double W[3][3] = { { 0, -w[2], w[1] }, { w[2], 0, -w[0] },
	                   { -w[1], w[0], 0 } };

	/* R = I + a [w]x + b [w]x^2, with Taylor forms near 0 */
	if (th < 1e-4) {
		a = 1 - th2 / 6;
		b = 0.5 - th2 / 24;
	} else {
		a = sin(th) / th;
		b = (1 - cos(th)) / th2;
	}
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double w2 = W[i][0] * W[0][j] + W[i][1] * W[1][j] +
			            W[i][2] * W[2][j];
			R[i][j] = (i == j) + a * W[i][j] + b * w2;
		}
}

void cc_rotation_log(const double *Rm, double w[3])
{
	const double (*R)[3] = (const double (*)[3])Rm;
	double v[3] = { R[2][1] - R[1][2], R[0][2] - R[2][0], R[1][0] - R[0][1] };
	double c = (R[0][0] + R[1][1] + R[2][2] - 1) / 2, s, th;

	c = c > 1 ? 1 : c < -1 ? -1 : c;
	s = sqrt(cc_dot3(v, v)) / 2;
	th = atan2(s, c);
	if (th < 1e-4) {
		for (int i = 0; i < 3; i++)
			w[i] = v[i] / 2 * (1 + th * th / 6);
		return;
	}
	if (th < 3.1) {
		for (int i = 0; i < 3; i++)
			w[i] = v[i] * th / (2 * sin(th));
		return;
	}
	/* near pi: the axis from the symmetric part,
	   (R + R^T) / 2 - c I = (1 - c) u u^T */
	{
		int k = 0;
		double u[3], nu;
		for (int i = 1; i < 3; i++)
			if (R[i][i] > R[k][k])
				k = i;
		for (int i = 0; i < 3; i++)
			u[i] = (R[i][k] + R[k][i]) / 2 - (i == k) * c;
		nu = sqrt(cc_dot3(u, u));
		if (cc_dot3(u, v) < 0)
			nu = -nu;
		for (int i = 0; i < 3; i++)
			w[i] = u[i] / nu * th;
	}
}

static void accumulate(cc_reproj *out, double ex, double ey)
{
	double e2 = ex * ex + ey * ey;

	out->sse += e2;
	if (e2 > out->max)
		out->max = e2;
}

static void finish(cc_reproj *out)
{
	size_t good = out->n - out->failed;

	out->max = sqrt(out->max);
	out->rms = good > 0 ? sqrt(out->sse / (double)good) : 0;
}

cc_status cc_residual(const cc_camera *cam, const cc_corr *c, double r[2])
{
	double intr[CC_NI] = { cam->in.alpha, cam->in.beta,
	                       cc_rad(cam->in.theta_deg), cam->in.x0,
	                       cam->in.y0 };
	double pose[CC_NPOSE] = { 0, 0, 0, cam->t[0], cam->t[1], cam->t[2] };

	return cc_model_residual(cam->dist.model, intr, cam->dist.k, pose,
	                         &cam->R[0][0], c, r, NULL) == 0 ? CC_OK
	                                                  : CC_ERR_NUMERIC;
}

/*
 * The residuals of the model, so that for fp cameras the figures are
 * those the refinement minimised: lambda from the observed pixel.
 */
void cc_reprojection_masked(const cc_camera *cam, const cc_corr *pts,
                            size_t n, const unsigned char *mask,
                            cc_reproj *out)
{
	double intr[CC_NI] = { cam->in.alpha, cam->in.beta,
	                       cc_rad(cam->in.theta_deg), cam->in.x0,
	                       cam->in.y0 };
	double pose[CC_NPOSE] = { 0, 0, 0, cam->t[0], cam->t[1], cam->t[2] };
	cc_model_view v;

	cc_model_prepare(cam->dist.model, intr, cam->dist.k, pose,
	                 &cam->R[0][0], &v);
	memset(out, 0, sizeof *out);
	for (size_t i = 0; i < n; i++) {
		double r[2];
		if (mask && !mask[i])
			continue;
		out->n++;
		if (cc_model_residual_v(&v, &pts[i], r, NULL) != 0) {
			out->failed++;
			continue;
		}
		accumulate(out, r[0], r[1]);
	}
	finish(out);
}

void cc_reprojection(const cc_camera *cam, const cc_corr *pts, size_t n,
                     cc_reproj *out)
{
	cc_reprojection_masked(cam, pts, n, NULL, out);
}

int cc_M_error(double M[3][4], const cc_corr *c, double *e)
{
	double P[4] = { c->X, c->Y, c->Z, 1 }, h[3];

	for (int r = 0; r < 3; r++)
		h[r] = M[r][0] * P[0] + M[r][1] * P[1] + M[r][2] * P[2] +
		       M[r][3] * P[3];
	if (!(h[2] > 0))
		return -1;
	*e = hypot(c->x - h[0] / h[2], c->y - h[1] / h[2]);
	return 0;
}

void cc_reprojection_M_masked(double M[3][4], const cc_corr *pts, size_t n,
                              const unsigned char *mask, cc_reproj *out)
{
	memset(out, 0, sizeof *out);
	for (size_t i = 0; i < n; i++) {
		double e;
		if (mask && !mask[i])
			continue;
		out->n++;
		if (cc_M_error(M, &pts[i], &e) != 0) {
			out->failed++;
			continue;
		}
		accumulate(out, e, 0);
	}
	finish(out);
}

void cc_reprojection_M(double M[3][4], const cc_corr *pts, size_t n,
                       cc_reproj *out)
{
	cc_reprojection_M_masked(M, pts, n, NULL, out);
}

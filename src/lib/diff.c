/*
 * diff.c - the difference of two cameras' projections over the image
 * (design §4.14): each node's ray through camera A, turned by the
 * rotation that best aligns A's rays with B's, projected through B.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"

/* The unit ray of pixel (u, v) through cam's lens; 0, or -1 for none. */
static int unit_ray(const cc_camera *cam, double u, double v, double r[3])
{
	double p[2] = { u, v }, xd[2], len;

	cc_camera_ray(&cam->in, p, xd);
	if (cc_undistort_ray(&cam->dist, xd, r) != CC_OK)
		return -1;
	len = sqrt(cci_dot3(r, r));
	if (!(len > 0) || !isfinite(len))
		return -1;
	for (int i = 0; i < 3; i++)
		r[i] /= len;
	return 0;
}

/*
 * Wahba's problem: the rotation R minimising sum |b - R a|^2 over the
 * nodes' ray pairs, R = V diag(1, 1, det V U^T) U^T from the SVD
 * U S V^T of H = sum a b^T (Kabsch).  -1 when LAPACK fails; -2 when H
 * has rank 1 (one ray, or rays all along one line): the turn about
 * that line is then free and R arbitrary.
 */
static int fit_rotation(double H[3][3], double R[3][3])
{
	double A[9], s[3], U[9], Vt[9], d;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			A[i + 3 * j] = H[i][j];
	if (cci_svd(3, 3, A, 3, s, U, 3, Vt, 3) != 0)
		return -1;
	if (!(s[1] > 1e-9 * s[0]))
		return -2;
	/* R = V D U^T: R[i][j] = sum_k Vt[k][i] D_k U[j][k] */
	for (int pass = 0; pass < 2; pass++) {
		d = pass == 0 ? 1 : -1;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++) {
				R[i][j] = 0;
				for (int k = 0; k < 3; k++)
					R[i][j] += CM(Vt, 3, k, i) * (k == 2 ? d : 1) *
					           CM(U, 3, j, k);
			}
		if (R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
		    R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
		    R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]) > 0)
			return 0;
	}
	return -1;
}

/* The node's pixel through B of A's ray turned by R; d its distance. */
static int node_diff(const cc_camera *b0, double R[3][3],
                     const double a[3], const double q[2], double *d)
{
	double X[3], p[2];

	for (int i = 0; i < 3; i++)
		X[i] = cci_dot3(R[i], a);
	if (cc_project(b0, X, p) != CC_OK || !isfinite(p[0]) || !isfinite(p[1]))
		return -1;
	*d = hypot(p[0] - q[0], p[1] - q[1]);
	return 0;
}

cc_status cc_camera_diff(const cc_camera *a, const cc_camera *b, int n,
                         int fit, double *d, cc_diff *out, cc_error *err)
{
	double (*ra)[3] = malloc((size_t)n * (size_t)n * sizeof *ra);
	double H[3][3] = { { 0 } }, sum = 0;
	cc_camera b0 = *b;
	int w = a->width, h = a->height, rc, pairs = 0;

	memset(out, 0, sizeof *out);
	if (ra == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	if (n < 2 || w <= 0 || h <= 0) {
		free(ra);
		return cci_fail(err, CC_ERR_INVAL, NULL, 0, "a grid of 2 x 2 or "
		               "more over a known image size is needed");
	}
	memset(b0.R, 0, sizeof b0.R);
	memset(b0.t, 0, sizeof b0.t);
	for (int i = 0; i < 3; i++)
		b0.R[i][i] = out->R[i][i] = 1;
	for (int k = 0; k < n * n; k++) {
		double u = (double)w * (k % n) / (n - 1), v = (double)h * (k / n) / (n - 1);
		double rb[3];
		ra[k][0] = NAN;
		if (unit_ray(a, u, v, ra[k]) != 0) {
			ra[k][0] = NAN;
			continue;
		}
		if (unit_ray(b, u, v, rb) != 0)
			continue;
		pairs++;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				H[i][j] += ra[k][i] * rb[j];
	}
	if (fit && (rc = fit_rotation(H, out->R)) != 0) {
		free(ra);
		if (rc == -2)
			return cci_fail(err, CC_ERR_NUMERIC, NULL, 0, "%s: the "
			               "rotation between the cameras is not determined "
			               "(a finer grid may help, or no rotation fitted)",
			               pairs == 0 ? "no pixel of the grid projects "
			               "through both cameras" : "fewer than two pixels "
			               "of the grid, in different directions, have a "
			               "ray through both cameras");
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the rotation between the cameras could not be fitted");
	}
	for (int k = 0; k < n * n; k++) {
		double q[2] = { (double)w * (k % n) / (n - 1),
		                (double)h * (k / n) / (n - 1) };
		d[k] = NAN;
		if (isnan(ra[k][0]) || node_diff(&b0, out->R, ra[k], q, &d[k]) != 0) {
			d[k] = NAN;
			out->skipped++;
			continue;
		}
		sum += d[k] * d[k];
		if (out->n++ == 0 || d[k] > out->max) {
			out->max = d[k];
			out->max_at[0] = q[0], out->max_at[1] = q[1];
		}
	}
	free(ra);
	if (out->n == 0)
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0, "no pixel of the grid "
		               "projects through both cameras");
	out->rms = sqrt(sum / out->n);
	cc_rotation_log(&out->R[0][0], out->w);
	return CC_OK;
}

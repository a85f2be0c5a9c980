/*
 * reproj.c - reprojection errors (design §5): per point, Euclidean, in
 * pixels, over the points of a mask.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "model.h"
#include "normal.h"
#include "reproj.h"

/* Points a block of residuals (cci_normal_residuals) takes at a time. */
enum { CHUNK = 256 };

/* Point i's error: the sums, and the list of the worst (squared here). */
static void accumulate(cc_reproj *out, size_t i, double ex, double ey)
{
	double e2 = ex * ex + ey * ey;
	int k = out->nworst < CC_NWORST ? out->nworst++ : CC_NWORST;

	out->sse += e2;
	if (e2 > out->max)
		out->max = e2;
	/* insertion into the descending list; ties keep the earlier point */
	while (k > 0 && out->worst[k - 1].err < e2) {
		if (k < CC_NWORST)
			out->worst[k] = out->worst[k - 1];
		k--;
	}
	if (k < CC_NWORST) {
		out->worst[k].index = i;
		out->worst[k].err = e2;
	}
}

static void finish(cc_reproj *out)
{
	size_t good = out->n - out->failed;

	out->max = sqrt(out->max);
	out->rms = good > 0 ? sqrt(out->sse / (double)good) : 0;
	for (int k = 0; k < out->nworst; k++)
		out->worst[k].err = sqrt(out->worst[k].err);
}

/*
 * The residuals of the model, so that for fp cameras the figures are
 * those the refinement minimised: lambda from the observed pixel.
 */
void cci_reprojection_masked(const cc_camera *cam, const cc_corr *pts,
                             size_t n, const unsigned char *mask,
                             cc_reproj *out)
{
	cci_model_view v;

	cci_model_prepare_camera(cam, &v);
	memset(out, 0, sizeof *out);
	for (size_t i0 = 0; i0 < n; i0 += CHUNK) {
		size_t m = n - i0 < CHUNK ? n - i0 : CHUNK;
		double r[2 * CHUNK];
		/* by blocks for the models normal.c takes; a point outside the
		   model sends its chunk through the model one point at a time */
		int fast = cci_normal_fast(&v) &&
		           cci_normal_residuals(&v, pts + i0, m, r) == 0;
		for (size_t i = i0; i < i0 + m; i++) {
			double *ri = r + 2 * (i - i0);
			if (mask && !mask[i])
				continue;
			out->n++;
			if (!fast && cci_model_residual_v(&v, &pts[i], ri, NULL) != 0) {
				out->failed++;
				continue;
			}
			accumulate(out, i, ri[0], ri[1]);
		}
	}
	finish(out);
}

void cc_reprojection(const cc_camera *cam, const cc_corr *pts, size_t n,
                     cc_reproj *out)
{
	cci_reprojection_masked(cam, pts, n, NULL, out);
}

int cci_M_error(double M[3][4], const cc_corr *c, double *e)
{
	double P[4] = { c->X, c->Y, c->Z, 1 }, h[3];

	for (int r = 0; r < 3; r++)
		h[r] = M[r][0] * P[0] + M[r][1] * P[1] + M[r][2] * P[2] +
		       M[r][3] * P[3];
	if (!(h[2] > 0))
		return -1;
	{
		double dx = c->x - h[0] / h[2], dy = c->y - h[1] / h[2];
		double s = dx * dx + dy * dy;
		/* hypot only where the squares over- or underflow: it is a
		   call, and this runs for every point */
		*e = s < HUGE_VAL && s >= 1e-290 ? sqrt(s) : hypot(dx, dy);
	}
	return 0;
}

void cci_reprojection_M_masked(double M[3][4], const cc_corr *pts, size_t n,
                               const unsigned char *mask, cc_reproj *out)
{
	memset(out, 0, sizeof *out);
	for (size_t i = 0; i < n; i++) {
		double e;
		if (mask && !mask[i])
			continue;
		out->n++;
		if (cci_M_error(M, &pts[i], &e) != 0) {
			out->failed++;
			continue;
		}
		accumulate(out, i, e, 0);
	}
	finish(out);
}

void cc_reprojection_M(double M[3][4], const cc_corr *pts, size_t n,
                       cc_reproj *out)
{
	cci_reprojection_M_masked(M, pts, n, NULL, out);
}

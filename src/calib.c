/*
 * calib.c - calibration from correspondences: the linear estimate
 * (§1.3.1), then the refinement of (1.33) by the LM solver (§1.3.2).
 *
 * The refinement never stores a Jacobian: the solver's normal-equation
 * callback runs over the points once per linearisation and accumulates
 * J^T J and J^T r from each point's 2 x 16 Jacobian row pair.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "model.h"

/*
 * Free parameters.  Every entry of the full vector (intrinsics,
 * distortion, pose) is either fixed at base[i] or equal to
 * coef[i] * p[map[i]]; tying beta to alpha (unit aspect) is two entries
 * sharing one free parameter.
 */
typedef struct {
	int map[CC_NVIEW];
	double coef[CC_NVIEW];
	double base[CC_NVIEW];
	int nfree;
	cc_dist_model dm;
	double R0[3][3];
	const cc_corr *pts;
	size_t n;
} problem;

cc_calib_opts cc_calib_default_opts(void)
{
	cc_calib_opts o;

	memset(&o, 0, sizeof o);
	o.nonlinear = 1;
	o.dist = CC_DIST_FP;
	o.nrad = 2;
	o.lm = cc_lm_default_params();
	return o;
}

static void expand(const problem *pr, const double *p, double full[CC_NVIEW])
{
	for (int i = 0; i < CC_NVIEW; i++)
		full[i] = pr->map[i] >= 0 ? pr->coef[i] * p[pr->map[i]]
		                          : pr->base[i];
}

/* The LM's normal-equation callback (see cc_lm_normal_fn). */
static int normal_eq(const double *p, double *sse, double *JtJ, double *Jtr,
                     void *ctx)
{
	const problem *pr = ctx;
	int nf = pr->nfree;
	double full[CC_NVIEW], s = 0;

	expand(pr, p, full);
	for (size_t k = 0; k < pr->n; k++) {
		double r[2], J[2][CC_NVIEW], Jf[2][CC_NVIEW];
		if (cc_model_residual(pr->dm, full + CC_J_IN, full + CC_J_DIST,
		                      full + CC_J_POSE, &pr->R0[0][0], &pr->pts[k], r,
		                      JtJ ? J : NULL) != 0)
			return -1;
		s += r[0] * r[0] + r[1] * r[1];
		if (JtJ == NULL)
			continue;
		memset(Jf, 0, sizeof Jf);
		for (int i = 0; i < CC_NVIEW; i++)
			if (pr->map[i] >= 0) {
				Jf[0][pr->map[i]] += pr->coef[i] * J[0][i];
				Jf[1][pr->map[i]] += pr->coef[i] * J[1][i];
			}
		for (int a = 0; a < nf; a++) {
			Jtr[a] += Jf[0][a] * r[0] + Jf[1][a] * r[1];
			for (int b = a; b < nf; b++)
				JtJ[a + nf * b] += Jf[0][a] * Jf[0][b] +
				                   Jf[1][a] * Jf[1][b];
		}
	}
	if (JtJ != NULL)
		for (int a = 0; a < nf; a++)
			for (int b = a + 1; b < nf; b++)
				JtJ[b + nf * a] = JtJ[a + nf * b];
	*sse = s;
	return isfinite(s) ? 0 : -1;
}

static int dist_slot_free(const cc_calib_opts *o, int j)
{
	if (o->dist == CC_DIST_FP)
		return j < o->nrad;
	if (o->dist == CC_DIST_BROWN) {
		if (j == 2 || j == 3)
			return o->tangential;
		return (j == 0 && o->nrad >= 1) || (j == 1 && o->nrad >= 2) ||
		       (j == 4 && o->nrad >= 3);
	}
	return 0;
}

/* Set up the parameter map from the linear camera and the options. */
static void setup(problem *pr, const cc_camera *cam, const cc_calib_opts *o,
                  double *p)
{
	double *b = pr->base;
	int nf = 0;

	memset(pr->base, 0, sizeof pr->base);
	b[0] = cam->in.alpha, b[1] = cam->in.beta, b[2] = cc_rad(cam->in.theta_deg);
	b[3] = cam->in.x0, b[4] = cam->in.y0;
	for (int i = 0; i < 3; i++)
		b[CC_J_POSE + 3 + i] = cam->t[i];
	if (o->fix & CC_FIX_SKEW)
		b[2] = CC_PI / 2;
	if (o->fix & CC_FIX_ASPECT) {
		double f = (fabs(b[0]) + fabs(b[1])) / 2;
		b[0] = f;
		b[1] = b[1] < 0 ? -f : f;
	}
	for (int i = 0; i < CC_NVIEW; i++) {
		int fixed = (i == 2 && (o->fix & CC_FIX_SKEW)) ||
		            ((i == 3 || i == 4) && (o->fix & CC_FIX_CENTER)) ||
		            (i >= CC_J_DIST && i < CC_J_POSE &&
		             !dist_slot_free(o, i - CC_J_DIST));
		pr->coef[i] = 1;
		pr->map[i] = -1;
		if (fixed)
			continue;
		if (i == 1 && (o->fix & CC_FIX_ASPECT)) {
			pr->map[1] = pr->map[0];
			pr->coef[1] = b[1] < 0 ? -1 : 1;
			continue;
		}
		p[nf] = b[i];
		pr->map[i] = nf++;
	}
	pr->nfree = nf;
	pr->dm = o->dist;
	memcpy(pr->R0, cam->R, sizeof pr->R0);
}

/*
 * fy = beta / sin(theta) to first order: the gradient (1/s, -beta c/s^2)
 * against the covariance of (beta, theta).
 */
static double fy_sigma(const problem *pr, const double full[CC_NVIEW],
                       const double *cov, int cov_ok)
{
	int nf = pr->nfree, jb = pr->map[1], jt = pr->map[2];
	double s, c;
	double gb, gt, v;

	cc_sincos(full[2], &s, &c);
	gb = pr->coef[1] / s;
	gt = -full[1] * c / (s * s);
	if (!cov_ok || jb < 0)
		return -1;
	v = gb * gb * cov[jb + nf * jb];
	if (jt >= 0)
		v += 2 * gb * gt * cov[jb + nf * jt] + gt * gt * cov[jt + nf * jt];
	return sqrt(v);
}

/* The refined camera and the 1-sigma of intrinsics and distortion. */
static void collect(const problem *pr, const double *p, const double *cov,
                    int cov_ok, cc_calib *out)
{
	double full[CC_NVIEW], Rw[3][3];
	cc_camera *cam = &out->cam;

	expand(pr, p, full);
	cam->in.alpha = full[0], cam->in.beta = full[1];
	cam->in.theta_deg = cc_deg(full[2]), cam->in.x0 = full[3], cam->in.y0 = full[4];
	memcpy(cam->dist.k, full + CC_J_DIST, sizeof cam->dist.k);
	cc_rodrigues(full + CC_J_POSE, Rw);
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 3; j++)
			cam->R[i][j] = cc_dot3(Rw[i], (double[3]){ pr->R0[0][j],
			                       pr->R0[1][j], pr->R0[2][j] });
		cam->t[i] = full[CC_J_POSE + 3 + i];
	}
	for (int i = 0; i < CC_P_COUNT; i++) {
		int j = pr->map[i];
		out->sigma[i] = -1;
		if (j >= 0 && cov_ok)
			out->sigma[i] = fabs(pr->coef[i]) *
			                sqrt(cov[j + pr->nfree * j]);
	}
	out->sigma_fy = fy_sigma(pr, full, cov, cov_ok);
}

static cc_status refine(const cc_corr *pts, size_t n, const cc_calib_opts *o,
                        cc_calib *out, cc_error *err)
{
	double p[CC_NVIEW], cov[CC_NVIEW * CC_NVIEW];
	cc_lm_problem pb;
	problem pr;
	cc_status s;

	setup(&pr, &out->cam, o, p);
	pr.pts = pts;
	pr.n = n;
	out->nfree = pr.nfree;
	if (2 * n <= (size_t)pr.nfree)
		return cc_fail(err, CC_ERR_TOOFEW, NULL, 0,
		               "%zu points cannot determine %d parameters", n,
		               pr.nfree);
	pb.n = pr.nfree;
	pb.m = (int)(2 * n > (size_t)1 << 30 ? (size_t)1 << 30 : 2 * n);
	pb.residual = NULL;
	pb.normal = normal_eq;
	pb.ctx = &pr;
	s = cc_lm_solve(&pb, p, &o->lm, NULL, cov, &out->lm);
	if (s != CC_OK)
		return cc_fail(err, s, NULL, 0, "the refinement failed: %s",
		               cc_strerror(s));
	out->cam.dist.model = o->dist;
	out->cam.dist.nrad = o->dist == CC_DIST_NONE ? 0 : o->nrad;
	out->cam.dist.tangential = o->dist == CC_DIST_BROWN && o->tangential;
	collect(&pr, p, cov, out->lm.cov_ok, out);
	out->nonlinear = 1;
	out->sigma_hat = sqrt(out->lm.sse / (double)(2 * n - (size_t)pr.nfree));
	if (!out->lm.converged)
		return cc_fail(err, CC_ERR_NOCONV, NULL, 0,
		               "the refinement did not converge (%s after %d "
		               "iterations)", cc_lm_reason_str(out->lm.reason),
		               out->lm.iterations);
	if (!out->lm.cov_ok)
		cc_warn(err, "the parameters are not all determined by the data: "
		        "no uncertainty is reported");
	return CC_OK;
}

static cc_status check_opts(const cc_calib_opts *o, cc_error *err)
{
	if (o->nrad < 0 || o->nrad > 3)
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "the number of radial terms must be 0 to 3");
	if (o->tangential && o->dist != CC_DIST_BROWN)
		return cc_fail(err, CC_ERR_INVAL, NULL, 0,
		               "tangential distortion needs the brown model");
	return CC_OK;
}

cc_status cc_calibrate(const cc_corr *pts, size_t n, const cc_calib_opts *o,
                       cc_calib *out, cc_error *err)
{
	cc_status s;

	if (pts == NULL || o == NULL || out == NULL)
		return CC_ERR_INVAL;
	memset(out, 0, sizeof *out);
	out->has_pose = 1;
	for (int i = 0; i < CC_P_COUNT; i++)
		out->sigma[i] = -1;
	if ((s = check_opts(o, err)) != CC_OK)
		return s;
	if ((s = cc_dlt(pts, n, o->dlt_flags, &out->dlt, err)) != CC_OK)
		return s;
	if ((s = cc_decompose(out->dlt.M, pts, n, &out->cam, &out->diag,
	                      err)) != CC_OK)
		return s;
	if (out->diag.behind > 0)
		return cc_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		               "%zu of %zu points are behind the camera: the "
		               "correspondences are inconsistent",
		               out->diag.behind, n);
	if (out->cam.mirrored)
		cc_warn(err, "the pixel frame is mirrored relative to the world "
		        "(e.g. image y measured upwards): beta is negative");
	cc_reprojection_M(out->dlt.M, pts, n, &out->linear);
	if (o->nonlinear && (s = refine(pts, n, o, out, err)) != CC_OK)
		return s;
	cc_reprojection(&out->cam, pts, n, &out->final);
	return CC_OK;
}

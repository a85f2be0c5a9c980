/*
 * refine.c - minimise (1.33), summed over views, with the generic LM
 * (design §4).
 *
 * The parameter vector is the free shared parameters (intrinsics and
 * distortion, per the options; then a board's warp kx, ky when refined,
 * design §4.12) followed by six per view (rotation increment w about the
 * view's starting rotation, and t).  No Jacobian is
 * stored: the solver's normal-equation callback runs over the points and
 * accumulates J^T J and J^T r from each point's 2 x 16 Jacobian, so memory
 * does not grow with the number of points.  A robust loss enters as
 * iteratively reweighted least squares: each point's weight rho'(|r|^2)
 * multiplies its contribution, and the cost the solver sees is sum rho.
 */
#include <math.h>
#include <stdlib.h>

#include <lapacke.h>
#include <string.h>

#include "internal.h"
#include "model.h"
#include "refine.h"
#include "rotation.h"
#include "distort.h"
#include "cov.h"
#include "lm.h"
#include "normal.h"

/* The shared entries of the full vector, in the order of CC_P_*. */
enum { NS = CC_NI + CC_ND };
/* A view's sums have a power-of-two leading dimension: the per-point
   loop indexes them with a shift (5% of a brown calibration at 25). */
enum { LDA = 32 };
/* The most free parameters the linearity probe (design §4.7) takes. */
enum { LIN_MAX_NF = 2000 };
/* A view's columns: the model's, then the warp's two. */
enum { NCOL = CC_NVIEW + 2 };
typedef char cci_lda_fits[(int)LDA >= (int)NCOL ? 1 : -1];
typedef char cci_ns_is_p_count[(int)NS == (int)CC_P_COUNT ? 1 : -1];

typedef struct {
	int map[NS];       /* free index, or -1 when fixed */
	double coef[NS];   /* full[i] = coef[i] * p[map[i]] (unit aspect: -1) */
	double base[NS];   /* fixed values */
	int ns;            /* free shared parameters */
	int nviews;
	cci_view *views;
	double (*R0)[3][3]; /* each view's starting rotation */
	double (*frame)[4];  /* each view's world frame: c (3) and s, P' =
	                        s (P - c), design §4.10 */
	cc_dist_model dm;
	unsigned dflags;   /* thin prism, tilt */
	cc_loss loss;
	double c2;         /* loss scale squared */
	int warp;          /* a board's warp: p[iw], p[iw + 1] */
	int iw;
	double extent[2];  /* the board's (cci_warp_basis) */
} problem;

/* rho(s) and its derivative for s = |r|^2 (Triggs et al., 2000). */
static double loss(const problem *pr, double s, double *w)
{
	double c2 = pr->c2;

	switch (pr->loss) {
	case CC_LOSS_HUBER:
		if (s <= c2) {
			*w = 1;
			return s;
		}
		*w = sqrt(c2 / s);
		return 2 * sqrt(c2 * s) - c2;
	case CC_LOSS_CAUCHY:
		*w = 1 / (1 + s / c2);
		return c2 * log1p(s / c2);
	case CC_LOSS_NONE:
		break;
	}
	*w = 1;
	return s;
}

static void shared_full(const problem *pr, const double *p, double full[NS])
{
	for (int i = 0; i < NS; i++)
		full[i] = pr->map[i] >= 0 ? pr->coef[i] * p[pr->map[i]]
		                          : pr->base[i];
}

/*
 * One view's columns of the full vector that are free: their index in
 * the free vector and their coefficient (shared entries through the map,
 * the view's six pose entries directly).
 */
static int view_columns(const problem *pr, int base, int col[NCOL],
                        int idx[NCOL], double cf[NCOL])
{
	int m = 0;

	for (int i = 0; i < NCOL; i++) {
		int fi = i < NS ? pr->map[i] : i < CC_NVIEW ? base + (i - NS)
		       : pr->warp ? pr->iw + (i - CC_NVIEW) : -1;
		if (fi < 0)
			continue;
		col[m] = i;
		idx[m] = fi;
		cf[m] = i < NS ? pr->coef[i] : 1;
		m++;
	}
	return m;
}

/* One point's residual and (J, Jw not NULL) Jacobian, warped or not. */
static int residual(const problem *pr, const double *p,
                    const cci_model_view *mv, const cc_corr *c, double r[2],
                    double J[2][CC_NVIEW], double Jw[2][2])
{
	if (!pr->warp)
		return cci_model_residual_v(mv, c, r, J);
	return cci_model_residual_warp(mv, pr->extent, p + pr->iw, c, r, J, Jw);
}

/* Declared in refine.h. */
void cci_scatter_sums(int m, const int *idx, const double *cf,
                      const double *A, int lda, const double *g, int nf,
                      double *JtJ, double *Jtr)
{
	for (int b = 0; b < m; b++) {
		Jtr[idx[b]] += cf[b] * g[b];
		for (int a = 0; a <= b; a++) {
			int lo = idx[a] < idx[b] ? idx[a] : idx[b];
			int hi = idx[a] < idx[b] ? idx[b] : idx[a];
			double v = cf[a] * cf[b] * A[a + (size_t)lda * b];
			JtJ[lo + (size_t)nf * hi] += v;
			if (a != b && lo == hi)
				JtJ[lo + (size_t)nf * hi] += v;
		}
	}
}

/*
 * View v's pose in its own world frame (design §4.10), on the shared
 * constants sh every view shares (intrinsics, distortion: prepared once
 * per evaluation).
 */
static void prepare(const problem *pr, int v, const cci_model_view *sh,
                    const double *p, cci_model_view *mv)
{
	*mv = *sh;
	cci_model_set_pose(mv, p + pr->ns + CC_NPOSE * v, &pr->R0[v][0][0]);
	memcpy(mv->c, pr->frame[v], sizeof mv->c);
	mv->s = pr->frame[v][3];
}

/*
 * One view's cost and, when JtJ is not NULL, its normal equations; sh
 * holds the prepared intrinsics and distortion every view shares.
 */
static int view_normal(const problem *pr, int v, const double *p,
                       const cci_model_view *sh, double *cost, double *JtJ,
                       double *Jtr)
{
	const cci_view *vw = &pr->views[v];
	int base = pr->ns + CC_NPOSE * v, nf = pr->ns + CC_NPOSE * pr->nviews;
	int col[NCOL], idx[NCOL], m;
	double cf[NCOL], A[LDA * NCOL], g[NCOL];
	/* a point's two Jacobian rows over the view's columns, zero past m:
	   column b of A is updated in whole groups of 4 rows, the rows past
	   b are never read (cci_scatter_sums takes the upper triangle), and
	   fixed-length groups are what the compiler vectorises */
	double f0[LDA] = { 0 }, f1[LDA] = { 0 };
	cci_model_view mv;

	prepare(pr, v, sh, p, &mv);
	m = view_columns(pr, base, col, idx, cf);
	if (JtJ != NULL) {
		memset(A, 0, (size_t)LDA * (size_t)m * sizeof *A);
		memset(g, 0, sizeof g);
	}
	if (!pr->warp && pr->loss == CC_LOSS_NONE && cci_normal_fast(&mv)) {
		if (cci_normal_view(&mv, vw->pts, vw->mask, vw->n, m, col, LDA,
		                    JtJ ? A : NULL, g, cost) != 0)
			return -1;
		if (JtJ != NULL)
			cci_scatter_sums(m, idx, cf, A, LDA, g, nf, JtJ, Jtr);
		return 0;
	}
	for (size_t k = 0; k < vw->n; k++) {
		double r[2], J[2][CC_NVIEW], Jw[2][2], w;
		if (vw->mask && !vw->mask[k])
			continue;
		if (residual(pr, p, &mv, &vw->pts[k], r, JtJ ? J : NULL, Jw))
			return -1;
		*cost += loss(pr, r[0] * r[0] + r[1] * r[1], &w);
		if (JtJ == NULL)
			continue;
		for (int a = 0; a < m; a++) {
			int c = col[a];
			f0[a] = c < CC_NVIEW ? J[0][c] : Jw[0][c - CC_NVIEW];
			f1[a] = c < CC_NVIEW ? J[1][c] : Jw[1][c - CC_NVIEW];
		}
		for (int b = 0; b < m; b++) {
			double u = w * f0[b], t = w * f1[b], *Ab = A + LDA * b;
			g[b] += u * r[0] + t * r[1];
			for (int a0 = 0; a0 <= b; a0 += 4)
				for (int a = a0; a < a0 + 4; a++)
					Ab[a] += f0[a] * u + f1[a] * t;
		}
	}
	if (JtJ != NULL)
		cci_scatter_sums(m, idx, cf, A, LDA, g, nf, JtJ, Jtr);
	return 0;
}

/* The LM's normal-equation callback (see cc_lm_normal_fn). */
static int normal_eq(const double *p, double *sse, double *JtJ, double *Jtr,
                     void *ctx)
{
	const problem *pr = ctx;
	int nf = pr->ns + CC_NPOSE * pr->nviews;
	double full[NS], cost = 0;
	cci_model_view sh;

	shared_full(pr, p, full);
	cci_model_prepare_shared(pr->dm, pr->dflags, full, full + CC_NI, &sh);
	for (int v = 0; v < pr->nviews; v++)
		if (view_normal(pr, v, p, &sh, &cost, JtJ, Jtr) != 0)
			return -1;
	if (JtJ != NULL) /* the lower triangle of the blocks written */
		for (int a = 0; a < nf; a++) {
			int end = a < pr->ns ? nf
			        : pr->ns + (a - pr->ns) / CC_NPOSE * CC_NPOSE + CC_NPOSE;
			for (int b = a + 1; b < end; b++)
				JtJ[b + (size_t)nf * a] = JtJ[a + (size_t)nf * b];
		}
	*sse = cost;
	return isfinite(cost) ? 0 : -1;
}

int cci_shared_setup(const cc_intrinsics *in, const double *dist0,
                     const cc_calib_opts *o, int map[CC_P_COUNT],
                     double coef[CC_P_COUNT], double b[CC_P_COUNT],
                     double *p)
{
	unsigned dfree = cci_dist_free_slots(o); /* the model's table */
	int nf = 0;

	memset(b, 0, CC_P_COUNT * sizeof *b);
	if (dist0 != NULL)
		memcpy(b + CC_P_D0, dist0, CC_ND * sizeof *b);
	b[CC_P_ALPHA] = in->alpha, b[CC_P_BETA] = in->beta;
	b[CC_P_THETA] = cci_rad(in->theta_deg);
	b[CC_P_X0] = in->x0, b[CC_P_Y0] = in->y0;
	if (o->fix & CC_FIX_SKEW)
		b[CC_P_THETA] = CC_PI / 2;
	if (o->fix & CC_FIX_RATIO) {
		double f = (fabs(b[CC_P_ALPHA]) + fabs(b[CC_P_BETA])) / 2;
		b[CC_P_ALPHA] = f;
		b[CC_P_BETA] = b[CC_P_BETA] < 0 ? -f : f;
	}
	for (int i = 0; i < NS; i++) {
		int fixed = (i == CC_P_THETA && (o->fix & CC_FIX_SKEW)) ||
		            ((i == CC_P_X0 || i == CC_P_Y0) &&
		             (o->fix & CC_FIX_CENTER)) ||
		            (i >= CC_P_D0 && !(dfree >> (i - CC_P_D0) & 1));
		coef[i] = 1;
		map[i] = -1;
		if (fixed)
			continue;
		if (i == CC_P_BETA && (o->fix & CC_FIX_RATIO)) {
			/* beta = +-alpha: the same free parameter */
			map[CC_P_BETA] = map[CC_P_ALPHA];
			coef[CC_P_BETA] = b[CC_P_BETA] < 0 ? -1 : 1;
			continue;
		}
		p[nf] = b[i];
		map[i] = nf++;
	}
	return nf;
}

/* The shared parameters: which are free, their start in p. */
static void setup_shared(problem *pr, const cc_intrinsics *in,
                         const double *dist0, const cc_calib_opts *o,
                         double *p)
{
	int nf = cci_shared_setup(in, dist0, o, pr->map, pr->coef, pr->base, p);

	if (pr->warp) { /* a flat board to start */
		pr->iw = nf;
		p[nf++] = 0;
		p[nf++] = 0;
	}
	pr->ns = nf;
}

/* fy = beta / sin(theta): first-order sigma from beta's and theta's. */
static double fy_sigma(const problem *pr, const double full[NS],
                       const double *cov, int nf)
{
	int jb = pr->map[CC_P_BETA], jt = pr->map[CC_P_THETA];
	double s, c, gb, gt, v;

	if (jb < 0)
		return -1;
	cci_sincos(full[CC_P_THETA], &s, &c);
	gb = pr->coef[CC_P_BETA] / s;
	gt = -full[CC_P_BETA] * c / (s * s);
	v = gb * gb * cov[jb + (size_t)nf * jb];
	if (jt >= 0)
		v += 2 * gb * gt * cov[jb + (size_t)nf * jt] +
		     gt * gt * cov[jt + (size_t)nf * jt];
	return sqrt(v);
}

/* Write the solution back into the views' cameras. */
static void collect(const problem *pr, const double *p, const cc_calib_opts *o)
{
	double full[NS];

	shared_full(pr, p, full);
	for (int v = 0; v < pr->nviews; v++) {
		cc_camera *cam = pr->views[v].cam;
		const double *pose = p + pr->ns + CC_NPOSE * v;
		double Rw[3][3];
		cam->in.alpha = full[CC_P_ALPHA], cam->in.beta = full[CC_P_BETA];
		cam->in.theta_deg = cci_deg(full[CC_P_THETA]);
		cam->in.x0 = full[CC_P_X0], cam->in.y0 = full[CC_P_Y0];
		memcpy(cam->dist.k, full + CC_P_D0, sizeof cam->dist.k);
		cam->dist.model = o->dist;
		cam->dist.nrad = o->dist == CC_DIST_NONE ? 0 : o->nrad;
		cam->dist.tangential = (o->dist == CC_DIST_BROWN ||
		                        o->dist == CC_DIST_RATIONAL) &&
		                       o->tangential;
		cam->dist.flags = pr->dflags;
		cc_rodrigues(pose, Rw);
		for (int i = 0; i < 3; i++) {
			for (int j = 0; j < 3; j++)
				cam->R[i][j] = Rw[i][0] * pr->R0[v][0][j] +
				               Rw[i][1] * pr->R0[v][1][j] +
				               Rw[i][2] * pr->R0[v][2][j];
		}
		/* back from the view's frame: t = t' / s - R c */
		for (int i = 0; i < 3; i++)
			cam->t[i] = pose[3 + i] / pr->frame[v][3] -
			            cci_dot3(cam->R[i], pr->frame[v]);
	}
}

/*
 * The scale of the covariance (design §4.8): s2 = sum psi^2 /
 * (2 sum psi' - p), psi = w |r| the influence of a point's error and psi'
 * its slope (Huber 1 inside the scale, 0 beyond; Cauchy w^2 (1 - q/c^2)),
 * the M-estimator's sandwich to first order.  Without a loss it is
 * SSE / (2n - p).  The former sum w r^2 / (2 sum w - p) let an outlier's
 * w r^2 = c |r| grow with it: under Huber with 20 % outliers the sigma
 * came out 4 times the spread (Cauchy 1.3); now 0.9-1.0 (Cauchy 1.1-1.2).
 */
static size_t count_used(const cci_view *views, int nviews)
{
	size_t m = 0;

	for (int v = 0; v < nviews; v++)
		for (size_t k = 0; k < views[v].n; k++)
			m += !views[v].mask || views[v].mask[k];
	return m;
}

static void residual_scale(const problem *pr, const double *p, double sse,
                           size_t *used, double *s2w, int nfree)
{
	double wss = 0, dsum = 0, full[NS];
	cci_model_view sh;

	if (pr->loss == CC_LOSS_NONE) {
		/* SSE / (2n - p), the SSE the solver found at p: every point
		   had a residual there */
		*used = count_used(pr->views, pr->nviews);
		dsum = (double)*used;
		*s2w = 2 * dsum > nfree ? sse / (2 * dsum - nfree) : 0;
		return;
	}
	*used = 0;
	shared_full(pr, p, full);
	cci_model_prepare_shared(pr->dm, pr->dflags, full, full + CC_NI, &sh);
	for (int v = 0; v < pr->nviews; v++) {
		const cci_view *vw = &pr->views[v];
		cci_model_view mv;
		prepare(pr, v, &sh, p, &mv);
		for (size_t k = 0; k < vw->n; k++) {
			double r[2], w, q;
			if (vw->mask && !vw->mask[k])
				continue;
			if (residual(pr, p, &mv, &vw->pts[k], r, NULL, NULL) != 0)
				continue;
			q = r[0] * r[0] + r[1] * r[1];
			loss(pr, q, &w);
			wss += w * w * q;
			/* psi' of the point error: Huber 1 inside, 0 beyond;
			   Cauchy w^2 (1 - q / c^2) */
			dsum += pr->loss == CC_LOSS_HUBER ? (q <= pr->c2 ? 1 : 0)
			      : w * w * (1 - q / pr->c2);
			(*used)++;
		}
	}
	*s2w = dsum > 0 && 2 * dsum > nfree ? wss / (2 * dsum - nfree) : 0;
}

static void uncertainty(const problem *pr, const double *p, double *cov,
                        cci_refine_result *res)
{
	double full[NS], s2w, s2lm, scale;
	int nf = res->nfree;

	shared_full(pr, p, full);
	residual_scale(pr, p, res->lm.sse, &res->used, &s2w, nf);
	res->sigma_hat = sqrt(s2w);
	for (int i = 0; i < CC_P_COUNT; i++)
		res->sigma[i] = -1;
	res->sigma_fy = -1;
	res->warp_sigma[0] = res->warp_sigma[1] = -1;
	if (pr->warp)
		memcpy(res->warp, p + pr->iw, sizeof res->warp);
	if (!res->lm.cov_ok)
		return;
	/* the solver scaled by sum rho / (m - n); rescale to sigma_hat^2 */
	s2lm = res->lm.sse / (double)(2 * res->used - (size_t)nf);
	scale = s2lm > 0 ? s2w / s2lm : 0;
	for (size_t i = 0; i < (size_t)nf * (size_t)nf; i++)
		cov[i] *= scale;
	for (int i = 0; i < CC_P_COUNT; i++) {
		int j = pr->map[i];
		if (j >= 0)
			res->sigma[i] = fabs(pr->coef[i]) *
			                sqrt(cov[j + (size_t)nf * j]);
	}
	res->sigma_fy = fy_sigma(pr, full, cov, nf);
	for (int i = 0; pr->warp && i < 2; i++)
		res->warp_sigma[i] = sqrt(cov[pr->iw + i + (size_t)nf *
		                              (pr->iw + i)]);
}

/*
 * The rows of the kept covariance as a linear map L of the solver's
 * parameters (design §4.13), stored transposed in B (nf x nr): the free
 * shared parameters through the map, then the pose rows r, dt.  View v's
 * R = exp([w]x) R0 and t = t'/s - R c move by r_v = Jl dw and
 * dt_v = dt'/s + (R c) x r_v; the kept rows are their mean over the
 * views as seen from view 1's pose, r = mean r_v and
 * dt = mean(dt_v + t_v x r_v) - t_1 x r (for one view, its own).
 */
static int cov_map(const problem *pr, const double *p, int nf,
                   cc_covariance *cv, double *B)
{
	int nr = 0, nsh, N = pr->nviews;
	const double *t1 = pr->views[0].cam->t;

	for (int i = 0; i < NS; i++)
		if (pr->map[i] >= 0) {
			B[pr->map[i] + (size_t)nf * nr] = pr->coef[i];
			cv->idx[nr++] = i;
		}
	nsh = nr;
	for (int i = 0; i < CC_NPOSE; i++)
		cv->idx[nr++] = CC_P_RX + i;
	for (int v = 0; v < N; v++) {
		const cc_camera *cam = pr->views[v].cam;
		int o = pr->ns + CC_NPOSE * v;
		double Jl[3][3], a[3], s = pr->frame[v][3];
		cci_left_jacobian(p + o, Jl);
		for (int i = 0; i < 3; i++)
			a[i] = cci_dot3(cam->R[i], pr->frame[v]) + cam->t[i] - t1[i];
		for (int j = 0; j < 3; j++) {
			double c[3] = { Jl[0][j], Jl[1][j], Jl[2][j] };
			double x[3] = { a[1] * c[2] - a[2] * c[1],
			                a[2] * c[0] - a[0] * c[2],
			                a[0] * c[1] - a[1] * c[0] }; /* a x c */
			for (int i = 0; i < 3; i++) {
				B[o + j + (size_t)nf * (nsh + i)] = c[i] / N;
				B[o + j + (size_t)nf * (nsh + 3 + i)] = x[i] / N;
			}
			B[o + 3 + j + (size_t)nf * (nsh + 3 + j)] = 1 / (s * N);
		}
	}
	return nr;
}

/*
 * The covariance the camera keeps: sigma_hat^2 L (J^T W J)^-1 L^T, with
 * J^T W J formed again at the solution and solved by blocks (§4.5), so
 * that the poses of a joint calibration are not left out.
 */
static void stored_cov(const problem *pr, const double *p, double *H,
                       cci_refine_result *res)
{
	int nf = res->nfree, nr;
	size_t nb = (size_t)nf * CC_P_ALL, nn = (size_t)nf * (size_t)nf;
	cc_covariance *cv = &res->cov;
	double *B = calloc(2 * nb + (H == NULL ? nn + (size_t)nf : 0),
	                   sizeof *B), *X = B + nb, sse;
	double s2 = res->sigma_hat * res->sigma_hat;

	cv->n = 0;
	if (B == NULL || !res->lm.cov_ok) {
		free(B);
		return;
	}
	if (H == NULL) { /* not kept (solve()): made again */
		H = X + nb;
		if (normal_eq(p, &sse, H, H + nn, (void *)pr) != 0) {
			free(B);
			return;
		}
	}
	nr = cov_map(pr, p, nf, cv, B);
	memcpy(X, B, (size_t)nf * (size_t)nr * sizeof *X);
	if (cci_cov_arrow_solve(H, nf, pr->ns, X, nr) != 0) {
		free(B);
		return;
	}
	for (int a = 0; a < nr; a++)
		for (int b = 0; b <= a; b++) {
			double s = 0, t = 0;
			for (int j = 0; j < nf; j++) {
				s += B[j + (size_t)nf * a] * X[j + (size_t)nf * b];
				t += B[j + (size_t)nf * b] * X[j + (size_t)nf * a];
			}
			cv->C[a * nr + b] = cv->C[b * nr + a] = s2 * (s + t) / 2;
		}
	cv->n = nr;
	/* the file's reader refuses what is not a covariance (§4.13):
	   rounding in a nearly singular problem must not make one */
	{
		int bi, bj, v;
		double eig;
		v = cci_cov_validate(cv->C, nr, &bi, &bj, &eig);
		if ((v == 3 || v == 4) &&
		    (cci_cov_make_psd(cv->C, nr) != 0 ||
		     cci_cov_validate(cv->C, nr, &bi, &bj, &eig) != 0))
			cv->n = 0;
	}
	free(B);
}

/*
 * A view's world frame for the refinement (design §4.10): the centroid c
 * of its points and a power of two s near 1 / their mean distance from
 * it.  The pose then acts on points of extent ~1 about the origin, so
 * that neither an offset (UTM eastings) nor the units change the
 * problem the solver sees: rotations about a far origin would couple
 * with the translation, and s being a power of two scales exactly.
 */
static void view_frame(const cci_view *vw, double f[4])
{
	double sum[3] = { 0 }, dist = 0;
	size_t m = 0;
	int e;

	for (size_t k = 0; k < vw->n; k++)
		if (!vw->mask || vw->mask[k]) {
			sum[0] += vw->pts[k].X, sum[1] += vw->pts[k].Y;
			sum[2] += vw->pts[k].Z, m++;
		}
	for (int i = 0; i < 3; i++)
		f[i] = m > 0 ? sum[i] / (double)m : 0;
	for (size_t k = 0; k < vw->n; k++)
		if (!vw->mask || vw->mask[k]) {
			double d[3] = { vw->pts[k].X - f[0], vw->pts[k].Y - f[1],
			                vw->pts[k].Z - f[2] };
			dist += sqrt(cci_dot3(d, d));
		}
	/* squares that overflowed or underflowed (units of 1e200, 1e-200):
	   hypot does neither */
	if (!isfinite(dist) || !(dist >= 1e-140 * (double)m))
		for (size_t k = dist = 0; k < vw->n; k++)
			if (!vw->mask || vw->mask[k])
				dist += hypot(hypot(vw->pts[k].X - f[0],
				                    vw->pts[k].Y - f[1]),
				              vw->pts[k].Z - f[2]);
	f[3] = 1;
	if (m > 0 && dist > 0 && isfinite(dist)) {
		frexp(dist / (double)m, &e);
		f[3] = ldexp(1, -e);
	}
}


/* A parameter's name as the camera file's uncertainty writes it. */
static const char *param_name(cc_dist_model dm, int k)
{
	static const char *const in[5] = { "fx", "fy", "skew", "cx", "cy" };
	const char *d = k >= CC_P_D0 ? cc_dist_coef_name(dm, k - CC_P_D0) : NULL;

	return k < 5 ? in[k] : d != NULL ? d : "a distortion term";
}

/*
 * Does the linearised covariance describe the cost at the 1 sigma scale
 * (design §4.7)?  At a minimum the quadratic model is
 * S(p + d) = S + d' A d (A = J^T J), and the step that moves free shared
 * parameter i by d_i while the others follow at least cost is
 * d = d_i C e_i / C_ii (C = A^-1), for a rise of d_i^2 / C_ii: exactly
 * s2 at d_i = sigma_i = sqrt(s2 C_ii), s2 = S / (m - n) the solver's
 * scale.  The cost is measured there on both sides; a ratio far from 1
 * means the cost is not quadratic over the parameter's 1 sigma interval,
 * and the sigma printed is not its uncertainty: a flat curved valley
 * (the rational terms), few points, nearly parallel boards.
 */
/*
 * The profile cost at free shared parameter i = q[i]: the least cost
 * with it held there and every other parameter free, from q; -1 when the
 * solver fails.  The point reached goes to q.
 */
static double profile(const problem *pr, double *q, int i, size_t m,
                      const cc_lm_params *lp)
{
	problem p2 = *pr;
	int nf = pr->ns + CC_NPOSE * pr->nviews;
	double *x = malloc((size_t)nf * sizeof *x), sse = -1;
	cc_lm_problem pb = { nf - 1, 0, NULL, normal_eq, &p2, 0, 0 };
	cc_lm_info info;

	if (x == NULL)
		return -1;
	for (int k = 0; k < NS; k++) {
		if (pr->map[k] == i) {
			p2.map[k] = -1;
			p2.base[k] = pr->coef[k] * q[i];
		} else if (pr->map[k] > i) {
			p2.map[k] = pr->map[k] - 1;
		}
	}
	p2.ns = pr->ns - 1;
	for (int j = 0, k = 0; j < nf; j++)
		if (j != i)
			x[k++] = q[j];
	pb.m = m > (size_t)1 << 30 ? 1 << 30 : (int)m;
	if (pr->nviews >= 2 && p2.ns > 0)
		pb.arrow_shared = p2.ns, pb.arrow_block = CC_NPOSE;
	if (cc_lm_solve(&pb, x, lp, NULL, NULL, &info) == CC_OK &&
	    info.reason != CC_LM_BAD_START && info.reason != CC_LM_NUMERIC) {
		sse = info.sse;
		for (int j = 0, k = 0; j < nf; j++)
			if (j != i)
				q[j] = x[k++];
	}
	free(x);
	return sse;
}

/* The cost at q (HUGE_VAL when a point leaves the model's domain). */
static double cost_at(const problem *pr, const double *q)
{
	double c = 0, full[NS];
	cci_model_view sh;

	shared_full(pr, q, full);
	cci_model_prepare_shared(pr->dm, pr->dflags, full, full + CC_NI, &sh);
	for (int v = 0; v < pr->nviews; v++)
		if (view_normal(pr, v, q, &sh, &c, NULL, NULL) != 0)
			return HUGE_VAL;
	return isfinite(c) ? c : HUGE_VAL;
}

/*
 * The Jacobi-scaled normal matrix D A D (D = dsc) factored in place, and
 * the reciprocal of its 1-norm condition number, estimated as LAPACK's
 * dpocon does.  One view: the dense Cholesky.  Several: by blocks
 * (cci_cov_arrow_factor), touching only the arrow's nonzero blocks, and
 * the estimate's solves by blocks too.
 */
/* Column j's nonzero rows in the arrow: [0, *end), then [*lo2, *hi2). */
static void arrow_rows(const problem *pr, int nf, int j, int *end, int *lo2,
                       int *hi2)
{
	*end = j < pr->ns ? nf : pr->ns;
	*lo2 = *hi2 = *end;
	if (j >= pr->ns) {
		*lo2 = pr->ns + (j - pr->ns) / CC_NPOSE * CC_NPOSE;
		*hi2 = *lo2 + CC_NPOSE;
	}
}

static int scaled_solve(const problem *pr, const double *A, int nf,
                        double *x)
{
	if (pr->nviews < 2)
		return LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'U', nf, 1, A, nf, x,
		                           nf) != 0;
	return cci_cov_arrow_apply(A, nf, pr->ns, x, 1);
}

static int scaled_factor(const problem *pr, double *A, int nf,
                         const double *dsc, double *rc)
{
	double anorm = 0;

	if (pr->nviews < 2) {
		for (int j = 0; j < nf; j++)
			for (int i = 0; i <= j; i++)
				A[i + (size_t)nf * j] *= dsc[i] * dsc[j];
		for (int j = 0; j < nf; j++) {
			double col = 0;
			for (int i = 0; i < nf; i++)
				col += fabs(i <= j ? A[i + (size_t)nf * j]
				                   : A[j + (size_t)nf * i]);
			anorm = fmax(anorm, col);
		}
		return LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'U', nf, A, nf) != 0 ||
		       LAPACKE_dpocon(LAPACK_COL_MAJOR, 'U', nf, A, nf, anorm,
		                      rc) != 0;
	}
	for (int j = 0; j < nf; j++) {
		int end, lo2, hi2;
		double col = 0;
		arrow_rows(pr, nf, j, &end, &lo2, &hi2);
		for (int i = end > 0 ? 0 : lo2; i < hi2; i = i + 1 == end ? lo2 : i + 1) {
			A[i + (size_t)nf * j] *= dsc[i] * dsc[j];
			col += fabs(A[i + (size_t)nf * j]);
		}
		anorm = fmax(anorm, col);
	}
	if (cci_cov_arrow_factor(A, nf, pr->ns) != 0)
		return -1;
	return cci_cov_arrow_rcond(A, nf, pr->ns, anorm, rc);
}

/*
 * Does the linearised covariance describe the cost at the 1 sigma scale
 * (design §4.7)?  At a minimum the quadratic model is
 * S(p + d) = S + d' A d (A = J^T J), and the step that moves free shared
 * parameter i by d_i while the others follow at least cost is
 * d = d_i C e_i / C_ii (C = A^-1), for a rise of d_i^2 / C_ii: exactly
 * s2 at d_i = sigma_i = sqrt(s2 C_ii), s2 = S / (m - n) the solver's
 * scale.  The cost is measured there on both sides.  Where the straight
 * line leaves a curved valley (a rise beyond CCI_LIN_RATIO s2) the other
 * parameters are re-minimised with parameter i held (its profile).  The
 * mean of the two sides' rises over s2 is the figure: 1 for a quadratic
 * cost (a cubic term moves the sides oppositely), and far from 1 where
 * sigma is not the parameter's uncertainty.  A profile that ends below S
 * has found a lower minimum: it goes to lower (when not NULL), and the
 * caller refines from there.
 */
static void linearity(const problem *pr, const double *p, const double *H,
                      double sse, size_t m, const cc_lm_params *lp,
                      cci_refine_result *res, double *lower, int *found)
{
	int nf = pr->ns + CC_NPOSE * pr->nviews;
	size_t nn = (size_t)nf * (size_t)nf;
	double *A, *x, *q, *dsc, s2, worst = HUGE_VAL, best = sse, rc = 0;

	res->lin_ratio = 1;
	res->lin_param = -1;
	res->lin_cond = 0;
	*found = 0;
	if (H == NULL || pr->ns == 0 || m <= (size_t)nf || nf > LIN_MAX_NF)
		return;
	s2 = sse / (double)(m - (size_t)nf);
	A = malloc((nn + 3 * (size_t)nf) * sizeof *A);
	if (A == NULL || !(s2 > 0))
		goto out;
	x = A + nn, q = x + nf, dsc = q + nf;
	memcpy(A, H, nn * sizeof *A);
	for (int j = 0; j < nf; j++) {
		double d = A[j + (size_t)nf * j];
		if (!(d > 0))
			goto out;
		dsc[j] = 1 / sqrt(d);
	}
	if (scaled_factor(pr, A, nf, dsc, &rc) != 0)
		goto out;
	res->lin_cond = rc > 0 ? 1 / rc : HUGE_VAL;
	for (int i = 0; i < pr->ns; i++) {
		double cii, di, mean = 0;
		memset(x, 0, (size_t)nf * sizeof *x);
		x[i] = dsc[i];
		if (scaled_solve(pr, A, nf, x) != 0)
			goto out;
		for (int j = 0; j < nf; j++)
			x[j] *= dsc[j]; /* x = C e_i */
		cii = x[i];
		if (!(cii > 0))
			goto out;
		di = CCI_LIN_PROBE * sqrt(s2 * cii);
		for (int sg = -1; sg <= 1; sg += 2) {
			double c, ratio;
			for (int j = 0; j < nf; j++)
				q[j] = p[j] + sg * di * x[j] / cii;
			c = cost_at(pr, q);
			ratio = (c - sse) / (s2 * CCI_LIN_PROBE * CCI_LIN_PROBE);
			if (!(ratio <= CCI_LIN_RATIO)) {
				/* the line leaves a curved valley: follow it */
				double pc = profile(pr, q, i, m, lp);
				if (pc >= 0)
					ratio = (pc - sse) /
					        (s2 * CCI_LIN_PROBE * CCI_LIN_PROBE);
				if (pc >= 0 && pc < best - 1e-9 * sse && lower) {
					best = pc;
					memcpy(lower, q, (size_t)nf * sizeof *q);
					*found = 1;
				}
			}
			mean += ratio / 2;
		}
		if (mean < worst) {
			worst = mean;
			res->lin_ratio = mean;
			for (int k = 0; k < NS; k++)
				if (pr->map[k] == i)
					res->lin_param = k;
		}
	}
	free(A);
	return;
out:
	res->lin_ratio = 1;
	res->lin_param = -1;
	free(A);
}

enum { RESTARTS = 4 };

static cc_status solve(problem *pr, double *p, const cc_calib_opts *o,
                       cci_refine_result *res, cc_error *err)
{
	int nf = pr->ns + CC_NPOSE * pr->nviews;
	size_t m = 2 * count_used(pr->views, pr->nviews);
	double *cov = malloc((size_t)nf * (size_t)nf * sizeof *cov), *lower;
	double *cv[2], *H = NULL, sse;
	cc_lm_problem pb = { nf, 0, NULL, normal_eq, pr, 0, 0 };
	cc_status s;
	int cur = 0;

	res->nfree = nf;
	if (cov == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	if (m <= (size_t)nf) {
		free(cov);
		return cci_fail(err, CC_ERR_TOOFEW, NULL, 0,
		               "%zu points cannot determine %d parameters", m / 2,
		               nf);
	}
	pb.m = m > (size_t)1 << 30 ? 1 << 30 : (int)m;
	if (pr->nviews >= 2) { /* a pose per view: eliminate them */
		pb.arrow_shared = pr->ns;
		pb.arrow_block = CC_NPOSE;
	}
	lower = malloc(((size_t)nf * (size_t)nf + (size_t)nf) * sizeof *lower);
	/* J^T J at the solution, as the solver made it: for the linearity
	   probe and the stored covariance.  Kept only where the probe runs:
	   beside the solver's own matrices it would raise the peak of a
	   thousand views by a third; there the covariance remakes it */
	if (lower != NULL && nf <= LIN_MAX_NF)
		H = malloc((size_t)nf * (size_t)nf * sizeof *H);
	if (lower == NULL || (H == NULL && nf <= LIN_MAX_NF)) {
		free(lower);
		free(cov);
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	}
	cv[0] = cov, cv[1] = lower + nf;
	/*
	 * A profile that finds a lower cost than the solver's minimum shows
	 * the solver stopped in a local one (a flat, curved valley): refine
	 * again from the lower point, a few times at most, keeping it only
	 * when it converges lower still.
	 */
	s = cci_lm_solve(&pb, p, &o->lm, NULL, cv[0], H, &res->lm);
	res->lin_ratio = 1; /* not measured (quick) until linearity() runs */
	res->lin_param = -1;
	for (int again = 0; s == CC_OK && res->lm.converged && !o->quick;
	     again++) {
		cc_lm_info li;
		int found = 0;
		linearity(pr, p, H, res->lm.sse, m, &o->lm, res,
		          again < RESTARTS ? lower : NULL, &found);
		if (!found)
			break;
		if (cci_lm_solve(&pb, lower, &o->lm, NULL, cv[1 - cur], H, &li) !=
		    CC_OK || !li.converged || !(li.sse < res->lm.sse)) {
			/* H is the refused point's: remake p's */
			if (H != NULL) {
				memset(H, 0, (size_t)nf * (size_t)nf * sizeof *H);
				if (normal_eq(p, &sse, H, lower, pr) != 0)
					res->lm.cov_ok = 0;
			}
			break;
		}
		memcpy(p, lower, (size_t)nf * sizeof *p);
		li.iterations += res->lm.iterations;
		li.jacobians += res->lm.jacobians;
		li.sse0 = res->lm.sse0;
		res->lm = li;
		res->restarts++;
		cur = 1 - cur;
	}
	if (s == CC_OK) {
		collect(pr, p, o);
		uncertainty(pr, p, cv[cur], res);
		if (!o->quick)
			stored_cov(pr, p, H, res);
	}
	free(H);
	free(lower);
	free(cov);
	return s;
}

void cci_refine_copy(const cci_refine_result *rr, cc_calib *out)
{
	out->nonlinear = 1;
	out->lm = rr->lm;
	memcpy(out->sigma, rr->sigma, sizeof out->sigma);
	out->sigma_fy = rr->sigma_fy;
	out->sigma_hat = rr->sigma_hat;
	out->cov = rr->cov;
	out->nfree = rr->nfree;
}

/* One refinement from the views' cameras, distortion from dist0 (NULL:
   zero). */
static cc_status refine_from(cci_view *views, int nviews,
                             const cc_calib_opts *o, const double *dist0,
                             cci_refine_result *res, cc_error *err)
{
	problem pr;
	double *p;
	cc_status s;

	memset(res, 0, sizeof *res);
	memset(&pr, 0, sizeof pr);
	pr.nviews = nviews;
	pr.views = views;
	pr.dm = o->dist;
	pr.dflags = o->dist == CC_DIST_BROWN || o->dist == CC_DIST_RATIONAL
	                    ? o->dist_flags : 0;
	pr.loss = o->loss;
	if (o->loss != CC_LOSS_NONE && !(o->loss_scale > 0))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "a robust loss needs a positive scale");
	pr.c2 = o->loss_scale * o->loss_scale;
	pr.warp = o->warp_extent[0] > 0 && o->warp_extent[1] > 0;
	memcpy(pr.extent, o->warp_extent, sizeof pr.extent);
	p = malloc((NS + 2 + (size_t)CC_NPOSE * nviews) * sizeof *p);
	pr.R0 = malloc((size_t)nviews * sizeof *pr.R0);
	pr.frame = malloc((size_t)nviews * sizeof *pr.frame);
	if (p == NULL || pr.R0 == NULL || pr.frame == NULL) {
		free(p);
		free(pr.R0);
		free(pr.frame);
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	}
	setup_shared(&pr, &views[0].cam->in, dist0, o, p);
	for (int v = 0; v < nviews; v++) {
		double *pose = p + pr.ns + CC_NPOSE * v, *f = pr.frame[v];
		const cc_camera *cam = views[v].cam;
		memcpy(pr.R0[v], cam->R, sizeof pr.R0[v]);
		view_frame(&views[v], f);
		pose[0] = pose[1] = pose[2] = 0;
		/* t' = s (R c + t): the same camera point, times s */
		for (int i = 0; i < 3; i++)
			pose[3 + i] = f[3] * (cci_dot3(cam->R[i], f) + cam->t[i]);
	}
	s = solve(&pr, p, o, res, err);
	free(p);
	free(pr.R0);
	free(pr.frame);
	return s;
}

/*
 * The slots a first pass leaves at 0: the rational denominator, the thin
 * prism and the tilt, when brown's terms are free with them (design
 * §4.11).  0: one pass.
 */
static unsigned staged_slots(const cc_calib_opts *o)
{
	unsigned extra = (7u << CCI_K4) | CCI_PRISM_SLOTS | CCI_TILT_SLOTS;
	unsigned f = cci_dist_free_slots(o);

	if (o->dist != CC_DIST_RATIONAL && o->dist != CC_DIST_BROWN)
		return 0;
	return (f & extra) && (f & ~extra) ? f & extra : 0;
}

/* The brown part first, then everything from there. */
static cc_status refine_staged(cci_view *views, int nviews,
                               const cc_calib_opts *o, unsigned later,
                               cci_refine_result *res, cc_error *err)
{
	cc_calib_opts o1 = *o;
	double dist0[CC_ND];
	cc_status s;

	o1.dist_fix |= later;
	o1.dist_flags = 0;
	s = refine_from(views, nviews, &o1, NULL, res, NULL);
	if (s == CC_ERR_NOMEM)
		return cci_fail(err, s, NULL, 0, "out of memory");
	memcpy(dist0, views[0].cam->dist.k, sizeof dist0);
	return refine_from(views, nviews, o, dist0, res, err);
}

/*
 * The rational model's and the extra terms' flat valleys (numerator
 * against denominator) hold more than one minimum: both the refinement
 * from zero and the staged one run, from the same start, and the lower
 * converged cost is kept.
 */
static cc_status refine_two_ways(cci_view *views, int nviews,
                                 const cc_calib_opts *o, unsigned later,
                                 cci_refine_result *res, cc_error *err)
{
	cc_camera *start = malloc(2 * (size_t)nviews * sizeof *start);
	cc_camera *direct = start + nviews;
	cci_refine_result rd;
	cc_status s, sd;

	if (start == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	for (int v = 0; v < nviews; v++)
		start[v] = *views[v].cam;
	sd = refine_from(views, nviews, o, NULL, &rd, NULL);
	for (int v = 0; v < nviews; v++) {
		direct[v] = *views[v].cam;
		*views[v].cam = start[v];
	}
	s = refine_staged(views, nviews, o, later, res, err);
	if (sd == CC_OK && rd.lm.converged &&
	    (s != CC_OK || !res->lm.converged || rd.lm.sse < res->lm.sse)) {
		for (int v = 0; v < nviews; v++)
			*views[v].cam = direct[v];
		*res = rd;
		s = CC_OK;
	}
	free(start);
	return s;
}

cc_status cci_refine(cci_view *views, int nviews, const cc_calib_opts *o,
                    cci_refine_result *res, cc_error *err)
{
	unsigned later = staged_slots(o);
	cc_status s = later ? refine_two_ways(views, nviews, o, later, res, err)
	                    : refine_from(views, nviews, o, NULL, res, err);

	if (s != CC_OK)
		return s;
	if (!res->lm.converged)
		return cci_fail(err, CC_ERR_NOCONV, NULL, 0,
		               "the refinement did not converge (%s after %d "
		               "iterations)", cc_lm_reason_str(res->lm.reason),
		               res->lm.iterations);
	if (!res->lm.cov_ok)
		cci_warn(err, "the parameters are not all determined by the data: "
		        "no uncertainty is reported");
	else if (2 * res->used < (size_t)res->nfree + CCI_MIN_DOF)
		cci_warn(err, "the 1-sigma uncertainties are not reliable: %zu "
		         "points leave %d degrees of freedom (2 x %zu - %d "
		         "parameters, fewer than %d): the noise estimate alone is "
		         "uncertain by %.0f%%, and so few points rarely keep the "
		         "fit linear over its sigma; use more points", res->used,
		         (int)(2 * res->used) - res->nfree, res->used, res->nfree,
		         CCI_MIN_DOF,
		         100 / sqrt(fmax(2.0 * (double)(2 * res->used) -
		                         2.0 * res->nfree, 1)));
	else if (res->lin_cond > CCI_COND_WARN)
		cci_warn(err, "the 1-sigma uncertainties may understate it: the "
		         "parameters are nearly dependent (the scaled normal "
		         "matrix has condition %.2g, above %g), so their sigma "
		         "hold only while the noise keeps the fit where the model "
		         "is linear, a region this flat valley makes small; fix "
		         "terms or use more varied data", res->lin_cond,
		         CCI_COND_WARN);
	else if (res->lin_param >= 0 && res->lin_ratio < CCI_LIN_LOW)
		cci_warn(err, "the 1-sigma uncertainties understate it: moving %s "
		         "by %g sigma (the rest refitted) raises the cost only "
		         "%.2g times what the linearisation predicts (below %g: "
		         "its 1-sigma interval is more than 1.4 times as wide): "
		         "the data leave the parameters poorly determined",
		         param_name(o->dist, res->lin_param), CCI_LIN_PROBE,
		         res->lin_ratio, CCI_LIN_LOW);
	return CC_OK;
}

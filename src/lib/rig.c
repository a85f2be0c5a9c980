/*
 * rig.c - several cameras that see one target at the same instants
 * (design §4.15): intrinsics and distortion per camera, the target's
 * pose in the reference camera's frame per instant, and per camera but
 * the reference its fixed transform from the reference frame.
 *
 * Camera c sees point P of instant i at X = R_c (R_i P + t_i) + t_c.  The
 * parameter vector is each camera's free shared parameters, each other
 * camera's transform (w_c, t_c with R_c = exp([w_c]x) R_c0), then six per
 * instant (w_i, t_i with R_i = exp([w_i]x) R_i0): the instants are the
 * blocks of the arrow that the LM eliminates (design §4.5).  A point's
 * Jacobian is the model's for the composite pose R = R_c R_i,
 * t = R_c t_i + t_c (an increment about R at the current point, J_w, and
 * a shift of t, J_t), chained:
 *   d/dw_i = J_w R_c Jl(w_i)              d/dt_i = J_t R_c
 *   d/dw_c = (J_w - J_t [R_c t_i]x) Jl(w_c)  d/dt_c = J_t
 */
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "model.h"
#include "refine.h"
#include "reproj.h"
#include "rotation.h"
#include "cov.h"
#include "rig.h"
#include "robust.h"

enum { NS = CC_P_COUNT, LDA = 32 };
/*
 * Degrees (median) by which the instants' relative rotations of a camera
 * may differ from the most central one before the pairing is doubted:
 * noise moves them by hundredths of a degree, a view of another instant
 * by the target's motion between instants.
 */
#define CCI_RIG_SPREAD 3.0
/* A camera's RMS in the rig above RATIO x its own + FLOOR px: refused. */
#define CCI_RIG_RMS_RATIO 2.0
#define CCI_RIG_RMS_FLOOR 0.1
/* Degrees by which one instant may differ so before it is named. */
#define CCI_RIG_OUTLIER 5.0

typedef struct {
	int map[NS];
	double coef[NS], base[NS];
	int off, ns;       /* its free shared parameters in p */
	int ext;           /* its transform's first index in p; -1: reference */
	double R0[3][3];   /* the transform's starting rotation */
	cc_dist_model dm;
	unsigned dflags;
} rig_cam;

typedef struct {
	const cc_rig_input *in;
	int ncams, ninst;
	rig_cam cam[CC_RIG_MAXCAMS];
	int *block;          /* instant -> its pose in p, -1 when unseen */
	double (*R0)[3][3];  /* the instants' starting rotations */
	double (*ctr)[3];    /* the point the instant's pose turns about: the
	                        centroid of its first view (design §4.15) */
	int ns, n;           /* shared (the arrow's) and all parameters */
} rig;

/* Camera c's full shared vector at p. */
static void cam_full(const rig_cam *c, const double *p, double full[NS])
{
	for (int i = 0; i < NS; i++)
		full[i] = c->map[i] >= 0 ? c->coef[i] * p[c->off + c->map[i]]
		                         : c->base[i];
}

/* R = exp([w]x) R0 and the left Jacobian at w. */
static void rotation_at(const double w[3], const double *R0,
                        double R[3][3], double Jl[3][3])
{
	double E[3][3];

	cc_rodrigues(w, E);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			R[i][j] = E[i][0] * R0[j] + E[i][1] * R0[3 + j] +
			          E[i][2] * R0[6 + j];
	if (Jl != NULL)
		cci_left_jacobian(w, Jl);
}

static void mat_mul(double A[3][3], double B[3][3],
                    double C[3][3])
{
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] +
			          A[i][2] * B[2][j];
}

/* Camera c's transform at p (the reference: I, 0). */
static void cam_pose(const rig *g, int c, const double *p, double R[3][3],
                     double t[3], double Jl[3][3])
{
	const rig_cam *k = &g->cam[c];

	if (k->ext < 0) {
		memset(R, 0, 9 * sizeof **R);
		R[0][0] = R[1][1] = R[2][2] = 1;
		memset(t, 0, 3 * sizeof *t);
		if (Jl != NULL)
			memcpy(Jl, R, 9 * sizeof **R);
		return;
	}
	rotation_at(p + k->ext, &k->R0[0][0], R, Jl);
	memcpy(t, p + k->ext + 3, 3 * sizeof *t);
}

/*
 * The local columns of view (c, i): camera c's free shared parameters
 * (col: the model's column), its transform's six, the instant's six;
 * their index in p and coefficient.  *nsh receives the shared count.
 */
static int view_columns(const rig *g, int c, int i, int col[LDA],
                        int idx[LDA], double cf[LDA], int *nsh)
{
	const rig_cam *k = &g->cam[c];
	int m = 0;

	for (int j = 0; j < NS; j++)
		if (k->map[j] >= 0) {
			col[m] = j, idx[m] = k->off + k->map[j];
			cf[m++] = k->coef[j];
		}
	*nsh = m;
	for (int j = 0; k->ext >= 0 && j < 6; j++)
		idx[m] = k->ext + j, cf[m++] = 1;
	for (int j = 0; j < 6; j++)
		idx[m] = g->block[i] + j, cf[m++] = 1;
	return m;
}

/* 2 x 3 = (2 x 3) (3 x 3) */
static void jmul(const double *J0, const double *J1, double M[3][3],
                 double out[2][3])
{
	for (int j = 0; j < 3; j++) {
		out[0][j] = J0[0] * M[0][j] + J0[1] * M[1][j] + J0[2] * M[2][j];
		out[1][j] = J1[0] * M[0][j] + J1[1] * M[1][j] + J1[2] * M[2][j];
	}
}

/* One view's cost and, with JtJ, its normal equations. */
static int view_normal(const rig *g, int c, int i, const double *p,
                       const cci_model_view *sh, double Rc[3][3],
                       const double tc[3], double Jlc[3][3],
                       double *cost, double *JtJ, double *Jtr)
{
	const cc_view_data *vd = &g->in[c].views[i];
	double Ri[3][3], Jli[3][3], R[3][3], ti[3], u[3], pose[6] = { 0 };
	double Mi[3][3], Bc[3][3], A[LDA * LDA], gv[LDA], cf[LDA];
	int col[LDA], idx[LDA], m = 0, nsh = 0;
	cci_model_view mv;

	rotation_at(p + g->block[i], &g->R0[i][0][0], Ri, Jli);
	memcpy(ti, p + g->block[i] + 3, sizeof ti);
	mat_mul(Rc, Ri, R);
	for (int a = 0; a < 3; a++) {
		u[a] = cci_dot3(Rc[a], ti);
		pose[3 + a] = u[a] + tc[a];
	}
	mv = *sh;
	cci_model_set_pose(&mv, pose, &R[0][0]);
	memcpy(mv.c, g->ctr[i], sizeof mv.c);
	mv.s = 1;
	if (JtJ != NULL) {
		double ux[3][3] = { { 0, -u[2], u[1] }, { u[2], 0, -u[0] },
		                    { -u[1], u[0], 0 } };
		mat_mul(Rc, Jli, Mi);
		mat_mul(ux, Jlc, Bc);
		m = view_columns(g, c, i, col, idx, cf, &nsh);
		memset(A, 0, sizeof A);
		memset(gv, 0, sizeof gv);
	}
	for (size_t k = 0; k < vd->n; k++) {
		double r[2], J[2][CC_NVIEW], f[2][LDA], Jw[2][3], Jt[2][3];
		double X[2][3], Y[2][3], Z[2][3];
		int q = nsh;
		if (cci_model_residual_v(&mv, &vd->pts[k], r,
		                         JtJ != NULL ? J : NULL) != 0)
			return -1;
		*cost += r[0] * r[0] + r[1] * r[1];
		if (JtJ == NULL)
			continue;
		for (int a = 0; a < 2; a++) {
			for (int b = 0; b < 3; b++) {
				Jw[a][b] = J[a][CC_J_POSE + b];
				Jt[a][b] = J[a][CC_J_POSE + 3 + b];
			}
			for (int b = 0; b < nsh; b++)
				f[a][b] = J[a][col[b]];
		}
		if (g->cam[c].ext >= 0) { /* the transform's columns */
			jmul(Jw[0], Jw[1], Jlc, X);
			jmul(Jt[0], Jt[1], Bc, Y);
			for (int a = 0; a < 2; a++)
				for (int b = 0; b < 3; b++) {
					f[a][q + b] = X[a][b] - Y[a][b];
					f[a][q + 3 + b] = Jt[a][b];
				}
			q += 6;
		}
		jmul(Jw[0], Jw[1], Mi, X); /* the instant's */
		jmul(Jt[0], Jt[1], Rc, Z);
		for (int a = 0; a < 2; a++)
			for (int b = 0; b < 3; b++) {
				f[a][q + b] = X[a][b];
				f[a][q + 3 + b] = Z[a][b];
			}
		for (int b = 0; b < m; b++) {
			gv[b] += f[0][b] * r[0] + f[1][b] * r[1];
			for (int a = 0; a <= b; a++)
				A[a + LDA * b] += f[0][a] * f[0][b] + f[1][a] * f[1][b];
		}
	}
	if (JtJ != NULL)
		cci_scatter_sums(m, idx, cf, A, LDA, gv, g->n, JtJ, Jtr);
	return 0;
}

static int normal_eq(const double *p, double *sse, double *JtJ, double *Jtr,
                     void *ctx)
{
	const rig *g = ctx;
	double cost = 0;

	for (int c = 0; c < g->ncams; c++) {
		double full[NS], Rc[3][3], tc[3], Jlc[3][3];
		cci_model_view sh;
		cam_full(&g->cam[c], p, full);
		cci_model_prepare_shared(g->cam[c].dm, g->cam[c].dflags, full,
		                         full + CC_NI, &sh);
		cam_pose(g, c, p, Rc, tc, Jlc);
		for (int i = 0; i < g->ninst; i++)
			if (g->in[c].views[i].n > 0 && g->block[i] >= 0 &&
			    view_normal(g, c, i, p, &sh, Rc, tc, Jlc, &cost, JtJ,
			                Jtr) != 0)
				return -1;
	}
	if (JtJ != NULL)
		for (int a = 0; a < g->n; a++)
			for (int b = a + 1; b < g->n; b++)
				JtJ[b + (size_t)g->n * a] = JtJ[a + (size_t)g->n * b];
	*sse = cost;
	return isfinite(cost) ? 0 : -1;
}

/* ---------------------------------------------------------------- */
/* The start                                                          */

/* The rotation among n whose summed angle to the others is least. */
static int medoid_rotation(double (*R)[3][3], int n)
{
	int best = 0;
	double bs = HUGE_VAL;

	for (int a = 0; a < n; a++) {
		double s = 0;
		for (int b = 0; b < n; b++) {
			double D[3][3], w[3];
			for (int i = 0; i < 3; i++)
				for (int j = 0; j < 3; j++)
					D[i][j] = R[a][0][i] * R[b][0][j] +
					          R[a][1][i] * R[b][1][j] +
					          R[a][2][i] * R[b][2][j];
			cc_rotation_log(&D[0][0], w);
			s += cci_norm3(w);
		}
		if (s < bs)
			bs = s, best = a;
	}
	return best;
}

static double median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, cci_cmp_double);
	return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

/*
 * Camera c's transform from the reference: the medoid of the instants'
 * relative rotations R_ci R_0i^T and the median of each coordinate of
 * their translations t_ci - R t_0i, over the instants both saw.
 */
static cc_status start_transform(const cc_camera *const *pose, int c,
                                 int ninst, double R[3][3], double t[3],
                                 double *spread, double *work,
                                 const cc_rig_input *in, cc_error *doubt,
                                 cc_error *err)
{
	double (*Rs)[3][3] = (double (*)[3][3])work;
	double *ts = work + 9 * (size_t)ninst;
	int m = 0, b;

	for (int i = 0; i < ninst; i++) {
		const cc_camera *a = pose[(size_t)c * ninst + i], *r = pose[i];
		if (a == NULL || r == NULL)
			continue;
		for (int x = 0; x < 3; x++)
			for (int y = 0; y < 3; y++)
				Rs[m][x][y] = a->R[x][0] * r->R[y][0] +
				              a->R[x][1] * r->R[y][1] +
				              a->R[x][2] * r->R[y][2];
		for (int x = 0; x < 3; x++)
			ts[3 * m + x] = a->t[x] - cci_dot3(Rs[m][x], r->t);
		m++;
	}
	if (m == 0)
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "camera %s saw the target at no instant the "
		                "reference camera %s saw it: its transform is not "
		                "determined", in[c].name, in[0].name);
	b = medoid_rotation(Rs, m);
	memcpy(R, Rs[b], 9 * sizeof **R);
	for (int x = 0; x < 3; x++) {
		double *v = work + 9 * (size_t)ninst + 3 * (size_t)ninst;
		for (int k = 0; k < m; k++)
			v[k] = ts[3 * k + x];
		t[x] = median(v, m);
	}
	/*
	 * How far the instants' rotations are from it, degrees: their median
	 * (a pairing out of step moves them all), and each instant beyond
	 * CCI_RIG_OUTLIER named (a view of another instant, a board whose
	 * corners one camera's detector listed from the other end).
	 */
	{
		double *v = work + 12 * (size_t)ninst, worst = 0;
		int k = 0, nout = 0, first = -1;
		for (int i = 0; i < ninst; i++) {
			double D[3][3], w[3];
			if (pose[(size_t)c * ninst + i] == NULL || pose[i] == NULL)
				continue;
			for (int x = 0; x < 3; x++)
				for (int y = 0; y < 3; y++)
					D[x][y] = cci_dot3(Rs[k][x], R[y]);
			cc_rotation_log(&D[0][0], w);
			v[k] = cci_deg(cci_norm3(w));
			if (v[k] > CCI_RIG_OUTLIER && nout++ == 0)
				first = i, worst = v[k];
			k++;
		}
		*spread = median(v, m);
		if (nout > 0 && *spread <= CCI_RIG_SPREAD)
			cci_warn(doubt, "camera %s: at instant %d%s its pose relative "
			         "to camera %s differs from the other instants' by "
			         "%.3g degrees: a view (%s's or %s's) of another "
			         "instant, or the board's corners listed from the "
			         "other end in one of them (a board turned by 180 "
			         "degrees looks the same)?", in[c].name, first + 1,
			         nout > 1 ? " and others" : "", in[0].name, worst,
			         in[c].name, in[0].name);
	}
	return CC_OK;
}

/* ---------------------------------------------------------------- */
/* Results                                                            */

static void add_fit(cc_reproj *f, const cc_camera *cam, const cc_corr *pts,
                    size_t n)
{
	cc_reproj v;

	cci_reprojection_masked(cam, pts, n, NULL, &v);
	f->sse += v.sse;
	f->n += v.n;
	f->failed += v.failed;
	if (v.max > f->max)
		f->max = v.max;
	f->rms = f->n > f->failed ? sqrt(f->sse / (double)(f->n - f->failed))
	                          : 0;
}

/*
 * Camera c's sigma, its covariance (its shared rows through the map, its
 * transform's as r = Jl dw, dt) and its baseline's sigma, from C (the
 * solver's n x n, column-major: its leading ns x ns block).
 */
static void cam_uncertainty(const rig *g, int c, const double *p,
                            const double *C, cc_rig_camera *out)
{
	const rig_cam *k = &g->cam[c];
	int row[CC_P_ALL], nr = 0, ns = g->n; /* C's leading dimension */
	double L[CC_P_ALL][6 + 1], Jl[3][3], R[3][3], t[3];
	int lidx[CC_P_ALL][3], ln[CC_P_ALL];
	cc_covariance *cv = &out->cov;

	for (int i = 0; i < CC_P_COUNT; i++)
		out->sigma[i] = -1;
	for (int i = 0; i < 6; i++)
		out->sigma_pose[i] = -1;
	out->sigma_fy = out->sigma_baseline = -1;
	cv->n = 0;
	if (C == NULL)
		return;
	for (int i = 0; i < NS; i++) {
		int j = k->map[i];
		if (j < 0)
			continue;
		out->sigma[i] = fabs(k->coef[i]) *
		                sqrt(C[k->off + j + (size_t)ns * (k->off + j)]);
		row[nr] = i, ln[nr] = 1, lidx[nr][0] = k->off + j;
		L[nr][0] = k->coef[i];
		nr++;
	}
	if (k->ext >= 0) {
		cam_pose(g, c, p, R, t, Jl);
		for (int i = 0; i < 3; i++) {
			row[nr] = CC_P_RX + i, ln[nr] = 3;
			for (int j = 0; j < 3; j++)
				lidx[nr][j] = k->ext + j, L[nr][j] = Jl[i][j];
			nr++;
		}
		for (int i = 0; i < 3; i++) {
			row[nr] = CC_P_TX + i, ln[nr] = 1;
			lidx[nr][0] = k->ext + 3 + i, L[nr][0] = 1;
			nr++;
		}
	}
	for (int a = 0; a < nr; a++)
		for (int b = 0; b <= a; b++) {
			double s = 0;
			for (int x = 0; x < ln[a]; x++)
				for (int y = 0; y < ln[b]; y++)
					s += L[a][x] * L[b][y] *
					     C[lidx[a][x] + (size_t)ns * lidx[b][y]];
			cv->C[a * nr + b] = cv->C[b * nr + a] = s;
		}
	for (int a = 0; a < nr; a++)
		cv->idx[a] = row[a];
	cv->n = nr;
	{
		int bi, bj;
		double eig;
		int v = cci_cov_validate(cv->C, nr, &bi, &bj, &eig);
		if ((v == 3 || v == 4) &&
		    (cci_cov_make_psd(cv->C, nr) != 0 ||
		     cci_cov_validate(cv->C, nr, &bi, &bj, &eig) != 0))
			cv->n = 0;
	}
	/* fy = beta / sin(theta) */
	{
		int jb = k->map[CC_P_BETA], jt = k->map[CC_P_THETA];
		double full[NS], s, co, gb, gt, v;
		cam_full(k, p, full);
		if (jb >= 0) {
			jb += k->off;
			cci_sincos(full[CC_P_THETA], &s, &co);
			gb = k->coef[CC_P_BETA] / s;
			gt = -full[CC_P_BETA] * co / (s * s);
			v = gb * gb * C[jb + (size_t)ns * jb];
			if (jt >= 0) {
				jt += k->off;
				v += 2 * gb * gt * C[jb + (size_t)ns * jt] +
				     gt * gt * C[jt + (size_t)ns * jt];
			}
			out->sigma_fy = sqrt(v);
		}
	}
	if (k->ext >= 0 && cv->n > 0) {
		double b = cci_norm3(t), v = 0;
		int o = nr - 6;
		for (int i = 0; i < 6; i++)
			out->sigma_pose[i] = sqrt(cv->C[(o + i) * nr + o + i]);
		for (int x = 0; b > 0 && x < 3; x++)
			for (int y = 0; y < 3; y++)
				v += t[x] * t[y] * cv->C[(o + 3 + x) * nr + o + 3 + y];
		out->sigma_baseline = b > 0 ? sqrt(v) / b : -1;
	}
}

/* ---------------------------------------------------------------- */

static cc_status check_input(const cc_rig_input *in, int ncams, int ninst,
                             cc_error *err)
{
	if (in == NULL || ncams < 2 || ncams > CC_RIG_MAXCAMS || ninst < 1)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "a rig has 2 to %d cameras and at least one "
		                "instant", CC_RIG_MAXCAMS);
	for (int c = 0; c < ncams; c++) {
		const cc_calib_opts *o = &in[c].opts;
		const char *nm = in[c].name != NULL ? in[c].name : "";
		if (in[c].views == NULL)
			return cci_fail(err, CC_ERR_INVAL, NULL, 0,
			                "camera %d has no views", c + 1);
		if (strlen(nm) == 0 || strlen(nm) >= CC_RIG_NAMELEN)
			return cci_fail(err, CC_ERR_INVAL, NULL, 0,
			                "camera %d: a name of 1 to %d bytes is "
			                "needed", c + 1, CC_RIG_NAMELEN - 1);
		for (int d = 0; d < c; d++)
			if (strcmp(nm, in[d].name) == 0)
				return cci_fail(err, CC_ERR_INVAL, NULL, 0,
				                "two cameras are called %s", nm);
		if (o->affine || o->ransac || o->reject > 0 ||
		    o->loss != CC_LOSS_NONE || !o->nonlinear ||
		    o->warp_extent[0] != 0 || o->warp_extent[1] != 0)
			return cci_fail(err, CC_ERR_INVAL, NULL, 0,
			                "a rig is refined without outlier rejection, "
			                "robust loss, RANSAC or a board's warp, and "
			                "not linear only or affine (camera %s)", nm);
	}
	return CC_OK;
}

/*
 * The warnings err gained past byte w0 (a camera's own calibration's),
 * each prefixed with "camera NAME: " (and "views" there are that camera's
 * instants it saw, numbered among them).
 */
static void name_warnings(cc_error *err, size_t w0, const char *name)
{
	char buf[sizeof err->warn];
	size_t n = 0;
	const char *p;

	if (err == NULL || w0 >= strlen(err->warn))
		return;
	if (err->warn[w0] == '\n') /* the new lines follow the old ones */
		w0++;
	for (p = err->warn + w0; *p != '\0' && n + 1 < sizeof buf;) {
		const char *nl = strchr(p, '\n');
		size_t len = nl ? (size_t)(nl - p) + 1 : strlen(p);
		int k = snprintf(buf + n, sizeof buf - n, "camera %s: %.*s", name,
		                 (int)len, p);
		if (k < 0 || (size_t)k >= sizeof buf - n)
			break;
		n += (size_t)k;
		p += len;
	}
	buf[n] = '\0';
	snprintf(err->warn + w0, sizeof err->warn - w0, "%s", buf);
}

/* Each camera's own joint calibration over the instants it saw. */
static cc_status own_calibrations(const cc_rig_input *in, int ncams,
                                  int ninst, cc_calib *jc,
                                  cc_view_result *vres,
                                  const cc_camera **pose, cc_error *err)
{
	cc_view_data *vd = malloc((size_t)ninst * sizeof *vd);
	int *at = malloc((size_t)ninst * sizeof *at);
	cc_status s = CC_OK;

	if (vd == NULL || at == NULL) {
		free(vd);
		free(at);
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	}
	for (int c = 0; c < ncams && s == CC_OK; c++) {
		int nv = 0;
		size_t w0;
		cc_view_result *vr = vres + (size_t)c * ninst;
		for (int i = 0; i < ninst; i++)
			if (in[c].views[i].n > 0)
				at[nv] = i, vd[nv++] = in[c].views[i];
		if (nv == 0) {
			s = cci_fail(err, CC_ERR_TOOFEW, NULL, 0,
			             "camera %s saw the target at no instant",
			             in[c].name);
			break;
		}
		cc_calib_opts oq = in[c].opts;
		oq.quick = 1; /* the rig refines it again, with its own sigma */
		w0 = err != NULL ? strlen(err->warn) : 0;
		s = cc_calibrate_joint(vd, nv, &oq, &jc[c], vr, err);
		name_warnings(err, w0, in[c].name);
		if (s != CC_OK) {
			char msg[sizeof err->msg];
			if (err != NULL) {
				snprintf(msg, sizeof msg, "camera %s: %.440s",
				         in[c].name, err->msg);
				memcpy(err->msg, msg, sizeof msg);
			}
			break;
		}
		for (int k = 0; k < nv; k++)
			pose[(size_t)c * ninst + at[k]] = &vr[k].cam;
	}
	free(vd);
	free(at);
	return s;
}

/* The centroid of a view's points. */
static void centroid(const cc_view_data *v, double c[3])
{
	c[0] = c[1] = c[2] = 0;
	for (size_t k = 0; k < v->n; k++)
		c[0] += v->pts[k].X, c[1] += v->pts[k].Y, c[2] += v->pts[k].Z;
	for (int x = 0; x < 3; x++)
		c[x] /= (double)v->n;
}

/*
 * The parameter vector's layout and start: each camera's shared
 * parameters from its own calibration, the transforms, the instants'
 * poses in the reference frame (from the reference camera's view, or
 * from the first camera that saw the instant, through its transform).
 */
static cc_status layout(rig *g, const cc_calib *jc, const cc_camera **pose,
                        double (*Rt)[3][4], double **pp, cc_error *err)
{
	int ncams = g->ncams, ninst = g->ninst, n = 0, nb = 0;
	double *p;

	for (int i = 0; i < ninst; i++) {
		int seen = 0;
		for (int c = 0; c < ncams; c++)
			seen |= pose[(size_t)c * ninst + i] != NULL;
		g->block[i] = seen ? nb++ : -1;
	}
	p = calloc((size_t)ncams * (NS + 6) + 6 * (size_t)nb + 1, sizeof *p);
	if (p == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	for (int c = 0; c < ncams; c++) {
		rig_cam *k = &g->cam[c];
		const cc_calib_opts *o = &g->in[c].opts;
		k->off = n;
		k->ns = cci_shared_setup(&jc[c].cam.in, jc[c].cam.dist.k, o,
		                         k->map, k->coef, k->base, p + n);
		n += k->ns;
		k->dm = o->dist;
		k->dflags = jc[c].cam.dist.flags;
	}
	for (int c = 0; c < ncams; c++) {
		rig_cam *k = &g->cam[c];
		k->ext = -1;
		if (c == 0)
			continue;
		k->ext = n;
		for (int x = 0; x < 3; x++) {
			for (int y = 0; y < 3; y++)
				k->R0[x][y] = Rt[c][x][y];
			p[n + 3 + x] = Rt[c][x][3];
		}
		n += 6;
	}
	g->ns = n;
	for (int i = 0; i < ninst; i++) {
		int c = 0, b = g->block[i];
		const cc_camera *v;
		if (b < 0)
			continue;
		g->block[i] = n + 6 * b;
		while (pose[(size_t)c * ninst + i] == NULL)
			c++;
		v = pose[(size_t)c * ninst + i];
		centroid(&g->in[c].views[i], g->ctr[i]);
		/* x_ref = R_c^T (x_c - t_c): R_i = R_c^T R_ci, t_i = R_c^T
		   (t_ci - t_c); the pose acts on P - ctr: t_i + R_i ctr */
		for (int x = 0; x < 3; x++) {
			double *ti = p + g->block[i] + 3;
			for (int y = 0; y < 3; y++)
				g->R0[i][x][y] = Rt[c][0][x] * v->R[0][y] +
				                 Rt[c][1][x] * v->R[1][y] +
				                 Rt[c][2][x] * v->R[2][y];
			ti[x] = 0;
			for (int y = 0; y < 3; y++)
				ti[x] += Rt[c][y][x] * (v->t[y] - Rt[c][y][3]);
		}
		for (int x = 0; x < 3; x++)
			p[g->block[i] + 3 + x] += cci_dot3(g->R0[i][x], g->ctr[i]);
	}
	g->n = n + 6 * nb;
	*pp = p;
	return CC_OK;
}

/* The instant's pose at p in the reference frame: x_ref = R P + t. */
static void instant_pose(const rig *g, int i, const double *p,
                         double R[3][3], double t[3])
{
	rotation_at(p + g->block[i], &g->R0[i][0][0], R, NULL);
	for (int x = 0; x < 3; x++)
		t[x] = p[g->block[i] + 3 + x] - cci_dot3(R[x], g->ctr[i]);
}

static void results(const rig *g, const double *p, const double *C,
                    const cc_calib *jc, cc_rig *out, double (*board)[3][4])
{
	memset(&out->final, 0, sizeof out->final);
	for (int c = 0; c < g->ncams; c++) {
		cc_rig_camera *rc = &out->cams[c];
		const rig_cam *k = &g->cam[c];
		double full[NS], Jl[3][3];
		cc_camera view;
		memset(rc, 0, sizeof *rc);
		snprintf(rc->name, sizeof rc->name, "%s", g->in[c].name);
		rc->cam = jc[c].cam;
		cam_full(k, p, full);
		rc->cam.in.alpha = full[CC_P_ALPHA];
		rc->cam.in.beta = full[CC_P_BETA];
		rc->cam.in.theta_deg = cci_deg(full[CC_P_THETA]);
		rc->cam.in.x0 = full[CC_P_X0], rc->cam.in.y0 = full[CC_P_Y0];
		memcpy(rc->cam.dist.k, full + CC_P_D0, sizeof rc->cam.dist.k);
		cam_pose(g, c, p, rc->cam.R, rc->cam.t, Jl);
		rc->cam.width = g->in[c].width, rc->cam.height = g->in[c].height;
		rc->baseline = cci_norm3(rc->cam.t);
		cam_uncertainty(g, c, p, C, rc);
		for (int i = 0; i < g->ninst; i++) {
			const cc_view_data *vd = &g->in[c].views[i];
			double Ri[3][3], ti[3];
			if (vd->n == 0 || g->block[i] < 0)
				continue;
			instant_pose(g, i, p, Ri, ti);
			view = rc->cam;
			mat_mul(rc->cam.R, Ri, view.R);
			for (int x = 0; x < 3; x++)
				view.t[x] = cci_dot3(rc->cam.R[x], ti) + rc->cam.t[x];
			add_fit(&rc->fit, &view, vd->pts, vd->n);
			add_fit(&out->final, &view, vd->pts, vd->n);
			rc->nviews++;
		}
		rc->planar = 1;
		for (int v = 0; v < jc[c].nviews; v++)
			rc->planar &= jc[c].views[v].planar;
	}
	for (int i = 0; board != NULL && i < g->ninst; i++) {
		double Ri[3][3], ti[3];
		memset(board[i], 0, sizeof board[i]);
		if (g->block[i] < 0)
			continue;
		instant_pose(g, i, p, Ri, ti);
		for (int x = 0; x < 3; x++) {
			memcpy(board[i][x], Ri[x], sizeof Ri[x]);
			board[i][x][3] = ti[x];
		}
	}
}

/* What a rig's refinement holds besides g. */
typedef struct {
	cc_calib *jc;          /* each camera's own calibration */
	cc_view_result *vres;  /* their views */
	const cc_camera **pose; /* camera c's view of instant i, or NULL */
	double (*Rt)[3][4];    /* the transforms' start */
	double *work, *p;
	size_t used;
	int unpaired;          /* the relative poses disagree */
	cc_error doubt;        /* why: said only when the fit fails (far,
	                          noisy views spread the start's poses too) */
} rig_mem;

static void mem_free(rig *g, rig_mem *m)
{
	free(m->jc);
	free(m->vres);
	free(m->pose);
	free(m->Rt);
	free(m->work);
	free(m->p);
	free(g->block);
	free(g->R0);
	free(g->ctr);
}

/* Check the input, calibrate each camera, lay out and start p. */
static cc_status setup(const cc_rig_input *in, int ncams, int ninst, rig *g,
                       rig_mem *m, cc_error *err)
{
	size_t nc = (size_t)ncams, ni = (size_t)ninst;
	cc_status s;

	memset(g, 0, sizeof *g);
	memset(m, 0, sizeof *m);
	if ((s = check_input(in, ncams, ninst, err)) != CC_OK)
		return s;
	for (int c = 0; c < ncams; c++)
		for (int i = 0; i < ninst; i++) {
			if (in[c].views[i].n > 0 && in[c].views[i].pts == NULL)
				return cci_fail(err, CC_ERR_INVAL, NULL, 0,
				                "camera %s: a view without points",
				                in[c].name);
			if (in[c].views[i].n > CC_MAX_POINTS - m->used)
				return cci_fail(err, CC_ERR_LIMIT, NULL, 0,
				                "the rig's views hold more than %zu "
				                "points", CC_MAX_POINTS);
			m->used += in[c].views[i].n;
		}
	g->in = in, g->ncams = ncams, g->ninst = ninst;
	if (ni > SIZE_MAX / (16 * sizeof(double)) / nc)
		return cci_fail(err, CC_ERR_LIMIT, NULL, 0, "too many instants");
	m->jc = calloc(nc, sizeof *m->jc);
	m->vres = calloc(nc * ni, sizeof *m->vres);
	m->pose = calloc(nc * ni, sizeof *m->pose);
	m->Rt = calloc(nc, sizeof *m->Rt);
	m->work = calloc(15 * ni + 1, sizeof *m->work);
	g->block = calloc(ni, sizeof *g->block);
	g->R0 = calloc(ni, sizeof *g->R0);
	g->ctr = calloc(ni, sizeof *g->ctr);
	if (m->jc == NULL || m->vres == NULL || m->pose == NULL ||
	    m->Rt == NULL || m->work == NULL || g->block == NULL ||
	    g->R0 == NULL || g->ctr == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	s = own_calibrations(in, ncams, ninst, m->jc, m->vres, m->pose, err);
	for (int c = 1; s == CC_OK && c < ncams; c++) {
		double R[3][3], t[3], spread = 0;
		s = start_transform(m->pose, c, ninst, R, t, &spread, m->work, in,
		                    &m->doubt, err);
		if (s == CC_OK && spread > CCI_RIG_SPREAD) {
			cci_warn(&m->doubt, "camera %s: its pose relative to camera %s "
			         "differs from instant to instant (by %.3g degrees, "
			         "median): are the views paired by instant, the k-th "
			         "view of every camera taken at one instant (or is its "
			         "pixel frame mirrored)?",
			         in[c].name, in[0].name, spread);
			m->unpaired = 1;
		}
		for (int x = 0; s == CC_OK && x < 3; x++) {
			memcpy(m->Rt[c][x], R[x], sizeof R[x]);
			m->Rt[c][x][3] = t[x];
		}
	}
	if (s != CC_OK)
		return s;
	m->Rt[0][0][0] = m->Rt[0][1][1] = m->Rt[0][2][2] = 1;
	if ((s = layout(g, m->jc, m->pose, m->Rt, &m->p, err)) != CC_OK)
		return s;
	if (2 * m->used < (size_t)g->n + 1 || g->n > INT_MAX / 4)
		return cci_fail(err, CC_ERR_TOOFEW, NULL, 0,
		                "%zu points cannot determine the rig's %d "
		                "parameters", m->used, g->n);
	return CC_OK;
}

/* The start's doubts about the views, as warnings of a failed fit. */
static void say_doubt(const rig_mem *m, cc_error *err)
{
	const char *p = m->doubt.warn;

	while (*p != '\0') {
		size_t len = strcspn(p, "\n");
		cci_warn(err, "%.*s", (int)len, p);
		p += len + (p[len] == '\n');
	}
}

/*
 * A rig fits each camera's views with fewer parameters than the camera's
 * own calibration (the target's poses are shared), so its RMS there is a
 * little higher.  Much higher means views that do not belong to one rig
 * (not paired by instant, a board listed from the other end, a mirrored
 * camera): refused, not returned as a camera.
 */
static cc_status consistent(const cc_rig *r, const cc_calib *jc,
                            const rig_mem *m, cc_error *err)
{
	for (int c = 0; c < r->ncams; c++) {
		double own = jc[c].final.rms, fit = r->cams[c].fit.rms;
		if (!(fit > CCI_RIG_RMS_RATIO * own + CCI_RIG_RMS_FLOOR))
			continue;
		say_doubt(m, err);
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
		                "camera %s: the rig fits its views with an RMS of "
		                "%.4g px, its own calibration with %.4g px: its "
		                "views and the other cameras' do not make one rig "
		                "(paired by instant? the board's corners in the "
		                "same order?)", r->cams[c].name, fit, own);
	}
	return CC_OK;
}

cc_status cc_calibrate_rig(const cc_rig_input *in, int ncams, int ninst,
                           cc_rig *out, double (*board)[3][4],
                           cc_error *err)
{
	rig g;
	rig_mem m;
	double *C = NULL;
	cc_lm_problem pb;
	cc_lm_params par;
	cc_status s;

	if (out == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "cc_calibrate_rig: no result");
	memset(out, 0, sizeof *out);
	if ((s = setup(in, ncams, ninst, &g, &m, err)) != CC_OK)
		goto done;
	C = calloc((size_t)g.n * (size_t)g.n, sizeof *C);
	if (C == NULL) {
		s = cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
		goto done;
	}
	memset(&pb, 0, sizeof pb);
	pb.n = g.n;
	pb.m = (int)(2 * m.used);
	pb.normal = normal_eq;
	pb.ctx = &g;
	pb.arrow_shared = g.ns;
	pb.arrow_block = 6;
	/* the reference's limits; the most iterations any camera allows (a
	   rational camera's default is 1000) */
	par = in[0].opts.lm;
	for (int c = 1; c < ncams; c++)
		if (in[c].opts.lm.max_iter > par.max_iter)
			par.max_iter = in[c].opts.lm.max_iter;
	s = cc_lm_solve(&pb, m.p, &par, NULL, C, &out->lm);
	if (s != CC_OK) {
		say_doubt(&m, err);
		s = cci_fail(err, s, NULL, 0, "the rig's refinement failed: %s",
		             cc_strerror(s));
		goto done;
	}
	out->ncams = ncams;
	for (int i = 0; i < ninst; i++)
		out->ninstants += g.block[i] >= 0;
	out->nfree = g.n, out->used = m.used;
	out->sigma_hat = sqrt(out->lm.sse / (double)(2 * m.used -
	                                             (size_t)g.n));
	results(&g, m.p, out->lm.cov_ok ? C : NULL, m.jc, out, board);
	if (!out->lm.converged) {
		say_doubt(&m, err);
		s = cci_fail(err, CC_ERR_NOCONV, NULL, 0,
		             "the rig's refinement did not converge (%s after %d "
		             "iterations)%s", cc_lm_reason_str(out->lm.reason),
		             out->lm.iterations, m.unpaired ? ": the cameras' "
		             "relative poses differ from instant to instant; are "
		             "the views paired by instant?" : "");
		goto done;
	}
	if ((s = consistent(out, m.jc, &m, err)) != CC_OK)
		goto done;
	if (!out->lm.cov_ok)
		cci_warn(err, "the rig's parameters are not all determined by "
		         "the data: no uncertainty is reported");
done:
	mem_free(&g, &m);
	free(C);
	return s;
}

double cci_rig_gradient_error(const cc_rig_input *in, int ncams, int ninst,
                              double shift)
{
	rig g;
	rig_mem m;
	double worst = -1, sse, *JtJ = NULL, *Jtr = NULL, *q = NULL;

	if (setup(in, ncams, ninst, &g, &m, NULL) != CC_OK)
		goto done;
	JtJ = calloc((size_t)g.n * (size_t)g.n, sizeof *JtJ);
	Jtr = calloc((size_t)g.n, sizeof *Jtr);
	q = malloc((size_t)g.n * sizeof *q);
	if (JtJ == NULL || Jtr == NULL || q == NULL)
		goto done;
	/* away from the minimum (and from w = 0): every column shows */
	for (int j = 0; j < g.n; j++)
		m.p[j] += shift * (fabs(m.p[j]) + 1e-2) * (j % 3 == 0 ? 1 : -1);
	if (normal_eq(m.p, &sse, JtJ, Jtr, &g) != 0)
		goto done;
	worst = 0;
	for (int j = 0; j < g.n; j++) {
		double h = 1e-6 * (fabs(m.p[j]) + 1e-3), sp, sm, num;
		memcpy(q, m.p, (size_t)g.n * sizeof *q);
		q[j] = m.p[j] + h;
		if (normal_eq(q, &sp, NULL, NULL, &g) != 0)
			return -1;
		q[j] = m.p[j] - h;
		if (normal_eq(q, &sm, NULL, NULL, &g) != 0)
			return -1;
		/* sse = sum r^2, r = observed - predicted: d sse / dp = 2 J^T r
		   with J = dr / dp, and the sums hold J^T r */
		num = (sp - sm) / (4 * h);
		/* |J_j . r| <= |J_j| |r|: the scale of column j's share */
		worst = fmax(worst, fabs(num - Jtr[j]) /
		                    sqrt(JtJ[j + (size_t)g.n * j] * sse));
	}
done:
	mem_free(&g, &m);
	free(JtJ);
	free(Jtr);
	free(q);
	return worst;
}

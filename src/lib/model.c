/*
 * model.c - projection, distortion and the analytic Jacobian of one
 * correspondence's residual: the camera model of design §3, the chapter's
 * (1.14) with the distortion of (1.31)-(1.32), and the terms of (1.33).
 *
 * The chain, for a point P observed at pixel (x, y):
 *   Y  = R0 P,  Xc = exp([w]x) Y + t                     (pose)
 *   n  = (Xc0 / Xc2, Xc1 / Xc2)                           (ideal, normalised)
 *   d  = D(n; k)                                          (distortion)
 *   p^ = (fx d0 + s d1 + cx, fy d1 + cy)                  (K, (1.14))
 * with fx = alpha, s = -alpha cot(theta), fy = beta / sin(theta).  In the
 * fp model d = n / lambda and lambda = 1 + sum kappa_k d2^k, where d2 is
 * the squared normalised radius of the OBSERVED pixel, K^-1 (x, y, 1): so
 * lambda depends on K, and that dependence is part of the Jacobian.
 * The other models are distort.c's table; a ray model (fisheye) skips n
 * and distorts Xc itself, d = D(Xc; k), so that it holds past 90 degrees.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "camera.h"
#include "model.h"
#include "radial.h"
#include "rotation.h"

/* Derivatives are first taken w.r.t. k5 = (fx, s, fy, cx, cy). */
enum { FX, SK, FY, CX, CY };

typedef struct {
	double xd[2];        /* distorted normalised point */
	double dxd_dn[2][2]; /* d xd / d n (pinhole models) */
	double dxd_dX[2][3]; /* d xd / d Xc (ray models) */
	double dxd_dk[2][CC_ND]; /* the model's first nk columns */
	double dxd_dk5[2][5]; /* through lambda (fp only) */
	int fp;              /* dxd_dk5 is in use */
} distorted;

/*
 * The observed pixel in normalised coordinates, K^-1 p of (1.32), and
 * d(u, v)/dk5.
 */
static void observed_normalised(const cci_model_view *mv, const cc_corr *c,
                                double uv[2], double duv[2][5])
{
	const double *k5 = mv->k5;
	double b[3] = { c->x, c->y, 1 }, x[3], u, v;

	cci_K_solve(&mv->K[0][0], b, x);
	u = uv[0] = x[0], v = uv[1] = x[1];
	memset(duv, 0, sizeof(double) * 10);
	duv[1][FY] = -v / k5[FY];
	duv[1][CY] = -1 / k5[FY];
	duv[0][FX] = -u / k5[FX];
	duv[0][SK] = -v / k5[FX];
	duv[0][CX] = -1 / k5[FX];
	duv[0][FY] = -k5[SK] / k5[FX] * duv[1][FY];
	duv[0][CY] = -k5[SK] / k5[FX] * duv[1][CY];
}

static void fp(const cci_model_view *mv, const cc_corr *c, const double n[2],
               distorted *o)
{
	const double *kap = mv->d.k;
	double uv[2], duv[2][5], d2, lam, dlam;

	observed_normalised(mv, c, uv, duv);
	d2 = uv[0] * uv[0] + uv[1] * uv[1];
	lam = 1 + d2 * (kap[0] + d2 * (kap[1] + d2 * kap[2]));
	dlam = kap[0] + d2 * (2 * kap[1] + 3 * d2 * kap[2]);
	memset(o, 0, sizeof *o);
	o->fp = 1;
	for (int i = 0; i < 2; i++) {
		o->xd[i] = n[i] / lam;
		o->dxd_dn[i][i] = 1 / lam;
		/* d xd / d lambda = -xd / lambda */
		o->dxd_dk[i][0] = -o->xd[i] / lam * d2;
		o->dxd_dk[i][1] = -o->xd[i] / lam * d2 * d2;
		o->dxd_dk[i][2] = -o->xd[i] / lam * d2 * d2 * d2;
	}
	for (int j = 0; j < 5; j++) {
		double dl = dlam * 2 * (uv[0] * duv[0][j] + uv[1] * duv[1][j]);
		o->dxd_dk5[0][j] = -o->xd[0] / lam * dl;
		o->dxd_dk5[1][j] = -o->xd[1] / lam * dl;
	}
}


static void intrinsics_k5(const double in[CC_NI], double k5[5],
                          double dk5[5][3])
{
	double s, c;

	cci_sincos(in[2], &s, &c);

	k5[FX] = in[0];
	k5[SK] = -in[0] * c / s;
	k5[FY] = in[1] / s;
	k5[CX] = in[3];
	k5[CY] = in[4];
	if (dk5 == NULL)
		return;
	memset(dk5, 0, sizeof(double) * 15);
	dk5[FX][0] = 1;
	dk5[SK][0] = -c / s;
	dk5[SK][2] = in[0] / (s * s);
	dk5[FY][1] = 1 / s;
	dk5[FY][2] = -in[1] * c / (s * s);
}

/* d pixel / d Xc of row i (dp the row of d pixel / d xd). */
static void pixel_by_X(const double dp[2], const distorted *o,
                       const double Xc[3], int ray, double v[3])
{
	double iz = 1 / Xc[2], dn[2], dn_dX[2][3];

	if (ray) {
		for (int b = 0; b < 3; b++)
			v[b] = dp[0] * o->dxd_dX[0][b] + dp[1] * o->dxd_dX[1][b];
		return;
	}
	dn_dX[0][0] = iz, dn_dX[0][1] = 0, dn_dX[0][2] = -Xc[0] * iz * iz;
	dn_dX[1][0] = 0, dn_dX[1][1] = iz, dn_dX[1][2] = -Xc[1] * iz * iz;
	for (int a = 0; a < 2; a++)
		dn[a] = dp[0] * o->dxd_dn[0][a] + dp[1] * o->dxd_dn[1][a];
	for (int b = 0; b < 3; b++)
		v[b] = dn[0] * dn_dX[0][b] + dn[1] * dn_dX[1][b];
}

/*
 * The residual's Jacobian (minus the pixel's).  The pose: d Xc = -[R P]x
 * Jl dw + dt, so a row v of d pixel / d Xc gives (R P x v)^T Jl for the
 * rotation and v for the translation (RP and Jl NULL: the Xc columns
 * only, in the translation's).
 */
static void jacobian(const cci_model_view *mv, const distorted *o,
                     const double Xc[3], const double RP[3],
                     const double (*Jl)[3], double J[2][CC_NVIEW])
{
	const double *k5 = mv->k5;
	const double (*dk5)[3] = mv->dk5;
	double dp_dxd[2][2] = { { k5[FX], k5[SK] }, { 0, k5[FY] } };
	double dp_dk5[2][5] = { { o->xd[0], o->xd[1], 0, 1, 0 },
	                        { 0, 0, o->xd[1], 0, 1 } };
	int nk = mv->d.nk, ray = mv->d.desc->forward_ray != NULL;

	for (int i = 0; i < 2; i++) {
		double g[5], v[3];
		for (int j = 0; j < 5; j++)
			g[j] = !o->fp ? dp_dk5[i][j]
			     : dp_dk5[i][j] + dp_dxd[i][0] * o->dxd_dk5[0][j] +
			       dp_dxd[i][1] * o->dxd_dk5[1][j];
		J[i][CC_J_IN + 0] = -(g[FX] * dk5[FX][0] + g[SK] * dk5[SK][0]);
		J[i][CC_J_IN + 1] = -(g[FY] * dk5[FY][1]);
		J[i][CC_J_IN + 2] = -(g[SK] * dk5[SK][2] + g[FY] * dk5[FY][2]);
		J[i][CC_J_IN + 3] = -g[CX];
		J[i][CC_J_IN + 4] = -g[CY];
		for (int j = 0; j < nk; j++)
			J[i][CC_J_DIST + j] = -(dp_dxd[i][0] * o->dxd_dk[0][j] +
			                        dp_dxd[i][1] * o->dxd_dk[1][j]);
		/* d pixel / d Xc, then through the pose */
		pixel_by_X(dp_dxd[i], o, Xc, ray, v);
		for (int j = 0; j < 3; j++)
			J[i][CC_J_POSE + 3 + j] = -v[j];
		if (RP != NULL) {
			double u[3] = { RP[1] * v[2] - RP[2] * v[1],
			                RP[2] * v[0] - RP[0] * v[2],
			                RP[0] * v[1] - RP[1] * v[0] }; /* RP x v */
			for (int j = 0; j < 3; j++)
				J[i][CC_J_POSE + j] = -(u[0] * Jl[0][j] + u[1] * Jl[1][j] +
				                        u[2] * Jl[2][j]);
		}
	}
}

void cci_model_prepare_shared(cc_dist_model dm, unsigned dflags,
                              const double intr[CC_NI],
                              const double dist[CC_ND], cci_model_view *v)
{
	if (cci_dist_prepare(dm, dflags, dist, &v->d) != 0)
		cci_dist_prepare(CC_DIST_NONE, 0, dist, &v->d);
	intrinsics_k5(intr, v->k5, v->dk5);
	v->c[0] = v->c[1] = v->c[2] = 0;
	v->s = 1;
	v->K[0][0] = v->k5[FX], v->K[0][1] = v->k5[SK], v->K[0][2] = v->k5[CX];
	v->K[1][0] = 0, v->K[1][1] = v->k5[FY], v->K[1][2] = v->k5[CY];
	v->K[2][0] = v->K[2][1] = 0, v->K[2][2] = 1;
}

void cci_model_set_pose(cci_model_view *v, const double pose[CC_NPOSE],
                        const double *R0)
{
	double Rw[3][3];

	cc_rodrigues(pose, Rw);
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 3; j++)
			v->R[i][j] = Rw[i][0] * R0[j] + Rw[i][1] * R0[3 + j] +
			             Rw[i][2] * R0[6 + j];
		v->t[i] = pose[3 + i];
	}
	cci_left_jacobian(pose, v->Jl);
}

void cci_model_prepare(cc_dist_model dm, unsigned dflags,
                       const double intr[CC_NI], const double dist[CC_ND],
                       const double pose[CC_NPOSE], const double *R0,
                       cci_model_view *v)
{
	cci_model_prepare_shared(dm, dflags, intr, dist, v);
	cci_model_set_pose(v, pose, R0);
}

/* The distorted point of Xc and its derivatives (J: wanted). */
static int distort(const cci_model_view *v, const cc_corr *c,
                   const double Xc[3], int J, distorted *o)
{
	const cci_dist_desc *t = v->d.desc;
	double n[2];

	o->fp = 0;
	if (t->forward_ray != NULL)
		return t->forward_ray(&v->d, Xc, o->xd, J ? o->dxd_dX : NULL,
		                      J ? o->dxd_dk : NULL);
	if (!(Xc[2] > 0))
		return -1;
	n[0] = Xc[0] / Xc[2];
	n[1] = Xc[1] / Xc[2];
	if (t->model == CC_DIST_FP) {
		fp(v, c, n, o);
		return 0;
	}
	if (t->forward_n == cci_radial_forward && !(v->d.flags & CC_DIST_TILT))
		return cci_radial_point(&v->d, n[0], n[1], o->xd, o->dxd_dn,
		                        J ? o->dxd_dk : NULL); /* inline */
	return t->forward_n(&v->d, n, o->xd, o->dxd_dn, J ? o->dxd_dk : NULL);
}

int cci_model_residual_v(const cci_model_view *v, const cc_corr *c, double r[2],
                        double J[2][CC_NVIEW])
{
	double P[3] = { v->s * (c->X - v->c[0]), v->s * (c->Y - v->c[1]),
	                v->s * (c->Z - v->c[2]) }, RP[3], Xc[3];
	distorted o;

	for (int i = 0; i < 3; i++) {
		RP[i] = cci_dot3(v->R[i], P);
		Xc[i] = RP[i] + v->t[i];
	}
	if (distort(v, c, Xc, J != NULL, &o) != 0)
		return -1;
	r[0] = c->x - (v->k5[FX] * o.xd[0] + v->k5[SK] * o.xd[1] + v->k5[CX]);
	r[1] = c->y - (v->k5[FY] * o.xd[1] + v->k5[CY]);
	if (J != NULL)
		jacobian(v, &o, Xc, RP, v->Jl, J);
	return 0;
}

void cci_warp_basis(const double extent[2], const cc_corr *c, double b[2])
{
	double xn = 2 * c->X / extent[0] - 1, yn = 2 * c->Y / extent[1] - 1;

	b[0] = 1 - xn * xn;
	b[1] = 1 - yn * yn;
}

/*
 * The warp moves the point along the board's Z, which the pose carries
 * to the camera as s R e_z (P' = s (P - c)); the camera point's
 * derivatives are the translation's columns of J (dXc/dt' = I).
 */
int cci_model_residual_warp(const cci_model_view *v, const double extent[2],
                            const double k[2], const cc_corr *c,
                            double r[2], double J[2][CC_NVIEW],
                            double Jw[2][2])
{
	cc_corr w = *c;
	double b[2];

	cci_warp_basis(extent, c, b);
	w.Z += k[0] * b[0] + k[1] * b[1];
	if (cci_model_residual_v(v, &w, r, J) != 0)
		return -1;
	if (J != NULL && Jw != NULL)
		for (int i = 0; i < 2; i++) {
			double dz = v->s * (J[i][CC_J_POSE + 3] * v->R[0][2] +
			                    J[i][CC_J_POSE + 4] * v->R[1][2] +
			                    J[i][CC_J_POSE + 5] * v->R[2][2]);
			Jw[i][0] = dz * b[0];
			Jw[i][1] = dz * b[1];
		}
	return 0;
}

void cc_board_warp(const double extent[2], const double k[2], cc_corr *pts,
                   size_t n)
{
	for (size_t i = 0; i < n; i++) {
		double b[2];
		cci_warp_basis(extent, &pts[i], b);
		pts[i].Z += k[0] * b[0] + k[1] * b[1];
	}
}

int cci_model_residual(cc_dist_model dm, unsigned dflags,
                       const double intr[CC_NI], const double dist[CC_ND],
                       const double pose[CC_NPOSE], const double *R0,
                       const cc_corr *c, double r[2], double J[2][CC_NVIEW])
{
	cci_model_view v;

	cci_model_prepare(dm, dflags, intr, dist, pose, R0, &v);
	return cci_model_residual_v(&v, c, r, J);
}

cc_status cc_project(const cc_camera *cam, const double P[3], double p[2])
{
	double Xc[3], xd[2], K[3][3];
	cci_dist d;

	if (cci_dist_prepare_of(&cam->dist, &d) != 0)
		return CC_ERR_INVAL;
	for (int i = 0; i < 3; i++)
		Xc[i] = cci_dot3(cam->R[i], P) + cam->t[i];
	if (cci_dist_forward_X(&d, Xc, xd) != 0)
		return CC_ERR_NUMERIC;
	cc_camera_K(&cam->in, K);
	p[0] = K[0][0] * xd[0] + K[0][1] * xd[1] + K[0][2];
	p[1] = K[1][1] * xd[1] + K[1][2];
	return CC_OK;
}

int cci_project_jac(const cc_camera *cam, const double Xc[3], double p[2],
                    double J[2][CCI_NJP])
{
	double in[CC_NI] = { cam->in.alpha, cam->in.beta,
	                     cci_rad(cam->in.theta_deg), cam->in.x0,
	                     cam->in.y0 }, k5[5], dk5[5][3], dX[2][3];
	distorted o;
	cci_dist d;

	if (cci_dist_prepare_of(&cam->dist, &d) != 0)
		return -1;
	memset(&o, 0, sizeof o);
	if (d.desc->forward_ray != NULL) {
		if (d.desc->forward_ray(&d, Xc, o.xd, o.dxd_dX, o.dxd_dk) != 0)
			return -1;
	} else {
		double n[2];
		if (!(Xc[2] > 0))
			return -1;
		n[0] = Xc[0] / Xc[2], n[1] = Xc[1] / Xc[2];
		if (d.desc->forward_n(&d, n, o.xd, o.dxd_dn, o.dxd_dk) != 0)
			return -1;
	}
	intrinsics_k5(in, k5, dk5);
	p[0] = k5[FX] * o.xd[0] + k5[SK] * o.xd[1] + k5[CX];
	p[1] = k5[FY] * o.xd[1] + k5[CY];
	{
		/* the residual's Jacobian is minus the projection's */
		cci_model_view mv;
		double J2[2][CC_NVIEW];
		memset(&mv, 0, sizeof mv);
		mv.d = d;
		memcpy(mv.k5, k5, sizeof k5);
		memcpy(mv.dk5, dk5, sizeof dk5);
		jacobian(&mv, &o, Xc, NULL, NULL, J2); /* d Xc = d t */
		for (int i = 0; i < 2; i++) {
			for (int j = 0; j < CC_NI + CC_ND; j++)
				J[i][j] = j < CC_NI + d.nk ? -J2[i][j] : 0;
			for (int j = 0; j < 3; j++)
				dX[i][j] = -J2[i][CC_J_POSE + 3 + j];
			memcpy(&J[i][CC_NI + CC_ND], dX[i], sizeof dX[i]);
		}
	}
	return 0;
}

cc_status cc_unproject(const cc_camera *cam, const double p[2],
                       double ray[3])
{
	double xd[2];

	if (!isfinite(p[0]) || !isfinite(p[1]))
		return CC_ERR_NUMERIC;
	cc_camera_ray(&cam->in, p, xd);
	return cc_undistort_ray(&cam->dist, xd, ray);
}

void cci_model_prepare_camera(const cc_camera *cam, cci_model_view *v)
{
	double intr[CC_NI] = { cam->in.alpha, cam->in.beta,
	                       cci_rad(cam->in.theta_deg), cam->in.x0,
	                       cam->in.y0 };
	double pose[CC_NPOSE] = { 0, 0, 0, cam->t[0], cam->t[1], cam->t[2] };

	cci_model_prepare(cam->dist.model, cam->dist.flags, intr, cam->dist.k,
	                  pose, &cam->R[0][0], v);
}

cc_status cc_residual(const cc_camera *cam, const cc_corr *c, double r[2])
{
	cci_model_view v;

	cci_model_prepare_camera(cam, &v);
	return cci_model_residual_v(&v, c, r, NULL) == 0 ? CC_OK
	                                                 : CC_ERR_NUMERIC;
}

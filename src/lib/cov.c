/*
 * cov.c - the covariance a calibration keeps (design §4.13): the names of
 * its parameters, the arrow-structured solve that forms it from J^T J,
 * and the first-order uncertainty of a projected pixel.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "internal.h"
#include "cov.h"
#include "model.h"

static const char *const intr_names[] = { "alpha", "beta", "theta_rad", "x0",
                                          "y0" };
static const char *const pose_names[] = { "rx", "ry", "rz", "tx", "ty",
                                          "tz" };

const char *cc_param_name(cc_dist_model m, int i)
{
	if (i >= 0 && i < CC_P_D0)
		return intr_names[i];
	if (i >= CC_P_D0 && i < CC_P_COUNT)
		return cc_dist_coef_name(m, i - CC_P_D0);
	if (i >= CC_P_RX && i < CC_P_ALL)
		return pose_names[i - CC_P_RX];
	return NULL;
}

/* Cholesky of the n x n block at a (leading dimension ld), in place. */
static int chol(int n, double *a, int ld)
{
	return LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'U', n, a, ld) != 0;
}

static int chol_solve(int n, const double *a, int ld, int nrhs, double *b,
                      int ldb)
{
	return LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'U', n, nrhs, a, ld, b,
	                           ldb) != 0;
}

/*
 * The factor of H by blocks (design §4.5): ns shared parameters, then
 * blocks of 6.  With V_k the pose blocks and W_k the couplings:
 * Y_k = V_k^-1 W_k^T (kept in the lower coupling block),
 * S = U - sum W_k Y_k (its Cholesky factor in the upper shared block)
 * and each V_k's factor in place.
 */
int cci_cov_arrow_factor(double *H, int nf, int ns)
{
	int nb = (nf - ns) / 6;
	int bad = nf != ns + 6 * nb;

	for (int k = 0; k < nb && !bad; k++) {
		int o = ns + 6 * k;
		double *V = &CM(H, nf, o, o), *Y = &CM(H, nf, o, 0);
		if (chol(6, V, nf) || (ns > 0 && chol_solve(6, V, nf, ns, Y, nf)))
			return -1;
		for (int i = 0; i < ns; i++)
			for (int j = 0; j <= i; j++) {
				double s = 0;
				for (int a = 0; a < 6; a++)
					s += CM(H, nf, j, o + a) * CM(H, nf, o + a, i);
				CM(H, nf, j, i) -= s;
			}
	}
	return bad || (ns > 0 && chol(ns, H, nf)) ? -1 : 0;
}

/*
 * B = H^-1 B with H's factor: X_s = S^-1 (B_s - sum W_k V_k^-1 B_k),
 * X_k = V_k^-1 B_k - Y_k X_s.  B is nf x nrhs (leading dimension nf).
 */
int cci_cov_arrow_apply(const double *H, int nf, int ns, double *B,
                        int nrhs)
{
	int nb = (nf - ns) / 6;

	for (int k = 0; k < nb; k++) {
		int o = ns + 6 * k;
		if (chol_solve(6, &CM(H, nf, o, o), nf, nrhs, &CM(B, nf, o, 0),
		               nf))
			return -1;
		for (int i = 0; i < ns; i++)
			for (int c = 0; c < nrhs; c++) {
				double s = 0;
				for (int a = 0; a < 6; a++)
					s += CM(H, nf, i, o + a) * CM(B, nf, o + a, c);
				CM(B, nf, i, c) -= s;
			}
	}
	if (ns > 0 && chol_solve(ns, H, nf, nrhs, B, nf))
		return -1;
	for (int k = 0; k < nb; k++) {
		int o = ns + 6 * k;
		for (int i = 0; i < 6; i++)
			for (int c = 0; c < nrhs; c++) {
				double s = 0;
				for (int j = 0; j < ns; j++)
					s += CM(H, nf, o + i, j) * CM(B, nf, j, c);
				CM(B, nf, o + i, c) -= s;
			}
	}
	return 0;
}

int cci_cov_arrow_rcond(const double *H, int nf, int ns, double anorm,
                        double *rc)
{
	double est = 0, *v = malloc(2 * (size_t)nf * sizeof *v +
	                            (size_t)nf * sizeof(lapack_int));
	double *x = v + nf;
	lapack_int kase = 0, isave[3], *isgn = (lapack_int *)(x + nf);
	int bad = v == NULL;

	*rc = 0;
	/* H^-1 is symmetric: both of dlacn2's products are a solve */
	do {
		if (bad)
			break;
		LAPACKE_dlacn2_work(nf, v, x, isgn, &est, &kase, isave);
		bad = kase != 0 && cci_cov_arrow_apply(H, nf, ns, x, 1) != 0;
	} while (kase != 0);
	free(v);
	if (!bad && est > 0 && anorm > 0)
		*rc = 1 / (anorm * est);
	return bad ? -1 : 0;
}

int cci_cov_arrow_solve(double *H, int nf, int ns, double *B, int nrhs)
{
	return cci_cov_arrow_factor(H, nf, ns) != 0 ||
	       cci_cov_arrow_apply(H, nf, ns, B, nrhs) != 0 ? -1 : 0;
}

/* [a]x b for the pose rows: d Xc / d r = -[Xc - t]x, d Xc / d dt = I. */
static void pose_columns(const double Xc[3], const double t[3],
                         double dX[3][6])
{
	double v[3] = { Xc[0] - t[0], Xc[1] - t[1], Xc[2] - t[2] };
	double S[3][3] = { { 0, v[2], -v[1] }, { -v[2], 0, v[0] },
	                   { v[1], -v[0], 0 } };

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			dX[i][j] = S[i][j];
			dX[i][3 + j] = i == j;
		}
}

cc_status cc_project_cov(const cc_calib *c, const double P[3],
                         int camera_frame, double p[2], double S[3],
                         double J[2][CC_P_ALL])
{
	const cc_covariance *cv = &c->cov;
	double Xc[3], Jp[2][CCI_NJP], dX[3][6], G[2][CC_P_ALL];
	int n = cv->n;

	if (n <= 0 || c->affine)
		return CC_ERR_INVAL;
	for (int i = 0; i < 3; i++)
		Xc[i] = camera_frame ? P[i]
		                     : cci_dot3(c->cam.R[i], P) + c->cam.t[i];
	if (cci_project_jac(&c->cam, Xc, p, Jp) != 0)
		return CC_ERR_NUMERIC;
	pose_columns(Xc, c->cam.t, dX);
	for (int k = 0; k < n; k++) {
		int q = cv->idx[k];
		for (int i = 0; i < 2; i++) {
			const double *jx = &Jp[i][CC_NI + CC_ND];
			G[i][k] = q < CC_P_COUNT ? Jp[i][q]
			        : jx[0] * dX[0][q - CC_P_RX] +
			          jx[1] * dX[1][q - CC_P_RX] +
			          jx[2] * dX[2][q - CC_P_RX];
		}
	}
	S[0] = S[1] = S[2] = 0;
	for (int a = 0; a < n; a++)
		for (int b = 0; b < n; b++) {
			double cab = cv->C[a * n + b];
			S[0] += G[0][a] * cab * G[0][b];
			S[1] += G[0][a] * cab * G[1][b];
			S[2] += G[1][a] * cab * G[1][b];
		}
	if (J != NULL)
		memcpy(J, G, sizeof G);
	return isfinite(S[0] + S[1] + S[2]) ? CC_OK : CC_ERR_NUMERIC;
}

/*
 * Whether C (n x n, row-major) can be a covariance: symmetric to a
 * relative 1e-9 of sqrt(C_ii C_jj) (the %.17g rounding is far below),
 * a non-negative diagonal, a row and column of zeros where the variance
 * is zero, and the correlation matrix's smallest
 * eigenvalue at least -1e-8 (unit aspect makes it exactly singular,
 * which rounding may push a few ulps below 0).
 */
int cci_cov_validate(const double *C, int n, int *bi, int *bj, double *eig)
{
	double R[CC_P_ALL * CC_P_ALL], w[CC_P_ALL], work[4 * CC_P_ALL * 3];
	double d[CC_P_ALL];

	*bi = *bj = -1, *eig = 0;
	if (n < 1 || n > CC_P_ALL)
		return -1;
	for (int i = 0; i < n; i++) {
		if (!(C[i * n + i] >= 0)) {
			*bi = *bj = i;
			return 2;
		}
		d[i] = sqrt(C[i * n + i]);
	}
	for (int i = 0; i < n; i++)
		for (int j = 0; j < i; j++)
			if (!(fabs(C[i * n + j] - C[j * n + i]) <=
			      1e-9 * d[i] * d[j])) {
				*bi = i, *bj = j;
				return 1;
			}
	/* a zero variance with a non-zero covariance: the 2 x 2 minor
	   C_ii C_jj - C_ij^2 is negative, which the correlation matrix (its
	   row for i is left the unit vector) would not show */
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			if (j != i && (d[i] == 0 || d[j] == 0) &&
			    C[i * n + j] != 0) {
				*bi = d[i] == 0 ? i : j, *bj = d[i] == 0 ? j : i;
				return 4;
			}
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			double s = d[i] * d[j];
			R[i + n * j] = s > 0 ? C[i * n + j] / s : i == j;
		}
	if (LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'N', 'U', n, R, n, w, work,
	                       (int)(sizeof work / sizeof *work)) != 0)
		return 3;
	*eig = w[0];
	return w[0] >= -1e-8 ? 0 : 3;
}

int cci_cov_make_psd(double *C, int n)
{
	double R[CC_P_ALL * CC_P_ALL], w[CC_P_ALL], d[CC_P_ALL];
	double work[4 * CC_P_ALL * 3];

	if (n < 1 || n > CC_P_ALL)
		return -1;
	for (int i = 0; i < n; i++)
		d[i] = C[i * n + i] > 0 ? sqrt(C[i * n + i]) : 0;
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			R[i + n * j] = d[i] * d[j] > 0 ? C[i * n + j] / (d[i] * d[j])
			                               : i == j;
	if (LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'V', 'U', n, R, n, w, work,
	                       (int)(sizeof work / sizeof *work)) != 0)
		return -1;
	/* D V max(w, 0) V^T D: the nearest correlation-scaled PSD matrix */
	for (int i = 0; i < n; i++)
		for (int j = 0; j <= i; j++) {
			double s = 0;
			for (int k = 0; k < n; k++)
				s += R[i + n * k] * (w[k] > 0 ? w[k] : 0) * R[j + n * k];
			C[i * n + j] = C[j * n + i] = s * d[i] * d[j];
		}
	return 0;
}

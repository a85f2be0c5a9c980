/*
 * normal.c - the refinement's hot loop: one view's points through the
 * camera model and into the normal equations, by blocks of points laid
 * out as structure of arrays (design §4.16).
 *
 * model.c evaluates one point at a time through the general chain of
 * design §3; here the same chain is written for the models most
 * calibrations use (fp, and brown and rational with or without the thin
 * prism, not the tilt) as straight loops over the points of a block, which the
 * compiler turns into vector instructions.  The results are those of
 * cci_model_residual_v up to rounding; tests/test_model.c compares the two
 * on every model this file takes.
 *
 * On x86-64 the loops are also compiled for AVX2 and chosen at run time
 * (GCC's target_clones): the default build runs on any x86-64.  The
 * compiler does not contract a * b + c into a fused multiply-add in ISO
 * C mode, and no sum is reordered by the vector width, so every build
 * gives the same bits.
 */
#include <string.h>

#include "internal.h"
#include "model.h"
#include "normal.h"

/* Points per block: the arrays below fit the first-level cache. */
enum { KB = 16 };
enum { FX, SK, FY, CX, CY };

/* The helpers are inlined into each clone, so that they are compiled for
   its instruction set too (a helper left out of line is the default's). */
#if defined(__GNUC__)
#define HOT static inline __attribute__((always_inline))
#else
#define HOT static inline
#endif

int cci_normal_fast(const cci_model_view *mv)
{
	const cci_dist_desc *t = mv->d.desc;

	if (t->forward_ray != NULL)
		return 0;
	if (t->model == CC_DIST_FP)
		return 1;
	return (t->model == CC_DIST_BROWN || t->model == CC_DIST_RATIONAL) &&
	       !(mv->d.flags & CC_DIST_TILT);
}

/* One block: the model's quantities of each point, lane k. */
typedef struct {
	double P[3][KB];            /* the point in the view's frame */
	double ox[KB], oy[KB];      /* its observed pixel */
	double RP[3][KB], X[3][KB]; /* R P, and the camera point R P + t */
	double iz[KB], n0[KB], n1[KB];
	double xd0[KB], xd1[KB];    /* distorted normalised point */
	double a[KB], b[KB], d[KB], c[KB]; /* d xd / d n = [a b; d c] */
	double dk[2][CC_ND][KB];    /* d xd / d k, the model's nk columns */
	double dl[5][KB];           /* fp: d lambda / d k5, times -1 / lambda */
	double r0[KB], r1[KB];      /* residuals */
	double J[2][CC_NVIEW][KB];  /* the residuals' Jacobian rows */
} block;

/* The pose: R P + t, and the normalised point; 0 when every point of the
   block is in front of the camera. */
HOT int pose(const cci_model_view *mv, block *B, int nb)
{
	int bad = 0;

	for (int k = 0; k < nb; k++) {
		for (int i = 0; i < 3; i++) {
			B->RP[i][k] = mv->R[i][0] * B->P[0][k] +
			              mv->R[i][1] * B->P[1][k] +
			              mv->R[i][2] * B->P[2][k];
			B->X[i][k] = B->RP[i][k] + mv->t[i];
		}
		bad |= !(B->X[2][k] > 0);
	}
	if (bad)
		return -1;
	for (int k = 0; k < nb; k++) {
		B->iz[k] = 1 / B->X[2][k];
		B->n0[k] = B->X[0][k] * B->iz[k];
		B->n1[k] = B->X[1][k] * B->iz[k];
	}
	return 0;
}

/*
 * Brown's and the rational model's polynomial, and the thin prism
 * (radial.h), jac: dk too.  Called with constant rational and prism
 * (radial()), so that each case is a loop without branches.
 */
HOT int radial_loops(const cci_model_view *mv, block *B, int nb, int jac,
                     const int rational, const int prism)
{
	const double *k = mv->d.k;
	double k1 = k[CCI_K1], k2 = k[CCI_K2], k3 = k[CCI_K3];
	double p1 = k[CCI_P1], p2 = k[CCI_P2];
	double k4 = k[CCI_K4], k5 = k[CCI_K5], k6 = k[CCI_K6];
	double s1 = k[CCI_S1], s2 = k[CCI_S2], s3 = k[CCI_S3], s4 = k[CCI_S4];
	int bad = 0;
	double den[KB], rad[KB], r2v[KB];

	for (int q = 0; q < nb; q++) {
		double x = B->n0[q], y = B->n1[q], r2 = x * x + y * y;
		double ra = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
		double drad = k1 + r2 * (2 * k2 + 3 * r2 * k3), de = 1;
		if (rational) {
			double dden = k4 + r2 * (2 * k5 + 3 * r2 * k6);
			de = 1 + r2 * (k4 + r2 * (k5 + r2 * k6));
			bad |= de == 0;
			ra /= de;
			drad = (drad - ra * dden) / de;
		}
		B->xd0[q] = x * ra + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
		B->xd1[q] = y * ra + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
		B->a[q] = ra + 2 * x * x * drad + 2 * p1 * y + 6 * p2 * x;
		B->b[q] = 2 * x * y * drad + 2 * p1 * x + 2 * p2 * y;
		B->c[q] = ra + 2 * y * y * drad + 6 * p1 * y + 2 * p2 * x;
		B->d[q] = B->b[q];
		if (prism) {
			double gx = s1 + 2 * s2 * r2, gy = s3 + 2 * s4 * r2;
			B->xd0[q] += s1 * r2 + s2 * (r2 * r2);
			B->xd1[q] += s3 * r2 + s4 * (r2 * r2);
			B->a[q] += 2 * x * gx, B->b[q] += 2 * y * gx;
			B->d[q] += 2 * x * gy, B->c[q] += 2 * y * gy;
		}
		den[q] = de, rad[q] = ra, r2v[q] = r2;
	}
	if (bad)
		return -1;
	if (!jac)
		return 0;
	for (int q = 0; q < nb; q++) {
		double x = B->n0[q], y = B->n1[q], r2 = r2v[q];
		double r4 = r2 * r2, r6 = r4 * r2;
		double xi = rational ? x / den[q] : x, yi = rational ? y / den[q] : y;
		B->dk[0][CCI_P1][q] = 2 * x * y;
		B->dk[0][CCI_P2][q] = r2 + 2 * x * x;
		B->dk[1][CCI_P1][q] = r2 + 2 * y * y;
		B->dk[1][CCI_P2][q] = 2 * x * y;
		B->dk[0][CCI_K1][q] = xi * r2, B->dk[0][CCI_K2][q] = xi * r4;
		B->dk[0][CCI_K3][q] = xi * r6;
		B->dk[1][CCI_K1][q] = yi * r2, B->dk[1][CCI_K2][q] = yi * r4;
		B->dk[1][CCI_K3][q] = yi * r6;
	}
	if (rational && mv->d.nk > CCI_K6) /* -rad r2^j / den, j = 1, 2, 3 */
		for (int q = 0; q < nb; q++) {
			double r2 = r2v[q], g = -rad[q] / den[q] * r2;
			B->dk[0][CCI_K4][q] = B->n0[q] * g;
			B->dk[1][CCI_K4][q] = B->n1[q] * g;
			B->dk[0][CCI_K5][q] = B->n0[q] * (g * r2);
			B->dk[1][CCI_K5][q] = B->n1[q] * (g * r2);
			B->dk[0][CCI_K6][q] = B->n0[q] * (g * r2 * r2);
			B->dk[1][CCI_K6][q] = B->n1[q] * (g * r2 * r2);
		}
	for (int j = CCI_K4; !rational && j < mv->d.nk && j <= CCI_K6; j++)
		for (int q = 0; q < nb; q++)
			B->dk[0][j][q] = B->dk[1][j][q] = 0;
	if (prism)
		for (int q = 0; q < nb; q++) {
			double r2 = r2v[q];
			B->dk[0][CCI_S1][q] = r2, B->dk[0][CCI_S2][q] = r2 * r2;
			B->dk[0][CCI_S3][q] = B->dk[0][CCI_S4][q] = 0;
			B->dk[1][CCI_S1][q] = B->dk[1][CCI_S2][q] = 0;
			B->dk[1][CCI_S3][q] = r2, B->dk[1][CCI_S4][q] = r2 * r2;
		}
	return 0;
}

HOT int radial(const cci_model_view *mv, block *B, int nb, int jac)
{
	int rational = mv->d.desc->model == CC_DIST_RATIONAL;

	if (mv->d.flags & CC_DIST_THIN_PRISM)
		return rational ? radial_loops(mv, B, nb, jac, 1, 1)
		                : radial_loops(mv, B, nb, jac, 0, 1);
	return rational ? radial_loops(mv, B, nb, jac, 1, 0)
	                : radial_loops(mv, B, nb, jac, 0, 0);
}

/* The fp model (model.c's fp()): xd = n / lambda, lambda of the observed
   pixel's normalised radius, which moves with K; jac constant (fp()). */
HOT void fp_loop(const cci_model_view *mv, block *B, int nb,
                 const int jac)
{
	const double *kap = mv->d.k, *k5 = mv->k5;
	const double *K = &mv->K[0][0];

	double i0 = 1 / K[0], i4 = 1 / K[4];

	for (int q = 0; q < nb; q++) {
		double v = (B->oy[q] - K[5]) * i4;
		double u = (B->ox[q] - K[1] * v - K[2]) * i0;
		double d2 = u * u + v * v;
		double lam = 1 + d2 * (kap[0] + d2 * (kap[1] + d2 * kap[2]));
		double dlam = kap[0] + d2 * (2 * kap[1] + 3 * d2 * kap[2]);
		double il = 1 / lam, du[5], dv[5];
		B->xd0[q] = B->n0[q] * il;
		B->xd1[q] = B->n1[q] * il;
		B->a[q] = B->c[q] = il;
		B->b[q] = B->d[q] = 0;
		if (!jac)
			continue;
		/* d xd / d kappa_j = -xd / lambda d2^(j + 1) */
		B->dk[0][0][q] = -B->xd0[q] * il * d2;
		B->dk[1][0][q] = -B->xd1[q] * il * d2;
		B->dk[0][1][q] = -B->xd0[q] * il * d2 * d2;
		B->dk[1][1][q] = -B->xd1[q] * il * d2 * d2;
		B->dk[0][2][q] = -B->xd0[q] * il * d2 * d2 * d2;
		B->dk[1][2][q] = -B->xd1[q] * il * d2 * d2 * d2;
		dv[FX] = dv[SK] = dv[CX] = 0;
		dv[FY] = -v / k5[FY];
		dv[CY] = -1 / k5[FY];
		du[FX] = -u / k5[FX];
		du[SK] = -v / k5[FX];
		du[CX] = -1 / k5[FX];
		du[FY] = -k5[SK] / k5[FX] * dv[FY];
		du[CY] = -k5[SK] / k5[FX] * dv[CY];
		for (int j = 0; j < 5; j++) /* d lambda / d k5, over -lambda */
			B->dl[j][q] = -il * (dlam * 2 * (u * du[j] + v * dv[j]));
	}
}

HOT void fp(const cci_model_view *mv, block *B, int nb, int jac)
{
	if (jac)
		fp_loop(mv, B, nb, 1);
	else
		fp_loop(mv, B, nb, 0);
}

/*
 * Row i of the Jacobian (i, isfp constant: chain()): minus d pixel_i by
 * the intrinsics (K's own entries and, for fp, through lambda), the
 * distortion and, through d Xc = -[R P]x Jl dw + dt, the pose (model.c's
 * jacobian()).  Separate loops, each without branches.
 */
HOT void row(const cci_model_view *mv, block *B, int nb, const int i,
             const int isfp)
{
	const double *k5 = mv->k5;
	const double (*dk5)[3] = mv->dk5;
	const double (*Jl)[3] = mv->Jl;
	double e0 = i == 0 ? k5[FX] : 0, e1 = i == 0 ? k5[SK] : k5[FY];
	double (*J)[KB] = B->J[i];

	for (int q = 0; q < nb; q++) {
		double g[5] = { i == 0 ? B->xd0[q] : 0, i == 0 ? B->xd1[q] : 0,
		                i == 1 ? B->xd1[q] : 0, i == 0, i == 1 };
		if (isfp) {
			double s = e0 * B->xd0[q] + e1 * B->xd1[q];
			for (int j = 0; j < 5; j++)
				g[j] += s * B->dl[j][q];
		}
		J[CC_J_IN + 0][q] = -(g[FX] * dk5[FX][0] + g[SK] * dk5[SK][0]);
		J[CC_J_IN + 1][q] = -(g[FY] * dk5[FY][1]);
		J[CC_J_IN + 2][q] = -(g[SK] * dk5[SK][2] + g[FY] * dk5[FY][2]);
		J[CC_J_IN + 3][q] = -g[CX];
		J[CC_J_IN + 4][q] = -g[CY];
	}
	for (int j = 0; j < mv->d.nk; j++)
		for (int q = 0; q < nb; q++)
			J[CC_J_DIST + j][q] = -(e0 * B->dk[0][j][q] +
			                        e1 * B->dk[1][j][q]);
	for (int q = 0; q < nb; q++) {
		double dn0 = e0 * B->a[q] + e1 * B->d[q];
		double dn1 = e0 * B->b[q] + e1 * B->c[q];
		double v0 = dn0 * B->iz[q], v1 = dn1 * B->iz[q];
		double v2 = -(dn0 * B->X[0][q] + dn1 * B->X[1][q]) * B->iz[q] *
		            B->iz[q];
		double u0 = B->RP[1][q] * v2 - B->RP[2][q] * v1;
		double u1 = B->RP[2][q] * v0 - B->RP[0][q] * v2;
		double u2 = B->RP[0][q] * v1 - B->RP[1][q] * v0;
		for (int j = 0; j < 3; j++)
			J[CC_J_POSE + j][q] = -(u0 * Jl[0][j] + u1 * Jl[1][j] +
			                        u2 * Jl[2][j]);
		J[CC_J_POSE + 3][q] = -v0;
		J[CC_J_POSE + 4][q] = -v1;
		J[CC_J_POSE + 5][q] = -v2;
	}
}

/* The pixel, the residuals and (jac) the Jacobian rows of the block. */
HOT void chain(const cci_model_view *mv, block *B, int nb, int jac)
{
	const double *k5 = mv->k5;

	for (int q = 0; q < nb; q++) {
		B->r0[q] = B->ox[q] - (k5[FX] * B->xd0[q] + k5[SK] * B->xd1[q] +
		                       k5[CX]);
		B->r1[q] = B->oy[q] - (k5[FY] * B->xd1[q] + k5[CY]);
	}
	if (!jac)
		return;
	if (mv->d.desc->model == CC_DIST_FP) {
		row(mv, B, nb, 0, 1);
		row(mv, B, nb, 1, 1);
	} else {
		row(mv, B, nb, 0, 0);
		row(mv, B, nb, 1, 0);
	}
}

/*
 * The block's points into A and g over the columns col (model.c's
 * layout).  Each point's two rows are gathered into rows of F0, F1 (zero
 * past m); A's upper triangle is formed by tiles of 4 rows x nj <= 4
 * columns (the last group of columns may be short), each summing the
 * block's points in registers before it is added to A.  Entries below
 * the diagonal of the diagonal tiles are scratch.
 */
HOT void tile(double (*F0)[32], double (*F1)[32], int nb, int a0, int b0,
              const int nj, int lda, double *Ab)
{
	double t[4][4] = { { 0 } };

	for (int q = 0; q < nb; q++)
		for (int jb = 0; jb < nj; jb++) {
			double u = F0[q][b0 + jb], w = F1[q][b0 + jb];
			for (int ja = 0; ja < 4; ja++)
				t[jb][ja] += F0[q][a0 + ja] * u + F1[q][a0 + ja] * w;
		}
	for (int jb = 0; jb < nj; jb++)
		for (int ja = 0; ja < 4; ja++)
			Ab[a0 + ja + (size_t)lda * jb] += t[jb][ja];
}

HOT void accumulate(const block *B, int nb, int m, const int *col,
                    int lda, double *A, double *g)
{
	double F0[KB][32], F1[KB][32];
	int m4 = (m + 3) & ~3;

	for (int q = 0; q < nb; q++) {
		for (int a = 0; a < m; a++) {
			F0[q][a] = B->J[0][col[a]][q];
			F1[q][a] = B->J[1][col[a]][q];
		}
		for (int a = m; a < m4; a++)
			F0[q][a] = F1[q][a] = 0;
	}
	for (int b0 = 0; b0 < m4; b0 += 4) {
		double s[4] = { 0, 0, 0, 0 };
		for (int q = 0; q < nb; q++)
			for (int j = 0; j < 4; j++)
				s[j] += F0[q][b0 + j] * B->r0[q] + F1[q][b0 + j] * B->r1[q];
		for (int j = 0; j < 4 && b0 + j < m; j++)
			g[b0 + j] += s[j];
	}
	for (int b0 = 0; b0 < m4; b0 += 4)
		for (int a0 = 0; a0 <= b0; a0 += 4)
			switch (m - b0 < 4 ? m - b0 : 4) { /* the columns in A */
			case 1: tile(F0, F1, nb, a0, b0, 1, lda, A + (size_t)lda * b0); break;
			case 2: tile(F0, F1, nb, a0, b0, 2, lda, A + (size_t)lda * b0); break;
			case 3: tile(F0, F1, nb, a0, b0, 3, lda, A + (size_t)lda * b0); break;
			default: tile(F0, F1, nb, a0, b0, 4, lda, A + (size_t)lda * b0);
			}
}

/* Point p into lane q of the block: in the view's frame, P' = s (P - c). */
HOT void load(const cci_model_view *mv, block *B, int q, const cc_corr *p)
{
	B->P[0][q] = mv->s * (p->X - mv->c[0]);
	B->P[1][q] = mv->s * (p->Y - mv->c[1]);
	B->P[2][q] = mv->s * (p->Z - mv->c[2]);
	B->ox[q] = p->x;
	B->oy[q] = p->y;
}

/* The block's nb points through the model: residuals and (jac) the
   Jacobian rows; -1 when one leaves the model's domain. */
HOT int evaluate(const cci_model_view *mv, block *B, int nb, int jac)
{
	if (pose(mv, B, nb) != 0)
		return -1;
	if (mv->d.desc->model == CC_DIST_FP)
		fp(mv, B, nb, jac);
	else if (radial(mv, B, nb, jac) != 0)
		return -1;
	chain(mv, B, nb, jac);
	return 0;
}

CCI_CLONES
int cci_normal_view(const cci_model_view *mv, const cc_corr *pts,
                    const unsigned char *mask, size_t n, int m,
                    const int *col, int lda, double *A, double *g,
                    double *cost)
{
	block B;
	size_t i = 0;

	while (i < n) {
		int nb = 0;
		for (; i < n && nb < KB; i++)
			if (mask == NULL || mask[i])
				load(mv, &B, nb++, &pts[i]);
		if (nb == 0)
			break;
		if (evaluate(mv, &B, nb, A != NULL) != 0)
			return -1;
		for (int q = 0; q < nb; q++)
			*cost += B.r0[q] * B.r0[q] + B.r1[q] * B.r1[q];
		if (A != NULL)
			accumulate(&B, nb, m, col, lda, A, g);
	}
	return 0;
}

CCI_CLONES
int cci_normal_residuals(const cci_model_view *mv, const cc_corr *pts,
                         size_t n, double *r)
{
	block B;

	for (size_t i = 0; i < n; i += KB) {
		int nb = n - i < KB ? (int)(n - i) : KB;
		for (int q = 0; q < nb; q++)
			load(mv, &B, q, &pts[i + (size_t)q]);
		if (evaluate(mv, &B, nb, 0) != 0)
			return -1;
		for (int q = 0; q < nb; q++) {
			r[2 * (i + (size_t)q)] = B.r0[q];
			r[2 * (i + (size_t)q) + 1] = B.r1[q];
		}
	}
	return 0;
}

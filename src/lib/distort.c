/*
 * distort.c - the table of lens models (distort.h) and the public
 * distortion API of camcal.h: names, coefficient slots, the slots the
 * options free, distortion and its inverse for one point, the fold.
 *
 * The models themselves: radial.c (brown, rational, thin prism, tilt),
 * fisheye.c (Kannala-Brandt); the chapter's fp model and the pinhole's
 * "none" are short enough to live here.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "distort.h"
#include "poly.h"

/* The models' maps (radial.c, fisheye.c). */
int cci_radial_forward(const cci_dist *d, const double n[2], double xd[2],
                       double dn[2][2], double dk[2][CC_ND]);
int cci_radial_inverse(const cci_dist *d, const double xd[2], double ray[3]);
void cci_radial_tilt(double tx, double ty, cci_dist *d);
double cci_radial_fold(const cci_dist *d);
int cci_fisheye_forward(const cci_dist *d, const double X[3], double xd[2],
                        double dX[2][3], double dk[2][CC_ND]);
int cci_fisheye_inverse(const cci_dist *d, const double xd[2],
                        double ray[3]);
double cci_fisheye_fold(const double *k);

/* ------------------------------------------------------------------ */
/* none and fp                                                         */

static int none_forward(const cci_dist *d, const double n[2], double xd[2],
                        double dn[2][2], double dk[2][CC_ND])
{
	(void)d, (void)dk;
	xd[0] = n[0], xd[1] = n[1];
	if (dn != NULL)
		dn[0][0] = dn[1][1] = 1, dn[0][1] = dn[1][0] = 0;
	return 0;
}

static int none_inverse(const cci_dist *d, const double xd[2], double ray[3])
{
	(void)d;
	ray[0] = xd[0], ray[1] = xd[1], ray[2] = 1;
	return 0;
}

int cci_fp_undistort_radius(const double kappa[3], double r_ideal,
                            double *r_d)
{
	double r = r_ideal;

	for (int it = 0; it < 100; it++) {
		double r2 = r * r;
		double f = r * (1 + r2 * (kappa[0] + r2 * (kappa[1] +
		                r2 * kappa[2]))) - r_ideal;
		double df = 1 + r2 * (3 * kappa[0] + r2 * (5 * kappa[1] +
		                7 * r2 * kappa[2]));
		double step;
		if (!(df > 0))
			return -1;
		step = f / df;
		r -= step;
		if (!(r >= 0) || !isfinite(r))
			return -1;
		if (fabs(step) <= 1e-15 * (r + 1e-300)) {
			*r_d = r;
			return 0;
		}
	}
	return -1;
}

/*
 * fp projects a new point by solving lambda(r_d^2) r_d = |n| (design
 * §3.3); the refinement does not use this (its lambda comes from the
 * observed pixel, model.c).  The Jacobians are those of the projection
 * (design §4.13): xd = q n with q = r_d / |n|, and by the implicit
 * function g(r_d) = r_d lambda(r_d^2) - |n| = 0, d r_d / d|n| = 1 / g',
 * d r_d / d kappa_j = -r_d^(2j+1) / g' (j = 1..3).
 */
static int fp_forward(const cci_dist *d, const double n[2], double xd[2],
                      double dn[2][2], double dk[2][CC_ND])
{
	double ri = hypot(n[0], n[1]), rd = 0, q = 1, dq = 0, g1 = 1;

	if (ri > 0) {
		double r2;
		if (cci_fp_undistort_radius(d->k, ri, &rd) != 0)
			return -1;
		r2 = rd * rd;
		g1 = 1 + r2 * (3 * d->k[0] + r2 * (5 * d->k[1] +
		                                    7 * r2 * d->k[2]));
		q = rd / ri;
		dq = (1 / g1 - q) / ri; /* d q / d|n| */
	}
	xd[0] = n[0] * q, xd[1] = n[1] * q;
	if (dn != NULL)
		for (int i = 0; i < 2; i++)
			for (int j = 0; j < 2; j++)
				dn[i][j] = (i == j) * q +
				           (ri > 0 ? n[i] * dq * n[j] / ri : 0);
	if (dk != NULL)
		for (int i = 0; i < 2; i++) {
			double u = ri > 0 ? n[i] / ri : 0, rp = rd;
			for (int j = 0; j < 3; j++) {
				rp *= rd * rd;
				dk[i][j] = -u * rp / g1;
			}
		}
	return 0;
}

/* The distorted radius where r lambda(r^2) folds (the ray's limit). */
static double fp_fold_distorted(const double *k)
{
	double q[4] = { 1, 3 * k[0], 5 * k[1], 7 * k[2] };
	double s = cci_poly_first_positive(q, 3);

	return s == HUGE_VAL ? HUGE_VAL : sqrt(s);
}

/* The ideal point is lambda times the distorted one: explicit. */
static int fp_inverse(const cci_dist *d, const double xd[2], double ray[3])
{
	const double *k = d->k;
	double d2 = xd[0] * xd[0] + xd[1] * xd[1];
	double lam = 1 + d2 * (k[0] + d2 * (k[1] + d2 * k[2]));

	if (!(sqrt(d2) < fp_fold_distorted(k)) || !isfinite(lam))
		return -1;
	ray[0] = lam * xd[0], ray[1] = lam * xd[1], ray[2] = 1;
	if (!isfinite(ray[0]) || !isfinite(ray[1])) /* far out: lam > 0 */
		ray[0] = xd[0], ray[1] = xd[1], ray[2] = 1 / lam;
	return 0;
}

/* ------------------------------------------------------------------ */
/* The table                                                           */

static const char *const fp_names[] = { "kappa1", "kappa2", "kappa3" };
static const char *const cv_names[] = { "k1", "k2", "p1", "p2", "k3", "k4",
                                        "k5", "k6", "s1", "s2", "s3", "s4",
                                        "tau_x", "tau_y" };
static const char *const fe_names[] = { "k1", "k2", "k3", "k4" };

#define SLOT(j) (1u << (j))
#define TANGENTIAL (SLOT(CCI_P1) | SLOT(CCI_P2))

static const cci_dist_desc table[] = {
	{ CC_DIST_NONE, "none", NULL, 0, 0, 0, 0, NULL, 3, 2, 0,
	  { 0, 0, 0, 0 }, 0, 0, none_forward, NULL, none_inverse },
	{ CC_DIST_FP, "fp", NULL, 0, 0, 0, 3, fp_names, 3, 2, 0,
	  { SLOT(0), SLOT(1), SLOT(2), 0 }, 0, 0, fp_forward, NULL,
	  fp_inverse },
	{ CC_DIST_BROWN, "brown", "plumb_bob", 0, 5, 1, 14, cv_names, 3, 2, 0,
	  { SLOT(CCI_K1), SLOT(CCI_K2), SLOT(CCI_K3), 0 }, TANGENTIAL,
	  SLOT(CCI_K4) | SLOT(CCI_K5) | SLOT(CCI_K6), cci_radial_forward, NULL,
	  cci_radial_inverse },
	{ CC_DIST_RATIONAL, "rational", "rational_polynomial", 0, 8, 1, 14,
	  cv_names, 3, 3, 1,
	  { SLOT(CCI_K1) | SLOT(CCI_K4), SLOT(CCI_K2) | SLOT(CCI_K5),
	    SLOT(CCI_K3) | SLOT(CCI_K6), 0 }, TANGENTIAL, 0,
	  cci_radial_forward, NULL, cci_radial_inverse },
	{ CC_DIST_FISHEYE, "fisheye", "equidistant", 1, 4, 0, 4, fe_names, 4, 4,
	  0, { SLOT(0), SLOT(1), SLOT(2), SLOT(3) }, 0, 0, NULL,
	  cci_fisheye_forward, cci_fisheye_inverse },
};

const cci_dist_desc *cci_dist_desc_of(cc_dist_model m)
{
	for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
		if (table[i].model == m)
			return &table[i];
	return NULL;
}

static int count(const cci_dist_desc *t, unsigned flags, int nrad)
{
	if (t->model == CC_DIST_FP)
		return nrad < 0 ? 0 : nrad > 3 ? 3 : nrad;
	if (t->extras && (flags & CC_DIST_TILT))
		return 14;
	if (t->extras && (flags & CC_DIST_THIN_PRISM))
		return 12;
	return t->nbase;
}

int cci_dist_prepare(cc_dist_model m, unsigned flags, const double *k,
                     cci_dist *d)
{
	const cci_dist_desc *t = cci_dist_desc_of(m);

	if (t == NULL)
		return -1;
	d->desc = t;
	d->flags = t->extras ? flags & (CC_DIST_THIN_PRISM | CC_DIST_TILT) : 0;
	d->nk = count(t, d->flags, 3);
	memcpy(d->k, k, sizeof d->k);
	d->fold = m == CC_DIST_FISHEYE ? cci_fisheye_fold(k) : HUGE_VAL;
	if (d->flags & CC_DIST_TILT)
		cci_radial_tilt(k[CCI_TX], k[CCI_TY], d);
	return 0;
}

int cci_dist_prepare_of(const cc_distortion *cd, cci_dist *d)
{
	return cci_dist_prepare(cd->model, cd->flags, cd->k, d);
}

int cci_dist_forward_X(const cci_dist *d, const double X[3], double xd[2])
{
	double n[2];

	if (d->desc->forward_ray != NULL)
		return d->desc->forward_ray(d, X, xd, NULL, NULL);
	if (!(X[2] > 0))
		return -1;
	n[0] = X[0] / X[2];
	n[1] = X[1] / X[2];
	return d->desc->forward_n(d, n, xd, NULL, NULL);
}

unsigned cci_dist_free_slots(const cc_calib_opts *o)
{
	const cci_dist_desc *t = cci_dist_desc_of(o->dist);
	unsigned m = 0;

	if (t == NULL)
		return 0;
	for (int i = 0; i < o->nrad && i < t->max_radial; i++)
		m |= t->radial[i];
	if (o->tangential)
		m |= t->tangential;
	if (t->extras && (o->dist_flags & CC_DIST_THIN_PRISM))
		m |= CCI_PRISM_SLOTS;
	if (t->extras && (o->dist_flags & CC_DIST_TILT))
		m |= CCI_TILT_SLOTS;
	return m & ~o->dist_fix & ~t->fixed;
}

void cci_dist_terms_in_use(cc_distortion *d)
{
	const cci_dist_desc *t = cci_dist_desc_of(d->model);
	int n = cc_dist_count(d);

	d->nrad = d->tangential = 0;
	if (t == NULL)
		return;
	for (int i = 0; i < t->max_radial; i++)
		for (int j = 0; j < n; j++)
			if ((t->radial[i] >> j & 1) && d->k[j] != 0)
				d->nrad = i + 1;
	for (int j = 0; j < n; j++)
		if ((t->tangential >> j & 1) && d->k[j] != 0)
			d->tangential = 1;
}

/* ------------------------------------------------------------------ */
/* Public API                                                          */

const char *cc_dist_name(cc_dist_model m)
{
	const cci_dist_desc *t = cci_dist_desc_of(m);

	return t != NULL ? t->name : NULL;
}

cc_status cc_dist_parse(const char *s, cc_dist_model *m)
{
	for (size_t i = 0; s != NULL && i < sizeof table / sizeof table[0]; i++)
		if (strcmp(s, table[i].name) == 0) {
			*m = table[i].model;
			return CC_OK;
		}
	return CC_ERR_INVAL;
}

int cc_dist_count(const cc_distortion *d)
{
	const cci_dist_desc *t = cci_dist_desc_of(d->model);

	return t != NULL ? count(t, d->flags, d->nrad) : 0;
}

const char *cc_dist_coef_name(cc_dist_model m, int j)
{
	const cci_dist_desc *t = cci_dist_desc_of(m);

	return t != NULL && j >= 0 && j < t->nslots ? t->names[j] : NULL;
}

int cc_dist_coef_index(cc_dist_model m, const char *name)
{
	const cci_dist_desc *t = cci_dist_desc_of(m);

	for (int j = 0; t != NULL && name != NULL && j < t->nslots; j++)
		if (strcmp(name, t->names[j]) == 0)
			return j;
	return -1;
}

cc_status cc_distort_ray(const cc_distortion *cd, const double X[3],
                         double xd[2])
{
	cci_dist d;

	if (cd == NULL || cci_dist_prepare_of(cd, &d) != 0)
		return CC_ERR_INVAL;
	/* a map that overflows (brown at |x| = 1e200) is outside the domain,
	   never a CC_OK with NaN */
	return cci_dist_forward_X(&d, X, xd) == 0 && isfinite(xd[0]) &&
	       isfinite(xd[1]) ? CC_OK : CC_ERR_NUMERIC;
}

cc_status cc_distort(const cc_distortion *cd, const double xn[2],
                     double xd[2])
{
	double X[3] = { xn[0], xn[1], 1 };

	return cc_distort_ray(cd, X, xd);
}

/* The ray of xd, as the model's inverse gives it (not normalised). */
static cc_status inverse(const cc_distortion *cd, const double xd[2],
                         double ray[3])
{
	cci_dist d;

	if (cd == NULL || cci_dist_prepare_of(cd, &d) != 0)
		return CC_ERR_INVAL;
	if (!isfinite(xd[0]) || !isfinite(xd[1]))
		return CC_ERR_NUMERIC;
	return d.desc->inverse(&d, xd, ray) == 0 ? CC_OK : CC_ERR_NUMERIC;
}

cc_status cc_undistort(const cc_distortion *cd, const double xd[2],
                       double xn[2])
{
	double ray[3];
	cc_status s = inverse(cd, xd, ray);

	if (s != CC_OK)
		return s;
	if (!(ray[2] > 0))
		return CC_ERR_NUMERIC; /* a fisheye ray at or past 90 degrees */
	xn[0] = ray[0] / ray[2];
	xn[1] = ray[1] / ray[2];
	return CC_OK;
}

cc_status cc_undistort_ray(const cc_distortion *cd, const double xd[2],
                           double ray[3])
{
	cc_status s = inverse(cd, xd, ray);
	double n;

	if (s != CC_OK)
		return s;
	/* a pinhole's ray (x_d, 1) of a pixel at 1e155 would overflow the
	   squares, and the ray come out 0 */
	n = cci_norm3(ray);
	if (!(n > 0) || !isfinite(n))
		return CC_ERR_NUMERIC;
	for (int i = 0; i < 3; i++)
		ray[i] /= n;
	return CC_OK;
}

cc_status cc_dist_fold(const cc_distortion *cd, double *limit)
{
	cci_dist d;

	if (cd == NULL || cci_dist_prepare_of(cd, &d) != 0)
		return CC_ERR_INVAL;
	switch (cd->model) {
	case CC_DIST_FISHEYE:
		*limit = d.fold;
		break;
	case CC_DIST_FP: {
		double k[3] = { d.k[0], d.k[1], d.k[2] };
		double r = fp_fold_distorted(k), r2 = r * r;
		*limit = r == HUGE_VAL ? HUGE_VAL
		       : r * (1 + r2 * (k[0] + r2 * (k[1] + r2 * k[2])));
		break;
	}
	case CC_DIST_BROWN:
	case CC_DIST_RATIONAL:
		*limit = cci_radial_fold(&d);
		break;
	default:
		*limit = HUGE_VAL;
	}
	return CC_OK;
}

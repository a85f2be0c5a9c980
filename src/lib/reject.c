/*
 * reject.c - the robust scale of a fit's errors and the rejection loop
 * (design §8), one copy for single-view and joint calibration.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "robust.h"

int cci_cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

double cci_robust_scale(double *e, size_t n)
{
	/*
	 * For isotropic Gaussian noise of sigma per coordinate a point's error
	 * is Rayleigh: median sigma sqrt(2 ln 2), RMS sigma sqrt 2.  So the
	 * RMS is sqrt(2) / sqrt(2 ln 2) = 1.2011 times the median, a figure
	 * the outliers cannot inflate until they are half the points.
	 */
	if (n == 0)
		return 0;
	qsort(e, n, sizeof *e, cci_cmp_double);
	return 1.2011224087864498 * e[n / 2];
}

/*
 * The RMS point error of isotropic Gaussian noise whose errors, cut at
 * T, have median med (design §8.2).  The kept points of a rejection pass
 * are such a cut sample, and their plain median scale shrinks with the cut:
 * K = 1.2 kept 11 of 200 clean points after a few passes.  With
 * F(r) = 1 - exp(-u r^2) (u = 1 / (2 sigma^2)) the cut median solves
 * F(med) = F(T) / 2; without a cut (T far out) u = ln 2 / med^2, the
 * 1.2011 x median of cci_robust_scale.  T is the threshold that chose
 * the kept points; when it is below sqrt(2) med the cut sample is no
 * Gaussian's and the plain figure is kept.
 */
static double cut_scale(double med, double T)
{
	double lo, hi;

	if (!(med > 0) || !(T > sqrt(2) * med * (1 + 1e-9)))
		return 1.2011224087864498 * med;
	/* g(u) = 2 (1 - exp(-u med^2)) - (1 - exp(-u T^2)): < 0 near 0,
	   -> 1 at infinity, one root */
	lo = 1e-3 * log(2) / (med * med), hi = log(2) / (med * med);
	for (int it = 0; it < 200; it++) {
		double u = sqrt(lo * hi);
		double g = 2 * -expm1(-u * med * med) - -expm1(-u * T * T);
		if (g < 0)
			lo = u;
		else
			hi = u;
		if (hi - lo <= 1e-12 * hi)
			break;
	}
	return sqrt(1 / sqrt(lo * hi)); /* RMS = sigma sqrt 2 = 1 / sqrt u */
}

int cci_reject_judge(cci_reject *r, const double *e, double *tmp)
{
	double thr = r->thr;
	int changed = 0;

	if (r->k > 0) {
		size_t m = 0;
		double med;
		for (size_t i = 0; i < r->n; i++)
			if (r->mask[i])
				tmp[m++] = e[i];
		med = cci_robust_scale(tmp, m) / 1.2011224087864498;
		thr = r->k * fmax(r->cut > 0 ? cut_scale(med, r->cut)
		                             : 1.2011224087864498 * med,
		                  CCI_SCALE_FLOOR);
		r->cut = thr;
	}
	for (size_t i = 0; i < r->n; i++) {
		unsigned char in = e[i] <= thr;
		changed |= in != r->mask[i];
		r->mask[i] = in;
	}
	return changed;
}

cc_status cci_reject_run(cci_reject *r, int *passes, cc_error *err)
{
	size_t n = r->n;
	double *e = malloc((2 * n + 1) * sizeof *e);
	unsigned char *last = malloc(n + 1);
	cc_status s = CC_OK;
	int pass, settled = 0;
	size_t w0 = err != NULL ? strnlen(err->warn, sizeof err->warn) : 0;

	if (e == NULL || last == NULL) {
		free(e);
		free(last);
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	}
	/* each pass judges every point: a rejected point may come back */
	for (pass = 0; pass < CCI_REJECT_PASSES && !settled; pass++) {
		/* the warnings are the kept fit's, not an earlier pass's */
		if (err != NULL && w0 < sizeof err->warn)
			err->warn[w0] = '\0';
		s = r->fit(r->ctx, r->mask, err);
		if (s != CC_OK && s != CC_ERR_NOCONV)
			break;
		memcpy(last, r->mask, n);
		r->errors(r->ctx, e);
		settled = !cci_reject_judge(r, e, e + n);
		/*
		 * A pass whose set the judge then changes need not converge:
		 * its camera only ranks the points (the first set, judged on
		 * an outlier-laden linear fit, can be far from the kept one).
		 * The camera of the set that settles must converge.
		 */
		if (s == CC_ERR_NOCONV) {
			if (settled || pass + 1 == CCI_REJECT_PASSES)
				break;
			s = CC_OK;
		}
	}
	if (s == CC_OK && r->k > 0 && r->k < 2)
		cci_warn(err, "rejecting beyond %g times the robust scale drops "
		         "clean points too (of Gaussian noise only %.0f%% fall "
		         "within it), and the sigma shrink with them: use K of 2 "
		         "or more", r->k, 100 * -expm1(-r->k * r->k));
	if (s == CC_OK && !settled) {
		memcpy(r->mask, last, n); /* the set the last fit was made on */
		cci_warn(err, "outlier rejection did not settle in %d passes: "
		         "the last fitted set is kept", CCI_REJECT_PASSES);
	}
	if (passes != NULL)
		*passes = pass;
	free(e);
	free(last);
	return s;
}

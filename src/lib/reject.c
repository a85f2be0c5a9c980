/*
 * reject.c - the robust scale of a fit's errors and the rejection loop
 * (design §8), one copy for single-view and joint calibration.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "robust.h"

static int cmp_double(const void *a, const void *b)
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
	qsort(e, n, sizeof *e, cmp_double);
	return 1.2011224087864498 * e[n / 2];
}

int cci_reject_judge(const cci_reject *r, const double *e, double *tmp)
{
	double thr = r->thr;
	int changed = 0;

	if (r->k > 0) {
		size_t m = 0;
		for (size_t i = 0; i < r->n; i++)
			if (r->mask[i])
				tmp[m++] = e[i];
		thr = r->k * fmax(cci_robust_scale(tmp, m), CCI_SCALE_FLOOR);
	}
	for (size_t i = 0; i < r->n; i++) {
		unsigned char in = e[i] <= thr;
		changed |= in != r->mask[i];
		r->mask[i] = in;
	}
	return changed;
}

cc_status cci_reject_run(const cci_reject *r, int *passes, cc_error *err)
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
		if ((s = r->fit(r->ctx, r->mask, err)) != CC_OK)
			break;
		memcpy(last, r->mask, n);
		r->errors(r->ctx, e);
		settled = !cci_reject_judge(r, e, e + n);
	}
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

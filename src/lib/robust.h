/*
 * robust.h - outliers (design §8): RANSAC over 6-point DLT samples
 * (ransac.c), and the robust scale and the rejection loop that single-view
 * and joint calibration share (reject.c).  Internal.
 */
#ifndef CCI_ROBUST_H
#define CCI_ROBUST_H

#include "camcal.h"

/* The most samples RANSAC draws, whatever the inlier fraction. */
#define CC_RANSAC_MAX 20000

/* The most fit-and-judge passes of the rejection loop. */
#define CCI_REJECT_PASSES 50

/*
 * The least robust scale the rejection uses, pixels: noise-free data
 * (CAD models, synthetic rigs) have errors of ~1e-13 px, and K times that
 * would reject points for their rounding (design §8.2).
 */
#define CCI_SCALE_FLOOR 1e-6

/*
 * RANSAC's sequential test (design §8.4): a model that would raise the
 * best consensus, to at least CCI_SPRT_EPS_MIN of the points, is dropped
 * with probability at most 1/CCI_SPRT_A (Wald's threshold A).  Matas and
 * Chum choose A for speed (65-450 here); the test costs a fraction of a
 * sample's DLT, so A is chosen for the result instead.
 */
#define CCI_SPRT_A 1e3
#define CCI_SPRT_EPS_MIN 0.03

/* RANSAC's parameters. */
typedef struct {
	unsigned long seed; /* the samples' generator (and the test's) */
	double thr;         /* inlier threshold, pixels */
	int full;           /* 1: no test, every sample scored on every
	                       point: the algorithm before the test, kept as
	                       the reference the tests compare with */
	/* cc_calib_opts.progress and its context (may be NULL) */
	void (*progress)(void *ctx, long done, long total);
	void *progress_ctx;
} cci_ransac_par;

/* What a run did. */
typedef struct {
	long samples; /* drawn (fit.ransac_iterations) */
	long scored;  /* kept by the test and scored on the points */
	long checks;  /* point errors evaluated: test, scoring and mask */
	double delta; /* the test's last estimate of a bad model's fraction */
} cci_ransac_stats;

/*
 * RANSAC over 6-point DLT samples with a sequential test before scoring
 * (design §8.4), deterministic for a seed: mask (n bytes) gets 1 for the
 * points within thr pixels of the best sample's projection.
 * CC_ERR_DEGENERATE when no sample fits 6 points.  st is always filled.
 */
cc_status cci_ransac(const cc_corr *pts, size_t n, const cci_ransac_par *par,
                     unsigned char *mask, cci_ransac_stats *st,
                     cc_error *err);

/* qsort's order of doubles, ascending. */
int cci_cmp_double(const void *a, const void *b);

/*
 * The RMS point error implied by the median of e[0..n) (reordered):
 * 1.2011 x the median for isotropic Gaussian noise (design §8).
 */
double cci_robust_scale(double *e, size_t n);

/*
 * The rejection loop: fit the kept points, judge every point against the
 * fit, keep those within the threshold, until the kept set stops changing.
 * The threshold is k times the robust scale of the kept points' errors, or
 * thr pixels when k is 0 (after RANSAC).
 */
typedef struct {
	size_t n;            /* points, over all views */
	unsigned char *mask; /* n bytes: in the first kept set, out the last */
	double k, thr;
	/* fit the points of mask; the returned status stops the loop */
	cc_status (*fit)(void *ctx, unsigned char *mask, cc_error *err);
	/* every point's error under the last fit (HUGE_VAL: not projected) */
	void (*errors)(void *ctx, double *e);
	void *ctx;
	double cut;          /* the last judgement's threshold (0: none yet) */
} cci_reject;

/*
 * Run the loop, at most CCI_REJECT_PASSES fits.  When it does not settle
 * the set of the last fit is kept (mask and fit agree) and a warning says
 * so.  *passes (may be NULL) receives the number of fits.
 */
cc_status cci_reject_run(cci_reject *r, int *passes, cc_error *err);

/* Judge every point once: mask = e <= threshold.  1 when mask changed. */
int cci_reject_judge(cci_reject *r, const double *e, double *tmp);

#endif

/*
 * robust.h - RANSAC and robust scale for calib.c.  Internal.
 */
#ifndef CC_ROBUST_H
#define CC_ROBUST_H

#include "camcal.h"

/* The most samples RANSAC draws, whatever the inlier fraction. */
#define CC_RANSAC_MAX 20000

/*
 * RANSAC over 6-point DLT samples (deterministic for a seed): mask gets 1
 * for the points within thr pixels of the best sample's projection.
 */
cc_status cc_ransac(const cc_corr *pts, size_t n, unsigned long seed,
                    double thr, unsigned char *mask, int *iterations,
                    cc_error *err);

/* The RMS point error implied by the median of e[0..n) (reordered). */
double cc_robust_scale(double *e, size_t n);

#endif

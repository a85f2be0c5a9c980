/*
 * refine.h - the nonlinear refinement (1.33) over one or more views of
 * one camera: shared intrinsics and distortion, one pose per view.
 * Internal: used by calib.c.
 */
#ifndef CC_REFINE_H
#define CC_REFINE_H

#include "camcal.h"

typedef struct {
	const cc_corr *pts;
	size_t n;
	const unsigned char *mask; /* NULL, or n bytes: 0 = leave out */
	cc_camera *cam;            /* in: the starting pose; out: refined */
} cci_view;

typedef struct {
	cc_lm_info lm;
	double sigma[CC_P_COUNT]; /* 1 sigma; < 0 for fixed parameters */
	double sigma_fy;
	double sigma_hat;         /* per-coordinate, pixels */
	cc_covariance cov;        /* what the camera file keeps (§4.13) */
	int nfree;
	size_t used;              /* points used, over all views */
	double warp[2];           /* the board's warp (o->warp_extent set) */
	double warp_sigma[2];     /* its 1 sigma; < 0 unknown */
} cci_refine_result;

/*
 * Refine from views[0].cam's intrinsics and every view's pose, with the
 * model and fixed parameters of o (distortion starts at zero; for the
 * rational model and the extra terms also staged, the lower minimum kept:
 * design §4.11).  On
 * success every view's camera holds the shared intrinsics and distortion
 * and its own refined pose.  CC_ERR_NOCONV when the LM does not converge
 * (the cameras then hold its last iterate).
 */
cc_status cci_refine(cci_view *views, int nviews, const cc_calib_opts *o,
                    cci_refine_result *res, cc_error *err);

/* The refinement's record in a calibration result (method nonlinear). */
void cci_refine_copy(const cci_refine_result *rr, cc_calib *out);

#endif

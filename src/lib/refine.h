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
	/*
	 * The linearisation's test (design §4.7): for each free shared
	 * parameter, the mean over both sides of the cost's rise at +-
	 * CCI_LIN_PROBE sigma (its profile, the rest refitted) over the rise
	 * the linearisation predicts.  lin_ratio is the smallest, lin_param
	 * its CC_P_ index, -1 when not measured.
	 */
	double lin_ratio;
	int lin_param;
	int restarts;             /* refinements again from a lower point */
	double lin_cond;          /* condition of the Jacobi-scaled J^T J */
} cci_refine_result;

/*
 * The probe, in sigma; a straight step that rises more than CCI_LIN_RATIO
 * times the prediction is followed by the profile; a mean rise below
 * CCI_LIN_LOW times it is warned about (the sigma too small by more than
 * 1 - sqrt(CCI_LIN_LOW)).
 */
#define CCI_LIN_PROBE 2.0
#define CCI_LIN_RATIO 2.0
#define CCI_LIN_LOW 0.5
/*
 * Above this condition of the Jacobi-scaled J^T J the parameters are
 * nearly dependent (brown on a rig: 3e4-1e5; 10 points: 7e5; brown with
 * tilt: 4e7; rational on one rig: 1e10-1e12) and the sigma are warned
 * about.
 */
#define CCI_COND_WARN 1e9
/* Fewer degrees of freedom (2 n - p) than this: the sigma are warned
   about (10 points, brown: 8, |z| > 3 in 13 % of draws where Student's
   t gives 1.7 %). */
#define CCI_MIN_DOF 20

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

/*
 * The shared parameters of options o from intrinsics in and distortion
 * dist0 (NULL: zero): map[i] is the free index of full entry i (CC_P_*)
 * or -1 when fixed, coef[i] its coefficient (unit aspect: beta = -+alpha
 * shares alpha's index), base[i] the fixed values; the free values go to
 * p (at most CC_P_COUNT).  Returns how many are free.
 */
int cci_shared_setup(const cc_intrinsics *in, const double *dist0,
                     const cc_calib_opts *o, int map[CC_P_COUNT],
                     double coef[CC_P_COUNT], double base[CC_P_COUNT],
                     double *p);

/*
 * Add a view's sums, gathered over its m live columns in A (upper, m x m,
 * leading dimension lda) and g, into the nf x nf J^T J (upper) and J^T r:
 * column b is parameter idx[b] times cf[b].  Two columns tied to one
 * parameter (unit aspect) meet on its diagonal twice.
 */
void cci_scatter_sums(int m, const int *idx, const double *cf,
                      const double *A, int lda, const double *g, int nf,
                      double *JtJ, double *Jtr);

/* The refinement's record in a calibration result (method nonlinear). */
void cci_refine_copy(const cci_refine_result *rr, cc_calib *out);

#endif

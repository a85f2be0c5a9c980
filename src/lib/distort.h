/*
 * distort.h - the lens models as a table (design §3.3-§3.11): one
 * descriptor per model holds its names in each file layout, its
 * coefficient slots in file order, the slots each option frees, its
 * forward map with the Jacobians the refinement needs, and its inverse.
 * A new model is a new descriptor.  Internal.
 *
 * Two kinds of forward map:
 *   pinhole models (none, fp, brown, rational) distort the ideal
 *   normalised point n = (X/Z, Y/Z), defined for Z > 0; their Jacobian
 *   is by n (2 x 2), which model.c chains through n to the pose;
 *   ray models (fisheye) distort the direction X itself, by its angle
 *   to the optical axis, defined past 90 degrees; their Jacobian is by
 *   X (2 x 3).
 * Either gives the distorted normalised point xd, to which K applies.
 */
#ifndef CCI_DISTORT_H
#define CCI_DISTORT_H

#include "camcal.h"

/* Distortion slots in a parameter block (the largest model's count). */
enum { CC_ND = CC_DIST_MAXK };

/* OpenCV's slot order (brown, rational), camcal.h's cc_distortion. */
enum { CCI_K1, CCI_K2, CCI_P1, CCI_P2, CCI_K3, CCI_K4, CCI_K5, CCI_K6,
       CCI_S1, CCI_S2, CCI_S3, CCI_S4, CCI_TX, CCI_TY };

typedef struct cci_dist cci_dist;

/*
 * Forward maps.  Return 0, or -1 outside the model's domain.  dn / dX
 * and dk may be NULL; dk receives the first cci_dist.nk columns only.
 */
typedef int (*cci_fwd_n)(const cci_dist *d, const double n[2], double xd[2],
                         double dn[2][2], double dk[2][CC_ND]);
typedef int (*cci_fwd_ray)(const cci_dist *d, const double X[3],
                           double xd[2], double dX[2][3],
                           double dk[2][CC_ND]);
/* Inverse: the unit ray (camera frame) of xd; 0, or -1 where none. */
typedef int (*cci_inv)(const cci_dist *d, const double xd[2],
                       double ray[3]);

typedef struct {
	cc_dist_model model;
	const char *name;         /* camcal(5) layout, cc_dist_name */
	const char *ros;          /* ROS distortion_model; NULL: none */
	int opencv_fisheye;       /* OpenCV files say fisheye_model: 1 */
	int nbase;                /* coefficients written without extras */
	int extras;               /* thin prism and tilt apply (12, 14) */
	int nslots;               /* slots named (names[0..nslots-1]) */
	const char *const *names;
	int max_radial;           /* --radial 0..max_radial */
	int default_radial, default_tangential; /* cc_calib_opts_dist */
	unsigned radial[4];       /* slots the i-th radial term frees */
	unsigned tangential;      /* slots of p1, p2 */
	unsigned fixed;           /* slots that always stay 0 (brown k4..k6) */
	cci_fwd_n forward_n;      /* exactly one of forward_n, forward_ray */
	cci_fwd_ray forward_ray;
	cci_inv inverse;
} cci_dist_desc;

/*
 * The inverses' convergence test (design §3.9): the model's value at the
 * solution within CCI_INVERSE_TOL max(1, |target|) of the target, in
 * normalised units (brown's |u|, fisheye's theta_d); relative, because
 * far out one ulp of |target| is more than an absolute 1e-12.
 */
#define CCI_INVERSE_TOL 1e-12

/* Slots of the extra terms. */
#define CCI_PRISM_SLOTS (0xfu << CCI_S1)
#define CCI_TILT_SLOTS (3u << CCI_TX)

/*
 * A distortion ready to evaluate: its constants computed once (the tilt
 * matrices, the fisheye fold), not per point.
 */
struct cci_dist {
	const cci_dist_desc *desc;
	unsigned flags;      /* CC_DIST_THIN_PRISM, CC_DIST_TILT */
	int nk;              /* slots in use: cc_dist_count */
	double k[CC_ND];
	double fold;         /* fisheye: the angle where theta_d folds, <= pi */
	double T[3][3];      /* tilt: OpenCV's computeTiltProjectionMatrix */
	double Ti[3][3];     /* its inverse */
	double dT[2][3][3];  /* d T / d tau_x, d tau_y */
};

/* The descriptor of m, or NULL for no such model. */
const cci_dist_desc *cci_dist_desc_of(cc_dist_model m);

/* Prepare model m, flags and coefficients k (CC_ND values, slot order);
   -1 for no such model. */
int cci_dist_prepare(cc_dist_model m, unsigned flags, const double *k,
                     cci_dist *d);
/* The same from a camera's distortion. */
int cci_dist_prepare_of(const cc_distortion *cd, cci_dist *d);

/* The distorted point of camera-frame direction X: either kind. */
int cci_dist_forward_X(const cci_dist *d, const double X[3], double xd[2]);

/*
 * The slots the options free: the first nrad radial terms, p1 p2 when
 * tangential, s1..s4 and tau_x tau_y with the flags, less dist_fix.
 */
unsigned cci_dist_free_slots(const cc_calib_opts *o);
/* nrad and tangential as the nonzero slots of d say (file readers). */
void cci_dist_terms_in_use(cc_distortion *d);

#endif

/*
 * fisheye_init.h - the starting camera of a fisheye calibration (design
 * §3.10): a fisheye lens breaks the DLT and Zhang's closed form, which
 * assume straight lines stay straight.  Internal.
 */
#ifndef CCI_FISHEYE_INIT_H
#define CCI_FISHEYE_INIT_H

#include "camcal.h"
#include "refine.h"

/*
 * Start every view's camera (views[k].cam: shared intrinsics, its own
 * pose, fisheye distortion with k1..k4 = 0) from the points whose mask
 * byte is set: the principal point from the radial alignment of the
 * pixels (any radial distortion keeps a pixel on the image line through
 * the principal point and the ray's direction), then the focal length of
 * the equidistant model by a one-dimensional search, each view's pose
 * from its rays for each focal length tried.  One view must be 3D; with
 * several, planar views (any plane) are allowed and must have no mask.
 * planar (may be NULL) receives 1 for each planar view.  CC_ERR_TOOFEW,
 * CC_ERR_DEGENERATE with the reason, CC_ERR_NUMERIC.
 */
cc_status cci_fisheye_init(cci_view *views, int nviews, int *planar,
                           cc_error *err);

/*
 * Whether a refined fisheye camera explains its points (design §3.10):
 * the RMS point error of the kept points (robust: 1.2011 x their median
 * error, the loss having discounted the outliers) against the RMS
 * distance of their pixels from the pixels' centroid.  Above
 * CCI_FISHEYE_REFUSE CC_ERR_DEGENERATE with the figure; above
 * CCI_FISHEYE_WARN a warning.  A fisheye calibration has no DLT whose
 * null-space gap would refuse data no camera produced; this is its check.
 */
#define CCI_FISHEYE_REFUSE 0.05
#define CCI_FISHEYE_WARN 0.02
/* Points within this many degrees of the axis: a warning (design §3.10). */
#define CCI_FISHEYE_NARROW 15.0
cc_status cci_fisheye_credible(const cci_view *views, int nviews,
                               int robust, cc_error *err);

#endif

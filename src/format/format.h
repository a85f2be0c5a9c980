/*
 * format.h - what the camera-file modules share about the layouts.
 * Internal.
 */
#ifndef CCI_FORMAT_H
#define CCI_FORMAT_H

#include "camcal.h"

/* The tag OpenCV's "!!opencv-matrix" resolves to, in YAML's long form. */
#define CCI_OPENCV_TAG "tag:yaml.org,2002:opencv-matrix"

/*
 * CC_OK when fmt can hold c exactly; CC_ERR_UNSUPPORTED with the reason
 * otherwise (OpenCV and ROS hold no skew, no fp model, no affine camera).
 */
cc_status cci_format_check(const cc_calib *c, cc_format fmt, cc_error *err);
/* path opened for reading (retried when a signal interrupts the open of a
   FIFO), or NULL with err naming it. */
FILE *cci_open_read(const char *path, cc_error *err);

/*
 * d->flags without the extra terms whose coefficients are all exactly 0
 * (an OpenCV file of 12 or 14 with s1..s4 or tau_x, tau_y zero): what a
 * layout without those slots must hold.
 */
unsigned cci_dist_flags_nonzero(const cc_distortion *d);

/*
 * The ROS camera_info of c (cc_yaml_write_ros) with the rectification
 * rect (3 x 3) and projection proj (3 x 4), row-major; NULL: I, [K | 0].
 */
cc_status cci_write_ros(FILE *f, const cc_calib *c, const char *camera_name,
                        const double *rect, const double *proj,
                        cc_error *err);

#endif

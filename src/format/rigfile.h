/*
 * rigfile.h - what the rig-file modules share (rigfile.c, rig_yaml.c,
 * rig_stereo.c): the writers and readers of each layout, and the checks
 * of a rig's cameras and names.  Internal.
 */
#ifndef CCI_RIGFILE_H
#define CCI_RIGFILE_H

#include <stdio.h>

#include "camcal.h"
#include "reader.h"

/* The writers; r has passed cci_rig_check. */
cc_status cci_rig_write_camcal(FILE *f, const cc_rig *r, cc_error *err);
cc_status cci_rig_write_opencv(FILE *f, const cc_rig *r, cc_error *err);
cc_status cci_rig_write_kalibr(FILE *f, const cc_rig *r, cc_error *err);
cc_status cci_rig_write_ros(FILE *f, const cc_rig *r, int cam,
                            cc_error *err);

/* The readers, on the loaded root mapping, into a rig of defaults. */
cc_status cci_rig_read_camcal(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                              cc_error *err);
cc_status cci_rig_read_opencv(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                              cc_error *err);
cc_status cci_rig_read_kalibr(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                              cc_error *err);

/* A rig that holds nothing: no camera, every sigma -1. */
void cci_rig_defaults(cc_rig *rig);
/* Camera k of no value: R = I, t = 0, theta 90, every sigma -1. */
void cci_rig_camera_defaults(cc_rig_camera *c);

/*
 * Name camera k of rig (k cameras before it named) from the text at
 * line at: CC_ERR_FORMAT when it is empty, CC_RIG_NAMELEN bytes or
 * longer, or the name of an earlier camera.
 */
cc_status cci_rig_name(cci_yr *r, long at, const char *name, cc_rig *rig,
                       int k, cc_error *err);

/* The layout's refusal of camera k, prefixed with its name (s the
   status err holds). */
cc_status cci_rig_refuse(const cc_rig *r, int k, cc_status s,
                         cc_error *err);

#endif

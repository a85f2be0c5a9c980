/*
 * camfile.h - what the camera-file modules share (camfile.c, yaml_camcal.c,
 * yaml_opencv.c, yaml_ros.c): strict typed look-ups whose messages name
 * the key and the line, the checks common to the readers, and the
 * per-format readers the dispatch calls.  Internal.
 */
#ifndef CC_CAMFILE_H
#define CC_CAMFILE_H

#include "yaml_util.h"

long cc_camfile_line(yaml_node_t *n);
long cc_camfile_at(cc_yr *r, yaml_node_t *m, const char *key);
cc_status cc_camfile_check(const cc_calib *c, cc_format fmt, cc_error *err);
cc_status cc_camfile_get(cc_yr *r, yaml_node_t *m, const char *in,
                         const char *key, yaml_node_type_t type,
                         int required, yaml_node_t **out, cc_error *err);
cc_status cc_camfile_num(cc_yr *r, yaml_node_t *m, const char *in,
                         const char *key, double *v, cc_error *err);
cc_status cc_camfile_int(cc_yr *r, yaml_node_t *m, const char *in,
                         const char *key, long lo, long hi, long *v,
                         cc_error *err);
cc_status cc_camfile_name(cc_yr *r, yaml_node_t *root, cc_calib *c,
                          cc_error *err);
cc_status cc_camfile_seq(cc_yr *r, yaml_node_t *m, const char *in,
                         const char *key, double *v, int maxn, int *n,
                         cc_error *err);
cc_status cc_camfile_vec(cc_yr *r, yaml_node_t *m, const char *in,
                         const char *key, double *v, int n, cc_error *err);
cc_status cc_camfile_rows(cc_yr *r, yaml_node_t *m, const char *in,
                          const char *key, double *v, int rows, int cols,
                          cc_error *err);
cc_status cc_camfile_matrix(cc_yr *r, yaml_node_t *m, const char *key,
                            int opencv, double *v, int maxn, int *rows,
                            int *cols, cc_error *err);
cc_status cc_camfile_K(cc_yr *r, long at, const double *k9,
                       cc_intrinsics *in, cc_error *err);
cc_status cc_camfile_dist(cc_yr *r, long at, const double *k, int n,
                          cc_distortion *d, cc_error *err);
cc_status cc_yaml_read_camcal(cc_yr *r, yaml_node_t *root, cc_calib *c,
                              cc_error *err);
cc_status cc_yaml_read_opencv(cc_yr *r, yaml_node_t *root, cc_calib *c,
                              cc_error *err);
cc_status cc_yaml_read_ros(cc_yr *r, yaml_node_t *root, cc_calib *c,
                           cc_error *err);

#endif

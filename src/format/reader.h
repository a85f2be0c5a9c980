/*
 * reader.h - what the camera-file readers share (camfile.c, camcal_yaml.c,
 * opencv_yaml.c, ros_yaml.c): a document loaded once and checked for
 * size, nesting, aliases and duplicate keys; strict typed look-ups whose
 * messages name the key and the line; and the per-layout readers the
 * dispatch calls.  Internal.
 *
 * The look-ups take the mapping m, the name of m for messages (in, NULL
 * at the root: "in.key"), and the key; each returns CC_OK or
 * CC_ERR_FORMAT with a message.  Numbers must be finite; -0 reads as 0.
 */
#ifndef CCI_READER_H
#define CCI_READER_H

#include <stdio.h>
#include <yaml.h>

#include "camcal.h"

/* A loaded camera file. */
typedef struct {
	yaml_document_t doc;
	int loaded;
	const char *name; /* for messages */
} cci_yr;

/* Largest camera file accepted, in bytes. */
#define CC_YAML_MAX_BYTES (1u << 20)

/*
 * Read all of f (at most CC_YAML_MAX_BYTES) and load its one document:
 * CC_ERR_LIMIT for a file too large, nested more than 32 deep or with a
 * mapping of more than 256 keys; CC_ERR_FORMAT for YAML errors, NUL
 * bytes, aliases, duplicate keys, more than one document.  A leading
 * "%YAML:1.0" line (OpenCV's non-standard directive) is accepted.
 */
cc_status cci_yr_load(cci_yr *r, FILE *f, const char *name, cc_error *err);
void cci_yr_free(cci_yr *r);
yaml_node_t *cci_yr_root(cci_yr *r);
/* The value of key in mapping node m, or NULL. */
yaml_node_t *cci_yr_get(cci_yr *r, yaml_node_t *m, const char *key);
/* A scalar's text, or NULL when node is not a scalar. */
const char *cci_yr_text(yaml_node_t *node);

/* The line of a node (1-based), and of key in m (of m when absent). */
long cci_rd_line(yaml_node_t *n);
long cci_rd_at(cci_yr *r, yaml_node_t *m, const char *key);
/* The node of key, of the given type; absent is CC_OK when !required. */
cc_status cci_rd_get(cci_yr *r, yaml_node_t *m, const char *in,
                     const char *key, yaml_node_type_t type, int required,
                     yaml_node_t **out, cc_error *err);
cc_status cci_rd_num(cci_yr *r, yaml_node_t *m, const char *in,
                     const char *key, double *v, cc_error *err);
cc_status cci_rd_int(cci_yr *r, yaml_node_t *m, const char *in,
                     const char *key, long lo, long hi, long *v,
                     cc_error *err);
/* The optional camera_name of root into c->camera_name. */
cc_status cci_rd_name(cci_yr *r, yaml_node_t *root, cc_calib *c,
                      cc_error *err);
/* A flat list of at most maxn numbers (*n of them). */
cc_status cci_rd_seq(cci_yr *r, yaml_node_t *m, const char *in,
                     const char *key, double *v, int maxn, int *n,
                     cc_error *err);
/* A flat list of exactly n numbers. */
cc_status cci_rd_vec(cci_yr *r, yaml_node_t *m, const char *in,
                     const char *key, double *v, int n, cc_error *err);
/* A list of rows rows of cols numbers each, row-major into v. */
cc_status cci_rd_rows(cci_yr *r, yaml_node_t *m, const char *in,
                      const char *key, double *v, int rows, int cols,
                      cc_error *err);
/* An OpenCV !!opencv-matrix (opencv set) or ROS {rows, cols, data}. */
cc_status cci_rd_matrix(cci_yr *r, yaml_node_t *m, const char *key,
                        int opencv, double *v, int maxn, int *rows,
                        int *cols, cc_error *err);
/* Intrinsics from a row-major calibration matrix (at: its line). */
cc_status cci_rd_K(cci_yr *r, long at, const double *k9, cc_intrinsics *in,
                   cc_error *err);
/*
 * The distortion of model m from its n coefficients in file order (at:
 * their line): CC_ERR_FORMAT when the model has no such count (design
 * §9) or brown's k4..k6 are not 0.  12 and 14 coefficients set the
 * thin-prism (and tilt) flags; nrad and tangential are the terms in use.
 */
cc_status cci_rd_dist_as(cci_yr *r, long at, cc_dist_model m,
                         const double *k, int n, cc_distortion *d,
                         cc_error *err);
/* OpenCV's pinhole rule for 4, 5, 8, 12 or 14 coefficients (reader.c). */
cc_status cci_rd_dist(cci_yr *r, long at, const double *k, int n,
                      cc_distortion *d, cc_error *err);

/* A scalar that must be true or false (true/True/yes, false/False/no). */
cc_status cci_rd_bool(cci_yr *r, yaml_node_t *m, const char *in,
                      const char *key, int *v, cc_error *err);
/* R a proper rotation to 1e-9 (at: its line, what: its key). */
cc_status cci_rd_rotation(cci_yr *r, long at, const char *what,
                          double (*R)[3], cc_error *err);

/* Parts of the camcal layout's reader (camcal_views.c). */
/* fit's robust record: rejected points, loss, RANSAC's samples. */
cc_status cci_read_robust(cci_yr *r, yaml_node_t *fit, cc_calib *c,
                          cc_error *err);
/* fit's (or a view's) worst points, [index, error] pairs (npts: the
   points kept and rejected). */
cc_status cci_read_worst(cci_yr *r, yaml_node_t *m, const char *in,
                         size_t npts, cc_reproj *fit, cc_error *err);
/* The views of a joint calibration, owned by c (cc_calib_free). */
cc_status cci_read_views(cci_yr *r, yaml_node_t *root, cc_calib *c,
                         cc_error *err);
/* The rvec of mapping m (in: its name, NULL at the root) agrees with R. */
cc_status cci_check_rvec(cci_yr *r, yaml_node_t *m, const char *in,
                         double (*R)[3], cc_error *err);
/* mirrored, aspect_ratio, skew_deg, rvec, camera_center and
   projection_matrix agree with the intrinsics and the pose. */
cc_status cci_check_derived(cci_yr *r, yaml_node_t *root, const cc_calib *c,
                            cc_error *err);

/* The covariance of design §4.13, checked against the camera's model
   and pose, into c->cov (camcal_cov.c); absent: c->cov untouched. */
cc_status cci_read_covariance(cci_yr *r, yaml_node_t *root, cc_calib *c,
                              cc_error *err);

/* The key of an OpenCV camera matrix (tagged !!opencv-matrix), or NULL. */
const char *cci_opencv_K_key(cci_yr *r, yaml_node_t *root);

/* The first key camN (N digits) of root whose value is a mapping: a
   Kalibr camchain (kalibr_yaml.c); NULL when there is none. */
const char *cci_kalibr_cam_key(cci_yr *r, yaml_node_t *root);

/*
 * A camera's keys in mapping m, as the camcal layout's root has them:
 * K, intrinsics, R and t, distortion, mirrored (checked against the
 * derived keys) and uncertainty when present; not fit nor covariance.
 */
cc_status cci_read_camcal_camera(cci_yr *r, yaml_node_t *m, cc_calib *c,
                                 cc_error *err);

/* Camera key (cam0, cam1 ..) of a camchain, its mapping m: the camera,
   the distortion and the image size (kalibr_yaml.c). */
cc_status cci_read_kalibr_cam(cci_yr *r, yaml_node_t *m, const char *key,
                              cc_calib *c, cc_error *err);

/* The readers of each layout, on the loaded root mapping. */
cc_status cci_read_camcal(cci_yr *r, yaml_node_t *root, cc_calib *c,
                          cc_error *err);
cc_status cci_read_opencv(cci_yr *r, yaml_node_t *root, cc_calib *c,
                          cc_error *err);
cc_status cci_read_ros(cci_yr *r, yaml_node_t *root, cc_calib *c,
                       cc_error *err);
cc_status cci_read_kalibr(cci_yr *r, yaml_node_t *root, cc_calib *c,
                          cc_error *err);

#endif

/*
 * emit.h - a thin layer over libyaml's emitter for the camera-file
 * writers: sticky errors, %.17g numbers, flow rows.  Internal.
 */
#ifndef CCI_EMIT_H
#define CCI_EMIT_H

#include <stdio.h>
#include <yaml.h>

#include "camcal.h"

typedef struct {
	yaml_emitter_t em;
	FILE *f;
	int failed; /* an emitter or write error happened */
} cci_ye;

/* Start a stream and a document whose root is a block mapping. */
int cci_ye_begin(cci_ye *y, FILE *f, int explicit_start);
/* Close the root mapping, the document and the stream; flush. 0 on success. */
int cci_ye_end(cci_ye *y);
void cci_ye_str(cci_ye *y, const char *s);
void cci_ye_tagged_map(cci_ye *y, const char *tag); /* block map with tag */
void cci_ye_num(cci_ye *y, double v); /* %.17g */
/* v as snprintf(b, size, "%.17g", v) writes it, character for character. */
void cci_fmt_g17(char *b, size_t size, double v);
void cci_ye_int(cci_ye *y, long v);
void cci_ye_bool(cci_ye *y, int v);
void cci_ye_map(cci_ye *y, int flow);
void cci_ye_map_end(cci_ye *y);
void cci_ye_seq(cci_ye *y, int flow);
void cci_ye_seq_end(cci_ye *y);
/* A flow sequence of n numbers. */
void cci_ye_vec(cci_ye *y, const double *v, int n);
/* A block sequence of r flow rows of c numbers, row-major input. */
void cci_ye_mat(cci_ye *y, const double *m, int r, int c);

/* Parts of the camcal layout's writer (camcal_yaml.c), for the rig's:
   K, intrinsics, the pose (when pose), distortion and mirrored; a fit's
   worst points; the entries of uncertainty (the 1-sigma >= 0). */
void cci_put_geometry(cci_ye *y, const cc_camera *cam, int pose);
void cci_put_worst(cci_ye *y, const cc_reproj *f);
void cci_put_sigmas(cci_ye *y, const cc_calib *c);

/* An OpenCV !!opencv-matrix of rows x cols doubles, row-major
   (opencv_yaml.c). */
void cci_put_cvmat(cci_ye *y, const char *key, const double *v, int rows,
                   int cols);

/* A camchain camera's keys (kalibr_yaml.c): camera_model .. resolution;
   the caller has checked that the layout holds cam. */
void cci_put_kalibr_cam(cci_ye *y, const cc_camera *cam);

/* The camcal layout's covariance block, when c has one (camcal_cov.c). */
void cci_put_covariance(cci_ye *y, const cc_calib *c);

#endif

/*
 * yaml_opencv.c - the OpenCV FileStorage camera file, laid out as
 * OpenCV's calibration sample writes it, so that cv::FileStorage reads it:
 *
 *   %YAML:1.0
 *   ---
 *   image_width: 768
 *   image_height: 576
 *   camera_matrix: !!opencv-matrix
 *     rows: 3
 *     cols: 3
 *     dt: d
 *     data: [fx, 0, cx, 0, fy, cy, 0, 0, 1]
 *   distortion_coefficients: !!opencv-matrix   (1 x 5: k1 k2 p1 p2 k3)
 *   avg_reprojection_error: rms
 */
#include <errno.h>
#include <string.h>

#include "internal.h"
#include "camfile.h"
#include "yaml_util.h"


/* The YAML form of OpenCV's tag "!!opencv-matrix". */
#define OPENCV_TAG "tag:yaml.org,2002:opencv-matrix"

static void put_matrix(cc_ye *y, const char *key, const double *v, int rows,
                       int cols)
{
	cc_ye_str(y, key);
	cc_ye_tagged_map(y, OPENCV_TAG);
	cc_ye_str(y, "rows"), cc_ye_int(y, rows);
	cc_ye_str(y, "cols"), cc_ye_int(y, cols);
	cc_ye_str(y, "dt"), cc_ye_str(y, "d");
	cc_ye_str(y, "data"), cc_ye_vec(y, v, rows * cols);
	cc_ye_map_end(y);
}

cc_status cc_yaml_write_opencv(FILE *f, const cc_calib *c, cc_error *err)
{
	const cc_camera *cam = &c->cam;
	double K[3][3], d[5] = { 0 };
	cc_status s;
	cc_ye y;

	if ((s = cc_camfile_check(c, CC_FMT_OPENCV, err)) != CC_OK)
		return s;
	cc_camera_K(&cam->in, K);
	if (cam->dist.model == CC_DIST_BROWN)
		memcpy(d, cam->dist.k, sizeof d);
	/* OpenCV's own directive, which libyaml cannot emit */
	if (fputs("%YAML:1.0\n", f) == EOF)
		return cc_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		               strerror(errno));
	if (cc_ye_begin(&y, f, 1) != 0)
		return cc_fail(err, CC_ERR_NOMEM, NULL, 0, "YAML emitter failed");
	if (cam->width > 0 && cam->height > 0) {
		cc_ye_str(&y, "image_width"), cc_ye_int(&y, cam->width);
		cc_ye_str(&y, "image_height"), cc_ye_int(&y, cam->height);
	}
	put_matrix(&y, "camera_matrix", &K[0][0], 3, 3);
	put_matrix(&y, "distortion_coefficients", d, 1, 5);
	if (c->final.n > 0 || c->final.rms > 0) { /* 0 and 0: not known */
		cc_ye_str(&y, "avg_reprojection_error");
		cc_ye_num(&y, c->final.rms);
	}
	if (cc_ye_end(&y) != 0)
		return cc_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		               strerror(errno));
	return CC_OK;
}

/* image_width and image_height: both, or neither (then unknown). */
static cc_status get_size(cc_yr *r, yaml_node_t *root, cc_camera *cam,
                          cc_error *err)
{
	long w, h;
	cc_status s;

	if (cc_yr_get(r, root, "image_width") == NULL &&
	    cc_yr_get(r, root, "image_height") == NULL)
		return CC_OK;
	if ((s = cc_camfile_int(r, root, NULL, "image_width", 1, CC_MAX_SIDE,
	                        &w, err)) ||
	    (s = cc_camfile_int(r, root, NULL, "image_height", 1, CC_MAX_SIDE,
	                        &h, err)))
		return s;
	cam->width = (int)w, cam->height = (int)h;
	return CC_OK;
}

cc_status cc_yaml_read_opencv(cc_yr *r, yaml_node_t *root, cc_calib *c,
                              cc_error *err)
{
	double K[16], d[16];
	int rows, cols;
	cc_status s;

	if ((s = get_size(r, root, &c->cam, err)) ||
	    (s = cc_camfile_matrix(r, root, "camera_matrix", 1, K, 16, &rows,
	                           &cols, err)))
		return s;
	if (rows != 3 || cols != 3)
		return cc_fail(err, CC_ERR_FORMAT, r->name,
		               cc_camfile_at(r, root, "camera_matrix"),
		               "'camera_matrix' is %dx%d, not 3x3", rows, cols);
	if ((s = cc_camfile_K(r, cc_camfile_at(r, root, "camera_matrix"), K,
	                      &c->cam.in, err)) ||
	    (s = cc_camfile_matrix(r, root, "distortion_coefficients", 1, d, 16,
	                           &rows, &cols, err)))
		return s;
	if (rows != 1 && cols != 1) /* OpenCV writes 1 x n or n x 1 */
		return cc_fail(err, CC_ERR_FORMAT, r->name,
		               cc_camfile_at(r, root, "distortion_coefficients"),
		               "'distortion_coefficients' is %dx%d, not a vector",
		               rows, cols);
	if ((s = cc_camfile_dist(r, cc_camfile_at(r, root,
	                                          "distortion_coefficients"),
	                         d, rows * cols, &c->cam.dist, err)))
		return s;
	c->cam.mirrored = c->cam.in.beta < 0;
	if (cc_yr_get(r, root, "avg_reprojection_error") != NULL &&
	    (s = cc_camfile_num(r, root, NULL, "avg_reprojection_error",
	                        &c->final.rms, err)))
		return s;
	if (!(c->final.rms >= 0))
		return cc_fail(err, CC_ERR_FORMAT, r->name,
		               cc_camfile_at(r, root, "avg_reprojection_error"),
		               "'avg_reprojection_error' is negative");
	return CC_OK;
}

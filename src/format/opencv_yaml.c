/*
 * opencv_yaml.c - the OpenCV FileStorage camera file, laid out as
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
 *
 * with 1 x 8, 12 or 14 coefficients for the rational, thin-prism and
 * tilted models, and for a fisheye camera `fisheye_model: 1` before the
 * camera matrix and a 4 x 1 k1..k4, as the calibration sample writes
 * them (its K holds cv::fisheye's skew as K01 = fx alpha).
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "emit.h"
#include "format.h"
#include "reader.h"

void cci_put_cvmat(cci_ye *y, const char *key, const double *v, int rows,
                   int cols)
{
	cci_ye_str(y, key);
	cci_ye_tagged_map(y, CCI_OPENCV_TAG);
	cci_ye_str(y, "rows"), cci_ye_int(y, rows);
	cci_ye_str(y, "cols"), cci_ye_int(y, cols);
	cci_ye_str(y, "dt"), cci_ye_str(y, "d");
	cci_ye_str(y, "data"), cci_ye_vec(y, v, rows * cols);
	cci_ye_map_end(y);
}

/*
 * A joint calibration's views as OpenCV's calibration sample writes them:
 * nr_of_frames, per_view_reprojection_errors (N x 1, each view's RMS) and
 * extrinsic_parameters (N x 6: rvec, then tvec, a row per view).  -1 when
 * out of memory.
 */
static int put_views(cci_ye *y, const cc_calib *c)
{
	size_t nv = (size_t)c->nviews;
	double *e = malloc(nv * 7 * sizeof *e), *x = e + nv;

	if (e == NULL)
		return -1;
	for (size_t k = 0; k < nv; k++) {
		e[k] = c->views[k].fit.rms;
		cc_rotation_log(&c->views[k].cam.R[0][0], x + 6 * k);
		memcpy(x + 6 * k + 3, c->views[k].cam.t, 3 * sizeof *x);
	}
	cci_ye_str(y, "nr_of_frames"), cci_ye_int(y, (long)nv);
	cci_put_cvmat(y, "per_view_reprojection_errors", e, (int)nv, 1);
	cci_put_cvmat(y, "extrinsic_parameters", x, (int)nv, 6);
	free(e);
	return 0;
}

cc_status cc_yaml_write_opencv(FILE *f, const cc_calib *c, cc_error *err)
{
	const cc_camera *cam = &c->cam;
	int fisheye = cam->dist.model == CC_DIST_FISHEYE;
	int n = cam->dist.model == CC_DIST_NONE ? 5 : cc_dist_count(&cam->dist);
	double K[3][3], d[CC_DIST_MAXK] = { 0 };
	cc_status s;
	cci_ye y;

	if ((s = cci_format_check(c, CC_FMT_OPENCV, err)) != CC_OK)
		return s;
	cc_camera_K(&cam->in, K);
	if (cam->dist.model != CC_DIST_NONE && cam->dist.model != CC_DIST_FP)
		memcpy(d, cam->dist.k, sizeof d);
	if (cam->dist.model == CC_DIST_FP)
		n = 5; /* fp without terms: no distortion, five zeros */
	/* OpenCV's own directive, which libyaml cannot emit */
	if (fputs("%YAML:1.0\n", f) == EOF)
		return cci_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		               strerror(errno));
	if (cci_ye_begin(&y, f, 1) != 0)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "YAML emitter failed");
	if (cam->width > 0 && cam->height > 0) {
		cci_ye_str(&y, "image_width"), cci_ye_int(&y, cam->width);
		cci_ye_str(&y, "image_height"), cci_ye_int(&y, cam->height);
	}
	if (fisheye)
		cci_ye_str(&y, "fisheye_model"), cci_ye_int(&y, 1);
	cci_put_cvmat(&y, "camera_matrix", &K[0][0], 3, 3);
	cci_put_cvmat(&y, "distortion_coefficients", d, fisheye ? n : 1,
	           fisheye ? 1 : n);
	if (c->final.n > 0 || c->final.rms > 0) { /* 0 and 0: not known */
		cci_ye_str(&y, "avg_reprojection_error");
		cci_ye_num(&y, c->final.rms);
	}
	if (c->nviews > 0 && put_views(&y, c) != 0)
		y.failed = 1;
	if (cci_ye_end(&y) != 0)
		return cci_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		               strerror(errno));
	return CC_OK;
}

/*
 * The image size: image_width and image_height (OpenCV's sample), width
 * and height, or a two-number image_size / imageSize; none: unknown.
 */
static cc_status get_size(cci_yr *r, yaml_node_t *root, cc_camera *cam,
                          cc_error *err)
{
	static const char *const pairs[][2] = { { "image_width", "image_height" },
	                                        { "width", "height" } };
	static const char *const lists[] = { "image_size", "imageSize" };
	long w, h;
	double sz[2];
	cc_status s;

	for (int i = 0; i < 2; i++) {
		if (cci_yr_get(r, root, pairs[i][0]) == NULL &&
		    cci_yr_get(r, root, pairs[i][1]) == NULL)
			continue;
		if ((s = cci_rd_int(r, root, NULL, pairs[i][0], 1, CC_MAX_SIDE,
		                    &w, err)) ||
		    (s = cci_rd_int(r, root, NULL, pairs[i][1], 1, CC_MAX_SIDE,
		                    &h, err)))
			return s;
		cam->width = (int)w, cam->height = (int)h;
		return CC_OK;
	}
	for (int i = 0; i < 2; i++) {
		if (cci_yr_get(r, root, lists[i]) == NULL)
			continue;
		yaml_node_t *n = cci_yr_get(r, root, lists[i]);
		int rows, cols;
		if (n->type == YAML_MAPPING_NODE) { /* cv2.FileStorage's */
			if ((s = cci_rd_matrix(r, root, lists[i], 1, sz, 2, &rows,
			                       &cols, err)))
				return s;
		} else if ((s = cci_rd_vec(r, root, NULL, lists[i], sz, 2, err))) {
			return s;
		}
		if (sz[0] != floor(sz[0]) || sz[1] != floor(sz[1]) ||
		    sz[0] < 1 || sz[1] < 1 || sz[0] > CC_MAX_SIDE ||
		    sz[1] > CC_MAX_SIDE)
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			                cci_rd_at(r, root, lists[i]), "'%s' must be "
			                "two whole numbers of pixels", lists[i]);
		cam->width = (int)sz[0], cam->height = (int)sz[1];
		return CC_OK;
	}
	return CC_OK;
}

/*
 * The names scripts give the two matrices with cv2.FileStorage, OpenCV's
 * calibration sample's first (design §9).
 */
static const char *const K_KEYS[] = { "camera_matrix", "cameraMatrix", "K",
                                      "intrinsic_matrix", NULL };
static const char *const D_KEYS[] = { "distortion_coefficients",
                                      "distCoeffs", "D", "dist_coeffs",
                                      "distortion", NULL };

/* The first of keys that root has, or NULL. */
static const char *first_key(cci_yr *r, yaml_node_t *root,
                             const char *const *keys)
{
	for (; *keys; keys++)
		if (cci_yr_get(r, root, *keys) != NULL)
			return *keys;
	return NULL;
}

const char *cci_opencv_K_key(cci_yr *r, yaml_node_t *root)
{
	for (const char *const *k = K_KEYS; *k; k++) {
		yaml_node_t *n = cci_yr_get(r, root, *k);
		if (n != NULL && n->tag != NULL &&
		    strcmp((const char *)n->tag, CCI_OPENCV_TAG) == 0)
			return *k;
	}
	return NULL;
}

/*
 * The vector of distortion coefficients, under one of D_KEYS: cv::fisheye's
 * k1..k4 with fisheye_model 1, else OpenCV's pinhole rule by the count.
 */
static cc_status get_dist(cci_yr *r, yaml_node_t *root, int fisheye,
                          cc_distortion *dist, cc_error *err)
{
	const char *key = first_key(r, root, D_KEYS);
	double d[16];
	int rows, cols;
	cc_status s;

	if (key == NULL)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(root),
		                "no distortion coefficients: looked for "
		                "'distortion_coefficients', 'distCoeffs', 'D', "
		                "'dist_coeffs' and 'distortion'");
	if ((s = cci_rd_matrix(r, root, key, 1, d, 16, &rows, &cols, err)))
		return s;
	if (rows != 1 && cols != 1) /* OpenCV writes 1 x n or n x 1 */
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, root, key),
		                "'%s' is %dx%d, not a vector", key, rows, cols);
	if (fisheye) /* not k1 k2 p1 p2: issue 12 item 10 */
		return cci_rd_dist_as(r, cci_rd_at(r, root, key), CC_DIST_FISHEYE,
		                      d, rows * cols, dist, err);
	return cci_rd_dist(r, cci_rd_at(r, root, key), d, rows * cols, dist,
	                   err);
}

cc_status cci_read_opencv(cci_yr *r, yaml_node_t *root, cc_calib *c,
                          cc_error *err)
{
	const char *kk = cci_opencv_K_key(r, root);
	double K[16];
	int rows, cols;
	long fisheye = 0;
	cc_status s;

	if (kk == NULL)
		kk = "camera_matrix";
	if (cci_yr_get(r, root, "fisheye_model") != NULL &&
	    (s = cci_rd_int(r, root, NULL, "fisheye_model", 0, 1, &fisheye,
	                    err)))
		return s;
	if ((s = get_size(r, root, &c->cam, err)) ||
	    (s = cci_rd_matrix(r, root, kk, 1, K, 16, &rows, &cols, err)))
		return s;
	if (rows != 3 || cols != 3)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, root, kk), "'%s' is %dx%d, not 3x3",
		                kk, rows, cols);
	if ((s = cci_rd_K(r, cci_rd_at(r, root, kk), K, &c->cam.in, err)) ||
	    (s = get_dist(r, root, (int)fisheye, &c->cam.dist, err)))
		return s;
	c->cam.mirrored = c->cam.in.beta < 0;
	if (cci_yr_get(r, root, "avg_reprojection_error") != NULL &&
	    (s = cci_rd_num(r, root, NULL, "avg_reprojection_error",
	                    &c->final.rms, err)))
		return s;
	if (!(c->final.rms >= 0))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, root, "avg_reprojection_error"),
		                "'avg_reprojection_error' is negative");
	return CC_OK;
}

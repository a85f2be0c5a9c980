/*
 * ros_yaml.c - the ROS camera_info YAML (camera_calibration_parsers'
 * layout) of a monocular camera: plumb_bob (brown, 5), rational_polynomial
 * (rational, 8) or equidistant (fisheye, 4) distortion, rectification I,
 * projection [K | 0].
 */
#include <errno.h>
#include <string.h>

#include "internal.h"
#include "emit.h"
#include "format.h"
#include "reader.h"
#include "distort.h"

static void put_matrix(cci_ye *y, const char *key, const double *v, int rows,
                       int cols)
{
	cci_ye_str(y, key);
	cci_ye_map(y, 0);
	cci_ye_str(y, "rows"), cci_ye_int(y, rows);
	cci_ye_str(y, "cols"), cci_ye_int(y, cols);
	cci_ye_str(y, "data"), cci_ye_vec(y, v, rows * cols);
	cci_ye_map_end(y);
}

static const char *name_of(const cc_calib *c, const char *camera_name)
{
	if (camera_name != NULL && camera_name[0] != '\0')
		return camera_name;
	return c->camera_name[0] != '\0' ? c->camera_name : "camera";
}

cc_status cc_yaml_write_ros(FILE *f, const cc_calib *c,
                            const char *camera_name, cc_error *err)
{
	return cci_write_ros(f, c, camera_name, NULL, NULL, err);
}

cc_status cci_write_ros(FILE *f, const cc_calib *c, const char *camera_name,
                        const double *rect, const double *proj,
                        cc_error *err)
{
	const cc_camera *cam = &c->cam;
	const cci_dist_desc *t = cci_dist_desc_of(cam->dist.model);
	cc_distortion held = cam->dist;
	double K[3][3], P[3][4] = { { 0 } }, d[CC_DIST_MAXK] = { 0 };
	double I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
	cc_status s;
	cci_ye y;
	int n;

	if ((s = cci_format_check(c, CC_FMT_ROS, err)) != CC_OK)
		return s;
	/* thin-prism and tilt slots all 0 (the check allows no others):
	   the first 5 or 8 coefficients hold the camera */
	held.flags = cci_dist_flags_nonzero(&held);
	n = held.model == CC_DIST_NONE ? 5 : cc_dist_count(&held);
	if (cam->width <= 0 || cam->height <= 0)
		return cci_why(err, cci_fail(err, CC_ERR_INVAL, NULL, 0,
		               "the ROS camera_info format needs the image size, "
		               "which this camera does not have"),
		               CC_WHY_IMAGE_SIZE);
	cc_camera_K(&cam->in, K);
	for (int i = 0; i < 3; i++)
		memcpy(P[i], K[i], sizeof K[i]);
	if (cam->dist.model != CC_DIST_NONE)
		memcpy(d, cam->dist.k, sizeof d);
	if (cci_ye_begin(&y, f, 0) != 0)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "YAML emitter failed");
	cci_ye_str(&y, "image_width"), cci_ye_int(&y, cam->width);
	cci_ye_str(&y, "image_height"), cci_ye_int(&y, cam->height);
	cci_ye_str(&y, "camera_name"), cci_ye_str(&y, name_of(c, camera_name));
	put_matrix(&y, "camera_matrix", &K[0][0], 3, 3);
	cci_ye_str(&y, "distortion_model");
	cci_ye_str(&y, t != NULL && t->ros != NULL ? t->ros : "plumb_bob");
	put_matrix(&y, "distortion_coefficients", d, 1, n);
	put_matrix(&y, "rectification_matrix", rect ? rect : I, 3, 3);
	put_matrix(&y, "projection_matrix", proj ? proj : &P[0][0], 3, 4);
	if (cci_ye_end(&y) != 0)
		return cci_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		               strerror(errno));
	return CC_OK;
}

/* A matrix of the given shape, when its key is there (or required). */
static cc_status get_matrix(cci_yr *r, yaml_node_t *root, const char *key,
                            int rows, int cols, int required, double *v,
                            cc_error *err)
{
	int nr, nc;
	cc_status s;

	if (!required && cci_yr_get(r, root, key) == NULL)
		return CC_OK;
	if ((s = cci_rd_matrix(r, root, key, 0, v, 16, &nr, &nc, err)))
		return s;
	if (nr != rows || nc != cols)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		               cci_rd_at(r, root, key),
		               "'%s' is %dx%d, not %dx%d", key, nr, nc, rows, cols);
	return CC_OK;
}

/* distortion_model and its coefficients. */
static cc_status get_distortion(cci_yr *r, yaml_node_t *root,
                                cc_distortion *dist, cc_error *err)
{
	yaml_node_t *model;
	const char *m;
	double d[16];
	int nr, nc;
	long at;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "distortion_model",
	                        YAML_SCALAR_NODE, 1, &model, err)))
		return s;
	m = cci_yr_text(model);
	if (strcmp(m, "plumb_bob") != 0 && strcmp(m, "rational_polynomial") != 0 &&
	    strcmp(m, "equidistant") != 0)
		return cci_fail(err, CC_ERR_UNSUPPORTED, r->name,
		               cci_rd_line(model), "distortion model '%s': "
		               "camcal reads plumb_bob, rational_polynomial and "
		               "equidistant", m);
	if ((s = cci_rd_matrix(r, root, "distortion_coefficients", 0, d, 16,
	                           &nr, &nc, err)))
		return s;
	at = cci_rd_at(r, root, "distortion_coefficients");
	if (nr != 1 && nc != 1)
		return cci_fail(err, CC_ERR_FORMAT, r->name, at,
		               "'distortion_coefficients' is %dx%d, not a vector",
		               nr, nc);
	if (strcmp(m, "equidistant") == 0)
		return cci_rd_dist_as(r, at, CC_DIST_FISHEYE, d, nr * nc, dist,
		                      err);
	/* rational_polynomial with 8 or more is rational even when k4..k6
	   are 0; otherwise OpenCV's rule, as image_geometry passes D on */
	if (strcmp(m, "rational_polynomial") == 0 && nr * nc >= 8)
		return cci_rd_dist_as(r, at, CC_DIST_RATIONAL, d, nr * nc, dist,
		                      err);
	return cci_rd_dist(r, at, d, nr * nc, dist, err);
}

/*
 * K and D describe the raw image; the rectification and projection of a
 * stereo pair are checked for shape only, as camcal has no use for them.
 */
cc_status cci_read_ros(cci_yr *r, yaml_node_t *root, cc_calib *c,
                           cc_error *err)
{
	double K[16], tmp[16];
	long w, h;
	cc_status s;

	if ((s = cci_rd_int(r, root, NULL, "image_width", 0, CC_MAX_SIDE,
	                        &w, err)) ||
	    (s = cci_rd_int(r, root, NULL, "image_height", 0, CC_MAX_SIDE,
	                        &h, err)) ||
	    (s = cci_rd_name(r, root, c, err)) ||
	    (s = get_matrix(r, root, "camera_matrix", 3, 3, 1, K, err)) ||
	    (s = cci_rd_K(r, cci_rd_at(r, root, "camera_matrix"), K,
	                      &c->cam.in, err)) ||
	    (s = get_distortion(r, root, &c->cam.dist, err)) ||
	    (s = get_matrix(r, root, "rectification_matrix", 3, 3, 0, tmp,
	                    err)) ||
	    (s = get_matrix(r, root, "projection_matrix", 3, 4, 0, tmp, err)))
		return s;
	if (w > 0 && h > 0) /* ROS says 0 for an unknown size */
		c->cam.width = (int)w, c->cam.height = (int)h;
	c->cam.mirrored = c->cam.in.beta < 0;
	return CC_OK;
}

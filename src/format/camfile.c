/*
 * camfile.c - camera files: the dispatch to the writer of each layout,
 * and the reader that tells the layouts apart by their keys (camcal(5)).
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "format.h"
#include "reader.h"

cc_status cc_camera_write(FILE *f, const cc_calib *c, cc_format fmt,
                          const char *camera_name, cc_error *err)
{
	switch (fmt) {
	case CC_FMT_CAMCAL: return cc_yaml_write_camcal(f, c, err);
	case CC_FMT_OPENCV: return cc_yaml_write_opencv(f, c, err);
	case CC_FMT_ROS: return cc_yaml_write_ros(f, c, camera_name, err);
	case CC_FMT_KALIBR: return cc_yaml_write_kalibr(f, c, err);
	}
	return cci_fail(err, CC_ERR_INVAL, NULL, 0, "unknown camera file layout");
}

/* Which format the keys of the root mapping say. */
static cc_status detect(cci_yr *r, yaml_node_t *root, cc_format *fmt,
                        cc_error *err)
{
	if (cci_yr_get(r, root, "camcal") != NULL)
		*fmt = CC_FMT_CAMCAL;
	else if (cci_opencv_K_key(r, root) != NULL)
		*fmt = CC_FMT_OPENCV;
	else if (cci_yr_get(r, root, "camera_matrix") != NULL ||
	         cci_yr_get(r, root, "distortion_model") != NULL ||
	         cci_yr_get(r, root, "projection_matrix") != NULL)
		*fmt = CC_FMT_ROS;
	else if (cci_kalibr_cam_key(r, root) != NULL)
		*fmt = CC_FMT_KALIBR;
	else
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(root),
		                "not a camera file: looked for 'camcal' (camcal), "
		                "a camera matrix tagged !!opencv-matrix as "
		                "'camera_matrix', 'cameraMatrix', 'K' or "
		                "'intrinsic_matrix' (OpenCV), 'camera_matrix', "
		                "'distortion_model' or 'projection_matrix' (ROS), "
		                "and a mapping 'cam0' (Kalibr)");
	return CC_OK;
}

/* What a file without a value says: no pose, no fit, no uncertainty. */
static void defaults(cc_calib *c)
{
	memset(c, 0, sizeof *c);
	c->cam.in.theta_deg = 90;
	for (int i = 0; i < 3; i++)
		c->cam.R[i][i] = 1;
	for (int i = 0; i < CC_P_COUNT; i++)
		c->sigma[i] = -1;
	c->sigma_fy = -1;
	c->warp_sigma[0] = c->warp_sigma[1] = -1;
}

cc_status cc_camera_read(FILE *f, const char *name, cc_calib *c,
                         cc_format *fmt, cc_error *err)
{
	cc_calib *tmp = malloc(sizeof *tmp);
	cc_format got = CC_FMT_CAMCAL;
	yaml_node_t *root;
	cci_yr r;
	cc_status s;

	if (f == NULL || c == NULL) {
		free(tmp);
		return cci_fail(err, CC_ERR_INVAL, name, 0,
		                "cc_camera_read: no file or no result");
	}
	if (tmp == NULL)
		return cci_fail(err, CC_ERR_NOMEM, name, 0, "out of memory");
	if ((s = cci_yr_load(&r, f, name, err)) != CC_OK) {
		free(tmp);
		return s;
	}
	root = cci_yr_root(&r);
	defaults(tmp);
	if (root->type != YAML_MAPPING_NODE) {
		s = cci_fail(err, CC_ERR_FORMAT, name, cci_rd_line(root),
		            "a camera file is a mapping of keys to values");
		goto out;
	}
	if ((s = detect(&r, root, &got, err)) != CC_OK)
		goto out;
	s = got == CC_FMT_CAMCAL ? cci_read_camcal(&r, root, tmp, err)
	  : got == CC_FMT_OPENCV ? cci_read_opencv(&r, root, tmp, err)
	  : got == CC_FMT_KALIBR ? cci_read_kalibr(&r, root, tmp, err)
	  : cci_read_ros(&r, root, tmp, err);
	if (s == CC_OK) {
		*c = *tmp; /* with what it owns */
		if (fmt != NULL)
			*fmt = got;
	} else {
		cc_calib_free(tmp);
	}
out:
	cci_yr_free(&r);
	free(tmp);
	return s;
}

FILE *cci_open_read(const char *path, cc_error *err)
{
	FILE *f;

	/* opening a FIFO waits for its writer: a signal may cut it short */
	while ((f = fopen(path, "rb")) == NULL && errno == EINTR)
		;
	if (f == NULL)
		cci_fail(err, CC_ERR_IO, path, 0, "cannot open: %s",
		         strerror(errno));
	return f;
}

cc_status cc_camera_load(const char *path, cc_calib *c, cc_format *fmt,
                         cc_error *err)
{
	FILE *f;
	cc_status s;

	if (path == NULL || strcmp(path, "-") == 0)
		return cc_camera_read(stdin, "<stdin>", c, fmt, err);
	if ((f = cci_open_read(path, err)) == NULL)
		return CC_ERR_IO;
	s = cc_camera_read(f, path, c, fmt, err);
	fclose(f);
	return s;
}

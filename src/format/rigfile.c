/*
 * rigfile.c - rig files (camcal(5) RIG FILES): the dispatch to the writer
 * of each layout, the reader that tells the layouts apart by their keys
 * and refuses a single camera's file by name, and a rig's camera as the
 * calibration result the one-camera commands take.
 */
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "format.h"
#include "reader.h"
#include "rigfile.h"

void cci_rig_camera_defaults(cc_rig_camera *c)
{
	memset(c, 0, sizeof *c);
	c->cam.in.theta_deg = 90;
	for (int i = 0; i < 3; i++)
		c->cam.R[i][i] = 1;
	for (int i = 0; i < CC_P_COUNT; i++)
		c->sigma[i] = -1;
	for (int i = 0; i < 6; i++)
		c->sigma_pose[i] = -1;
	c->sigma_fy = c->sigma_baseline = -1;
}

void cci_rig_defaults(cc_rig *rig)
{
	memset(rig, 0, sizeof *rig);
	for (int k = 0; k < CC_RIG_MAXCAMS; k++)
		cci_rig_camera_defaults(&rig->cams[k]);
}

void cc_rig_camera_calib(const cc_rig *r, int k, cc_calib *c)
{
	const cc_rig_camera *rc;

	memset(c, 0, sizeof *c);
	c->warp_sigma[0] = c->warp_sigma[1] = -1;
	if (r == NULL || k < 0 || k >= r->ncams || k >= CC_RIG_MAXCAMS)
		return;
	rc = &r->cams[k];
	c->cam = rc->cam;
	c->has_pose = 1;
	c->final = rc->fit;
	c->ninput = rc->fit.n;
	/* a rig the solver refined (or its camcal file) has points; one
	   read from OpenCV or Kalibr has none, as their camera files */
	c->nonlinear = r->final.n > 0;
	c->lm = r->lm;
	c->sigma_hat = r->sigma_hat;
	c->nfree = r->nfree;
	memcpy(c->sigma, rc->sigma, sizeof c->sigma);
	c->sigma_fy = rc->sigma_fy;
	c->cov = rc->cov;
	memcpy(c->camera_name, rc->name, sizeof rc->name);
	c->camera_name[sizeof rc->name - 1] = '\0';
}

int cc_rig_find(const cc_rig *r, const char *name)
{
	if (r == NULL || name == NULL)
		return -1;
	for (int k = 0; k < r->ncams && k < CC_RIG_MAXCAMS; k++)
		if (strncmp(r->cams[k].name, name, CC_RIG_NAMELEN) == 0 &&
		    strlen(name) < CC_RIG_NAMELEN)
			return k;
	return -1;
}

cc_status cci_rig_name(cci_yr *r, long at, const char *name, cc_rig *rig,
                       int k, cc_error *err)
{
	size_t len = strlen(name);

	if (len == 0 || len >= CC_RIG_NAMELEN)
		return cci_fail(err, CC_ERR_FORMAT, r->name, at, "camera name "
		                "'%.40s%s' is %s: a name has 1 to %d bytes", name,
		                len > 40 ? "..." : "", len ? "too long" : "empty",
		                CC_RIG_NAMELEN - 1);
	for (int j = 0; j < k; j++)
		if (strcmp(rig->cams[j].name, name) == 0)
			return cci_fail(err, CC_ERR_FORMAT, r->name, at, "camera "
			                "name '%s' repeated (camera %d has it): each "
			                "camera of a rig has its own", name, j);
	memcpy(rig->cams[k].name, name, len + 1);
	return CC_OK;
}

cc_status cci_rig_refuse(const cc_rig *r, int k, cc_status s, cc_error *err)
{
	if (err == NULL)
		return s;
	return cci_fail(err, s, err->where[0] ? err->where : NULL, err->line,
	                "camera %d ('%s'): %s", k, r->cams[k].name, err->msg);
}

/* A rig a file can hold: 2 to CC_RIG_MAXCAMS cameras, named, uniquely. */
static cc_status check(const cc_rig *r, cc_error *err)
{
	if (r->ncams < 2 || r->ncams > CC_RIG_MAXCAMS)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0, "a rig has 2 to %d "
		                "cameras, not %d", CC_RIG_MAXCAMS, r->ncams);
	for (int k = 0; k < r->ncams; k++) {
		const char *n = r->cams[k].name;
		if (memchr(n, '\0', CC_RIG_NAMELEN) == NULL || n[0] == '\0')
			return cci_fail(err, CC_ERR_INVAL, NULL, 0, "camera %d of "
			                "the rig has no name, or one without its "
			                "terminating NUL", k);
		for (int j = 0; j < k; j++)
			if (strcmp(r->cams[j].name, n) == 0)
				return cci_fail(err, CC_ERR_INVAL, NULL, 0, "cameras "
				                "%d and %d of the rig are both '%s'", j,
				                k, n);
	}
	return CC_OK;
}

cc_status cc_rig_write(FILE *f, const cc_rig *r, cc_format fmt, int cam,
                       cc_error *err)
{
	cc_status s;

	if (f == NULL || r == NULL)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		                "cc_rig_write: no file or no rig");
	if ((s = check(r, err)) != CC_OK)
		return s;
	switch (fmt) {
	case CC_FMT_CAMCAL: return cci_rig_write_camcal(f, r, err);
	case CC_FMT_OPENCV: return cci_rig_write_opencv(f, r, err);
	case CC_FMT_KALIBR: return cci_rig_write_kalibr(f, r, err);
	case CC_FMT_ROS:
		if (cam < 0 || cam >= r->ncams)
			return cci_fail(err, CC_ERR_INVAL, NULL, 0, "camera %d: "
			                "the rig has cameras 0 to %d", cam,
			                r->ncams - 1);
		return cci_rig_write_ros(f, r, cam, err);
	}
	return cci_fail(err, CC_ERR_INVAL, NULL, 0, "unknown rig file layout");
}

/* How many camN keys (N digits) the root has. */
static int cam_keys(cci_yr *r, yaml_node_t *root)
{
	yaml_node_pair_t *p;
	int n = 0;

	for (p = root->data.mapping.pairs.start;
	     p < root->data.mapping.pairs.top; p++) {
		const char *t = cci_yr_text(yaml_document_get_node(&r->doc,
		                                                   p->key));
		if (t != NULL && strncmp(t, "cam", 3) == 0 && t[3] != '\0' &&
		    strspn(t + 3, "0123456789") == strlen(t + 3))
			n++;
	}
	return n;
}

/* Which layout the keys of the root say; a single camera's refused. */
static cc_status detect(cci_yr *r, yaml_node_t *root, cc_format *fmt,
                        cc_error *err)
{
	yaml_node_t *m = cci_yr_get(r, root, "model");
	const char *t = cci_yr_text(m);

	if (cci_yr_get(r, root, "camcal") != NULL && t != NULL &&
	    strcmp(t, "rig") != 0)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(m),
		                "a camcal file of one camera (model: %.20s), not "
		                "a rig (model: rig): read it as a camera file", t);
	if (cci_yr_get(r, root, "camcal") != NULL)
		*fmt = CC_FMT_CAMCAL;
	else if (cci_yr_get(r, root, "M1") != NULL)
		*fmt = CC_FMT_OPENCV;
	else if (cci_opencv_K_key(r, root) != NULL)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(root),
		                "an OpenCV file of one camera ('%s'), not a stereo "
		                "pair (M1, D1, M2, D2, R, T): read it as a camera "
		                "file", cci_opencv_K_key(r, root));
	else if (cci_yr_get(r, root, "camera_matrix") != NULL ||
	         cci_yr_get(r, root, "distortion_model") != NULL ||
	         cci_yr_get(r, root, "projection_matrix") != NULL)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(root),
		                "a ROS camera_info file: ROS files are per camera "
		                "(read each as a camera file), not a rig");
	else if (cam_keys(r, root) == 1)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(root),
		                "a Kalibr camchain of one camera ('%s'), not a "
		                "rig: read it as a camera file",
		                cci_kalibr_cam_key(r, root) ?
		                cci_kalibr_cam_key(r, root) : "cam0");
	else if (cam_keys(r, root) > 1)
		*fmt = CC_FMT_KALIBR;
	else
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(root),
		                "not a rig file: looked for 'camcal' with 'model: "
		                "rig' (camcal), 'M1' (an OpenCV stereo file) and "
		                "'cam0', 'cam1' .. (a Kalibr camchain)");
	return CC_OK;
}

cc_status cc_rig_read(FILE *f, const char *name, cc_rig *rig, cc_format *fmt,
                      cc_error *err)
{
	cc_rig *tmp;
	cc_format got = CC_FMT_CAMCAL;
	yaml_node_t *root;
	cci_yr r;
	cc_status s;
	int rig_layout = 0;

	if (f == NULL || rig == NULL)
		return cci_fail(err, CC_ERR_INVAL, name, 0,
		                "cc_rig_read: no file or no rig");
	if ((tmp = malloc(sizeof *tmp)) == NULL)
		return cci_fail(err, CC_ERR_NOMEM, name, 0, "out of memory");
	if ((s = cci_yr_load(&r, f, name, err)) != CC_OK) {
		free(tmp);
		if (err != NULL) /* not YAML, too large, ...: no layout's */
			err->why = CC_WHY_NOT_RIG;
		return s;
	}
	root = cci_yr_root(&r);
	cci_rig_defaults(tmp);
	if (root->type != YAML_MAPPING_NODE)
		s = cci_fail(err, CC_ERR_FORMAT, name, cci_rd_line(root),
		             "a rig file is a mapping of keys to values");
	else if ((s = detect(&r, root, &got, err)) == CC_OK) {
		rig_layout = 1;
		s = got == CC_FMT_CAMCAL ? cci_rig_read_camcal(&r, root, tmp, err)
		  : got == CC_FMT_OPENCV ? cci_rig_read_opencv(&r, root, tmp, err)
		  : cci_rig_read_kalibr(&r, root, tmp, err);
	}
	if (s != CC_OK && !rig_layout && err != NULL)
		err->why = CC_WHY_NOT_RIG; /* the keys are not a rig's */
	if (s == CC_OK) {
		*rig = *tmp;
		if (fmt != NULL)
			*fmt = got;
	}
	cci_yr_free(&r);
	free(tmp);
	return s;
}

cc_status cc_rig_load(const char *path, cc_rig *rig, cc_format *fmt,
                      cc_error *err)
{
	FILE *f;
	cc_status s;

	if (path == NULL || strcmp(path, "-") == 0)
		return cc_rig_read(stdin, "<stdin>", rig, fmt, err);
	if ((f = cci_open_read(path, err)) == NULL)
		return CC_ERR_IO;
	s = cc_rig_read(f, path, rig, fmt, err);
	fclose(f);
	return s;
}

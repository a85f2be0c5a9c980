/*
 * kalibr_yaml.c - Kalibr's camchain.yaml, its first camera:
 *
 *   cam0:
 *     camera_model: pinhole
 *     intrinsics: [fu, fv, pu, pv]
 *     distortion_model: radtan          (or equidistant, none)
 *     distortion_coeffs: [k1, k2, r1, r2]
 *     resolution: [w, h]
 *
 * radtan is OpenCV's k1 k2 p1 p2 (brown with k3 = 0), equidistant
 * cv::fisheye's k1..k4, none no coefficients.  Kalibr holds no skew, no
 * k3, no rational, thin-prism or tilt terms and no pose (its T_cam_imu
 * and T_cn_cnm1 are between sensors); the other keys Kalibr writes
 * (rostopic, cam_overlaps, timeshift_cam_imu ...) are passed over.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "emit.h"
#include "format.h"
#include "reader.h"
#include "distort.h"

/*
 * The distortion_model word of d (cci_format_check has passed: a rational
 * d has k3..k6 = 0 and its extra terms are 0).
 */
static const char *model_word(const cc_distortion *d)
{
	return d->model == CC_DIST_FISHEYE ? "equidistant"
	     : d->model == CC_DIST_BROWN || d->model == CC_DIST_RATIONAL
	     ? "radtan" : "none";
}

void cci_put_kalibr_cam(cci_ye *y, const cc_camera *cam)
{
	const char *m = model_word(&cam->dist);
	double K[3][3], in[4];

	cc_camera_K(&cam->in, K);
	in[0] = K[0][0], in[1] = K[1][1], in[2] = K[0][2], in[3] = K[1][2];
	cci_ye_str(y, "camera_model"), cci_ye_str(y, "pinhole");
	cci_ye_str(y, "intrinsics"), cci_ye_vec(y, in, 4);
	cci_ye_str(y, "distortion_model"), cci_ye_str(y, m);
	cci_ye_str(y, "distortion_coeffs");
	cci_ye_vec(y, cam->dist.k, strcmp(m, "none") == 0 ? 0 : 4);
	cci_ye_str(y, "resolution");
	cci_ye_seq(y, 1);
	cci_ye_int(y, cam->width), cci_ye_int(y, cam->height);
	cci_ye_seq_end(y);
}

cc_status cc_yaml_write_kalibr(FILE *f, const cc_calib *c, cc_error *err)
{
	const cc_camera *cam = &c->cam;
	cc_status s;
	cci_ye y;

	if ((s = cci_format_check(c, CC_FMT_KALIBR, err)) != CC_OK)
		return s;
	if (cam->width <= 0 || cam->height <= 0)
		return cci_why(err, cci_fail(err, CC_ERR_INVAL, NULL, 0,
		               "the Kalibr camchain format needs the image size "
		               "(resolution), which this camera does not have"),
		               CC_WHY_IMAGE_SIZE);
	if (cci_ye_begin(&y, f, 0) != 0)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "YAML emitter failed");
	cci_ye_str(&y, "cam0");
	cci_ye_map(&y, 0);
	cci_put_kalibr_cam(&y, cam);
	cci_ye_map_end(&y);
	if (cci_ye_end(&y) != 0)
		return cci_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		               strerror(errno));
	return CC_OK;
}

/* A key of the root that names a camera of a camchain: cam0, cam1 ... */
static int is_cam_key(const char *k)
{
	if (k == NULL || strncmp(k, "cam", 3) != 0 || k[3] == '\0')
		return 0;
	for (k += 3; *k != '\0'; k++)
		if (*k < '0' || *k > '9')
			return 0;
	return 1;
}

const char *cci_kalibr_cam_key(cci_yr *r, yaml_node_t *root)
{
	yaml_node_pair_t *p;

	if (root->type != YAML_MAPPING_NODE)
		return NULL;
	for (p = root->data.mapping.pairs.start;
	     p < root->data.mapping.pairs.top; p++) {
		yaml_node_t *k = yaml_document_get_node(&r->doc, p->key);
		yaml_node_t *v = yaml_document_get_node(&r->doc, p->value);
		const char *t = cci_yr_text(k);
		if (is_cam_key(t) && v != NULL && v->type == YAML_MAPPING_NODE)
			return t;
	}
	return NULL;
}

/* distortion_model and distortion_coeffs of camera key (m). */
static cc_status get_distortion(cci_yr *r, yaml_node_t *m, const char *key,
                                cc_distortion *d, cc_error *err)
{
	yaml_node_t *node;
	const char *w;
	double k[CC_DIST_MAXK + 1] = { 0 };
	int n, want;
	long at;
	cc_status s;

	if ((s = cci_rd_get(r, m, key, "distortion_model", YAML_SCALAR_NODE,
	                    1, &node, err)))
		return s;
	w = cci_yr_text(node);
	if (strcmp(w, "radtan") != 0 && strcmp(w, "equidistant") != 0 &&
	    strcmp(w, "none") != 0)
		return cci_fail(err, CC_ERR_UNSUPPORTED, r->name,
		               cci_rd_line(node), "%s.distortion_model '%s': "
		               "camcal reads radtan, equidistant and none%s", key, w,
		               strcmp(w, "equi") == 0 ? " (a camchain spells "
		               "Kalibr's equi model equidistant)" : strcmp(w, "fov")
		               == 0 ? " (not Kalibr's fov)" : "");
	if ((s = cci_rd_seq(r, m, key, "distortion_coeffs", k,
	                    CC_DIST_MAXK, &n, err)))
		return s;
	at = cci_rd_at(r, m, "distortion_coeffs");
	want = strcmp(w, "none") == 0 ? 0 : 4;
	if (n != want)
		return cci_fail(err, CC_ERR_FORMAT, r->name, at,
		               "'%s.distortion_coeffs' has %d numbers: %s has "
		               "%d (%s)", key, n, w, want, want == 0 ? "none" :
		               w[0] == 'r' ? "k1 k2 r1 r2" : "k1 k2 k3 k4");
	if (want == 0) {
		memset(d, 0, sizeof *d);
		return CC_OK;
	}
	if (w[0] == 'e')
		return cci_rd_dist_as(r, at, CC_DIST_FISHEYE, k, 4, d, err);
	return cci_rd_dist_as(r, at, CC_DIST_BROWN, k, 5, d, err); /* k3 0 */
}

/* camera_model, intrinsics, resolution of camera key (m). */
static cc_status get_camera(cci_yr *r, yaml_node_t *m, const char *key,
                            cc_calib *c, cc_error *err)
{
	yaml_node_t *node;
	double in[4], res[2], k9[9];
	cc_status s;

	if ((s = cci_rd_get(r, m, key, "camera_model", YAML_SCALAR_NODE, 1,
	                    &node, err)))
		return s;
	if (strcmp(cci_yr_text(node), "pinhole") != 0)
		return cci_fail(err, CC_ERR_UNSUPPORTED, r->name,
		               cci_rd_line(node), "%s.camera_model '%s': camcal "
		               "reads pinhole (not Kalibr's omni, ds or eucm)", key,
		               cci_yr_text(node));
	if ((s = cci_rd_vec(r, m, key, "intrinsics", in, 4, err)) ||
	    (s = cci_rd_vec(r, m, key, "resolution", res, 2, err)))
		return s;
	for (int i = 0; i < 2; i++)
		if (!(res[i] >= 1 && res[i] <= CC_MAX_SIDE) ||
		    res[i] != (double)(long)res[i])
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			               cci_rd_at(r, m, "resolution"),
			               "'%s.resolution' must be two whole numbers "
			               "of pixels, 1 to %d", key, CC_MAX_SIDE);
	k9[0] = in[0], k9[1] = 0, k9[2] = in[2];
	k9[3] = 0, k9[4] = in[1], k9[5] = in[3];
	k9[6] = 0, k9[7] = 0, k9[8] = 1;
	if ((s = cci_rd_K(r, cci_rd_at(r, m, "intrinsics"), k9, &c->cam.in,
	                  err)))
		return s;
	c->cam.width = (int)res[0], c->cam.height = (int)res[1];
	c->cam.mirrored = c->cam.in.beta < 0;
	return CC_OK;
}

/* cam0 of a camchain; the cameras after it are passed over. */
cc_status cci_read_kalibr(cci_yr *r, yaml_node_t *root, cc_calib *c,
                          cc_error *err)
{
	yaml_node_t *m;
	cc_status s;

	if (cci_yr_get(r, root, "cam0") == NULL)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(root),
		               "a Kalibr camchain without 'cam0' (it has '%s'): "
		               "camcal reads cam0, the first camera",
		               cci_kalibr_cam_key(r, root));
	if ((s = cci_rd_get(r, root, NULL, "cam0", YAML_MAPPING_NODE, 1, &m,
	                    err)))
		return s;
	return cci_read_kalibr_cam(r, m, "cam0", c, err);
}

cc_status cci_read_kalibr_cam(cci_yr *r, yaml_node_t *m, const char *key,
                              cc_calib *c, cc_error *err)
{
	cc_status s;

	if ((s = get_camera(r, m, key, c, err)) ||
	    (s = get_distortion(r, m, key, &c->cam.dist, err)))
		return s;
	return CC_OK;
}

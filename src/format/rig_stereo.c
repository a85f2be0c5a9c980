/*
 * rig_stereo.c - the rig in the other tools' layouts (camcal(5) RIG
 * FILES): OpenCV's stereo file, as its stereo_calib sample writes it,
 *
 *   %YAML:1.0
 *   ---
 *   image_width: 640
 *   image_height: 480
 *   M1: !!opencv-matrix   (and D1, M2, D2, R, T, E, F;
 *   ...                    R1, R2, P1, P2, Q when rectified)
 *
 * (x2 = R x1 + T); Kalibr's camchain, cam0 .. camN with T_cn_cnm1, camN's
 * frame from cam(N-1)'s; and one camera's ROS camera_info with its
 * rectification and projection.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "emit.h"
#include "format.h"
#include "reader.h"
#include "rigfile.h"

/* Whether layout fmt holds camera k; the refusal names it. */
static cc_status holds(const cc_rig *r, int k, cc_format fmt, cc_error *err)
{
	cc_calib c;
	cc_status s;

	cc_rig_camera_calib(r, k, &c);
	if ((s = cci_format_check(&c, fmt, err)) != CC_OK)
		return cci_rig_refuse(r, k, s, err);
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* OpenCV                                                              */

/* The inverse of an upper triangular K with K22 = 1. */
static void K_inverse(double K[3][3], double Ki[3][3])
{
	double fx = K[0][0], s = K[0][1], cx = K[0][2], fy = K[1][1],
	       cy = K[1][2];

	memset(Ki, 0, 9 * sizeof **Ki);
	Ki[0][0] = 1 / fx;
	Ki[0][1] = -s / (fx * fy);
	Ki[0][2] = (s * cy - cx * fy) / (fx * fy);
	Ki[1][1] = 1 / fy;
	Ki[1][2] = -cy / fy;
	Ki[2][2] = 1;
}

/*
 * E = [T]x R and F = K2^-T E K1^-1 (F22 = 1 when it is not 0), as
 * OpenCV's stereoCalibrate returns them, for a rig not rectified.
 */
static void essential(const cc_rig *r, double E[3][3], double F[3][3])
{
	const cc_camera *c1 = &r->cams[0].cam, *c2 = &r->cams[1].cam;
	const double *t = c2->t;
	double Tx[3][3] = { { 0, -t[2], t[1] }, { t[2], 0, -t[0] },
	                    { -t[1], t[0], 0 } };
	double K1[3][3], K2[3][3], K1i[3][3], K2i[3][3], A[3][3];

	cc_camera_K(&c1->in, K1);
	cc_camera_K(&c2->in, K2);
	K_inverse(K1, K1i);
	K_inverse(K2, K2i);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			E[i][j] = 0;
			for (int k = 0; k < 3; k++)
				E[i][j] += Tx[i][k] * c2->R[k][j];
		}
	for (int i = 0; i < 3; i++) /* A = E K1^-1 */
		for (int j = 0; j < 3; j++) {
			A[i][j] = 0;
			for (int k = 0; k < 3; k++)
				A[i][j] += E[i][k] * K1i[k][j];
		}
	for (int i = 0; i < 3; i++) /* F = K2^-T A */
		for (int j = 0; j < 3; j++) {
			F[i][j] = 0;
			for (int k = 0; k < 3; k++)
				F[i][j] += K2i[k][i] * A[k][j];
		}
	if (F[2][2] != 0) {
		double f22 = F[2][2];
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				F[i][j] /= f22;
	}
}

/* Mk and Dk of camera cam, as the single-camera writer writes them. */
static void put_camera(cci_ye *y, const cc_camera *cam, const char *mk,
                       const char *dk)
{
	int fisheye = cam->dist.model == CC_DIST_FISHEYE;
	int n = cam->dist.model == CC_DIST_NONE || cam->dist.model == CC_DIST_FP
	        ? 5 : cc_dist_count(&cam->dist);
	double K[3][3], d[CC_DIST_MAXK] = { 0 };

	cc_camera_K(&cam->in, K);
	if (cam->dist.model != CC_DIST_NONE && cam->dist.model != CC_DIST_FP)
		memcpy(d, cam->dist.k, sizeof d);
	cci_put_cvmat(y, mk, &K[0][0], 3, 3);
	cci_put_cvmat(y, dk, d, fisheye ? n : 1, fisheye ? 1 : n);
}

/* Both cameras in one OpenCV file: one image size, one lens family. */
static cc_status opencv_pair(const cc_rig *r, int *w, int *h, cc_error *err)
{
	const cc_camera *a = &r->cams[0].cam, *b = &r->cams[1].cam;
	cc_status s;

	if (r->ncams != 2)
		return cci_fail(err, CC_ERR_UNSUPPORTED, NULL, 0, "OpenCV's stereo "
		                "file holds two cameras, and this rig has %d: "
		                "write it in the camcal or kalibr layout",
		                r->ncams);
	if ((s = holds(r, 0, CC_FMT_OPENCV, err)) ||
	    (s = holds(r, 1, CC_FMT_OPENCV, err)))
		return s;
	if ((a->dist.model == CC_DIST_FISHEYE) !=
	    (b->dist.model == CC_DIST_FISHEYE))
		return cci_fail(err, CC_ERR_UNSUPPORTED, NULL, 0, "one camera is "
		                "fisheye and the other not: OpenCV's stereo file "
		                "has one fisheye_model for both");
	*w = a->width > 0 ? a->width : b->width;
	*h = a->width > 0 ? a->height : b->height;
	if (a->width > 0 && b->width > 0 &&
	    (a->width != b->width || a->height != b->height))
		return cci_fail(err, CC_ERR_UNSUPPORTED, NULL, 0, "the cameras' "
		                "images are %dx%d and %dx%d: OpenCV's stereo file "
		                "has one image size", a->width, a->height,
		                b->width, b->height);
	return CC_OK;
}

cc_status cci_rig_write_opencv(FILE *f, const cc_rig *r, cc_error *err)
{
	const cc_stereo_rect *q = &r->rect;
	double E[3][3], F[3][3];
	int w = 0, h = 0;
	cc_status s;
	cci_ye y;

	if ((s = opencv_pair(r, &w, &h, err)) != CC_OK)
		return s;
	if (r->rectified)
		memcpy(E, q->E, sizeof E), memcpy(F, q->F, sizeof F);
	else
		essential(r, E, F);
	/* OpenCV's own directive, which libyaml cannot emit */
	if (fputs("%YAML:1.0\n", f) == EOF)
		return cci_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		                strerror(errno));
	if (cci_ye_begin(&y, f, 1) != 0)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "YAML emitter failed");
	if (w > 0 && h > 0) {
		cci_ye_str(&y, "image_width"), cci_ye_int(&y, w);
		cci_ye_str(&y, "image_height"), cci_ye_int(&y, h);
	}
	if (r->cams[0].cam.dist.model == CC_DIST_FISHEYE)
		cci_ye_str(&y, "fisheye_model"), cci_ye_int(&y, 1);
	put_camera(&y, &r->cams[0].cam, "M1", "D1");
	put_camera(&y, &r->cams[1].cam, "M2", "D2");
	cci_put_cvmat(&y, "R", &r->cams[1].cam.R[0][0], 3, 3);
	cci_put_cvmat(&y, "T", r->cams[1].cam.t, 3, 1);
	cci_put_cvmat(&y, "E", &E[0][0], 3, 3);
	cci_put_cvmat(&y, "F", &F[0][0], 3, 3);
	if (r->rectified) {
		cci_put_cvmat(&y, "R1", &q->R1[0][0], 3, 3);
		cci_put_cvmat(&y, "R2", &q->R2[0][0], 3, 3);
		cci_put_cvmat(&y, "P1", &q->P1[0][0], 3, 4);
		cci_put_cvmat(&y, "P2", &q->P2[0][0], 3, 4);
		cci_put_cvmat(&y, "Q", &q->Q[0][0], 4, 4);
	}
	if (r->final.n > 0 || r->final.rms > 0) {
		cci_ye_str(&y, "avg_reprojection_error");
		cci_ye_num(&y, r->final.rms);
	}
	if (cci_ye_end(&y) != 0)
		return cci_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		                strerror(errno));
	return CC_OK;
}

/* An OpenCV matrix of exactly rows x cols (a vector: either way). */
static cc_status cvmat(cci_yr *r, yaml_node_t *root, const char *key,
                       int rows, int cols, double *v, cc_error *err)
{
	int nr, nc;
	cc_status s;

	if ((s = cci_rd_matrix(r, root, key, 1, v, 16, &nr, &nc, err)))
		return s;
	if ((nr != rows || nc != cols) &&
	    !(cols == 1 && nr == 1 && nc == rows))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, root, key), "'%s' is %dx%d, not %dx%d",
		                key, nr, nc, rows, cols);
	return CC_OK;
}

/* Mk and Dk into camera cam. */
static cc_status get_camera(cci_yr *r, yaml_node_t *root, const char *mk,
                            const char *dk, int fisheye, cc_camera *cam,
                            cc_error *err)
{
	double K[16], d[16];
	int nr, nc;
	long at;
	cc_status s;

	if ((s = cvmat(r, root, mk, 3, 3, K, err)) ||
	    (s = cci_rd_K(r, cci_rd_at(r, root, mk), K, &cam->in, err)) ||
	    (s = cci_rd_matrix(r, root, dk, 1, d, 16, &nr, &nc, err)))
		return s;
	at = cci_rd_at(r, root, dk);
	if (nr != 1 && nc != 1)
		return cci_fail(err, CC_ERR_FORMAT, r->name, at,
		                "'%s' is %dx%d, not a vector", dk, nr, nc);
	cam->mirrored = cam->in.beta < 0;
	if (fisheye)
		return cci_rd_dist_as(r, at, CC_DIST_FISHEYE, d, nr * nc,
		                      &cam->dist, err);
	return cci_rd_dist(r, at, d, nr * nc, &cam->dist, err);
}

/* image_width and image_height, both or neither; fisheye_model. */
static cc_status get_head(cci_yr *r, yaml_node_t *root, int *w, int *h,
                          long *fisheye, cc_error *err)
{
	long lw, lh;
	cc_status s;

	*w = *h = 0;
	*fisheye = 0;
	if (cci_yr_get(r, root, "fisheye_model") != NULL &&
	    (s = cci_rd_int(r, root, NULL, "fisheye_model", 0, 1, fisheye,
	                    err)))
		return s;
	if (cci_yr_get(r, root, "image_width") == NULL &&
	    cci_yr_get(r, root, "image_height") == NULL)
		return CC_OK;
	if ((s = cci_rd_int(r, root, NULL, "image_width", 1, CC_MAX_SIDE, &lw,
	                    err)) ||
	    (s = cci_rd_int(r, root, NULL, "image_height", 1, CC_MAX_SIDE, &lh,
	                    err)))
		return s;
	*w = (int)lw, *h = (int)lh;
	return CC_OK;
}

/* R1 R2 P1 P2 Q, all or none; E and F when the file has them. */
static cc_status get_rect(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                          cc_error *err)
{
	static const char *const keys[] = { "R1", "R2", "P1", "P2", "Q" };
	cc_stereo_rect *q = &rig->rect;
	double *dst[] = { &q->R1[0][0], &q->R2[0][0], &q->P1[0][0],
	                  &q->P2[0][0], &q->Q[0][0] };
	static const int rows[] = { 3, 3, 3, 3, 4 }, cols[] = { 3, 3, 4, 4, 4 };
	double v[16];
	int n = 0;
	cc_status s;

	for (int i = 0; i < 5; i++)
		n += cci_yr_get(r, root, keys[i]) != NULL;
	if (n == 0)
		return CC_OK;
	for (int i = 0; i < 5; i++) {
		if (cci_yr_get(r, root, keys[i]) == NULL)
			return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(root),
			                "missing key '%s': a rectification has R1, "
			                "R2, P1, P2 and Q", keys[i]);
		if ((s = cvmat(r, root, keys[i], rows[i], cols[i], v, err)))
			return s;
		memcpy(dst[i], v, (size_t)(rows[i] * cols[i]) * sizeof *v);
	}
	if ((s = cci_rd_rotation(r, cci_rd_at(r, root, "R1"), "R1", q->R1,
	                         err)) ||
	    (s = cci_rd_rotation(r, cci_rd_at(r, root, "R2"), "R2", q->R2,
	                         err)))
		return s;
	essential(rig, q->E, q->F);
	if (cci_yr_get(r, root, "E") != NULL &&
	    (s = cvmat(r, root, "E", 3, 3, &q->E[0][0], err)))
		return s;
	if (cci_yr_get(r, root, "F") != NULL &&
	    (s = cvmat(r, root, "F", 3, 3, &q->F[0][0], err)))
		return s;
	q->width = rig->cams[0].cam.width, q->height = rig->cams[0].cam.height;
	q->vertical = fabs(q->P2[1][3]) > fabs(q->P2[0][3]);
	rig->rectified = 1;
	return CC_OK;
}

cc_status cci_rig_read_opencv(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                              cc_error *err)
{
	cc_camera *c1 = &rig->cams[0].cam, *c2 = &rig->cams[1].cam;
	double T[16], E[16];
	long fisheye;
	int w, h;
	cc_status s;

	if ((s = get_head(r, root, &w, &h, &fisheye, err)) ||
	    (s = get_camera(r, root, "M1", "D1", (int)fisheye, c1, err)) ||
	    (s = get_camera(r, root, "M2", "D2", (int)fisheye, c2, err)) ||
	    (s = cvmat(r, root, "R", 3, 3, &c2->R[0][0], err)) ||
	    (s = cci_rd_rotation(r, cci_rd_at(r, root, "R"), "R", c2->R, err)) ||
	    (s = cvmat(r, root, "T", 3, 1, T, err)))
		return s;
	/* E and F, derived, are checked for their shape */
	if ((cci_yr_get(r, root, "E") != NULL &&
	     (s = cvmat(r, root, "E", 3, 3, E, err))) ||
	    (cci_yr_get(r, root, "F") != NULL &&
	     (s = cvmat(r, root, "F", 3, 3, E, err))))
		return s;
	memcpy(c2->t, T, 3 * sizeof *T);
	c1->width = c2->width = w, c1->height = c2->height = h;
	rig->ncams = 2;
	strcpy(rig->cams[0].name, "cam0");
	strcpy(rig->cams[1].name, "cam1");
	rig->cams[1].baseline = cci_norm3(c2->t);
	if ((s = get_rect(r, root, rig, err)))
		return s;
	if (cci_yr_get(r, root, "avg_reprojection_error") != NULL &&
	    (s = cci_rd_num(r, root, NULL, "avg_reprojection_error",
	                    &rig->final.rms, err)))
		return s;
	if (!(rig->final.rms >= 0))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, root, "avg_reprojection_error"),
		                "'avg_reprojection_error' is negative");
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* Kalibr                                                              */

/* T = [Rb Ra^T | tb - Rb Ra^T ta]: b's frame from a's, 4 x 4. */
static void relative(const cc_camera *a, const cc_camera *b, double T[4][4])
{
	memset(T, 0, 16 * sizeof **T);
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < 3; j++)
			for (int k = 0; k < 3; k++)
				T[i][j] += b->R[i][k] * a->R[j][k];
		T[i][3] = b->t[i];
	}
	for (int i = 0; i < 3; i++)
		for (int k = 0; k < 3; k++)
			T[i][3] -= T[i][k] * a->t[k];
	T[3][3] = 1;
}

cc_status cci_rig_write_kalibr(FILE *f, const cc_rig *r, cc_error *err)
{
	cc_status s;
	cci_ye y;

	for (int k = 0; k < r->ncams; k++) {
		if ((s = holds(r, k, CC_FMT_KALIBR, err)) != CC_OK)
			return s;
		if (r->cams[k].cam.width <= 0 || r->cams[k].cam.height <= 0)
			return cci_why(err, cci_fail(err, CC_ERR_INVAL, NULL, 0,
			               "camera %d ('%s'): the Kalibr camchain format "
			               "needs the image size (resolution), which this "
			               "camera does not have", k, r->cams[k].name),
			               CC_WHY_IMAGE_SIZE);
	}
	if (cci_ye_begin(&y, f, 0) != 0)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "YAML emitter failed");
	for (int k = 0; k < r->ncams; k++) {
		char key[16];
		snprintf(key, sizeof key, "cam%d", k);
		cci_ye_str(&y, key);
		cci_ye_map(&y, 0);
		if (k > 0) {
			double T[4][4];
			relative(&r->cams[k - 1].cam, &r->cams[k].cam, T);
			cci_ye_str(&y, "T_cn_cnm1"), cci_ye_mat(&y, &T[0][0], 4, 4);
		}
		cci_put_kalibr_cam(&y, &r->cams[k].cam);
		cci_ye_map_end(&y);
	}
	if (cci_ye_end(&y) != 0)
		return cci_fail(err, CC_ERR_IO, NULL, 0, "write error: %s",
		                strerror(errno));
	return CC_OK;
}

/*
 * The cameras' keys cam0 .. cam(n-1), numbered without a gap, into *n;
 * the other keys of the root are passed over.
 */
static cc_status cam_count(cci_yr *r, yaml_node_t *root, int *n,
                           cc_error *err)
{
	yaml_node_pair_t *p;
	int seen[CC_RIG_MAXCAMS] = { 0 };

	*n = 0;
	for (p = root->data.mapping.pairs.start;
	     p < root->data.mapping.pairs.top; p++) {
		yaml_node_t *k = yaml_document_get_node(&r->doc, p->key);
		const char *t = cci_yr_text(k);
		long i;
		if (t == NULL || strncmp(t, "cam", 3) != 0 || t[3] == '\0' ||
		    strspn(t + 3, "0123456789") != strlen(t + 3))
			continue;
		i = strlen(t + 3) > 4 ? CC_RIG_MAXCAMS : strtol(t + 3, NULL, 10);
		if (i >= CC_RIG_MAXCAMS)
			return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(k),
			                "'%.20s': a rig has at most %d cameras, cam0 "
			                "to cam%d", t, CC_RIG_MAXCAMS,
			                CC_RIG_MAXCAMS - 1);
		if (seen[i]++)
			return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(k),
			                "'%s': camera %ld given twice", t, i);
		*n = *n > i + 1 ? *n : (int)i + 1;
	}
	for (int i = 0; i < *n; i++)
		if (!seen[i])
			return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(root),
			                "the camchain has cam%d but not cam%d: its "
			                "cameras are cam0, cam1 .. without a gap",
			                *n - 1, i);
	return CC_OK;
}

/* T_cn_cnm1 of camera key (m): a rigid transform, 4 x 4. */
static cc_status get_T(cci_yr *r, yaml_node_t *m, const char *key,
                       double T[4][4], cc_error *err)
{
	char what[32];
	double R[3][3];
	cc_status s;

	if ((s = cci_rd_rows(r, m, key, "T_cn_cnm1", &T[0][0], 4, 4, err)))
		return s;
	if (T[3][0] != 0 || T[3][1] != 0 || T[3][2] != 0 || T[3][3] != 1)
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, m, "T_cn_cnm1"), "'%s.T_cn_cnm1' must "
		                "end with the row [0, 0, 0, 1]", key);
	for (int i = 0; i < 3; i++)
		memcpy(R[i], T[i], sizeof R[i]);
	snprintf(what, sizeof what, "%s.T_cn_cnm1", key);
	return cci_rd_rotation(r, cci_rd_at(r, m, "T_cn_cnm1"), what, R, err);
}

cc_status cci_rig_read_kalibr(cci_yr *r, yaml_node_t *root, cc_rig *rig,
                              cc_error *err)
{
	int n;
	cc_status s;

	if ((s = cam_count(r, root, &n, err)))
		return s;
	for (int k = 0; k < n; k++) {
		cc_rig_camera *rc = &rig->cams[k];
		const cc_camera *prev = &rig->cams[k > 0 ? k - 1 : 0].cam;
		cc_calib c;
		yaml_node_t *m;
		double T[4][4];
		char key[16];

		snprintf(key, sizeof key, "cam%d", k);
		memset(&c, 0, sizeof c);
		c.cam = rc->cam;
		if ((s = cci_rd_get(r, root, NULL, key, YAML_MAPPING_NODE, 1, &m,
		                    err)) ||
		    (s = cci_read_kalibr_cam(r, m, key, &c, err)) ||
		    (k > 0 && (s = get_T(r, m, key, T, err))))
			return s;
		rc->cam = c.cam;
		strcpy(rc->name, key);
		if (k == 0)
			continue;
		/* x_k = T x_(k-1): R_k = T_R R_(k-1), t_k = T_R t_(k-1) + T_t */
		for (int i = 0; i < 3; i++) {
			rc->cam.t[i] = T[i][3];
			for (int j = 0; j < 3; j++) {
				rc->cam.R[i][j] = 0;
				for (int l = 0; l < 3; l++)
					rc->cam.R[i][j] += T[i][l] * prev->R[l][j];
				rc->cam.t[i] += T[i][j] * prev->t[j];
			}
		}
		rc->baseline = cci_norm3(rc->cam.t);
	}
	rig->ncams = n;
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* ROS                                                                 */

cc_status cci_rig_write_ros(FILE *f, const cc_rig *r, int cam, cc_error *err)
{
	const cc_stereo_rect *q = &r->rect;
	int rect = r->rectified && cam < 2;
	cc_calib c;
	cc_status s;

	cc_rig_camera_calib(r, cam, &c);
	s = cci_write_ros(f, &c, r->cams[cam].name,
	                  !rect ? NULL : cam == 0 ? &q->R1[0][0] : &q->R2[0][0],
	                  !rect ? NULL : cam == 0 ? &q->P1[0][0] : &q->P2[0][0],
	                  err);
	if (s == CC_ERR_UNSUPPORTED || s == CC_ERR_INVAL)
		return cci_rig_refuse(r, cam, s, err);
	return s;
}

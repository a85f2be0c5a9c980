/*
 * camcal_views.c - reading what a camcal file records beyond the camera
 * (camcal(5)): the robust fit's record (the rejected points, the loss,
 * RANSAC's samples), the views of a joint calibration, and the check that
 * the derived keys agree with the primary ones, so that a hand-edited
 * file is not believed, nor silently rewritten.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "calib.h"
#include "reader.h"

/* Derived values are written with %.17g: far above that rounding, far
   below any real disagreement. */
#define TOL 1e-9

/* ------------------------------------------------------------------ */
/* Rejected points                                                     */

/*
 * The list of indices under key of m (a flow list, strictly increasing,
 * each < kept + their count) as a mask of that many bytes, owned by c.
 * Absent: *mask NULL, *n = kept.
 */
static cc_status read_rejected(cci_yr *r, yaml_node_t *m, const char *in,
                               size_t kept, cc_calib *c,
                               const unsigned char **mask, size_t *n,
                               cc_error *err)
{
	yaml_node_t *list;
	yaml_node_item_t *it;
	unsigned char *mk;
	size_t nrej, prev = 0;
	cc_status s;

	*mask = NULL, *n = kept;
	if ((s = cci_rd_get(r, m, in, "rejected", YAML_SEQUENCE_NODE, 0, &list,
	                    err)) || list == NULL)
		return s;
	nrej = (size_t)(list->data.sequence.items.top -
	                list->data.sequence.items.start);
	*n = kept + nrej;
	if ((mk = cci_calib_alloc(c, *n + 1)) == NULL)
		return cci_fail(err, CC_ERR_NOMEM, r->name, 0, "out of memory");
	memset(mk, 1, *n);
	for (it = list->data.sequence.items.start;
	     it < list->data.sequence.items.top; it++) {
		yaml_node_t *e = yaml_document_get_node(&r->doc, *it);
		const char *t = cci_yr_text(e);
		char *end;
		double v = t ? strtod(t, &end) : -1;
		if (t == NULL || *end != '\0' || v != floor(v) || v < 0 ||
		    v >= (double)*n || (it > list->data.sequence.items.start &&
		                        (size_t)v <= prev))
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			                cci_rd_line(e), "'%s.rejected' must list "
			                "increasing point indices below %zu", in, *n);
		prev = (size_t)v;
		mk[prev] = 0;
	}
	*mask = mk;
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* The worst points                                                    */

/*
 * The optional list under key "worst" of m: at most CC_NWORST pairs
 * [index, error px], the index below npts (points kept and rejected),
 * the error not negative.
 */
cc_status cci_read_worst(cci_yr *r, yaml_node_t *m, const char *in,
                         size_t npts, cc_reproj *fit, cc_error *err)
{
	yaml_node_t *list;
	yaml_node_item_t *it;
	cc_status s;

	fit->nworst = 0;
	if ((s = cci_rd_get(r, m, in, "worst", YAML_SEQUENCE_NODE, 0, &list,
	                    err)) || list == NULL)
		return s;
	for (it = list->data.sequence.items.start;
	     it < list->data.sequence.items.top; it++) {
		yaml_node_t *e = yaml_document_get_node(&r->doc, *it);
		double v[2];
		int got = 0;
		yaml_node_item_t *jt;
		for (jt = e->type == YAML_SEQUENCE_NODE
		          ? e->data.sequence.items.start : NULL;
		     jt != NULL && jt < e->data.sequence.items.top && got < 3; jt++) {
			const char *t = cci_yr_text(yaml_document_get_node(&r->doc, *jt));
			char *end;
			v[got < 2 ? got : 1] = t ? strtod(t, &end) : NAN;
			if (t == NULL || *end != '\0' || end == t ||
			    strpbrk(t, "xXpPnNiI") != NULL) /* no hex, nan, inf */
				got = 9;
			got++;
		}
		if (got != 2 || fit->nworst >= CC_NWORST || v[0] != floor(v[0]) ||
		    v[0] < 0 || v[0] >= (double)npts || !(v[1] >= 0) ||
		    !isfinite(v[1]))
			return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(e),
			                "'%s.worst' must list at most %d pairs [index "
			                "below %zu, error >= 0]", in, CC_NWORST, npts);
		fit->worst[fit->nworst].index = (size_t)v[0];
		fit->worst[fit->nworst++].err = v[1];
	}
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* The robust record of fit                                            */

cc_status cci_read_robust(cci_yr *r, yaml_node_t *fit, cc_calib *c,
                          cc_error *err)
{
	static const char *const losses[] = { "huber", "cauchy" };
	yaml_node_t *n;
	long it;
	cc_status s;

	if (c->nviews == 0) {
		if ((s = read_rejected(r, fit, "fit", c->final.n, c, &c->inliers,
		                       &c->ninput, err)) != CC_OK ||
		    (s = cci_read_worst(r, fit, "fit", c->ninput, &c->final,
		                        err)) != CC_OK)
			return s;
		c->nrejected = c->ninput - c->final.n;
	}
	if ((s = cci_rd_get(r, fit, "fit", "loss", YAML_SCALAR_NODE, 0, &n,
	                    err)) != CC_OK)
		return s;
	if (n != NULL) {
		int k = strcmp(cci_yr_text(n), losses[0]) == 0 ? 1
		      : strcmp(cci_yr_text(n), losses[1]) == 0 ? 2 : 0;
		if (k == 0)
			return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(n),
			                "'fit.loss' must be huber or cauchy");
		c->loss = (cc_loss)k;
		if ((s = cci_rd_num(r, fit, "fit", "loss_scale_px", &c->loss_scale,
		                    err)) != CC_OK)
			return s;
		if (!(c->loss_scale > 0))
			return cci_fail(err, CC_ERR_FORMAT, r->name,
			                cci_rd_at(r, fit, "loss_scale_px"),
			                "'fit.loss_scale_px' must be positive");
	}
	if (cci_yr_get(r, fit, "ransac_iterations") == NULL)
		return CC_OK;
	if ((s = cci_rd_int(r, fit, "fit", "ransac_iterations", 1, 1000000000L,
	                    &it, err)) != CC_OK)
		return s;
	c->ransac_iterations = (int)it;
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* Views                                                               */

/* An error figure of a view, in pixels: not negative. */
static cc_status pixels(cci_yr *r, yaml_node_t *m, const char *key,
                        double *v, cc_error *err)
{
	cc_status s = cci_rd_num(r, m, "views", key, v, err);

	if (s == CC_OK && !(*v >= 0))
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_at(r, m, key),
		                "'views.%s' must not be negative", key);
	return s;
}

/* A copy of a view's name, owned by c. */
static cc_status view_name(cci_yr *r, yaml_node_t *m, cc_calib *c,
                           const char **name, cc_error *err)
{
	yaml_node_t *n;
	char *copy;
	cc_status s;

	if ((s = cci_rd_get(r, m, "views", "name", YAML_SCALAR_NODE, 1, &n,
	                    err)) != CC_OK)
		return s;
	if ((copy = cci_calib_alloc(c, strlen(cci_yr_text(n)) + 1)) == NULL)
		return cci_fail(err, CC_ERR_NOMEM, r->name, 0, "out of memory");
	strcpy(copy, cci_yr_text(n));
	*name = copy;
	return CC_OK;
}

/* One view's mapping m into v, its pose checked as the camera's. */
static cc_status read_view(cci_yr *r, yaml_node_t *m, cc_calib *c,
                           cc_view_result *v, const char **name,
                           cc_error *err)
{
	long pts;
	cc_status s;

	if (m->type != YAML_MAPPING_NODE)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(m),
		                "each of 'views' must be a mapping");
	v->cam = c->cam;
	if ((s = view_name(r, m, c, name, err)) ||
	    (s = cci_rd_bool(r, m, "views", "planar", &v->planar, err)) ||
	    (s = cci_rd_rows(r, m, "views", "R", &v->cam.R[0][0], 3, 3, err)) ||
	    (s = cci_rd_rotation(r, cci_rd_at(r, m, "R"), "views.R", v->cam.R,
	                         err)) ||
	    (s = cci_rd_vec(r, m, "views", "t", v->cam.t, 3, err)) ||
	    (s = cci_check_rvec(r, m, "views", v->cam.R, err)) ||
	    (s = cci_rd_int(r, m, "views", "points", 0, (long)CC_MAX_POINTS,
	                    &pts, err)) ||
	    (s = pixels(r, m, "rms_px", &v->fit.rms, err)) ||
	    (s = pixels(r, m, "max_px", &v->fit.max, err)))
		return s;
	v->fit.n = (size_t)pts;
	if ((s = read_rejected(r, m, "views", v->fit.n, c, &v->inliers, &v->n,
	                       err)) != CC_OK)
		return s;
	return cci_read_worst(r, m, "views", v->n, &v->fit, err);
}

cc_status cci_read_views(cci_yr *r, yaml_node_t *root, cc_calib *c,
                         cc_error *err)
{
	yaml_node_t *list;
	yaml_node_item_t *it;
	cc_view_result *vr;
	const char **names;
	size_t nv;
	cc_status s;

	if ((s = cci_rd_get(r, root, NULL, "views", YAML_SEQUENCE_NODE, 0,
	                    &list, err)) || list == NULL)
		return s;
	nv = (size_t)(list->data.sequence.items.top -
	              list->data.sequence.items.start);
	if (nv == 0 || nv > 1000000)
		return cci_fail(err, CC_ERR_FORMAT, r->name, cci_rd_line(list),
		                "'views' must list 1 to 1000000 views");
	vr = cci_calib_alloc(c, nv * sizeof *vr);
	names = cci_calib_alloc(c, nv * sizeof *names);
	if (vr == NULL || names == NULL)
		return cci_fail(err, CC_ERR_NOMEM, r->name, 0, "out of memory");
	c->ninput = 0;
	c->nrejected = 0;
	for (it = list->data.sequence.items.start;
	     it < list->data.sequence.items.top; it++) {
		size_t k = (size_t)(it - list->data.sequence.items.start);
		if ((s = read_view(r, yaml_document_get_node(&r->doc, *it), c,
		                   &vr[k], &names[k], err)) != CC_OK)
			return s;
		c->ninput += vr[k].n;
		c->nrejected += vr[k].n - vr[k].fit.n;
	}
	c->views = vr;
	c->view_names = names;
	c->nviews = (int)nv;
	return CC_OK;
}

/* ------------------------------------------------------------------ */
/* Derived keys                                                        */

/* |a - b| <= TOL max(|b|, scale), entry by entry; else the message. */
static cc_status agree(cci_yr *r, long at, const char *key, const double *a,
                       const double *b, int n, double scale, cc_error *err)
{
	for (int i = 0; i < n; i++)
		if (!(fabs(a[i] - b[i]) <= TOL * fmax(fabs(b[i]), scale)))
			return cci_fail(err, CC_ERR_FORMAT, r->name, at,
			                "'%s' disagrees with the camera (entry %d "
			                "is %.17g, the camera gives %.17g): the "
			                "file was edited?", key, i + 1, a[i], b[i]);
	return CC_OK;
}

cc_status cci_check_rvec(cci_yr *r, yaml_node_t *m, const char *in,
                         double (*R)[3], cc_error *err)
{
	double w[3], wf[3];
	char key[64];
	cc_status s;

	if (cci_yr_get(r, m, "rvec") == NULL)
		return CC_OK;
	if ((s = cci_rd_vec(r, m, in, "rvec", wf, 3, err)) != CC_OK)
		return s;
	cc_rotation_log(&R[0][0], w);
	snprintf(key, sizeof key, "%s%srvec", in ? in : "", in ? "." : "");
	return agree(r, cci_rd_at(r, m, "rvec"), key, wf, w, 3, 1, err);
}

/* camera_center and projection_matrix, when the file has them. */
static cc_status check_pose_keys(cci_yr *r, yaml_node_t *root,
                                 const cc_calib *c, cc_error *err)
{
	double O[3], Of[3], M[3][4], Mf[12], scale;
	cc_status s;

	cc_camera_center(&c->cam, O);
	scale = fmax(cci_norm3(O), cci_norm3(c->cam.t));
	if (cci_yr_get(r, root, "camera_center") != NULL &&
	    ((s = cci_rd_vec(r, root, NULL, "camera_center", Of, 3, err)) ||
	     (s = agree(r, cci_rd_at(r, root, "camera_center"),
	                "camera_center", Of, O, 3, scale, err))))
		return s;
	if (cci_yr_get(r, root, "projection_matrix") == NULL)
		return CC_OK;
	cc_camera_M(&c->cam, M);
	scale = 0;
	for (int i = 0; i < 12; i++)
		scale = fmax(scale, fabs(M[i / 4][i % 4]));
	if ((s = cci_rd_rows(r, root, NULL, "projection_matrix", Mf, 3, 4,
	                     err)))
		return s;
	return agree(r, cci_rd_at(r, root, "projection_matrix"),
	             "projection_matrix", Mf, &M[0][0], 12, scale, err);
}

cc_status cci_check_derived(cci_yr *r, yaml_node_t *root, const cc_calib *c,
                            cc_error *err)
{
	const cc_intrinsics *in = &c->cam.in;
	double d[2] = { in->alpha / in->beta, fabs(in->theta_deg - 90) }, f[2];
	yaml_node_t *m = cci_yr_get(r, root, "intrinsics");
	cc_status s;

	if (c->cam.mirrored != (in->beta < 0))
		return cci_fail(err, CC_ERR_FORMAT, r->name,
		                cci_rd_at(r, root, "mirrored"),
		                "'mirrored: %s' disagrees with beta = %.17g (a "
		                "mirrored pixel frame has beta < 0)",
		                c->cam.mirrored ? "true" : "false", in->beta);
	if (cci_yr_get(r, m, "aspect_ratio") != NULL &&
	    ((s = cci_rd_num(r, m, "intrinsics", "aspect_ratio", &f[0], err)) ||
	     (s = agree(r, cci_rd_at(r, m, "aspect_ratio"),
	                "intrinsics.aspect_ratio", f, d, 1, 0, err))))
		return s;
	if (cci_yr_get(r, m, "skew_deg") != NULL &&
	    ((s = cci_rd_num(r, m, "intrinsics", "skew_deg", &f[1], err)) ||
	     (s = agree(r, cci_rd_at(r, m, "skew_deg"), "intrinsics.skew_deg",
	                f + 1, d + 1, 1, 1e-9, err))))
		return s;
	if (!c->has_pose)
		return CC_OK;
	if ((s = cci_check_rvec(r, root, NULL, (double (*)[3])c->cam.R, err)))
		return s;
	return check_pose_keys(r, root, c, err);
}

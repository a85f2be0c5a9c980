/*
 * calibrate_rig.c - `camcal calibrate --rig`: each camera's views, paired
 * by position (the k-th view of every camera is instant k; --skip, and an
 * image of a corners.vnl without a board, is an instant the camera
 * missed), one calibration of the rig, the rectification of a pair whose
 * image size is known, and the rig's file (one per camera for ROS).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "calibrate.h"
#include "cli.h"
#include "views.h"

typedef struct {
	viewset v[CC_RIG_MAXCAMS];
	cc_view_data *d[CC_RIG_MAXCAMS];
	cc_rig_input in[CC_RIG_MAXCAMS];
	cc_rig *r;
	int ncams, ninst;
} rig_mem;

static void rig_free(rig_mem *m)
{
	for (int k = 0; k < m->ncams; k++) {
		views_free(&m->v[k]);
		free(m->d[k]);
	}
	free(m->r);
}

/* Every camera's views; 0, or -1 after a message. */
static int rig_load(const options *o, rig_mem *m)
{
	m->ncams = o->ncams;
	for (int k = 0; k < o->ncams; k++) {
		const struct rig_camera *c = &o->cams[k];
		m->v[k].keep_empty = 1;
		for (int j = 0; j < c->nfiles; j++)
			if (c->files[j] == NULL ? views_skip(&m->v[k])
			    : views_load(&m->v[k], c->files[j],
			                 o->board.cols ? &o->board : NULL))
				return -1;
		if (m->v[k].n > m->ninst)
			m->ninst = m->v[k].n;
	}
	for (int k = 0; k < o->ncams; k++)
		if (m->v[k].n < m->ninst) {
			cli_msg("warning: camera %s has %d views for %d instants: the "
			        "last %d count as missed (a view missing from the list "
			        "shifts the instants after it: --skip, or a "
			        "corners.vnl line 'IMAGE - - -', holds its place)",
			        o->cams[k].name, m->v[k].n, m->ninst,
			        m->ninst - m->v[k].n);
		}
	for (int k = 0; k < o->ncams; k++) {
		cc_rig_input *in = &m->in[k];
		if ((m->d[k] = calloc((size_t)m->ninst, sizeof *m->d[k])) == NULL)
			return cli_msg("out of memory"), -1;
		options sz = *o;
		sz.width = o->cams[k].width, sz.height = o->cams[k].height;
		for (int j = 0; j < m->v[k].n; j++) {
			m->d[k][j].pts = m->v[k].pts[j].p;
			m->d[k][j].n = m->v[k].pts[j].n;
			check_size(&sz, m->d[k][j].pts, m->d[k][j].n, m->v[k].names[j]);
		}
		in->name = o->cams[k].name;
		in->views = m->d[k];
		in->opts = o->cams[k].co;
		in->width = o->cams[k].width, in->height = o->cams[k].height;
	}
	if ((m->r = calloc(1, sizeof *m->r)) == NULL)
		return cli_msg("out of memory"), -1;
	return 0;
}

/*
 * The pair's rectification, a by-product of the calibration: when it
 * cannot be made (a camera that would look backwards, a lens that folds
 * inside the image) or means nothing (a baseline within 3 sigma of 0),
 * a warning says why and the rig is written without it.
 */
static void rectify(const options *o, cc_rig *r)
{
	cc_rig_camera *b = &r->cams[1];
	cc_error e;
	cc_status s;

	if (b->sigma_baseline > 0 && b->baseline < 3 * b->sigma_baseline) {
		cli_msg("warning: not rectified: the baseline of %s and %s, %g, is "
		         "not significantly different from 0 (1-sigma %g)",
		         r->cams[0].name, b->name, b->baseline, b->sigma_baseline);
		return;
	}
	memset(&e, 0, sizeof e);
	s = cc_stereo_rectify(&r->cams[0].cam, &b->cam,
	                      (const double (*)[3])b->cam.R, b->cam.t, o->alpha,
	                      0, 0, &r->rect, &e);
	if (s != CC_OK) {
		cli_msg("warning: not rectified: %s and %s cannot be rectified "
		         "(camera 1 is %s, camera 2 %s): %.300s", r->cams[0].name,
		         b->name, r->cams[0].name, b->name, e.msg);
		return;
	}
	r->rectified = 1;
	if (r->rect.folded)
		cli_msg("warning: the rectification of %s and %s samples image "
		        "corners past a fitted lens's fold (no point was seen "
		        "there): they were taken at the fold", r->cams[0].name,
		        b->name);
}

/* The -v summary on stderr; nwarn warnings were printed before it. */
static void rig_summary(const cc_rig *r, int nwarn)
{
	fprintf(stderr, "rig: %d cameras, %d instants, %zu points\n", r->ncams,
	        r->ninstants, r->used);
	fprintf(stderr, "  RMS %.4f px, max %.4f px, noise %.4f px a "
	        "coordinate; refined in %d iterations (%s)\n", r->final.rms,
	        r->final.max, r->sigma_hat, r->lm.iterations,
	        cc_lm_reason_str(r->lm.reason));
	for (int k = 0; k < r->ncams; k++) {
		const cc_rig_camera *c = &r->cams[k];
		double K[3][3], w[3];
		cc_camera_K(&c->cam.in, K);
		fprintf(stderr, "  %s%s: fx %.3f fy %.3f cx %.3f cy %.3f, %d "
		        "views, RMS %.4f px\n", c->name, k == 0 ? " (reference)"
		        : "", K[0][0], K[1][1], K[0][2], K[1][2], c->nviews,
		        c->fit.rms);
		if (k == 0)
			continue;
		cc_rotation_log(&c->cam.R[0][0], w);
		fprintf(stderr, "    baseline %.6g, rotation %.4f deg, t [%.6g %.6g "
		        "%.6g]", c->baseline,
		        sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * 180 /
		        3.14159265358979323846, c->cam.t[0], c->cam.t[1],
		        c->cam.t[2]);
		if (c->sigma_baseline >= 0)
			fprintf(stderr, "; 1-sigma: baseline %.2g, t %.2g %.2g %.2g",
			        c->sigma_baseline, c->sigma_pose[3], c->sigma_pose[4],
			        c->sigma_pose[5]);
		else
			fprintf(stderr, "; no 1-sigma");
		fputc('\n', stderr);
	}
	if (r->rectified)
		fprintf(stderr, "  rectified (%s, alpha %g): f %.3f, principal "
		        "points (%.3f, %.3f) and (%.3f, %.3f)\n",
		        r->rect.vertical ? "vertical" : "horizontal",
		        r->rect.alpha, r->rect.P1[0][0], r->rect.P1[0][2],
		        r->rect.P1[1][2], r->rect.P2[0][2], r->rect.P2[1][2]);
	if (nwarn == 0)
		fprintf(stderr, "  warnings: none\n");
	else
		fprintf(stderr, "  warnings: %d, above\n", nwarn);
}

/* Write the file(s); 0, or -1 after a message (nothing is left). */
static int rig_write(const options *o, const cc_rig *r)
{
	cli_out out[CC_RIG_MAXCAMS], *all[CC_RIG_MAXCAMS];
	int n = o->format == CC_FMT_ROS ? r->ncams : 1, opened = 0, rc = 0;
	cc_error err;

	memset(&err, 0, sizeof err);
	for (int k = 0; k < n && rc == 0; k++) {
		char *path = NULL;
		if (o->format == CC_FMT_ROS &&
		    (path = dir_yaml(o->outdir, r->cams[k].name,
		                     strlen(r->cams[k].name))) == NULL)
			return cli_msg("out of memory"), -1;
		rc = cli_out_open(&out[k], path != NULL ? path
		                           : o->output ? o->output : "-");
		free(path);
		if (rc != 0)
			break;
		all[k] = &out[k];
		opened++;
		if (cc_rig_write(out[k].f, r, o->format, k, &err) != CC_OK) {
			cli_error(&err, CC_ERR_IO, NULL);
			rc = -1;
		}
	}
	if (rc != 0) {
		for (int k = 0; k < opened; k++)
			cli_out_abort(&out[k]);
		return -1;
	}
	return cli_out_commit_all(all, opened);
}

int calibrate_rig(const options *o)
{
	rig_mem m;
	cc_error err;
	cc_status s;
	int rc = EXIT_FAIL, nwarn0 = cli_nwarn;

	memset(&m, 0, sizeof m);
	memset(&err, 0, sizeof err);
	if (rig_load(o, &m) != 0)
		goto done;
	s = cc_calibrate_rig(m.in, m.ncams, m.ninst, m.r, NULL, &err);
	if (s != CC_OK) {
		cli_error(&err, s, NULL);
		goto done;
	}
	cli_warnings(&err);
	cli_rig_units(o->format, m.r);
	if (m.ncams == 2 && o->cams[0].width > 0 && o->cams[1].width > 0)
		rectify(o, m.r);
	if (o->verbose)
		rig_summary(m.r, cli_nwarn - nwarn0);
	if (rig_write(o, m.r) == 0)
		rc = EXIT_OK;
done:
	rig_free(&m);
	return rc;
}

/*
 * calibrate_out.c - the outputs of `camcal calibrate`: the camera file,
 * the residual table and the plot, opened before the calibration and
 * committed together after it; and the -v summary.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "calibrate.h"
#include "cli.h"
#include "report.h"

int outset_open(outset *s, const options *o, const char *campath)
{
	memset(s, 0, sizeof *s);
	if (cli_out_open(&s->cam, campath) != 0)
		return -1;
	/* a batch renames each file into place without waiting for the disk
	   (fsync): hundreds of flushes would cost a third of the run, and a
	   failure still leaves every file whole, old or new */
	s->cam.nosync = o->outdir != NULL;
	if (o->residuals != NULL) {
		if (cli_out_open(&s->res, o->residuals) != 0)
			goto fail;
		s->has_res = 1;
	}
	if (o->plot != NULL) {
		if (cli_out_open(&s->plot, o->plot) != 0)
			goto fail;
		s->has_plot = 1;
	}
	return 0;
fail:
	outset_abort(s);
	return -1;
}

/*
 * One residual line: [view] index, observed x y, predicted x y, error.
 * aff: an affine camera's prediction A P + b instead of cam's.
 */
static void residual_line(FILE *f, int view, size_t i, const cc_camera *cam,
                          const cc_affine *aff, const cc_corr *p)
{
	double r[2];
	cc_status s = CC_OK;

	if (view > 0)
		fprintf(f, "%d ", view);
	if (aff != NULL) {
		double P[3] = { p->X, p->Y, p->Z }, q[2];
		cc_affine_project(aff, P, q);
		r[0] = p->x - q[0], r[1] = p->y - q[1];
	} else {
		s = cc_residual(cam, p, r);
	}
	if (s != CC_OK)
		fprintf(f, "%zu %.17g %.17g nan nan nan\n", i, p->x, p->y);
	else
		fprintf(f, "%zu %.17g %.17g %.17g %.17g %.17g\n", i, p->x, p->y,
		        p->x - r[0], p->y - r[1], hypot(r[0], r[1]));
}

static void put_residuals(FILE *f, const cc_calib *c, const cc_points *pts,
                          const cc_view_data *d)
{
	if (d == NULL) {
		fprintf(f, "# index x y x_pred y_pred error_px\n");
		for (size_t i = 0; i < pts->n; i++)
			residual_line(f, 0, i, &c->cam, c->affine ? &c->aff : NULL,
			              &pts->p[i]);
		return;
	}
	fprintf(f, "# view index x y x_pred y_pred error_px\n");
	for (int k = 0; k < c->nviews; k++)
		for (size_t i = 0; i < d[k].n; i++)
			residual_line(f, k + 1, i, &c->views[k].cam, NULL,
			              &d[k].pts[i]);
}

static cc_status put_plot(FILE *f, const cc_calib *c, const cc_points *pts,
                          const cc_view_data *d, cc_error *err)
{
	if (d != NULL)
		return cc_svg_write_views(f, c->views, d, c->nviews, err);
	if (c->affine)
		return cc_svg_write_affine(f, &c->aff, c->cam.width, c->cam.height,
		                           pts->p, pts->n, err);
	return cc_svg_write(f, &c->cam, pts->p, pts->n, c->inliers, err);
}

int outset_write(outset *s, const options *o, const cc_calib *c,
                 const cc_points *pts, const cc_view_data *d)
{
	cc_error err;
	cc_status st;

	memset(&err, 0, sizeof err);
	st = cc_camera_write(s->cam.f, c, o->format, o->camera_name, &err);
	if (st != CC_OK) {
		cli_error(&err, st, s->cam.name ? s->cam.name : "<stdout>");
		return -1;
	}
	if (s->has_plot &&
	    (st = put_plot(s->plot.f, c, pts, d, &err)) != CC_OK) {
		cli_error(&err, st, s->plot.name ? s->plot.name : "<stdout>");
		return -1;
	}
	if (s->has_res)
		put_residuals(s->res.f, c, pts, d);
	return 0;
}

int outset_commit(outset *s)
{
	cli_out *v[3];
	int n = 0;

	if (s->has_res)
		v[n++] = &s->res;
	if (s->has_plot)
		v[n++] = &s->plot;
	v[n++] = &s->cam;
	s->has_res = s->has_plot = 0;
	return cli_out_commit_all(v, n);
}

void outset_abort(outset *s)
{
	cli_out_abort(&s->cam);
	if (s->has_res)
		cli_out_abort(&s->res);
	if (s->has_plot)
		cli_out_abort(&s->plot);
	s->has_res = s->has_plot = 0;
}

/* ------------------------------------------------------------------ */
/* -v                                                                  */

static void summary_affine(const char *name, const cc_calib *c)
{
	const cc_affine_wp *w = &c->aff.wp;

	fprintf(stderr, "%s: %zu points, affine camera\n", name, c->final.n);
	for (int r = 0; r < 2; r++)
		fprintf(stderr, "  M %s [%12.6g %12.6g %12.6g %12.6g]\n",
		        r == 0 ? "=" : " ", c->aff.M[r][0], c->aff.M[r][1],
		        c->aff.M[r][2], c->aff.M[r][3]);
	fprintf(stderr, "  weak perspective: k %.6f, s %.6f, scale %.6g px per "
	        "unit (and the sign-flipped twin)\n", w->k, w->s, w->scale);
	fprintf(stderr, "  RMS %.4f px, max %.4f px\n", c->final.rms,
	        c->final.max);
}

static void summary_camera(const cc_calib *c)
{
	double K[3][3], O[3];

	cc_camera_K(&c->cam.in, K);
	cc_camera_center(&c->cam, O);
	for (int r = 0; r < 3; r++)
		fprintf(stderr, "  K %s [%12.4f %10.4f %10.4f]\n",
		        r == 0 ? "=" : " ", K[r][0], K[r][1], K[r][2]);
	fprintf(stderr, "  aspect ratio %.6f, skew angle %.6f deg%s\n",
	        c->cam.in.alpha / c->cam.in.beta,
	        fabs(c->cam.in.theta_deg - 90),
	        c->cam.mirrored ? ", mirrored axes" : "");
	fprintf(stderr, "  camera centre (%.6g, %.6g, %.6g)\n", O[0], O[1],
	        O[2]);
}

void calibrate_summary(const char *name, const cc_calib *c,
                       char *const *files, int nwarn)
{
	if (c->affine) {
		summary_affine(name, c);
		return;
	}
	cli_put_escaped(stderr, name);
	fprintf(stderr, ": %zu points, %s fit\n", c->final.n,
	        c->nonlinear ? "nonlinear" : "linear");
	summary_camera(c);
	if (c->nonlinear)
		fprintf(stderr, "  linear RMS %.4f px; refined in %d iterations "
		        "(%s)\n", c->linear.rms, c->lm.iterations,
		        cc_lm_reason_str(c->lm.reason));
	fprintf(stderr, "  RMS %.4f px, max %.4f px", c->final.rms,
	        c->final.max);
	if (c->nonlinear)
		fprintf(stderr, ", noise %.4f px a coordinate", c->sigma_hat);
	fputc('\n', stderr);
	if (c->warp) {
		fputs("  board warp", stderr);
		for (int i = 0; i < 2; i++) { /* sigma < 0: none reported */
			fprintf(stderr, "%s %.6g", i ? ", ky" : " kx", c->warp_k[i]);
			if (c->warp_sigma[i] >= 0)
				fprintf(stderr, " +- %.2g", c->warp_sigma[i]);
		}
		fputs(" (at the centre, world units)\n", stderr);
	}
	if (c->inliers != NULL && c->nrejected > 0 && c->nviews == 0) {
		fprintf(stderr, "  rejected %zu points:", c->nrejected);
		for (size_t i = 0; i < c->ninput; i++)
			if (!c->inliers[i])
				fprintf(stderr, " %zu", i);
		fputc('\n', stderr);
	}
	cli_report(stderr, c, (const char *const *)files, nwarn, "  ");
}

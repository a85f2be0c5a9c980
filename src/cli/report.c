/*
 * report.c - the short account of a calibration that `calibrate -v` and
 * `info` share: the errors (per view), the worst points, the 1-sigma of
 * every parameter, the conditioning figures and the warnings.
 */
#include <math.h>
#include <string.h>

#include "cli.h"
#include "report.h"

#define PI 3.14159265358979323846

/* The gap above which the library warns (design §2.4). */
#define GAP_WARN 0.2
/* A thinner rig is warned about (design §2.1). */
#define THIN_WARN 1e-3

static void worst_list(FILE *f, const cc_reproj *r, int most)
{
	for (int k = 0; k < r->nworst && k < most; k++)
		fprintf(f, "%s%zu (%.3g px)", k ? ", " : "", r->worst[k].index,
		        r->worst[k].err);
}

/* A view's rejected points, by their index in the view's file. */
static void rejected_list(FILE *f, const cc_view_result *v, const char *in)
{
	size_t m = 0;

	for (size_t i = 0; v->inliers != NULL && i < v->n; i++)
		m += !v->inliers[i];
	if (m == 0)
		return;
	fprintf(f, "%s  rejected %zu points:", in, m);
	for (size_t i = 0; i < v->n; i++)
		if (!v->inliers[i])
			fprintf(f, " %zu", i);
	fputc('\n', f);
}

static void views(FILE *f, const cc_calib *c, const char *const *names,
                  const char *in)
{
	for (int k = 0; k < c->nviews; k++) {
		const cc_view_result *v = &c->views[k];
		fprintf(f, "%sview %d (", in, k + 1);
		if (names != NULL && names[k] != NULL)
			cli_put_escaped(f, names[k]);
		else if (c->view_names != NULL)
			cli_put_escaped(f, c->view_names[k]);
		fprintf(f, "%s%s): %zu points, RMS %.4f px, max %.4f px",
		        names != NULL || c->view_names != NULL ? ", " : "",
		        v->planar ? "planar" : "3D", v->fit.n, v->fit.rms,
		        v->fit.max);
		if (v->fit.nworst > 0) {
			fprintf(f, "; worst ");
			worst_list(f, &v->fit, 3);
		}
		fputc('\n', f);
		rejected_list(f, v, in);
	}
}

static void sigmas(FILE *f, const cc_calib *c, const char *in)
{
	static const char *const names[] = { "alpha", "beta", "theta", "x0",
	                                     "y0" };
	int any = 0;

	for (int i = 0; i < CC_P_COUNT; i++) {
		const char *nm = i < CC_P_D0 ? names[i]
		               : cc_dist_coef_name(c->cam.dist.model, i - CC_P_D0);
		if (c->sigma[i] < 0 || nm == NULL ||
		    (i >= CC_P_D0 && i - CC_P_D0 >= cc_dist_count(&c->cam.dist)))
			continue;
		if (!any)
			fprintf(f, "%s1-sigma: ", in);
		fprintf(f, "%s%s %.3g%s", any++ ? ", " : "", nm,
		        i == CC_P_THETA ? c->sigma[i] * 180 / PI : c->sigma[i],
		        i == CC_P_THETA ? " deg" : i < CC_P_D0 ? " px" : "");
	}
	if (any)
		fputc('\n', f);
}

/* The strongest correlation of the covariance: its value, the pair. */
static double strongest(const cc_calib *c, int *pa, int *pb)
{
	const cc_covariance *cv = &c->cov;
	double best = 0;

	*pa = *pb = -1;
	/* the lens's parameters: the pose trades off with the principal
	   point by its nature (a turn of the frame against a shift) */
	for (int a = 0; a < cv->n && cv->idx[a] < CC_P_COUNT; a++)
		for (int b = 0; b < a; b++) {
			double s = sqrt(cv->C[a * cv->n + a] * cv->C[b * cv->n + b]);
			double r = s > 0 ? cv->C[a * cv->n + b] / s : 0;
			if (fabs(r) > fabs(best))
				best = r, *pa = cv->idx[b], *pb = cv->idx[a];
		}
	return best;
}

static void conditioning(FILE *f, const cc_calib *c, const char *in)
{
	int a, b, any = 0;
	double r = strongest(c, &a, &b);

	if (c->dlt.sv[0] > 0) {
		fprintf(f, "%sconditioning: DLT condition %.3g, null-space gap "
		        "%.3g (warned above %g), planarity %.3g", in, c->dlt.cond,
		        c->dlt.gap, GAP_WARN, c->dlt.planarity);
		any = 1;
	}
	if (a >= 0) {
		fprintf(f, "%s%s strongest correlation %s-%s %.4f",
		        any ? ";" : in, any ? "" : "conditioning:",
		        cc_param_name(c->cam.dist.model, a),
		        cc_param_name(c->cam.dist.model, b), r);
		any = 1;
	}
	if (any)
		fputc('\n', f);
}

/* What a file's figures warn of (info: the run's messages are gone). */
static int derived_warnings(FILE *f, const cc_calib *c, const char *in)
{
	int n = 0;

	if (c->dlt.sv[0] > 0 && c->dlt.gap > GAP_WARN && ++n)
		fprintf(f, "%swarning: the DLT null-space gap is %.3g: near a "
		        "degenerate configuration, the 1-sigma may be far too "
		        "small\n", in, c->dlt.gap);
	if (c->dlt.sv[0] > 0 && c->dlt.planarity < THIN_WARN && ++n)
		fprintf(f, "%swarning: the points are nearly coplanar "
		        "(planarity %.3g)\n", in, c->dlt.planarity);
	if (c->nonlinear && c->cov.n == 0 && c->sigma[CC_P_ALPHA] < 0 && ++n)
		fprintf(f, "%swarning: no uncertainty: the data do not determine "
		        "every parameter\n", in);
	if (c->cam.mirrored && ++n)
		fprintf(f, "%swarning: the pixel frame is mirrored (beta < 0)\n",
		        in);
	return n;
}

void cli_report(FILE *f, const cc_calib *c, const char *const *names,
                int nwarn, const char *in)
{
	if (c->affine)
		return;
	if (c->final.nworst > 0) {
		fprintf(f, "%sworst points: ", in);
		worst_list(f, &c->final, CC_NWORST);
		fputc('\n', f);
	}
	views(f, c, names, in);
	if (c->nonlinear)
		sigmas(f, c, in);
	conditioning(f, c, in);
	if (nwarn < 0)
		nwarn = derived_warnings(f, c, in);
	if (nwarn == 0)
		fprintf(f, "%swarnings: none\n", in);
	else if (nwarn > 0)
		fprintf(f, "%swarnings: %d%s\n", in, nwarn,
		        in[0] != '\0' ? ", above" : "");
}

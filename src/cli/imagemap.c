/*
 * imagemap.c - figures over an image grid for the command line: the
 * 1-sigma map of `info --sigma-map` (design §4.13).  The grid's nodes are
 * (i w / (n - 1), j h / (n - 1)), corners and edges included.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "imagemap.h"

int map_ray(const cc_camera *cam, double u, double v, double z, double X[3])
{
	double p[2] = { u, v }, xd[2], r[3], len;

	cc_camera_ray(&cam->in, p, xd);
	if (cc_undistort_ray(&cam->dist, xd, r) != CC_OK)
		return -1;
	len = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
	if (!(len > 0))
		return -1;
	/* depth z in front; a fisheye ray at or past 90 degrees: distance z */
	for (int i = 0; i < 3; i++)
		X[i] = r[i] * (r[2] > 1e-6 * len ? z / r[2] : z / len);
	return 0;
}

double map_default_depth(const cc_calib *c)
{
	double z = 0;

	if (!c->has_pose)
		return 1;
	if (c->nviews <= 0)
		return c->cam.t[2] > 0 ? c->cam.t[2] : 1;
	for (int v = 0; v < c->nviews; v++)
		z += c->views[v].cam.t[2] / c->nviews;
	return z > 0 ? z : 1;
}

/* The ellipse's major semi-axis, sqrt of S's larger eigenvalue (hypot:
   d^2 would overflow long before S does). */
static double major(const double S[3])
{
	double m = S[0] / 2 + S[2] / 2, d = S[0] / 2 - S[2] / 2;

	return sqrt(m + hypot(d, S[1]));
}

double map_rho(const double S[3], double sx, double sy)
{
	double r = sx > 0 && sy > 0 ? S[1] / sx / sy : 0;

	/* rounding may leave |rho| an ulp or two above 1 */
	return r > 1 ? 1 : r < -1 ? -1 : r;
}

int map_sigma(const cc_calib *c, const map_opts *mo, FILE *table,
              double *val)
{
	const cc_camera *cam = &c->cam;
	int n = mo->grid;

	fprintf(table, "# 1-sigma of the projection in pixels (first order, "
	        "design 4.13): camera-frame points at depth %.17g, a %d x %d "
	        "grid over %d x %d px\n# u v sigma sx sy rho (sigma: the "
	        "ellipse's major semi-axis)\n", mo->depth, n, n, cam->width,
	        cam->height);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double u = (double)cam->width * i / (n - 1);
			double v = (double)cam->height * j / (n - 1);
			double X[3], p[2], S[3], sx, sy;
			val[j * n + i] = NAN;
			if (map_ray(cam, u, v, mo->depth, X) != 0 ||
			    cc_project_cov(c, X, 1, p, S, NULL) != CC_OK) {
				fprintf(table, "%.17g %.17g nan nan nan nan\n", u, v);
				continue;
			}
			sx = sqrt(S[0]), sy = sqrt(S[2]);
			val[j * n + i] = major(S);
			fprintf(table, "%.17g %.17g %.17g %.17g %.17g %.17g\n", u, v,
			        val[j * n + i], sx, sy,
			        map_rho(S, sx, sy));
		}
	return ferror(table) ? -1 : 0;
}

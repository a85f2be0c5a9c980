/*
 * fisheye_init.c - the starting camera of a fisheye calibration (design
 * §3.10).
 *
 * 1. The principal point c, from the radial alignment constraint: every
 *    radially symmetric lens, a fisheye past 180 degrees included, maps
 *    a ray to a pixel on the image line through c in the direction of
 *    K2 (Xc, Yc), K2 the upper-left 2 x 2 of K.  With A.P = Yc and
 *    B.P = (fx Xc + s Yc) / fy for the view's 3D (or plane) points P,
 *    (x - cx) (A.P) - (y - cy) (B.P) = 0, which is linear in
 *    (A, B, C = -cx A + cy B): x (A.P) - y (B.P) + C.P = 0, one row per
 *    point.  Each view's null vector gives C + cx A - cy B = 0, and c
 *    is the least-squares solution over all views.  (A pinhole lens
 *    leaves c undetermined here; so does a fisheye used at small angles,
 *    which is why the pixel centroid is tried as well.)
 * 2. The focal length f of the equidistant model (theta = |p - c| / f,
 *    k = 0, unit aspect, no skew) by a search over f: for each f every
 *    pixel becomes a unit ray, each view's pose follows linearly from
 *    ray x (M P) = 0 (a 3 x 4 M for a 3D view, a 3 x 3 H on the plane
 *    for a planar one), and the total squared reprojection error under
 *    the equidistant model is the figure minimised: a log grid, then a
 *    golden-section search about its best point.
 * All systems are Hartley-normalised and folded (linalg.c); nothing is
 * stored per point beyond the caller's correspondences.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "fisheye_init.h"
#include "linalg.h"
#include "model.h"
#include "planar.h"
#include "robust.h"
#include "spread.h"

#define COPLANAR \
	"one view of a planar target does not determine a fisheye camera; " \
	"use a non-coplanar rig, or calibrate 3 or more views of the plane " \
	"jointly"

enum { GRID = 24, GOLDEN = 16, MIN3D = 12, MINPLANAR = 9 };

typedef struct {
	cci_view *v;
	int planar;
	int nq;           /* 4 (X, Y, Z, 1) or 3 (X', Y', 1) */
	double T[4][4];   /* world -> plane frame (planar) */
	double c[3], s;   /* Hartley normalisation of the world points */
	double R[3][3], t[3]; /* the pose of the last focal length tried */
} fview;

typedef struct {
	fview *f;
	int nv;
	double m[2], s2;  /* Hartley normalisation of all the pixels */
	double c[2];      /* principal point tried */
	double my;        /* +1, or -1 for a mirrored pixel frame (y up) */
} fset;

static int used(const cci_view *v, size_t i)
{
	return v->mask == NULL || v->mask[i];
}

/* The normalised world coordinates of point i of a view (nq of them). */
static void wpoint(const fview *f, const cc_corr *p, double q[4])
{
	double P[3] = { p->X, p->Y, p->Z };

	if (f->planar) {
		for (int i = 0; i < 2; i++)
			q[i] = f->s * (f->T[i][0] * P[0] + f->T[i][1] * P[1] +
			               f->T[i][2] * P[2] + f->T[i][3] - f->c[i]);
		q[2] = 1;
		return;
	}
	for (int i = 0; i < 3; i++)
		q[i] = f->s * (P[i] - f->c[i]);
	q[3] = 1;
}

/* Classify one view and normalise its world points. */
static cc_status view_setup(cci_view *v, int single, fview *f,
                            cc_error *err)
{
	cci_spread w;
	cci_hartley h;
	double thick = 0;
	size_t n = 0;
	cc_status s;

	memset(f, 0, sizeof *f);
	f->v = v;
	for (size_t i = 0; i < v->n; i++)
		n += used(v, i);
	if (single) {
		if (n < MIN3D)
			return cci_fail(err, CC_ERR_TOOFEW, NULL, 0, "%zu points: a "
			               "fisheye camera needs at least %d", n, MIN3D);
		s = cci_rig_check(v->pts, v->n, v->mask, "a fisheye camera",
		                  COPLANAR, &h, &thick, err);
		memcpy(f->c, h.c3, sizeof h.c3);
		f->s = h.s3, f->nq = 4;
		return s;
	}
	s = v->mask == NULL ? cci_plane_frame(v->pts, v->n, f->T, &thick, err)
	                    : CC_ERR_DEGENERATE;
	f->planar = s == CC_OK;
	if (s != CC_OK && (s != CC_ERR_DEGENERATE || !(thick >= CCI_PLANE_TOL)))
		return s;
	if (n < (size_t)(f->planar ? MINPLANAR : MIN3D))
		return cci_fail(err, CC_ERR_TOOFEW, NULL, 0, "%zu points: a "
		               "fisheye view needs at least %d", n,
		               f->planar ? MINPLANAR : MIN3D);
	if (cci_spread_of(v->pts, v->n, v->mask, f->planar ? CCI_PLANE
	                  : CCI_WORLD, f->planar ? f->T : NULL, &w) != 0)
		return cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
		               "the SVD of the view's spread failed");
	memcpy(f->c, w.c, sizeof w.c);
	f->s = w.scale, f->nq = f->planar ? 3 : 4;
	return w.scale > 0 ? CC_OK : cci_fail(err, CC_ERR_DEGENERATE, NULL, 0,
	                                      "all points of a view coincide");
}

/* Centroid and Hartley scale of all the pixels in use. */
static void pixel_norm(fset *fs)
{
	double sx = 0, sy = 0, sd = 0;
	size_t n = 0;

	for (int k = 0; k < fs->nv; k++)
		for (size_t i = 0; i < fs->f[k].v->n; i++)
			if (used(fs->f[k].v, i)) {
				sx += fs->f[k].v->pts[i].x, sy += fs->f[k].v->pts[i].y;
				n++;
			}
	fs->m[0] = n ? sx / (double)n : 0, fs->m[1] = n ? sy / (double)n : 0;
	for (int k = 0; k < fs->nv; k++)
		for (size_t i = 0; i < fs->f[k].v->n; i++)
			if (used(fs->f[k].v, i))
				sd += hypot(fs->f[k].v->pts[i].x - fs->m[0],
				            fs->f[k].v->pts[i].y - fs->m[1]);
	fs->s2 = sd > 0 ? sqrt(2) * (double)n / sd : 1;
}

/*
 * One view's radial alignment: the null vector (A, B, C) of
 * x (A.q) - y (B.q) + C.q = 0 in normalised pixels, or -1 when the view
 * does not single it out.
 */
static int radial_alignment(const fset *fs, const fview *f, double abc[12])
{
	cci_reducer r;
	double sv[12], Vt[144], q[4], row[12];
	int nq = f->nq, nc = 3 * nq;

	cci_red_init(&r, nc);
	for (size_t i = 0; i < f->v->n; i++) {
		double x, y;
		if (!used(f->v, i))
			continue;
		wpoint(f, &f->v->pts[i], q);
		x = fs->s2 * (f->v->pts[i].x - fs->m[0]);
		y = fs->s2 * (f->v->pts[i].y - fs->m[1]);
		for (int j = 0; j < nq; j++)
			row[j] = x * q[j], row[nq + j] = -y * q[j], row[2 * nq + j] = q[j];
		if (cci_red_add(&r, row) != 0)
			return -1;
	}
	if (cci_red_svd(&r, sv, Vt) != 0 || !(sv[nc - 2] > 1e-10 * sv[0]))
		return -1;
	for (int j = 0; j < nc; j++)
		abc[j] = Vt[(nc - 1) + nc * j];
	return 0;
}

/* c from every view's C + cx A - cy B = 0; -1 when no view gives it. */
static int principal_point(fset *fs)
{
	cci_reducer r;
	double sv[3], Vt[9], abc[12];
	int rows = 0;

	cci_red_init(&r, 3);
	for (int k = 0; k < fs->nv; k++) {
		int nq = fs->f[k].nq;
		if (radial_alignment(fs, &fs->f[k], abc) != 0)
			continue;
		for (int j = 0; j < nq; j++) {
			double row[3] = { abc[j], -abc[nq + j], abc[2 * nq + j] };
			if (cci_red_add(&r, row) != 0)
				return -1;
			rows++;
		}
	}
	if (rows < 3 || cci_red_svd(&r, sv, Vt) != 0 || Vt[2 + 3 * 2] == 0)
		return -1;
	fs->c[0] = fs->m[0] + Vt[2] / Vt[2 + 3 * 2] / fs->s2;
	fs->c[1] = fs->m[1] + Vt[2 + 3 * 1] / Vt[2 + 3 * 2] / fs->s2;
	return isfinite(fs->c[0]) && isfinite(fs->c[1]) ? 0 : -1;
}

/* The unit ray of pixel p under the equidistant model with f and c. */
static void ray(const fset *fs, double f, const cc_corr *p, double d[3])
{
	double u = (p->x - fs->c[0]) / f, v = fs->my * (p->y - fs->c[1]) / f;
	double th = hypot(u, v), s = th > 0 ? sin(th) / th : 1;

	d[0] = s * u, d[1] = s * v, d[2] = cos(th);
}

/*
 * The rows of d x (M q) = 0: of its three rows (dependent, their
 * combination by d vanishes) the two that leave out the largest |d_i|.
 */
static int ray_rows(cci_reducer *r, const double d[3], const double *q,
                    int nq)
{
	int skip = fabs(d[0]) >= fabs(d[1]) && fabs(d[0]) >= fabs(d[2]) ? 0
	         : fabs(d[1]) >= fabs(d[2]) ? 1 : 2;

	for (int e = 0; e < 3; e++) {
		/* row e of [d]x: component a gets +d_b, component b gets -d_a */
		int a = (e + 1) % 3, b = (e + 2) % 3;
		double row[12] = { 0 };
		if (e == skip)
			continue;
		for (int j = 0; j < nq; j++) {
			row[b * nq + j] = d[a] * q[j];
			row[a * nq + j] = -d[b] * q[j];
		}
		if (cci_red_add(r, row) != 0)
			return -1;
	}
	return 0;
}

/*
 * R, t from the normalised M = mu (R / s | R c + t) (3D) or
 * mu (r1 / s  r2 / s | r1 c0 + r2 c1 + t) (plane frame), q = s (P - c).
 * R is the rotation nearest to the left block, and t follows from the
 * last column with that R: t = m / (lam s) - R c.  Undoing the
 * normalisation first (G = M N, then t = G_last / lam) would leave the
 * left block's departure from a rotation, times c, in t: with the world
 * origin far from the points (|c| >> the points' extent) it swamps the
 * pose (design §3.10).
 */
static int pose_of(fview *fv, double M[3][4])
{
	double Q[3][3], R[3][3], t[3], lam = 0;
	int nq = fv->nq, np = nq - 1;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			Q[i][j] = j < np ? M[i][j] : 0;
	if (fv->planar) {
		double h1[3] = { M[0][0], M[1][0], M[2][0] };
		double h2[3] = { M[0][1], M[1][1], M[2][1] }, h3[3];
		lam = (sqrt(cci_dot3(h1, h1)) + sqrt(cci_dot3(h2, h2))) / 2;
		cci_cross3(h1, h2, h3);
		for (int i = 0; i < 3; i++)
			Q[i][2] = h3[i] / lam;
	}
	if (cci_nearest_rotation(Q, R, NULL) != CC_OK)
		return -1;
	if (!fv->planar)
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				lam += R[i][j] * Q[i][j] / 3;
	if (!(lam > 0) || !isfinite(lam) || !(fv->s > 0))
		return -1;
	for (int i = 0; i < 3; i++) {
		t[i] = M[i][np] / (lam * fv->s);
		for (int j = 0; j < np; j++)
			t[i] -= R[i][j] * fv->c[j];
	}
	if (fv->planar)
		cci_planar_pose_world(R, t, fv->T, fv->R, fv->t);
	else
		memcpy(fv->R, R, sizeof R), memcpy(fv->t, t, sizeof t);
	return 0;
}

/* A view's pose from its rays for focal length f. */
static int view_pose(const fset *fs, double f, fview *fv)
{
	cci_reducer r;
	double sv[12], Vt[144], q[4], d[3], M[3][4];
	int nq = fv->nq, nc = 3 * nq, vote = 0;

	cci_red_init(&r, nc);
	for (size_t i = 0; i < fv->v->n; i++) {
		if (!used(fv->v, i))
			continue;
		ray(fs, f, &fv->v->pts[i], d);
		wpoint(fv, &fv->v->pts[i], q);
		if (ray_rows(&r, d, q, nq) != 0)
			return -1;
	}
	if (cci_red_svd(&r, sv, Vt) != 0)
		return -1;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < nq; j++)
			M[i][j] = Vt[(nc - 1) + nc * (i * nq + j)];
	/* the sign that puts the majority of the points along their rays */
	for (size_t i = 0; i < fv->v->n; i++) {
		double e = 0;
		if (!used(fv->v, i))
			continue;
		ray(fs, f, &fv->v->pts[i], d);
		wpoint(fv, &fv->v->pts[i], q);
		for (int a = 0; a < 3; a++)
			for (int j = 0; j < nq; j++)
				e += d[a] * M[a][j] * q[j];
		vote += e > 0 ? 1 : -1;
	}
	for (int i = 0; vote < 0 && i < 3; i++)
		for (int j = 0; j < nq; j++)
			M[i][j] = -M[i][j];
	return pose_of(fv, M);
}

/* The equidistant camera of f and c with a view's pose. */
static void camera_of(const fset *fs, double f, const fview *fv,
                      cc_camera *cam)
{
	memset(cam, 0, sizeof *cam);
	cam->in.alpha = f, cam->in.beta = fs->my * f;
	cam->mirrored = fs->my < 0;
	cam->in.theta_deg = 90;
	cam->in.x0 = fs->c[0], cam->in.y0 = fs->c[1];
	cam->dist.model = CC_DIST_FISHEYE;
	memcpy(cam->R, fv->R, sizeof cam->R);
	memcpy(cam->t, fv->t, sizeof cam->t);
}

/* Sum of squared pixel errors of every view for f; a point that does
   not project costs (2 rmax)^2. */
static double cost(fset *fs, double f, double rmax)
{
	double sse = 0;

	for (int k = 0; k < fs->nv; k++) {
		fview *fv = &fs->f[k];
		cci_model_view mv;
		cc_camera cam;
		if (view_pose(fs, f, fv) != 0)
			return HUGE_VAL;
		camera_of(fs, f, fv, &cam);
		cci_model_prepare_camera(&cam, &mv);
		for (size_t i = 0; i < fv->v->n; i++) {
			double r[2];
			if (!used(fv->v, i))
				continue;
			if (cci_model_residual_v(&mv, &fv->v->pts[i], r, NULL) != 0)
				sse += 4 * rmax * rmax;
			else
				sse += r[0] * r[0] + r[1] * r[1];
		}
	}
	return isfinite(sse) ? sse : HUGE_VAL;
}

/*
 * The focal length for the principal point fs->c: grid, then golden.
 * A 3D view tells a mirrored pixel frame (y measured upwards) from a
 * plain one, so the grid runs over both signs of beta there and the
 * search keeps the better one in fs->my; a plane cannot tell them apart
 * (planar.h), and planes alone keep my = +1.
 */
static double search_f(fset *fs, double *best)
{
	double rmax = 0, lo, hi, g[GRID], e[2][GRID], a, b, x1, x2, f1, f2;
	const double phi = (sqrt(5) - 1) / 2;
	int ib = 0, sb = 0, nsign = 1;

	for (int k = 0; k < fs->nv; k++) {
		nsign = fs->f[k].planar ? nsign : 2;
		for (size_t i = 0; i < fs->f[k].v->n; i++)
			if (used(fs->f[k].v, i))
				rmax = fmax(rmax, hypot(fs->f[k].v->pts[i].x - fs->c[0],
				                        fs->f[k].v->pts[i].y - fs->c[1]));
	}
	fs->my = 1;
	if (!(rmax > 0))
		return *best = HUGE_VAL, 0;
	/* from theta_max = pi (a 360-degree lens) to 0.05 rad */
	lo = rmax / CC_PI * (1 + 1e-9), hi = rmax / 0.05;
	for (int m = 0; m < nsign; m++) {
		fs->my = m ? -1 : 1;
		for (int i = 0; i < GRID; i++) {
			g[i] = lo * pow(hi / lo, (double)i / (GRID - 1));
			e[m][i] = cost(fs, g[i], rmax);
			if (e[m][i] < e[sb][ib])
				ib = i, sb = m;
		}
	}
	fs->my = sb ? -1 : 1;
	a = g[ib > 0 ? ib - 1 : 0], b = g[ib < GRID - 1 ? ib + 1 : GRID - 1];
	x1 = b - phi * (b - a), x2 = a + phi * (b - a);
	f1 = cost(fs, x1, rmax), f2 = cost(fs, x2, rmax);
	for (int it = 0; it < GOLDEN; it++) {
		if (f1 < f2)
			b = x2, x2 = x1, f2 = f1, x1 = b - phi * (b - a),
			f1 = cost(fs, x1, rmax);
		else
			a = x1, x1 = x2, f1 = f2, x2 = a + phi * (b - a),
			f2 = cost(fs, x2, rmax);
	}
	*best = fmin(fmin(f1, f2), e[sb][ib]);
	return *best == e[sb][ib] ? g[ib] : f1 < f2 ? x1 : x2;
}

cc_status cci_fisheye_init(cci_view *views, int nviews, int *planar,
                           cc_error *err)
{
	fset fs;
	double cand[2][2], f[2], e[2] = { HUGE_VAL, HUGE_VAL }, my[2] = { 1, 1 };
	int nc = 0, b;
	cc_status s = CC_OK;

	fs.nv = nviews;
	fs.f = calloc((size_t)nviews, sizeof *fs.f);
	if (fs.f == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	for (int k = 0; k < nviews && s == CC_OK; k++)
		s = view_setup(&views[k], nviews == 1, &fs.f[k], err);
	if (s != CC_OK)
		goto out;
	pixel_norm(&fs);
	if (principal_point(&fs) == 0)
		memcpy(cand[nc++], fs.c, sizeof fs.c);
	memcpy(cand[nc++], fs.m, sizeof fs.m); /* the pixels' centroid */
	for (int i = 0; i < nc; i++) {
		memcpy(fs.c, cand[i], sizeof fs.c);
		f[i] = search_f(&fs, &e[i]);
		my[i] = fs.my;
	}
	b = nc == 2 && e[1] < e[0];
	if (!(e[b] < HUGE_VAL)) {
		s = cci_fail(err, CC_ERR_DEGENERATE, NULL, 0, "no equidistant "
		            "camera fits the points: they are not the view of "
		            "one fisheye lens");
		goto out;
	}
	memcpy(fs.c, cand[b], sizeof fs.c);
	fs.my = my[b];
	for (int k = 0; k < nviews && s == CC_OK; k++) {
		if (view_pose(&fs, f[b], &fs.f[k]) != 0)
			s = cci_fail(err, CC_ERR_NUMERIC, NULL, 0,
			            "the pose of view %d failed", k + 1);
		camera_of(&fs, f[b], &fs.f[k], views[k].cam);
		if (planar != NULL)
			planar[k] = fs.f[k].planar;
	}
out:
	free(fs.f);
	return s;
}

cc_status cci_fisheye_credible(const cci_view *views, int nviews,
                               int robust, cc_error *err)
{
	double m[2] = { 0, 0 }, d2 = 0, sse = 0, fig, spread, rho, *e = NULL;
	double thmax = 0;
	size_t n = 0, ne = 0;

	for (int k = 0; k < nviews; k++)
		for (size_t i = 0; i < views[k].n; i++)
			if (used(&views[k], i)) {
				m[0] += views[k].pts[i].x, m[1] += views[k].pts[i].y;
				n++;
			}
	if (n == 0)
		return CC_OK;
	m[0] /= (double)n, m[1] /= (double)n;
	if (robust && (e = malloc(n * sizeof *e)) == NULL)
		return cci_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	for (int k = 0; k < nviews; k++)
		for (size_t i = 0; i < views[k].n; i++) {
			const cc_corr *p = &views[k].pts[i];
			double r[2], ei;
			if (!used(&views[k], i))
				continue;
			d2 += (p->x - m[0]) * (p->x - m[0]) +
			      (p->y - m[1]) * (p->y - m[1]);
			ei = cc_residual(views[k].cam, p, r) == CC_OK
			   ? r[0] * r[0] + r[1] * r[1] : HUGE_VAL;
			{
				const cc_camera *c = views[k].cam;
				double P[3] = { p->X, p->Y, p->Z }, X[3];
				for (int a = 0; a < 3; a++)
					X[a] = cci_dot3(c->R[a], P) + c->t[a];
				thmax = fmax(thmax, atan2(hypot(X[0], X[1]), X[2]));
			}
			sse += ei;
			if (e != NULL)
				e[ne++] = sqrt(ei);
		}
	fig = e != NULL ? cci_robust_scale(e, ne) : sqrt(sse / (double)n);
	free(e);
	spread = sqrt(d2 / (double)n);
	if (!(spread > 0))
		return CC_OK;
	rho = fig / spread;
	if (!(rho <= CCI_FISHEYE_REFUSE))
		return cci_fail(err, CC_ERR_DEGENERATE, NULL, 0, "the fisheye fit "
		                "leaves an RMS error of %.3g px, %.3g of the "
		                "pixels' spread (%.4g px; more than %g): the "
		                "points are not the view of one fisheye lens, "
		                "they run past its fold, or the refinement did "
		                "not find its minimum",
		                fig, rho, spread, CCI_FISHEYE_REFUSE);
	if (rho > CCI_FISHEYE_WARN)
		cci_warn(err, "the fisheye fit leaves an RMS error of %.3g px, "
		         "%.3g of the pixels' spread (%.4g px; more than %g): "
		         "check the correspondences and the lens model", fig,
		         rho, spread, CCI_FISHEYE_WARN);
	else if (thmax * 180 / CC_PI < CCI_FISHEYE_NARROW)
		cci_warn(err, "the points reach only %.3g degrees off the axis "
		         "(below %g): so near the axis a fisheye's principal point "
		         "and coefficients are poorly determined, and their sigma "
		         "understate it", thmax * 180 / CC_PI, CCI_FISHEYE_NARROW);
	return CC_OK;
}

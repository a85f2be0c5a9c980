/*
 * svg.c - the residual plot of Figures 1.18-1.19 as a standalone SVG 1.1.
 *
 * Positions are mapped from image pixels to output units here rather than
 * by an SVG transform, so that circle sizes and stroke widths stay the same
 * whatever the image size (SVG 1.1 has no non-scaling strokes).  The pixel
 * y axis points down, as in images; a mirrored camera's points up, and the
 * drawing is flipped so that the picture still looks like the scene.
 */
#include <math.h>
#include <string.h>

#include "internal.h"

#include "svg.h"

/* What predicts the pixels: a camera, or an affine camera (aff set). */
typedef struct {
	const cc_camera *cam;  /* NULL when aff is set */
	const cc_affine *aff;  /* p = A P + b, or NULL */
	int width, height;     /* the image, 0 when unknown */
	int mirrored;          /* pixel y points up */
} svg_src;


typedef struct {
	const unsigned char *kept; /* NULL, or 0 for each rejected point */
	size_t n, failed; /* all points, and those that could not be projected */
	size_t rejected;  /* points rejected by the fit, drawn apart */
	size_t outside;   /* rejected points outside the region shown */
	size_t step, drawn; /* every step-th point is drawn, drawn in all */
	double rms, max, mean; /* pixels, over the projected points */
	double mag;    /* residual magnification */
} svg_stats;

double cci_svg_x(const svg_map *m, double x)
{
	return SVG_LEFT + (x - m->ext.x0) * m->s;
}

double cci_svg_y(const svg_map *m, double y)
{
	return SVG_TOP + (m->flip ? m->ext.y1 - y : y - m->ext.y0) * m->s;
}

/* A point outside the region shown (an infinite one too). */
static int svg_outside(const svg_map *m, double x, double y)
{
	return !(x >= m->ext.x0 && x <= m->ext.x1 && y >= m->ext.y0 &&
	         y <= m->ext.y1);
}

/*
 * The residual of one point, or 0 when it cannot be drawn: not projected,
 * or non-finite (which would poison the statistics and the coordinates).
 */
static int svg_residual(const svg_src *src, const cc_corr *c, double r[2])
{
	if (!isfinite(c->x) || !isfinite(c->y))
		return 0;
	if (src->aff != NULL) { /* observed - A P - b: never "behind" */
		double P[3] = { c->X, c->Y, c->Z }, p[2];
		cc_affine_project(src->aff, P, p);
		r[0] = c->x - p[0], r[1] = c->y - p[1];
	} else if (cc_residual(src->cam, c, r) != CC_OK) {
		return 0;
	}
	return isfinite(r[0]) && isfinite(r[1]);
}

/* The nearest (in ratio) of 1, 2, 5 x 10^k to v > 0. */
static double svg_nice_round(double v)
{
	static const double mant[] = { 1, 2, 5, 10 };
	double p = pow(10, floor(log10(v))), best = p;

	for (int i = 1; i < 4; i++)
		if (fabs(log(v / (mant[i] * p))) < fabs(log(v / best)))
			best = mant[i] * p;
	return best;
}

/* The smallest of 1, 2, 5 x 10^k that is >= v > 0 (tick spacing). */
static double svg_nice_ceil(double v)
{
	double p = pow(10, floor(log10(v)));

	/* log10 may land just below an exact power; 1.0001 absorbs that. */
	if (v <= p * 1.0001)
		return p;
	if (v <= 2 * p * 1.0001)
		return 2 * p;
	return v <= 5 * p * 1.0001 ? 5 * p : 10 * p;
}

/* A point the fit kept (all are, without a mask). */
static int svg_kept(const svg_stats *st, size_t i)
{
	return st->kept == NULL || st->kept[i];
}

/*
 * RMS and max as cc_reprojection (design §5) and the mean, over the
 * points the fit kept (the rejected ones would set the title and the
 * magnification); and the thinning.
 */
static void svg_stats_compute(const svg_src *src, const cc_corr *pts,
                              size_t n, const unsigned char *kept,
                              svg_stats *st)
{
	double sse = 0, sum = 0, max2 = 0, r[2];
	size_t good;

	memset(st, 0, sizeof *st);
	st->n = n;
	st->kept = kept;
	for (size_t i = 0; i < n; i++) {
		double e2;
		if (!svg_kept(st, i)) {
			st->rejected++;
			continue;
		}
		if (!svg_residual(src, &pts[i], r)) {
			st->failed++;
			continue;
		}
		e2 = r[0] * r[0] + r[1] * r[1];
		sse += e2;
		sum += sqrt(e2);
		if (e2 > max2)
			max2 = e2;
	}
	good = n - st->failed - st->rejected;
	st->rms = good > 0 ? sqrt(sse / (double)good) : 0;
	st->max = sqrt(max2);
	st->mean = good > 0 ? sum / (double)good : 0;
	/* Every k-th point, not a random sample: the same input, the same file. */
	st->step = n > SVG_MAXDRAW ? (n + SVG_MAXDRAW - 1) / SVG_MAXDRAW : 1;
	st->drawn = (n + st->step - 1) / st->step;
}

/*
 * The bounding box of the finite observed points the fit kept (kept NULL:
 * all); 0 when there are none.
 */
static int svg_bbox(const cc_corr *pts, size_t n, const unsigned char *kept,
                    svg_box *b)
{
	int any = 0;

	for (size_t i = 0; i < n; i++) {
		double x = pts[i].x, y = pts[i].y;
		if (!isfinite(x) || !isfinite(y) || (kept != NULL && !kept[i]))
			continue;
		if (!any) {
			b->x0 = b->x1 = x, b->y0 = b->y1 = y, any = 1;
			continue;
		}
		b->x0 = fmin(b->x0, x), b->x1 = fmax(b->x1, x);
		b->y0 = fmin(b->y0, y), b->y1 = fmax(b->y1, y);
	}
	return any;
}

/* b grown by d on every side. */
static svg_box svg_grow(svg_box b, double d)
{
	svg_box g = { b.x0 - d, b.y0 - d, b.x1 + d, b.y1 + d };

	return g;
}

/*
 * The frame (image, or the kept points' box with a margin) and the region
 * shown: the frame and every kept point, so kept points outside the image
 * show.  The points the fit dropped set neither: one wild outlier would
 * squeeze the others into a dot; svg_rejected marks those outside at the
 * edge.
 */
static void svg_regions(const svg_src *src, const cc_corr *pts, size_t n,
                        const unsigned char *kept, svg_map *m)
{
	svg_box bb;
	int any = svg_bbox(pts, n, kept, &bb);

	m->known = src->width > 0 && src->height > 0;
	if (m->known) {
		svg_box img = { 0, 0, src->width, src->height };
		m->frame = img;
		if (any) {
			img.x0 = fmin(img.x0, bb.x0), img.x1 = fmax(img.x1, bb.x1);
			img.y0 = fmin(img.y0, bb.y0), img.y1 = fmax(img.y1, bb.y1);
		}
		m->ext = svg_grow(img, 0.03 * fmax(img.x1 - img.x0,
		                                   img.y1 - img.y0));
		return;
	}
	if (!any) {
		svg_box unit = { 0, 0, 100, 100 };
		bb = unit;
	}
	/* 5% of the larger side on each side, at least 10 px for one point. */
	m->frame = svg_grow(bb, fmax(10, 0.05 * fmax(bb.x1 - bb.x0,
	                                             bb.y1 - bb.y0)));
	m->ext = m->frame;
}

/* Scale and picture size; CC_ERR_INVAL when coordinates overflow. */
static cc_status svg_layout(const svg_src *src, const cc_corr *pts,
                            size_t n, const unsigned char *kept, svg_map *m,
                            cc_error *err)
{
	double ew, eh;

	memset(m, 0, sizeof *m);
	svg_regions(src, pts, n, kept, m);
	m->flip = src->mirrored != 0;
	ew = m->ext.x1 - m->ext.x0;
	eh = m->ext.y1 - m->ext.y0;
	if (!isfinite(ew) || !isfinite(eh) || !(ew > 0) || !(eh > 0))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		               "the pixel coordinates are too large to plot");
	/* One scale for both axes, so that circles stay round. */
	m->s = fmin((SVG_W - SVG_LEFT - SVG_RIGHT) / ew, SVG_MAXPH / eh);
	m->pw = ew * m->s;
	m->ph = eh * m->s;
	m->H = ceil(SVG_TOP + m->ph + SVG_BOTTOM); /* whole units */
	return CC_OK;
}

/* Sized so the mean vector is SVG_TARGET of the frame's diagonal. */
static void svg_magnification(const svg_map *m, svg_stats *st)
{
	double diag = hypot(m->frame.x1 - m->frame.x0,
	                    m->frame.y1 - m->frame.y0);

	st->mag = 1;
	if (st->mean > 0 && isfinite(SVG_TARGET * diag / st->mean))
		st->mag = svg_nice_round(SVG_TARGET * diag / st->mean);
}

static void svg_header(FILE *f, const svg_map *m, const svg_src *src,
                       const svg_stats *st)
{
	if (m->panel < 0)
		fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\" "
		        "standalone=\"no\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
		        "version=\"1.1\" ");
	else
		fprintf(f, "<svg x=\"0\" y=\"%.0f\" ", m->yoff);
	fprintf(f, "width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
	        "font-family=\"sans-serif\" font-size=\"12\">\n"
	        "<title>camcal reprojection residuals</title>\n"
	        "<rect width=\"%.0f\" height=\"%.0f\" fill=\"white\"/>\n",
	        SVG_W, m->H, SVG_W, m->H, SVG_W, m->H);
	fprintf(f, "<text x=\"%.2f\" y=\"24\" font-size=\"16\" "
	        "font-weight=\"bold\">", SVG_LEFT);
	if (m->panel >= 0)
		fprintf(f, "View %d: ", m->panel + 1);
	fprintf(f, "Reprojection: %zu point%s, RMS %.3g px, max %.3g px",
	        st->n - st->rejected, st->n - st->rejected == 1 ? "" : "s",
	        st->rms, st->max);
	if (st->rejected > 0)
		fprintf(f, " (%zu rejected, grey crosses)", st->rejected);
	if (st->failed > 0)
		fprintf(f, ", %zu not projected (skipped)", st->failed);
	fprintf(f, "</text>\n<text x=\"%.2f\" y=\"44\" font-size=\"13\">"
	        "residuals magnified &#215;%g", SVG_LEFT, st->mag);
	if (m->known)
		fprintf(f, "; image %d &#215; %d px", src->width, src->height);
	else
		fprintf(f, "; image size unknown: frame of the points");
	if (m->flip)
		fprintf(f, "; mirrored: pixel y up");
	if (st->outside > 0)
		fprintf(f, "; %zu rejected beyond the frame, circled at its edge",
		        st->outside);
	if (st->step > 1)
		fprintf(f, "; 1 point in %zu drawn (%zu of %zu)", st->step,
		        st->drawn, st->n);
	fprintf(f, "</text>\n<defs><clipPath id=\"plot%d\"><rect x=\"%.2f\" "
	        "y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/></clipPath></defs>\n",
	        m->panel + 1, SVG_LEFT, SVG_TOP, m->pw, m->ph);
}

/* Grey surroundings, the image white: points outside it stand out. */
void cci_svg_frame(FILE *f, const svg_map *m)
{
	const svg_box *b = &m->frame;
	double ytop = m->flip ? b->y1 : b->y0;

	fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
	        "fill=\"%s\"/>\n", SVG_LEFT, SVG_TOP, m->pw, m->ph,
	        m->known ? "#e8e8e8" : "white");
	if (m->known)
		fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
		        "height=\"%.2f\" fill=\"white\" stroke=\"#555\" "
		        "stroke-width=\"1\"/>\n", cci_svg_x(m, b->x0), cci_svg_y(m, ytop),
		        (b->x1 - b->x0) * m->s, (b->y1 - b->y0) * m->s);
}

/* Ticks every step pixels along one axis; y is 1 for the vertical axis. */
static void svg_ticks(FILE *f, const svg_map *m, int y, double step,
                      int decimals)
{
	double lo = y ? m->ext.y0 : m->ext.x0, hi = y ? m->ext.y1 : m->ext.x1;
	double base = SVG_TOP + m->ph;

	double k0 = ceil(lo / step);

	/* v = (k0 + k) step, not v += step, which drifts; 200 bounds it. */
	for (int k = 0; k < 200 && (k0 + k) * step <= hi; k++) {
		double v = (k0 + k) * step, p;
		if (v == 0)
			v = 0; /* no "-0" label */
		if (y) {
			p = cci_svg_y(m, v);
			fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" "
			        "y2=\"%.2f\"/><text x=\"%.2f\" y=\"%.2f\" "
			        "text-anchor=\"end\" stroke=\"none\">%.*f</text>\n",
			        SVG_LEFT - 5, p, SVG_LEFT, p, SVG_LEFT - 8, p + 4,
			        decimals, v);
		} else {
			p = cci_svg_x(m, v);
			fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" "
			        "y2=\"%.2f\"/><text x=\"%.2f\" y=\"%.2f\" "
			        "text-anchor=\"middle\" stroke=\"none\">%.*f</text>\n",
			        p, base, p, base + 5, p, base + 18, decimals, v);
		}
	}
}

/* The axis box, ticks about every 80 output units, and the axis names. */
void cci_svg_axes(FILE *f, const svg_map *m)
{
	double step = svg_nice_ceil(80 / m->s);
	int decimals = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);

	fprintf(f, "<g stroke=\"black\" stroke-width=\"1\" fill=\"black\">\n"
	        "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
	        "fill=\"none\"/>\n", SVG_LEFT, SVG_TOP, m->pw, m->ph);
	svg_ticks(f, m, 0, step, decimals);
	svg_ticks(f, m, 1, step, decimals);
	fprintf(f, "</g>\n<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">"
	        "x (pixels)</text>\n", SVG_LEFT + m->pw / 2,
	        SVG_TOP + m->ph + 34);
	fprintf(f, "<text transform=\"translate(16 %.2f) rotate(-90)\" "
	        "text-anchor=\"middle\">y (pixels, %s)</text>\n",
	        SVG_TOP + m->ph / 2, m->flip ? "up" : "down");
}

/*
 * Residual vectors, observed to predicted, magnified: one path, so a long
 * input costs one short "M x y l dx dy" per point.  The observed end is in
 * the plot; the other is cut at SVG_FAR, keeping the direction, so that a
 * wild outlier cannot write a number no viewer parses; the clip hides it.
 */
static void svg_vectors(FILE *f, const svg_src *src, const cc_corr *pts,
                        const svg_map *m, const svg_stats *st)
{
	int open = 0;
	double r[2];

	for (size_t i = 0; i < st->n; i += st->step) {
		double dx, dy, len;
		if (!svg_kept(st, i) || !svg_residual(src, &pts[i], r))
			continue;
		dx = -r[0] * st->mag * m->s;
		dy = (m->flip ? r[1] : -r[1]) * st->mag * m->s;
		len = fmax(fabs(dx), fabs(dy));
		if (len > SVG_FAR)
			dx *= SVG_FAR / len, dy *= SVG_FAR / len;
		if (!open)
			fprintf(f, "<path clip-path=\"url(#plot%d)\" fill=\"none\" "
			        "stroke=\"#d62728\" stroke-width=\"1.2\" d=\"",
			        m->panel + 1);
		open = 1;
		fprintf(f, "M%.2f %.2fl%.2f %.2f\n", cci_svg_x(m, pts[i].x),
		        cci_svg_y(m, pts[i].y), dx, dy);
	}
	if (open)
		fprintf(f, "\"/>\n");
}

/* Observed points (open circles) and reprojected ones (dots). */
static void svg_points(FILE *f, const svg_src *src, const cc_corr *pts,
                       const svg_map *m, const svg_stats *st, int predicted)
{
	double r[2];

	fprintf(f, predicted ? "<g fill=\"black\" stroke=\"none\">\n"
	                     : "<g fill=\"none\" stroke=\"#1f5fbf\" "
	                       "stroke-width=\"1\">\n");
	for (size_t i = 0; i < st->n; i += st->step) {
		double x, y;
		if (!svg_kept(st, i) || !svg_residual(src, &pts[i], r))
			continue;
		x = pts[i].x - (predicted ? r[0] : 0);
		y = pts[i].y - (predicted ? r[1] : 0);
		/* A prediction outside the plot would be clipped anyway. */
		if (x < m->ext.x0 || x > m->ext.x1 || y < m->ext.y0 ||
		    y > m->ext.y1)
			continue;
		fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%s\"/>\n",
		        cci_svg_x(m, x), cci_svg_y(m, y), predicted ? "1.6" : "3.5");
	}
	fprintf(f, "</g>\n");
}

/*
 * The rejected points: grey crosses where they were observed; one outside
 * the region shown (it does not set the frame) is clamped to its edge and
 * circled there, in the direction it lies.
 */
static void svg_rejected(FILE *f, const cc_corr *pts, const svg_map *m,
                         const svg_stats *st)
{
	int edge = 0;

	if (st->rejected == 0)
		return;
	fprintf(f, "<path clip-path=\"url(#plot%d)\" fill=\"none\" "
	        "stroke=\"#888\" stroke-width=\"1.2\" d=\"", m->panel + 1);
	for (size_t i = 0; i < st->n; i += st->step) {
		double x = pts[i].x, y = pts[i].y;
		if (svg_kept(st, i) || isnan(x) || isnan(y))
			continue;
		if (svg_outside(m, x, y)) {
			edge = 1;
			x = fmin(fmax(x, m->ext.x0), m->ext.x1);
			y = fmin(fmax(y, m->ext.y0), m->ext.y1);
		}
		fprintf(f, "M%.2f %.2fl6 6m0 -6l-6 6\n", cci_svg_x(m, x) - 3,
		        cci_svg_y(m, y) - 3);
	}
	fprintf(f, "\"/>\n");
	if (!edge)
		return;
	fprintf(f, "<g fill=\"none\" stroke=\"#888\" stroke-width=\"1\">\n");
	for (size_t i = 0; i < st->n; i += st->step) {
		double x = pts[i].x, y = pts[i].y;
		if (svg_kept(st, i) || isnan(x) || isnan(y) || !svg_outside(m, x, y))
			continue;
		x = fmin(fmax(x, m->ext.x0), m->ext.x1);
		y = fmin(fmax(y, m->ext.y0), m->ext.y1);
		fprintf(f, "<circle class=\"outside\" cx=\"%.2f\" cy=\"%.2f\" "
		        "r=\"6\"/>\n", cci_svg_x(m, x), cci_svg_y(m, y));
	}
	fprintf(f, "</g>\n");
}

/* The legend, with a bar giving the magnified length of a round residual. */
static void svg_legend(FILE *f, const svg_map *m, const svg_stats *st)
{
	double y = SVG_TOP + m->ph + 58, x = SVG_LEFT + 8;
	double bar = svg_nice_round(40 / (st->mag * m->s)); /* pixels */
	double len = bar * st->mag * m->s;

	fprintf(f, "<g font-size=\"12\">\n"
	        "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3.5\" fill=\"none\" "
	        "stroke=\"#1f5fbf\"/><text x=\"%.2f\" y=\"%.2f\">observed</text>\n",
	        x, y, x + 10, y + 4);
	x += 90;
	fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"1.6\" fill=\"black\"/>"
	        "<text x=\"%.2f\" y=\"%.2f\">reprojected</text>\n",
	        x, y, x + 10, y + 4);
	x += 110;
	fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
	        "stroke=\"#d62728\" stroke-width=\"1.2\"/><text x=\"%.2f\" "
	        "y=\"%.2f\">residual, observed to predicted, &#215;%g "
	        "(this bar: %g px)</text>\n</g>\n",
	        x, y, x + len, y, x + len + 8, y + 4, st->mag, bar);
}

/* One picture, or one panel of a stack (m->panel, m->yoff set). */
static void svg_draw(FILE *f, const svg_src *src, const cc_corr *pts,
                     size_t n, const unsigned char *kept, svg_map *m)
{
	svg_stats st;

	svg_stats_compute(src, pts, n, kept, &st);
	for (size_t i = 0; i < n; i++)
		st.outside += !svg_kept(&st, i) && !isnan(pts[i].x) &&
		              !isnan(pts[i].y) && svg_outside(m, pts[i].x, pts[i].y);
	svg_magnification(m, &st);
	svg_header(f, m, src, &st);
	cci_svg_frame(f, m);
	cci_svg_axes(f, m);
	/* Vectors under the circles, dots on top, as in the chapter's figures. */
	svg_vectors(f, src, pts, m, &st);
	svg_points(f, src, pts, m, &st, 0);
	svg_points(f, src, pts, m, &st, 1);
	svg_rejected(f, pts, m, &st);
	svg_legend(f, m, &st);
	fprintf(f, "</svg>\n");
}

static svg_src svg_camera(const cc_camera *cam)
{
	svg_src src = { cam, NULL, cam->width, cam->height, cam->mirrored };

	return src;
}

/* One picture of src's residuals. */
static cc_status svg_write_one(FILE *f, const svg_src *src,
                               const cc_corr *pts, size_t n,
                               const unsigned char *kept, cc_error *err)
{
	svg_map m;
	cc_status s;

	if ((s = svg_layout(src, pts, n, kept, &m, err)) != CC_OK)
		return s;
	m.panel = -1;
	m.yoff = 0;
	svg_draw(f, src, pts, n, kept, &m);
	if (ferror(f))
		return cci_fail(err, CC_ERR_IO, NULL, 0,
		               "writing the SVG plot failed");
	return CC_OK;
}

cc_status cc_svg_write(FILE *f, const cc_camera *cam, const cc_corr *pts,
                       size_t n, const unsigned char *kept, cc_error *err)
{
	svg_src src;

	if (f == NULL || cam == NULL || (pts == NULL && n > 0))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		               "cc_svg_write: NULL argument");
	src = svg_camera(cam);
	return svg_write_one(f, &src, pts, n, kept, err);
}

cc_status cc_svg_write_affine(FILE *f, const cc_affine *a, int width,
                              int height, const cc_corr *pts, size_t n,
                              cc_error *err)
{
	svg_src src = { NULL, a, width, height, 0 };

	if (f == NULL || a == NULL || (pts == NULL && n > 0))
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		               "cc_svg_write_affine: NULL argument");
	return svg_write_one(f, &src, pts, n, NULL, err);
}
cc_status cc_svg_write_views(FILE *f, const cc_view_result *vr,
                             const cc_view_data *d, int nviews, cc_error *err)
{
	double H = 0;
	svg_map m;
	cc_status s;

	if (f == NULL || vr == NULL || d == NULL || nviews < 1)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0,
		               "cc_svg_write_views: NULL argument");
	for (int k = 0; k < nviews; k++) {
		svg_src src = svg_camera(&vr[k].cam);
		if ((s = svg_layout(&src, d[k].pts, d[k].n, vr[k].inliers, &m,
		                    err)) != CC_OK)
			return s;
		H += m.H;
	}
	fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n"
	        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" "
	        "width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\">\n",
	        SVG_W, H, SVG_W, H);
	H = 0;
	for (int k = 0; k < nviews; k++) {
		svg_src src = svg_camera(&vr[k].cam);
		svg_layout(&src, d[k].pts, d[k].n, vr[k].inliers, &m, err);
		m.panel = k;
		m.yoff = H;
		svg_draw(f, &src, d[k].pts, d[k].n, vr[k].inliers, &m);
		H += m.H;
	}
	fprintf(f, "</svg>\n");
	if (ferror(f))
		return cci_fail(err, CC_ERR_IO, NULL, 0,
		               "writing the SVG plot failed");
	return CC_OK;
}

/* svg_map.c's layout: a camera's image and points, none rejected. */
cc_status cci_svg_layout(const cc_camera *cam, const cc_corr *pts,
                         size_t n, svg_map *m, cc_error *err)
{
	svg_src src = svg_camera(cam);

	return svg_layout(&src, pts, n, NULL, m, err);
}

/*
 * svg_map.c - a figure over the image as a heat map (`info --sigma-map`,
 * `diff`): a grid of cells on a logarithmic colour scale, its colour bar,
 * the calibration points on top.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "svg.h"

#define BAR_H    14.0 /* colour bar height */
#define BAR_ROOM 26.0 /* added below the axes for the bar and its labels */

/* viridis at five stops: perceptually even, readable in grey. */
static void colour(double t, char out[8])
{
	static const double stop[5][3] = { { 68, 1, 84 }, { 59, 82, 139 },
		{ 33, 145, 140 }, { 94, 201, 98 }, { 253, 231, 37 } };
	double x = (t < 0 ? 0 : t > 1 ? 1 : t) * 4;
	int k = x >= 4 ? 3 : (int)x;
	double u = x - k;
	int c[3];

	for (int i = 0; i < 3; i++)
		c[i] = (int)lround(stop[k][i] + u * (stop[k + 1][i] - stop[k][i]));
	snprintf(out, 8, "#%02x%02x%02x", c[0], c[1], c[2]);
}

/* The finite, positive range of the values; 0 when there is none. */
static int range(const double *v, int n, double *lo, double *hi)
{
	*lo = HUGE_VAL, *hi = 0;
	for (int i = 0; i < n * n; i++)
		if (isfinite(v[i]) && v[i] > 0)
			*lo = fmin(*lo, v[i]), *hi = fmax(*hi, v[i]);
	if (!(*hi > 0))
		return 0;
	if (*hi < *lo * 1.0001) /* a flat map: a decade about it */
		*lo = *hi / 10;
	return 1;
}

static double scale_of(double v, double lo, double hi)
{
	return log(v / lo) / log(hi / lo);
}

/* Cells centred on the grid's nodes, clipped to the image. */
static void cells(FILE *f, const svg_map *m, int w, int h, int n,
                  const double *v, double lo, double hi)
{
	double dx = (double)w / (n - 1), dy = (double)h / (n - 1);

	fprintf(f, "<g stroke=\"none\" shape-rendering=\"crispEdges\">\n");
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			double x0 = fmax(0, (i - 0.5) * dx), x1 = fmin(w, (i + 0.5) * dx);
			double y0 = fmax(0, (j - 0.5) * dy), y1 = fmin(h, (j + 0.5) * dy);
			double a = cci_svg_x(m, x0), b = cci_svg_x(m, x1);
			double c = cci_svg_y(m, y0), d = cci_svg_y(m, y1);
			double val = v[j * n + i];
			char col[8] = "#bbbbbb"; /* undefined: grey */
			if (isfinite(val) && val > 0)
				colour(scale_of(fmax(val, lo), lo, hi), col);
			/* a hair wider than the cell: no seams between cells */
			fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
			        "height=\"%.2f\" fill=\"%s\"/>\n", fmin(a, b),
			        fmin(c, d), fabs(b - a) + 0.3, fabs(d - c) + 0.3, col);
		}
	fprintf(f, "</g>\n");
}

static void points(FILE *f, const svg_map *m, const cc_corr *pts, size_t n)
{
	size_t step = n > SVG_MAXDRAW ? (n + SVG_MAXDRAW - 1) / SVG_MAXDRAW : 1;

	fprintf(f, "<g fill=\"white\" stroke=\"black\" stroke-width=\"0.6\" "
	        "clip-path=\"url(#plot0)\">\n");
	for (size_t k = 0; k < n; k += step)
		if (isfinite(pts[k].x) && isfinite(pts[k].y))
			fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"1.8\"/>\n",
			        cci_svg_x(m, pts[k].x), cci_svg_y(m, pts[k].y));
	fprintf(f, "</g>\n");
}

/* A horizontal colour bar with a label at each 1-2-5 step of the scale. */
static void bar(FILE *f, const svg_map *m, double lo, double hi,
                const char *unit)
{
	double y = SVG_TOP + m->ph + 46, x0 = SVG_LEFT, len = m->pw;
	static const double mant[] = { 1, 2, 5 };

	for (int k = 0; k < 64; k++) {
		char col[8];
		colour((k + 0.5) / 64, col);
		fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
		        "height=\"%.1f\" fill=\"%s\"/>\n", x0 + len * k / 64, y,
		        len / 64 + 0.3, BAR_H, col);
	}
	fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.1f\" "
	        "fill=\"none\" stroke=\"black\"/>\n<g font-size=\"11\" "
	        "text-anchor=\"middle\">\n", x0, y, len, BAR_H);
	for (int e = (int)floor(log10(lo)); e <= (int)ceil(log10(hi)); e++)
		for (int i = 0; i < 3; i++) {
			double v = mant[i] * pow(10, e), t = scale_of(v, lo, hi);
			if (t < -1e-9 || t > 1 + 1e-9)
				continue;
			fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" "
			        "y2=\"%.2f\" stroke=\"black\"/><text x=\"%.2f\" "
			        "y=\"%.2f\">%g</text>\n", x0 + t * len, y + BAR_H,
			        x0 + t * len, y + BAR_H + 4, x0 + t * len,
			        y + BAR_H + 16, v);
		}
	fprintf(f, "</g>\n<text x=\"%.2f\" y=\"%.2f\" font-size=\"11\" "
	        "text-anchor=\"end\">%s</text>\n", x0 + len, y - 4, unit);
}

/* Text with &, < and > escaped (the callers' titles are their own). */
static void put_text(FILE *f, const char *s)
{
	for (; *s; s++)
		if (*s == '&')
			fputs("&amp;", f);
		else if (*s == '<')
			fputs("&lt;", f);
		else if (*s == '>')
			fputs("&gt;", f);
		else
			fputc(*s, f);
}

cc_status cc_svg_write_map(FILE *f, const cc_camera *cam, int n,
                           const double *val, const cc_corr *pts,
                           size_t npts, const char *title, const char *unit,
                           cc_error *err)
{
	svg_map m;
	double lo, hi;
	cc_status s;

	if (f == NULL || cam == NULL || val == NULL || n < 2 ||
	    (pts == NULL && npts > 0) || cam->width <= 0 || cam->height <= 0)
		return cci_fail(err, CC_ERR_INVAL, NULL, 0, "cc_svg_write_map: "
		               "a NULL argument, a grid below 2 x 2 or no image "
		               "size");
	if ((s = cci_svg_layout(cam, pts, npts, &m, err)) != CC_OK)
		return s;
	m.panel = -1;
	m.H += BAR_ROOM;
	if (!range(val, n, &lo, &hi))
		lo = 0.1, hi = 1;
	fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>"
	        "\n<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" "
	        "width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
	        "font-family=\"sans-serif\" font-size=\"12\">\n<title>",
	        SVG_W, m.H, SVG_W, m.H);
	put_text(f, title ? title : "");
	fprintf(f, "</title>\n<rect width=\"%.0f\" height=\"%.0f\" "
	        "fill=\"white\"/>\n<text x=\"%.2f\" y=\"24\" font-size=\"16\" "
	        "font-weight=\"bold\">", SVG_W, m.H, SVG_LEFT);
	put_text(f, title ? title : "");
	fprintf(f, "</text>\n<text x=\"%.2f\" y=\"44\" font-size=\"13\">"
	        "image %d &#215; %d px, %d &#215; %d grid, logarithmic scale "
	        "%.3g to %.3g", SVG_LEFT, cam->width, cam->height, n, n, lo, hi);
	if (npts > 0)
		fprintf(f, "; %zu calibration point%s (dots)", npts,
		        npts == 1 ? "" : "s");
	fprintf(f, "</text>\n<defs><clipPath id=\"plot0\"><rect x=\"%.2f\" "
	        "y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/></clipPath>"
	        "</defs>\n", SVG_LEFT, SVG_TOP, m.pw, m.ph);
	cci_svg_frame(f, &m);
	cells(f, &m, cam->width, cam->height, n, val, lo, hi);
	cci_svg_axes(f, &m);
	if (npts > 0)
		points(f, &m, pts, npts);
	bar(f, &m, lo, hi, unit ? unit : "");
	fprintf(f, "</svg>\n");
	if (ferror(f))
		return cci_fail(err, CC_ERR_IO, NULL, 0,
		               "writing the SVG map failed");
	return CC_OK;
}

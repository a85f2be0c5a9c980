/*
 * nist.c - reader for the NIST StRD nonlinear regression files and the
 * 27 models with hand-written derivatives (see tests/data/nist/README.md).
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nist.h"

/* Written out rather than taken from M_PI, which C99 does not define. */
#define NIST_PI 3.141592653589793238462643383279

/* ------------------------------------------------------------------ */
/* File reader                                                         */

#define LINE_MAX_LEN 512

/* What the reader knows while it walks through one file. */
typedef struct {
	const char *path;
	long line;
	int nx;
	int s_lo, s_hi; /* starting values: lines s_lo..s_hi */
	int c_lo, c_hi; /* certified values */
	int d_lo, d_hi; /* data */
	char *msg;
	size_t msglen;
	nist_data *d;
} reader;

static int fail(reader *rd, const char *fmt, ...)
{
	va_list ap;
	int used;

	used = snprintf(rd->msg, rd->msglen, "%s:%ld: ", rd->path, rd->line);
	if (used < 0 || (size_t)used >= rd->msglen)
		return -1;
	va_start(ap, fmt);
	vsnprintf(rd->msg + used, rd->msglen - (size_t)used, fmt, ap);
	va_end(ap);
	return -1;
}

static int blank(const char *s)
{
	while (isspace((unsigned char)*s))
		s++;
	return *s == '\0';
}

/*
 * Exactly count numbers in s, separated by whitespace.  strtod accepts
 * NIST's Fortran-like forms (".5000E0", "1.20196866396E-0") and skips
 * the '\r' of the CRLF line ends as whitespace.
 */
static int parse_nums(const char *s, double *v, int count)
{
	char *end;
	int i;

	for (i = 0; i < count; i++) {
		v[i] = strtod(s, &end);
		if (end == s || !isfinite(v[i]))
			return -1;
		s = end;
	}
	return blank(s) ? 0 : -1;
}

/* Header lines 5-7: "<what> (lines LO to HI)". */
static int parse_range(reader *rd, const char *s, const char *what,
                       int *lo, int *hi)
{
	const char *p = strstr(s, what);
	const char *q = strstr(s, "(lines");

	if (p == NULL || q == NULL || sscanf(q, "(lines %d to %d)", lo, hi) != 2
	    || *lo < 1 || *hi < *lo)
		return fail(rd, "expected \"%s (lines A to B)\"", what);
	return 0;
}

/* Check the ranges against each other and allocate the data arrays. */
static int setup(reader *rd)
{
	nist_data *d = rd->d;

	d->k = rd->s_hi - rd->s_lo + 1;
	d->n = rd->d_hi - rd->d_lo + 1;
	d->nx = rd->nx;
	if (d->k > NIST_MAX_K)
		return fail(rd, "%d parameters, at most %d supported", d->k,
		            NIST_MAX_K);
	/* Four summary lines follow the K parameter lines after one blank. */
	if (rd->c_lo != rd->s_lo || rd->c_hi != rd->s_hi + 5
	    || rd->d_lo <= rd->c_hi)
		return fail(rd, "inconsistent line ranges");
	d->y = malloc(sizeof *d->y * (size_t)d->n);
	d->x = malloc(sizeof *d->x * (size_t)d->n * (size_t)d->nx);
	if (d->y == NULL || d->x == NULL)
		return fail(rd, "out of memory");
	return 0;
}

/* "  bJ =  start1  start2  certified  sd" */
static int parse_param(reader *rd, const char *s)
{
	int j = (int)(rd->line - rd->s_lo);
	char label[16];
	double v[4];
	int off = 0;

	snprintf(label, sizeof label, "b%d", j + 1);
	while (isspace((unsigned char)*s))
		s++;
	if (strncmp(s, label, strlen(label)) != 0)
		return fail(rd, "expected parameter %s", label);
	s += strlen(label);
	if (sscanf(s, " =%n", &off) != 0 || off == 0
	    || parse_nums(s + off, v, 4) != 0)
		return fail(rd, "expected \"%s = start1 start2 value sd\"",
		            label);
	rd->d->start[0][j] = v[0];
	rd->d->start[1][j] = v[1];
	rd->d->cert[j] = v[2];
	rd->d->cert_sd[j] = v[3];
	return 0;
}

/* The four lines after the parameters: "<label>: number". */
static int parse_summary(reader *rd, const char *s)
{
	static const char *const labels[4] = {
		"Residual Sum of Squares:", "Residual Standard Deviation:",
		"Degrees of Freedom:", "Number of Observations:"
	};
	int i = (int)(rd->line - (rd->s_hi + 2));
	size_t len = strlen(labels[i]);
	double v;

	if (strncmp(s, labels[i], len) != 0 || parse_nums(s + len, &v, 1) != 0)
		return fail(rd, "expected \"%s number\"", labels[i]);
	switch (i) {
	case 0: rd->d->rss = v; break;
	case 1: rd->d->rsd = v; break;
	case 2: rd->d->dof = (int)v; break;
	default: rd->d->nobs = (int)v; break;
	}
	return 0;
}

static int parse_data(reader *rd, const char *s)
{
	nist_data *d = rd->d;
	int i = (int)(rd->line - rd->d_lo);
	double v[1 + NIST_MAX_X];

	if (parse_nums(s, v, 1 + d->nx) != 0)
		return fail(rd, "expected %d numbers", 1 + d->nx);
	d->y[i] = v[0];
	memcpy(d->x + (size_t)d->nx * (size_t)i, v + 1,
	       sizeof *v * (size_t)d->nx);
	return 0;
}

/* Dispatch one line by its number. */
static int parse_line(reader *rd, const char *s)
{
	long l = rd->line;

	if (l == 5)
		return parse_range(rd, s, "Starting Values", &rd->s_lo,
		                   &rd->s_hi);
	if (l == 6)
		return parse_range(rd, s, "Certified Values", &rd->c_lo,
		                   &rd->c_hi);
	if (l == 7) {
		if (parse_range(rd, s, "Data", &rd->d_lo, &rd->d_hi) != 0)
			return -1;
		return setup(rd);
	}
	if (l < 8)
		return 0;
	if (l >= rd->s_lo && l <= rd->s_hi)
		return parse_param(rd, s);
	if (l >= rd->s_hi + 2 && l <= rd->c_hi)
		return parse_summary(rd, s);
	if (l >= rd->d_lo && l <= rd->d_hi)
		return parse_data(rd, s);
	if (l > rd->d_hi && !blank(s))
		return fail(rd, "text after the data range");
	return 0;
}

/* Cross-checks once the whole file has been read. */
static int finish(reader *rd)
{
	nist_data *d = rd->d;

	if (rd->line < 7)
		return fail(rd, "truncated header");
	if (rd->line < rd->d_hi)
		return fail(rd, "file ends before line %d", rd->d_hi);
	if (d->nobs != d->n)
		return fail(rd, "%d observations certified, %d data lines",
		            d->nobs, d->n);
	/* Rat43 states 9 degrees of freedom for N - K = 11 (see README),
	 * so dof is read but not checked. */
	return 0;
}

static int read_lines(reader *rd, FILE *f)
{
	char buf[LINE_MAX_LEN];

	while (fgets(buf, sizeof buf, f) != NULL) {
		rd->line++;
		if (strchr(buf, '\n') == NULL && !feof(f))
			return fail(rd, "line too long");
		if (parse_line(rd, buf) != 0)
			return -1;
	}
	if (ferror(f))
		return fail(rd, "read error");
	return finish(rd);
}

int nist_load(const char *path, int nx, nist_data *d, char *msg,
              size_t msglen)
{
	reader rd;
	FILE *f;
	int rc;

	memset(d, 0, sizeof *d);
	memset(&rd, 0, sizeof rd);
	rd.path = path;
	rd.nx = nx;
	rd.msg = msg;
	rd.msglen = msglen;
	rd.d = d;
	if (nx < 1 || nx > NIST_MAX_X)
		return fail(&rd, "bad predictor count %d", nx);
	f = fopen(path, "rb");
	if (f == NULL)
		return fail(&rd, "cannot open: %s", strerror(errno));
	rc = read_lines(&rd, f);
	fclose(f);
	if (rc != 0)
		nist_free(d);
	return rc;
}

void nist_free(nist_data *d)
{
	free(d->y);
	free(d->x);
	memset(d, 0, sizeof *d);
}

double nist_response(const nist_problem *p, double y)
{
	return p->log_y ? log(y) : y;
}

double nist_rss(const nist_problem *p, const nist_data *d, const double *b)
{
	double s = 0.0;
	int i;

	for (i = 0; i < d->n; i++) {
		double r = nist_response(p, d->y[i])
		           - p->f(b, d->x + (size_t)d->nx * (size_t)i, NULL);
		s += r * r;
	}
	return s;
}

/* ------------------------------------------------------------------ */
/* Models.  b[0] is NIST's b1.  Each writes d f / d b_j to g when asked. */

/* Misra1a, BoxBOD: b1*(1-exp[-b2*x]) */
static double m_exp_rise(const double *b, const double *x, double *g)
{
	double e = exp(-b[1] * x[0]);

	if (g) {
		g[0] = 1.0 - e;
		g[1] = b[0] * x[0] * e;
	}
	return b[0] * (1.0 - e);
}

/* Chwirut1, Chwirut2: exp[-b1*x]/(b2+b3*x) */
static double m_chwirut(const double *b, const double *x, double *g)
{
	double e = exp(-b[0] * x[0]);
	double den = b[1] + b[2] * x[0];
	double f = e / den;

	if (g) {
		g[0] = -x[0] * f;
		g[1] = -f / den;
		g[2] = -x[0] * f / den;
	}
	return f;
}

/*
 * Sum of three decaying exponentials (Lanczos), or of `terms` of them:
 * b[2t] * exp(-b[2t+1] * x).
 */
static double exp_sum(const double *b, double x, int terms, double *g)
{
	double f = 0.0;
	int t;

	for (t = 0; t < terms; t++) {
		double e = exp(-b[2 * t + 1] * x);

		f += b[2 * t] * e;
		if (g) {
			g[2 * t] = e;
			g[2 * t + 1] = -x * b[2 * t] * e;
		}
	}
	return f;
}

/* Lanczos1-3: b1*exp(-b2*x) + b3*exp(-b4*x) + b5*exp(-b6*x) */
static double m_lanczos(const double *b, const double *x, double *g)
{
	return exp_sum(b, x[0], 3, g);
}

/* One Gaussian peak h*exp(-(x-c)^2/w^2), derivatives to g[0..2]. */
static double gauss_peak(const double *b, double x, double *g)
{
	double u = x - b[1];
	double w2 = b[2] * b[2];
	double e = exp(-u * u / w2);

	if (g) {
		g[0] = e;
		g[1] = b[0] * e * 2.0 * u / w2;
		g[2] = b[0] * e * 2.0 * u * u / (w2 * b[2]);
	}
	return b[0] * e;
}

/* Gauss1-3: b1*exp(-b2*x) + two Gaussian peaks (b3..b5, b6..b8) */
static double m_gauss(const double *b, const double *x, double *g)
{
	return exp_sum(b, x[0], 1, g) + gauss_peak(b + 2, x[0], g ? g + 2 : NULL)
	       + gauss_peak(b + 5, x[0], g ? g + 5 : NULL);
}

/* DanWood: b1*x**b2 (all x > 0) */
static double m_danwood(const double *b, const double *x, double *g)
{
	double p = pow(x[0], b[1]);

	if (g) {
		g[0] = p;
		g[1] = b[0] * p * log(x[0]);
	}
	return b[0] * p;
}

/* Misra1b: b1 * (1-(1+b2*x/2)**(-2)) */
static double m_misra1b(const double *b, const double *x, double *g)
{
	double u = 1.0 + b[1] * x[0] / 2.0;
	double inv2 = 1.0 / (u * u);

	if (g) {
		g[0] = 1.0 - inv2;
		g[1] = b[0] * x[0] * inv2 / u;
	}
	return b[0] * (1.0 - inv2);
}

/* Misra1c: b1 * (1-(1+2*b2*x)**(-.5)) */
static double m_misra1c(const double *b, const double *x, double *g)
{
	double u = 1.0 + 2.0 * b[1] * x[0];
	double s = 1.0 / sqrt(u);

	if (g) {
		g[0] = 1.0 - s;
		g[1] = b[0] * x[0] * s / u;
	}
	return b[0] * (1.0 - s);
}

/* Misra1d: b1*b2*x*((1+b2*x)**(-1)) */
static double m_misra1d(const double *b, const double *x, double *g)
{
	double u = 1.0 + b[1] * x[0];

	if (g) {
		g[0] = b[1] * x[0] / u;
		g[1] = b[0] * x[0] / (u * u);
	}
	return b[0] * b[1] * x[0] / u;
}

/*
 * Rational function (b[0] + b[1] x + ... + b[p-1] x^(p-1)) /
 * (1 + b[p] x + ... + b[p+q-1] x^q), for Kirby2, Hahn1 and Thurber.
 */
static double rational(const double *b, double x, int p, int q, double *g)
{
	double num = 0.0, den = 1.0, xp = 1.0;
	int j;

	for (j = 0; j < p; j++, xp *= x)
		num += b[j] * xp;
	for (j = 0, xp = x; j < q; j++, xp *= x)
		den += b[p + j] * xp;
	if (g) {
		for (j = 0, xp = 1.0; j < p; j++, xp *= x)
			g[j] = xp / den;
		for (j = 0, xp = x; j < q; j++, xp *= x)
			g[p + j] = -num * xp / (den * den);
	}
	return num / den;
}

/* Kirby2: (b1 + b2*x + b3*x**2) / (1 + b4*x + b5*x**2) */
static double m_kirby2(const double *b, const double *x, double *g)
{
	return rational(b, x[0], 3, 2, g);
}

/* Hahn1, Thurber: cubic / cubic */
static double m_cubic_cubic(const double *b, const double *x, double *g)
{
	return rational(b, x[0], 4, 3, g);
}

/* Nelson: log[y] = b1 - b2*x1 * exp[-b3*x2] */
static double m_nelson(const double *b, const double *x, double *g)
{
	double e = exp(-b[2] * x[1]);

	if (g) {
		g[0] = 1.0;
		g[1] = -x[0] * e;
		g[2] = b[1] * x[0] * x[1] * e;
	}
	return b[0] - b[1] * x[0] * e;
}

/* MGH17: b1 + b2*exp[-x*b4] + b3*exp[-x*b5] */
static double m_mgh17(const double *b, const double *x, double *g)
{
	double e4 = exp(-x[0] * b[3]);
	double e5 = exp(-x[0] * b[4]);

	if (g) {
		g[0] = 1.0;
		g[1] = e4;
		g[2] = e5;
		g[3] = -x[0] * b[1] * e4;
		g[4] = -x[0] * b[2] * e5;
	}
	return b[0] + b[1] * e4 + b[2] * e5;
}

/*
 * Roszman1: b1 - b2*x - arctan[b3/(x-b4)]/pi, as NIST prints it, so that
 * NIST's certified b1 = 0.20196866396 fits (Ceres's atan2 form needs b1+1).
 * d/du arctan(u) = 1/(1+u^2) folds into 1/((x-b4)^2 + b3^2).
 */
static double m_roszman1(const double *b, const double *x, double *g)
{
	double v = x[0] - b[3];
	double q = NIST_PI * (v * v + b[2] * b[2]);

	if (g) {
		g[0] = 1.0;
		g[1] = -x[0];
		g[2] = -v / q;
		g[3] = -b[2] / q;
	}
	return b[0] - b[1] * x[0] - atan(b[2] / v) / NIST_PI;
}

/* One ENSO cycle of period per: c*cos(2 pi x/per) + s*sin(2 pi x/per). */
static double enso_cycle(double per, double c, double s, double x, double *g)
{
	double a = 2.0 * NIST_PI * x / per;
	double ca = cos(a), sa = sin(a);

	if (g) {
		/* d a / d per = -a / per */
		g[0] = (c * sa - s * ca) * a / per;
		g[1] = ca;
		g[2] = sa;
	}
	return c * ca + s * sa;
}

/* ENSO: b1 + 12-month cycle (b2, b3) + cycles of period b4 and b7 */
static double m_enso(const double *b, const double *x, double *g)
{
	double a = 2.0 * NIST_PI * x[0] / 12.0;
	double f = b[0] + b[1] * cos(a) + b[2] * sin(a);

	if (g) {
		g[0] = 1.0;
		g[1] = cos(a);
		g[2] = sin(a);
	}
	f += enso_cycle(b[3], b[4], b[5], x[0], g ? g + 3 : NULL);
	f += enso_cycle(b[6], b[7], b[8], x[0], g ? g + 6 : NULL);
	return f;
}

/* MGH09: b1*(x**2+x*b2) / (x**2+x*b3+b4) */
static double m_mgh09(const double *b, const double *x, double *g)
{
	double num = x[0] * x[0] + x[0] * b[1];
	double den = x[0] * x[0] + x[0] * b[2] + b[3];
	double f = b[0] * num / den;

	if (g) {
		g[0] = num / den;
		g[1] = b[0] * x[0] / den;
		g[2] = -f * x[0] / den;
		g[3] = -f / den;
	}
	return f;
}

/* Rat42: b1 / (1+exp[b2-b3*x]) */
static double m_rat42(const double *b, const double *x, double *g)
{
	double e = exp(b[1] - b[2] * x[0]);
	double f = b[0] / (1.0 + e);

	if (g) {
		g[0] = 1.0 / (1.0 + e);
		g[1] = -f * e / (1.0 + e);
		g[2] = f * x[0] * e / (1.0 + e);
	}
	return f;
}

/* MGH10: b1 * exp[b2/(x+b3)] */
static double m_mgh10(const double *b, const double *x, double *g)
{
	double v = x[0] + b[2];
	double e = exp(b[1] / v);

	if (g) {
		g[0] = e;
		g[1] = b[0] * e / v;
		g[2] = -b[0] * e * b[1] / (v * v);
	}
	return b[0] * e;
}

/* Eckerle4: (b1/b2) * exp[-0.5*((x-b3)/b2)**2] */
static double m_eckerle4(const double *b, const double *x, double *g)
{
	double z = (x[0] - b[2]) / b[1];
	double e = exp(-0.5 * z * z);
	double f = b[0] / b[1] * e;

	if (g) {
		g[0] = e / b[1];
		g[1] = f * (z * z - 1.0) / b[1];
		g[2] = f * z / b[1];
	}
	return f;
}

/* Rat43: b1 / ((1+exp[b2-b3*x])**(1/b4)) */
static double m_rat43(const double *b, const double *x, double *g)
{
	double e = exp(b[1] - b[2] * x[0]);
	double lden = log1p(e);
	double p = exp(-lden / b[3]);
	double f = b[0] * p;

	if (g) {
		g[0] = p;
		g[1] = -f * e / (b[3] * (1.0 + e));
		g[2] = f * x[0] * e / (b[3] * (1.0 + e));
		g[3] = f * lden / (b[3] * b[3]);
	}
	return f;
}

/* Bennett5: b1 * (b2+x)**(-1/b3) */
static double m_bennett5(const double *b, const double *x, double *g)
{
	double v = b[1] + x[0];
	double p = pow(v, -1.0 / b[2]);

	if (g) {
		g[0] = p;
		g[1] = -b[0] * p / (b[2] * v);
		g[2] = b[0] * p * log(v) / (b[2] * b[2]);
	}
	return b[0] * p;
}

const nist_problem nist_problems[NIST_NPROBLEMS] = {
	/* Lower difficulty */
	{ "Misra1a", 2, 1, 0, m_exp_rise },
	{ "Chwirut2", 3, 1, 0, m_chwirut },
	{ "Chwirut1", 3, 1, 0, m_chwirut },
	{ "Lanczos3", 6, 1, 0, m_lanczos },
	{ "Gauss1", 8, 1, 0, m_gauss },
	{ "Gauss2", 8, 1, 0, m_gauss },
	{ "DanWood", 2, 1, 0, m_danwood },
	{ "Misra1b", 2, 1, 0, m_misra1b },
	/* Average */
	{ "Kirby2", 5, 1, 0, m_kirby2 },
	{ "Hahn1", 7, 1, 0, m_cubic_cubic },
	{ "Nelson", 3, 2, 1, m_nelson },
	{ "MGH17", 5, 1, 0, m_mgh17 },
	{ "Lanczos1", 6, 1, 0, m_lanczos },
	{ "Lanczos2", 6, 1, 0, m_lanczos },
	{ "Gauss3", 8, 1, 0, m_gauss },
	{ "Misra1c", 2, 1, 0, m_misra1c },
	{ "Misra1d", 2, 1, 0, m_misra1d },
	{ "Roszman1", 4, 1, 0, m_roszman1 },
	{ "ENSO", 9, 1, 0, m_enso },
	/* Higher */
	{ "MGH09", 4, 1, 0, m_mgh09 },
	{ "Thurber", 7, 1, 0, m_cubic_cubic },
	{ "BoxBOD", 2, 1, 0, m_exp_rise },
	{ "Rat42", 3, 1, 0, m_rat42 },
	{ "MGH10", 3, 1, 0, m_mgh10 },
	{ "Eckerle4", 3, 1, 0, m_eckerle4 },
	{ "Rat43", 4, 1, 0, m_rat43 },
	{ "Bennett5", 3, 1, 0, m_bennett5 },
};

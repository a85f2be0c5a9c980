/*
 * io.c - reading correspondences, `X Y Z x y` a line (SPEC §1).
 *
 * The input is streamed a line at a time through a buffer that grows to at
 * most CC_LINE_MAX bytes, so neither a long file nor a long line can
 * exhaust memory; the points array doubles as it fills.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

enum { CC_LINE_MAX = 1 << 16, NCOL = 5 };

enum { BLOCK = 1 << 16 };

typedef struct {
	FILE *f;
	char *blk;        /* BLOCK bytes read ahead */
	size_t pos, end;  /* unread part of blk */
	int eof;
	char *buf;        /* the current line, NUL-terminated */
	size_t cap;
} line_reader;

static int grow(line_reader *r, size_t need)
{
	size_t nc = r->cap ? r->cap : 256;
	char *nb;

	if (need <= r->cap)
		return 0;
	while (nc < need)
		nc *= 2;
	nb = realloc(r->buf, nc);
	if (nb == NULL)
		return -1;
	r->buf = nb;
	r->cap = nc;
	return 0;
}

/*
 * Read one line (without its '\n') into r->buf.  Returns its length, -1 at
 * end of file, -2 on a read error, -3 when the line exceeds CC_LINE_MAX,
 * -4 when out of memory.  Embedded NUL bytes are kept (the length tells).
 */
static long read_line(line_reader *r)
{
	size_t len = 0;
	int any = 0;

	for (;;) {
		char *nl;
		size_t chunk;

		if (r->pos == r->end) {
			if (r->eof)
				return any ? (long)len : -1;
			r->pos = 0;
			r->end = fread(r->blk, 1, BLOCK, r->f);
			if (r->end == 0) {
				if (ferror(r->f))
					return -2;
				r->eof = 1;
			}
			continue;
		}
		any = 1;
		nl = memchr(r->blk + r->pos, '\n', r->end - r->pos);
		chunk = nl ? (size_t)(nl - (r->blk + r->pos)) : r->end - r->pos;
		if (len + chunk > CC_LINE_MAX)
			return -3;
		if (grow(r, len + chunk + 1) != 0)
			return -4;
		memcpy(r->buf + len, r->blk + r->pos, chunk);
		len += chunk;
		r->buf[len] = '\0';
		r->pos += chunk;
		if (nl != NULL) {
			r->pos++;
			return (long)len;
		}
	}
}

/* Case-insensitive prefix test for ASCII words. */
static int has_word(const char *s, const char *w)
{
	for (; *w; s++, w++)
		if ((*s | 0x20) != *w)
			return 0;
	return 1;
}

static int is_sep(char c)
{
	return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/*
 * Parse one number at *s into *v.  Returns NULL on success (advancing *s)
 * or a short description of what is wrong with the field.
 */
static const char *parse_number(char **s, double *v)
{
	char *p = *s, *end;
	const char *q = p;

	if (*q == '+' || *q == '-')
		q++;
	if (q[0] == '0' && (q[1] == 'x' || q[1] == 'X'))
		return "hexadecimal numbers are not accepted";
	if ((*q < '0' || *q > '9') && *q != '.') {
		if (has_word(q, "nan") || has_word(q, "inf"))
			return "NaN or infinity is not a coordinate";
		return "not a number";
	}
	errno = 0;
	*v = strtod(p, &end);
	if (end == p)
		return "not a number";
	if (errno == ERANGE && fabs(*v) == HUGE_VAL)
		return "number out of range";
	if (!isfinite(*v))
		return "NaN or infinity is not a coordinate";
	*s = end;
	return NULL;
}

/* Field separator: whitespace, or one comma with optional whitespace. */
static int skip_sep(char **s)
{
	char *p = *s;
	int commas = 0;

	while (is_sep(*p) || *p == ',') {
		if (*p == ',' && ++commas > 1)
			return -1;
		p++;
	}
	*s = p;
	return 0;
}

typedef enum { LINE_BLANK, LINE_DATA, LINE_HEADER, LINE_BAD } line_kind;

/* Classify and parse a line; on LINE_BAD *why says what is wrong. */
static line_kind parse_line(char *s, double v[NCOL], int header_ok,
                            const char **why)
{
	char *hash = strchr(s, '#');
	int k = 0;

	if (hash != NULL)
		*hash = '\0';
	while (is_sep(*s))
		s++;
	if (*s == '\0')
		return LINE_BLANK;
	if (*s == ',') {
		*why = "empty field";
		return LINE_BAD;
	}
	while (*s != '\0') {
		double x;
		const char *e = parse_number(&s, &x);
		if (e != NULL) {
			*why = e;
			return k == 0 && header_ok && strcmp(e, "not a number") == 0
			               ? LINE_HEADER : LINE_BAD;
		}
		if (*s != '\0' && !is_sep(*s) && *s != ',') {
			*why = "not a number";
			return LINE_BAD;
		}
		if (k < NCOL)
			v[k] = x;
		k++;
		if (skip_sep(&s) != 0) {
			*why = "empty field";
			return LINE_BAD;
		}
	}
	if (k != NCOL) {
		*why = k < NCOL ? "too few columns (expected 5: X Y Z x y)"
		                : "too many columns (expected 5: X Y Z x y)";
		return LINE_BAD;
	}
	return LINE_DATA;
}

static cc_status push(cc_points *pts, const double v[NCOL])
{
	if (pts->n == pts->cap) {
		size_t nc = pts->cap ? 2 * pts->cap : 1024;
		cc_corr *np;
		if (nc > CC_MAX_POINTS)
			nc = CC_MAX_POINTS;
		np = realloc(pts->p, nc * sizeof *np);
		if (np == NULL)
			return CC_ERR_NOMEM;
		pts->p = np;
		pts->cap = nc;
	}
	pts->p[pts->n].X = v[0];
	pts->p[pts->n].Y = v[1];
	pts->p[pts->n].Z = v[2];
	pts->p[pts->n].x = v[3];
	pts->p[pts->n].y = v[4];
	pts->n++;
	return CC_OK;
}

static cc_status read_all(line_reader *r, const char *name, cc_points *pts,
                          cc_error *err)
{
	long len, lineno = 0;
	int seen_content = 0;

	while ((len = read_line(r)) >= 0) {
		double v[NCOL];
		const char *why = NULL;
		char *s = r->buf;
		line_kind k;

		lineno++;
		if (memchr(s, '\0', (size_t)len) != NULL)
			return cc_fail(err, CC_ERR_PARSE, name, lineno,
			               "binary data (a NUL byte)");
		if (lineno == 1 && len >= 3 && (unsigned char)s[0] == 0xEF &&
		    (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF)
			s += 3; /* a UTF-8 byte-order mark */
		k = parse_line(s, v, !seen_content, &why);
		if (k == LINE_BAD)
			return cc_fail(err, CC_ERR_PARSE, name, lineno, "%s", why);
		if (k == LINE_BLANK)
			continue;
		seen_content = 1;
		if (k == LINE_HEADER)
			continue;
		if (pts->n >= CC_MAX_POINTS)
			return cc_fail(err, CC_ERR_LIMIT, name, lineno,
			               "more than %zu points", CC_MAX_POINTS);
		if (push(pts, v) != CC_OK)
			return cc_fail(err, CC_ERR_NOMEM, name, lineno,
			               "out of memory");
	}
	if (len == -2)
		return cc_fail(err, CC_ERR_IO, name, lineno + 1, "read error: %s",
		               strerror(errno));
	if (len == -3)
		return cc_fail(err, CC_ERR_LIMIT, name, lineno + 1,
		               "line longer than %d bytes", CC_LINE_MAX);
	if (len == -4)
		return cc_fail(err, CC_ERR_NOMEM, name, lineno + 1,
		               "out of memory");
	return CC_OK;
}

cc_status cc_points_read(FILE *f, const char *name, cc_points *pts,
                         cc_error *err)
{
	line_reader r;
	size_t n0;
	cc_status s;

	if (f == NULL || pts == NULL)
		return CC_ERR_INVAL;
	memset(&r, 0, sizeof r);
	r.f = f;
	r.blk = malloc(BLOCK);
	if (r.blk == NULL)
		return cc_fail(err, CC_ERR_NOMEM, name, 0, "out of memory");
	n0 = pts->n;
	s = read_all(&r, name ? name : "<input>", pts, err);
	free(r.blk);
	free(r.buf);
	if (s != CC_OK)
		pts->n = n0;
	return s;
}

cc_status cc_points_load(const char *path, cc_points *pts, cc_error *err)
{
	FILE *f;
	cc_status s;

	if (path == NULL || strcmp(path, "-") == 0)
		return cc_points_read(stdin, "<stdin>", pts, err);
	f = fopen(path, "r");
	if (f == NULL)
		return cc_fail(err, CC_ERR_IO, path, 0, "%s", strerror(errno));
	s = cc_points_read(f, path, pts, err);
	if (fclose(f) != 0 && s == CC_OK)
		s = cc_fail(err, CC_ERR_IO, path, 0, "%s", strerror(errno));
	return s;
}

void cc_points_free(cc_points *pts)
{
	if (pts == NULL)
		return;
	free(pts->p);
	pts->p = NULL;
	pts->n = pts->cap = 0;
}

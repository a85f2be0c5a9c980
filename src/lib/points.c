/*
 * points.c - the correspondence reader: `X Y Z x y` a line (design §1),
 * and the table reader underneath it.
 *
 * The input is streamed a block at a time; a line is parsed where it lies
 * in the block, or copied into a buffer that grows to at most CC_LINE_MAX
 * bytes when it spans two blocks, so neither a long file nor a long line
 * can exhaust memory; the points array doubles as it fills.
 */
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "internal.h"
#include "text.h"

enum { CC_LINE_MAX = 1 << 16 };

/*
 * CC_MAX_POINTS keeps the sizes computed from a point count in range where
 * size_t and int are 32 bits: the points (40 bytes each), the 2n + 1
 * doubles of the robust paths, and the 2n residuals the refinement counts
 * in an int.  Checked here once, at compile time.
 */
typedef char cci_points_fit[CC_MAX_POINTS <= SIZE_MAX / sizeof(cc_corr)
                            ? 1 : -1];
typedef char cci_errors_fit[2 * CC_MAX_POINTS + 1 <= SIZE_MAX / sizeof(double)
                            ? 1 : -1];
typedef char cci_residuals_fit[2 * CC_MAX_POINTS <= INT_MAX ? 1 : -1];

cc_status cci_count_check(size_t n, cc_error *err)
{
	if (n <= CC_MAX_POINTS)
		return CC_OK;
	return cci_fail(err, CC_ERR_LIMIT, NULL, 0, "%zu points: more than "
	                "the %zu one calibration takes", n, CC_MAX_POINTS);
}

enum { BLOCK = 1 << 16 };

typedef struct {
	FILE *f;
	int lines;        /* a pipe or terminal: read a line at a time */
	char *blk;        /* BLOCK bytes read ahead */
	size_t pos, end;  /* unread part of blk */
	int eof;
	char *line;       /* the current line, NUL-terminated: in blk or buf */
	char *buf;        /* a line that spans two blocks */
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
 * Read the next block into r->blk; -2 on a read error.  From a pipe or a
 * terminal the block ends at a newline: fread would wait for BLOCK bytes,
 * and a filter (project, unproject) would answer nothing until then.
 */
static int refill(line_reader *r)
{
	r->pos = 0;
	if (r->lines) {
		int c = 0;
		size_t n = 0;
		flockfile(r->f);
		while (n < BLOCK && c != '\n' && (c = getc_unlocked(r->f)) != EOF)
			r->blk[n++] = (char)c;
		funlockfile(r->f);
		r->end = n;
	} else {
		r->end = fread(r->blk, 1, BLOCK, r->f);
		/* a short block of a file is its last: no read to learn it */
		r->eof = r->end < BLOCK && feof(r->f) && !ferror(r->f);
	}
	if (r->end == 0) {
		if (ferror(r->f))
			return -2;
		r->eof = 1;
	}
	return 0;
}

/*
 * Read one line (without its '\n') into r->line: in place in the block
 * when it ends there (its '\n' becomes the NUL), else copied into r->buf.
 * Returns its length, -1 at end of file, -2 on a read error, -3 when the
 * line exceeds CC_LINE_MAX, -4 when out of memory.  Embedded NUL bytes
 * are kept (the length tells).
 */
static long read_line(line_reader *r)
{
	size_t len = 0;
	int any = 0;

	if (r->pos < r->end) {
		char *b = r->blk + r->pos;
		char *nl = memchr(b, '\n', r->end - r->pos);
		if (nl != NULL) {
			*nl = '\0';
			r->line = b;
			r->pos += (size_t)(nl - b) + 1;
			return (long)(nl - b);
		}
	}
	for (;;) {
		char *nl;
		size_t chunk;

		if (r->pos == r->end) {
			if (r->eof)
				break;
			if (refill(r) != 0)
				return -2;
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
			break;
		}
	}
	if (!any)
		return -1;
	r->line = r->buf;
	return (long)len;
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
 * Clinger's fast path (1990): a decimal whose significand, its digits read
 * as an integer w, is at most 2^53, times a power of ten up to 10^22, is a
 * product (or quotient) of two exact doubles, so one correctly rounded
 * operation gives exactly what strtod gives, without strtod's locale and
 * big-number machinery.  Returns the end of the number, or NULL to let
 * strtod decide (more digits, a larger exponent, or not a plain decimal).
 * Where doubles are evaluated in a wider format (FLT_EVAL_METHOD != 0, as
 * on x87), the operation would round twice: strtod decides everything.
 */
static inline const char *fast_decimal(const char *p, double *v)
{
	static const double pow10[23] = {
		1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
		1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
	};
	const char *s, *d;
	uint64_t m = 0; /* wraps past 19 digits, which are refused */
	long digits, e = 0;
	int neg = 0, any;
	double x;

	if (FLT_EVAL_METHOD != 0)
		return NULL;
	if (*p == '+' || *p == '-')
		neg = *p++ == '-';
	s = p;
	while (*p == '0')
		p++; /* leading zeros are not significant digits */
	for (d = p; (unsigned)(*p - '0') < 10; p++)
		m = 10 * m + (uint64_t)(*p - '0');
	digits = p - d;
	any = p > s;
	if (*p == '.') {
		const char *f = ++p;
		if (digits == 0)
			while (*p == '0')
				p++; /* 0.00ddd: nor are the zeros after the point */
		for (d = p; (unsigned)(*p - '0') < 10; p++)
			m = 10 * m + (uint64_t)(*p - '0');
		digits += p - d;
		e = -(long)(p - f);
		any |= p > f;
	}
	if (!any || digits > 19 || m > (uint64_t)1 << 53)
		return NULL;
	if (*p == 'e' || *p == 'E') {
		int es = 1, ex = 0;
		const char *q = p + 1;
		if (*q == '+' || *q == '-')
			es = *q++ == '-' ? -1 : 1;
		if ((unsigned)(*q - '0') >= 10)
			return NULL; /* "1e": strtod's call */
		for (; (unsigned)(*q - '0') < 10; q++)
			if ((ex = 10 * ex + (*q - '0')) > 400)
				return NULL;
		e += es * ex;
		p = q;
	}
	if (e < -22 || e > 22)
		return NULL;
	x = (double)m;
	x = e >= 0 ? x * pow10[e] : x / pow10[-e];
	*v = neg ? -x : x;
	return p;
}

/* The one "not a number" string: the message code tells it by address. */
static const char not_number[] = "not a number";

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
		return not_number;
	}
	if ((q = fast_decimal(p, v)) != NULL) {
		*s = p + (q - p);
		return NULL;
	}
	errno = 0;
	*v = strtod(p, &end);
	if (end == p)
		return not_number;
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

/* The length of the field at s: up to a separator, a comma or the end. */
static size_t field_len(const char *s)
{
	size_t n = 0;

	while (s[n] != '\0' && s[n] != ',' && !is_sep(s[n]))
		n++;
	return n;
}

/* ------------------------------------------------------------------ */
/* The header (design §1)                                              */

static int ascii_alpha(int c)
{
	return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}

/* What may follow a name's first character. */
static int name_char(int c)
{
	return ascii_alpha(c) || (c >= '0' && c <= '9') ||
	       (c != '\0' && strchr("_.-()[]/", c) != NULL);
}

/* 1 when the len bytes at s are a NaN or an infinity as strtod reads them. */
static int nan_or_inf(const char *s, size_t len)
{
	return (len == 3 && (has_word(s, "nan") || has_word(s, "inf"))) ||
	       (len == 8 && has_word(s, "infinity")) ||
	       (len > 4 && has_word(s, "nan("));
}

/*
 * The length of the field at s when it is a name, else 0.  A name is an
 * ASCII letter or '_' followed by letters, digits and _ . - ( ) [ ] /,
 * and not what strtod reads as NaN or infinity; in double quotes, as CSV
 * writers quote, it may also hold spaces.  A separator, a comma or the
 * end of the line must follow it.
 */
static size_t name_len(const char *s)
{
	int quoted = *s == '"';
	const char *b = s + quoted, *p = b;

	if (!ascii_alpha(*p) && *p != '_')
		return 0;
	while (name_char(*++p) || (quoted && *p == ' '))
		;
	if (nan_or_inf(b, (size_t)(p - b)))
		return 0;
	if (quoted && *p++ != '"')
		return 0;
	if (*p != '\0' && *p != ',' && !is_sep(*p))
		return 0;
	return (size_t)(p - s);
}

/*
 * NULL when the line at s (past its leading blanks; not blank) is a
 * header, every field a name; else the first field that is not a name.
 */
static char *not_header(char *s)
{
	while (*s != '\0') {
		size_t n = name_len(s);
		if (n == 0)
			return s;
		s += n;
		if (skip_sep(&s) != 0)
			return s; /* two commas: an empty field */
	}
	return NULL;
}

/*
 * What a header says of its columns: how many it names, and for names of
 * the coordinates (X Y Z x y, x_mm ... u_px v_px, px py, col row,
 * world_x, pixel_x ...) the coordinate each names and whether it is
 * surely a world's or a pixel's, so that pixels first ("u v X Y Z",
 * "px py X Y Z") are refused rather than read as world points.
 */
enum { AX_NONE = -1, AX_X, AX_Y, AX_Z, AX_PX, AX_PY };

/* How sure a name's kind (world or pixel) is: lower-case x and y are
   the pixels' unless other names say otherwise */
enum { KIND_GUESS, KIND_CONTEXT, KIND_SURE };

typedef struct {
	long line;               /* its line number; 0: no header */
	int count;               /* the names */
	int axis[CC_TABLE_MAXCOL]; /* each name's coordinate, or AX_NONE */
	int kind[CC_TABLE_MAXCOL]; /* how sure: KIND_* */
	char text[96];           /* its first bytes, for messages */
} header;

/* The words that say a name is a world's or a pixel's coordinate. */
static int word_is(const char *w, size_t n, const char *const *list)
{
	for (; *list != NULL; list++)
		if (strlen(*list) == n) {
			size_t i = 0;
			while (i < n && (w[i] | 0x20) == (*list)[i])
				i++;
			if (i == n)
				return 1;
		}
	return 0;
}

static const char *const world_words[] = { "world", "w", "obj", "object",
	"model", "mm", "cm", "m", "km", "in", "inch", "ft", "meter", "meters",
	"metre", "metres", NULL };
static const char *const pixel_words[] = { "px", "pix", "pixel", "pixels",
	"image", "img", "im", "pel", NULL };

/*
 * The coordinate a name of n bytes at s (quotes included) stands for,
 * and in *kind how sure it is a world's or a pixel's.  The name's words
 * (split at _ . - ( ) [ ] / and spaces) are one letter, the axis, and
 * others that may say world or pixel: "X", "x_mm", "x(px)", "world_x",
 * "pixel x"; "px" "py" "col" "row" (and "column") are a pixel's x and y.
 */
static int name_axis(const char *s, size_t n, int *kind)
{
	const char *w[8];
	size_t wl[8];
	int m = 0, world = 0, pixel = 0, ax = AX_NONE, at = -1;

	*kind = KIND_GUESS;
	if (*s == '"')
		s++, n -= 2;
	for (size_t i = 0; i < n && m < 8; ) {
		size_t j = i;
		while (j < n && (ascii_alpha(s[j]) || (s[j] >= '0' && s[j] <= '9')))
			j++;
		if (j > i)
			w[m] = s + i, wl[m++] = j - i;
		i = j + 1;
	}
	if (m == 0)
		return AX_NONE;
	if (word_is(w[0], wl[0], (const char *const[]){ "px", "col", "column",
	                                                NULL }) ||
	    word_is(w[0], wl[0], (const char *const[]){ "py", "row", NULL })) {
		*kind = KIND_SURE;
		return (w[0][1] | 0x20) == 'y' || (w[0][0] | 0x20) == 'r' ? AX_PY
		                                                        : AX_PX;
	}
	for (int i = 0; i < m; i++) {
		if (wl[i] == 1 && at < 0 && strchr("xyzuvXYZUV", w[i][0]) != NULL)
			at = i;
		else if (word_is(w[i], wl[i], world_words))
			world = 1;
		else if (word_is(w[i], wl[i], pixel_words))
			pixel = 1;
	}
	/* the letter first, or after a word of its kind */
	if (at < 0 || (at > 0 && world == pixel))
		return AX_NONE;
	switch (w[at][0]) {
	case 'u': case 'U': ax = AX_PX, pixel = 1, world = 0; break;
	case 'v': case 'V': ax = AX_PY, pixel = 1, world = 0; break;
	case 'z': case 'Z': ax = AX_Z, world = 1, pixel = 0; break;
	case 'X': case 'x': ax = AX_X; break;
	default: ax = AX_Y; break; /* 'Y', 'y' */
	}
	if (w[at][0] == 'X' || w[at][0] == 'Y')
		world |= !pixel;
	if (world == pixel)
		return ax; /* lower-case x or y: guessed by the others */
	*kind = KIND_SURE;
	if (pixel)
		return ax == AX_X ? AX_PX : ax == AX_Y ? AX_PY : ax;
	return ax;
}

/* Record the header line s (past its blanks; not_header(s) is NULL). */
static void header_read(char *s, long line, header *h)
{
	int pixel = 0, world = 0;

	memset(h, 0, sizeof *h);
	h->line = line;
	snprintf(h->text, sizeof h->text, "%s", s);
	for (size_t e = strcspn(h->text, "\r\n"); ; e--) {
		h->text[e] = '\0'; /* the line end and trailing blanks */
		if (e == 0 || !is_sep(h->text[e - 1]))
			break;
	}
	while (*s != '\0') {
		size_t n = name_len(s);
		if (n == 0)
			break; /* not reached: not_header(s) said every field is one */
		if (h->count < CC_TABLE_MAXCOL) {
			int i = h->count, a = name_axis(s, n, &h->kind[i]);
			h->axis[i] = a;
			pixel |= h->kind[i] == KIND_SURE && a >= AX_PX;
			world |= h->kind[i] == KIND_SURE && (a == AX_X || a == AX_Y);
		}
		h->count++;
		s += n;
		skip_sep(&s);
	}
	/* lower-case x y are the world's when sure pixel names are present
	   ("x y z u v"), else the pixels' ("X Y Z x y"; "x y" by default) */
	for (int i = 0; i < h->count && i < CC_TABLE_MAXCOL; i++)
		if (h->kind[i] == KIND_GUESS && h->axis[i] != AX_NONE &&
		    h->axis[i] != AX_Z) {
			if (!pixel)
				h->axis[i] += AX_PX - AX_X;
			if (pixel || world)
				h->kind[i] = KIND_CONTEXT;
		}
}

/*
 * The header against the first data line's k columns: it must name each
 * of them, and names of coordinates must come in the order read (world
 * X Y Z, then pixel x y; x y alone for a board's corners): over five
 * columns no name that is surely a pixel's may stand among the first
 * three, nor a world's among the last two.
 */
static cc_status header_check(const header *h, const char *name, int k,
                              long data_line, cc_error *err)
{
	static const int five[] = { AX_X, AX_Y, AX_Z, AX_PX, AX_PY };
	static const int three[] = { AX_X, AX_Y, AX_Z };
	static const int two[] = { AX_PX, AX_PY };
	const int *want = k == 5 ? five : k == 3 ? three : k == 2 ? two : NULL;
	unsigned seen = 0, need = 0;
	int inorder = 1, known = 1, bad = -1;

	if (h->line == 0)
		return CC_OK;
	if (h->count != k)
		return cci_fail(err, CC_ERR_PARSE, name, h->line, "the header "
		               "names %d column%s ('%s'), the data has %d (line "
		               "%ld): a header names every column", h->count,
		               h->count == 1 ? "" : "s", h->text, k, data_line);
	if (want == NULL)
		return CC_OK;
	for (int i = 0; i < k; i++) {
		if (h->axis[i] == AX_NONE) {
			known = 0; /* a name camcal does not know: not judged */
			continue;
		}
		if (k == 5 && bad < 0 && h->kind[i] != KIND_GUESS &&
		    (h->axis[i] >= AX_PX) != (i >= 3))
			bad = i;
		seen |= 1u << h->axis[i];
		need |= 1u << want[i];
		inorder &= h->axis[i] == want[i];
	}
	if (bad < 0 && (!known || seen != need || inorder))
		return CC_OK;
	if (bad < 0)
		return cci_fail(err, CC_ERR_PARSE, name, h->line, "the header '%s' "
		               "orders the columns otherwise than camcal reads "
		               "them (%s): reorder the columns, e.g. with awk",
		               h->text, k == 5 ? "X Y Z x y: world, then pixel"
		                               : k == 3 ? "X Y Z" : "x y");
	return cci_fail(err, CC_ERR_PARSE, name, h->line, "the header '%s' "
	               "orders the columns otherwise than camcal reads them "
	               "(X Y Z x y: world, then pixel; column %d is named as "
	               "a %s coordinate): reorder the columns, e.g. with awk",
	               h->text, bad + 1, bad >= 3 ? "world" : "pixel");
}

/* ------------------------------------------------------------------ */
/* Lines                                                               */

typedef enum { LINE_BLANK, LINE_DATA, LINE_HEADER, LINE_BAD } line_kind;

/* What is wrong with a line, for the message. */
typedef struct {
	const char *why;     /* what is wrong */
	const char *field;   /* the field it is wrong with (NULL: the line) */
	const char *nonname; /* a first line that begins with a name: the
	                        field that keeps it from being a header */
	int late_header;     /* a line of names, but not the first line */
} bad_line;

static line_kind refuse_field(bad_line *b, const char *why, char *field,
                              char *line, int first)
{
	b->why = why;
	b->field = field;
	if (why != not_number)
		return LINE_BAD;
	if (first && name_len(line) > 0)
		b->nonname = not_header(line);
	else if (!first)
		b->late_header = not_header(line) == NULL;
	return LINE_BAD;
}

/*
 * Classify and parse a line into at most CC_TABLE_MAXCOL numbers, *k of
 * them; on LINE_BAD *bad says what is wrong.  first: the line is the
 * first that is neither blank nor a comment, the one that may be a header.
 */
static line_kind parse_line(char *s, double *v, int *k, int first,
                            bad_line *bad)
{
	char *hash = strchr(s, '#'), *line;

	*k = 0;
	memset(bad, 0, sizeof *bad);
	if (hash != NULL)
		*hash = '\0';
	while (is_sep(*s))
		s++;
	if (*s == '\0')
		return LINE_BLANK;
	if (*s == ',') {
		bad->why = "empty field";
		return LINE_BAD;
	}
	if (first && not_header(s) == NULL)
		return LINE_HEADER;
	for (line = s; *s != '\0';) {
		char *f = s;
		double x;
		const char *e = parse_number(&s, &x);
		if (e == NULL && *s != '\0' && !is_sep(*s) && *s != ',')
			e = not_number; /* "5x": a number, then not a separator */
		if (e != NULL)
			return refuse_field(bad, e, f, line, first);
		if (*k == CC_TABLE_MAXCOL) {
			bad->why = "too many columns";
			return LINE_BAD;
		}
		v[(*k)++] = x;
		if (skip_sep(&s) != 0) {
			bad->why = "empty field";
			return LINE_BAD;
		}
	}
	return LINE_DATA;
}

/*
 * A data line in its common form: numbers that fast_decimal reads, each
 * followed by a separator (whitespace, or one comma with optional
 * whitespace), the line's end or a comment.  Where it stopped (its NUL or
 * a '#') with the *k values in v; else NULL, and the line is parse_line's,
 * which gives the same values for every line this one reads, and the
 * messages for the others.
 */
static const char *fast_line(const char *s, double *v, int *k)
{
	int n = 0;

	while (is_sep(*s))
		s++;
	while (*s != '\0' && *s != '#') {
		int commas = 0;
		if (n == CC_TABLE_MAXCOL || (s = fast_decimal(s, &v[n])) == NULL)
			return NULL;
		n++;
		if (*s != '\0' && *s != '#' && *s != ',' && !is_sep(*s))
			return NULL; /* "5x" */
		for (; is_sep(*s) || *s == ','; s++)
			if (*s == ',' && ++commas > 1)
				return NULL; /* an empty field */
	}
	*k = n;
	return n > 0 ? s : NULL;
}

typedef struct {
	const char *name;
	int ncol;          /* exact column count, or 0 for any */
	const char *cols;  /* their names, for messages */
	cc_row_fn fn;
	void *ctx;
} table;

/* The message for a bad line. */
static cc_status refuse(const table *t, long line, const bad_line *b,
                        cc_error *err)
{
	char f[336], g[336], h[96]; /* 32 bytes, as "<U+10FFFF>" at most */
	const char *tip;

	if (b->field == NULL || b->why != not_number)
		return cci_fail(err, CC_ERR_PARSE, t->name, line, "%s", b->why);
	cci_show_field(f, sizeof f, b->field, field_len(b->field));
	if ((tip = cci_field_hint(b->field, field_len(b->field), h, sizeof h)) !=
	    NULL)
		return cci_fail(err, CC_ERR_PARSE, t->name, line,
		               "%s is not a number (%s)", f, tip);
	if (b->late_header)
		return cci_fail(err, CC_ERR_PARSE, t->name, line,
		               "%s is not a number (only the first line may "
		               "be a header)", f);
	if (b->nonname != NULL && field_len(b->nonname) == 0)
		return cci_fail(err, CC_ERR_PARSE, t->name, line,
		               "%s is not a number; nor is the line a header, "
		               "which has an empty field", f);
	if (b->nonname != NULL) {
		cci_show_field(g, sizeof g, b->nonname, field_len(b->nonname));
		return cci_fail(err, CC_ERR_PARSE, t->name, line,
		               "%s is not a number; nor is the line a header: "
		               "%s is not a name", f, g);
	}
	return cci_fail(err, CC_ERR_PARSE, t->name, line, "%s is not a number",
	               f);
}

static cc_status bad_count(const table *t, long line, int k, cc_error *err)
{
	return cci_fail(err, CC_ERR_PARSE, t->name, line,
	               "too %s columns (%d; expected %d: %s)",
	               k < t->ncol ? "few" : "many", k, t->ncol, t->cols);
}

/*
 * The first block, and the encodings told by their first bytes: UTF-16
 * and UTF-32 text would otherwise be "binary data" (its NUL bytes).
 */
static cc_status first_block(line_reader *r, const table *t, cc_error *err)
{
	const char *enc;

	if (refill(r) != 0)
		return cci_fail(err, CC_ERR_IO, t->name, 0, "read error: %s",
		               strerror(errno));
	enc = cci_text_wide((const unsigned char *)r->blk, r->end);
	if (enc != NULL)
		return cci_fail(err, CC_ERR_PARSE, t->name, 1, "%.6s text: "
		               "convert it to UTF-8 (iconv -f %s -t UTF-8)",
		               enc, enc);
	return CC_OK;
}

/*
 * A line number as the API carries it (a long): LONG_MAX for every line
 * past it, which a 32-bit long reaches at 2^31 lines (2 GiB of empty
 * lines, or an endless `project` stream), rather than wrap to negative.
 */
long cci_line_number(long long count)
{
	return count > LONG_MAX ? LONG_MAX : (long)count;
}

static cc_status read_lines(line_reader *r, const table *t, cc_error *err)
{
	long len;
	long long count = 0; /* lines read; 2^63 is not reached by reading */
	long lineno = 0;
	int seen_content = 0, seen_data = 0;
	header h;
	cc_status s;

	h.line = 0;

	if ((s = first_block(r, t, err)) != CC_OK)
		return s;
	while ((len = read_line(r)) >= 0) {
		double v[CC_TABLE_MAXCOL];
		bad_line why;
		char *b = r->line;
		const char *e;
		int k;
		line_kind kind;

		lineno = cci_line_number(++count);
		/* a line the fast path reads to its end has no NUL before it */
		e = seen_content ? fast_line(b, v, &k) : NULL;
		if ((e == NULL || e != b + len) &&
		    memchr(e ? e : b, '\0', (size_t)(b + len - (e ? e : b))) != NULL)
			return cci_fail(err, CC_ERR_PARSE, t->name, lineno,
			               "binary data (a NUL byte)");
		if (count == 1 && len >= 3 && (unsigned char)b[0] == 0xEF &&
		    (unsigned char)b[1] == 0xBB && (unsigned char)b[2] == 0xBF)
			b += 3; /* a UTF-8 byte-order mark */
		kind = e != NULL ? LINE_DATA
		                 : parse_line(b, v, &k, !seen_content, &why);
		if (kind == LINE_BAD)
			return refuse(t, lineno, &why, err);
		if (kind == LINE_BLANK)
			continue;
		seen_content = 1;
		if (kind == LINE_HEADER) {
			header_read(b + strspn(b, " \t"), lineno, &h);
			continue;
		}
		if (!seen_data++ &&
		    (s = header_check(&h, t->name, k, lineno, err)) != CC_OK)
			return s;
		if (t->ncol > 0 && k != t->ncol)
			return bad_count(t, lineno, k, err);
		if ((s = t->fn(v, k, lineno, t->ctx, err)) != CC_OK)
			return s;
	}
	if (len == -2)
		return cci_fail(err, CC_ERR_IO, t->name, 0, "read error: %s",
		               strerror(errno));
	if (len == -3)
		return cci_fail(err, CC_ERR_LIMIT, t->name,
		               cci_line_number(count + 1),
		               "line longer than %d bytes", CC_LINE_MAX);
	if (len == -4)
		return cci_fail(err, CC_ERR_NOMEM, t->name,
		               cci_line_number(count + 1), "out of memory");
	return CC_OK;
}

cc_status cc_table_read(FILE *f, const char *name, int ncol,
                        const char *cols, cc_row_fn fn, void *ctx,
                        cc_error *err)
{
	table t = { name ? name : "<input>", ncol, cols ? cols : "", fn, ctx };
	line_reader r;
	cc_status s;

	if (f == NULL || fn == NULL || ncol < 0 || ncol > CC_TABLE_MAXCOL)
		return cci_fail(err, CC_ERR_INVAL, name, 0,
		                "cc_table_read: no file or callback, or a column "
		                "count outside 0 to %d", CC_TABLE_MAXCOL);
	memset(&r, 0, sizeof r);
	r.f = f;
	{
		struct stat st;
		int fd = fileno(f);
		r.lines = fd >= 0 && fstat(fd, &st) == 0 && !S_ISREG(st.st_mode);
	}
	r.blk = malloc(BLOCK);
	if (r.blk == NULL)
		return cci_fail(err, CC_ERR_NOMEM, t.name, 0, "out of memory");
	s = read_lines(&r, &t, err);
	free(r.blk);
	free(r.buf);
	return s;
}

static cc_status push(const double *v, int k, long line, void *ctx,
                      cc_error *err)
{
	cc_points *pts = ctx;

	(void)k;
	if (pts->n == pts->cap) {
		size_t nc = pts->cap ? 2 * pts->cap : 1024;
		cc_corr *np;
		if (pts->n >= CC_MAX_POINTS)
			return cci_fail(err, CC_ERR_LIMIT, err ? err->where : NULL,
			               line, "more than %zu points", CC_MAX_POINTS);
		if (nc > CC_MAX_POINTS)
			nc = CC_MAX_POINTS;
		np = realloc(pts->p, nc * sizeof *np);
		if (np == NULL)
			return cci_fail(err, CC_ERR_NOMEM, NULL, line,
			               "out of memory");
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

cc_status cc_points_read(FILE *f, const char *name, cc_points *pts,
                         cc_error *err)
{
	size_t n0;
	cc_status s;

	if (f == NULL || pts == NULL)
		return cci_fail(err, CC_ERR_INVAL, name, 0,
		                "cc_points_read: no file or no points");
	n0 = pts->n;
	s = cc_table_read(f, name, 5, "X Y Z x y", push, pts, err);
	if (s != CC_OK) {
		pts->n = n0;
		if (err != NULL && err->where[0] == '\0')
			snprintf(err->where, sizeof err->where, "%s",
			         name ? name : "<input>");
	}
	return s;
}

cc_status cc_points_load(const char *path, cc_points *pts, cc_error *err)
{
	FILE *f;
	cc_status s;

	if (path == NULL || strcmp(path, "-") == 0)
		return cc_points_read(stdin, "<stdin>", pts, err);
	/* opening a FIFO waits for its writer: a signal may cut it short */
	while ((f = fopen(path, "r")) == NULL && errno == EINTR)
		;
	if (f == NULL)
		return cci_fail(err, CC_ERR_IO, path, 0, "%s", strerror(errno));
	s = cc_points_read(f, path, pts, err);
	if (fclose(f) != 0 && s == CC_OK)
		s = cci_fail(err, CC_ERR_IO, path, 0, "%s", strerror(errno));
	return s;
}


/* ------------------------------------------------------------------ */

void cc_points_free(cc_points *pts)
{
	if (pts == NULL)
		return;
	free(pts->p);
	pts->p = NULL;
	pts->n = pts->cap = 0;
}

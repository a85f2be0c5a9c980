/*
 * test_points.c - the numbers of the correspondence reader (points.c):
 * what its fast path reads is what strtod reads, bit for bit, for seeded
 * random decimals of every length, exponent and sign, for the edge cases
 * of the fast path's limits, and for the forms it leaves to strtod; lines
 * that straddle the reader's blocks; comments and separators; the
 * messages of the lines the fast path does not take.
 */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "testutil.h"
#include "suite_main.h"

/* The values of a table, in order. */
typedef struct {
	double *v;
	size_t n, cap;
} values;

static cc_status collect(const double *v, int k, long line, void *ctx,
                         cc_error *err)
{
	values *o = ctx;

	(void)line, (void)err;
	for (int i = 0; i < k; i++) {
		if (o->n == o->cap) {
			o->cap = o->cap ? 2 * o->cap : 1024;
			o->v = realloc(o->v, o->cap * sizeof *o->v);
			ck_assert_ptr_nonnull(o->v);
		}
		o->v[o->n++] = v[i];
	}
	return CC_OK;
}

/* Read text as a table of any width; the status, values in *o. */
static cc_status read_table(const char *text, size_t len, values *o,
                            cc_error *err)
{
	FILE *f = fmemopen((void *)text, len, "r");
	cc_status s;

	ck_assert_ptr_nonnull(f);
	memset(err, 0, sizeof *err);
	memset(o, 0, sizeof *o);
	s = cc_table_read(f, "t.txt", 0, NULL, collect, o, err);
	fclose(f);
	return s;
}

static uint64_t next(tu_rng *r)
{
	/* splitmix64, as testutil's generator */
	uint64_t z = (r->s += 0x9E3779B97F4A7C15u);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
	return z ^ (z >> 31);
}

static int below(tu_rng *r, int n)
{
	return (int)(next(r) % (uint64_t)n);
}

/* n random digits at b, the first not 0 when nonzero is set. */
static char *digits(tu_rng *r, char *b, int n, int nonzero)
{
	for (int i = 0; i < n; i++)
		*b++ = (char)('0' + (i == 0 && nonzero ? 1 + below(r, 9)
		                                       : below(r, 10)));
	return b;
}

/*
 * A random decimal: sign or none, leading zeros, 0-20 integer digits, a
 * point and 0-20 fraction digits, an exponent or none (small, near the
 * fast path's 10^22, or near the ends of the doubles' range).
 */
static void random_decimal(tu_rng *r, char *b)
{
	static const char *const sign[] = { "", "", "-", "+" };
	int ni = below(r, 21), nf = below(r, 21), point = below(r, 4) != 0;

	b += sprintf(b, "%s", sign[below(r, 4)]);
	for (int z = below(r, 3) == 0 ? below(r, 4) : 0; z > 0; z--)
		*b++ = '0';
	if (below(r, 4) == 0)
		ni = below(r, 3), nf = below(r, 8); /* "0.000ddd", "ddd" */
	b = digits(r, b, ni, 1);
	if (point) {
		*b++ = '.';
		if (below(r, 4) == 0)
			for (int z = below(r, 6); z > 0; z--)
				*b++ = '0';
		b = digits(r, b, nf, 0);
	}
	if (ni == 0 && (!point || nf == 0))
		*b++ = (char)('0' + below(r, 10)); /* at least one digit */
	switch (below(r, 5)) {
	case 0: /* none */
	case 1:
		break;
	case 2:
		b += sprintf(b, "e%d", below(r, 61) - 30);
		break;
	case 3:
		b += sprintf(b, "%s%+d", below(r, 2) ? "E" : "e",
		             (below(r, 2) ? 22 : -22) + below(r, 7) - 3);
		break;
	default: /* huge (up to 10^307), tiny, subnormal, zero */
		if (below(r, 2))
			b += sprintf(b, "e%03d", 280 + below(r, 28) - ni);
		else
			b += sprintf(b, "e-%03d", 280 + below(r, 60));
		break;
	}
	*b = '\0';
}

/*
 * Every token of text (separated by spaces, one or more a line) read by
 * the table reader as strtod reads it: the same bits, -0 included.
 */
static void same_as_strtod(char *text, size_t len, size_t count)
{
	values o;
	cc_error err;
	size_t i = 0;
	cc_status s = read_table(text, len, &o, &err);

	ck_assert_msg(s == CC_OK, "%s:%ld: %s", err.where, err.line, err.msg);
	ck_assert_uint_eq(o.n, count);
	for (char *p = text; *p != '\0'; i++) {
		char *end;
		double want;
		while (*p == ' ' || *p == '\n')
			p++;
		if (*p == '\0')
			break;
		want = strtod(p, &end);
		ck_assert_msg(memcmp(&want, &o.v[i], sizeof want) == 0,
		              "'%.*s': strtod %a, read %a", (int)(end - p), p,
		              want, o.v[i]);
		p = end;
	}
	ck_assert_uint_eq(i, count);
	free(o.v);
}

START_TEST(test_random_decimals)
{
	enum { LINES = 40000, PER_LINE = 5 };
	char *text = malloc((size_t)LINES * PER_LINE * 80);
	size_t len = 0;
	tu_rng r;

	ck_assert_ptr_nonnull(text);
	tu_seed(&r, 20261220);
	for (int l = 0; l < LINES; l++)
		for (int k = 0; k < PER_LINE; k++) {
			random_decimal(&r, text + len);
			len += strlen(text + len);
			text[len++] = k + 1 < PER_LINE ? ' ' : '\n';
		}
	text[len] = '\0';
	ck_assert_uint_gt(len, 4 * 65536); /* lines across the reader's blocks */
	same_as_strtod(text, len, (size_t)LINES * PER_LINE);
	free(text);
}
END_TEST

/* Doubles as data files write them: %.6f, %.17g, %.3e, %g. */
START_TEST(test_printed_doubles)
{
	static const char *const form[] = { "%.6f", "%.17g", "%.3e", "%g",
	                                    "%.15g", "%.16g" };
	enum { N = 60000 };
	char *text = malloc((size_t)N * 40);
	size_t len = 0;
	tu_rng r;

	ck_assert_ptr_nonnull(text);
	tu_seed(&r, 7);
	for (int i = 0; i < N; i++) {
		double x = tu_uniform(&r, -1, 1) *
		           pow(10, below(&r, 2) ? below(&r, 7) : below(&r, 40) - 20);
		len += (size_t)sprintf(text + len, form[i % 6], x);
		text[len++] = i % 5 == 4 ? '\n' : ' ';
	}
	text[len] = '\0';
	same_as_strtod(text, len, N);
	free(text);
}
END_TEST

/* The limits of the fast path, both sides of each, and what is beyond. */
START_TEST(test_edge_decimals)
{
	static const char *const edge[] = {
		"0", "-0", "+0", "-0.0", "0.", ".0", "-.0e5", "0e0", "000", "-000.000",
		"1", "-1", "+1", "1.", ".5", "+.5", "-.5e-3", "1e0", "1E+0",
		"123456789012345", "1234567890123456", "12345678901234567",
		"12345678901234567890", "123456789012345678901234567890",
		"9007199254740991", "9007199254740992", "9007199254740993",
		"9007199254740994", "9007199254740995", "90071992547409921",
		"900719925474099.3", "0.9007199254740993", "9.007199254740993e15",
		"18014398509481985", "1e15", "1e16", "1e22", "1e23", "1e-22",
		"1e-23", "9007199254740992e22", "9007199254740992e-22",
		"9007199254740993e-22", "123456789e22", "123456789e-22",
		"1.5e21", "1.5e-21", "0.1", "0.2", "0.3", "2.675", "1.005",
		"0.000001", "375.440000", "-12.500000", "000000000000000001.5",
		"1.0000000000000000000000000001", "0.000000000000000000000000123",
		"1e000000000000000000000022", "1e-0000000000023",
		"4.9e-324", "5e-324", "2.4703282292062327e-324",
		"2.4703282292062328e-324", "1e-330", "1e-400",
		"2.2250738585072014e-308", "2.2250738585072011e-308",
		"2.2250738585072012e-308", "1.7976931348623157e308",
		"1.7976931348623158e308", "8.98846567431158e307", "1e308",
		"3.14159265358979323846264338327950288", "-2.718281828459045",
		"1.00000000000000011102230246251565404236316680908203125",
		"1.00000000000000011102230246251565404236316680908203124",
		"1.00000000000000011102230246251565404236316680908203126",
	};
	size_t n = sizeof edge / sizeof edge[0], len = 0;
	char text[8192];

	for (size_t i = 0; i < n; i++)
		len += (size_t)snprintf(text + len, sizeof text - len, "%s%s",
		                        edge[i], i % 4 == 3 ? "\n" : " ");
	ck_assert_uint_lt(len, sizeof text - 1);
	same_as_strtod(text, len, n);
}
END_TEST

/* Separators and comments on the fast path give the values they say. */
START_TEST(test_separators)
{
	static const char text[] =
		"1 2 3 4 5\n"
		"\t 1,2,3,4,5,\r\n"
		"1 , 2 ,3, 4 ,5 # a comment, 6 7\n"
		"1 2 3 4 5#x\n"
		"  # only a comment\n"
		"\n"
		"+1 2e0 .3e1 4. 0.5e1\r\n"
		"1\v2\f3 4 5";
	static const double want[] = { 1, 2, 3, 4, 5 };
	values o;
	cc_error err;

	ck_assert_int_eq(read_table(text, sizeof text - 1, &o, &err), CC_OK);
	ck_assert_uint_eq(o.n, 30);
	for (size_t i = 0; i < o.n; i++)
		ck_assert_msg(o.v[i] == want[i % 5], "value %zu: %g", i, o.v[i]);
	free(o.v);
}
END_TEST

/* A bad line's message names its file, its line and the field. */
static void refused(const char *text, long line, const char *msg)
{
	cc_points pts = { 0 };
	cc_error err;
	FILE *f = fmemopen((void *)text, strlen(text), "r");
	cc_status s;

	ck_assert_ptr_nonnull(f);
	memset(&err, 0, sizeof err);
	s = cc_points_read(f, "in.txt", &pts, &err);
	fclose(f);
	ck_assert_int_eq(s, CC_ERR_PARSE);
	ck_assert_str_eq(err.where, "in.txt");
	ck_assert_int_eq(err.line, line);
	ck_assert_msg(strstr(err.msg, msg) != NULL, "'%s' lacks '%s'",
	              err.msg, msg);
	cc_points_free(&pts);
}

START_TEST(test_refused_lines)
{
	static const char ok[] = "0 20 20 375.44 250.45\n1 2 3 4 5\n";
	char b[512];

	snprintf(b, sizeof b, "%s1 2 3 4 5x\n", ok);
	refused(b, 3, "'5x' is not a number");
	snprintf(b, sizeof b, "%s1 2 3 4 1e400\n", ok);
	refused(b, 3, "number out of range");
	snprintf(b, sizeof b, "%s1 2 3 4 0x10\n", ok);
	refused(b, 3, "hexadecimal numbers are not accepted");
	snprintf(b, sizeof b, "%s1 2 3 4 nan\n", ok);
	refused(b, 3, "NaN or infinity");
	snprintf(b, sizeof b, "%s1 2 3 4 infinity\n", ok);
	refused(b, 3, "NaN or infinity");
	snprintf(b, sizeof b, "%s1 2 3#4 5\n", ok);
	refused(b, 3, "too few columns (3; expected 5");
	snprintf(b, sizeof b, "%s1 2 3 4 5 6\n", ok);
	refused(b, 3, "too many columns (6; expected 5");
	snprintf(b, sizeof b, "%s1 2,,3 4 5\n", ok);
	refused(b, 3, "empty field");
	snprintf(b, sizeof b, "%s,1 2 3 4 5\n", ok);
	refused(b, 3, "empty field");
	snprintf(b, sizeof b, "%s1 2 3 4 X\n", ok);
	refused(b, 3, "'X' is not a number");
	snprintf(b, sizeof b, "%sX Y Z x y\n", ok);
	refused(b, 3, "'X' is not a number (only the first line may be a "
	        "header)");
	snprintf(b, sizeof b, "%s1 2 3 4 \xe2\x88\x92" "5\n", ok);
	refused(b, 3, "U+2212 MINUS SIGN");
	snprintf(b, sizeof b, "%s1 2 3 4 5", ok);
	b[strlen(ok) + 2] = '\0';
	{
		cc_points pts = { 0 };
		cc_error err;
		FILE *f = fmemopen(b, strlen(ok) + 9, "r");
		memset(&err, 0, sizeof err);
		ck_assert_int_eq(cc_points_read(f, "in.txt", &pts, &err),
		                 CC_ERR_PARSE);
		fclose(f);
		ck_assert_int_eq(err.line, 3);
		ck_assert_ptr_nonnull(strstr(err.msg, "binary data"));
		cc_points_free(&pts);
	}
}
END_TEST

/* Lines that end just before, at and after the reader's 64 KiB block,
   and a last line without its newline. */
START_TEST(test_block_ends)
{
	for (size_t pad = 65530; pad < 65542; pad++) {
		char *text = malloc(pad + 64);
		values o;
		cc_error err;
		size_t len;

		ck_assert_ptr_nonnull(text);
		for (size_t i = 0; i < pad; i++) /* comment lines to the end */
			text[i] = i % 100 == 99 || i == pad - 1 ? '\n'
			          : i % 100 == 0 ? '#' : ' ';
		len = pad + (size_t)sprintf(text + pad, "1.25 -2.5e3\n375.44 7");
		ck_assert_int_eq(read_table(text, len, &o, &err), CC_OK);
		ck_assert_uint_eq(o.n, 4);
		ck_assert(o.v[0] == 1.25 && o.v[1] == -2.5e3 && o.v[2] == 375.44 &&
		          o.v[3] == 7);
		free(o.v);
		free(text);
	}
}
END_TEST

static Suite *points_suite(void)
{
	Suite *s = suite_create("points");
	TCase *tc = tcase_create("numbers");

	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_random_decimals);
	tcase_add_test(tc, test_printed_doubles);
	tcase_add_test(tc, test_edge_decimals);
	tcase_add_test(tc, test_separators);
	tcase_add_test(tc, test_refused_lines);
	tcase_add_test(tc, test_block_ends);
	suite_add_tcase(s, tc);
	return s;
}

SUITE_MAIN(points_suite)

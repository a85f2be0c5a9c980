/*
 * test_io.c - the correspondence parser (design §1).
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "testutil.h"
#include "suite_main.h"

/* Parse text; returns the status, fills pts and err. */
static cc_status parse(const char *text, size_t len, cc_points *pts,
                       cc_error *err)
{
	FILE *f = fmemopen((void *)text, len, "r");
	cc_status s;

	ck_assert_ptr_nonnull(f);
	memset(err, 0, sizeof *err);
	s = cc_points_read(f, "in.txt", pts, err);
	fclose(f);
	return s;
}

static size_t parse_ok(const char *text)
{
	cc_points pts = { 0 };
	cc_error err;
	size_t n;

	ck_assert_msg(parse(text, strlen(text), &pts, &err) == CC_OK,
	              "unexpected error: %s:%ld: %s", err.where, err.line,
	              err.msg);
	n = pts.n;
	cc_points_free(&pts);
	return n;
}

/* Expect a parse error at a line with a message containing `word`. */
static void parse_bad(const char *text, size_t len, long line,
                      const char *word)
{
	cc_points pts = { 0 };
	cc_error err;
	cc_status s = parse(text, len, &pts, &err);

	ck_assert_msg(s != CC_OK, "accepted: %s", text);
	ck_assert_int_eq(err.line, line);
	ck_assert_str_eq(err.where, "in.txt");
	ck_assert_msg(strstr(err.msg, word) != NULL, "message '%s' lacks '%s'",
	              err.msg, word);
	ck_assert_uint_eq(pts.n, 0);
	cc_points_free(&pts);
}

#define BAD(text, line, word) parse_bad(text, sizeof(text) - 1, line, word)

START_TEST(test_basic_values)
{
	const char *t = "1 2 3 4 5\n-1.5e2\t0.25 7 8.125 9\n";
	cc_points pts = { 0 };
	cc_error err;

	ck_assert_int_eq(parse(t, strlen(t), &pts, &err), CC_OK);
	ck_assert_uint_eq(pts.n, 2);
	ck_assert(pts.p[1].X == -150 && pts.p[1].Y == 0.25 && pts.p[1].Z == 7 &&
	          pts.p[1].x == 8.125 && pts.p[1].y == 9);
	cc_points_free(&pts);
}
END_TEST

START_TEST(test_accepted_forms)
{
	ck_assert_uint_eq(parse_ok(""), 0);
	ck_assert_uint_eq(parse_ok("# only a comment\n\n   \n"), 0);
	ck_assert_uint_eq(parse_ok("1 2 3 4 5 # trailing comment\n"), 1);
	ck_assert_uint_eq(parse_ok("1,2,3,4,5\n1, 2 ,3 , 4,5\n"), 2);
	ck_assert_uint_eq(parse_ok("1 2 3 4 5\r\n6 7 8 9 10\r\n"), 2);
	ck_assert_uint_eq(parse_ok("X Y Z x y\n1 2 3 4 5\n"), 1);
	ck_assert_uint_eq(parse_ok("# c\n\nX,Y,Z,x,y\n1 2 3 4 5\n"), 1);
	ck_assert_uint_eq(parse_ok("1 2 3 4 5"), 1); /* no final newline */
	ck_assert_uint_eq(parse_ok("\xEF\xBB\xBF" "1 2 3 4 5\n"), 1); /* BOM */
	ck_assert_uint_eq(parse_ok("1e-310 2 3 4 5\n"), 1); /* denormal */
	ck_assert_uint_eq(parse_ok("+1 .5 5. -0 1E3\n"), 1);
}
END_TEST

START_TEST(test_rejected_forms)
{
	BAD("1 2 3 4\n", 1, "too few columns");
	BAD("1 2 3 4 5\n1 2 3 4 5 6\n", 2, "too many columns");
	BAD("1 2 3 4 5\nX Y Z x y\n", 2, "not a number");
	BAD("1 2 3 4 nan\n", 1, "NaN");
	BAD("1 2 inf 4 5\n", 1, "NaN or infinity");
	BAD("1 2 3 4 1e400\n", 1, "out of range");
	BAD("1 2 3 4 -1e400\n", 1, "out of range");
	BAD("1 2 3 4 0x1p3\n", 1, "hexadecimal");
	BAD("1 2 3 4 5x\n", 1, "not a number");
	BAD("1 2 3 4 5 junk\n", 1, "not a number");
	BAD("1,,2,3,4,5\n", 1, "empty field");
	BAD(",1,2,3,4,5\n", 1, "empty field");
	BAD("# c\n1 2 3 4 5\n1 2 3 4 \x01\n", 3, "not a number");
	BAD("1 2 3 4 5\n1 2 3\0 4 5\n", 2, "NUL");
	BAD("1 2 3 4 5\n\n\n1 2 3 4 5 6\n", 4, "too many");
}
END_TEST

/*
 * The header rule (design §1): only a first line of names is a header.
 * Guards the "trust" issue, item 9: a first line whose first field merely
 * failed to parse (a Unicode minus, a letter O, a quoted number) used to
 * be skipped as a header without a word, losing a point.
 */
START_TEST(test_header_rule)
{
	static const char *const headers[] = {
		"X,Y,Z,x,y\n", "X Y Z x y\n", "\"X\",\"Y\",\"Z\",\"x\",\"y\"\n",
		"x_mm y_mm z_mm u_px v_px\n", "X\tY\tZ\tx\ty\r\n",
		"\"World X\", \"World Y\", Z, x(px), y[px],\n",
		"_a b.c d-e f/g h[1]\n", "index infos nano p q\n",
	};
	char t[256];

	for (size_t i = 0; i < sizeof headers / sizeof *headers; i++) {
		snprintf(t, sizeof t, "# c\n\n%s1 2 3 4 5\n", headers[i]);
		ck_assert_msg(parse_ok(t) == 1, "%s", headers[i]);
	}
	BAD("\xE2\x88\x92" "12.5 3 4 5 6\n1 2 3 4 5\n", 1, "U+2212 MINUS SIGN");
	BAD("\xE2\x88\x92" "12.5 3 4 5 6\n", 1,
	    "'\xE2\x88\x92" "12.5' is not a number");
	BAD("O.5 1 2 3 4\n1 2 3 4 5\n", 1, "letter O");
	BAD("\"12.5\",1,2,3,4\n", 1, "without quotes");
	BAD("X 1 2 3 4\n", 1, "'X' is not a number; nor is the line a header: "
	    "'1' is not a name");
	BAD("X Y Z x 1e3\n", 1, "'1e3' is not a name");
	BAD("X,,Y,Z,x,y\n", 1, "empty field");
	BAD("nan Y Z x y\n", 1, "NaN");    /* strtod's words are not names */
	BAD("X Y Z x inf\n", 1, "'inf' is not a name");
	BAD("X Y Z x Infinity\n", 1, "not a name");
	BAD("\"X\" \"Y\n", 1, "not a name");        /* an unclosed quote */
	BAD("'X' 'Y' 'Z' 'x' 'y'\n", 1, "not a number"); /* CSV quotes: " */
	BAD("X1 2Y Z x y\n", 1, "'2Y' is not a name");
	BAD("X Y Z x y\nu v w p q\n", 2, "only the first line may be a header");
	BAD("1 2 3 4 5\nX Y Z x y\n", 2, "'X' is not a number");
	BAD("1 2 3 4 5\n1\xC2\xA0" "2 3 4 5\n", 2, "U+00A0 NO-BREAK SPACE");
	BAD("1 2 3 4 \xEF\xBC\x95\n", 1, "FULLWIDTH DIGIT");
	BAD("1 2 3 4 5\n\xEF\xBB\xBF" "1 2 3 4 5\n", 2, "BYTE ORDER MARK");
	BAD("1 2 3 4 \x01\xFF" "a\n", 1, "'<U+0001><FF>a' is not a number");
	BAD("H\xF6he Y Z x y\n", 1, "not UTF-8"); /* a Latin-1 header */
}
END_TEST

/*
 * UTF-16 and UTF-32 text (PowerShell's > writes UTF-16) is named, with
 * the iconv command, instead of "binary data".  Guards item 14.
 */
START_TEST(test_wide_text)
{
	static const struct { const char *text; size_t len; const char *say; }
	cases[] = {
		{ "\xFF\xFE" "1\0 \0" "2\0", 8, "UTF-16 text: convert it to UTF-8 "
		  "(iconv -f UTF-16 -t UTF-8)" },
		{ "\xFE\xFF" "\0" "1\0 ", 6, "-f UTF-16 " },
		{ "1\0 \0" "2\0 \0", 8, "UTF-16 text: convert it to UTF-8 "
		  "(iconv -f UTF-16LE -t UTF-8)" },
		{ "\0" "1\0 \0" "2", 6, "-f UTF-16BE " },
		{ "\n\0" "1\0", 4, "-f UTF-16LE " },
		{ "\xFF\xFE\0\0" "1\0\0\0", 8, "UTF-32 text: convert it to UTF-8 "
		  "(iconv -f UTF-32 -t UTF-8)" },
		{ "\0\0\xFE\xFF" "\0\0\0" "1", 8, "-f UTF-32 " },
		{ "1\0\0\0 \0\0\0", 8, "-f UTF-32LE " },
		{ "\0\0\0" "1\0\0\0 ", 8, "-f UTF-32BE " },
	};

	for (size_t i = 0; i < sizeof cases / sizeof *cases; i++)
		parse_bad(cases[i].text, cases[i].len, 1, cases[i].say);
	/* NUL bytes in other patterns are still binary data */
	BAD("1\0\0" "2 3 4 5\n", 1, "binary data (a NUL byte)");
	BAD("\x80\0\x80\0", 1, "binary data");
	BAD("1 2 3 4 5\n1\0 \0" "2\0", 2, "binary data");
}
END_TEST

/*
 * Exact repeats among the points (a file concatenated with itself), as
 * cc_calibrate and cc_calibrate_joint count them for their warning
 * (item 19): counted once per repeat, -0 equal to 0, the first reported.
 */
START_TEST(test_repeats)
{
	size_t n = 200000, first = 0, of = 0, want = 0, wfirst = 0, wof = 0;
	cc_corr *p = malloc(n * sizeof *p);
	tu_rng r;

	tu_seed(&r, 19);
	for (size_t i = 0; i < n; i++) {
		p[i].X = tu_uniform(&r, -1, 1), p[i].Y = tu_uniform(&r, -1, 1);
		p[i].Z = 0, p[i].x = tu_uniform(&r, 0, 768);
		p[i].y = tu_uniform(&r, 0, 576);
	}
	ck_assert_uint_eq(cci_corr_repeats(p, n, &first, &of), 0);
	/* a copy of point i at 7i + 5, every 97th; one with -0 for 0 */
	for (size_t i = 1000; 7 * i + 5 < n; i += 97) {
		p[7 * i + 5] = p[i];
		if (want++ == 0)
			wfirst = 7 * i + 5, wof = i, p[wfirst].Z = -0.0;
	}
	ck_assert_uint_eq(cci_corr_repeats(p, n, &first, &of), want);
	ck_assert_uint_eq(first, wfirst);
	ck_assert_uint_eq(of, wof);
	p[wfirst].y += 1e-9; /* nearly equal is not equal */
	ck_assert_uint_eq(cci_corr_repeats(p, n, &first, &of), want - 1);
	for (size_t i = 0; i < n; i++)
		p[i] = p[0]; /* one point n times: n - 1 repeats, in O(n) */
	ck_assert_uint_eq(cci_corr_repeats(p, n, &first, &of), n - 1);
	ck_assert_uint_eq(first, 1);
	ck_assert_uint_eq(of, 0);
	ck_assert_uint_eq(cci_corr_repeats(p, 1, &first, &of), 0);
	ck_assert_uint_eq(cci_corr_repeats(p, 0, &first, &of), 0);
	free(p);
}
END_TEST

/* A failed read leaves the points from earlier reads untouched. */
START_TEST(test_error_keeps_previous)
{
	const char *good = "1 2 3 4 5\n", *bad = "1 2 3 4 5\n1 2 3\n";
	cc_points pts = { 0 };
	cc_error err;

	ck_assert_int_eq(parse(good, strlen(good), &pts, &err), CC_OK);
	ck_assert_int_ne(parse(bad, strlen(bad), &pts, &err), CC_OK);
	ck_assert_uint_eq(pts.n, 1);
	cc_points_free(&pts);
	cc_points_free(&pts); /* a second free is harmless */
	cc_points_free(NULL);
}
END_TEST

START_TEST(test_long_line)
{
	size_t len = 200000;
	char *t = malloc(len + 1);
	cc_points pts = { 0 };
	cc_error err;

	memset(t, '1', len);
	t[len] = '\0';
	ck_assert_int_eq(parse(t, len, &pts, &err), CC_ERR_LIMIT);
	ck_assert_int_eq(err.line, 1);
	ck_assert_ptr_nonnull(strstr(err.msg, "longer"));
	free(t);
	cc_points_free(&pts);
}
END_TEST

/* Streaming: many lines, each value exactly what strtod gives. */
START_TEST(test_stream_exact)
{
	FILE *f = tmpfile();
	cc_points pts = { 0 };
	cc_error err;
	tu_rng r;
	size_t n = 200000;

	tu_seed(&r, 3);
	for (size_t i = 0; i < n; i++) {
		double v[5]; /* in order: argument evaluation order is not */
		v[0] = tu_uniform(&r, -1e3, 1e3);
		v[1] = tu_uniform(&r, -1, 1);
		v[2] = tu_uniform(&r, 0, 1e-3);
		v[3] = tu_uniform(&r, 0, 768);
		v[4] = tu_uniform(&r, 0, 576);
		fprintf(f, "%.17g %.17g %.17g %.17g %.17g\n", v[0], v[1], v[2],
		        v[3], v[4]);
	}
	rewind(f);
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_points_read(f, "big", &pts, &err), CC_OK);
	ck_assert_uint_eq(pts.n, n);
	tu_seed(&r, 3);
	for (size_t i = 0; i < n; i++) {
		ck_assert(pts.p[i].X == tu_uniform(&r, -1e3, 1e3));
		ck_assert(pts.p[i].Y == tu_uniform(&r, -1, 1));
		ck_assert(pts.p[i].Z == tu_uniform(&r, 0, 1e-3));
		ck_assert(pts.p[i].x == tu_uniform(&r, 0, 768));
		ck_assert(pts.p[i].y == tu_uniform(&r, 0, 576));
	}
	fclose(f);
	cc_points_free(&pts);
}
END_TEST

/*
 * The parser's fast path for short decimals must give strtod's double,
 * bit for bit, in every format a tool is likely to write.
 */
START_TEST(test_fast_path_exact)
{
	static const char *const fmts[] = { "%.6f", "%.3f", "%.12g", "%.15g",
	                                    "%g", "%.9e", "%.4e", "%.15e",
	                                    "%.1f", "%.10f" };
	tu_rng r;

	tu_seed(&r, 8);
	for (int k = 0; k < 200000; k++) {
		char line[256], num[64];
		double x = tu_uniform(&r, -1, 1) * pow(10, tu_uniform(&r, -25, 25));
		double want;
		cc_points pts = { 0 };
		cc_error err;
		FILE *f;
		snprintf(num, sizeof num, fmts[k % 10], x);
		want = strtod(num, NULL);
		snprintf(line, sizeof line, "%s 0 0 0 0\n", num);
		f = fmemopen(line, strlen(line), "r");
		ck_assert_int_eq(cc_points_read(f, "f", &pts, &err), CC_OK);
		ck_assert_msg(memcmp(&pts.p[0].X, &want, sizeof want) == 0,
		              "%s: %.17g, strtod %.17g", num, pts.p[0].X, want);
		fclose(f);
		cc_points_free(&pts);
	}
}
END_TEST

START_TEST(test_load_missing)
{
	cc_points pts = { 0 };
	cc_error err;

	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_points_load("/nonexistent/x.txt", &pts, &err),
	                 CC_ERR_IO);
	ck_assert_str_eq(err.where, "/nonexistent/x.txt");
	ck_assert_int_eq(cc_points_load("/", &pts, &err), CC_ERR_IO);
}
END_TEST

static Suite *io_suite(void)
{
	Suite *s = suite_create("io");
	TCase *t = tcase_create("parse");

	tcase_add_test(t, test_basic_values);
	tcase_add_test(t, test_accepted_forms);
	tcase_add_test(t, test_rejected_forms);
	tcase_add_test(t, test_error_keeps_previous);
	tcase_add_test(t, test_long_line);
	tcase_add_test(t, test_stream_exact);
	tcase_add_test(t, test_load_missing);
	tcase_add_test(t, test_fast_path_exact);
	tcase_add_test(t, test_header_rule);
	tcase_add_test(t, test_wide_text);
	tcase_add_test(t, test_repeats);
	tcase_set_timeout(t, 60); /* the 200000-line stream, on a loaded machine */
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(io_suite)

/*
 * test_emit.c - the camera files' numbers (emit.c): cci_fmt_g17 writes
 * every double as printf's "%.17g" does, character for character: seeded
 * random bit patterns and magnitudes, the neighbours of every power of ten
 * it handles, exact ties (rounded to even), integers and binary fractions.
 */
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "emit.h"
#include "testutil.h"
#include "suite_main.h"

static uint64_t next(tu_rng *r)
{
	/* splitmix64, as testutil's generator */
	uint64_t z = (r->s += 0x9E3779B97F4A7C15u);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
	return z ^ (z >> 31);
}

static long checked;

static void same(double v)
{
	char want[64], got[64];

	snprintf(want, sizeof want, "%.17g", v);
	cci_fmt_g17(got, sizeof got, v);
	ck_assert_msg(strcmp(want, got) == 0, "%a: printf '%s', cci_fmt_g17 "
	              "'%s'", v, want, got);
	checked++;
}

START_TEST(test_random_bits)
{
	tu_rng r;

	tu_seed(&r, 17);
	for (int i = 0; i < 400000; i++) {
		uint64_t u = next(&r);
		double v;
		memcpy(&v, &u, sizeof v);
		same(v);
	}
}
END_TEST

/* What camera files hold: 10^-13 to 10^17, either sign. */
START_TEST(test_random_magnitudes)
{
	tu_rng r;

	tu_seed(&r, 18);
	for (int i = 0; i < 600000; i++) {
		double v = (double)(next(&r) >> 11) * 0x1p-53 *
		           pow(10, (int)(next(&r) % 31) - 13);
		same(next(&r) & 1 ? -v : v);
	}
}
END_TEST

/* 50 doubles each side of every power of ten: where the exponent and
   the 17th digit turn over. */
START_TEST(test_powers_of_ten)
{
	for (int p = -14; p <= 18; p++) {
		double t = pow(10, p), v = t;
		for (int j = 0; j < 50; j++, v = nextafter(v, 0))
			same(v), same(-v);
		for (int j = (v = t, 0); j < 50; j++, v = nextafter(v, DBL_MAX))
			same(v), same(-v);
	}
}
END_TEST

/*
 * Exact ties: an odd m times 2^-(k+1) near 10^(16-k) is, times 10^k, an
 * integer and a half; printf rounds it to even, and so must the writer.
 */
START_TEST(test_ties)
{
	static const struct { double v; const char *s; } known[] = {
		{ 1000000000000000.25, "1000000000000000.2" },
		{ 1000000000000000.75, "1000000000000000.8" },
		{ 100000000000000.125, "100000000000000.12" },
		{ 100000000000000.375, "100000000000000.38" },
		{ 0.5, "0.5" }, { 1, "1" }, { -2, "-2" }, { 500, "500" },
		{ 0.1, "0.10000000000000001" }, { 1e-5, "1.0000000000000001e-05" },
		{ 1e-4, "0.0001" }, { 1e16, "10000000000000000" },
		{ 1e17, "1e+17" }, { 123456789012345680.0, "1.2345678901234568e+17" },
	};
	char b[64];
	tu_rng r;
	long ties = 0;

	for (size_t i = 0; i < sizeof known / sizeof known[0]; i++) {
		cci_fmt_g17(b, sizeof b, known[i].v);
		ck_assert_str_eq(b, known[i].s);
		same(known[i].v);
	}
	tu_seed(&r, 19);
	for (int k = 1; k <= 27; k++)
		for (int j = 0; j < 2000; j++) {
			double base = pow(10, 16 - k) *
			              (1 + (double)(next(&r) % 900) / 100);
			uint64_t m = (uint64_t)ldexp(base, k + 1) | 1;
			double v = ldexp((double)m, -(k + 1));
			if ((double)m == ldexp(v, k + 1) && m < (uint64_t)1 << 53)
				ties++;
			same(v), same(nextafter(v, 0)), same(nextafter(v, DBL_MAX));
		}
	ck_assert_int_gt(ties, 10000); /* the ties were there to round */
}
END_TEST

/* Integers, halves, quarters, 1/1024ths; 0, -0, the ends of the range. */
START_TEST(test_plain_values)
{
	static const double odd[] = { 0.0, -0.0, DBL_MIN, -DBL_MIN, DBL_MAX,
	                              -DBL_MAX, 4.9406564584124654e-324,
	                              1e-11, 1e-12, 9.999999999999999e15,
	                              HUGE_VAL, -HUGE_VAL };
	char b[8];

	for (long i = -50000; i < 50000; i++)
		same((double)i), same(i * 0.5), same(i * 0.25), same(i / 1024.0);
	for (size_t i = 0; i < sizeof odd / sizeof odd[0]; i++)
		same(odd[i]);
	same(NAN);
	cci_fmt_g17(b, sizeof b, 0.1); /* a short buffer: snprintf cuts it */
	ck_assert_str_eq(b, "0.10000");
	ck_assert_int_gt(checked, 0);
}
END_TEST

static Suite *emit_suite(void)
{
	Suite *s = suite_create("emit");
	TCase *tc = tcase_create("g17");

	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, test_random_bits);
	tcase_add_test(tc, test_random_magnitudes);
	tcase_add_test(tc, test_powers_of_ten);
	tcase_add_test(tc, test_ties);
	tcase_add_test(tc, test_plain_values);
	suite_add_tcase(s, tc);
	return s;
}

SUITE_MAIN(emit_suite)

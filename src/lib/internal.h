/*
 * internal.h - what every module of the library shares: the error record's
 * helpers, the column-major index, angles and small vector arithmetic.
 * Not installed.  Internal functions are named cci_ (exported from no
 * archive: libcamcal.a keeps only the cc_ API global).
 */
#ifndef CCI_INTERNAL_H
#define CCI_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "camcal.h"

#define CC_PI 3.14159265358979323846

/* Column-major element (i, j) of a matrix with leading dimension ld. */
#define CM(a, ld, i, j) ((a)[(size_t)(i) + (size_t)(ld) * (size_t)(j)])

/*
 * Record a failure in err (which may be NULL) and return s, so that a
 * failing path reads `return cci_fail(err, CC_ERR_PARSE, name, line, ...)`.
 * where and the arguments may point into err itself (its own message
 * quoted in a new one): they are formatted before anything is replaced.
 */
cc_status cci_fail(cc_error *err, cc_status s, const char *where, long line,
                   const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 5, 6)))
#endif
	;
/* Mark the failure just recorded in err (may be NULL) as of kind why. */
static inline cc_status cci_why(cc_error *err, cc_status s, cc_why why)
{
	if (err != NULL)
		err->why = why;
	return s;
}
/* Append a warning line to err->warn (truncating quietly when full). */
void cci_warn(cc_error *err, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 2, 3)))
#endif
	;

/*
 * A hot loop compiled for the baseline and for AVX2, the processor's
 * chosen when the program starts (GCC's target_clones, an ifunc: x86-64
 * Linux only; design §4.16).  Its helpers must be inlined into it to be
 * compiled for AVX2 too.  -DCCI_NO_CLONES builds the baseline alone.
 */
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && \
	!defined(__clang__) && __GNUC__ >= 6 && !defined(CCI_NO_CLONES)
#define CCI_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CCI_CLONES
#endif

/* Degrees <-> radians, exact at the right angle so zero skew stays zero. */
static inline double cci_rad(double deg)
{
	return deg == 90 ? CC_PI / 2 : deg * (CC_PI / 180);
}

static inline double cci_deg(double rad)
{
	return rad == CC_PI / 2 ? 90 : rad * (180 / CC_PI);
}

/*
 * Size arithmetic that cannot wrap: size_t is 32 bits on 32-bit ARM, where
 * 10^8 residuals times 13 parameters times 8 bytes is already 2^33.  Both
 * return 0 on success and -1 (leaving the result alone) on overflow.
 */
static inline int cci_mul_size(size_t a, size_t b, size_t *out)
{
	if (b != 0 && a > SIZE_MAX / b)
		return -1;
	*out = a * b;
	return 0;
}

static inline int cci_add_size(size_t *acc, size_t b)
{
	if (b > SIZE_MAX - *acc)
		return -1;
	*acc += b;
	return 0;
}

/*
 * CC_ERR_LIMIT when n points are more than a calibration takes
 * (CC_MAX_POINTS): the bound under which every buffer a calibration sizes
 * from n, and the residual count 2n as an int, fit on a 32-bit system.
 */
cc_status cci_count_check(size_t n, cc_error *err);

/* The line number for the count-th line: count, or LONG_MAX past it. */
long cci_line_number(long long count);

/* 1 when every coordinate of the n correspondences is finite. */
int cci_corr_finite(const cc_corr *pts, size_t n);

/*
 * The number of correspondences equal in all five coordinates to an
 * earlier one (-0 equals 0), with the first of them in *first and the
 * one it repeats in *of (0-based; set only when the count is not 0).
 * Expected O(n) time: a hash table of 32-bit slots under 4/5 full, 5
 * bytes a point, freed before returning.  The check is advice: 0 too
 * when that memory cannot be had or n >= 2^31 (design §1).
 */
size_t cci_corr_repeats(const cc_corr *pts, size_t n, size_t *first,
                        size_t *of);

/*
 * "UTF-16"/"UTF-32" when the n bytes at b begin with that byte-order
 * mark, "UTF-16LE", "UTF-16BE", "UTF-32LE"/"UTF-32BE" when they begin
 * with an ASCII character so encoded (its zero bytes), as iconv names the
 * encodings; NULL otherwise.  The readers refuse such text by name.
 */
const char *cci_text_wide(const unsigned char *b, size_t n);

/* Small vector helpers. */
static inline double cci_dot3(const double *a, const double *b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* |a|, without overflow or underflow for any finite a (units of 1e-200). */
static inline double cci_norm3(const double *a)
{
	return hypot(hypot(a[0], a[1]), a[2]);
}

static inline void cci_cross3(const double *a, const double *b, double *c)
{
	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
}

#endif

/*
 * internal.h - helpers shared by the library's sources; not installed.
 */
#ifndef CC_INTERNAL_H
#define CC_INTERNAL_H

#include "camcal.h"

/* Column-major element (i, j) of a matrix with leading dimension ld. */
#define CC_PI 3.14159265358979323846

#define CM(a, ld, i, j) ((a)[(size_t)(i) + (size_t)(ld) * (size_t)(j)])

/*
 * Record a failure in err (which may be NULL) and return s, so that a
 * failing path reads `return cc_fail(err, CC_ERR_PARSE, name, line, ...)`.
 */
cc_status cc_fail(cc_error *err, cc_status s, const char *where, long line,
                  const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 5, 6)))
#endif
	;
/* Append a warning line to err->warn (truncating quietly when full). */
void cc_warn(cc_error *err, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 2, 3)))
#endif
	;

/* Degrees <-> radians, exact at the right angle so zero skew stays zero. */
static inline double cc_rad(double deg)
{
	return deg == 90 ? CC_PI / 2 : deg * (CC_PI / 180);
}

static inline double cc_deg(double rad)
{
	return rad == CC_PI / 2 ? 90 : rad * (180 / CC_PI);
}

/* sin and cos of theta (radians), exactly 1 and 0 at pi/2. */
void cc_sincos(double theta, double *s, double *c);

/* Small vector helpers. */
static inline double cc_dot3(const double *a, const double *b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void cc_cross3(const double *a, const double *b, double *c)
{
	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
}

#endif

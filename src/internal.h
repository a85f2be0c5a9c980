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

/* cc_dlt over the points whose mask byte is non-zero (mask may be NULL). */
cc_status cc_dlt_masked(const cc_corr *pts, size_t n,
                        const unsigned char *mask, unsigned flags,
                        cc_dlt_result *res, cc_error *err);

/* Reprojection figures over the points whose mask byte is non-zero. */
void cc_reprojection_masked(const cc_camera *cam, const cc_corr *pts,
                            size_t n, const unsigned char *mask,
                            cc_reproj *out);
void cc_reprojection_M_masked(double M[3][4], const cc_corr *pts, size_t n,
                              const unsigned char *mask, cc_reproj *out);
/* One point's error under M (pixels); -1 when it is not in front. */
int cc_M_error(double M[3][4], const cc_corr *c, double *e);

/* 1 when every coordinate of the n correspondences is finite. */
int cc_corr_finite(const cc_corr *pts, size_t n);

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

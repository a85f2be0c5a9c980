/*
 * rectify_dump.c - cc_stereo_rectify on numbers from stdin, for
 * tests/rectify_opencv.py to hold against cv2.stereoRectify.  Public API
 * only.  Input, whitespace-separated, in OpenCV's terms:
 *
 *   width height alpha new_width new_height
 *   K1 (9, row-major)  n1  D1 (n1 coefficients: 0, 5, 8, 12 or 14)
 *   K2 (9)             n2  D2 (n2)
 *   R (9, row-major)   T (3)          (x2 = R x1 + T)
 *
 * Output, one matrix a line, row-major with %.17g: "R1 ...", "R2", "P1",
 * "P2", "Q", "E", "F", then "size W H" and "vertical 0|1".  Exit 0, 1
 * with cc_stereo_rectify's message on stderr when it refuses, 2 on bad
 * input.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camcal.h"

#define PI 3.14159265358979323846

static int read_n(double *v, int n)
{
	for (int i = 0; i < n; i++)
		if (scanf("%lf", &v[i]) != 1)
			return -1;
	return 0;
}

/* A camera from OpenCV's K and n distortion coefficients. */
static int read_camera(cc_camera *c, int w, int h)
{
	double K[9], n;

	memset(c, 0, sizeof *c);
	if (read_n(K, 9) != 0 || read_n(&n, 1) != 0)
		return -1;
	c->in.alpha = K[0];
	c->in.theta_deg = K[1] == 0 ? 90 : atan2(K[0], -K[1]) * 180 / PI;
	c->in.beta = K[4] * sin(c->in.theta_deg * PI / 180);
	if (K[1] == 0)
		c->in.beta = K[4];
	c->in.x0 = K[2];
	c->in.y0 = K[5];
	c->width = w, c->height = h;
	c->R[0][0] = c->R[1][1] = c->R[2][2] = 1;
	if (n == 0)
		return 0;
	if (n != 5 && n != 8 && n != 12 && n != 14)
		return -1;
	c->dist.model = n == 5 ? CC_DIST_BROWN : CC_DIST_RATIONAL;
	c->dist.nrad = 3;
	c->dist.tangential = 1;
	c->dist.flags = (n >= 12 ? CC_DIST_THIN_PRISM : 0) |
	                (n == 14 ? CC_DIST_TILT : 0);
	return read_n(c->dist.k, (int)n);
}

static void row(const char *name, const double *v, int n)
{
	printf("%s", name);
	for (int i = 0; i < n; i++)
		printf(" %.17g", v[i]);
	printf("\n");
}

int main(void)
{
	double size[5], R[3][3], T[3];
	cc_camera c1, c2;
	cc_stereo_rect r;
	cc_error err;

	memset(&err, 0, sizeof err);
	if (read_n(size, 5) != 0 ||
	    read_camera(&c1, (int)size[0], (int)size[1]) != 0 ||
	    read_camera(&c2, (int)size[0], (int)size[1]) != 0 ||
	    read_n(&R[0][0], 9) != 0 || read_n(T, 3) != 0) {
		fprintf(stderr, "rectify_dump: bad input\n");
		return 2;
	}
	if (cc_stereo_rectify(&c1, &c2, (const double (*)[3])R, T, size[2],
	                      (int)size[3],
	                      (int)size[4], &r, &err) != CC_OK) {
		fprintf(stderr, "rectify_dump: %s\n", err.msg);
		return 1;
	}
	row("R1", &r.R1[0][0], 9);
	row("R2", &r.R2[0][0], 9);
	row("P1", &r.P1[0][0], 12);
	row("P2", &r.P2[0][0], 12);
	row("Q", &r.Q[0][0], 16);
	row("E", &r.E[0][0], 9);
	row("F", &r.F[0][0], 9);
	printf("size %d %d\nvertical %d\n", r.width, r.height, r.vertical);
	return 0;
}
